"""Repair vs from-scratch: D* Lite and LPA* against A* on MovingAI maps (on demand).

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_incremental.py \\
        tests/data/movingai/random-64-64-20.map tests/data/movingai/den520d.map

A robot walks the shortest path of a seeded query, one cell per step; at every step a 3 x 3
block of cells a few cells ahead of it on its path is blocked (a sensed obstacle) and the
previous block freed, and each method re-plans from the robot to the goal: A* from scratch
(the ``astar`` planner on a Grid of that occupancy, as ``astar_replan`` re-plans), or a
repair of one ``IncrementalSearch`` (which diffs the occupancy and validates its path: both
pay O(map) per re-plan around the search). Per map and method: the median
(and mean) expansions and wall time of a re-plan over ``--queries`` queries x the steps of each (the
first search excluded), and the check that every re-plan has A*'s length.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import pathbench as pb
from pathbench.grid import Grid
from pathbench.kernels.astar import astar_search
from pathbench.maps.movingai import load_map
from pathbench.planners.incremental import METHODS, IncrementalSearch


def _query(rng: np.random.Generator, occ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    free = np.argwhere(~occ)
    while True:
        (ay, ax), (by, bx) = free[rng.choice(len(free), 2, replace=False)]
        if abs(ax - bx) + abs(ay - by) > min(occ.shape) // 2:
            return np.array([ax + 0.5, ay + 0.5]), np.array([bx + 0.5, by + 0.5])


def run(path: str, queries: int, ahead: int, seed: int) -> None:
    occ0 = load_map(path).occupancy.copy()
    rng = np.random.default_rng(seed)
    stats = {m: ([], []) for m in ("astar", *METHODS)}
    astar = pb.make("astar")
    for _ in range(queries):
        start, goal = _query(rng, occ0)
        cells, _ = astar_search(occ0, int(start[0]), int(start[1]), int(goal[0]), int(goal[1]),
                                1.0)
        if len(cells) < ahead + 3:
            continue
        searches = {m: IncrementalSearch(m) for m in METHODS}
        for m in METHODS:
            searches[m].search(occ0, start, goal)
        for step in range(len(cells) - ahead - 2):
            occ = occ0.copy()
            bx, by = cells[step + ahead]
            block = (slice(max(by - 1, 0), by + 2), slice(max(bx - 1, 0), bx + 2))
            occ[block] = True
            here = cells[step] + 0.5
            occ[int(here[1]), int(here[0])] = occ[int(goal[1]), int(goal[0])] = False
            t = time.perf_counter()
            ref = astar.plan(Grid(occ, id="bench"), here, goal)  # as astar_replan re-plans
            stats["astar"][1].append(time.perf_counter() - t)
            stats["astar"][0].append(ref.expansions)
            expected = ref.length
            for m in METHODS:
                t = time.perf_counter()
                res = searches[m].search(occ, here, goal)
                stats[m][1].append(time.perf_counter() - t)
                stats[m][0].append(res.expansions)
                got = res.length if res.success else np.inf
                assert abs(got - expected) <= 1e-9 or got == expected, (m, got, expected)
    print(f"\n{path}: {len(stats['astar'][0])} re-plans")
    print("| method | expansions per re-plan (median / mean) | time per re-plan ms "
          "(median / mean) |")
    print("|---|--:|--:|")
    for m, (exp, secs) in stats.items():
        print(f"| {m} | {statistics.median(exp):.0f} / {statistics.mean(exp):.0f} | "
              f"{1000 * statistics.median(secs):.3f} / {1000 * statistics.mean(secs):.3f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("maps", nargs="+")
    ap.add_argument("--queries", type=int, default=5)
    ap.add_argument("--ahead", type=int, default=4, help="cells between robot and obstacle")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    warm = IncrementalSearch("dstar_lite")
    warm.warmup()
    IncrementalSearch("lpa_star").warmup()
    astar_search(np.zeros((4, 4), bool), 0, 0, 3, 3, 1.0)
    for path in args.maps:
        run(path, args.queries, args.ahead, args.seed)


if __name__ == "__main__":
    main()
