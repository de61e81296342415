"""One buffer for a grid search's per-cell state, its result path and its open list.

A compiled call unboxes every array argument it is given (~0.06-0.15 µs each) and boxes
every array it returns (~1 µs); searches on small maps take a few µs. So a grid workspace
keeps ``g``, ``parent``, ``mark``, a path's worth of points and the heap as contiguous
views of one int64 buffer: a kernel takes the buffer and makes the same views, and can
leave its path in ``path`` rows for the caller to copy instead of returning it. Inside a
kernel, ``borrowed_views`` makes them without reference counting (numba's views of an
array each take and drop a reference, atomically, and keep the compiler from holding
their pointers in registers: 0.15-0.4 µs per JPS call).
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.core import cgutils, types
from numba.extending import intrinsic

# Searches mark vertices with int32 stamps (``grid_search.StampedMarks``): stamp s for
# reached, s + 1 for closed. Past this, the marks are cleared and the stamps start again.
MAX_STAMP = 2**31 - 2


@nb.njit(cache=True)
def search_state(n: int, heap_rows: int) -> np.ndarray:
    """A zeroed buffer for a search over ``n`` vertices whose open list starts with room
    for ``heap_rows`` entries (``mark`` must start at zero; see ``grid_search.StampedMarks``)."""
    return np.zeros(4 * n + 4 + 3 * heap_rows, np.int64)


@nb.njit(cache=True, inline="always")
def _offsets(n: int, size: int) -> tuple[int, int, int, int]:
    """Where ``parent``/``mark``, ``path`` and ``heap`` start (``g`` at 0), in int64 words,
    and the heap's rows, in a buffer of ``size`` words for ``n`` vertices."""
    return n, 2 * n, 4 * n + 4, (size - 4 * n - 4) // 3


@nb.njit(cache=True, inline="always")
def state_views(state: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                     np.ndarray, np.ndarray]:
    """``g`` (float64, n), ``parent`` and ``mark`` (int32, n), ``path`` (float64, n + 2 rows
    of x, y: room for start, every other vertex and goal) and ``heap`` (int64 rows of 3, as
    ``heap.entry_heap``), all views of ``search_state(n, ...)``."""
    links, path, heap, rows = _offsets(n, state.size)
    pm = state[links:path].view(np.int32)
    return (state[:links].view(np.float64), pm[:n], pm[n:],
            state[path:heap].view(np.float64).reshape(n + 2, 2),
            state[heap:].reshape(rows, 3))


@intrinsic
def _address(typingctx, array, offset):
    """A void pointer to element ``offset`` (in memory order) of a C-contiguous array."""
    if not (isinstance(array, types.Array) and array.layout == "C"):
        return None

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        return builder.bitcast(builder.gep(data, [args[1]]), cgutils.voidptr_t)

    return types.voidptr(array, types.intp), codegen


@nb.njit(cache=True, inline="always")
def borrowed(array: np.ndarray, offset: int, shape: int | tuple[int, ...],
             dtype: type) -> np.ndarray:
    """The memory of C-contiguous ``array`` from element ``offset`` on, as a C array of
    ``shape`` and ``dtype``, without reference counting: it does not keep ``array``
    alive, so it is only for the compiled call that was given ``array``, and must not be
    returned from it."""
    return nb.carray(_address(array, offset), shape, dtype)


@nb.njit(cache=True, inline="always")
def borrowed_views(state: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                        np.ndarray, np.ndarray]:
    """``state_views`` made with ``borrowed`` (so, only inside the call given ``state``)."""
    links, path, heap, rows = _offsets(n, state.size)
    pm = borrowed(state, links, 2 * n, np.int32)
    return (borrowed(state, 0, n, np.float64), pm[:n], pm[n:],
            borrowed(state, path, (n + 2, 2), np.float64),
            borrowed(state, heap, (rows, 3), np.int64))
