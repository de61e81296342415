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

import numba as nb
import numpy as np

from pathbench.kernels.heap import bits_key, heap_grow, heap_new_bits, heap_pop, heap_push
from pathbench.kernels.octile import DX, DY, free, octile, trace_back


@nb.njit(cache=True, inline="always")
def _sign(v: int) -> int:
    return (v > 0) - (v < 0)


@nb.njit(cache=True)
def _jump_straight(occ: np.ndarray, x: int, y: int, dx: int, dy: int, gx: int, gy: int) -> int:
    """Jump from (x, y) along (dx, 0) or (0, dy); the jump point's index, or -1 if none."""
    w = occ.shape[1]
    while True:
        x += dx
        y += dy
        if not free(occ, x, y):
            return -1
        if x == gx and y == gy:
            return y * w + x
        if dx != 0:
            if (free(occ, x, y + 1) and not free(occ, x - dx, y + 1)) or (
                    free(occ, x, y - 1) and not free(occ, x - dx, y - 1)):
                return y * w + x
        elif (free(occ, x + 1, y) and not free(occ, x + 1, y - dy)) or (
                free(occ, x - 1, y) and not free(occ, x - 1, y - dy)):
            return y * w + x


@nb.njit(cache=True)
def _jump_diagonal(occ: np.ndarray, x: int, y: int, dx: int, dy: int, gx: int, gy: int) -> int:
    """Jump from (x, y) along the diagonal (dx, dy); the jump point's index, or -1 if none."""
    w = occ.shape[1]
    while True:
        if not (free(occ, x + dx, y) and free(occ, x, y + dy) and free(occ, x + dx, y + dy)):
            return -1
        x += dx
        y += dy
        if x == gx and y == gy:
            return y * w + x
        if (_jump_straight(occ, x, y, dx, 0, gx, gy) >= 0
                or _jump_straight(occ, x, y, 0, dy, gx, gy) >= 0):
            return y * w + x


@nb.njit(cache=True)
def _successor(occ: np.ndarray, x: int, y: int, px: int, py: int, ex: int, ey: int) -> bool:
    """Is direction (ex, ey) a successor of (x, y), reached in direction (px, py)?"""
    if px == 0 and py == 0:  # the start
        return True
    if px != 0 and py != 0:  # diagonal: its natural moves only
        return (ex == px and ey == py) or (ex == px and ey == 0) or (ex == 0 and ey == py)
    if px != 0:  # horizontal: straight on, or towards a side whose behind cell is blocked
        if ey == 0:
            return ex == px
        return ex != -px and not free(occ, x - px, y + ey)
    if ex == 0:  # vertical
        return ey == py
    return ey != -py and not free(occ, x + ex, y - py)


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
    jump points expanded. Allocates its arrays; planners reuse theirs with
    ``jps_workspace_search``, which this calls.
    """
    n = occ.size
    return jps_workspace_search(occ, sx, sy, gx, gy, np.empty(n), np.empty(n, np.int64),
                                np.zeros(n, np.int64), 1)


@nb.njit(cache=True)
def jps_workspace_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int, g: np.ndarray,
                         parent: np.ndarray, mark: np.ndarray,
                         stamp: int) -> tuple[np.ndarray, int]:
    """``jps_search`` in caller-owned arrays of at least ``occ.size`` entries, indexed
    y * w + x; ``mark`` and ``stamp`` work as in ``astar.astar_workspace_search``."""
    h, w = occ.shape
    closed = stamp + 1
    k1, k2, items = heap_new_bits(1024)
    start, goal = sy * w + sx, gy * w + gx
    g[start] = 0.0
    parent[start] = start
    mark[start] = stamp
    size = heap_push(k1, k2, items, 0, bits_key(octile(sx, sy, gx, gy)), ~bits_key(0.0), start)
    expansions = 0
    while size > 0:
        node, _, size = heap_pop(k1, k2, items, size)
        if mark[node] == closed:
            continue
        mark[node] = closed
        expansions += 1
        if node == goal:
            return _interpolate(trace_back(parent, goal, w)), expansions
        x, y = node % w, node // w
        px = _sign(x - parent[node] % w)
        py = _sign(y - parent[node] // w)
        if size + 8 > k1.shape[0]:  # room for this node's pushes
            k1, k2, items = heap_grow(k1, k2, items)
        for d in range(8):
            ex, ey = DX[d], DY[d]
            if not _successor(occ, x, y, px, py, ex, ey):
                continue
            if ex != 0 and ey != 0:
                jp = _jump_diagonal(occ, x, y, ex, ey, gx, gy)
            else:
                jp = _jump_straight(occ, x, y, ex, ey, gx, gy)
            if jp < 0 or mark[jp] == closed:
                continue
            jx, jy = jp % w, jp // w
            cand = g[node] + octile(x, y, jx, jy)
            if mark[jp] != stamp or cand < g[jp]:
                g[jp] = cand
                parent[jp] = node
                mark[jp] = stamp
                size = heap_push(k1, k2, items, size, bits_key(cand + octile(jx, jy, gx, gy)),
                                 ~bits_key(cand), jp)
    return np.empty((0, 2), np.int64), expansions
