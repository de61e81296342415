"""A* / Dijkstra on the 8-connected grid without corner cutting (numba)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import entry_grow, entry_heap, flat_pop, flat_push, int_key
from pathbench.kernels.octile import COST, DX, DY, cell_moves, octile, padded, trace_back
from pathbench.kernels.polyline import tidy_polyline


@nb.njit(cache=True)
def astar_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                 weight: float) -> tuple[np.ndarray, int]:
    """Search from cell (sx, sy) to (gx, gy); ``weight`` (>= 0) scales the octile heuristic.

    weight = 1 is A* (optimal, the heuristic is consistent), weight = 0 is Dijkstra.
    Ties on f are broken towards the larger g. Returns (cells of the path, k x 2; empty if
    there is none) and the number of expanded nodes. Allocates its arrays; planners reuse
    theirs with ``astar_workspace_search``, which this calls.
    """
    pad = padded(occ)  # moves tested as in move_allowed: no O(cells) mask build per call
    n = pad.size
    return astar_workspace_search(pad, sx, sy, gx, gy, weight, np.empty(n),
                                  np.empty(n, np.int32), np.zeros(n, np.int32),
                                  entry_heap(1024), 1)


@nb.njit(cache=True)
def astar_workspace_search(moves: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                           weight: float, g: np.ndarray, parent: np.ndarray, mark: np.ndarray,
                           heap: np.ndarray, stamp: int) -> tuple[np.ndarray, int]:
    """``astar_search`` in caller-owned arrays; ``moves = octile.move_masks(padded(occ))``
    (or ``padded(occ)`` itself, whose moves are then made for each expanded cell:
    ``octile.cell_moves``; the same search).

    ``g`` (float64), ``parent`` and ``mark`` (int32) have ``moves.size`` entries, indexed
    like ``moves.ravel()``, and keep their contents between searches: ``mark[v] == stamp``
    means v was reached in this search (so ``g[v]`` and ``parent[v]`` are valid),
    ``stamp + 1`` that it is closed, and anything smaller is left from an earlier search.
    So every entry of ``mark`` must be below ``stamp``: raise the stamp by 2 per search
    and nothing is cleared between them. ``heap`` is ``heap.entry_heap`` storage, any
    capacity (a search that fills it continues in a larger copy of its own). Same results
    as a search in fresh arrays. The heap compares the keys (f, -g) as integers
    (``heap.int_key``), which orders them like the floats since f, g >= 0.
    """
    if not weight >= 0.0:
        raise ValueError("astar: the heuristic weight must be >= 0")
    wp = moves.shape[1]
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start] = 0.0
    parent[start] = start
    mark[start] = stamp
    h0 = weight * octile(sx, sy, gx, gy)
    size = flat_push(heap.reshape(-1), 0, int_key(h0), ~int_key(0.0), start)
    expansions = 0
    while True:
        size, expansions = _expand(moves.reshape(-1), wp, goal, gx, gy, weight, g, parent,
                                   mark, heap.reshape(-1), stamp, size, expansions)
        if mark[goal] == stamp + 1:
            cells = trace_back(parent, goal, wp)
            cells -= 1  # padded -> map cells
            return cells, expansions
        if size == 0:
            return np.empty((0, 2), np.int64), expansions
        heap = entry_grow(heap)


@nb.njit(cache=True)
def _expand(legal: np.ndarray, wp: int, goal: int, gx: int, gy: int, weight: float,
            g: np.ndarray, parent: np.ndarray, mark: np.ndarray, heap: np.ndarray,
            stamp: int, size: int, expansions: int) -> tuple[int, int]:
    """The loop of ``astar_workspace_search`` on the open list ``heap[:3 * size]`` (the flat
    view of its storage: ``kernels.heap.flat_pop``), until the goal is closed, the list is
    empty, or it has no room for one more expansion's 8 pushes (the caller grows it and
    calls again); returns (size, expansions). A function of its own so that no array is
    reassigned in the loop: numba would count references to the heap on every expansion
    (two calls into its runtime). Cell indices are unsigned: no negative-index wraparound
    per access."""
    offset = (DY * wp + DX).astype(np.uint64)  # negative offsets wrap, as they should
    closed = stamp + 1
    room = heap.shape[0] // 3 - 7  # a pop, then up to 8 pushes
    while 0 < size <= room:
        item, size = flat_pop(heap, size)
        node = np.uint64(item)
        if mark[node] == closed:
            continue
        mark[node] = closed
        expansions += 1
        if item == goal:
            break
        x, y = item % wp - 1, item // wp - 1
        gn = g[node]
        allowed = cell_moves(legal, item, wp)  # bit d: octile.move_allowed, direction d
        for d in range(8):
            if not (allowed >> d) & 1:
                continue
            v = node + offset[d]
            mv = mark[v]
            if mv == closed:
                continue
            cand = gn + COST[d]
            if mv != stamp or cand < g[v]:
                g[v] = cand
                parent[v] = item
                mark[v] = stamp
                f = cand + weight * octile(x + DX[d], y + DY[d], gx, gy)
                size = flat_push(heap, size, int_key(f), ~int_key(cand), np.int64(v))
    return size, expansions


@nb.njit(cache=True)
def astar_workspace_path(moves: np.ndarray, x0: float, y0: float, x1: float, y1: float,
                         weight: float, g: np.ndarray, parent: np.ndarray, mark: np.ndarray,
                         heap: np.ndarray, stamp: int) -> tuple[np.ndarray, int]:
    """``astar_workspace_search`` between the cells of world points (x0, y0) and (x1, y1),
    returned as the world polyline the planners report: start, the cell centres, goal,
    repeats dropped (``polyline.tidy_polyline``); 0 x 2 if there is no path. One compiled
    call for what a planner's query needs."""
    cells, expansions = astar_workspace_search(moves, math.floor(x0), math.floor(y0),
                                               math.floor(x1), math.floor(y1), weight,
                                               g, parent, mark, heap, stamp)
    if cells.shape[0] == 0:
        return np.empty((0, 2)), expansions
    return tidy_polyline(cells, 0.5, x0, y0, x1, y1), expansions
