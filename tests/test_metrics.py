"""Path metrics: hand cases, and exact clearance against a brute force over every square."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pathbench as pb
from pathbench import geometry, metrics


def test_length_is_the_planners_length() -> None:
    assert metrics.path_length is geometry.path_length
    assert metrics.path_length(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]])) == 6.0


@pytest.mark.parametrize(("path", "expected"), [
    ([[0, 0], [5, 0]], 0.0),
    ([[0, 0], [1, 0], [2, 0], [7, 0]], 0.0),
    ([[0, 0], [2, 0], [2, 3]], math.pi / 2),
    ([[0, 0], [2, 0], [2, -3]], math.pi / 2),
    ([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]], 3 * math.pi / 2),  # zig-zag, 90 degrees each
    ([[0, 0], [1, 0], [2, 1]], math.pi / 4),
    ([[0, 0], [1, 0], [0, 0]], math.pi),  # a U-turn
    ([[0, 0], [1, 0], [1, 0], [1, 0], [1, 2]], math.pi / 2),  # repeated points are skipped
    ([[3, 3]], 0.0),
    ([[3, 3], [3, 3]], 0.0),
])
def test_turning_angle_sum(path: list, expected: float) -> None:
    assert metrics.turning_angle_sum(np.array(path, dtype=float)) == pytest.approx(expected)


def numpy_turning_angle_sum(path: np.ndarray) -> float:
    """The metric as array operations (its definition before the compiled kernel)."""
    seg = np.diff(path, axis=0)
    seg = seg[np.hypot(seg[:, 0], seg[:, 1]) > 1e-12]
    if len(seg) < 2:
        return 0.0
    a, b = seg[:-1], seg[1:]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return float(np.sum(np.arctan2(np.abs(cross), np.sum(a * b, axis=1))))


@settings(max_examples=300, deadline=None)
@given(points=st.lists(st.tuples(st.one_of(st.floats(-50, 50), st.integers(-5, 5)),
                                 st.one_of(st.floats(-50, 50), st.integers(-5, 5))),
                       min_size=1, max_size=300))
def test_turning_angle_sum_is_the_array_definition_to_the_last_bit(points: list) -> None:
    path = np.array(points, dtype=float)
    assert metrics.turning_angle_sum(path) == numpy_turning_angle_sum(path)


def wall_grid() -> pb.Grid:
    """10 x 10 with row y = 2 blocked from x = 0 to x = 7 (squares [0, 8] x [2, 3])."""
    occ = np.zeros((10, 10), dtype=bool)
    occ[2, :8] = True
    return pb.Grid(occ)


@pytest.mark.parametrize(("path", "expected"), [
    ([[3.0, 3.0], [7.0, 3.0]], 0.0),                 # along the wall's lower edge
    ([[8.0, 1.0], [8.0, 2.5], [9.0, 5.0]], 0.0),     # along its end, then away
    ([[3.0, 4.5], [7.0, 4.5]], 1.5),                 # 1.5 below the wall
    ([[3.5, 4.5], [3.5, 5.5]], 1.5),                 # a vertical segment, nearest at its end
    ([[9.0, 2.5], [9.5, 2.5]], 0.5),                 # the border beats the wall's end (1.0)
    ([[2.0, 8.0], [2.0, 7.0]], 2.0),                 # the left border
    ([[5.0, 0.5]], 0.5),                             # a single point between wall and border
    ([[1.5, 2.5], [1.5, 5.0]], 0.0),                 # starts inside a blocked cell
])
def test_min_clearance_hand_cases(path: list, expected: float) -> None:
    assert metrics.min_clearance(wall_grid(), np.array(path)) == pytest.approx(expected, abs=1e-12)


def test_min_clearance_diagonal_past_a_corner() -> None:
    occ = np.zeros((12, 12), dtype=bool)
    occ[5, 5] = True  # square [5, 6] x [5, 6]
    grid = pb.Grid(occ)
    # x + y = 13 passes the corner (6, 6) at 1 / sqrt(2); x + y = 10 touches the corner
    # (5, 5); x + y = 11 crosses the square
    assert metrics.min_clearance(grid, np.array([[4.0, 9.0], [9.0, 4.0]])) == pytest.approx(
        1 / math.sqrt(2))
    assert metrics.min_clearance(grid, np.array([[3.0, 7.0], [7.0, 3.0]])) == 0.0
    assert metrics.min_clearance(grid, np.array([[4.0, 7.0], [7.0, 4.0]])) == 0.0


@pytest.mark.parametrize("end_x", [9, 21])
@pytest.mark.parametrize("transpose", [False, True])
def test_min_clearance_nearest_square_beyond_a_long_segment(end_x: int, transpose: bool) -> None:
    """The midpoint's nearest blocked centre is (15, 8); the nearest square is (end_x, 5),
    off one end of the segment and further from the midpoint."""
    occ = np.zeros((30, 30), dtype=bool)
    occ[5, end_x] = occ[8, 15] = True
    path = np.array([[10.5, 5.5], [20.5, 5.5]])
    if transpose:
        occ, path = occ.T, path[:, ::-1]
    assert metrics.min_clearance(pb.Grid(occ), path) == pytest.approx(0.5)


def test_min_clearance_empty_map_is_the_border() -> None:
    grid = pb.Grid(np.zeros((10, 20), dtype=bool))
    assert metrics.min_clearance(grid, np.array([[4.0, 5.0], [16.5, 5.0]])) == pytest.approx(3.5)


def test_compute_metrics() -> None:
    path = np.array([[3.5, 4.5], [6.5, 4.5], [6.5, 8.5]])
    got = metrics.compute_metrics(wall_grid(), path)
    assert list(got) == list(metrics.METRICS) == ["length", "smoothness", "min_clearance"]
    assert got == pytest.approx({"length": 7.0, "smoothness": math.pi / 2, "min_clearance": 1.5})
    empty = metrics.compute_metrics(wall_grid(), np.zeros((0, 2)))
    assert list(empty) == list(metrics.METRICS) and all(math.isnan(v) for v in empty.values())


def test_bad_path_is_rejected() -> None:
    with pytest.raises(ValueError, match="N x 2"):
        metrics.turning_angle_sum(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="N x 2"):
        metrics.min_clearance(wall_grid(), np.array([[0.0, np.nan]]))


def brute_clearance(occ: np.ndarray, path: np.ndarray) -> float:
    """Distance to every blocked square and to a ring of blocked squares round the map, by
    ternary search along each segment (distance to a convex set is convex along a line)."""
    padded = np.pad(occ, 1, constant_values=True)
    ys, xs = np.nonzero(padded)
    lo_x, lo_y = xs - 1.0, ys - 1.0  # squares [lo, lo + 1] in world coordinates

    def dist(p: np.ndarray) -> np.ndarray:  # p: (..., 2) points, one per square
        dx = np.maximum(np.maximum(lo_x - p[..., 0], 0.0), p[..., 0] - (lo_x + 1))
        dy = np.maximum(np.maximum(lo_y - p[..., 1], 0.0), p[..., 1] - (lo_y + 1))
        return np.hypot(dx, dy)

    best = math.inf
    ends = list(zip(path[:-1], path[1:], strict=True)) or [(path[0], path[0])]
    for a, b in ends:
        lo, hi = np.zeros(len(xs)), np.ones(len(xs))
        for _ in range(200):
            m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
            f1 = dist(a + m1[:, None] * (b - a))
            f2 = dist(a + m2[:, None] * (b - a))
            lo, hi = np.where(f1 > f2, m1, lo), np.where(f1 > f2, hi, m2)
        best = min(best, float(np.min(dist(a + lo[:, None] * (b - a)))))
    return best


@st.composite
def grids_and_paths(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """A grid up to 10 x 10 (0-60 % blocked) and a polyline of 1-5 points inside the map,
    often on lattice lines or half-cells, so that touching and grazing cases come up."""
    h, w = draw(st.integers(1, 10)), draw(st.integers(1, 10))
    density = draw(st.floats(0.0, 0.6))
    occ = draw(arrays(np.float64, (h, w), elements=st.floats(0.0, 1.0))) > 1.0 - density
    n = draw(st.integers(1, 5))

    def coord(size: int) -> st.SearchStrategy[float]:
        return st.one_of(st.floats(0.0, float(size)),
                         st.integers(0, 2 * size).map(lambda k: k / 2))

    points = [[draw(coord(w)), draw(coord(h))] for _ in range(n)]
    return occ, np.array(points, dtype=float)


@settings(max_examples=300, deadline=None)
@given(case=grids_and_paths())
def test_min_clearance_matches_brute_force(case: tuple[np.ndarray, np.ndarray]) -> None:
    occ, path = case
    got = metrics.min_clearance(pb.Grid(occ), path)
    assert got == pytest.approx(brute_clearance(occ, path), abs=1e-9)


def test_min_clearance_matches_brute_force_on_planner_paths() -> None:
    """Long grid paths on a 40 x 40 map, where the distance-transform bound prunes most."""
    rng = np.random.default_rng(3)
    occ = rng.random((40, 40)) < 0.08
    occ[:, 20] = True
    occ[5, 20] = occ[2, 2] = occ[37, 37] = occ[30, 3] = False
    grid = pb.Grid(occ)
    for goal in ((37.5, 37.5), (3.2, 30.9)):
        res = pb.make("astar").plan(grid, (2.5, 2.5), goal)
        assert res.success
        assert metrics.min_clearance(grid, res.path) == pytest.approx(
            brute_clearance(occ, res.path), abs=1e-9)
