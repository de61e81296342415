"""Incremental re-planners for dynamic envs: D* Lite and LPA*, next to ``astar_replan``.

Both drive the robot through the loop ``astar_replan`` runs (``pathbench.dynamic.pipeline``):
follow the path; while a collision with a sensed obstacle is predicted, block the cells
under the sensed obstacles where they are now (``blocked_by_obstacles``, the same cells
``astar_replan`` blocks) and find a new path from the robot to the goal. Where
``astar_replan`` runs A* again from scratch, these keep one search per navigation, rooted
at the goal, and *repair* it: the cells whose occupancy changed since the last search are
updated and only the vertices they made inconsistent are expanded again.

* ``dstar_lite`` (Koenig & Likhachev 2002): the robot's moves go into the key modifier km.
* ``lpa_star`` (Koenig, Likhachev & Furcy 2004): LPA* has a fixed start, so when the robot
  has moved the queue is re-keyed for the new heuristic target (what km saves D* Lite).

Their first search, on the static grid, is the global path (a backward A*, so it may be
another of the equally short octile paths than ``astar_replan``'s). Both return octile-
optimal paths on the grid they search, as A* does (tests/test_incremental.py).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pathbench.dynamic.pipeline import Resolver, Settings, resolve_grid
from pathbench.grid import Grid
from pathbench.kernels import lpa_star as kl
from pathbench.kernels.dstar_lite import dstar_lite_repair
from pathbench.kernels.octile import padded
from pathbench.kernels.polyline import tidy_polyline
from pathbench.planners.base import PlanResult
from pathbench.planners.hybrid import TRIGGER, PipelineNavigator
from pathbench.planners.params import Param
from pathbench.planners.registry import register
from pathbench.validation import validate_and_measure

METHODS = ("dstar_lite", "lpa_star")


class IncrementalSearch:
    """One D* Lite or LPA* search towards a fixed goal, repaired as the grid changes.

    ``search(occ, start, goal)`` returns a shortest octile path from ``start`` to ``goal`` on
    ``occ`` (world points, as A*'s planners report them), repairing the previous search when
    the goal and the grid's shape are the same, else starting afresh. ``plan`` is the same
    on a Grid (the ``StaticPlanner`` protocol), so one object serves as the first plan and
    as the re-plans of a navigation.
    """

    def __init__(self, method: str) -> None:
        if method not in METHODS:
            raise ValueError(f"incremental search method {method!r}; expected one of {METHODS}")
        self.name = method
        self.blocked: np.ndarray | None = None

    def _reset(self, occ: np.ndarray, root: int, target: int) -> None:
        self.shape = occ.shape
        self.wp = occ.shape[1] + 2
        self.blocked = padded(occ).ravel()
        n = self.blocked.size
        self.val = np.empty((4, n))
        self.cnt = np.zeros((4, n), np.int64)
        self.inq = np.zeros(n, np.bool_)
        self.k1, self.k2, self.items = np.empty(1024), np.empty(1024), np.empty(1024, np.int64)
        self.root, self.last, self.km = root, target, (0, 0)
        self.size = kl.reset(self.blocked, self.wp, self.val, self.cnt, self.inq, self.k1,
                             self.k2, self.items, root, target)

    def _index(self, point: np.ndarray) -> int:
        return (math.floor(point[1]) + 1) * self.wp + math.floor(point[0]) + 1

    def search(self, occ: np.ndarray, start: np.ndarray, goal: np.ndarray) -> PlanResult:
        """Repair (or start) the search for ``occ``, from the robot at ``start`` to ``goal``."""
        occ = np.asarray(occ, dtype=bool)
        self.wp = occ.shape[1] + 2
        root, target = self._index(goal), self._index(start)
        if self.blocked is None or occ.shape != self.shape or root != self.root:
            self._reset(occ, root, target)
            changed = np.empty(0, np.int64)
        else:
            now = padded(occ).ravel()
            changed = np.flatnonzero(now != self.blocked).astype(np.int64)
            self.blocked[changed] = now[changed]
        if self.size > 2 * self.blocked.size:  # many stale entries: compact the heap
            self.size = kl.rekey(self.val, self.cnt, self.inq, self.k1, self.k2, self.items,
                                 self.size, self.wp, self.last, *self.km)
        args = (self.blocked, self.wp, self.val, self.cnt, self.inq, self.k1, self.k2,
                self.items, self.size, changed, root, self.last, target)
        if self.name == "dstar_lite":
            *heap, expansions, kma, kmb = dstar_lite_repair(*args, *self.km)
            self.k1, self.k2, self.items, self.size = heap
            self.km = (kma, kmb)
        else:
            self.k1, self.k2, self.items, self.size, expansions = kl.lpa_star_repair(*args)
        self.last = target
        cells = kl.extract_path(self.blocked, self.wp, self.val, root, target)
        if len(cells) == 0:
            return PlanResult.failure(expansions=int(expansions))
        path = tidy_polyline(cells, 0.5, float(start[0]), float(start[1]), float(goal[0]),
                             float(goal[1]))
        check, length = validate_and_measure(Grid(occ, id="incremental"), path, start, goal)
        if not check:
            return PlanResult(False, expansions=int(expansions), status="invalid",
                              info={"invalid": check.reason})
        return PlanResult(True, path, length, expansions=int(expansions),
                          info={"movement": "octile"})

    def plan(self, grid: Grid, start: Any, goal: Any, rng: Any = None) -> PlanResult:
        """``search`` on a Grid's occupancy (the ``StaticPlanner`` protocol)."""
        return self.search(grid.occupancy, np.asarray(start, float), np.asarray(goal, float))

    def warmup(self) -> None:
        """Compile the kernels: a search, a repair after a cell is blocked, one after it is
        freed (on a throw-away search)."""
        search = IncrementalSearch(self.name)
        occ = np.zeros((5, 6), dtype=bool)
        search.search(occ, np.array([0.5, 0.5]), np.array([5.5, 4.5]))
        occ[2, 2] = True
        search.search(occ, np.array([1.5, 0.5]), np.array([5.5, 4.5]))
        occ[2, 2] = False
        search.search(occ, np.array([1.5, 1.5]), np.array([5.5, 4.5]))


class IncrementalReplan(PipelineNavigator):
    """``astar_replan``'s loop with an incremental search repaired at every re-plan."""

    method = "dstar_lite"
    param_spec = {"trigger": TRIGGER,
                  "block_margin": Param(0.25, "cells this close to a sensed obstacle's disc are "
                                              "blocked for the re-plan", low=0.0)}

    def pipeline_settings(self) -> Settings:
        search = IncrementalSearch(self.method)  # one per navigation: its state is the search
        return Settings(global_planner=search, grid_planner=search, smooth=False,
                        trigger=self.params["trigger"], retries=0,
                        block_margin=self.params["block_margin"])

    def resolver(self, settings: Settings) -> Resolver:
        return resolve_grid(settings, verify=False, now_only=True)



@register("dstar_lite")
class DStarLite(IncrementalReplan):
    """D* Lite (Koenig & Likhachev 2002): ``astar_replan``'s re-plans as repairs of one
    backward search, the robot's moves absorbed by the key modifier km."""

    method = "dstar_lite"


@register("lpa_star")
class LPAStar(IncrementalReplan):
    """LPA* (Koenig, Likhachev & Furcy 2004) rooted at the goal: ``astar_replan``'s re-plans
    as repairs, the queue re-keyed whenever the robot has moved."""

    method = "lpa_star"
