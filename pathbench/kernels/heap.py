"""Array binary min-heap for numba searches, ordered by (primary, secondary) keys.

Searches push duplicates and skip closed nodes on pop (lazy deletion); ``heap_grow``
doubles the arrays when they fill.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def heap_new(capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty heap storage: primary keys, secondary keys, items."""
    return np.empty(capacity, np.float64), np.empty(capacity, np.float64), np.empty(capacity, np.int64)


@nb.njit(cache=True)
def heap_grow(k1: np.ndarray, k2: np.ndarray, items: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Copies of the heap arrays with twice the capacity."""
    n = k1.shape[0]
    a, b, c = heap_new(2 * n)
    a[:n] = k1
    b[:n] = k2
    c[:n] = items
    return a, b, c


@nb.njit(cache=True, inline="always")
def _less(k1: np.ndarray, k2: np.ndarray, i: int, j: int) -> bool:
    return k1[i] < k1[j] or (k1[i] == k1[j] and k2[i] < k2[j])


@nb.njit(cache=True, inline="always")
def _swap(k1: np.ndarray, k2: np.ndarray, items: np.ndarray, i: int, j: int) -> None:
    k1[i], k1[j] = k1[j], k1[i]
    k2[i], k2[j] = k2[j], k2[i]
    items[i], items[j] = items[j], items[i]


@nb.njit(cache=True)
def heap_push(k1: np.ndarray, k2: np.ndarray, items: np.ndarray, size: int,
              key1: float, key2: float, item: int) -> int:
    """Insert an item (capacity must allow it); returns the new size."""
    i = size
    k1[i], k2[i], items[i] = key1, key2, item
    while i > 0:
        parent = (i - 1) >> 1
        if _less(k1, k2, i, parent):
            _swap(k1, k2, items, i, parent)
            i = parent
        else:
            break
    return size + 1


@nb.njit(cache=True)
def heap_pop(k1: np.ndarray, k2: np.ndarray, items: np.ndarray, size: int) -> tuple[int, float, int]:
    """Remove the smallest entry; returns (item, its primary key, new size)."""
    item, key = items[0], k1[0]
    size -= 1
    k1[0], k2[0], items[0] = k1[size], k2[size], items[size]
    i = 0
    while True:
        left = 2 * i + 1
        if left >= size:
            break
        child = left
        if left + 1 < size and _less(k1, k2, left + 1, left):
            child = left + 1
        if _less(k1, k2, child, i):
            _swap(k1, k2, items, i, child)
            i = child
        else:
            break
    return item, key, size
