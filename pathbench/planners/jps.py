"""Jump Point Search: exact octile paths, expanding only jump points."""

from __future__ import annotations

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.jps import jps_workspace_path
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.grid_search import workspace
from pathbench.planners.registry import register


@register("jps")
class JumpPointSearch(Planner):
    """Jump Point Search (Harabor & Grastien 2011) for moves without corner cutting.

    Same optimal lengths as A*. The path lists every cell between the jump points, so it
    follows grid moves; ``expansions`` counts the jump points expanded. Jumps are read from
    the grid's JPS+ table (``SearchWorkspace.jumps``, built on the first query of a grid).
    """

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> PlanResult:
        ws = workspace(grid)
        (x0, y0), (x1, y1) = start.tolist(), goal.tolist()
        k, expansions = jps_workspace_path(ws.jumps, ws.heap, x0, y0, x1, y1)
        if k == 0:
            return PlanResult.failure(expansions=expansions)
        return PlanResult(True, ws.jump_path[:k].copy(), expansions=expansions)
