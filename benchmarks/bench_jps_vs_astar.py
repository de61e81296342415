"""A* and JPS on the shared MovingAI maps and a 1024^2 map: A*'s expansions per second, JPS
against A* (kernels, the compiled calls plan() makes, and the public plan()), the JPS+ jump
table's build time and size, and optionally both kernels of an earlier git revision, all
measured side by side in one process.

On demand, not part of the tests (results: docs/benchmarks.md, "A* and JPS kernels").
Per map, ``--scenarios`` queries spread evenly over the scenario file sorted by optimal
length. Every query runs ``--repeats`` rounds; a round times each contender once (``--batch``
calls in a row, the time divided by them), in an order shuffled per round (seeded), with
``time.perf_counter_ns`` (``--clock wall``) or this thread's CPU time (``--clock cpu``,
``time.thread_time_ns``: other processes' time on a loaded machine left out) and the
garbage collector off; a contender's time on a query is the median of its rounds. The
table shows medians over the queries.

    kernel          astar_workspace_search / jps_workspace_search on cell indices, in the
                    per-grid workspace plan() reuses (SearchWorkspace); both return the
                    path's cells as a new array
    call            astar_workspace_path / jps_workspace_path, the compiled call each
                    plan() makes: search and world polyline (A* returns it as a new
                    array, JPS leaves it in its jump table and returns two ints)
    plan()          pb.make("astar" / "jps").plan(grid, start, goal): query checks, search,
                    path building, validation and length
    before          (with --before REV, REV b185153 or later: the workspace-heap arguments)
                    the two search kernels as of REV, loaded from git with REV's whole
                    kernels package, called as REV's signatures ask (A*: a binary heap,
                    or an open list and pos; JPS: padded grid, table and state arrays, or
                    table and heap), in arrays of their own and, for JPS, REV's own jump
                    table. JPS must give the same cells and expansions; A* the same path
                    length (before 2026-12-16's fourth pass ties popped in the binary
                    heap's order, so cells and expansions may differ: the table gives the
                    per-query ratio of the expansions, and the rate uses each kernel's own)
    table           jps.jump_table, built once per grid (median of 4 builds, the first
                    on first use in the workspace), and its size per padded cell

"A* M exp/s" is A*'s expanded nodes (closed-list insertions; the count the kernel returns)
divided by the kernel's median time, per query, then the median over queries; "total"
divides all expansions by all the median times (long queries weigh more). JPS paths are
checked against A*'s length (1e-9).

``den520d-x4`` is den520d with every cell a 4 x 4 block (1028 x 1024): each query of the
den520d file, start in the top-left cell of its block and goal in the bottom-right one.

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_jps_vs_astar.py [--before b185153]
        [--scenarios 20] [--repeats 7] [--clock cpu --batch 10] [--maps arena den520d]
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
from pathbench.kernels.astar import astar_workspace_path, astar_workspace_search
from pathbench.kernels.jps import jps_workspace_path, jps_workspace_search, jump_table
from pathbench.kernels.open_list import open_list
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


def params(kernel: Callable) -> list[str]:
    """The parameter names of a numba kernel (of its Python function)."""
    return list(inspect.signature(kernel.py_func).parameters)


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
            ws.moves, sx, sy, gx, gy, 1.0, ws.g, ws.parent, ws.mark, ws.open, ws.pos,
            ws.stamp()),
        "JPS kernel": lambda sx, sy, gx, gy: jps_workspace_search(
            ws.jumps, ws.heap, sx, sy, gx, gy),
        "A* call": lambda sx, sy, gx, gy: astar_workspace_path(
            ws.moves, sx + 0.5, sy + 0.5, gx + 0.5, gy + 0.5, 1.0, ws.g, ws.parent, ws.mark,
            ws.open, ws.pos, ws.stamp()),
        "JPS call": lambda sx, sy, gx, gy: jps_workspace_path(
            ws.jumps, ws.heap, sx + 0.5, sy + 0.5, gx + 0.5, gy + 0.5),
        "astar plan()": lambda sx, sy, gx, gy: astar.plan(grid, (sx + 0.5, sy + 0.5),
                                                          (gx + 0.5, gy + 0.5)),
        "jps plan()": lambda sx, sy, gx, gy: jps.plan(grid, (sx + 0.5, sy + 0.5),
                                                      (gx + 0.5, gy + 0.5)),
    }
    if old is not None:
        old_astar, old_jps, old_heap = old
        n = ws.padded.size
        stamp = [-1]

        def next_stamp() -> int:
            stamp[0] += 2
            return stamp[0]

        g, parent, mark = np.empty(n), np.empty(n, np.int32), np.zeros(n, np.int32)
        if "pos" in params(old_astar.astar_workspace_search):  # an indexed open list
            lists = (open_list(n), np.empty(n, np.int32))
        else:  # a binary heap of (f, -g, cell) rows
            lists = (old_heap.entry_heap(n + 8),)
        out["A* kernel before"] = lambda sx, sy, gx, gy: old_astar.astar_workspace_search(
            ws.moves, sx, sy, gx, gy, 1.0, g, parent, mark, *lists, next_stamp())
        jps_heap = old_heap.entry_heap(n + 8)
        table = old_jps.jump_table(ws.padded)
        if params(old_jps.jps_workspace_search)[0] == "table":  # 0df5aca on: state in table
            out["JPS kernel before"] = lambda sx, sy, gx, gy: old_jps.jps_workspace_search(
                table, jps_heap, sx, sy, gx, gy)
        else:  # b185153: padded grid, jump table and state arrays
            out["JPS kernel before"] = lambda sx, sy, gx, gy: old_jps.jps_workspace_search(
                ws.padded, table, sx, sy, gx, gy, g, parent, mark, jps_heap, next_stamp())
    return out


def measure(grid: pb.Grid, queries: list[Query], repeats: int, old: tuple | None,
            clock: Callable[[], int], batch: int) -> dict:
    """Per contender, the median seconds per query; A*'s expansions; checks the paths."""
    ws = SearchWorkspace(grid)
    t0 = clock()
    table = ws.jumps  # built here, on first use
    table_s = [clock() - t0]
    calls = contenders(grid, ws, old)
    order = random.Random(0)
    times: dict[str, list[float]] = {k: [] for k in calls}
    expansions, expansions_before = [], []
    for q in queries:
        results = {k: c(*q) for k, c in calls.items()}  # untimed: compile, warm caches
        a, j = results["A* kernel"], results["JPS kernel"]
        assert abs(length(a[0]) - length(j[0])) < 1e-9, q
        assert abs(results["astar plan()"].length - length(a[0])) < 1e-9, q
        assert abs(results["jps plan()"].length - length(a[0])) < 1e-9, q
        k, jps_expansions = results["JPS call"]
        assert np.array_equal(ws.jump_path[:k], results["jps plan()"].path), q
        assert jps_expansions == j[1] == results["jps plan()"].expansions, q
        if "JPS kernel before" in results:
            was = results["JPS kernel before"]
            assert np.array_equal(j[0], was[0]) and j[1] == was[1], q
            was = results["A* kernel before"]  # ties may expand and pick otherwise
            assert abs(length(a[0]) - length(was[0])) < 1e-9, q
            expansions_before.append(int(was[1]))
        expansions.append(int(a[1]))
        rounds: dict[str, list[float]] = {k: [] for k in calls}
        gc.collect()
        gc.disable()
        try:
            for _ in range(repeats):
                for k in order.sample(list(calls), len(calls)):
                    call = calls[k]
                    t0 = clock()
                    for _ in range(batch):
                        call(*q)
                    rounds[k].append((clock() - t0) / batch / 1e9)
        finally:
            gc.enable()
        for k in calls:
            times[k].append(statistics.median(rounds[k]))
    for _ in range(3):
        t0 = clock()
        jump_table(ws.padded)
        table_s.append(clock() - t0)
    return {"times": times, "expansions": expansions, "expansions_before": expansions_before,
            "table": statistics.median(table_s) / 1e9,
            "table_bytes": table.nbytes / ws.padded.size}


def row(name: str, grid: pb.Grid, m: dict, old: bool) -> str:
    t = {k: np.array(v) for k, v in m["times"].items()}
    med = {k: statistics.median(v) for k, v in t.items()}
    e = np.array(m["expansions"], float)
    rate = statistics.median(e / t["A* kernel"]) / 1e6
    total = e.sum() / t["A* kernel"].sum() / 1e6
    cells = [f"{name} ({grid.width}x{grid.height})", f"{len(e)}", f"{statistics.median(e):.0f}",
             f"{1e3 * med['A* kernel']:.4f}", f"{rate:.1f} / {total:.1f}"]
    if old:
        b, eb = t["A* kernel before"], np.array(m["expansions_before"], float)
        cells.append(f"{statistics.median(eb / b) / 1e6:.1f} / {eb.sum() / b.sum() / 1e6:.1f}")
        cells.append(f"{1e3 * med['A* kernel before']:.4f}")
        cells.append(f"{statistics.median(t['A* kernel'] / b):.3f}")
        cells.append(f"{statistics.median(e / eb):.4f} ({np.min(e / eb):.3f}-{np.max(e / eb):.3f})")
        cells.append(f"{1e3 * med['JPS kernel before']:.4f}")
    for a, j in (("A* kernel", "JPS kernel"), ("A* call", "JPS call"),
                 ("astar plan()", "jps plan()")):
        if a != "A* kernel":
            cells.append(f"{1e3 * med[a]:.4f}")
        cells += [f"{1e3 * med[j]:.4f}", f"{med[a] / med[j]:.1f}"]
    cells += [f"{1e3 * m['table']:.2f}", f"{m['table_bytes']:.0f}"]
    return "| " + " | ".join(cells) + " |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", help="git revision whose A* and JPS kernels to time alongside")
    ap.add_argument("--scenarios", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--maps", nargs="+", default=[*MAPS, *SCALED], choices=[*MAPS, *SCALED])
    ap.add_argument("--clock", choices=["wall", "cpu"], default="wall",
                    help="time.perf_counter_ns, or this thread's CPU time (thread_time_ns)")
    ap.add_argument("--batch", type=int, default=1, help="calls per timed sample")
    args = ap.parse_args()
    clock = time.perf_counter_ns if args.clock == "wall" else time.thread_time_ns
    old = tuple(load_before(args.before, k) for k in ("astar", "jps", "heap")) \
        if args.before else None
    print(f"Date {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC; load average "
          f"{os.getloadavg()[0]:.1f}; {args.scenarios} queries per map, {args.repeats} rounds "
          f"of {args.batch} call(s), {args.clock} clock")
    head = ["map", "queries", "A* expansions", "A* kernel ms", "A* M exp/s (median / total)"]
    if old:
        head += [f"A* M exp/s {args.before}", f"A* kernel ms {args.before}",
                 f"A* kernel time / {args.before}'s (median)",
                 f"A* expansions / {args.before}'s (median, range)",
                 f"JPS kernel ms {args.before}"]
    head += ["JPS kernel ms", "JPS kernel speed-up over A*", "A* call ms", "JPS call ms",
             "JPS call speed-up", "astar plan() ms", "jps plan() ms", "jps plan() speed-up",
             "jump table ms (once per grid)", "jump table bytes per cell"]
    print("| " + " | ".join(head) + " |")
    print("|---|" + "---:|" * (len(head) - 1))
    for name in args.maps:
        grid, queries = load_case(name, args.scenarios)
        m = measure(grid, queries, args.repeats, old, clock, args.batch)
        print(row(name, grid, m, old is not None), flush=True)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
