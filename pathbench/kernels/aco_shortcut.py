"""Greedy line-of-sight shortcutting ("string pulling") of a valid polyline (numba)."""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.line_of_sight import segment_free


@nb.njit(cache=True)
def string_pull(occ: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Indices of the points kept: from each kept point, jump to the furthest later point
    it sees (``segment_free``). The polyline must be valid, so the next point is always
    seen and the result is valid too; it is never longer (triangle inequality)."""
    n = px.shape[0]
    keep = np.empty(n, np.int64)
    keep[0] = 0
    m = 1
    i = 0
    while i < n - 1:
        j = n - 1
        while j > i + 1 and not segment_free(occ, px[i], py[i], px[j], py[j]):
            j -= 1
        keep[m] = j
        m += 1
        i = j
    return keep[:m]
