"""The reference optima of a job's queries: through the on-disk cache (``pathbench.cache``),
each computed once, the missing ones in parallel.

``optimal_length`` is the published optimum when the env has one (MovingAI), else
``reference.octile_optimum``; ``optimal_anyangle`` is ``reference.anyangle_optimum`` on
maps of at most ``runner.anyangle_max_cells`` cells and NaN ("not computed") on larger
ones or with ``runner.anyangle_reference: false``; the job manifest names the reason
(``anyangle_status``). A resume, or another job on the same env, reads them back instead
of computing them again; jobs that miss the same entries at once take turns, so each is
computed by one of them.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from pathbench import cache
from pathbench.grid import Grid

ANYANGLE_MAX_CELLS = 128 * 128  # the default of runner.anyangle_max_cells
COMPUTED = "computed"
# The modules whose code decides the optima: an edit to any of them gives new cache keys.
_CODE = ("pathbench.reference", "pathbench.geometry", "pathbench.grid",
         "pathbench.kernels.astar", "pathbench.kernels.heap", "pathbench.kernels.octile",
         "pathbench.kernels.open_list", "pathbench.planners.grid_search",
         "pathbench.kernels.visibility",
         "pathbench.kernels.line_of_sight", "pathbench.kernels.theta_star")


def anyangle_status(grid: Grid, compute_anyangle: bool, max_cells: int) -> str:
    """``computed``, or why a query on ``grid`` has no any-angle optimum (NaN)."""
    if not compute_anyangle:
        return "not computed: runner.anyangle_reference is false"
    cells = grid.width * grid.height
    if cells > max_cells:
        return (f"not computed: the map has {cells} cells, more than "
                f"runner.anyangle_max_cells = {max_cells}")
    return COMPUTED


def configured_status(grid: Grid, config: Mapping[str, Any]) -> str:
    """``anyangle_status`` under a resolved job config's ``runner`` block."""
    runner = config.get("runner") or {}
    return anyangle_status(grid, bool(runner.get("anyangle_reference", True)),
                           int(runner.get("anyangle_max_cells", ANYANGLE_MAX_CELLS)))


_map_digests: weakref.WeakKeyDictionary[Grid, str] = weakref.WeakKeyDictionary()


def map_digest(grid: Grid) -> str:
    """Hash of a grid's cells, once per Grid object (a map with 1000 queries is hashed once)."""
    if grid not in _map_digests:
        _map_digests[grid] = cache.content_key("cells", "", occupancy=grid.occupancy)
    return _map_digests[grid]


def reference_key(kind: str, grid: Grid, start: Any, goal: Any) -> str:
    """Cache key of the ``kind`` ("octile" or "anyangle") optimum of a query: the map's
    cells, the exact start and goal, and the reference code."""
    return cache.content_key(kind, cache.code_version(*_CODE), cells=map_digest(grid),
                             start=np.asarray(start, np.float64),
                             goal=np.asarray(goal, np.float64))


def _compute(grid: Grid, start: Any, goal: Any, anyangle: bool) -> tuple[float, float]:
    from pathbench.reference import anyangle_optimum, octile_optimum

    octile = octile_optimum(grid, start, goal)
    if not anyangle:
        return octile, math.nan
    return octile, float(anyangle_optimum(grid, start, goal, octile=octile))


def query_optima(queries: Sequence[Any], compute_anyangle: bool = True,
                 max_cells: int = ANYANGLE_MAX_CELLS, n_jobs: int = 1
                 ) -> list[tuple[float, float]]:
    """(octile optimum, any-angle optimum) of each query (``envs.Query``), in order.

    Entries found in the cache are read; the rest are computed on ``n_jobs`` threads (the
    visibility search runs without the GIL) and stored. With a cache folder, prints one
    line saying how many were computed and how many read, when any were needed.
    """
    keys = [(None if q.optimal_length is not None
             else reference_key("octile", q.grid, q.start, q.goal),
             None if anyangle_status(q.grid, compute_anyangle, max_cells) != COMPUTED
             else reference_key("anyangle", q.grid, q.start, q.goal)) for q in queries]
    wanted = {key: kind for pair in keys
              for key, kind in zip(pair, ("octile", "anyangle"), strict=True) if key is not None}
    values = _load(wanted)
    computed = 0
    if len(values) < len(wanted):
        # one lock for the folder's optima: a job missing any entry waits for the one
        # computing, then reads what it stored (a lock per missing set let a job that
        # started after some entries were stored compute the rest a second time)
        with cache.locked("optima"):
            values.update(_load({k: kind for k, kind in wanted.items() if k not in values}))
            computed = _fill(queries, keys, values, n_jobs)
    if wanted and cache.directory() is not None:
        print(f"reference optima: {computed} computed, {len(wanted) - computed} read from the "
              f"cache ({cache.directory()})")
    return [(float(q.optimal_length) if octile is None else values[octile],
             math.nan if anyangle is None else values[anyangle])
            for q, (octile, anyangle) in zip(queries, keys, strict=True)]


def _load(wanted: Mapping[str, str]) -> dict[str, float]:
    """The stored values of the ``wanted`` keys (key -> kind) that the cache holds."""
    values = {}
    for key, kind in wanted.items():
        stored = cache.load(kind, key)
        if stored is not None:
            values[key] = float(stored["value"])
    return values


def _fill(queries: Sequence[Any], keys: Sequence[tuple[str | None, str | None]],
          values: dict[str, float], n_jobs: int) -> int:
    """Compute the optima whose key is not in ``values``, store and add them; returns how
    many entries were computed."""
    todo = [i for i, pair in enumerate(keys)
            if any(k is not None and k not in values for k in pair)]

    def one(i: int) -> tuple[float, float]:
        q = queries[i]
        return _compute(q.grid, q.start, q.goal, keys[i][1] is not None)

    computed = 0
    with ThreadPoolExecutor(max_workers=max(1, min(n_jobs, len(todo)))) as pool:
        for i, results in zip(todo, pool.map(one, todo), strict=True):
            for kind, key, value in zip(("octile", "anyangle"), keys[i], results, strict=True):
                if key is not None and key not in values:
                    cache.store(kind, key, {"value": np.array(value)})
                    values[key] = value
                    computed += 1
    return computed
