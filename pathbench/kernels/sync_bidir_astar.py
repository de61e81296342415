"""Synchronous bidirectional A* with direction-evaluation pruning (numba).

Sun & Wang 2021, section 2.1 (Fig. 1) and 2.2 (eqs 2-4); the readings of the text are
listed in :class:`pathbench.planners.sync_bidir.SyncBidirAStar`. Side 0 searches from the
start, side 1 from the goal. OPEN is a plain list scanned for its best node, because the
heuristic's target moves every step (a heap's keys would go stale).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.octile import COST, DX, DY, move_allowed, octile, trace_back


@nb.njit(cache=True)
def _pop_best(side: int, g: np.ndarray, fkey: np.ndarray, olist: np.ndarray,
              osize: np.ndarray, w: int, tx: int, ty: int, retarget: bool) -> int:
    """Remove and return the OPEN node of least f, or -1 if OPEN is empty.

    f = g + octile distance to cell (tx, ty) if ``retarget``, else the f stored at push
    time. Ties go to the larger g, then the smaller cell index, so the choice does not
    depend on the order of the list.
    """
    best_i, best_f, best_g, best_m = -1, np.inf, -np.inf, -1
    for i in range(osize[side]):
        m = olist[side, i]
        f = g[side, m] + octile(m % w, m // w, tx, ty) if retarget else fkey[side, m]
        if f < best_f or (f == best_f and (g[side, m] > best_g
                                           or (g[side, m] == best_g and m < best_m))):
            best_i, best_f, best_g, best_m = i, f, g[side, m], m
    if best_i < 0:
        return -1
    node = olist[side, best_i]
    osize[side] -= 1
    olist[side, best_i] = olist[side, osize[side]]
    return node


@nb.njit(cache=True)
def _expand(occ: np.ndarray, side: int, g: np.ndarray, parent: np.ndarray, closed: np.ndarray,
            fkey: np.ndarray, olist: np.ndarray, osize: np.ndarray, tx: int, ty: int,
            rx: float, ry: float, min_cos: float, prune: bool, retarget: bool) -> tuple[int, int]:
    """One expansion of ``side``, its heuristic aimed at cell (tx, ty).

    Returns (expanded node, or -1 if OPEN is empty; a neighbour closed by the other side,
    or -1). A child enters OPEN only if D = cos(move, (rx, ry)) >= min_cos (eqs 2-4), or
    always when ``prune`` is False.
    """
    w = occ.shape[1]
    node = _pop_best(side, g, fkey, olist, osize, w, tx, ty, retarget)
    if node < 0:
        return -1, -1
    closed[side, node] = True
    x, y = node % w, node // w
    other = 1 - side
    meet, meet_cost = -1, np.inf
    for d in range(8):
        if move_allowed(occ, x, y, DX[d], DY[d]):
            m = (y + DY[d]) * w + x + DX[d]
            c = COST[d] + g[other, m]
            if closed[other, m] and (c < meet_cost or (c == meet_cost and m < meet)):
                meet, meet_cost = m, c
    if meet >= 0:
        return node, meet
    ref = math.hypot(rx, ry)
    for d in range(8):
        if not move_allowed(occ, x, y, DX[d], DY[d]):
            continue
        nx, ny = x + DX[d], y + DY[d]
        m = ny * w + nx
        if closed[side, m]:
            continue
        if prune and (DX[d] * rx + DY[d] * ry) / (COST[d] * ref) < min_cos:
            continue
        cand = g[side, node] + COST[d]
        if cand < g[side, m]:
            if not np.isfinite(g[side, m]):
                olist[side, osize[side]] = m
                osize[side] += 1
            g[side, m] = cand
            parent[side, m] = node
            fkey[side, m] = cand + octile(nx, ny, tx, ty)
    return node, -1


@nb.njit(cache=True)
def sync_bidir_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int, rx: float,
                      ry: float, min_cos: float, prune: bool,
                      retarget: bool) -> tuple[np.ndarray, int, int, int]:
    """Search cell (sx, sy) -> (gx, gy); (rx, ry) is the start -> goal reference vector.

    Step k expands one node forward, aimed at the node the backward search expanded in
    step k - 1 (the goal in step 1), then one backward, aimed at the forward node of step
    k - 1 (the start) and pruned against (-rx, -ry). A side with an empty OPEN skips its
    turn. Stops when an expanded node has a neighbour closed by the other side. Returns
    (path cells k x 2, empty if the searches never met; the meeting cell's index, the
    neighbour that was closed by the other side, or -1; forward and backward expansions).
    """
    h, w = occ.shape
    n = h * w
    start, goal = sy * w + sx, gy * w + gx
    if start == goal:
        cells = np.empty((1, 2), np.int64)
        cells[0, 0], cells[0, 1] = sx, sy
        return cells, start, 0, 0
    g = np.full((2, n), np.inf)
    fkey = np.full((2, n), np.inf)
    parent = np.full((2, n), -1, np.int64)
    closed = np.zeros((2, n), np.bool_)
    olist = np.empty((2, n), np.int64)
    osize = np.ones(2, np.int64)
    olist[0, 0], olist[1, 0] = start, goal
    g[0, start], g[1, goal] = 0.0, 0.0
    fkey[0, start] = fkey[1, goal] = octile(sx, sy, gx, gy)
    parent[0, start], parent[1, goal] = start, goal
    last = np.array([start, goal])  # each side's most recently expanded node
    expanded = np.zeros(2, np.int64)
    while osize[0] > 0 or osize[1] > 0:
        targets = (last[1], last[0])  # fixed for the whole step: both update simultaneously
        for side in range(2):
            t = targets[side]
            sign = 1.0 - 2.0 * side
            node, meet = _expand(occ, side, g, parent, closed, fkey, olist, osize, t % w,
                                 t // w, sign * rx, sign * ry, min_cos, prune, retarget)
            if node < 0:
                continue
            expanded[side] += 1
            last[side] = node
            if meet >= 0:
                fwd, bwd = (node, meet) if side == 0 else (meet, node)
                return _join(parent, fwd, bwd, w), meet, expanded[0], expanded[1]
    return np.empty((0, 2), np.int64), -1, expanded[0], expanded[1]


@nb.njit(cache=True)
def _join(parent: np.ndarray, fwd: int, bwd: int, w: int) -> np.ndarray:
    """Cells start..fwd from the forward tree, then bwd..goal from the backward tree."""
    head = trace_back(parent[0], fwd, w)
    tail = trace_back(parent[1], bwd, w)[::-1]
    return np.concatenate((head, tail))
