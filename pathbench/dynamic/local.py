"""The local stage's contract: a local planner solves a ``LocalProblem`` into a ``LocalResult``.

The problem is the paper's: go from the local start P (= O) to the local goal M (= A),
leaving P at time ``t0`` at the robot's speed, past the obstacles the robot knows (their
motion included), within the static grid; ``reference`` is the current path from P to M
(the static path, which the improved PIO starts around). A local path must keep ``margin``
from every known disc.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from pathbench.dynamic.world import DynamicWorld


@dataclass(frozen=True, eq=False)
class LocalProblem:
    """From ``start`` at time ``t0`` to ``goal``, knowing the obstacles ``known`` (a mask)."""

    world: DynamicWorld
    known: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    t0: float
    reference: np.ndarray
    margin: float = 0.0  # a path closer than this to a known disc counts as colliding


@dataclass
class LocalResult:
    """A local path from start to goal; ``free`` when it meets no known obstacle or blocked cell."""

    path: np.ndarray
    f: float
    free: bool
    iterations: int = 0
    evaluations: int = 0
    convergence: np.ndarray | None = None


class LocalPlanner(Protocol):
    """Anything with ``solve_local`` can be a pipeline's local stage."""

    def solve_local(self, problem: LocalProblem, rng: np.random.Generator) -> LocalResult: ...


def reference_offsets(problem: LocalProblem, n_segments: int) -> np.ndarray:
    """Signed offsets of the reference path at the n - 1 stations of OA (Fig. 2), measured
    along the unit normal of OA; the reference is read as a function of the distance along OA."""
    o, a = problem.start, problem.goal
    chord = a - o
    length = float(np.hypot(*chord))
    if length == 0.0:
        return np.zeros(n_segments - 1)
    u = chord / length
    normal = np.array([-u[1], u[0]])
    rel = np.asarray(problem.reference, float) - o
    along = np.maximum.accumulate(rel @ u)
    across = rel @ normal
    stations = length * np.arange(1, n_segments) / n_segments
    return np.interp(stations, along, across)
