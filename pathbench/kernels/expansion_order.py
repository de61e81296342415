"""The order in which A* / Dijkstra expand cells, for drawing a search (numba).

``kernels.astar.astar_workspace_search`` step for step (same heap, same keys (f, -g), same
moves), but it records every expanded cell instead of tracing the path back. A test checks
that it expands exactly as many cells as the planners report.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.heap import bits_key, heap_grow, heap_new_bits, heap_pop, heap_push
from pathbench.kernels.octile import COST, DX, DY, octile, padded


@nb.njit(cache=True)
def expansion_order(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                    weight: float) -> np.ndarray:
    """Cells (k x 2, x and y) in the order a weighted A* from (sx, sy) to (gx, gy) expands
    them, the goal last when it is reached; weight 1 is A*, 0 Dijkstra."""
    pad = padded(occ)
    wp = pad.shape[1]
    blocked = pad.reshape(-1)
    n = blocked.size
    g = np.full(n, np.inf)
    closed = np.zeros(n, np.bool_)
    offset = DY * wp + DX
    order = np.empty((n, 2), np.int64)
    k1, k2, items = heap_new_bits(1024)
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start] = 0.0
    size = heap_push(k1, k2, items, 0, bits_key(weight * octile(sx, sy, gx, gy)),
                     ~bits_key(0.0), start)
    count = 0
    while size > 0:
        node, _, size = heap_pop(k1, k2, items, size)
        if closed[node]:
            continue
        closed[node] = True
        x, y = node % wp - 1, node // wp - 1
        order[count, 0], order[count, 1] = x, y
        count += 1
        if node == goal:
            break
        if size + 8 > k1.shape[0]:
            k1, k2, items = heap_grow(k1, k2, items)
        for d in range(8):  # a diagonal needs both side cells free
            v = node + offset[d]
            if blocked[v] or (d >= 4 and (blocked[node + DX[d]] or blocked[node + DY[d] * wp])):
                continue
            cand = g[node] + COST[d]
            if not closed[v] and cand < g[v]:
                g[v] = cand
                f = cand + weight * octile(x + DX[d], y + DY[d], gx, gy)
                size = heap_push(k1, k2, items, size, bits_key(f), ~bits_key(cand), v)
    return order[:count].copy()
