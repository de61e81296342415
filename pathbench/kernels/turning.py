"""Turning of a polyline, the terms of the smoothness metric (numba).

One compiled pass doing what ``np.diff``, ``np.hypot``, a mask and the products did in
several array operations, element for element the same. The caller takes
``np.arctan2`` of the result and sums it with ``np.sum`` (numpy's arctan2 is not libm's
to the last bit), so the metric is the same to the last bit.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(cache=True)
def turning_terms(path: np.ndarray, degenerate: float) -> tuple[np.ndarray, np.ndarray]:
    """``(|cross|, dot)`` of each pair of consecutive segments of an N x 2 polyline, after
    dropping segments no longer than ``degenerate``: the turning angle between the pair
    is ``arctan2(|cross|, dot)``."""
    n = path.shape[0]
    seg_x = np.empty(max(n - 1, 0))
    seg_y = np.empty(max(n - 1, 0))
    k = 0
    for i in range(n - 1):
        dx, dy = path[i + 1, 0] - path[i, 0], path[i + 1, 1] - path[i, 1]
        if math.hypot(dx, dy) > degenerate:
            seg_x[k], seg_y[k] = dx, dy
            k += 1
    cross = np.empty(max(k - 1, 0))
    dot = np.empty(max(k - 1, 0))
    for j in range(k - 1):
        ax, ay, bx, by = seg_x[j], seg_y[j], seg_x[j + 1], seg_y[j + 1]
        cross[j] = abs(ax * by - ay * bx)
        dot[j] = (0.0 + ax * bx) + ay * by  # np.sum's order, from 0.0 (so -0.0 becomes 0.0)
    return cross, dot
