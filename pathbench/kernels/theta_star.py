"""Theta* (Nash, Daniel, Koenig & Felner 2007) and Lazy Theta* (Nash, Koenig & Tovey 2010).

Both search the 8-connected grid of cell centres (no corner cutting) but let a vertex take
its parent's parent as its own parent when the two see each other (``segment_free``), so
paths bend anywhere. Two extra vertices carry the exact query points: ``ROOT = n`` is the
start point, the parent of the start cell, and ``GOAL = n + 1`` is the goal point, reached
only from the goal cell. A free point sees the centre of its own cell, so every edge of a
returned path is free by construction.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_grow, heap_new, heap_pop, heap_push
from pathbench.kernels.line_of_sight import point_free, segment_free
from pathbench.kernels.octile import DX, DY, move_allowed


@nb.njit(cache=True, inline="always")
def _sees(occ: np.ndarray, px: np.ndarray, py: np.ndarray, a: int, b: int) -> bool:
    return segment_free(occ, px[a], py[a], px[b], py[b])


@nb.njit(cache=True, inline="always")
def _dist(px: np.ndarray, py: np.ndarray, a: int, b: int) -> float:
    return math.hypot(px[b] - px[a], py[b] - py[a])


@nb.njit(cache=True)
def _best_closed_neighbour(occ: np.ndarray, px: np.ndarray, py: np.ndarray, g: np.ndarray,
                           mark: np.ndarray, closed: int, s: int, goal_cell: int) -> int:
    """Lazy Theta*'s fallback parent of ``s``: the closed grid neighbour minimising g + c."""
    h, w = occ.shape
    n = h * w
    if s == n + 1:  # the goal point's only neighbour is the goal cell
        return goal_cell
    x, y = s % w, s // w
    best, best_g = -1, np.inf
    for d in range(8):
        if move_allowed(occ, x, y, DX[d], DY[d]):
            t = (y + DY[d]) * w + x + DX[d]
            if mark[t] == closed and g[t] + _dist(px, py, t, s) < best_g:
                best, best_g = t, g[t] + _dist(px, py, t, s)
    return best


@nb.njit(cache=True)
def _trace(px: np.ndarray, py: np.ndarray, parent: np.ndarray, goal: int) -> np.ndarray:
    """Vertex coordinates from the root of ``parent`` to ``goal``."""
    k = 1
    v = goal
    while parent[v] != v:
        v = parent[v]
        k += 1
    out = np.empty((k, 2))
    v = goal
    for i in range(k - 1, -1, -1):
        out[i, 0], out[i, 1] = px[v], py[v]
        v = parent[v]
    return out


@nb.njit(cache=True)
def vertex_points(h: int, w: int) -> tuple[np.ndarray, np.ndarray]:
    """x and y of the search's vertices on an h x w grid: the cell centres, then two slots
    (``ROOT = n``, ``GOAL = n + 1``) that each search fills with its query points."""
    n = h * w
    px = np.empty(n + 2)
    py = np.empty(n + 2)
    for c in range(n):
        px[c], py[c] = c % w + 0.5, c // w + 0.5
    return px, py


@nb.njit(cache=True)
def theta_star_search(occ: np.ndarray, sx: float, sy: float, gx: float, gy: float,
                      lazy: bool) -> tuple[np.ndarray, int]:
    """Any-angle search from world point (sx, sy) to (gx, gy); Euclidean heuristic.

    ``lazy`` False is Theta* (line of sight checked when a vertex is generated), True is
    Lazy Theta* (assumed when generated, checked once when the vertex is expanded, with the
    best closed neighbour as the fallback parent). Ties on f go to the larger g. Returns
    (path vertices k x 2 from start point to goal point; empty if none) and the number of
    expanded vertices. Allocates its arrays; planners reuse theirs with
    ``theta_star_workspace_search``, which this calls.
    """
    h, w = occ.shape
    px, py = vertex_points(h, w)
    n = px.size
    return theta_star_workspace_search(occ, sx, sy, gx, gy, lazy, px, py, np.empty(n),
                                       np.empty(n, np.int32), np.zeros(n, np.int32), 1)


@nb.njit(cache=True)
def theta_star_workspace_search(occ: np.ndarray, sx: float, sy: float, gx: float, gy: float,
                                lazy: bool, px: np.ndarray, py: np.ndarray, g: np.ndarray,
                                parent: np.ndarray, mark: np.ndarray,
                                stamp: int) -> tuple[np.ndarray, int]:
    """``theta_star_search`` in caller-owned arrays of h * w + 2 entries, kept between
    searches: ``px, py = vertex_points(h, w)`` (the search writes its query points into the
    last two), ``g`` (float64), ``parent`` and ``mark`` (int32). ``mark[v] == stamp``: v
    was reached in this search (``g[v]``, ``parent[v]`` valid), ``stamp + 1``: closed;
    every entry must be below ``stamp`` (as in ``astar.astar_workspace_search``). Same
    results as a search in fresh arrays."""
    h, w = occ.shape
    n = h * w
    root, goal = n, n + 1
    if not (point_free(occ, sx, sy) and point_free(occ, gx, gy)):
        return np.empty((0, 2)), 0
    px[root], py[root], px[goal], py[goal] = sx, sy, gx, gy
    start_cell = int(math.floor(sy)) * w + int(math.floor(sx))
    goal_cell = int(math.floor(gy)) * w + int(math.floor(gx))

    closed = stamp + 1
    g[root], parent[root], mark[root] = 0.0, root, closed
    g[start_cell], parent[start_cell] = _dist(px, py, root, start_cell), root
    mark[start_cell] = stamp
    k1, k2, items = heap_new(1024)
    size = heap_push(k1, k2, items, 0, g[start_cell] + _dist(px, py, start_cell, goal),
                     -g[start_cell], start_cell)
    expansions = 0
    while size > 0:
        s, _, size = heap_pop(k1, k2, items, size)
        if mark[s] == closed:
            continue
        if lazy and not _sees(occ, px, py, parent[s], s):
            parent[s] = _best_closed_neighbour(occ, px, py, g, mark, closed, s, goal_cell)
            g[s] = g[parent[s]] + _dist(px, py, parent[s], s)
        mark[s] = closed
        expansions += 1
        if s == goal:
            return _trace(px, py, parent, goal), expansions
        x, y = s % w, s // w
        for d in range(9):  # 8 grid moves, then the goal point from the goal cell
            if d < 8:
                if not move_allowed(occ, x, y, DX[d], DY[d]):
                    continue
                t = (y + DY[d]) * w + x + DX[d]
            elif s == goal_cell:
                t = goal
            else:
                continue
            if mark[t] == closed:
                continue
            p = parent[s]
            if lazy or _sees(occ, px, py, p, t):  # path 2: straight from the parent
                cand = g[p] + _dist(px, py, p, t)
            else:  # path 1: through s
                p = s
                cand = g[s] + _dist(px, py, s, t)
            if mark[t] != stamp or cand < g[t]:  # not reached yet: g[t] is infinite
                g[t], parent[t], mark[t] = cand, p, stamp
                if size == k1.shape[0]:
                    k1, k2, items = heap_grow(k1, k2, items)
                size = heap_push(k1, k2, items, size, cand + _dist(px, py, t, goal), -cand, t)
    return np.empty((0, 2)), expansions
