"""Exact any-angle shortest paths: A* over a lazily built visibility graph (numba).

Under the free-space model of ``line_of_sight`` a shortest path is a polyline that bends
only at convex obstacle corners: lattice points with exactly one blocked cell among the
four around them (cells outside the map count as blocked). At such a bend the path wraps
around that cell, so both of its edges are tangent there: the line through the corner
keeps the blocked cell on one side. Only these tangent ("bitangent") edges are relaxed,
and line of sight is checked only for an edge that would improve a vertex.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_grow, heap_new, heap_pop, heap_push
from pathbench.kernels.line_of_sight import blocked, segment_free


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


@nb.njit(cache=True, inline="always")
def _tangent(vx: np.ndarray, vy: np.ndarray, bx: np.ndarray, by: np.ndarray,
             i: int, j: int) -> bool:
    """True when the line from vertex i towards vertex j keeps i's blocked cell on one side
    (always true for the start and goal points, which have bx = 0)."""
    return (vx[j] - vx[i]) * (vy[j] - vy[i]) * bx[i] * by[i] <= 0.0


@nb.njit(cache=True)
def visibility_astar(occ: np.ndarray, vx: np.ndarray, vy: np.ndarray, bx: np.ndarray,
                     by: np.ndarray, source: int, target: int) -> tuple[float, np.ndarray, int]:
    """A* with the Euclidean heuristic over vertices (vx, vy); an edge i-j exists when it is
    tangent at both ends and ``segment_free``.

    Returns (shortest length, inf if none; the vertex indices of a shortest path, empty if
    none; the number of expanded vertices).
    """
    m = vx.shape[0]
    g = np.full(m, np.inf)
    parent = np.full(m, -1, np.int64)
    closed = np.zeros(m, np.bool_)
    k1, k2, items = heap_new(1024)
    g[source], parent[source] = 0.0, source
    size = heap_push(k1, k2, items, 0, math.hypot(vx[target] - vx[source], vy[target] - vy[source]),
                     0.0, source)
    expansions = 0
    while size > 0:
        u, _, size = heap_pop(k1, k2, items, size)
        if closed[u]:
            continue
        closed[u] = True
        expansions += 1
        if u == target:
            break
        for v in range(m):
            if closed[v]:
                continue
            cand = g[u] + math.hypot(vx[v] - vx[u], vy[v] - vy[u])
            f = cand + math.hypot(vx[target] - vx[v], vy[target] - vy[v])
            if cand >= g[v] or f >= g[target]:
                continue
            if not (_tangent(vx, vy, bx, by, u, v) and _tangent(vx, vy, bx, by, v, u)):
                continue
            if not segment_free(occ, vx[u], vy[u], vx[v], vy[v]):
                continue
            g[v], parent[v] = cand, u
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
