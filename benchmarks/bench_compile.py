"""How long the first run's numba compilation takes, per kernel (on demand, not a test).

Runs one ``pathbench`` command twice in fresh processes: first with an empty numba cache
(every kernel it uses is compiled), then with the cache the first run left (every kernel
is loaded). Seconds per kernel = (cold wall time - warm wall time) / kernels compiled; that
is pathbench.jit_cache.SECONDS_PER_KERNEL, the estimate of the first-run notice.

    python benchmarks/bench_compile.py [--repeats 3] [ARGS ...]
    (default ARGS: planner=all env=env1 runner.trials=1)
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

DEFAULT = ["planner=all", "env=env1", "runner.trials=1", "runner.progress=false"]
COUNT = ("from pathbench.jit_cache import kernels, is_cached; "
         "print(sum(map(is_cached, kernels())))")


def _run(args: list[str], cache: str, out: str) -> float:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pathbench", *args, f"hydra.sweep.dir={out}",
                    f"hydra.run.dir={out}"], env=env, check=True, capture_output=True)
    return time.perf_counter() - start


def _cached(cache: str) -> int:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache}
    res = subprocess.run([sys.executable, "-c", COUNT], env=env, check=True,
                         capture_output=True, text=True)
    return int(res.stdout.strip())


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("args", nargs="*", default=DEFAULT)
    a = p.parse_args()
    per_kernel = []
    for r in range(a.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            cache = os.path.join(tmp, "numba")
            cold = _run(a.args, cache, os.path.join(tmp, "cold"))
            n = _cached(cache)
            warm = _run(a.args, cache, os.path.join(tmp, "warm"))
            per_kernel.append((cold - warm) / max(n, 1))
            print(f"run {r}: cold {cold:.1f} s, warm {warm:.1f} s, {n} kernels compiled, "
                  f"{per_kernel[-1]:.2f} s per kernel", flush=True)
    print(f"median seconds per kernel: {statistics.median(per_kernel):.2f}")


if __name__ == "__main__":
    main()
