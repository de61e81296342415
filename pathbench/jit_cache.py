"""Which numba kernels are compiled and cached already, and the notice of a first run.

Every kernel is ``@njit(cache=True)``: the first run on a machine (or after an upgrade)
compiles them, which takes far longer than the planning itself; later runs load them from
numba's cache. ``compile_notice`` says so before the first compile, with an estimate from
``SECONDS_PER_KERNEL`` (measured by benchmarks/bench_compile.py, docs/benchmarks.md).
``warm`` compiles the planners' kernels ahead, in a process per core (the test session does
on a cold cache).
"""

from __future__ import annotations

import importlib
import os
import pkgutil
import subprocess
import sys
from collections.abc import Sequence
from typing import Any

# Wall seconds per kernel compiled, cold cache minus warm cache, on the project's 2-core
# machine at load ~1 (benchmarks/bench_compile.py: pathbench planner=all env=env1
# runner.trials=1, 52 kernels compiled, cold 48.6-49.2 s, warm 18.7-19.3 s; docs/benchmarks.md).
# A loaded machine takes several times longer (3.7 s per kernel at load ~8).
SECONDS_PER_KERNEL = 0.6


def kernels() -> list[Any]:
    """Every numba dispatcher defined in pathbench.kernels."""
    from numba.core.registry import CPUDispatcher

    import pathbench.kernels as package

    out = []
    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        out += [v for v in vars(module).values()
                if isinstance(v, CPUDispatcher) and v.__module__ == module.__name__]
    return out


def is_cached(kernel: Any) -> bool:
    """numba's cache holds a compiled version of ``kernel`` (its index file exists); True
    where this numba does not say where its cache is (no notice rather than a wrong one)."""
    try:
        return os.path.exists(kernel._cache._cache_file._index_path)
    except AttributeError:  # numba's cache internals changed
        return True


def compile_notice() -> str | None:
    """``compiling kernels (first run only, up to about N s) ...`` while numba's cache is
    mostly cold: more kernels uncached than cached (a first run, a fresh NUMBA_CACHE_DIR,
    an upgrade). Some kernels are never called by the planners one uses (optional steps),
    so "any uncached" would say it on every run; which ones a run calls is known only as it
    runs, so the estimate counts every uncached kernel (an upper bound)."""
    everything = kernels()
    missing = [k for k in everything if not is_cached(k)]
    if 2 * len(missing) <= len(everything):
        return None
    seconds = len(missing) * SECONDS_PER_KERNEL
    return (f"compiling kernels (first run only, up to about {seconds:.0f} s): "
            f"{len(missing)} numba kernels are not in the cache yet; later runs load them")


_WARM = ("import sys; from pathbench.jit_cache import warm_here; "
         "warm_here(sys.argv[2:], shared=sys.argv[1] == 'shared')")


def warm(planners: Sequence[str], jobs: int) -> None:
    """Compile the kernels of ``planners`` into numba's cache in ``jobs`` fresh processes
    side by side, each its share (``warm_here``; the first also the shared ones): a cold
    cache then costs its compiles once, spread over the cores, instead of in whichever
    process meets each kernel first (every worker of a pool at the same time).
    RuntimeError naming the share when one fails."""
    shares = [list(planners[i::jobs]) for i in range(max(1, jobs))]
    shares = [shares[0], *(share for share in shares[1:] if share)]
    procs = [subprocess.Popen([sys.executable, "-c", _WARM, "shared" if i == 0 else "own",
                               *share], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True) for i, share in enumerate(shares)]
    for share, proc in zip(shares, procs, strict=True):
        _, err = proc.communicate()
        if proc.returncode:
            tail = " ".join(err.strip().splitlines()[-1:])
            raise RuntimeError(f"warming the kernels of {share} failed: {tail}")


def warm_here(planners: Sequence[str], shared: bool = True) -> None:
    """Compile in this process what a trial of each of ``planners`` runs: its warm-up query
    (search, validation) and the metrics of a path; ``shared``: also the reference optima
    and the dynamic world's kernels, which every job runs whatever its planner."""
    import numpy as np

    import pathbench as pb
    from pathbench.metrics import compute_metrics

    grid = pb.Grid(np.zeros((4, 4), dtype=bool), id="warmup")
    for name in planners:
        pb.make(name).warmup()
    compute_metrics(grid, np.array([[0.5, 0.5], [3.5, 2.5]]))
    if shared:
        from pathbench.dynamic.travel import warm_kernels
        from pathbench.reference import anyangle_optimum, octile_optimum

        octile_optimum(grid, (0.5, 0.5), (3.5, 2.5))
        anyangle_optimum(grid, (0.5, 0.5), (3.5, 2.5))
        warm_kernels()
