"""plan()'s fixed cost piece by piece, and astar plan() against pyastar2d astar_path, in one
process on thread CPU time; with ``--before REV`` the pathbench package of git revision REV
runs alongside (imported as ``pathbench_before``), so before and after share the load.

On demand, not part of the tests (results: docs/benchmarks.md, "plan()'s fixed cost").

Pieces, on one query per map (the ``--query``-th of 12 spread over the scenario file sorted
by optimal length, as in "A* and JPS kernels: follow-up"), start and goal the scenario's
arrays:

    check_point x2        grid.check_point of start and goal
    validate_and_measure  the validator on astar's path, as plan() calls it
    first_bad_segment     its segment test alone (the compiled call)
    polyline_length       its length alone (the compiled call)
    astar _plan           search, path building and PlanResult: no checks, no validator
    PlanResult            the result of a successful plan
    astar / jps plan()    the public call

Ratio: astar plan() and pyastar2d astar_path (float32 weights: 1 free, inf blocked; the
bench_grid_search contender) on ``--scenarios`` queries spread by length; the ratio of the
medians over queries, as bench_grid_search reports it, but on CPU time.

A contender's time on a query is the median over ``--rounds`` rounds of a batch of
``--batch`` calls (time.thread_time_ns, garbage collector off) after one untimed call; each
round times every contender once, in an order shuffled per round (seeded).

    NUMBA_CACHE_DIR=.numba_cache python benchmarks/bench_plan_overhead.py [--before b185153]
        [--maps arena random-64-64-20] [--rounds 11] [--batch 2000]
"""

from __future__ import annotations

import argparse
import datetime
import gc
import importlib
import io
import os
import random
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np
import pyastar2d

import pathbench as pb

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "movingai"
MAPS = {"arena": "arena.map.scen", "random-64-64-20": "random-64-64-20-random-1.scen",
        "warehouse-10-20-10-2-1": "warehouse-10-20-10-2-1-random-1.scen",
        "den520d": "den520d.map.scen"}


def load_before(rev: str) -> ModuleType:
    """The pathbench package of ``rev`` with its imports of itself renamed
    ``pathbench_before``: a second, independent package. Extracted (git archive) once per
    commit into the temporary directory, file times kept, so numba's cache serves later runs."""
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", rev], check=True,
                            capture_output=True, text=True).stdout.strip()
    root = Path(tempfile.gettempdir()) / f"pathbench_before_{commit}"
    package = root / "pathbench_before"
    if not package.is_dir():
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "pathbench"],
                             check=True, capture_output=True).stdout
        tarfile.open(fileobj=io.BytesIO(tar)).extractall(root, filter="data")
        for f in (root / "pathbench").rglob("*.py"):
            stat = f.stat()
            src = re.sub(r"\b(import|from) pathbench\b", r"\1 pathbench_before", f.read_text())
            f.write_text(re.sub(r"\bpathbench(?=\.[a-z_])", "pathbench_before", src))
            os.utime(f, ns=(stat.st_atime_ns, stat.st_mtime_ns))
        (root / "pathbench").rename(package)
    sys.path.insert(0, str(root))
    return importlib.import_module("pathbench_before")


def pick(scenarios: list, n: int) -> list:
    """``n`` scenarios evenly spread over the file sorted by optimal length."""
    ordered = sorted(scenarios, key=lambda s: (s.optimal_length, s.index))
    n = min(n, len(ordered))
    return [ordered[int((i + 0.5) * len(ordered) / n)] for i in range(n)]


def pieces(pkg: ModuleType, name: str, query: int) -> tuple[dict[str, Callable], int]:
    """The pieces above for ``pkg`` (pathbench or pathbench_before), and the path's length."""
    validation = importlib.import_module(f"{pkg.__name__}.validation")
    los = importlib.import_module(f"{pkg.__name__}.kernels.line_of_sight")
    polyline = importlib.import_module(f"{pkg.__name__}.kernels.polyline")
    grid = pkg.load_map(DATA / f"{name}.map")
    sc = pick(pkg.load_scenarios(DATA / MAPS[name], grid), 12)[query - 1]
    astar, jps = pkg.make("astar"), pkg.make("jps")
    astar.warmup()
    jps.warmup()
    start, goal = sc.start, sc.goal
    s, g = grid.check_point(start, "start"), grid.check_point(goal, "goal")
    res = astar.plan(grid, start, goal)
    path, occ, n = res.path, grid.occupancy, res.expansions
    return {
        "check_point x2": lambda: (grid.check_point(start, "start"),
                                   grid.check_point(goal, "goal")),
        "validate_and_measure": lambda: validation.validate_and_measure(grid, path, s, g),
        "first_bad_segment": lambda: los.first_bad_segment(occ, path),
        "polyline_length": lambda: polyline.polyline_length(path),
        "astar _plan": lambda: astar._plan(grid, s, g, None),
        "PlanResult": lambda: pkg.PlanResult(True, path, expansions=n),
        "astar plan()": lambda: astar.plan(grid, start, goal),
        "jps plan()": lambda: jps.plan(grid, start, goal),
    }, len(path)


def timed(calls: dict[str, Callable], rounds: int, batch: int,
          order: random.Random) -> dict[str, float]:
    """Median seconds per call of each contender (see the module docstring)."""
    times: dict[str, list[float]] = {k: [] for k in calls}
    gc.collect()
    gc.disable()
    try:
        for _ in range(rounds):
            for k in order.sample(list(calls), len(calls)):
                f = calls[k]
                f()
                t0 = time.thread_time_ns()
                for _ in range(batch):
                    f()
                times[k].append((time.thread_time_ns() - t0) / batch / 1e9)
    finally:
        gc.enable()
    return {k: statistics.median(v) for k, v in times.items()}


def versions(args: argparse.Namespace) -> dict[str, ModuleType]:
    out = {"now": pb}
    if args.before:
        out = {args.before: load_before(args.before), **out}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", help="git revision whose pathbench to time alongside")
    ap.add_argument("--maps", nargs="+", default=list(MAPS), choices=list(MAPS))
    ap.add_argument("--query", type=int, default=7, help="which of 12 queries (pieces)")
    ap.add_argument("--scenarios", type=int, default=30, help="queries per map (ratio)")
    ap.add_argument("--rounds", type=int, default=11)
    ap.add_argument("--batch", type=int, default=2000, help="calls per timing (pieces)")
    args = ap.parse_args()
    pkgs = versions(args)
    order = random.Random(0)
    print(f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, load "
          f"{os.getloadavg()[0]:.1f}; us per call, thread CPU time\n")
    for name in args.maps:
        calls, lengths = {}, set()
        for tag, pkg in pkgs.items():
            mine, npts = pieces(pkg, name, args.query)
            calls.update({(k, tag): f for k, f in mine.items()})
            lengths.add(npts)
        assert len(lengths) == 1, f"{name}: the versions' paths differ"
        t = timed(calls, args.rounds, args.batch, order)
        print(f"{name}, query {args.query} of 12 ({lengths.pop()}-point path)\n")
        print("| piece | " + " | ".join(pkgs) + (" | now / before |" if args.before else " |"))
        print("|---|" + "---:|" * (len(pkgs) + bool(args.before)))
        for k in dict.fromkeys(k for k, _ in calls):
            row = [1e6 * t[(k, tag)] for tag in pkgs]
            ratio = f" | {row[1] / row[0]:.2f}" if args.before else ""
            print(f"| {k} | " + " | ".join(f"{v:.2f}" for v in row) + ratio + " |")
        print()
    for name in args.maps:
        grid = pb.load_map(DATA / f"{name}.map")
        weights = np.where(grid.occupancy, np.inf, 1.0).astype(np.float32)
        planners = {tag: (pkg.make("astar"), pkg.load_map(DATA / f"{name}.map"))
                    for tag, pkg in pkgs.items()}
        per_query: dict[str, list[float]] = {}
        for sc in pick(pb.load_scenarios(DATA / MAPS[name], grid), args.scenarios):
            (sx, sy), (gx, gy) = sc.start_cell, sc.goal_cell
            calls = {f"astar plan() {tag}": (lambda p=p, gr=gr, s=sc.start, g=sc.goal:
                                             p.plan(gr, s, g))
                     for tag, (p, gr) in planners.items()}
            calls["pyastar2d astar_path"] = lambda w=weights, s=(sy, sx), g=(gy, gx): (
                pyastar2d.astar_path(w, s, g, allow_diagonal=True))
            for k, v in timed(calls, args.rounds, max(1, args.batch // 100), order).items():
                per_query.setdefault(k, []).append(v)
        med = {k: statistics.median(v) for k, v in per_query.items()}
        py = med.pop("pyastar2d astar_path")
        print(f"- {name}: pyastar2d astar_path {1e6 * py:.1f} us; " + "; ".join(
            f"{k} {1e6 * v:.1f} us = {v / py:.2f}x" for k, v in med.items()))


if __name__ == "__main__":
    main()
