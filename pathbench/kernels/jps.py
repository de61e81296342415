"""Jump Point Search on the 8-connected grid without corner cutting (numba).

Harabor & Grastien, "Online graph pruning for pathfinding on grid maps", AAAI 2011,
with pruning rules re-derived for moves without corner cutting (a diagonal step needs
both side cells free; the move set of Harabor & Grastien, "Improving jump point
search", ICAPS 2014). With that rule:

* a diagonal step has no forced neighbours: every cell a diagonal arrival could reach
  is reached at least as cheaply without it;
* a straight step in direction d (arriving from the cell behind) forces the side cell s
  and the diagonal d + s when the cell behind-and-beside (behind + s) is blocked and
  the side cell is free: the parent cannot step diagonally to the side cell itself.

Jumps: a straight jump stops at the goal or at a cell with a forced neighbour; a
diagonal jump stops at the goal or at a cell from which one of its two straight
components reaches a jump point. Successors of a jump point reached in direction d are
d's natural moves (d for a straight d; d and its two straight components for a
diagonal d) plus the forced ones; the start expands all 8 directions.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import entry_grow, entry_heap, entry_pop, entry_push, int_key
from pathbench.kernels.octile import DX, DY, octile, padded, trace_back
from pathbench.kernels.polyline import tidy_polyline


@nb.njit(cache=True, inline="always")
def _sign(v: int) -> int:
    return (v > 0) - (v < 0)


@nb.njit(cache=True, inline="always")
def _forced(blocked: np.ndarray, q: int, d: int, wp: int) -> bool:
    """Does a straight step in direction d (0-3, as ``octile.DX``/``DY``) onto free padded
    cell q force a neighbour? (A free side cell whose behind-and-beside cell is blocked.)"""
    if d == 0 or d == 2:
        back = q - DX[d]
        return (not blocked[q + wp] and blocked[back + wp]) or (
            not blocked[q - wp] and blocked[back - wp])
    back = q - DY[d] * wp
    return (not blocked[q + 1] and blocked[back + 1]) or (not blocked[q - 1] and blocked[back - 1])


@nb.njit(cache=True)
def jump_table(pad: np.ndarray) -> np.ndarray:
    """Straight jump distances of a padded grid (``octile.padded``), int32, 4 x pad.size.

    For free cell p and straight direction d: k > 0 if the k-th cell along d is the first
    with a forced neighbour (a jump point if the goal is not nearer); -k <= 0 if the
    (k + 1)-th cell is blocked first. One sweep per direction; a straight jump is then
    one lookup plus the goal test (the idea of JPS+, Harabor & Grastien, ICAPS 2014).
    """
    wp = pad.shape[1]
    blocked = pad.reshape(-1)
    n = blocked.size
    table = np.zeros((4, n), np.int32)
    for d in range(4):
        step = DY[d] * wp + DX[d]
        t = table[d]
        for i in range(n):
            p = n - 1 - i if step > 0 else i  # the cell ahead of p is done first
            if blocked[p]:
                continue
            q = p + step
            if blocked[q]:
                t[p] = 0
            elif _forced(blocked, q, d, wp):
                t[p] = 1
            else:
                t[p] = t[q] + 1 if t[q] > 0 else t[q] - 1
    return table


@nb.njit(cache=True, inline="always")
def _jump_straight(table: np.ndarray, p: int, x: int, y: int, d: int, wp: int, goal: int,
                   gx: int, gy: int) -> int:
    """Jump from padded cell p = (x, y) along straight direction d; the jump point, or -1
    if none. (gx, gy) is the padded goal cell ``goal``."""
    v = table[d, p]
    reach = v if v > 0 else -v
    dx, dy = DX[d], DY[d]
    if dx != 0:
        k = (gx - x) * dx
        if gy == y and 0 < k <= reach:
            return goal
    else:
        k = (gy - y) * dy
        if gx == x and 0 < k <= reach:
            return goal
    if v > 0:
        return p + v * (dy * wp + dx)
    return -1


@nb.njit(cache=True)
def _jump_diagonal(blocked: np.ndarray, table: np.ndarray, p: int, x: int, y: int, dx: int,
                   dy: int, wp: int, goal: int, gx: int, gy: int) -> int:
    """Jump from padded cell p = (x, y) along the diagonal (dx, dy); the jump point, or -1
    if none."""
    dh = 1 - dx  # straight direction index of (dx, 0): 0 for +x, 2 for -x
    dv = 2 - dy  # of (0, dy): 1 for +y, 3 for -y
    while True:
        if blocked[p + dx] or blocked[p + dy * wp] or blocked[p + dx + dy * wp]:
            return -1
        p += dx + dy * wp
        x += dx
        y += dy
        if p == goal:
            return p
        if (_jump_straight(table, p, x, y, dh, wp, goal, gx, gy) >= 0
                or _jump_straight(table, p, x, y, dv, wp, goal, gx, gy) >= 0):
            return p


@nb.njit(cache=True, inline="always")
def _successor(blocked: np.ndarray, p: int, wp: int, px: int, py: int, ex: int,
               ey: int) -> bool:
    """Is direction (ex, ey) a successor of padded cell p, reached in direction (px, py)?"""
    if px == 0 and py == 0:  # the start
        return True
    if px != 0 and py != 0:  # diagonal: its natural moves only
        return (ex == px and ey == py) or (ex == px and ey == 0) or (ex == 0 and ey == py)
    if px != 0:  # horizontal: straight on, or towards a side whose behind cell is blocked
        if ey == 0:
            return ex == px
        return ex != -px and blocked[p - px + ey * wp]
    if ex == 0:  # vertical
        return ey == py
    return ey != -py and blocked[p + ex - py * wp]


@nb.njit(cache=True)
def _interpolate(jumps: np.ndarray) -> np.ndarray:
    """Every cell on the straight and diagonal runs between consecutive jump points."""
    n = 1
    for i in range(jumps.shape[0] - 1):
        n += max(abs(jumps[i + 1, 0] - jumps[i, 0]), abs(jumps[i + 1, 1] - jumps[i, 1]))
    cells = np.empty((n, 2), np.int64)
    cells[0] = jumps[0]
    k = 1
    for i in range(jumps.shape[0] - 1):
        dx = _sign(jumps[i + 1, 0] - jumps[i, 0])
        dy = _sign(jumps[i + 1, 1] - jumps[i, 1])
        while cells[k - 1, 0] != jumps[i + 1, 0] or cells[k - 1, 1] != jumps[i + 1, 1]:
            cells[k, 0] = cells[k - 1, 0] + dx
            cells[k, 1] = cells[k - 1, 1] + dy
            k += 1
    return cells


@nb.njit(cache=True)
def jps_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int) -> tuple[np.ndarray, int]:
    """A* over jump points from cell (sx, sy) to (gx, gy); ties on f go to the larger g.

    Returns (every cell of the path, k x 2; empty if there is none) and the number of
    jump points expanded. Allocates its arrays; planners reuse theirs (and the grid's
    ``jump_table``) with ``jps_workspace_search``, which this calls.
    """
    pad = padded(occ)
    n = pad.size
    return jps_workspace_search(pad, jump_table(pad), sx, sy, gx, gy, np.empty(n),
                                np.empty(n, np.int32), np.zeros(n, np.int32),
                                entry_heap(1024), 1)


@nb.njit(cache=True)
def jps_workspace_search(pad: np.ndarray, table: np.ndarray, sx: int, sy: int, gx: int, gy: int,
                         g: np.ndarray, parent: np.ndarray, mark: np.ndarray, heap: np.ndarray,
                         stamp: int) -> tuple[np.ndarray, int]:
    """``jps_search`` on ``pad = octile.padded(occ)`` and ``table = jump_table(pad)``, in
    caller-owned arrays of ``pad.size`` entries; ``g``, ``parent``, ``mark``, ``heap`` and
    ``stamp`` work as in ``astar.astar_workspace_search``."""
    wp = pad.shape[1]
    blocked = pad.reshape(-1)
    closed = stamp + 1
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start] = 0.0
    parent[start] = start
    mark[start] = stamp
    size = entry_push(heap, 0, int_key(octile(sx, sy, gx, gy)), ~int_key(0.0), start)
    expansions = 0
    while size > 0:
        node, size = entry_pop(heap, size)
        if mark[node] == closed:
            continue
        mark[node] = closed
        expansions += 1
        if node == goal:
            jumps = trace_back(parent, goal, wp)
            jumps -= 1  # padded -> map cells
            return _interpolate(jumps), expansions
        x, y = node % wp, node // wp
        px = _sign(x - parent[node] % wp)
        py = _sign(y - parent[node] // wp)
        while size + 8 > heap.shape[0]:  # room for this node's pushes
            heap = entry_grow(heap)
        for d in range(8):
            ex, ey = DX[d], DY[d]
            if not _successor(blocked, node, wp, px, py, ex, ey):
                continue
            if d >= 4:
                jp = _jump_diagonal(blocked, table, node, x, y, ex, ey, wp, goal, gx + 1, gy + 1)
            else:
                jp = _jump_straight(table, node, x, y, d, wp, goal, gx + 1, gy + 1)
            if jp < 0 or mark[jp] == closed:
                continue
            jx, jy = jp % wp, jp // wp
            cand = g[node] + octile(x, y, jx, jy)
            if mark[jp] != stamp or cand < g[jp]:
                g[jp] = cand
                parent[jp] = node
                mark[jp] = stamp
                size = entry_push(heap, size, int_key(cand + octile(jx - 1, jy - 1, gx, gy)),
                                  ~int_key(cand), jp)
    return np.empty((0, 2), np.int64), expansions


@nb.njit(cache=True)
def jps_workspace_path(pad: np.ndarray, table: np.ndarray, x0: float, y0: float, x1: float,
                       y1: float, g: np.ndarray, parent: np.ndarray, mark: np.ndarray,
                       heap: np.ndarray, stamp: int) -> tuple[np.ndarray, int]:
    """``jps_workspace_search`` between the cells of world points (x0, y0) and (x1, y1),
    returned as the world polyline the planner reports (start, every cell centre, goal,
    repeats dropped: ``polyline.tidy_polyline``); 0 x 2 if there is no path. One compiled
    call, as ``astar.astar_workspace_path``."""
    cells, expansions = jps_workspace_search(pad, table, math.floor(x0), math.floor(y0),
                                             math.floor(x1), math.floor(y1), g, parent, mark,
                                             heap, stamp)
    if cells.shape[0] == 0:
        return np.empty((0, 2)), expansions
    return tidy_polyline(cells, 0.5, x0, y0, x1, y1), expansions
