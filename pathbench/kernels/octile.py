"""8-connected grid moves with the no-corner-cutting rule, and the octile distance."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.core import types
from numba.extending import overload

SQRT2 = math.sqrt(2.0)
# Neighbour offsets: 4 straight moves first, then 4 diagonals.
DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)
COST = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])


@nb.njit(cache=True, inline="always")
def octile(x0: int, y0: int, x1: int, y1: int) -> float:
    """Octile distance between two cells."""
    dx = abs(x1 - x0)
    dy = abs(y1 - y0)
    return (max(dx, dy) - min(dx, dy)) + SQRT2 * min(dx, dy)


@nb.njit(cache=True, inline="always")
def free(occ: np.ndarray, x: int, y: int) -> bool:
    """True for a cell inside the map that is not blocked."""
    return 0 <= x < occ.shape[1] and 0 <= y < occ.shape[0] and not occ[y, x]


@nb.njit(cache=True, inline="always")
def move_allowed(occ: np.ndarray, x: int, y: int, dx: int, dy: int) -> bool:
    """Can the robot step from free cell (x, y) by (dx, dy)? Diagonals need both side cells free."""
    if not free(occ, x + dx, y + dy):
        return False
    if dx != 0 and dy != 0:
        return free(occ, x + dx, y) and free(occ, x, y + dy)
    return True


@nb.njit(cache=True)
def trace_back(parent: np.ndarray, goal: int, width: int) -> np.ndarray:
    """Cells (k x 2, columns x, y) from the root of ``parent`` to ``goal``."""
    n = 1
    node = goal
    while parent[node] != node:
        node = parent[node]
        n += 1
    cells = np.empty((n, 2), np.int64)
    node = goal
    for i in range(n - 1, -1, -1):
        cells[i, 0] = node % width
        cells[i, 1] = node // width
        node = parent[node]
    return cells


@nb.njit(cache=True)
def padded(occ: np.ndarray) -> np.ndarray:
    """``occ`` inside a border of blocked cells one cell wide: shape (h + 2, w + 2), cell
    (x, y) at [y + 1, x + 1]. Every neighbour of a map cell is then inside the array, so
    a search on it needs no bounds tests (the border is blocked, as outside the map is)."""
    h, w = occ.shape
    out = np.ones((h + 2, w + 2), np.bool_)
    out[1:h + 1, 1:w + 1] = occ
    return out


def cell_moves(moves: np.ndarray, p: int, wp: int) -> int:
    """The legal moves of free padded cell ``p`` (flat index, row width ``wp``) as a mask,
    bit d set when the step in direction d obeys ``move_allowed``: read from the flat
    ``move_masks`` (uint8), or made from the flat padded grid itself (bool) as
    ``move_masks`` makes it: a search that allocates per call then builds no masks for
    cells it never expands."""
    if moves.dtype == np.uint8:
        return int(moves[p])
    return _grid_moves(moves, p, wp)


@nb.njit(cache=True, inline="always")
def _step_free(blocked: np.ndarray, p: int, d: int, wp: int) -> bool:
    """``move_allowed`` on the flat padded grid: the target free and, for a diagonal, both
    side cells."""
    return not (blocked[p + DY[d] * wp + DX[d]] or (
        d >= 4 and (blocked[p + DX[d]] or blocked[p + DY[d] * wp])))


@nb.njit(cache=True, inline="always")
def _grid_moves(blocked: np.ndarray, p: int, wp: int) -> int:
    """``cell_moves`` on the flat padded grid: one ``_step_free`` test per direction."""
    m = 0
    for d in range(8):
        if _step_free(blocked, p, d, wp):
            m |= 1 << d
    return m


@overload(cell_moves, inline="always")
def _cell_moves_overload(moves, p, wp):
    if moves.dtype == types.uint8:
        return lambda moves, p, wp: moves[p]
    if moves.dtype == types.boolean:
        return lambda moves, p, wp: _grid_moves(moves, p, wp)
    raise TypeError("cell_moves: moves must be uint8 masks or the bool padded grid")


@nb.njit(cache=True)
def move_masks(pad: np.ndarray) -> np.ndarray:
    """Legal moves of every cell of a padded grid (``padded``), uint8, shaped like ``pad``:
    bit d is set when the step in direction d (``DX``/``DY``) from that free cell obeys
    ``move_allowed``; blocked cells (the border too) get 0. One byte read then replaces the
    up to three occupancy reads of a move test."""
    hp, wp = pad.shape
    blocked = pad.reshape(-1)
    out = np.zeros(hp * wp, np.uint8)
    for y in range(1, hp - 1):
        for p in range(y * wp + 1, y * wp + wp - 1):  # the border keeps every step inside
            if not blocked[p]:
                out[p] = _grid_moves(blocked, p, wp)
    return out.reshape(hp, wp)

