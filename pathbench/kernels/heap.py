"""Array binary min-heap for numba searches, ordered by (primary, secondary) keys.

Searches push duplicates and skip closed nodes on pop (lazy deletion); ``heap_grow``
doubles the arrays when they fill. Keys are float64 (``heap_new``) or integers: the
functions compile for either, and integer keys compare faster. ``entry_heap`` and its
functions are the same heap with each entry's keys and item in one row (JPS's open list).
``int_key`` turns a non-negative float into an int64 with the same order, so a search
whose keys are non-negative can use integer keys and pop in exactly the same order.
(A*'s open list is ``kernels.open_list``.)

Sifting moves entries into a hole and writes the moving entry once (the same
comparisons, and so the same array, as swapping level by level); indices are unsigned,
so numba emits no negative-index wraparound.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

_0 = np.uint64(0)
_1 = np.uint64(1)
_2 = np.uint64(2)


@nb.njit(cache=True)
def heap_new(capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty heap storage with float keys: primary keys, secondary keys, items."""
    return np.empty(capacity), np.empty(capacity), np.empty(capacity, np.int64)


@intrinsic
def _float_bits(typingctx, x):
    """The IEEE-754 bit pattern of a float64, as a uint64 (an LLVM bitcast)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.uint64(types.float64), codegen


@nb.njit(cache=True)
def heap_grow(k1: np.ndarray, k2: np.ndarray,
              items: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Copies of the heap arrays with twice the capacity (same key types)."""
    n = k1.shape[0]
    a = np.empty(2 * n, k1.dtype)
    b = np.empty(2 * n, k2.dtype)
    c = np.empty(2 * n, items.dtype)
    a[:n] = k1
    b[:n] = k2
    c[:n] = items
    return a, b, c


@nb.njit(cache=True, inline="always")
def _before(a1, a2, b1, b2) -> bool:
    """Does key (a1, a2) come strictly before (b1, b2)? (Non-short-circuit: no branches.)"""
    return (a1 < b1) | ((a1 == b1) & (a2 < b2))


@nb.njit(cache=True, inline="always")
def heap_push(k1: np.ndarray, k2: np.ndarray, items: np.ndarray, size: int,
              key1: float, key2: float, item: int) -> int:
    """Insert an item (capacity must allow it); returns the new size. Keys may be integers."""
    i = np.uint64(size)
    while i > _0:
        parent = (i - _1) >> _1
        if _before(key1, key2, k1[parent], k2[parent]):
            k1[i], k2[i], items[i] = k1[parent], k2[parent], items[parent]
            i = parent
        else:
            break
    k1[i], k2[i], items[i] = key1, key2, item
    return size + 1


@nb.njit(cache=True, inline="always")
def heap_pop(k1: np.ndarray, k2: np.ndarray, items: np.ndarray,
             size: int) -> tuple[int, float, int]:
    """Remove the smallest entry; returns (item, its primary key, new size).

    The right child wins only when it comes strictly before the left one.
    """
    item, key = items[0], k1[0]
    size -= 1
    n = np.uint64(size)
    a1, a2, moving = k1[n], k2[n], items[n]  # the last entry, to sift down from the root
    i = _0
    child = _1
    while child < n:
        right = child + _1
        if right < n and _before(k1[right], k2[right], k1[child], k2[child]):
            child = right
        if _before(k1[child], k2[child], a1, a2):
            k1[i], k2[i], items[i] = k1[child], k2[child], items[child]
            i = child
            child = _2 * i + _1
        else:
            break
    k1[i], k2[i], items[i] = a1, a2, moving
    return item, key, size


# The same heap with each entry's (primary, secondary, item) side by side in one int64
# array of shape (capacity, 3): a sift step reads one cache line, not three. JPS's open
# list. Keys are ``int_key(x)`` (ascending) or ``~int_key(x)``
# (descending), which compare as signed integers like the floats x >= 0 do.


@nb.njit(cache=True, inline="always")
def int_key(x: float) -> np.int64:
    """The bit pattern of a float ``x >= 0`` (+0.0, not -0.0, and not NaN) as an int64: it
    grows with x and its sign bit is 0, so signed comparisons of ``int_key`` order like x,
    and of ``~int_key`` (all negative) in reverse."""
    return np.int64(_float_bits(x))


@nb.njit(cache=True)
def entry_heap(capacity: int) -> np.ndarray:
    """Empty interleaved heap storage: rows (primary key, secondary key, item), int64."""
    return np.empty((capacity, 3), np.int64)


@nb.njit(cache=True)
def entry_grow(h: np.ndarray) -> np.ndarray:
    """A copy of interleaved heap storage with twice the capacity."""
    out = np.empty((2 * h.shape[0], 3), h.dtype)
    out[:h.shape[0]] = h
    return out


@nb.njit(cache=True, inline="always")
def entry_push(h: np.ndarray, size: int, key1: int, key2: int, item: int) -> int:
    """``heap_push`` on interleaved storage (``entry_heap``): same comparisons, same array."""
    i = np.uint64(size)
    while i > _0:
        parent = (i - _1) >> _1
        if _before(key1, key2, h[parent, 0], h[parent, 1]):
            h[i, 0], h[i, 1], h[i, 2] = h[parent, 0], h[parent, 1], h[parent, 2]
            i = parent
        else:
            break
    h[i, 0], h[i, 1], h[i, 2] = key1, key2, item
    return size + 1


@nb.njit(cache=True, inline="always")
def entry_pop(h: np.ndarray, size: int) -> tuple[int, int]:
    """``heap_pop`` on interleaved storage: removes the smallest entry; (item, new size)."""
    item = h[0, 2]
    size -= 1
    n = np.uint64(size)
    a1, a2, moving = h[n, 0], h[n, 1], h[n, 2]
    i = _0
    child = _1
    while child < n:
        right = child + _1
        if right < n and _before(h[right, 0], h[right, 1], h[child, 0], h[child, 1]):
            child = right
        if _before(h[child, 0], h[child, 1], a1, a2):
            h[i, 0], h[i, 1], h[i, 2] = h[child, 0], h[child, 1], h[child, 2]
            i = child
            child = _2 * i + _1
        else:
            break
    h[i, 0], h[i, 1], h[i, 2] = a1, a2, moving
    return item, size
