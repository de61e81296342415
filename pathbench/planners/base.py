"""The planner contract: keyword hyperparameters in, ``plan(grid, start, goal, rng)`` out.

Subclasses implement ``_plan``; the base class checks the query, measures the path and
runs the one validator, so no planner can report success with an invalid path.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np

from pathbench.errors import PlannerUnavailableError
from pathbench.grid import Grid
from pathbench.planners.params import Param, resolve_params
from pathbench.validation import validate_and_measure

EMPTY_PATH = np.zeros((0, 2))


@dataclass
class PlanResult:
    """What a planner returns. ``path`` is N x 2 world coordinates from start to goal.

    ``status`` is ``ok``, ``no_path`` (the planner found none) or ``invalid`` (it returned
    a path the validator rejected; ``info['invalid']`` says why and
    ``info['invalid_path']`` keeps the rejected path).
    """

    success: bool
    path: np.ndarray = field(default_factory=lambda: EMPTY_PATH.copy())
    length: float = float("inf")
    expansions: int = 0
    iterations: int = 0
    convergence: np.ndarray | None = None
    status: str = "ok"
    info: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def failure(cls, expansions: int = 0, iterations: int = 0, **info: Any) -> PlanResult:
        """A result for a query the planner could not solve."""
        return cls(success=False, expansions=expansions, iterations=iterations,
                   status="no_path", info=dict(info))


class Planner(ABC):
    """Base class of every planner. Register a subclass with ``@register("name")``.

    Class attributes describe the planner: ``param_spec`` its hyperparameters,
    ``movement`` the path model (``octile`` grid moves, ``any_angle`` or ``continuous``),
    ``stochastic`` whether it uses ``rng``, ``env_kinds`` the kinds of environment it
    applies to (a local-only planner leaves out ``static``). ``repeatable`` is False for a
    planner that cannot promise the same result for the same seed (``repeatable_note`` says
    why; ``check_planner`` then skips determinism); ``unavailable`` is non-empty for one
    that cannot run here (a missing optional dependency): building it raises
    ``PlannerUnavailableError`` with that text, the install hint.
    """

    name: ClassVar[str] = ""
    param_spec: ClassVar[Mapping[str, Param]] = {}
    movement: ClassVar[str] = "octile"
    stochastic: ClassVar[bool] = False
    env_kinds: ClassVar[tuple[str, ...]] = ("static", "dynamic")
    repeatable: ClassVar[bool] = True
    repeatable_note: ClassVar[str] = ""
    unavailable: ClassVar[str] = ""

    def __init__(self, **params: Any) -> None:
        owner = self.name or type(self).__name__
        if self.unavailable:
            raise PlannerUnavailableError(f"planner {owner!r} is unavailable: "
                                          f"{self.unavailable}")
        resolved = resolve_params(owner, self.param_spec, params)
        self.params: Mapping[str, Any] = MappingProxyType(resolved)

    def __repr__(self) -> str:
        """``Class(p=value, ...)`` with every parameter: evaluated where the class is in
        scope it builds an equal planner (``pathbench.testing.check_planner`` checks)."""
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        """Planners are equal when they are of the same class with the same parameters."""
        if not isinstance(other, Planner):
            return NotImplemented
        return type(self) is type(other) and dict(self.params) == dict(other.params)

    def __hash__(self) -> int:
        return hash((type(self), tuple(self.params.items())))

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickle as class + parameters; unpickling builds the planner again (validated)."""
        return _rebuild, (type(self), dict(self.params))

    def plan(self, grid: Grid, start: Any, goal: Any,
             rng: np.random.Generator | int | None = None) -> PlanResult:
        """Plan from ``start`` to ``goal`` (world coordinates) on ``grid``.

        ``rng`` is a numpy Generator or a seed; stochastic planners draw every random
        number from it, so the same seed gives the same result in any process. A planner
        that is not ``stochastic``, called without ``rng``, gets None: seeding a Generator
        from OS entropy costs about as much as a small search.
        """
        s = grid.check_point(start, "start")
        g = grid.check_point(goal, "goal")
        if (rng is None and not self.stochastic) or isinstance(rng, np.random.Generator):
            generator = rng
        else:
            generator = np.random.default_rng(rng)
        result = self._plan(grid, s, g, generator)
        result.info.setdefault("movement", self.movement)
        if not result.success:
            result.path, result.length = EMPTY_PATH.copy(), float("inf")
            if result.status == "ok":
                result.status = "no_path"
            return result
        result.path = np.asarray(result.path, dtype=float)
        check, length = validate_and_measure(grid, result.path, s, g)
        if not check:
            result.info["invalid"] = check.reason
            result.info["invalid_path"] = result.path
            result.success, result.status = False, "invalid"
            result.path, result.length = EMPTY_PATH.copy(), float("inf")
            return result
        result.length = length
        return result

    @abstractmethod
    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> PlanResult:
        """Solve one query; ``start`` and ``goal`` are already checked to be free."""

    def warmup(self) -> None:
        """Compile this planner's numba kernels (one tiny query) so timing excludes JIT."""
        grid = Grid(np.zeros((4, 4), dtype=bool), id="warmup")
        self.plan(grid, (0.5, 0.5), (3.5, 2.5), rng=0)


def _rebuild(cls: type[Planner], params: dict[str, Any]) -> Planner:
    """Unpickle a planner: ``cls(**params)``."""
    return cls(**params)
