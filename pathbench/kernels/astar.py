"""A* / Dijkstra on the 8-connected grid without corner cutting (numba)."""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_grow, heap_new, heap_pop, heap_push
from pathbench.kernels.octile import COST, DX, DY, move_allowed, octile, trace_back


@nb.njit(cache=True)
def astar_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                 weight: float) -> tuple[np.ndarray, int]:
    """Search from cell (sx, sy) to (gx, gy); ``weight`` scales the octile heuristic.

    weight = 1 is A* (optimal, the heuristic is consistent), weight = 0 is Dijkstra.
    Ties on f are broken towards the larger g. Returns (cells of the path, k x 2; empty if
    there is none) and the number of expanded nodes.
    """
    h, w = occ.shape
    n = h * w
    g = np.full(n, np.inf)
    parent = np.full(n, -1, np.int64)
    closed = np.zeros(n, np.bool_)
    k1, k2, items = heap_new(1024)
    start, goal = sy * w + sx, gy * w + gx
    g[start] = 0.0
    parent[start] = start
    size = heap_push(k1, k2, items, 0, weight * octile(sx, sy, gx, gy), 0.0, start)
    expansions = 0
    while size > 0:
        node, _, size = heap_pop(k1, k2, items, size)
        if closed[node]:
            continue
        closed[node] = True
        expansions += 1
        if node == goal:
            return trace_back(parent, goal, w), expansions
        x, y = node % w, node // w
        for d in range(8):
            if not move_allowed(occ, x, y, DX[d], DY[d]):
                continue
            nx, ny = x + DX[d], y + DY[d]
            nb_ = ny * w + nx
            if closed[nb_]:
                continue
            cand = g[node] + COST[d]
            if cand < g[nb_]:
                g[nb_] = cand
                parent[nb_] = node
                if size == k1.shape[0]:
                    k1, k2, items = heap_grow(k1, k2, items)
                size = heap_push(k1, k2, items, size, cand + weight * octile(nx, ny, gx, gy), -cand, nb_)
    return np.empty((0, 2), np.int64), expansions
