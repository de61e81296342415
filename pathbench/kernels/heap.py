"""Array binary min-heap for numba searches, ordered by (primary, secondary) keys.

Searches push duplicates and skip closed nodes on pop (lazy deletion); ``heap_grow``
doubles the arrays when they fill. Keys are float64 (``heap_new``) or uint64
(``heap_new_bits``): the functions compile for either, and integer keys compare faster.
``entry_heap`` and its functions are the same heap with each entry's keys and item in
one row (the storage the grid searches' workspaces keep); ``flat_push``/``flat_pop`` work
on the flat view of that storage.
``bits_key`` turns a non-negative float into a uint64 with the same order, so a search
whose keys are non-negative can use integer keys and pop in exactly the same order.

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


@nb.njit(cache=True)
def heap_new_bits(capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty heap storage with uint64 keys (see ``bits_key``): primary, secondary, items."""
    key = np.uint64
    return np.empty(capacity, key), np.empty(capacity, key), np.empty(capacity, np.int64)


@intrinsic
def _float_bits(typingctx, x):
    """The IEEE-754 bit pattern of a float64, as a uint64 (an LLVM bitcast)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.uint64(types.float64), codegen


@nb.njit(cache=True, inline="always")
def bits_key(x: float) -> np.uint64:
    """A uint64 ordered like ``x`` for every float ``x >= 0`` (+0.0, not -0.0, and not NaN).

    The bit pattern of a non-negative float grows with its value; ``~bits_key(x)``
    orders the other way (larger ``x`` first).
    """
    return _float_bits(x)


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
    """Insert an item (capacity must allow it); returns the new size. Keys may be uint64."""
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
# array of shape (capacity, 3): a sift step reads one cache line, not three. What the grid
# searches' workspaces keep. Keys are ``int_key(x)`` (ascending) or ``~int_key(x)``
# (descending), which compare as signed integers like the floats x >= 0 do.


@nb.njit(cache=True, inline="always")
def int_key(x: float) -> np.int64:
    """``bits_key(x)`` as an int64: for x >= 0 its sign bit is 0, so signed comparisons of
    ``int_key`` order like x, and of ``~int_key`` (all negative) in reverse."""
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


# The same heap on the flat view of that storage, ``h.reshape(-1)`` of an ``entry_heap``:
# entry i at offsets 3i, 3i + 1, 3i + 2. Sifting tracks the offset itself (3 is a constant
# multiplier, the row stride of the 2-d array is not), so each level's address costs one
# add, not a multiply; the A* kernel's open list.
_3 = np.uint64(3)
_4 = np.uint64(4)


@nb.njit(cache=True, inline="always")
def flat_push(h: np.ndarray, size: int, key1: int, key2: int, item: int) -> int:
    """``entry_push`` on the flat view (``entry_heap(n).reshape(-1)``): same comparisons,
    same array."""
    i = np.uint64(size)
    j = _3 * i
    while i > _0:
        i = (i - _1) >> _1
        p = _3 * i
        if _before(key1, key2, h[p], h[p + _1]):
            h[j], h[j + _1], h[j + _2] = h[p], h[p + _1], h[p + _2]
            j = p
        else:
            break
    h[j], h[j + _1], h[j + _2] = key1, key2, item
    return size + 1


@nb.njit(cache=True, inline="always")
def flat_pop(h: np.ndarray, size: int) -> tuple[int, int]:
    """``entry_pop`` on the flat view: removes the smallest entry; (item, new size)."""
    item = h[2]
    size -= 1
    m = _3 * np.uint64(size)  # the last entry, to sift down from the root
    a1, a2, moving = h[m], h[m + _1], h[m + _2]
    j = _0
    c = _3  # the left child of the hole j
    while c < m:
        if c + _3 < m and _before(h[c + _3], h[c + _4], h[c], h[c + _1]):
            c += _3
        b1, b2 = h[c], h[c + _1]
        if _before(b1, b2, a1, a2):
            h[j], h[j + _1], h[j + _2] = b1, b2, h[c + _2]
            j = c
            c = _2 * c + _3
        else:
            break
    h[j], h[j + _1], h[j + _2] = a1, a2, moving
    return item, size
