"""Exact 8-connected grid planners: A* with the octile heuristic, and Dijkstra.

Moves go between cell centres; a diagonal move needs both side cells free (MovingAI's
rule, and the paper's "the path should not collide with the edge of the obstacle").
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from functools import cached_property
from typing import TypeVar

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.astar import astar_workspace_path
from pathbench.kernels.jps import jump_table, path_rows
from pathbench.kernels.octile import move_masks, padded
from pathbench.kernels.open_list import open_list
from pathbench.kernels.polyline import tidy_polyline
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.registry import register

W = TypeVar("W")


def cells_to_path(cells: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """World polyline: exact start, the cell centres, exact goal (``tidy_path`` of them)."""
    points = np.ascontiguousarray(cells).reshape(-1, 2)
    return tidy_polyline(points, 0.5, float(start[0]), float(start[1]), float(goal[0]),
                         float(goal[1]))


class StampedMarks:
    """``mark``, one int32 per vertex, and the stamps that make it reusable: a search takes
    a fresh ``stamp()``, above every entry, and writes ``stamp`` (reached) and
    ``stamp + 1`` (closed); entries left by earlier searches are smaller, so nothing is
    cleared between searches (see ``astar.astar_workspace_search``)."""

    # a search writes stamp + 1 into int32; past this, mark is cleared and the stamps start
    # again (once per ~10^9 searches)
    MAX_STAMP = 2**31 - 2

    def __init__(self, n: int) -> None:
        self.mark = np.zeros(n, np.int32)
        self._stamp = -1

    def stamp(self) -> int:
        """A stamp above every entry of ``mark`` (it grows by 2: open and closed)."""
        if self._stamp + 2 > self.MAX_STAMP:
            self.mark.fill(0)
            self._stamp = -1
        self._stamp += 2
        return self._stamp


class SearchWorkspace(StampedMarks):
    """The arrays of a grid search on one grid, reused from query to query.

    ``padded`` is the grid's occupancy in a blocked border (``octile.padded``), ``moves``
    the legal moves of its cells (``octile.move_masks``); ``g`` (float64), ``parent`` and
    ``mark`` (int32) have one entry per padded cell and are never cleared (``StampedMarks``).
    ``open`` is A*'s open list (``open_list.open_list``, one entry per padded cell) and
    ``pos`` (int32, per padded cell) where a listed cell sits in it; only the part a search
    uses is ever touched. JPS reads ``jumps``, the grid's JPS+ jump table (whose records
    also hold JPS's own search state and result, ``jump_path``), made on first use, and
    ``heap``, its open list (``heap.entry_heap`` rows, room for one entry per padded cell),
    a view of the same memory as ``open``: a thread runs one search at a time. Holds a
    reference to its grid, so a workspace is never matched to another grid that reuses
    the id of a dead one.
    """

    def __init__(self, grid: Grid) -> None:
        self.grid = grid
        self.padded = padded(grid.occupancy)
        self.moves = move_masks(self.padded)
        n = self.padded.size
        super().__init__(n)
        self.g = np.empty(n)
        self.parent = np.empty(n, np.int32)
        self.pos = np.empty(n, np.int32)
        self.open = open_list(n)
        self.heap = self.open[:3 * (n + 8)].reshape(n + 8, 3)

    @cached_property
    def jumps(self) -> np.ndarray:
        """``jps.jump_table(self.padded)``, built on first use (then a plain attribute)."""
        return jump_table(self.padded)

    @cached_property
    def jump_path(self) -> np.ndarray:
        """``jps.path_rows(self.jumps)``: where ``jps_workspace_path`` leaves its path."""
        return path_rows(self.jumps)


_local = threading.local()


def thread_workspace(grid: Grid, kind: Callable[[Grid], W]) -> W:
    """This thread's workspace of type ``kind`` (built as ``kind(grid)``) for ``grid``.

    Per thread, because planners may be shared by threads; for the grid used last only,
    so a run over many maps holds one set of arrays per thread and kind. A workspace must
    keep a reference to its grid (``.grid``): it is matched by identity.
    """
    spaces = _local.__dict__.setdefault("spaces", {})
    ws = spaces.get(kind)
    if ws is None or ws.grid is not grid:
        ws = spaces[kind] = kind(grid)
    return ws


def workspace(grid: Grid) -> SearchWorkspace:
    """This thread's ``SearchWorkspace`` for ``grid`` (see ``thread_workspace``)."""
    return thread_workspace(grid, SearchWorkspace)


class _WeightedAStar(Planner):
    """Shared body of A* and Dijkstra; subclasses fix the heuristic weight."""

    weight: float = 1.0

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> PlanResult:
        ws = workspace(grid)
        (x0, y0), (x1, y1) = start.tolist(), goal.tolist()
        path, expansions = astar_workspace_path(ws.moves, x0, y0, x1, y1, self.weight, ws.g,
                                                ws.parent, ws.mark, ws.open, ws.pos,
                                                ws.stamp())
        if len(path) == 0:
            return PlanResult.failure(expansions=int(expansions))
        return PlanResult(True, path, expansions=int(expansions))


@register("astar")
class AStar(_WeightedAStar):
    """A* (Hart, Nilsson & Raphael 1968) with the octile heuristic: optimal octile paths."""

    weight = 1.0


@register("dijkstra")
class Dijkstra(_WeightedAStar):
    """Dijkstra's algorithm (1959): A* with a zero heuristic; optimal, expands more."""

    weight = 0.0
