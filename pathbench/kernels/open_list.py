"""The A* open list: an indexed 4-ary min-heap in a strict total order (numba).

An entry is a cell with its keys (f, g). Entries pop in the order (f ascending, g
descending, cell index ascending): ties on f go to the larger g (the node nearer the goal
by its heuristic; Hart, Nilsson & Raphael (1968) leave ties to the implementation), and
what is left of a tie to the cell first in row-major order (a padded cell index orders
like the map cell's (y, x)). Each cell is in the list at most once:
a cheaper path to a listed cell lowers its keys in place (``open_lower``), so no stale
entries are pushed and every pop is an expansion. Since no two entries are equal in this
order, every correct priority queue pops the same sequence; this one is the fastest found
(docs/benchmarks.md, "A* open list with a defined order").

Storage (``open_list``) is one 64-byte-aligned int64 array of rows of 4 words, (``int_key(f)``,
``~int_key(g)``, cell, unused); heap entry i sits in row i + 3, so the 4 children of entry
i, rows 4i + 4 ... 4i + 7, fill two whole cache lines. The rows of entries size ... size + 3
hold sentinels (primary key above every float key), so a sift never tests how many
children a node has. ``pos[cell]`` is the word offset of the cell's row while it is listed.
Offsets are unsigned, so numba emits no negative-index wraparound.
"""

from __future__ import annotations

import numba as nb
import numpy as np

_0 = np.uint64(0)
_1 = np.uint64(1)
_2 = np.uint64(2)
_4 = np.uint64(4)
_8 = np.uint64(8)
_12 = np.uint64(12)
ROOT = 12  # word offset of entry 0: row 3
TOP = np.int64(np.iinfo(np.int64).max)  # a sentinel's primary key: after every int_key(f)


@nb.njit(cache=True, inline="always")
def open_words(cells: int) -> int:
    """Words of an open list for searches over ``cells`` cells: a row per cell, the 3 rows
    before the root and 4 sentinel rows after the last entry."""
    return 4 * (cells + 8)


def open_list(cells: int) -> np.ndarray:
    """Storage for an open list of up to ``cells`` entries, its first word 64-byte aligned
    (so each node's 4 children share two cache lines)."""
    words = open_words(cells)
    raw = np.empty(words + 8, np.int64)
    skip = (-raw.ctypes.data % 64) // 8
    return raw[skip:skip + words]


@nb.njit(cache=True, inline="always")
def _before(a1, a2, a3, b1, b2, b3) -> bool:
    """Does key (a1, a2, a3) come strictly before (b1, b2, b3)? (No branches.)"""
    return (a1 < b1) | ((a1 == b1) & ((a2 < b2) | ((a2 == b2) & (a3 < b3))))


@nb.njit(cache=True, inline="always")
def _first(h: np.ndarray, a: np.uint64, b: np.uint64) -> np.uint64:
    """The offset of whichever of rows a and b comes first."""
    if _before(h[b], h[b + _1], h[b + _2], h[a], h[a + _1], h[a + _2]):
        return b
    return a


@nb.njit(cache=True, inline="always")
def open_clear(h: np.ndarray) -> int:
    """Empty the list (sentinel rows where the first entries go); returns its size, 0."""
    for r in range(3, 7):
        h[4 * r] = TOP
    return 0


@nb.njit(cache=True, inline="always")
def _sift_up(h: np.ndarray, pos: np.ndarray, i: int, key1: int, key2: int, cell: int) -> None:
    """Place the entry (key1, key2, cell) at heap index i or above it."""
    i = np.uint64(i)
    j = _4 * i + _12
    while i > _0:
        i = (i - _1) >> _2
        p = _4 * i + _12
        if _before(key1, key2, cell, h[p], h[p + _1], h[p + _2]):
            h[j], h[j + _1], h[j + _2] = h[p], h[p + _1], h[p + _2]
            pos[np.uint64(h[p + _2])] = j
            j = p
        else:
            break
    h[j], h[j + _1], h[j + _2] = key1, key2, cell
    pos[np.uint64(cell)] = j


@nb.njit(cache=True, inline="always")
def open_push(h: np.ndarray, pos: np.ndarray, size: int, key1: int, key2: int,
              cell: int) -> int:
    """Insert a cell that is not listed (room must allow it); returns the new size."""
    h[_4 * np.uint64(size) + np.uint64(28)] = TOP  # entry size + 4 is a sentinel
    _sift_up(h, pos, size, key1, key2, cell)
    return size + 1


@nb.njit(cache=True, inline="always")
def open_lower(h: np.ndarray, pos: np.ndarray, key1: int, key2: int, cell: int) -> None:
    """Give a listed cell keys that come before its current ones."""
    _sift_up(h, pos, (np.uint64(pos[np.uint64(cell)]) - _12) >> _2, key1, key2, cell)


@nb.njit(cache=True, inline="always")
def open_pop(h: np.ndarray, pos: np.ndarray, size: int) -> tuple[int, int]:
    """Remove the first entry; returns (its cell, new size)."""
    cell = h[ROOT + 2]
    size -= 1
    m = _4 * np.uint64(size) + _12  # the last entry, to sift down from the root
    a1, a2, a3 = h[m], h[m + _1], h[m + _2]  # row m itself then ties with it: no move
    j = np.uint64(ROOT)
    c = j + _4  # the first child of the hole j
    while c < m:
        c = _first(h, _first(h, c, c + _4), _first(h, c + _8, c + _12))
        b1, b2, b3 = h[c], h[c + _1], h[c + _2]
        if _before(b1, b2, b3, a1, a2, a3):
            h[j], h[j + _1], h[j + _2] = b1, b2, b3
            pos[np.uint64(b3)] = j
            j = c
            c = _4 * c - np.uint64(32)  # row r's first child is row 4r - 8
        else:
            break
    h[j], h[j + _1], h[j + _2] = a1, a2, a3
    pos[np.uint64(a3)] = j
    h[m] = TOP  # j < m, or the list is empty
    return cell, size
