"""Exact grid planners against the brute-force reference on small random grids, plus hand cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pathbench as pb
from tests.brute_force import legal_move, octile_distance, octile_distances
from tests.grid_strategies import tricky_grids

EXACT_PLANNERS = ["astar", "dijkstra", "bidirectional_astar", "jps"]
SQRT2 = math.sqrt(2.0)


@st.composite
def queries(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A grid up to 12 x 12 with 0-45 % blocked cells, and a free start and goal point."""
    h, w = draw(st.integers(1, 12)), draw(st.integers(1, 12))
    density = draw(st.floats(0.0, 0.45))
    noise = draw(arrays(np.float64, (h, w), elements=st.floats(0.0, 1.0)))
    occ = noise > 1.0 - density  # noise shrinks to 0, i.e. towards free cells
    free = [(x, y) for y in range(h) for x in range(w) if not occ[y, x]]
    if not free:
        occ[0, 0], free = False, [(0, 0)]
    offset = st.floats(0.0, 0.999)
    points = []
    for _ in range(2):
        x, y = draw(st.sampled_from(free))
        point = np.array([x + draw(offset), y + draw(offset)])
        if np.all(point == np.floor(point)):  # a lattice corner may be squeezed, so not free
            point += 0.5
        points.append(point)
    return occ, points[0], points[1]


def grid_cells(path: np.ndarray, start: np.ndarray, goal: np.ndarray) -> list[tuple[int, int]]:
    """The cell sequence of a path: start cell, the interior points (cell centres), goal cell."""
    inner = path[1:-1] - 0.5
    assert np.array_equal(inner, np.round(inner)), f"interior points are not cell centres: {path}"
    cells = [pb.Grid.cell_of(start)] + [tuple(c) for c in inner.astype(int).tolist()]
    cells.append(pb.Grid.cell_of(goal))
    return [c for i, c in enumerate(cells) if i == 0 or c != cells[i - 1]]


def expected_length(occ: np.ndarray, start: np.ndarray, goal: np.ndarray) -> float:
    """Brute-force length of the path start -> start centre -> ... -> goal centre -> goal."""
    s, g = pb.Grid.cell_of(start), pb.Grid.cell_of(goal)
    inner = octile_distance(occ, s, g)
    if math.isinf(inner):
        return inner
    return (float(np.hypot(*(pb.Grid.centre(s) - start))) + inner
            + float(np.hypot(*(goal - pb.Grid.centre(g)))))


@pytest.mark.parametrize("name", EXACT_PLANNERS)
@settings(max_examples=300, deadline=None)
@given(query=queries())
def test_matches_brute_force(name: str, query: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
    occ, start, goal = query
    grid = pb.Grid(occ, id="random")
    planner = pb.make(name)
    result = planner.plan(grid, start, goal, rng=0)
    expected = expected_length(occ, start, goal)
    assert result.success == (expected < math.inf)
    if not result.success:
        assert result.status == "no_path" and result.length == math.inf
        return
    assert result.status == "ok"
    assert abs(result.length - expected) <= 1e-9, (result.length, expected)
    assert pb.validate_path(grid, result.path, start, goal)
    cells = grid_cells(result.path, start, goal)
    for a, b in zip(cells[:-1], cells[1:], strict=True):
        assert legal_move(occ, a, b), f"illegal grid move {a} -> {b}"
    again = planner.plan(grid, start, goal, rng=1)
    assert np.array_equal(again.path, result.path) and again.expansions == result.expansions


@settings(max_examples=120, deadline=None)
@given(occ=tricky_grids(), data=st.data())
def test_jps_matches_astar_and_brute_force_on_gaps_and_squeezes(occ: np.ndarray,
                                                               data: st.DataObject) -> None:
    """jps and astar from one start cell to every free cell, on grids with walls, one-cell
    gaps and diagonal squeezes: the brute-force length (1e-9), or no path for both, and
    legal moves only."""
    free = [(x, y) for y in range(occ.shape[0]) for x in range(occ.shape[1]) if not occ[y, x]]
    if not free:
        return
    source = data.draw(st.sampled_from(free))
    dist = octile_distances(occ, source)
    grid = pb.Grid(occ, id="tricky")
    jps, astar = pb.make("jps"), pb.make("astar")
    start = pb.Grid.centre(source)
    for cell in free:
        goal = pb.Grid.centre(cell)
        j, a = jps.plan(grid, start, goal), astar.plan(grid, start, goal)
        assert j.success == a.success == (cell in dist), cell
        if not j.success:
            continue
        assert abs(j.length - dist[cell]) <= 1e-9 and abs(j.length - a.length) <= 1e-9, cell
        cells = grid_cells(j.path, start, goal)
        assert all(legal_move(occ, p, q) for p, q in zip(cells[:-1], cells[1:], strict=True))


@pytest.mark.parametrize("name", EXACT_PLANNERS)
def test_wall_with_one_gap(name: str) -> None:
    occ = np.zeros((5, 7), dtype=bool)
    occ[:, 3] = True
    occ[2, 3] = False  # the gap, entered and left only straight (its diagonals cut corners)
    result = pb.make(name).plan(pb.Grid(occ), (0.5, 0.5), (6.5, 0.5))
    assert result.success
    assert result.length == pytest.approx(2 + 4 * SQRT2, abs=1e-12)
    assert [3.5, 2.5] in result.path.tolist()


@pytest.mark.parametrize("name", EXACT_PLANNERS)
def test_diagonal_squeeze_is_not_passed(name: str) -> None:
    occ = np.zeros((5, 5), dtype=bool)
    occ[2, 2] = occ[3, 3] = True  # (2, 3) and (3, 2) touch only through the squeezed corner
    result = pb.make(name).plan(pb.Grid(occ), (2.5, 3.5), (3.5, 2.5))
    assert result.success
    # around (2, 2): (2,3) -> (1,3) -> (1,2) -> (1,1) -> (2,1) -> (3,1) -> (3,2), or the mirror
    assert result.length == pytest.approx(6.0, abs=1e-12)
    wall = np.zeros((6, 6), dtype=bool)
    wall[np.arange(6), 5 - np.arange(6)] = True  # an anti-diagonal of corner-touching cells
    blocked = pb.make(name).plan(pb.Grid(wall), (0.5, 0.5), (5.5, 5.5))
    assert not blocked.success and blocked.status == "no_path"


@pytest.mark.parametrize("name", EXACT_PLANNERS)
def test_first_meeting_is_not_shortest(name: str) -> None:
    # Going over the top costs 3 + 3 sqrt 2; the frontiers of bidirectional A* meet there
    # first, and stopping then (or a little before Pohl's rule allows) returns that route.
    rows = [".......",
            ".......",
            "..@....",
            ".@.....",
            "......@"]
    occ = np.array([[c == "@" for c in row] for row in rows])
    result = pb.make(name).plan(pb.Grid(occ), (0.5, 2.5), (5.5, 4.5))
    assert result.length == pytest.approx(7.0, abs=1e-12)  # down, then along the bottom row


@pytest.mark.parametrize("name", EXACT_PLANNERS)
def test_start_equals_goal(name: str) -> None:
    grid = pb.Grid(np.zeros((3, 3), dtype=bool))
    same = pb.make(name).plan(grid, (1.5, 1.5), (1.5, 1.5))
    assert same.success and same.length == 0.0
    assert same.path.tolist() == [[1.5, 1.5], [1.5, 1.5]]
    one_cell = pb.make(name).plan(grid, (1.25, 1.5), (1.5, 1.75))
    assert one_cell.success and one_cell.length == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize("name", EXACT_PLANNERS)
def test_unreachable_goal(name: str) -> None:
    occ = np.zeros((5, 5), dtype=bool)
    occ[1:4, 1:4] = True
    occ[2, 2] = False  # a free cell walled in on all 8 sides
    result = pb.make(name).plan(pb.Grid(occ), (0.5, 0.5), (2.5, 2.5))
    assert not result.success
    assert result.status == "no_path" and result.length == math.inf and result.path.shape == (0, 2)
