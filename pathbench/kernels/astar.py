"""A* / Dijkstra on the 8-connected grid without corner cutting (numba)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import int_key
from pathbench.kernels.octile import COST, DX, DY, cell_moves, octile, padded, trace_back
from pathbench.kernels.open_list import open_clear, open_lower, open_pop, open_push, open_words
from pathbench.kernels.polyline import tidy_polyline


@nb.njit(cache=True)
def astar_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                 weight: float) -> tuple[np.ndarray, int]:
    """Search from cell (sx, sy) to (gx, gy); ``weight`` (>= 0) scales the octile heuristic.

    weight = 1 is A* (optimal, the heuristic is consistent), weight = 0 is Dijkstra.
    Cells are expanded in the order (f ascending, g descending, cell index ascending)
    (``kernels.open_list``): a defined order, so the path and the count do not depend on
    the queue. Returns (cells of the path, k x 2; empty if there is none) and the number of
    expanded nodes. Allocates its arrays; planners reuse theirs with
    ``astar_workspace_search``, which this calls.
    """
    pad = padded(occ)  # moves tested as in move_allowed: no O(cells) mask build per call
    n = pad.size
    return astar_workspace_search(pad, sx, sy, gx, gy, weight, np.empty(n),
                                  np.empty(n, np.int32), np.zeros(n, np.int32),
                                  np.empty(open_words(n), np.int64), np.empty(n, np.int32), 1)


@nb.njit(cache=True)
def astar_workspace_search(moves: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                           weight: float, g: np.ndarray, parent: np.ndarray, mark: np.ndarray,
                           heap: np.ndarray, pos: np.ndarray,
                           stamp: int) -> tuple[np.ndarray, int]:
    """``astar_search`` in caller-owned arrays; ``moves = octile.move_masks(padded(occ))``
    (or ``padded(occ)`` itself, whose moves are then made for each expanded cell:
    ``octile.cell_moves``; the same search).

    ``g`` (float64), ``parent``, ``mark`` and ``pos`` (int32) have ``moves.size``
    entries, indexed like ``moves.ravel()``, and keep their contents between searches:
    ``mark[v] == stamp`` means v was reached in this search and is on the open list (so
    ``g[v]``, ``parent[v]`` and ``pos[v]`` are valid), ``stamp + 1`` that it is closed,
    and anything smaller is left from an earlier search. So every entry of ``mark`` must
    be below ``stamp``: raise the stamp by 2 per search and nothing is cleared between
    them. ``heap`` is the open list's storage (``open_list.open_list(moves.size)``, or
    ``open_words(moves.size)`` int64 words, better 64-byte aligned): one entry per open
    cell, so it never fills. Same results as a search in fresh arrays. The list compares
    the keys (f, -g, cell) as integers (``heap.int_key``), which orders them like the
    floats since f, g >= 0.
    """
    if not weight >= 0.0:
        raise ValueError("astar: the heuristic weight must be >= 0")
    if heap.size < open_words(moves.size) or pos.size < moves.size:
        raise ValueError("astar: the open list needs open_words(cells) words and pos a cell each")
    wp = moves.shape[1]
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start] = 0.0
    parent[start] = start
    mark[start] = stamp
    h0 = weight * octile(sx, sy, gx, gy)
    size = open_push(heap, pos, open_clear(heap), int_key(h0), ~int_key(0.0), start)
    expansions = _expand(moves.reshape(-1), wp, goal, gx, gy, weight, g, parent, mark, heap,
                         pos, stamp, size)
    if mark[goal] == stamp + 1:
        cells = trace_back(parent, goal, wp)
        cells -= 1  # padded -> map cells
        return cells, expansions
    return np.empty((0, 2), np.int64), expansions


@nb.njit(cache=True)
def _expand(legal: np.ndarray, wp: int, goal: int, gx: int, gy: int, weight: float,
            g: np.ndarray, parent: np.ndarray, mark: np.ndarray, heap: np.ndarray,
            pos: np.ndarray, stamp: int, size: int) -> int:
    """The loop of ``astar_workspace_search`` on the open list ``heap`` of ``size``
    entries, until the goal is closed or the list is empty; returns the expansions, one
    per pop. A cell reached again more cheaply while open is lowered in place
    (``open_list.open_lower``). Cell indices are unsigned: no negative-index wraparound
    per access."""
    offset = (DY * wp + DX).astype(np.uint64)  # negative offsets wrap, as they should
    closed = stamp + 1
    expansions = 0
    while size > 0:
        item, size = open_pop(heap, pos, size)
        node = np.uint64(item)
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
            listed = mv == stamp
            if listed and not cand < g[v]:
                continue
            g[v] = cand
            parent[v] = item
            mark[v] = stamp
            f = cand + weight * octile(x + DX[d], y + DY[d], gx, gy)
            if listed:
                open_lower(heap, pos, int_key(f), ~int_key(cand), np.int64(v))
            else:
                size = open_push(heap, pos, size, int_key(f), ~int_key(cand), np.int64(v))
    return expansions


@nb.njit(cache=True)
def astar_workspace_path(moves: np.ndarray, x0: float, y0: float, x1: float, y1: float,
                         weight: float, g: np.ndarray, parent: np.ndarray, mark: np.ndarray,
                         heap: np.ndarray, pos: np.ndarray, stamp: int) -> tuple[np.ndarray, int]:
    """``astar_workspace_search`` between the cells of world points (x0, y0) and (x1, y1),
    returned as the world polyline the planners report: start, the cell centres, goal,
    repeats dropped (``polyline.tidy_polyline``); 0 x 2 if there is no path. One compiled
    call for what a planner's query needs."""
    cells, expansions = astar_workspace_search(moves, math.floor(x0), math.floor(y0),
                                               math.floor(x1), math.floor(y1), weight,
                                               g, parent, mark, heap, pos, stamp)
    if cells.shape[0] == 0:
        return np.empty((0, 2)), expansions
    return tidy_polyline(cells, 0.5, x0, y0, x1, y1), expansions
