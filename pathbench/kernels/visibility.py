"""Exact any-angle shortest paths: A* over a lazily built visibility graph (numba).

Under the free-space model of ``line_of_sight`` a shortest path is a polyline that bends
only at convex obstacle corners: lattice points with exactly one blocked cell among the
four around them (cells outside the map count as blocked). At such a bend the path wraps
around that cell, so both of its edges are tangent there: the line through the corner
keeps the blocked cell on one side. Only these tangent ("bitangent") edges are relaxed,
and line of sight is checked only for an edge that would improve a vertex.

Two prunings keep it exact and far from O(corners^2): a vertex v is relaxed only when
g(u) + |uv| + |vt| is below a known upper bound on the optimum (the octile optimum, a
free-space path, or the best path found so far), and corners are kept in square buckets
of ``BUCKET`` cells, so a whole bucket is skipped when even its nearest point cannot beat
that bound (|uv| >= dist(u, box) and |vt| >= dist(box, t)).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_grow, heap_new, heap_pop, heap_push
from pathbench.kernels.line_of_sight import blocked, segment_free

BUCKET = 8  # side, in cells, of the square buckets corners are grouped in


@nb.njit(cache=True)
def convex_corners(occ: np.ndarray) -> np.ndarray:
    """Convex corners as rows (x, y, bx, by): lattice point (x, y) and the direction
    (bx, by) in {-1, 1}^2 from it to the centre of its one blocked cell."""
    h, w = occ.shape
    out = np.empty(((h + 1) * (w + 1), 4), np.int64)
    k = 0
    for y in range(h + 1):
        for x in range(w + 1):
            count, bx, by = 0, 0, 0
            for ox in range(2):
                for oy in range(2):
                    if blocked(occ, x - 1 + ox, y - 1 + oy):
                        count += 1
                        bx, by = 2 * ox - 1, 2 * oy - 1
            if count == 1:
                out[k, 0], out[k, 1], out[k, 2], out[k, 3] = x, y, bx, by
                k += 1
    return out[:k].copy()


@nb.njit(cache=True)
def bucket_corners(corners: np.ndarray, width: int, height: int,
                   side: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Corners grouped by the ``side`` x ``side`` bucket of lattice points they lie in.

    Returns (the corners' row indices ordered by bucket; ``start`` with bucket b's corners
    at ``order[start[b]:start[b + 1]]``; the number of buckets along x). Bucket (i, j)
    holds lattice points with ``i * side <= x < (i + 1) * side`` and likewise for y.
    """
    nx, ny = width // side + 1, height // side + 1
    start = np.zeros(nx * ny + 1, np.int64)
    ids = (corners[:, 1] // side) * nx + corners[:, 0] // side
    for b in ids:
        start[b + 1] += 1
    for b in range(nx * ny):
        start[b + 1] += start[b]
    fill = start[:-1].copy()
    order = np.empty(len(ids), np.int64)
    for i in range(len(ids)):
        order[fill[ids[i]]] = i
        fill[ids[i]] += 1
    return order, start, nx


@nb.njit(cache=True, inline="always")
def _tangent(vx: np.ndarray, vy: np.ndarray, bx: np.ndarray, by: np.ndarray,
             i: int, j: int) -> bool:
    """True when the line from vertex i towards vertex j keeps i's blocked cell on one side
    (always true for the start and goal points, which have bx = 0)."""
    return (vx[j] - vx[i]) * (vy[j] - vy[i]) * bx[i] * by[i] <= 0.0


@nb.njit(cache=True, inline="always")
def _box_distance(x: float, y: float, x0: float, y0: float, x1: float, y1: float) -> float:
    """Euclidean distance from (x, y) to the box [x0, x1] x [y0, y1]."""
    dx = max(x0 - x, 0.0, x - x1)
    dy = max(y0 - y, 0.0, y - y1)
    return math.hypot(dx, dy)


@nb.njit(cache=True, nogil=True)
def visibility_astar(occ: np.ndarray, vx: np.ndarray, vy: np.ndarray, bx: np.ndarray,
                     by: np.ndarray, source: int, target: int, bound: float, order: np.ndarray,
                     start: np.ndarray, nx: int, side: int) -> tuple[float, np.ndarray, int]:
    """A* with the Euclidean heuristic over vertices (vx, vy); an edge i-j exists when it is
    tangent at both ends and ``segment_free``.

    Corner vertices are reached through the buckets ``order``/``start``/``nx`` of
    ``bucket_corners`` (with bucket side ``side``); ``source`` and ``target`` are the two
    vertices after the corners. Only paths shorter than ``bound`` are searched: pass an
    upper bound on the optimum that a path attains (or ``inf``).

    Returns (shortest length, inf if none below ``bound``; the vertex indices of a shortest
    path, empty if none; the number of expanded vertices).
    """
    m = vx.shape[0]
    g = np.full(m, np.inf)
    parent = np.full(m, -1, np.int64)
    closed = np.zeros(m, np.bool_)
    k1, k2, items = heap_new(1024)
    tx, ty = vx[target], vy[target]
    g[source], parent[source] = 0.0, source
    size = heap_push(k1, k2, items, 0, math.hypot(tx - vx[source], ty - vy[source]), 0.0, source)
    n_buckets = start.shape[0] - 1
    expansions = 0
    while size > 0:
        u, _, size = heap_pop(k1, k2, items, size)
        if closed[u]:
            continue
        closed[u] = True
        expansions += 1
        if u == target:
            break
        ux, uy, gu = vx[u], vy[u], g[u]
        limit = min(bound, g[target])
        for b in range(n_buckets + 1):  # the last round is the target itself
            if b < n_buckets:
                x0, y0 = (b % nx) * side, (b // nx) * side
                x1, y1 = x0 + side - 1, y0 + side - 1
                if gu + _box_distance(ux, uy, x0, y0, x1, y1) \
                        + _box_distance(tx, ty, x0, y0, x1, y1) >= limit:
                    continue
                lo, hi = start[b], start[b + 1]
            else:
                lo, hi = 0, 1
            for idx in range(lo, hi):
                v = order[idx] if b < n_buckets else target
                if closed[v]:
                    continue
                cand = gu + math.hypot(vx[v] - ux, vy[v] - uy)
                f = cand + math.hypot(tx - vx[v], ty - vy[v])
                if cand >= g[v] or f >= limit:
                    continue
                if not (_tangent(vx, vy, bx, by, u, v) and _tangent(vx, vy, bx, by, v, u)):
                    continue
                if not segment_free(occ, ux, uy, vx[v], vy[v]):
                    continue
                g[v], parent[v] = cand, u
                if v == target:
                    limit = min(limit, cand)
                if size == k1.shape[0]:
                    k1, k2, items = heap_grow(k1, k2, items)
                size = heap_push(k1, k2, items, size, f, -cand, v)
    if not closed[target]:
        return np.inf, np.empty(0, np.int64), expansions
    k = 1
    v = target
    while v != source:
        v = parent[v]
        k += 1
    path = np.empty(k, np.int64)
    v = target
    for i in range(k - 1, -1, -1):
        path[i] = v
        v = parent[v]
    return g[target], path, expansions
