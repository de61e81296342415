"""A* and JPS on the shared MovingAI maps and a 1024^2 map: A*'s expansions per second, JPS
against A* (kernels and the public plan()), and optionally both kernels of an earlier git
revision, all measured side by side in one process.

On demand, not part of the tests (results: docs/benchmarks.md, "A* and JPS kernels").
Per map, ``--scenarios`` queries spread evenly over the scenario file sorted by optimal
length. Every query runs ``--repeats`` rounds; a round times each contender once, in an
order shuffled per round (seeded), with ``time.perf_counter`` (or, with ``--clock thread``,
``time.thread_time``: CPU time of this thread, which a loaded machine inflates less) and
the garbage collector off; a contender's time on a query is the median of its rounds. The
table shows medians over the queries.

    kernel          astar_workspace_search / jps_workspace_search on cell indices, in the
                    per-grid workspace plan() reuses (SearchWorkspace)
    plan()          pb.make("astar" / "jps").plan(grid, start, goal): query checks, search,
                    path building, validation and length
    before          (with --before REV) the two kernels as of REV, loaded from git, in
                    arrays of their own; they must give the same cells and expansions

"A* M exp/s" is A*'s expanded nodes (closed-list insertions; the count the kernel returns)
divided by the kernel's median time, per query, then the median over queries; "total"
divides all expansions by all the median times (long queries weigh more). JPS paths are
checked against A*'s length (1e-9).

``den520d-x4`` is den520d with every cell a 4 x 4 block (1028 x 1024): each query of the
den520d file, start in the top-left cell of its block and goal in the bottom-right one.

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_jps_vs_astar.py [--before c9ed1c3]
        [--scenarios 20] [--repeats 7] [--clock wall|thread]
"""

from __future__ import annotations

import argparse
import datetime
import gc
import hashlib
import importlib
import importlib.util
import inspect
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np

import pathbench as pb
from pathbench.kernels.astar import astar_workspace_search
from pathbench.kernels.jps import jps_workspace_search, jump_table
from pathbench.planners.grid_search import SearchWorkspace

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "movingai"
MAPS = {"den520d": "den520d.map.scen", "arena": "arena.map.scen",
        "maze512-1-0": "maze512-1-0.map.scen",
        "warehouse-10-20-10-2-1": "warehouse-10-20-10-2-1-random-1.scen",
        "random-64-64-20": "random-64-64-20-random-1.scen",
        "room-32-32-4": "room-32-32-4-random-1.scen"}
SCALED = {"den520d-x4": ("den520d", 4)}
Query = tuple[int, int, int, int]


def load_before(rev: str, name: str) -> ModuleType:
    """pathbench/kernels/NAME.py as of git revision ``rev``, imported with the kernels it
    imports as of ``rev`` too: that revision's ``pathbench/kernels`` as a package of its own
    (the kernels import only each other), so it runs on the helpers it was written for."""
    package = "kernels_" + hashlib.sha1(rev.encode()).hexdigest()[:12]
    if package not in sys.modules:
        git = ["git", "-C", str(ROOT)]
        listing = subprocess.run([*git, "ls-tree", "--name-only", rev, "pathbench/kernels/"],
                                 check=True, capture_output=True, text=True).stdout.split()
        folder = Path(tempfile.mkdtemp()) / package
        folder.mkdir()
        for path in listing:
            if path.endswith(".py"):
                src = subprocess.run([*git, "show", f"{rev}:{path}"], check=True,
                                     capture_output=True, text=True).stdout
                (folder / Path(path).name).write_text(
                    src.replace("pathbench.kernels.", f"{package}."))
        spec = importlib.util.spec_from_file_location(
            package, folder / "__init__.py", submodule_search_locations=[str(folder)])
        module = importlib.util.module_from_spec(spec)
        sys.modules[package] = module
        spec.loader.exec_module(module)
    return importlib.import_module(f"{package}.{name}")


def pick(scenarios: list[pb.Scenario], n: int) -> list[pb.Scenario]:
    """``n`` scenarios evenly spread over the file sorted by optimal length."""
    ordered = sorted(scenarios, key=lambda s: (s.optimal_length, s.index))
    n = min(n, len(ordered))
    return [ordered[int((i + 0.5) * len(ordered) / n)] for i in range(n)]


def load_case(name: str, n: int) -> tuple[pb.Grid, list[Query]]:
    """A map and ``n`` of its queries (cells sx, sy, gx, gy); scaled maps as above."""
    base, k = SCALED.get(name, (name, 1))
    grid = pb.load_map(DATA / f"{base}.map")
    queries = [(*s.start_cell, *s.goal_cell)
               for s in pick(pb.load_scenarios(DATA / MAPS[base], grid), n)]
    if k == 1:
        return grid, queries
    occ = np.kron(grid.occupancy, np.ones((k, k), bool))
    return (pb.Grid(occ, id=name),
            [(k * sx, k * sy, k * gx + k - 1, k * gy + k - 1) for sx, sy, gx, gy in queries])


def length(cells: np.ndarray) -> float:
    return float(np.sum(np.hypot(*np.diff(np.asarray(cells, float), axis=0).T)))


def contenders(grid: pb.Grid, ws: SearchWorkspace, old: tuple | None) -> dict[str, Callable]:
    """name -> call(sx, sy, gx, gy)."""
    astar, jps = pb.make("astar"), pb.make("jps")
    out = {
        "A* kernel": lambda sx, sy, gx, gy: astar_workspace_search(
            ws.moves, sx, sy, gx, gy, 1.0, ws.g, ws.parent, ws.mark, ws.heap, ws.stamp()),
        "JPS kernel": lambda sx, sy, gx, gy: jps_workspace_search(
            ws.padded, ws.jumps(), sx, sy, gx, gy, ws.g, ws.parent, ws.mark, ws.heap,
            ws.stamp()),
        "astar plan()": lambda sx, sy, gx, gy: astar.plan(grid, (sx + 0.5, sy + 0.5),
                                                          (gx + 0.5, gy + 0.5)),
        "jps plan()": lambda sx, sy, gx, gy: jps.plan(grid, (sx + 0.5, sy + 0.5),
                                                      (gx + 0.5, gy + 0.5)),
    }
    if old is not None:
        out.update(before_calls(ws, *old))
    return out


def before_calls(ws: SearchWorkspace, old_astar: ModuleType, old_jps: ModuleType,
                 old_heap: ModuleType) -> dict[str, Callable]:
    """The --before revision's kernels in arrays of their own, called as that revision asks:
    c9ed1c3's take the padded grid and int64 parent/mark and no heap; later ones (with a
    ``heap`` parameter) the move masks, int32 parent/mark and ``heap.entry_heap`` storage,
    as the workspace holds them."""
    n = ws.padded.size
    takes_heap = "heap" in inspect.signature(old_astar.astar_workspace_search.py_func).parameters
    index = np.int32 if takes_heap else np.int64
    g, parent, mark = np.empty(n), np.empty(n, index), np.zeros(n, index)
    heap = (old_heap.entry_heap(n + 8),) if takes_heap else ()
    moves = ws.moves if takes_heap else ws.padded
    stamp = [-1]

    def next_stamp() -> int:
        stamp[0] += 2
        return stamp[0]

    return {
        "A* kernel before": lambda sx, sy, gx, gy: old_astar.astar_workspace_search(
            moves, sx, sy, gx, gy, 1.0, g, parent, mark, *heap, next_stamp()),
        "JPS kernel before": lambda sx, sy, gx, gy: old_jps.jps_workspace_search(
            ws.padded, ws.jumps(), sx, sy, gx, gy, g, parent, mark, *heap, next_stamp()),
    }


def measure(grid: pb.Grid, queries: list[Query], repeats: int, old: tuple | None,
            clock: Callable[[], float]) -> dict:
    """Per contender, the median seconds per query; A*'s expansions; checks the paths."""
    ws = SearchWorkspace(grid)
    ws.jumps()
    calls = contenders(grid, ws, old)
    order = random.Random(0)
    times: dict[str, list[float]] = {k: [] for k in calls}
    expansions = []
    for q in queries:
        results = {k: c(*q) for k, c in calls.items()}  # untimed: compile, warm caches
        a, j = results["A* kernel"], results["JPS kernel"]
        assert abs(length(a[0]) - length(j[0])) < 1e-9, q
        assert abs(results["astar plan()"].length - length(a[0])) < 1e-9, q
        assert abs(results["jps plan()"].length - length(a[0])) < 1e-9, q
        for name in ("A*", "JPS"):
            if f"{name} kernel before" in results:
                new, was = results[f"{name} kernel"], results[f"{name} kernel before"]
                assert np.array_equal(new[0], was[0]) and new[1] == was[1], (name, q)
        expansions.append(int(a[1]))
        rounds: dict[str, list[float]] = {k: [] for k in calls}
        gc.collect()
        gc.disable()
        try:
            for _ in range(repeats):
                for k in order.sample(list(calls), len(calls)):
                    t0 = clock()
                    calls[k](*q)
                    rounds[k].append(clock() - t0)
        finally:
            gc.enable()
        for k in calls:
            times[k].append(statistics.median(rounds[k]))
    table_s = []
    for _ in range(3):
        t0 = clock()
        jump_table(ws.padded)
        table_s.append(clock() - t0)
    return {"times": times, "expansions": expansions, "table": statistics.median(table_s)}


def row(name: str, grid: pb.Grid, m: dict, old: bool) -> str:
    t = {k: np.array(v) for k, v in m["times"].items()}
    med = {k: statistics.median(v) for k, v in t.items()}
    e = np.array(m["expansions"], float)
    rate = statistics.median(e / t["A* kernel"]) / 1e6
    total = e.sum() / t["A* kernel"].sum() / 1e6
    cells = [f"{name} ({grid.width}x{grid.height})", f"{len(e)}", f"{statistics.median(e):.0f}",
             f"{1e3 * med['A* kernel']:.3f}", f"{rate:.1f} / {total:.1f}"]
    if old:
        b = t["A* kernel before"]
        cells.append(f"{statistics.median(e / b) / 1e6:.1f} / {e.sum() / b.sum() / 1e6:.1f}")
        cells.append(f"{1e3 * med['JPS kernel before']:.3f}")
    cells += [f"{1e3 * med['JPS kernel']:.3f}", f"{med['A* kernel'] / med['JPS kernel']:.1f}",
              f"{1e3 * med['astar plan()']:.3f}", f"{1e3 * med['jps plan()']:.3f}",
              f"{med['astar plan()'] / med['jps plan()']:.1f}", f"{1e3 * m['table']:.2f}"]
    return "| " + " | ".join(cells) + " |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", help="git revision whose A* and JPS kernels to time alongside")
    ap.add_argument("--scenarios", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--maps", nargs="+", default=[*MAPS, *SCALED], choices=[*MAPS, *SCALED])
    ap.add_argument("--clock", choices=["wall", "thread"], default="wall",
                    help="time.perf_counter (wall) or time.thread_time (this thread's CPU)")
    args = ap.parse_args()
    old = tuple(load_before(args.before, name) for name in ("astar", "jps", "heap")) \
        if args.before else None
    clock = time.thread_time if args.clock == "thread" else time.perf_counter
    print(f"Date {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC; load average "
          f"{os.getloadavg()[0]:.1f}; {args.scenarios} queries per map, {args.repeats} rounds, "
          f"{args.clock} clock")
    head = ["map", "queries", "A* expansions", "A* kernel ms", "A* M exp/s (median / total)"]
    if old:
        head += [f"A* M exp/s {args.before}", f"JPS kernel ms {args.before}"]
    head += ["JPS kernel ms", "JPS kernel speed-up over A*", "astar plan() ms",
             "jps plan() ms", "jps plan() speed-up", "jump table ms (once per grid)"]
    print("| " + " | ".join(head) + " |")
    print("|---|" + "---:|" * (len(head) - 1))
    for name in args.maps:
        grid, queries = load_case(name, args.scenarios)
        print(row(name, grid, measure(grid, queries, args.repeats, old, clock), old is not None),
              flush=True)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
