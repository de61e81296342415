"""The order in which A* / Dijkstra expand cells, for drawing a search (numba).

``kernels.astar.astar_workspace_search`` step for step (the same open list in the same
order (f, -g, cell), same moves), but it records every expanded cell instead of tracing
the path back. A test checks that it expands exactly as many cells as the planners report.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.heap import int_key
from pathbench.kernels.octile import COST, DX, DY, octile, padded
from pathbench.kernels.open_list import open_clear, open_lower, open_pop, open_push, open_words

_OPEN, _CLOSED = 1, 2


@nb.njit(cache=True)
def expansion_order(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                    weight: float) -> np.ndarray:
    """Cells (k x 2, x and y) in the order a weighted A* from (sx, sy) to (gx, gy) expands
    them, the goal last when it is reached; weight 1 is A*, 0 Dijkstra."""
    pad = padded(occ)
    wp = pad.shape[1]
    blocked = pad.reshape(-1)
    n = blocked.size
    g = np.empty(n)
    state = np.zeros(n, np.int8)  # 0 unreached, _OPEN, _CLOSED
    offset = DY * wp + DX
    order = np.empty((n, 2), np.int64)
    heap, pos = np.empty(open_words(n), np.int64), np.empty(n, np.int32)
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start] = 0.0
    state[start] = _OPEN
    size = open_push(heap, pos, open_clear(heap), int_key(weight * octile(sx, sy, gx, gy)),
                     ~int_key(0.0), start)
    count = 0
    while size > 0:
        node, size = open_pop(heap, pos, size)
        state[node] = _CLOSED
        x, y = node % wp - 1, node // wp - 1
        order[count, 0], order[count, 1] = x, y
        count += 1
        if node == goal:
            break
        for d in range(8):  # a diagonal needs both side cells free
            v = node + offset[d]
            if blocked[v] or (d >= 4 and (blocked[node + DX[d]] or blocked[node + DY[d] * wp])):
                continue
            cand = g[node] + COST[d]
            if state[v] == _CLOSED or (state[v] == _OPEN and not cand < g[v]):
                continue
            g[v] = cand
            f = cand + weight * octile(x + DX[d], y + DY[d], gx, gy)
            if state[v] == _OPEN:
                open_lower(heap, pos, int_key(f), ~int_key(cand), v)
            else:
                state[v] = _OPEN
                size = open_push(heap, pos, size, int_key(f), ~int_key(cand), v)
    return order[:count].copy()
