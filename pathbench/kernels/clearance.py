"""Exact distance from a polyline to the blocked cells and the map border (numba).

A blocked cell (x, y) is the closed square [x, x + 1] x [y, y + 1]. The caller supplies a
Euclidean distance transform of the cell centres (distance to the nearest blocked centre,
and that centre's cell) to bound the search; every distance reported is exact.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

_HALF_DIAGONAL = math.sqrt(2.0) / 2.0


@nb.njit(cache=True, inline="always")
def point_square_distance(px: float, py: float, cx: int, cy: int) -> float:
    """Distance from point (px, py) to the closed unit square of cell (cx, cy)."""
    dx = max(cx - px, 0.0, px - (cx + 1))
    dy = max(cy - py, 0.0, py - (cy + 1))
    return math.hypot(dx, dy)


@nb.njit(cache=True, inline="always")
def point_segment_distance(px: float, py: float, ax: float, ay: float,
                           bx: float, by: float) -> float:
    """Distance from point (px, py) to the closed segment (ax, ay)-(bx, by)."""
    dx, dy = bx - ax, by - ay
    den = dx * dx + dy * dy
    t = 0.0 if den == 0.0 else min(max(((px - ax) * dx + (py - ay) * dy) / den, 0.0), 1.0)
    return math.hypot(ax + t * dx - px, ay + t * dy - py)


@nb.njit(cache=True)
def segment_hits_square(ax: float, ay: float, bx: float, by: float, cx: int, cy: int) -> bool:
    """True when the closed segment meets the closed square of cell (cx, cy) (Liang-Barsky)."""
    t0, t1 = 0.0, 1.0
    dx, dy = bx - ax, by - ay
    for p, q in ((-dx, ax - cx), (dx, cx + 1 - ax), (-dy, ay - cy), (dy, cy + 1 - ay)):
        if p == 0.0:
            if q < 0.0:
                return False
        elif p < 0.0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
    return t0 <= t1


@nb.njit(cache=True)
def segment_square_distance(ax: float, ay: float, bx: float, by: float, cx: int, cy: int) -> float:
    """Distance between a closed segment and the closed square of cell (cx, cy).

    Zero if they meet; otherwise the nearest pair involves an endpoint of the segment or
    a corner of the square (two disjoint convex polygons).
    """
    if segment_hits_square(ax, ay, bx, by, cx, cy):
        return 0.0
    d = min(point_square_distance(ax, ay, cx, cy), point_square_distance(bx, by, cx, cy))
    for kx in range(2):
        for ky in range(2):
            d = min(d, point_segment_distance(cx + kx, cy + ky, ax, ay, bx, by))
    return d


@nb.njit(cache=True)
def path_clearance(occ: np.ndarray, path: np.ndarray, centre_dist: np.ndarray,
                   near_x: np.ndarray, near_y: np.ndarray) -> float:
    """Least distance from the polyline ``path`` (N x 2, N >= 1) to a blocked square or
    the outside of the map [0, W] x [0, H]; 0 if it touches or enters either.

    ``centre_dist[y, x]`` is the distance from cell (x, y)'s centre to the nearest blocked
    cell centre (inf if none), which is cell (near_x[y, x], near_y[y, x]). A segment of
    length L whose midpoint lies in cell k is at least centre_dist[k] - L / 2 - sqrt(2)
    from every blocked square; only segments that could beat the best so far are searched,
    over the blocked cells in their bounding box grown by that best.
    """
    h, w = occ.shape
    n = path.shape[0]
    best = np.inf
    for i in range(n):  # the border: min over a segment of a concave function is at an end
        x, y = path[i, 0], path[i, 1]
        best = min(best, x, w - x, y, h - y)
    if best <= 0.0:
        return 0.0
    for i in range(max(n - 1, 1)):
        ax, ay = path[i, 0], path[i, 1]
        bx, by = path[min(i + 1, n - 1), 0], path[min(i + 1, n - 1), 1]
        half = 0.5 * math.hypot(bx - ax, by - ay)
        kx = min(int(math.floor(0.5 * (ax + bx))), w - 1)
        ky = min(int(math.floor(0.5 * (ay + by))), h - 1)
        if centre_dist[ky, kx] - half - 2.0 * _HALF_DIAGONAL >= best:
            continue
        best = min(best, segment_square_distance(ax, ay, bx, by, near_x[ky, kx], near_y[ky, kx]))
        x0 = max(int(math.floor(min(ax, bx) - best)), 0)
        x1 = min(int(math.floor(max(ax, bx) + best)), w - 1)
        y0 = max(int(math.floor(min(ay, by) - best)), 0)
        y1 = min(int(math.floor(max(ay, by) + best)), h - 1)
        for cy in range(y0, y1 + 1):
            for cx in range(x0, x1 + 1):
                if occ[cy, cx]:
                    best = min(best, segment_square_distance(ax, ay, bx, by, cx, cy))
        if best == 0.0:
            return 0.0
    return best
