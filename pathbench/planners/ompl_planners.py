"""OMPL's sampling-based planners (Sucan, Moll & Kavraki 2012) on the grid's free space.

``rrt_connect`` (Kuffner & LaValle 2000), ``rrt_star`` (Karaman & Frazzoli 2011),
``informed_rrt_star`` (Gammell et al. 2014), ``prm_star`` (Karaman & Frazzoli 2011) and
``bit_star`` (Gammell et al. 2015), through OMPL's Python bindings (the ``ompl`` wheel,
nanobind; ``pip install "pathbench[ompl]"``). Without it they stay registered but
``unavailable``: building one raises the install hint.

The state space is the map's rectangle [0, width] x [0, height] (``RealVectorStateSpace(2)``);
a state is valid when ``line_of_sight.point_free`` says so, and a motion when
``line_of_sight.segment_free`` does: the validator's own exact test, so OMPL's discrete
motion checking is never used and every path a planner returns is valid. The objective is
path length; the path returned is the planner's own (no simplification, no interpolation).

``time_limit_s`` is wall time. RRT-Connect stops at its first solution; the anytime planners
(RRT*, Informed RRT*, PRM*, BIT*) run to the limit, in ``convergence_samples`` equal slices
(each a further ``solve`` call on the same tree or roadmap): ``convergence`` is the best
path length after each slice (inf before the first solution) and ``info['convergence_time_s']``
the wall time at which each was read.

Repeatability: OMPL draws every random number from streams seeded by one process-wide
generator, which ``RNG.setSeed`` can set only before the first stream exists. The first plan
of a process seeds it from that plan's ``rng`` (``info['ompl_seed']``); later plans continue
the process's streams (``info['ompl_seed']`` is None), whatever their seed. So a plan is
repeatable only as the first OMPL plan of a fresh process, and even then an anytime planner
stopped by the clock does as much work as the machine allowed: these planners declare
``repeatable = False`` (tests/test_ompl_planners.py checks what does repeat).
"""

from __future__ import annotations

import importlib.util
import time
from typing import Any, ClassVar

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.line_of_sight import point_free, segment_free
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.params import Param
from pathbench.planners.registry import register

INSTALL_HINT = 'OMPL is not installed; install it with: pip install "pathbench[ompl]"'
MISSING = "" if importlib.util.find_spec("ompl") is not None else INSTALL_HINT
REPEATABLE_NOTE = ("OMPL seeds its random streams once per process (the first plan's seed), "
                   "and anytime planners stop on the wall clock")

TIME_LIMIT = Param(1.0, "wall-time budget of a plan (s); anytime planners use all of it",
                   low=0.0, low_open=True)
SAMPLES = Param(20, "slices of the time budget after each of which an anytime planner's best "
                    "length is recorded (convergence)", low=1, high=10_000)
RANGE = Param(0.0, "longest motion added in one step (cells); 0: OMPL's default, a fifth of "
                   "the map's diagonal", low=0.0)
GOAL_BIAS = Param(0.05, "probability of sampling the goal", low=0.0, high=1.0)
REWIRE = Param(1.1, "rewiring radius factor over the asymptotic-optimality bound", low=0.0,
               low_open=True)

_state = {"seeded": False, "modules": None}


def _ompl() -> tuple[Any, Any, Any, type]:
    """(base, geometric, util, the segment motion validator class), imported once."""
    if _state["modules"] is None:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_ERROR)

        class SegmentValidator(ob.MotionValidator):
            """A motion is valid when the segment between its states is free (exactly)."""

            def __init__(self, si: Any, occ: np.ndarray) -> None:
                super().__init__(si)
                self.occ = occ
                self.checks = 0

            def checkMotion(self, a: Any, b: Any) -> bool:  # noqa: N802 (OMPL's name)
                self.checks += 1
                return bool(segment_free(self.occ, a[0], a[1], b[0], b[1]))

        _state["modules"] = (ob, og, ou, SegmentValidator)
    return _state["modules"]


def _seed_once(rng: np.random.Generator | None) -> int | None:
    """Seed OMPL's process-wide generator from ``rng`` if nothing has drawn from it yet."""
    if _state["seeded"]:
        return None
    _, _, ou, _ = _ompl()
    seed = int((rng or np.random.default_rng()).integers(1, 2**31))
    ou.RNG.setSeed(seed)
    _state["seeded"] = True
    return seed


class OMPLPlanner(Planner):
    """A geometric OMPL planner on the grid's free space; subclasses name it and set its
    parameters (``configure``)."""

    movement = "continuous"
    stochastic = True
    repeatable = False
    repeatable_note = REPEATABLE_NOTE
    unavailable = MISSING
    anytime: ClassVar[bool] = True
    ompl_class: ClassVar[str] = ""

    def configure(self, planner: Any) -> None:
        """Set the planner's own parameters from ``self.params``."""

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> PlanResult:
        ob, og, _, segment_validator = _ompl()
        seed = _seed_once(rng)
        occ = grid.occupancy
        space = ob.RealVectorStateSpace(2)
        bounds = ob.RealVectorBounds(2)
        for axis, high in enumerate((grid.width, grid.height)):
            bounds.setLow(axis, 0.0)
            bounds.setHigh(axis, float(high))
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        checked = [0]

        def valid(state: Any) -> bool:
            checked[0] += 1
            return bool(point_free(occ, state[0], state[1]))

        si.setStateValidityChecker(valid)
        motions = segment_validator(si, occ)
        si.setMotionValidator(motions)
        si.setup()
        s, g = si.allocState(), si.allocState()
        s[0], s[1] = float(start[0]), float(start[1])
        g[0], g[1] = float(goal[0]), float(goal[1])
        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(s, g)
        pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        planner = getattr(og, self.ompl_class)(si)
        self.configure(planner)
        planner.setProblemDefinition(pdef)
        planner.setup()
        limit = self.params["time_limit_s"]
        times, costs = [], []
        t0 = time.perf_counter()
        if self.anytime:
            n = self.params["convergence_samples"]
            for k in range(1, n + 1):
                left = t0 + limit * k / n - time.perf_counter()
                if left > 0:
                    planner.solve(left)
                times.append(time.perf_counter() - t0)
                costs.append(pdef.getSolutionPath().length() if pdef.hasExactSolution()
                             else float("inf"))
        else:
            planner.solve(limit)
        info = {"ompl_planner": self.ompl_class, "ompl_seed": seed,
                "motion_checks": motions.checks, "state_checks": checked[0]}
        convergence = np.array(costs) if self.anytime else None
        if self.anytime:
            info["convergence_time_s"] = times
        if not pdef.hasExactSolution():
            return PlanResult(False, convergence=convergence, status="no_path", info=info)
        path = pdef.getSolutionPath()
        points = np.array([[path.getState(i)[0], path.getState(i)[1]]
                           for i in range(path.getStateCount())])
        return PlanResult(True, points, convergence=convergence, info=info)

    def warmup(self) -> None:
        """Compile the free-space kernels and load OMPL (a tiny query, a short budget)."""
        if self.unavailable:
            return
        quick = type(self)(**{**self.params, "time_limit_s": 0.01})
        quick.plan(Grid(np.zeros((4, 4), dtype=bool), id="warmup"), (0.5, 0.5), (3.5, 2.5),
                   rng=0)


@register("rrt_connect")
class RRTConnect(OMPLPlanner):
    """RRT-Connect (Kuffner & LaValle 2000): two trees grown towards each other; stops at the
    first path (not asymptotically optimal)."""

    anytime = False
    ompl_class = "RRTConnect"
    param_spec = {"time_limit_s": TIME_LIMIT, "range": RANGE}

    def configure(self, planner: Any) -> None:
        planner.setRange(self.params["range"])


@register("rrt_star")
class RRTStar(OMPLPlanner):
    """RRT* (Karaman & Frazzoli 2011): RRT with rewiring, asymptotically optimal, anytime."""

    ompl_class = "RRTstar"
    param_spec = {"time_limit_s": TIME_LIMIT, "convergence_samples": SAMPLES, "range": RANGE,
                  "goal_bias": GOAL_BIAS, "rewire_factor": REWIRE}

    def configure(self, planner: Any) -> None:
        planner.setRange(self.params["range"])
        planner.setGoalBias(self.params["goal_bias"])
        planner.setRewireFactor(self.params["rewire_factor"])


@register("informed_rrt_star")
class InformedRRTStar(RRTStar):
    """Informed RRT* (Gammell, Srinivasa & Barfoot 2014): once a path of length c is known,
    samples only the ellipse of points that could shorten it."""

    ompl_class = "InformedRRTstar"


@register("prm_star")
class PRMStar(OMPLPlanner):
    """PRM* (Karaman & Frazzoli 2011): a roadmap whose connection radius shrinks as it grows,
    asymptotically optimal, anytime."""

    ompl_class = "PRMstar"
    param_spec = {"time_limit_s": TIME_LIMIT, "convergence_samples": SAMPLES}


@register("bit_star")
class BITStar(OMPLPlanner):
    """BIT* (Gammell, Srinivasa & Barfoot 2015): batches of informed samples searched in
    order of their potential path length, asymptotically optimal, anytime."""

    ompl_class = "BITstar"
    param_spec = {"time_limit_s": TIME_LIMIT, "convergence_samples": SAMPLES,
                  "samples_per_batch": Param(100, "samples added per batch", low=1,
                                             high=1_000_000),
                  "rewire_factor": REWIRE}

    def configure(self, planner: Any) -> None:
        planner.setSamplesPerBatch(self.params["samples_per_batch"])
        planner.setRewireFactor(self.params["rewire_factor"])
