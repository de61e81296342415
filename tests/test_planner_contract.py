"""Every registered planner keeps the planner contract (``pathbench.testing.check_planner``),
and the check catches planners that break it."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

import pathbench as pb
from pathbench.grid import Grid
from pathbench.planners.grid_search import AStar
from pathbench.planners.registry import unregister
from pathbench.testing import ContractError, check_fresh_process, check_planner

STATIC = [n for n in pb.list_planners() if "static" in pb.planner_class(n).env_kinds
          and pb.planner_class(n).repeatable and not pb.planner_class(n).unavailable]


@pytest.mark.parametrize("name", pb.list_planners())
def test_registered_planner_keeps_the_contract(name: str) -> None:
    cls = pb.planner_class(name)
    if cls.unavailable:
        assert set(check_planner(name).skipped) == {"class attributes", "parameters", "repr",
                                                    "pickle", "valid paths", "no path",
                                                    "determinism"}
        pytest.skip(cls.unavailable)
    # the fresh process: one test below; an anytime planner spends its whole time budget
    # on every query (the no-path one too), so it is checked with a quarter of its default
    quick = {"time_limit_s": 0.25} if "time_limit_s" in cls.param_spec else {}
    report = check_planner(name, fresh_process=False, params=quick)
    assert {"class attributes", "parameters", "repr", "pickle"} <= set(report.passed)
    if not cls.repeatable:
        assert {"valid paths", "no path"} <= set(report.passed)
        assert "repeatable = False" in report.skipped["determinism"]
    elif name in STATIC:
        assert {"valid paths", "no path", "determinism"} <= set(report.passed)
    else:
        assert {"valid paths", "no path", "determinism"} <= set(report.skipped)
        assert "env_kinds" in report.skipped["determinism"]


def test_static_planners_plan_the_same_in_a_fresh_process() -> None:
    check_fresh_process(STATIC, seed=3)


class Wrapped(AStar):
    """A third-party planner that keeps the contract: A* behind one extra parameter."""

    param_spec = {"note": pb.Param("x", "unused")}


class Unseeded(AStar):
    """Breaks determinism: a count drawn from OS entropy instead of ``rng``."""

    stochastic = True

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> pb.PlanResult:
        res = super()._plan(grid, start, goal, rng)
        res.expansions = int(np.random.default_rng().integers(1 << 30))
        return res


class RaisesOnNoPath(AStar):
    """Breaks 'no path': raises instead of reporting the failure."""

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> pb.PlanResult:
        res = super()._plan(grid, start, goal, rng)
        if not res.success:
            raise RuntimeError("no path")
        return res


class StraightLine(pb.Planner):
    """Breaks 'valid paths': goes straight through walls."""

    movement = "any_angle"

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator | None) -> pb.PlanResult:
        return pb.PlanResult(True, np.vstack([start, goal]))


class SwallowsParams(AStar):
    """Breaks 'parameters': accepts (and ignores) anything."""

    param_spec = {"width": pb.Param(1, "a width", low=1)}

    def __init__(self, **params: Any) -> None:
        super().__init__()


class HidesParams(AStar):
    """Breaks 'repr': its repr leaves the parameters out."""

    param_spec = {"width": pb.Param(1, "a width", low=1)}

    def __repr__(self) -> str:
        return "HidesParams()"


@pytest.fixture
def registered() -> Iterator[list[str]]:
    names: list[str] = []
    yield names
    for name in names:
        unregister(name)


def _register(names: list[str], name: str, cls: type[pb.Planner]) -> str:
    pb.register(name)(cls)
    names.append(name)
    return name


def test_a_plugin_planner_passes_in_a_fresh_process_too(registered: list[str]) -> None:
    report = check_planner(_register(registered, "contract_wrapped", Wrapped))
    assert "determinism" in report.passed and not report.skipped


@pytest.mark.parametrize(("cls", "prop", "detail"), [
    (Unseeded, "determinism", "expansions"),
    (RaisesOnNoPath, "no path", "RuntimeError"),
    (StraightLine, "valid paths", "status='invalid'"),
    (SwallowsParams, "parameters", "no_such_parameter"),
    (HidesParams, "repr", "does not show width=1"),
])
def test_a_broken_planner_fails_naming_the_property(registered: list[str], cls: type,
                                                     prop: str, detail: str) -> None:
    name = _register(registered, f"contract_{cls.__name__.lower()}", cls)
    with pytest.raises(ContractError, match=f"breaks the contract: {prop}: ") as err:
        check_planner(name, fresh_process=False)
    assert detail in str(err.value) and repr(name) in str(err.value)


def test_a_planner_that_does_not_pickle_fails(registered: list[str]) -> None:
    class Local(AStar):  # a class defined in a function cannot be pickled by reference
        pass

    name = _register(registered, "contract_local", Local)
    with pytest.raises(ContractError, match="breaks the contract: pickle: .*does not pickle"):
        check_planner(name, fresh_process=False)
