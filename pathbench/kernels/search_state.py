"""One buffer for a grid search's per-cell state, its result path and its open list.

A compiled call unboxes every array argument it is given (~0.15 µs each) and boxes every
array it returns (~1 µs); searches on small maps take a few µs. So a grid workspace keeps
``g``, ``parent``, ``mark``, a path's worth of points and the heap as contiguous views of
one int64 buffer: a kernel takes the buffer and makes the same views (``state_views``),
and can leave its path in ``path`` rows for the caller to copy instead of returning it.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def search_state(n: int, heap_rows: int) -> np.ndarray:
    """A zeroed buffer for a search over ``n`` vertices whose open list starts with room
    for ``heap_rows`` entries (``mark`` must start at zero; see ``grid_search.StampedMarks``)."""
    return np.zeros(2 * n + 2 * (n + 2) + 3 * heap_rows, np.int64)


@nb.njit(cache=True, inline="always")
def state_views(state: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                     np.ndarray, np.ndarray]:
    """``g`` (float64, n), ``parent`` and ``mark`` (int32, n), ``path`` (float64, n + 2 rows
    of x, y: room for start, every other vertex and goal) and ``heap`` (int64 rows of 3, as
    ``heap.entry_heap``), all views of ``search_state(n, ...)``."""
    g = state[:n].view(np.float64)
    links = state[n:2 * n].view(np.int32)
    path = state[2 * n:4 * n + 4].view(np.float64).reshape(n + 2, 2)
    return g, links[:n], links[n:], path, state[4 * n + 4:].reshape(-1, 3)
