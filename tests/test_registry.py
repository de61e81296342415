"""The registry and parameter validation: make, list_planners, errors, entry points."""

from __future__ import annotations

import numpy as np
import pytest

import pathbench as pb
from pathbench.planners.registry import unregister


class _Toy(pb.Planner):
    """Throw-away planner for these tests: a straight segment, valid or not."""

    param_spec = {
        "n_ants": pb.Param(20, "an integer >= 1", low=1),
        "rho": pb.Param(0.2, "a rate in (0, 1]", low=0.0, high=1.0, low_open=True),
        "mode": pb.Param("die", "what stuck ants do", choices=("die", "backtrack")),
        "shortcut": pb.Param(False, "a switch"),
    }

    def _plan(self, grid, start, goal, rng):
        return pb.PlanResult(True, np.vstack([start, goal]))


@pytest.fixture
def toy():
    pb.register("toy_planner")(_Toy)
    yield "toy_planner"
    unregister("toy_planner")


def test_make_uses_defaults_and_overrides(toy):
    p = pb.make(toy, n_ants=5)
    assert dict(p.params) == {"n_ants": 5, "rho": 0.2, "mode": "die", "shortcut": False}
    assert p.name == toy


def test_params_are_read_only(toy):
    with pytest.raises(TypeError):
        pb.make(toy).params["n_ants"] = 3


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"n_ants": -3}, r"'n_ants' = -3 .*an integer in \[1, inf\)"),
    ({"n_ants": 2.5}, r"'n_ants' = 2.5"),
    ({"n_ants": True}, r"'n_ants' = True"),
    ({"rho": 0.0}, r"'rho' = 0.0 .*a number in \(0, 1\]"),
    ({"rho": float("nan")}, r"'rho' = nan"),
    ({"mode": "fly"}, r"'mode' = 'fly' .*one of 'die', 'backtrack'"),
    ({"shortcut": 1}, r"'shortcut' = 1 .*true or false"),
    ({"n_ant": 3}, r"no parameter 'n_ant'; did you mean 'n_ants'\?"),
])
def test_bad_parameters_name_the_parameter_and_the_rule(toy, kwargs, match):
    with pytest.raises(pb.ParameterError, match=match):
        pb.make(toy, **kwargs)


def test_unknown_planner_suggests_close_names():
    match = r"no planner named 'astr'; did you mean 'astar'"
    with pytest.raises(pb.UnknownPlannerError, match=match):
        pb.make("astr")


def test_wildcard_listing(toy):
    assert "astar" in pb.list_planners("*astar*")
    assert toy in pb.list_planners("toy*")
    assert pb.list_planners("no-such-*") == []
    assert pb.list_planners() == sorted(pb.list_planners())


def test_a_name_cannot_be_taken_twice(toy):
    class Other(_Toy):
        pass

    with pytest.raises(ValueError, match="already registered"):
        pb.register(toy)(Other)


def test_register_rejects_non_planners():
    with pytest.raises(TypeError, match="Planner subclass"):
        pb.register("bad")(object)


def test_entry_point_planners_are_registered(monkeypatch):
    from pathbench.planners import registry

    class FakeEntryPoint:
        name = "plugin_planner"

        def load(self):
            return _Toy

    monkeypatch.setattr(registry, "_plugins_loaded", False)
    monkeypatch.setattr(registry, "entry_points", lambda group: [FakeEntryPoint()])
    try:
        assert "plugin_planner" in pb.list_planners()
        assert isinstance(pb.make("plugin_planner"), _Toy)
    finally:
        unregister("plugin_planner")


def test_invalid_path_is_never_reported_as_success(toy):
    occ = np.zeros((5, 5), dtype=bool)
    occ[2, :4] = True  # a wall the straight segment crosses
    res = pb.make(toy).plan(pb.Grid(occ), (0.5, 0.5), (0.5, 4.5))
    assert not res.success and res.status == "invalid"
    assert "segment 0" in res.info["invalid"]
    assert res.length == float("inf") and len(res.path) == 0


@pytest.mark.parametrize(("start", "match"), [
    ((7.0, 1.0), r"start \(7, 1\) is outside map"),
    ((2.5, 2.5), r"start \(2.5, 2.5\) lies in blocked cell \(2, 2\)"),
    ((np.nan, 1.0), r"start must be two finite numbers"),
])
def test_bad_queries_are_clear_errors(start, match):
    occ = np.zeros((5, 5), dtype=bool)
    occ[2, 2] = True
    with pytest.raises(pb.InvalidQueryError, match=match):
        pb.make("astar").plan(pb.Grid(occ), start, (0.5, 0.5))


def test_a_start_on_a_squeezed_corner_is_a_clear_error():
    with pytest.raises(pb.InvalidQueryError, match=r"start \(0, 0\) lies on a cell boundary"):
        pb.make("astar").plan(pb.Grid(np.zeros((3, 3), dtype=bool)), (0.0, 0.0), (2.5, 2.5))
