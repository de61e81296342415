"""The one validator (validation.py) and the query checks plan() runs around it: every input
form gives the same verdict and length, every failure its message, and plan() turns a
rejected path into status 'invalid'."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import pathbench as pb
from pathbench.validation import validate_and_measure, validate_path

WALL = np.zeros((5, 5), dtype=bool)
WALL[2, :4] = True  # row y = 2 blocked but for its last cell
AROUND = np.array([[0.5, 0.5], [4.5, 1.5], [4.5, 3.5], [0.5, 4.5]])  # round the wall's end


@pytest.mark.parametrize("path", [
    AROUND, AROUND.tolist(), AROUND.astype(np.float32), np.asfortranarray(AROUND),
    np.repeat(AROUND, 2, axis=0)[::2],  # a strided view
], ids=["array", "list", "float32", "fortran", "strided"])
@pytest.mark.parametrize("ends", [
    (AROUND[0], AROUND[-1]), (tuple(AROUND[0]), list(AROUND[-1])),
    ([AROUND[0].tolist()], np.array([AROUND[-1]])), (None, None),
], ids=["arrays", "tuple-list", "nested", "unchecked"])
def test_every_input_form_gives_the_same_verdict_and_length(path, ends) -> None:
    check, length = validate_and_measure(pb.Grid(WALL), path, *ends)
    assert check and check.reason == "" and check.segment == -1
    assert length == float(np.sum(np.hypot(*np.diff(AROUND, axis=0).T)))  # bit for bit


@pytest.mark.parametrize(("path", "start", "goal", "reason", "segment"), [
    (np.zeros((0, 2)), None, None, r"^path must be an N x 2 array with N >= 1, got shape "
                                   r"\(0, 2\)$", -1),
    (np.zeros((3, 3)), None, None, r"got shape \(3, 3\)$", -1),
    ([[0.5, 0.5], [np.nan, 1.0]], None, None,
     r"^path contains NaN or infinite coordinates$", -1),
    (AROUND, (0.5, 1.5), None, r"^path does not start at the start \(0\.5, 1\.5\): "
                               r"it starts at \(0\.5, 0\.5\)$", -1),
    (AROUND, None, (1.5, 4.5), r"^path does not end at the goal \(1\.5, 4\.5\): "
                               r"it ends at \(0\.5, 4\.5\)$", -1),
    (AROUND[[0, 3]], None, None, r"^segment 0 from \(0\.5, 0\.5\) to \(0\.5, 4\.5\) crosses a "
                                 r"blocked cell, leaves the map or squeezes between diagonal "
                                 r"obstacles$", 0),
    (np.vstack([AROUND, [[0.5, 5.5]]]), None, None, r"^segment 3 from \(0\.5, 4\.5\) to "
                                                     r"\(0\.5, 5\.5\) crosses", 3),
    (np.array([[1.5, 2.5]]), None, None, r"^segment 0 from \(1\.5, 2\.5\) to \(1\.5, 2\.5\)", 0),
])
def test_each_failure_has_its_message(path, start, goal, reason, segment) -> None:
    check, length = validate_and_measure(pb.Grid(WALL), path, start, goal)
    assert not check and check.segment == segment and length == math.inf
    assert check.reason == validate_path(pb.Grid(WALL), path, start, goal).reason
    assert re.search(reason, check.reason), check.reason


def test_the_end_tolerance_is_one_nanometre_of_a_cell() -> None:
    near = AROUND + [[1e-10, -1e-10], [0, 0], [0, 0], [0, 0]]
    assert validate_path(pb.Grid(WALL), near, AROUND[0], AROUND[-1])
    assert not validate_path(pb.Grid(WALL), near + [[1e-8, 0]] * 4, AROUND[0], AROUND[-1])


class _Canned(pb.Planner):
    """Returns ``path`` whatever the query: the validator, not the planner, decides."""

    movement = "any_angle"
    path: object = None

    def _plan(self, grid, start, goal, rng):
        return pb.PlanResult(True, self.path, expansions=3)


@pytest.mark.parametrize(("path", "reason"), [
    (AROUND[[0, 3]], "segment 0 from (0.5, 0.5) to (0.5, 4.5) crosses a blocked cell"),
    (AROUND[:3], "path does not end at the goal"),
    (AROUND[1:], "path does not start at the start"),
    ([[0.5, 0.5], [np.inf, 0.5], [0.5, 4.5]], "path contains NaN or infinite coordinates"),
], ids=["through the wall", "short of the goal", "not from the start", "not finite"])
def test_plan_reports_a_rejected_path_as_invalid(path, reason) -> None:
    planner = _Canned()
    planner.path = path
    res = planner.plan(pb.Grid(WALL), (0.5, 0.5), (0.5, 4.5))
    assert not res.success and res.status == "invalid" and reason in res.info["invalid"]
    assert np.array_equal(res.info["invalid_path"], np.asarray(path, dtype=float))
    assert res.path.shape == (0, 2) and res.length == math.inf and res.expansions == 3
    assert res.info["movement"] == "any_angle"


def test_plan_measures_an_accepted_path_given_as_a_list() -> None:
    planner = _Canned()
    planner.path = AROUND.tolist()
    res = planner.plan(pb.Grid(WALL), AROUND[0], AROUND[-1])
    assert res.success and res.status == "ok" and res.info == {"movement": "any_angle"}
    assert res.path.dtype == np.float64 and np.array_equal(res.path, AROUND)
    assert res.length == validate_and_measure(pb.Grid(WALL), AROUND)[1]


@pytest.mark.parametrize("point", [
    (1.5, 0.5), [1, 0.5], np.array([1.5, 0.5]), np.array([3, 0]), np.array([[1.5], [0.5]]),
    [[1.5, 0.5]], (np.float32(1.5), "0.5"), np.array([0.5, 1.5])[::-1],
], ids=["tuple", "int-list", "array", "int-array", "column", "nested", "mixed", "view"])
def test_check_point_returns_a_fresh_flat_float_array(point) -> None:
    p = pb.Grid(WALL).check_point(point, "start")
    assert p.shape == (2,) and p.dtype == np.float64 and p.flags.writeable
    assert p.flags.c_contiguous
    assert p.tolist() == np.asarray(point, dtype=float).reshape(-1).tolist()
    if isinstance(point, np.ndarray):
        assert not np.shares_memory(p, point)


@pytest.mark.parametrize(("point", "match"), [
    ((1.0, 2.0, 3.0), r"^start must be two finite numbers \(x, y\), got \(1\.0, 2\.0, 3\.0\)$"),
    (np.array(1.5), r"^start must be two finite numbers \(x, y\), got array\(1\.5\)$"),
    ((1.0, np.inf), r"^start must be two finite numbers"),
    ((5.0, 1.0), r"^start \(5, 1\) is outside map 'grid'; expected 0 <= x < 5 and 0 <= y < 5$"),
    ((0.5, 2.5), r"^start \(0\.5, 2\.5\) lies in blocked cell \(0, 2\) of map 'grid'$"),
    ((1.0, 2.0), r"^start \(1, 2\) lies in blocked cell \(1, 2\)"),
    ((0.0, 0.0), r"^start \(0, 0\) lies on a cell boundary between blocked cells of map 'grid'"),
])
def test_check_point_rejections_keep_their_messages(point, match) -> None:
    with pytest.raises(pb.InvalidQueryError, match=match):
        pb.Grid(WALL).check_point(point, "start")
