"""What a job pays for reference optima and generated maps, before and after the cache.

    PYTHONPATH=. python benchmarks/bench_reference.py [--scenarios 1000] [--jobs 1 2]
        [--repeats 3] [--map-side 2048] [--query-sides 128 256 512]   (0 / nothing: skip a part)

1. The any-angle optima of MovingAI random-64-64-20 (random-1.scen, the first N
   scenarios; the octile ones are published): "before" is the unpruned visibility search
   (every corner tried from every expanded vertex, no bound: the search before this
   change), serial, paid by every job and every resume; "cold" is ``optima.query_optima``
   into an empty cache on J threads (the bounded, bucketed search); "warm" reads them back
   (a resume, or another job on the same env).
2. One generated map (uniform_random, side S, density 0.2) as a worker gets it, each in a
   fresh process: drawn (before: every worker drew it) and read from the cache (after);
   wall time and the process's peak RSS, next to the RSS of the imports alone.
3. One query on a generated map per side: the any-angle search, unpruned against bounded
   (CPU seconds; the unpruned one takes minutes at 512, so choose the sides).

Medians of ``--repeats`` runs.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "movingai"


def reference_optima(n: int, jobs: list[int], repeats: int) -> None:
    import pathbench as pb
    from pathbench import cache
    from pathbench.envs import Query
    from pathbench.optima import query_optima
    from pathbench.reference import unpruned_anyangle

    grid = pb.load_map(DATA / "random-64-64-20.map")
    scen = pb.load_scenarios(DATA / "random-64-64-20-random-1.scen", grid)[:n]
    queries = [Query(s.index, grid, s.start, s.goal, s.bucket, s.optimal_length) for s in scen]
    unpruned_anyangle(grid, scen[0].start, scen[0].goal)  # compile
    with contextlib.redirect_stdout(io.StringIO()):
        query_optima(queries[:1])  # compile
    before = []
    for _ in range(repeats):
        with _Clock(before):
            expected = [unpruned_anyangle(grid, q.start, q.goal) for q in queries]
    print(f"\nany-angle optima, random-64-64-20 x {n} scenarios "
          f"(wall / CPU s of this process, median of {repeats})")
    print(f"  before (unpruned, serial; every job, every resume): {_median(before)}")
    for j in jobs:
        cold: list[tuple[float, float]] = []
        warm: list[tuple[float, float]] = []
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as tmp:
                os.environ[cache.ENV_VAR] = tmp
                with contextlib.redirect_stdout(io.StringIO()):  # its one-line summary
                    with _Clock(cold):
                        got = query_optima(queries, n_jobs=j)
                    with _Clock(warm):
                        again = query_optima(queries, n_jobs=j)
        worst = max(abs(a - e) for (_, a), e in zip(got, expected, strict=True))
        assert again == got and worst < 1e-9, worst
        print(f"  after, {j} thread(s): cold {_median(cold)}   warm {_median(warm)}   "
              f"(max |after - before| = {worst:.1e})")


class _Clock:
    """Appends (wall, CPU) seconds of the ``with`` block to a list."""

    def __init__(self, into: list[tuple[float, float]]):
        self.into = into

    def __enter__(self) -> None:
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def __exit__(self, *exc: object) -> None:
        self.into.append((time.perf_counter() - self.wall, time.process_time() - self.cpu))


def _median(runs: list[tuple[float, float]]) -> str:
    wall, cpu = (statistics.median(r[i] for r in runs) for i in range(2))
    return f"{wall:7.3f} / {cpu:7.3f}"


_CHILD = """
import resource, sys, time
from pathbench.maps.generators import generate, generate_cached
from pathbench.reference import unpruned_anyangle
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.perf_counter()
fn = generate_cached if sys.argv[1] == "cached" else generate
m = fn("uniform_random", width=int(sys.argv[2]), height=int(sys.argv[2]), density=0.2, seed=0)
print(time.perf_counter() - t, base, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def generated_map(side: int, repeats: int) -> None:
    from pathbench import cache

    def child(mode: str, folder: str) -> tuple[float, float, float]:
        env = {**os.environ, cache.ENV_VAR: folder}
        out = subprocess.run([sys.executable, "-c", _CHILD, mode, str(side)], env=env,
                             capture_output=True, text=True, check=True).stdout.split()
        seconds, base, peak = (float(v) for v in out)
        return seconds, base / 1024, peak / 1024

    with tempfile.TemporaryDirectory() as tmp:
        child("cached", tmp)  # the parent's one draw fills the cache
        rows = {mode: [child(mode, tmp) for _ in range(repeats)] for mode in ("draw", "cached")}
    print(f"\na {side} x {side} generated map in a fresh worker process (median of {repeats})")
    for mode, label in (("draw", "before: drawn"), ("cached", "after: read from the cache")):
        s, base, peak = (statistics.median(r[i] for r in rows[mode]) for i in range(3))
        print(f"  {label:28s} {s:7.3f} s   peak RSS {peak:7.0f} MB (imports alone {base:.0f} MB)")


def single_queries(sides: list[int]) -> None:
    from pathbench.maps.generators import generate
    from pathbench.reference import anyangle_optimum, unpruned_anyangle

    if not sides:
        return
    print("\none any-angle query on uniform_random(side, 0.2, seed 0) (CPU s)")
    for side in sides:
        m = generate("uniform_random", width=side, height=side, density=0.2, seed=0)
        t = time.process_time()
        new = anyangle_optimum(m.grid, m.start, m.goal)
        after = time.process_time() - t
        t = time.process_time()
        old = unpruned_anyangle(m.grid, m.start, m.goal)
        before = time.process_time() - t
        assert abs(new - old) < 1e-9, (new, old)
        print(f"  {side:5d}^2: before {before:8.2f}   after {after:8.2f}   "
              f"({before / after:.1f}x)  length {new:.6f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenarios", type=int, default=1000, help="0: skip part 1")
    parser.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--map-side", type=int, default=2048, help="0: skip part 2")
    parser.add_argument("--query-sides", type=int, nargs="*", default=[128, 256])
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}, "
          f"max RSS so far {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024} MB")
    if args.scenarios:
        reference_optima(args.scenarios, args.jobs, args.repeats)
    if args.map_side:
        generated_map(args.map_side, args.repeats)
    single_queries(args.query_sides)


if __name__ == "__main__":
    main()
