"""Which numba kernels are compiled and cached already, and the notice of a first run.

Every kernel is ``@njit(cache=True)``: the first run on a machine (or after an upgrade)
compiles them, which takes far longer than the planning itself; later runs load them from
numba's cache. ``compile_notice`` says so before the first compile, with an estimate from
``SECONDS_PER_KERNEL`` (measured by benchmarks/bench_compile.py, docs/benchmarks.md).
"""

from __future__ import annotations

import importlib
import os
import pkgutil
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
