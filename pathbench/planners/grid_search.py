"""Exact 8-connected grid planners: A* with the octile heuristic, and Dijkstra.

Moves go between cell centres; a diagonal move needs both side cells free (MovingAI's
rule, and the paper's "the path should not collide with the edge of the obstacle").
"""

from __future__ import annotations

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.astar import astar_search
from pathbench.planners.base import Planner, PlanResult, tidy_path
from pathbench.planners.registry import register


def cells_to_path(cells: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """World polyline: exact start, the cell centres, exact goal."""
    return tidy_path(cells + 0.5, start, goal)


class _WeightedAStar(Planner):
    """Shared body of A* and Dijkstra; subclasses fix the heuristic weight."""

    weight: float = 1.0

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator) -> PlanResult:
        (sx, sy), (gx, gy) = grid.cell_of(start), grid.cell_of(goal)
        cells, expansions = astar_search(grid.occupancy, sx, sy, gx, gy, self.weight)
        if len(cells) == 0:
            return PlanResult.failure(expansions=int(expansions))
        return PlanResult(True, cells_to_path(cells, start, goal), expansions=int(expansions))


@register("astar")
class AStar(_WeightedAStar):
    """A* (Hart, Nilsson & Raphael 1968) with the octile heuristic: optimal octile paths."""

    weight = 1.0


@register("dijkstra")
class Dijkstra(_WeightedAStar):
    """Dijkstra's algorithm (1959): A* with a zero heuristic; optimal, expands more."""

    weight = 0.0
