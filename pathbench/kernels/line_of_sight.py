"""Exact segment-versus-grid test shared by the validator, Theta* and the any-angle reference.

Free space model (docs/architecture.md, "Validity"): a point is free unless it lies in the
interior of the union of blocked cells, or on a lattice corner where two diagonally
opposite cells are blocked (the "diagonal squeeze"). Cells outside the map count as
blocked. A segment is free when every point on it is free.

``_axis_segment_free`` is compiled into its one caller (``inline="always"``): a path of
unit moves costs about 15% less per segment to check than through the call.
Inlining the other helpers too saves a little more but makes the first compile of the
kernels that use them up to three times as long (docs/benchmarks.md, "plan()'s fixed cost").
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

_TIE = 1e-10


@nb.njit(cache=True, inline="always")
def blocked(occ: np.ndarray, x: int, y: int) -> bool:
    """True for a blocked cell or one outside the map."""
    if x < 0 or y < 0 or y >= occ.shape[0] or x >= occ.shape[1]:
        return True
    return occ[y, x]


@nb.njit(cache=True)
def corner_squeezed(occ: np.ndarray, x: int, y: int) -> bool:
    """True when lattice point (x, y) sits between two diagonally opposite blocked cells."""
    return (blocked(occ, x - 1, y - 1) and blocked(occ, x, y)) or (
        blocked(occ, x, y - 1) and blocked(occ, x - 1, y))


@nb.njit(cache=True)
def point_free(occ: np.ndarray, x: float, y: float) -> bool:
    """True when world point (x, y) is in free space (see module docstring)."""
    h, w = occ.shape
    if not (0.0 <= x <= w and 0.0 <= y <= h):
        return False
    fx, fy = math.floor(x), math.floor(y)
    ix, iy = int(fx), int(fy)
    on_x, on_y = x == fx, y == fy
    if on_x and on_y:
        return not corner_squeezed(occ, ix, iy)
    if on_x:
        return not (blocked(occ, ix - 1, iy) and blocked(occ, ix, iy))
    if on_y:
        return not (blocked(occ, ix, iy - 1) and blocked(occ, ix, iy))
    return not blocked(occ, ix, iy)


@nb.njit(cache=True, inline="always")
def _axis_segment_free(occ: np.ndarray, fixed: float, a: float, b: float, horizontal: bool) -> bool:
    """Segment along one axis: ``fixed`` is y (horizontal) or x (vertical); a < b on the other."""
    f = math.floor(fixed)
    on_line = fixed == f
    k = int(f)
    c = int(math.floor(a))
    last = int(math.ceil(b)) - 1
    while c <= last:
        if horizontal:
            if on_line:
                bad = blocked(occ, c, k - 1) and blocked(occ, c, k)
            else:
                bad = blocked(occ, c, k)
        else:
            if on_line:
                bad = blocked(occ, k - 1, c) and blocked(occ, k, c)
            else:
                bad = blocked(occ, k, c)
        if bad:
            return False
        c += 1
    if on_line:  # lattice points met along the grid line
        c = int(math.ceil(a))
        while c <= b:
            if horizontal:
                if corner_squeezed(occ, c, k):
                    return False
            elif corner_squeezed(occ, k, c):
                return False
            c += 1
    return True


@nb.njit(cache=True)
def segment_free(occ: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> bool:
    """True when the closed segment (x0, y0)-(x1, y1) lies in free space: both ends free
    (``point_free``) and its interior too (``_crossing_free``)."""
    return point_free(occ, x0, y0) and point_free(occ, x1, y1) and _crossing_free(
        occ, x0, y0, x1, y1)


@nb.njit(cache=True)
def _crossing_free(occ: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> bool:
    """True when the interior of the segment between two free points is free.

    Walks the cells the interior crosses (Amanatides & Woo); where it passes exactly
    through a lattice corner it checks the diagonal-squeeze rule instead of the two cells
    it only touches at that point.
    """
    dx, dy = x1 - x0, y1 - y0
    if dx == 0.0 and dy == 0.0:
        return True
    if dx == 0.0 or dy == 0.0:  # one call site: inlined once
        horizontal = dy == 0.0
        fixed, a, b = (y0, x0, x1) if horizontal else (x0, y0, y1)
        return _axis_segment_free(occ, fixed, min(a, b), max(a, b), horizontal)
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    cx = int(math.floor(x0)) if dx > 0 else int(math.ceil(x0)) - 1
    cy = int(math.floor(y0)) if dy > 0 else int(math.ceil(y0)) - 1
    ex = int(math.ceil(x1)) - 1 if dx > 0 else int(math.floor(x1))  # the last cell entered
    ey = int(math.ceil(y1)) - 1 if dy > 0 else int(math.floor(y1))
    t_dx = 1.0 / abs(dx)
    t_dy = 1.0 / abs(dy)
    t_x = ((cx + 1 - x0) if dx > 0 else (x0 - cx)) * t_dx
    t_y = ((cy + 1 - y0) if dy > 0 else (y0 - cy)) * t_dy
    while True:
        if blocked(occ, cx, cy):
            return False
        more_x, more_y = cx != ex, cy != ey
        if not (more_x or more_y):
            return True
        if more_x and more_y and abs(t_x - t_y) <= _TIE:  # through a lattice corner
            corner_x = cx + 1 if sx > 0 else cx
            corner_y = cy + 1 if sy > 0 else cy
            if corner_squeezed(occ, corner_x, corner_y):
                return False
            cx += sx
            cy += sy
            t_x += t_dx
            t_y += t_dy
        elif more_x and (not more_y or t_x < t_y):
            cx += sx
            t_x += t_dx
        else:
            cy += sy
            t_y += t_dy


@nb.njit(cache=True)
def first_bad_segment(occ: np.ndarray, path: np.ndarray) -> int:
    """Index i of the first segment path[i]-path[i+1] not in free space, or -1 if all are free
    (a single point: 0 unless it is free). ``segment_free`` of each segment, with each
    point tested once, not once per segment it ends."""
    n = path.shape[0]
    if n > 0 and not point_free(occ, path[0, 0], path[0, 1]):
        return 0
    for i in range(n - 1):
        if not (point_free(occ, path[i + 1, 0], path[i + 1, 1]) and _crossing_free(
                occ, path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1])):
            return i
    return -1
