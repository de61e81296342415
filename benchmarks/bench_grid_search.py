"""Single-query grid search: pathbench's astar and jps against python-pathfinding and pyastar2d.

On demand, not part of the tests (results: docs/benchmarks.md, "Grid search: single queries").

For each map, the same scenarios (an even spread over the scenario file sorted by optimal
length, so short and long queries both count) go to every contender. Each scenario runs
``--repeats`` rounds; a round times every contender once, in an order shuffled per round
(seeded), so drift on this shared machine hits all alike. Each timed call comes right after
one untimed call of the same contender on the same query, so the caches hold that
contender's own data, not whatever ran before it. A contender's time on a scenario is the
median of its rounds; the table shows the median of those over the scenarios, and the
ratio of medians against pathbench's ``astar`` measured side by side in this one process.

What is timed (time.perf_counter, garbage collector off during each scenario):
  pathbench astar / jps    pb.make(...).plan(grid, start, goal): the public call, with
                           query checks, path building, validation and length (start
                           and goal are the scenario's arrays, made beforehand)
  astar / jps kernel       the numba search plan() runs, on cell indices, in the per-grid
                           workspace plan() reuses (astar_workspace_search on the grid's
                           move masks, jps_workspace_search on its JPS+ jump table); both
                           return the path's cells as a new array
  astar / jps call         the compiled call plan() makes (astar_workspace_path /
                           jps_workspace_path: search and world polyline; jps leaves the
                           polyline in its jump table and returns two ints)
  astar_search             the allocating kernel API (fresh padded grid and arrays per call)
  python-pathfinding       AStarFinder.find_path (octile heuristic, diagonal only when
                           both side cells are free); the node grid is built once per
                           map and cleaned up before each call, outside the timing
  pyastar2d astar_path     the public call on a float32 weight grid (1 free, inf blocked)
  pyastar2d C core         its C++ search alone, the weight grid flattened beforehand
"page faults per call" is the mean number of minor page faults (getrusage) in the timed
calls: fresh memory the call had to touch.

pyastar2d solves a different problem: every move costs the weight of the cell entered
(diagonals cost 1, not sqrt 2) and a diagonal move is allowed past blocked side cells
(corner cutting). Its paths are measured with the octile metric and reported next to ours.

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_grid_search.py [--scenarios 30]
        [--repeats 7] [--maps random-64-64-20 den520d]
"""

from __future__ import annotations

import argparse
import datetime
import gc
import platform
import random
import resource
import statistics
import time
from collections.abc import Callable
from importlib import metadata
from pathlib import Path

import numpy as np
import pyastar2d
import pyastar2d.astar as pyastar2d_core
from pathfinding.core.diagonal_movement import DiagonalMovement
from pathfinding.core.grid import Grid as PFGrid
from pathfinding.core.heuristic import octile as pf_octile
from pathfinding.finder.a_star import AStarFinder

import pathbench as pb
from pathbench.kernels.astar import astar_search, astar_workspace_path, astar_workspace_search
from pathbench.kernels.jps import jps_workspace_path, jps_workspace_search
from pathbench.planners.grid_search import SearchWorkspace

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "movingai"
MAPS = {
    "random-64-64-20": "random-64-64-20-random-1.scen",
    "warehouse-10-20-10-2-1": "warehouse-10-20-10-2-1-random-1.scen",
    "den520d": "den520d.map.scen",
    "arena": "arena.map.scen",
}
# MovingAI lengths are printed to 6 significant digits in den520d.map.scen, 8 decimals elsewhere.
OPTIMUM_RTOL = 1e-5
SAME_RULE_ATOL = 1e-9

Call = Callable[[], object]


def octile_length(cells: np.ndarray) -> float:
    """Length of a path of cells (k x 2, columns x, y) with diagonal steps costing sqrt 2."""
    return float(np.sum(np.hypot(*np.diff(np.asarray(cells, float), axis=0).T)))


def corner_cuts(occ: np.ndarray, cells: np.ndarray) -> int:
    """Diagonal steps of a cell path that pass a blocked side cell (MovingAI forbids them)."""
    c = np.asarray(cells, dtype=np.int64)
    a, b = c[:-1], c[1:]
    diagonal = (a[:, 0] != b[:, 0]) & (a[:, 1] != b[:, 1])
    return int(np.sum(diagonal & (occ[a[:, 1], b[:, 0]] | occ[b[:, 1], a[:, 0]])))


class Contender:
    """One way to answer a query. ``prepare`` (untimed) returns the call to time;
    ``cells`` turns that call's result into the path's cells (x, y)."""

    name = ""
    same_rule = True  # same moves and costs as MovingAI (no corner cutting, diagonal sqrt 2)

    def __init__(self, grid: pb.Grid) -> None:
        self.grid = grid

    def prepare(self, sc: pb.Scenario) -> Call:
        raise NotImplementedError

    def cells(self, result: object) -> np.ndarray:
        raise NotImplementedError


class PathbenchPlan(Contender):
    """The public call ``plan(grid, start, goal)``."""

    def __init__(self, grid: pb.Grid, planner: str) -> None:
        super().__init__(grid)
        self.name = f"pathbench {planner} plan()"
        self.planner = pb.make(planner)
        self.planner.warmup()

    def prepare(self, sc: pb.Scenario) -> Call:
        start, goal = sc.start, sc.goal  # made untimed, as pyastar2d's cells are
        return lambda: self.planner.plan(self.grid, start, goal)

    def cells(self, result: pb.PlanResult) -> np.ndarray:
        assert result.success, result.status
        return result.path - 0.5  # start and goal are cell centres: the path is cell centres


class PathbenchKernel(Contender):
    """A bare numba search kernel; ``search(grid, ws, sx, sy, gx, gy)`` calls it, with a
    workspace of its own made once per map (as plan() keeps one per grid and thread)."""

    def __init__(self, grid: pb.Grid, name: str, search: Callable) -> None:
        super().__init__(grid)
        self.name, self.search, self.ws = name, search, SearchWorkspace(grid)

    def prepare(self, sc: pb.Scenario) -> Call:
        (sx, sy), (gx, gy) = sc.start_cell, sc.goal_cell
        return lambda: self.search(self.grid, self.ws, sx, sy, gx, gy)

    def cells(self, result: tuple[np.ndarray, int]) -> np.ndarray:
        return result[0]


class PathbenchCall(PathbenchKernel):
    """The compiled call of plan(), ``search(grid, ws, x0, y0, x1, y1)`` on the cell centres;
    returns (the world polyline, or the number of its rows left in ``ws.jump_path``;
    expansions)."""

    def prepare(self, sc: pb.Scenario) -> Call:
        (x0, y0), (x1, y1) = sc.start.tolist(), sc.goal.tolist()
        return lambda: self.search(self.grid, self.ws, x0, y0, x1, y1)

    def cells(self, result: tuple[np.ndarray | int, int]) -> np.ndarray:
        path = result[0] if isinstance(result[0], np.ndarray) else self.ws.jump_path[:result[0]]
        return path - 0.5  # start and goal are cell centres: the path is cell centres


class PythonPathfinding(Contender):
    """python-pathfinding's A*, diagonal moves only past free side cells, octile heuristic."""

    name = "python-pathfinding A*"

    def __init__(self, grid: pb.Grid) -> None:
        super().__init__(grid)
        self.pf_grid = PFGrid(matrix=(~grid.occupancy).astype(np.int64))  # > 0: walkable
        self.finder = AStarFinder(heuristic=pf_octile,
                                  diagonal_movement=DiagonalMovement.only_when_no_obstacle)
        self.cleanup_seconds: list[float] = []  # the reset a real caller pays per query too

    def prepare(self, sc: pb.Scenario) -> Call:
        t0 = time.perf_counter()
        self.pf_grid.cleanup()
        self.cleanup_seconds.append(time.perf_counter() - t0)
        self.pf_grid.dirty = False  # so find_path does not clean up again inside the timing
        start, end = self.pf_grid.node(*sc.start_cell), self.pf_grid.node(*sc.goal_cell)
        return lambda: self.finder.find_path(start, end, self.pf_grid)

    def cells(self, result: tuple[list, int]) -> np.ndarray:
        return np.array([(node.x, node.y) for node in result[0]])


class PyAStar2d(Contender):
    """pyastar2d (C++): ``astar_path`` or, with ``core``, its C search on a pre-flattened grid."""

    same_rule = False

    def __init__(self, grid: pb.Grid, core: bool) -> None:
        super().__init__(grid)
        self.name = "pyastar2d C core" if core else "pyastar2d astar_path"
        self.core = core
        self.weights = np.where(grid.occupancy, np.inf, 1.0).astype(np.float32)
        self.flat = self.weights.flatten()

    def prepare(self, sc: pb.Scenario) -> Call:
        (sx, sy), (gx, gy) = sc.start_cell, sc.goal_cell
        if self.core:
            h, w = self.weights.shape
            return lambda: pyastar2d_core.astar(self.flat, h, w, sy * w + sx, gy * w + gx, True, 0)
        return lambda: pyastar2d.astar_path(self.weights, (sy, sx), (gy, gx), allow_diagonal=True)

    def cells(self, result: np.ndarray) -> np.ndarray:
        assert result is not None, "pyastar2d found no path"
        return np.asarray(result)[:, ::-1]  # (row, column) -> (x, y)


def astar_kernel(grid: pb.Grid, ws: SearchWorkspace, sx: int, sy: int, gx: int,
                 gy: int) -> tuple[np.ndarray, int]:
    return astar_workspace_search(ws.moves, sx, sy, gx, gy, 1.0, ws.g, ws.parent, ws.mark,
                                  ws.open, ws.pos, ws.stamp())


def jps_kernel(grid: pb.Grid, ws: SearchWorkspace, sx: int, sy: int, gx: int,
               gy: int) -> tuple[np.ndarray, int]:
    return jps_workspace_search(ws.jumps, ws.heap, sx, sy, gx, gy)


def astar_call(grid: pb.Grid, ws: SearchWorkspace, x0: float, y0: float, x1: float,
               y1: float) -> tuple[np.ndarray, int]:
    return astar_workspace_path(ws.moves, x0, y0, x1, y1, 1.0, ws.g, ws.parent, ws.mark,
                                ws.open, ws.pos, ws.stamp())


def jps_call(grid: pb.Grid, ws: SearchWorkspace, x0: float, y0: float, x1: float,
             y1: float) -> tuple[int, int]:
    return jps_workspace_path(ws.jumps, ws.heap, x0, y0, x1, y1)


def astar_fresh(grid: pb.Grid, ws: SearchWorkspace, sx: int, sy: int, gx: int,
                gy: int) -> tuple[np.ndarray, int]:
    return astar_search(grid.occupancy, sx, sy, gx, gy, 1.0)


def contenders(grid: pb.Grid) -> list[Contender]:
    return [
        PathbenchPlan(grid, "astar"),
        PathbenchKernel(grid, "astar kernel", astar_kernel),
        PathbenchCall(grid, "astar call", astar_call),
        PathbenchKernel(grid, "astar_search (fresh arrays)", astar_fresh),
        PathbenchPlan(grid, "jps"),
        PathbenchKernel(grid, "jps kernel", jps_kernel),
        PathbenchCall(grid, "jps call", jps_call),
        PythonPathfinding(grid),
        PyAStar2d(grid, core=False),
        PyAStar2d(grid, core=True),
    ]


def pick(scenarios: list[pb.Scenario], n: int) -> list[pb.Scenario]:
    """``n`` scenarios evenly spread over the file sorted by optimal length (deterministic)."""
    ordered = sorted(scenarios, key=lambda s: (s.optimal_length, s.index))
    n = min(n, len(ordered))
    return [ordered[int((i + 0.5) * len(ordered) / n)] for i in range(n)]


def check_lengths(cs: list[Contender], lengths: dict, cuts: dict, sc: pb.Scenario) -> None:
    """Same-rule contenders agree with the astar kernel, which matches the MovingAI optimum."""
    ours = lengths["astar kernel"][-1]
    assert abs(ours - sc.optimal_length) <= OPTIMUM_RTOL * sc.optimal_length + 1e-6, (
        f"astar kernel length {ours} != MovingAI optimum {sc.optimal_length} "
        f"(scenario {sc.index})")
    for c in cs:
        if c.same_rule:
            assert cuts[c.name] == 0, f"{c.name} cut a corner (scenario {sc.index})"
            assert abs(lengths[c.name][-1] - ours) < SAME_RULE_ATOL, (
                f"{c.name}: length {lengths[c.name][-1]}, astar kernel {ours} "
                f"(scenario {sc.index})")


def measure(grid: pb.Grid, scenarios: list[pb.Scenario], repeats: int) -> dict:
    """Per contender: per-scenario median seconds and octile path lengths; checks lengths."""
    cs = contenders(grid)
    order = random.Random(0)  # a fresh contender order each round, the same in every run
    for c in cs:  # warm-up: JIT, caches, and each contender's first-call costs
        c.prepare(scenarios[0])()
    times = {c.name: [] for c in cs}
    lengths = {c.name: [] for c in cs}
    cuts = {c.name: 0 for c in cs}
    expansions = {c.name: [] for c in cs if isinstance(c, PathbenchKernel)}
    faults = {c.name: 0 for c in cs}  # minor page faults (fresh memory touched) in the calls
    for sc in scenarios:
        rounds = {c.name: [] for c in cs}
        results = {}
        gc.collect()
        gc.disable()
        try:
            for _ in range(repeats):
                for c in order.sample(cs, len(cs)):
                    c.prepare(sc)()  # untimed: caches hold this contender's own data
                    call = c.prepare(sc)
                    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
                    t0 = time.perf_counter()
                    results[c.name] = call()
                    rounds[c.name].append(time.perf_counter() - t0)
                    faults[c.name] += resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0
        finally:
            gc.enable()
        for c in cs:
            cells = c.cells(results[c.name])
            times[c.name].append(statistics.median(rounds[c.name]))
            lengths[c.name].append(octile_length(cells))
            cuts[c.name] += corner_cuts(grid.occupancy, cells) > 0
            if c.name in expansions:
                expansions[c.name].append(results[c.name][1])
        check_lengths(cs, lengths, cuts, sc)
    pf = next(c for c in cs if isinstance(c, PythonPathfinding))
    return {"times": times, "lengths": lengths, "cuts": cuts, "names": [c.name for c in cs],
            "same_rule": {c.name: c.same_rule for c in cs}, "expansions": expansions,
            "pf_cleanup": statistics.median(pf.cleanup_seconds),
            "faults": {k: v / (repeats * len(scenarios)) for k, v in faults.items()}}


def cpu_name() -> str:
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return platform.processor() or "unknown"
    names = [ln.split(":", 1)[1].strip() for ln in lines if ln.startswith("model name")]
    return f"{names[0]} x {len(names)}" if names else "unknown"


def versions() -> str:
    pkgs = ("pathbench", "numpy", "numba", "pathfinding", "pyastar2d")
    found = ", ".join(f"{p} {metadata.version(p)}" for p in pkgs)
    return f"Python {platform.python_version()}, {found}"


def report(name: str, scenarios: list[pb.Scenario], m: dict) -> list[str]:
    """Markdown rows for one map: median time, ratio of medians to astar plan(), lengths."""
    med = {k: statistics.median(v) for k, v in m["times"].items()}
    ref = m["names"][0]
    per_query = {k: statistics.median(np.array(v) / np.array(m["times"][ref]))
                 for k, v in m["times"].items()}
    ours = np.array(m["lengths"]["astar kernel"])
    rows = []
    for k in m["names"]:
        rel = np.array(m["lengths"][k]) / ours
        if m["same_rule"][k]:
            note = "= astar (all)"
        else:
            note = (f"median {statistics.median(rel):.3f}x, max {rel.max():.3f}x astar; "
                    f"cuts corners in {m['cuts'][k]}/{len(scenarios)}")
        rows.append(f"| {name} | {k} | {1e3 * med[k]:.3f} | {med[k] / med[ref]:.2f} | "
                    f"{per_query[k]:.2f} | {m['faults'][k]:.0f} | {note} |")
    return rows


def notes(all_m: dict[str, dict]) -> list[str]:
    """Median expansions of our kernels, and python-pathfinding's untimed per-query reset."""
    rows = []
    for mname, m in all_m.items():
        exp = ", ".join(f"{k.split()[0]} {statistics.median(v):.0f}"
                        for k, v in m["expansions"].items() if k.endswith(" kernel"))
        rate = statistics.median(np.array(m["expansions"]["astar kernel"])
                                 / np.array(m["times"]["astar kernel"])) / 1e6
        rows.append(f"- {mname}: median expansions {exp}; astar kernel {rate:.1f} M "
                    f"expansions/s (median over queries); python-pathfinding Grid.cleanup() "
                    f"between queries (not in its time above) {1e3 * m['pf_cleanup']:.2f} ms")
    return rows


def targets(all_m: dict[str, dict]) -> list[str]:
    """The issue's three targets, judged on the ratio of medians per map."""
    rows = []

    def med(mname: str, k: str) -> float:
        return statistics.median(all_m[mname]["times"][k])

    for mname in all_m:
        pf = med(mname, "python-pathfinding A*") / med(mname, "pathbench astar plan()")
        pfk = med(mname, "python-pathfinding A*") / med(mname, "astar kernel")
        rows.append(f"| astar >= 30x faster than python-pathfinding | {mname} | plan() {pf:.1f}x, "
                    f"kernel {pfk:.1f}x | {'met' if pf >= 30 else 'NOT met'} |")
    for mname in all_m:
        pa = med(mname, "pathbench astar plan()") / med(mname, "pyastar2d astar_path")
        pak = med(mname, "astar kernel") / med(mname, "pyastar2d C core")
        rows.append(f"| astar within 1.2x of pyastar2d | {mname} | plan()/astar_path {pa:.2f}x, "
                    f"kernel/C core {pak:.2f}x | {'met' if pa <= 1.2 else 'NOT met'} |")
    for mname in all_m:
        j = med(mname, "pathbench astar plan()") / med(mname, "pathbench jps plan()")
        jk = med(mname, "astar kernel") / med(mname, "jps kernel")
        jc = med(mname, "astar call") / med(mname, "jps call")
        verdict = "met" if min(j, jc) >= 3 else ("call only" if jc >= 3 else "NOT met")
        rows.append(f"| jps >= 3x faster than astar | {mname} | plan() {j:.1f}x, "
                    f"call {jc:.1f}x, kernel {jk:.1f}x | {verdict} |")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenarios", type=int, default=30, help="scenarios per map")
    ap.add_argument("--repeats", type=int, default=7, help="rounds per scenario (median)")
    ap.add_argument("--maps", nargs="+", default=list(MAPS), choices=list(MAPS))
    args = ap.parse_args()

    print(f"Date {datetime.date.today()}; CPU {cpu_name()}; {versions()}")
    print(f"{args.scenarios} scenarios per map, {args.repeats} interleaved rounds each\n")
    print("| map | contender | median ms | x astar plan() (ratio of medians) | "
          "median per-query ratio | page faults per call | octile path length |")
    print("|---|---|---:|---:|---:|---:|---|")
    all_m = {}
    for name in args.maps:
        grid = pb.load_map(DATA / f"{name}.map")
        scenarios = pick(pb.load_scenarios(DATA / MAPS[name], grid), args.scenarios)
        all_m[name] = measure(grid, scenarios, args.repeats)
        print("\n".join(report(name, scenarios, all_m[name])), flush=True)
    print("\n| target | map | measured | verdict |\n|---|---|---|---|")
    print("\n".join(targets(all_m)))
    print()
    print("\n".join(notes(all_m)))


if __name__ == "__main__":
    main()
