"""Polyline kernels behind ``tidy_path``, ``path_length`` and ``validate_path`` (numba).

They do in one compiled pass what the numpy versions did in several array operations,
with the same results to the last bit: the same repeated-point rule, and the length
summed in numpy's pairwise order (``np.sum`` of the segment lengths).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.line_of_sight import first_bad_segment

REPEAT_TOLERANCE = 1e-12  # consecutive points closer than this in both x and y are one point
END_TOLERANCE = 1e-9  # how far (in x and in y) a path may end from its start or goal
VALID, NOT_FINITE, BAD_START, BAD_GOAL, BAD_SEGMENT = 0, 1, 2, 3, 4
_BLOCK = 128  # numpy's pairwise-summation block (PW_BLOCKSIZE)


@nb.njit(cache=True)
def tidy_polyline(points: np.ndarray, offset: float, sx: float, sy: float, gx: float,
                  gy: float) -> np.ndarray:
    """Start, ``points + offset``, goal as one N x 2 polyline, dropping every point equal
    (within REPEAT_TOLERANCE in both coordinates) to the point before it in that list;
    a single remaining point is doubled (start == goal)."""
    n = points.shape[0] + 2
    out = np.empty((n, 2))
    out[0, 0], out[0, 1] = sx, sy
    px, py = sx, sy
    k = 1
    for i in range(1, n):
        if i < n - 1:
            x, y = points[i - 1, 0] + offset, points[i - 1, 1] + offset
        else:
            x, y = gx, gy
        if abs(x - px) > REPEAT_TOLERANCE or abs(y - py) > REPEAT_TOLERANCE:
            out[k, 0], out[k, 1] = x, y
            k += 1
        px, py = x, y
    if k == 1:
        out[1] = out[0]
        k = 2
    return out[:k].copy()


@nb.njit(cache=True, inline="always")
def _segment(path: np.ndarray, i: int) -> float:
    return math.hypot(path[i + 1, 0] - path[i, 0], path[i + 1, 1] - path[i, 1])


@nb.njit(cache=True)
def _block_sum(path: np.ndarray, lo: int, n: int) -> float:
    """Segments lo .. lo + n - 1 (n <= 128) summed as numpy's pairwise_sum sums a block."""
    if n < 8:
        total = 0.0
        for i in range(lo, lo + n):
            total += _segment(path, i)
        return total
    r0, r1 = _segment(path, lo), _segment(path, lo + 1)  # eight running sums ...
    r2, r3 = _segment(path, lo + 2), _segment(path, lo + 3)
    r4, r5 = _segment(path, lo + 4), _segment(path, lo + 5)
    r6, r7 = _segment(path, lo + 6), _segment(path, lo + 7)
    i = lo + 8
    end = lo + n - n % 8
    while i < end:
        r0 += _segment(path, i)
        r1 += _segment(path, i + 1)
        r2 += _segment(path, i + 2)
        r3 += _segment(path, i + 3)
        r4 += _segment(path, i + 4)
        r5 += _segment(path, i + 5)
        r6 += _segment(path, i + 6)
        r7 += _segment(path, i + 7)
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))  # ... a fixed tree, the tail
    while i < lo + n:
        total += _segment(path, i)
        i += 1
    return total


@nb.njit(cache=True)
def _pairwise(path: np.ndarray, n: int) -> float:
    """Sum of the n segments in the order of numpy's pairwise_sum: blocks of at most 128,
    halves (rounded down to a multiple of 8) added recursively. An explicit stack, as
    numba cannot cache recursive functions, and not allocated for a single block."""
    if n <= _BLOCK:
        return _block_sum(path, 0, n)
    lo_stack = np.empty(130, np.int64)  # depth <= 64: n halves at every level
    n_stack = np.empty(130, np.int64)  # n == -1 marks "add the top two sums"
    sums = np.empty(66)
    lo_stack[0], n_stack[0] = 0, n
    tasks, k = 1, 0
    while tasks > 0:
        tasks -= 1
        lo, m = lo_stack[tasks], n_stack[tasks]
        if m < 0:
            k -= 1
            sums[k - 1] += sums[k]
        elif m <= _BLOCK:
            sums[k] = _block_sum(path, lo, m)
            k += 1
        else:
            half = m // 2
            half -= half % 8
            lo_stack[tasks], n_stack[tasks] = 0, -1
            lo_stack[tasks + 1], n_stack[tasks + 1] = lo + half, m - half
            lo_stack[tasks + 2], n_stack[tasks + 2] = lo, half
            tasks += 3
    return sums[0]


@nb.njit(cache=True)
def polyline_length(path: np.ndarray) -> float:
    """Euclidean length of an N x 2 polyline: ``np.sum(np.hypot(*np.diff(path, axis=0).T))``."""
    if path.shape[0] < 2:
        return 0.0
    return _pairwise(path, path.shape[0] - 1)


@nb.njit(cache=True)
def check_polyline(occ: np.ndarray, path: np.ndarray, sx: float, sy: float, check_start: bool,
                   gx: float, gy: float, check_goal: bool) -> tuple[int, int, float]:
    """(status, bad segment or -1, length) for an N x 2 polyline (N >= 1) on ``occ``.

    Checks, in this order: every coordinate finite; the first point within END_TOLERANCE
    of (sx, sy) in both coordinates (with ``check_start``), the last of (gx, gy) (with
    ``check_goal``); every segment in free space (``first_bad_segment``). The length is
    computed when all pass, and is ``inf`` otherwise.
    """
    n = path.shape[0]
    for i in range(n):
        if not (math.isfinite(path[i, 0]) and math.isfinite(path[i, 1])):
            return NOT_FINITE, -1, math.inf
    if check_start and max(abs(path[0, 0] - sx), abs(path[0, 1] - sy)) > END_TOLERANCE:
        return BAD_START, -1, math.inf
    if check_goal and max(abs(path[n - 1, 0] - gx), abs(path[n - 1, 1] - gy)) > END_TOLERANCE:
        return BAD_GOAL, -1, math.inf
    bad = first_bad_segment(occ, path)
    if bad >= 0:
        return BAD_SEGMENT, bad, math.inf
    return VALID, -1, polyline_length(path)
