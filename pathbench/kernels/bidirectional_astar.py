"""Bidirectional A* on the 8-connected grid without corner cutting (numba).

Side 0 searches forward from the start towards the goal, side 1 backward from the goal
towards the start; moves are symmetric, so both use the same moves and the octile
heuristic towards their own target. Stopping rule: Pohl's (1971) BHPA condition, stop
once mu <= max(min f_forward, min f_backward), where mu is the cheapest start-goal
connection seen so far (I. Pohl, "Bi-directional search", Machine Intelligence 6,
1971; see also Kaindl & Kainz, JAIR 7, 1997). With consistent heuristics this makes mu
the optimal length. Side choice: Pohl's cardinality criterion, expand the side whose
heap is smaller (heap sizes count stale entries; ties go forward).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_pop, heap_push
from pathbench.kernels.octile import COST, DX, DY, move_allowed, octile, trace_back


@nb.njit(cache=True)
def _grow(k1: np.ndarray, k2: np.ndarray,
          items: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Copies of the two-row heap arrays with twice the capacity."""
    n = k1.shape[1]
    a = np.empty((2, 2 * n), np.float64)
    b = np.empty((2, 2 * n), np.float64)
    c = np.empty((2, 2 * n), np.int64)
    a[:, :n] = k1
    b[:, :n] = k2
    c[:, :n] = items
    return a, b, c


@nb.njit(cache=True)
def bidirectional_astar_search(occ: np.ndarray, sx: int, sy: int, gx: int,
                               gy: int) -> tuple[np.ndarray, int]:
    """Optimal path from cell (sx, sy) to (gx, gy), joined at the best meeting cell.

    Returns (cells of the path, k x 2; empty if there is none) and the number of nodes
    expanded by both sides together.
    """
    h, w = occ.shape
    n = h * w
    start, goal = sy * w + sx, gy * w + gx
    if start == goal:
        return np.array([[sx, sy]], np.int64), 0
    g = np.full((2, n), np.inf)
    parent = np.full((2, n), -1, np.int64)
    closed = np.zeros((2, n), np.bool_)
    target_x = np.array([gx, sx])
    target_y = np.array([gy, sy])
    k1 = np.empty((2, 1024), np.float64)  # row s is side s's heap
    k2 = np.empty((2, 1024), np.float64)
    items = np.empty((2, 1024), np.int64)
    size = np.zeros(2, np.int64)
    for s, root in ((0, start), (1, goal)):
        g[s, root] = 0.0
        parent[s, root] = root
        size[s] = heap_push(k1[s], k2[s], items[s], 0, octile(sx, sy, gx, gy), 0.0, root)
    mu, meet = np.inf, -1
    expansions = 0
    while True:
        for s in range(2):  # drop entries of closed nodes so the tops are the true min f
            while size[s] > 0 and closed[s, items[s, 0]]:
                _, _, size[s] = heap_pop(k1[s], k2[s], items[s], size[s])
        top_f = k1[0, 0] if size[0] > 0 else np.inf
        top_b = k1[1, 0] if size[1] > 0 else np.inf
        if mu <= max(top_f, top_b):
            break
        s = 0 if size[0] <= size[1] else 1
        node, _, size[s] = heap_pop(k1[s], k2[s], items[s], size[s])
        closed[s, node] = True
        expansions += 1
        x, y = node % w, node // w
        for d in range(8):
            if not move_allowed(occ, x, y, DX[d], DY[d]):
                continue
            nx, ny = x + DX[d], y + DY[d]
            v = ny * w + nx
            if closed[s, v]:
                continue
            cand = g[s, node] + COST[d]
            if cand < g[s, v]:
                g[s, v] = cand
                parent[s, v] = node
                if size[s] == k1.shape[1]:
                    k1, k2, items = _grow(k1, k2, items)
                f = cand + octile(nx, ny, target_x[s], target_y[s])
                size[s] = heap_push(k1[s], k2[s], items[s], size[s], f, -cand, v)
                if cand + g[1 - s, v] < mu:
                    mu, meet = cand + g[1 - s, v], v
    if meet < 0:
        return np.empty((0, 2), np.int64), expansions
    forward = trace_back(parent[0], meet, w)  # start .. meet
    backward = trace_back(parent[1], meet, w)  # goal .. meet
    return np.concatenate((forward, backward[-2::-1])), expansions
