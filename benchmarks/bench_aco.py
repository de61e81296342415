"""ACO benchmarks (on demand, not part of the tests).

1. One trial (seed 0) with the paper's settings (m = 20, Nc = 30) on env1, for aco and
   aco_improved: median wall time of repeated runs after compilation, and ant steps per
   second.
2. The same trial with the numba kernels swapped for the plain Python/numpy ones below
   (same walk, same update, same random numbers: the result is checked to be identical).
3. Scaling: time per trial (seed 0) on uniform random maps (density 0.2) from 32 x 32 to
   256 x 256.

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_aco.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from contextlib import contextmanager
from typing import Any

import numpy as np

import pathbench as pb
import pathbench.planners.aco as aco_module
from pathbench.kernels.octile import DX, DY
from pathbench.maps.generators import uniform_random
from pathbench.maps.paper import env1

OPPOSITE = (2, 3, 0, 1, 6, 7, 4, 5)
DIRECTION = {(int(DX[d]), int(DY[d])): d for d in range(8)}


def python_walk(mask, w, tau, eta_beta, alpha, q1, backtrack, start, goal, max_steps, seed, paths,
                workspace_visited=None, tabu=0):
    """``pathbench.kernels.aco.walk_colony`` in plain Python (numpy arrays, numpy's legacy
    Mersenne Twister, which is numba's generator too); tabu lists in fresh arrays, so the
    workspace's ``visited`` and ``tabu`` are not used."""
    rs = np.random.RandomState(seed)
    offset = [int(DY[d]) * w + int(DX[d]) for d in range(8)]
    n_ants = paths.shape[0]
    visited = np.zeros(mask.shape[0], np.int64)
    outcome, n_cells = np.empty(n_ants, np.int64), np.zeros(n_ants, np.int64)
    lengths, stuck = np.full(n_ants, np.inf), np.zeros(n_ants, np.int64)
    steps = 0
    for ant in range(n_ants):
        cur, top = start, 1
        visited[cur] = ant + 1
        paths[ant, 0] = cur
        state = 0 if cur == goal else -1
        for _ in range(max_steps):
            if state != -1:
                break
            steps += 1
            moves, weight = [], []
            for d in range(8):
                if mask[cur] >> d & 1 and visited[cur + offset[d]] != ant + 1:
                    t = tau[cur, d] if alpha == 1.0 else tau[cur, d] ** alpha
                    moves.append(d)
                    weight.append(t * eta_beta[cur + offset[d]])
            if not moves:
                stuck[ant] += 1
                if not backtrack:
                    state = 1
                elif top == 1:
                    state = 2
                else:
                    top -= 1
                    cur = paths[ant, top - 1]
                continue
            n, total = len(moves), sum(weight)
            if q1 > 0.0 and rs.random_sample() <= q1:
                i = min(int(rs.random_sample() * n), n - 1)
            else:
                u = rs.random_sample()
                i = n - 1
                if total > 0.0:
                    acc = 0.0
                    for j in range(n):
                        acc += weight[j]
                        if acc > u * total:
                            i = j
                            break
                else:
                    i = min(int(u * n), n - 1)
            cur += offset[moves[i]]
            visited[cur] = ant + 1
            paths[ant, top] = cur
            top += 1
            if cur == goal:
                state = 0
        outcome[ant] = 3 if state == -1 else state
        if state == 0:
            n_cells[ant] = top
            cells = paths[ant, :top]
            diag = (np.diff(cells % w) != 0) & (np.diff(cells // w) != 0)
            lengths[ant] = float(np.sum(np.where(diag, math.sqrt(2.0), 1.0)))
    return outcome, n_cells, lengths, stuck, steps


def python_update(tau, paths, n_cells, lengths, rho, q, w, directed, best, b_best, worst,
                  b_worst, clamp, tau_min, tau_max):
    """``pathbench.kernels.aco_pheromone.update_pheromone`` in Python/numpy."""
    def add(path, n, amount):
        for a, b in zip(path[:n - 1], path[1:n], strict=True):
            d = DIRECTION[(b % w - a % w, b // w - a // w)]
            tau[a, d] += amount
            if not directed:
                tau[b, OPPOSITE[d]] += amount

    tau *= 1.0 - rho
    for k in range(paths.shape[0]):
        if n_cells[k] > 1:
            add(paths[k], n_cells[k], q / lengths[k])
    if best >= 0:
        add(paths[best], n_cells[best], b_best)
    if worst >= 0:
        add(paths[worst], n_cells[worst], -b_worst)
    if clamp:
        np.clip(tau, tau_min, tau_max, out=tau)


@contextmanager
def python_kernels():
    """Run the planners on the Python walk and update instead of the numba kernels."""
    saved = aco_module.walk_colony, aco_module.update_pheromone
    aco_module.walk_colony, aco_module.update_pheromone = python_walk, python_update
    try:
        yield
    finally:
        aco_module.walk_colony, aco_module.update_pheromone = saved


def time_trial(planner: pb.Planner, grid: pb.Grid, start: Any, goal: Any,
               repeats: int, seed: int = 0) -> tuple[float, pb.PlanResult]:
    """Median wall time of ``repeats`` runs of the same trial (same seed), and its result."""
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = planner.plan(grid, start, goal, rng=seed)
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--python-repeats", type=int, default=3)
    args = ap.parse_args()
    e = env1()

    print(f"1-2. one trial, paper settings, env1 (median of {args.repeats}; Python: of "
          f"{args.python_repeats})")
    print("| planner | numba ms/trial | ant steps/trial | ant steps/s | Python ms/trial "
          "| speed-up |\n| --- | ---: | ---: | ---: | ---: | ---: |")
    planners = {name: pb.make(name) for name in ("aco", "aco_improved")}
    walls: dict[str, list[float]] = {name: [] for name in planners}
    for planner in planners.values():
        planner.warmup()
    for _ in range(args.repeats):  # interleaved, so load changes hit both alike
        for name, planner in planners.items():
            walls[name].append(time_trial(planner, e.grid, e.start, e.goal, 1)[0])
    for name, planner in planners.items():
        fast, res = statistics.median(walls[name]), planner.plan(e.grid, e.start, e.goal, rng=0)
        with python_kernels():
            slow, slow_res = time_trial(planner, e.grid, e.start, e.goal, args.python_repeats)
        assert np.array_equal(res.path, slow_res.path), "Python and numba walks differ"
        assert res.info == slow_res.info, "Python and numba walks differ"
        steps = res.info["ant_steps"]
        print(f"| {name} | {1e3 * fast:.2f} | {steps:,} | {steps / fast:,.0f} | "
              f"{1e3 * slow:.0f} | {slow / fast:.0f}x |")

    print(f"\n3. scaling: uniform random maps, density 0.2 (median of {args.repeats})")
    print("| map | free cells | planner | ms/trial | ant steps/trial | ant steps/s "
          "| length / optimum |\n| --- | ---: | --- | ---: | ---: | ---: | ---: |")
    for size in (32, 64, 128, 256):
        m = uniform_random(size, size, 0.2, seed=1)
        optimum = pb.make("astar").plan(m.grid, m.start, m.goal).length
        free = int((~m.grid.occupancy).sum())
        for name, planner in planners.items():
            wall, res = time_trial(planner, m.grid, m.start, m.goal, args.repeats)
            steps = res.info["ant_steps"]
            print(f"| {size} x {size} | {free:,} | {name} | {1e3 * wall:.1f} | {steps:,} | "
                  f"{steps / wall:,.0f} | {res.length / optimum:.3f} |")


if __name__ == "__main__":
    main()
