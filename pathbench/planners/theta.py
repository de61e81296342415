"""Any-angle grid planners: Theta* and Lazy Theta*.

They search the 8-connected grid of cell centres like A*, but a vertex may link straight
to any earlier vertex it can see, so paths are polylines with free headings
(``movement = "any_angle"``). Line of sight is the validator's own free-space test.
"""

from __future__ import annotations

import numpy as np

from pathbench.geometry import tidy_path
from pathbench.grid import Grid
from pathbench.kernels.theta_star import theta_star_workspace_search, vertex_points
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.grid_search import StampedMarks, thread_workspace
from pathbench.planners.registry import register


class AnyAngleWorkspace(StampedMarks):
    """The arrays of Theta* and Lazy Theta* on one grid, reused from query to query (as
    ``grid_search.SearchWorkspace``): the vertex points, ``g``, ``parent`` and ``mark``,
    h * w + 2 entries each (see ``theta_star.theta_star_workspace_search``)."""

    def __init__(self, grid: Grid) -> None:
        self.grid = grid
        self.px, self.py = vertex_points(grid.height, grid.width)
        n = self.px.size
        super().__init__(n)
        self.g = np.empty(n)
        self.parent = np.empty(n, np.int32)


class _ThetaBase(Planner):
    """Shared body; subclasses choose when line of sight is checked."""

    movement = "any_angle"
    lazy: bool = False

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator) -> PlanResult:
        ws = thread_workspace(grid, AnyAngleWorkspace)
        (x0, y0), (x1, y1) = start.tolist(), goal.tolist()
        vertices, expansions = theta_star_workspace_search(grid.occupancy, x0, y0, x1, y1,
                                                           self.lazy, ws.px, ws.py, ws.g,
                                                           ws.parent, ws.mark, ws.stamp())
        if len(vertices) == 0:
            return PlanResult.failure(expansions=int(expansions))
        return PlanResult(True, tidy_path(vertices, start, goal), expansions=int(expansions))


@register("theta_star")
class ThetaStar(_ThetaBase):
    """Theta* (Nash, Daniel, Koenig & Felner 2007): line of sight checked on generation."""

    lazy = False


@register("lazy_theta_star")
class LazyThetaStar(_ThetaBase):
    """Lazy Theta* (Nash, Koenig & Tovey 2010): one line-of-sight check per expansion."""

    lazy = True
