"""Bidirectional A*: exact octile paths found by two A* searches that meet in the middle."""

from __future__ import annotations

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.bidirectional_astar import bidirectional_astar_search
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.grid_search import cells_to_path
from pathbench.planners.registry import register


@register("bidirectional_astar")
class BidirectionalAStar(Planner):
    """Bidirectional A* (Pohl 1971) with the octile heuristic in both directions.

    Optimal: it stops by Pohl's rule (see ``kernels/bidirectional_astar.py``).
    ``expansions`` counts the nodes expanded by both searches.
    """

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator) -> PlanResult:
        (sx, sy), (gx, gy) = grid.cell_of(start), grid.cell_of(goal)
        cells, expansions = bidirectional_astar_search(grid.occupancy, sx, sy, gx, gy)
        if len(cells) == 0:
            return PlanResult.failure(expansions=int(expansions))
        return PlanResult(True, cells_to_path(cells, start, goal), expansions=int(expansions))
