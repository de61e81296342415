"""The exact free-space test (kernels/line_of_sight.py) on hand cases and against an exact
rational reference written from the model's definition."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pathbench.kernels.line_of_sight import first_bad_segment, point_free, segment_free


def grid(rows: list[str]) -> np.ndarray:
    """Occupancy from text rows: '#' blocked, '.' free; row index is y."""
    return np.array([[c == "#" for c in row] for row in rows], dtype=bool)


def free(occ: np.ndarray, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """segment_free in both directions; the test fails if they disagree."""
    forward = bool(segment_free(occ, a[0], a[1], b[0], b[1]))
    backward = bool(segment_free(occ, b[0], b[1], a[0], a[1]))
    assert forward == backward, f"segment_free not symmetric for {a} -> {b}"
    return forward


# --- hand cases -----------------------------------------------------------------------------

CENTRE_BLOCKED = grid(["...",
                       ".#.",
                       "..."])


def test_segment_through_a_blocked_cell_is_rejected() -> None:
    assert not free(CENTRE_BLOCKED, (0.5, 1.5), (2.5, 1.5))
    assert not free(CENTRE_BLOCKED, (0.5, 0.5), (2.5, 2.5))
    assert not free(CENTRE_BLOCKED, (0.5, 1.2), (2.5, 1.9))


def test_segment_along_an_obstacle_edge_is_allowed() -> None:
    assert free(CENTRE_BLOCKED, (0.0, 1.0), (3.0, 1.0))  # top edge of the blocked cell
    assert free(CENTRE_BLOCKED, (2.0, 0.5), (2.0, 2.5))  # right edge
    assert free(CENTRE_BLOCKED, (1.0, 1.0), (2.0, 1.0))  # exactly the edge, corner to corner


def test_segment_along_a_grid_line_between_two_blocked_cells_is_rejected() -> None:
    occ = grid(["...",
                ".#.",
                ".#.",
                "..."])
    assert not free(occ, (0.5, 2.0), (2.5, 2.0))  # crosses the shared edge's interior
    assert not free(occ, (1.5, 1.0), (1.5, 3.0))  # vertical, inside the cells
    walled = grid([".#.",
                   ".#."])
    assert not free(walled, (1.0, 0.5), (2.0, 0.5))  # across the blocked cell
    assert free(walled, (1.0, 0.5), (1.0, 1.5))  # left edge of the wall: free side on the left
    assert not point_free(walled, 1.0, 0.0)  # squeezed between the wall and the outside
    double = grid(["##.",
                   "##."])
    assert not free(double, (1.0, 0.5), (1.0, 1.5))  # the line between two blocked cells


def test_diagonal_squeeze_between_diagonally_blocked_cells_is_rejected() -> None:
    occ = grid([".#",
                "#."])
    assert not free(occ, (0.5, 0.5), (1.5, 1.5))
    assert not free(occ, (0.25, 0.75), (1.75, 1.25))  # through the corner at another slope
    other = grid(["#.",
                  ".#"])
    assert not free(other, (1.5, 0.5), (0.5, 1.5))
    assert not point_free(occ, 1.0, 1.0)
    assert not free(occ, (1.0, 1.0), (1.0, 1.0))  # a squeezed corner as a degenerate segment


def test_corner_with_one_blocked_neighbour() -> None:
    occ = grid([".#",
                ".."])
    assert free(occ, (0.5, 0.5), (1.5, 1.5))  # touches the blocked cell only at its corner
    assert point_free(occ, 1.0, 1.0)
    assert not free(occ, (0.5, 1.5), (1.5, 0.5))  # the other diagonal enters the blocked cell
    assert free(occ, (0.5, 1.5), (1.0, 1.0))  # ends on the corner


def test_endpoints_on_lattice_points() -> None:
    occ = grid(["...",
                ".#.",
                "..."])
    assert not free(occ, (1.0, 1.0), (2.0, 2.0))  # diagonal of the blocked cell
    assert free(occ, (0.0, 1.0), (1.0, 1.0))  # along its top edge, from the map boundary
    assert free(occ, (0.5, 0.5), (1.0, 1.0))  # up to its corner
    assert free(occ, (1.0, 0.0), (3.0, 1.0))  # ends on the map boundary, above the cell
    assert free(occ, (0.0, 2.0), (2.0, 0.0))  # touches the blocked cell only at corner (1, 1)
    assert not free(occ, (1.0, 2.0), (2.0, 1.0))  # its other diagonal, corner to corner


def test_outside_the_map_is_rejected() -> None:
    occ = np.zeros((2, 3), dtype=bool)
    assert not free(occ, (-0.5, 0.5), (0.5, 0.5))
    assert not free(occ, (0.5, 0.5), (3.5, 1.5))
    assert not free(occ, (1.5, -0.25), (1.5, 1.5))
    assert not point_free(occ, 3.0001, 1.0)
    assert free(occ, (0.5, 0.0), (2.5, 0.0))  # along the map's top boundary
    assert free(occ, (3.0, 0.5), (3.0, 1.5))  # along its right boundary
    assert not point_free(occ, 0.0, 0.0)  # a map corner: two outside cells meet diagonally
    assert not free(occ, (0.0, 0.0), (1.5, 1.5))


@pytest.mark.parametrize("transpose", [False, True], ids=["shallow", "steep"])
def test_shallow_and_steep_slopes(transpose: bool) -> None:
    """A slope-1/9 segment (and its transpose) passes exactly through lattice point (5, 1)."""
    def check(blocked_cells: list[tuple[int, int]]) -> bool:
        occ = np.zeros((3, 10), dtype=bool)
        for x, y in blocked_cells:
            occ[y, x] = True
        a, b = (0.5, 0.5), (9.5, 1.5)
        if transpose:
            occ, a, b = occ.T.copy(), a[::-1], b[::-1]
        return free(occ, a, b)

    assert check([])
    assert check([(5, 0)])  # touched only at the corner (5, 1)
    assert check([(4, 1)])
    assert not check([(5, 0), (4, 1)])  # diagonal squeeze at (5, 1)
    assert not check([(4, 0)])  # crossed
    assert not check([(5, 1)])
    assert check([(6, 0), (3, 1), (9, 0), (0, 1)])  # close misses
    assert not check([(9, 1)])


def test_segment_ending_just_past_a_squeezed_corner_is_rejected() -> None:
    occ = grid([".#",
                "#."])
    assert not free(occ, (0.5, 0.5), (1.0 + 1e-12, 1.0 + 1e-12))
    assert not free(occ, (0.5, 0.5), (1.0, 1.0 + 1e-12))  # ends in cell (1, 1), via cell (0, 1)


# --- exact rational reference ---------------------------------------------------------------

Point = tuple[Fraction, Fraction]


def ref_point_free(occ: np.ndarray, x: Fraction, y: Fraction) -> bool:
    """Free unless every cell whose closed square holds the point is blocked (outside the map
    counts as blocked), or the point is a lattice corner with two diagonally opposite cells
    blocked."""
    h, w = occ.shape

    def blocked(i: int, j: int) -> bool:
        return not (0 <= i < w and 0 <= j < h) or bool(occ[j, i])

    xs = [x.numerator - 1, x.numerator] if x.denominator == 1 else [math.floor(x)]
    ys = [y.numerator - 1, y.numerator] if y.denominator == 1 else [math.floor(y)]
    if all(blocked(i, j) for i in xs for j in ys):
        return False
    if len(xs) == 2 and len(ys) == 2:
        (i0, i1), (j0, j1) = xs, ys
        if (blocked(i0, j0) and blocked(i1, j1)) or (blocked(i1, j0) and blocked(i0, j1)):
            return False
    return True


def ref_segment_free(occ: np.ndarray, a: Point, b: Point) -> bool:
    """Exact: split the segment where it meets the grid lines x = k or y = k; freeness is
    constant on each open piece, so test every split point and every piece's midpoint."""
    ts = {Fraction(0), Fraction(1)}
    for axis in range(2):
        lo, hi = sorted((a[axis], b[axis]))
        if a[axis] != b[axis]:
            for k in range(math.ceil(lo), math.floor(hi) + 1):
                ts.add((k - a[axis]) / (b[axis] - a[axis]))
    ts_sorted = sorted(ts)
    samples = ts_sorted + [(s + t) / 2 for s, t in zip(ts_sorted[:-1], ts_sorted[1:], strict=True)]
    return all(ref_point_free(occ, a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
               for t in samples)


@st.composite
def grid_and_points(draw: st.DrawFn, n_points: int) -> tuple[np.ndarray, list[Point]]:
    """A random grid up to 6 x 6 and points on the quarter lattice around it (cell centres,
    edge midpoints, corners, and a margin outside the map)."""
    h = draw(st.integers(1, 6))
    w = draw(st.integers(1, 6))
    density = draw(st.sampled_from([0.0, 0.2, 0.4, 0.6]))
    seed = draw(st.integers(0, 2**32 - 1))
    occ = np.random.default_rng(seed).random((h, w)) < density
    points = [(Fraction(draw(st.integers(-2, 4 * w + 2)), 4),
               Fraction(draw(st.integers(-2, 4 * h + 2)), 4)) for _ in range(n_points)]
    return occ, points


@settings(max_examples=400, deadline=None)
@given(grid_and_points(2))
def test_segment_free_matches_exact_reference(case) -> None:
    occ, (a, b) = case
    got = free(occ, (float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
    assert got == ref_segment_free(occ, a, b), f"{a} -> {b} on\n{occ.astype(int)}"


@st.composite
def centre_segments(draw: st.DrawFn) -> tuple[np.ndarray, Point, Point]:
    """Segments between random cell centres on grids up to 8 x 8 (long, many slopes)."""
    h = draw(st.integers(1, 8))
    w = draw(st.integers(1, 8))
    occ = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((h, w)) < 0.25
    ends = [(Fraction(2 * draw(st.integers(0, w - 1)) + 1, 2),
             Fraction(2 * draw(st.integers(0, h - 1)) + 1, 2)) for _ in range(2)]
    return occ, ends[0], ends[1]


@settings(max_examples=300, deadline=None)
@given(centre_segments())
def test_centre_to_centre_segments_match_exact_reference(case) -> None:
    occ, a, b = case
    got = free(occ, (float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
    assert got == ref_segment_free(occ, a, b), f"{a} -> {b} on\n{occ.astype(int)}"


@settings(max_examples=300, deadline=None)
@given(grid_and_points(1))
def test_point_free_matches_exact_reference(case) -> None:
    occ, [(x, y)] = case
    assert bool(point_free(occ, float(x), float(y))) == ref_point_free(occ, x, y)


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 5).flatmap(grid_and_points))
def test_first_bad_segment_matches_exact_reference(case) -> None:
    """Each point is tested once, not once per segment: the index is still the first
    segment (or, for one point, the point) the exact reference rejects."""
    occ, points = case
    path = np.array([(float(x), float(y)) for x, y in points]).reshape(-1, 2)
    if len(points) == 1:
        want = -1 if ref_point_free(occ, *points[0]) else 0
    else:
        bad = [i for i in range(len(points) - 1)
               if not ref_segment_free(occ, points[i], points[i + 1])]
        want = bad[0] if bad else -1
    assert first_bad_segment(occ, path) == want, f"{points} on\n{occ.astype(int)}"
