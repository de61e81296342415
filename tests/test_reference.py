"""The exact reference optima (pathbench/reference.py) against hand answers, brute force and
the MovingAI published lengths."""

from __future__ import annotations

import heapq
import math
from pathlib import Path

import numpy as np
import pytest
from brute_force import octile_distance
from hypothesis import given, settings
from hypothesis import strategies as st

import pathbench as pb
from pathbench.geometry import path_length
from pathbench.kernels.line_of_sight import point_free, segment_free
from pathbench.reference import anyangle_optimum, octile_optimum, unpruned_anyangle

Point = tuple[float, float]


def lattice_dijkstra(occ: np.ndarray, start: Point, goal: Point) -> float:
    """Brute force: Dijkstra over the full visibility graph of every free lattice point plus
    start and goal (a shortest path bends only at lattice points)."""
    h, w = occ.shape
    nodes = [start, goal] + [(float(x), float(y)) for y in range(h + 1) for x in range(w + 1)
                             if point_free(occ, float(x), float(y))]
    dist = [math.inf] * len(nodes)
    dist[0] = 0.0
    heap = [(0.0, 0)]
    done = [False] * len(nodes)
    while heap:
        d, i = heapq.heappop(heap)
        if done[i]:
            continue
        done[i] = True
        a = nodes[i]
        for j, b in enumerate(nodes):
            if not done[j] and segment_free(occ, a[0], a[1], b[0], b[1]):
                nd = d + math.dist(a, b)
                if nd < dist[j]:
                    dist[j] = nd
                    heapq.heappush(heap, (nd, j))
    return dist[1]


@st.composite
def queries(draw: st.DrawFn, max_side: int = 7, quarter: bool = False):
    """A random grid (up to ``max_side`` a side, up to 40% blocked) with a start in its left
    half and a goal in its right half, anywhere in free space: quarter-lattice offsets in
    the cell (centres, edges, corners) or, unless ``quarter``, any offset at least 1e-6 from
    the cell's edges (segment_free treats points within ~1e-10 of a grid line as on it)."""
    h = draw(st.integers(2, max_side))
    w = draw(st.integers(3, max_side))
    density = draw(st.sampled_from([0.1, 0.2, 0.3, 0.4]))
    occ = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((h, w)) < density
    quarters = st.integers(0, 3).map(lambda k: k / 4)
    offset = quarters if quarter else st.one_of(quarters, st.floats(1e-6, 0.99))
    points = []
    for columns in (range(w // 2), range(w // 2, w)):
        free = [(x, y) for x in columns for y in range(h) if not occ[y, x]]
        if not free:
            free = [(columns[0], 0)]
            occ[0, columns[0]] = False
        x, y = draw(st.sampled_from(free))
        p = (x + draw(offset), y + draw(offset))
        points.append(p if point_free(occ, *p) else (x + 0.5, y + 0.5))
    return pb.Grid(occ, id="random"), points[0], points[1]


def test_empty_map_is_euclidean() -> None:
    grid = pb.Grid(np.zeros((10, 12), dtype=bool))
    for s, g in [((0.5, 0.5), (11.5, 9.5)), ((5.4, 5.4), (1.1, 8.9)), ((3.0, 4.0), (3.0, 4.0))]:
        assert anyangle_optimum(grid, s, g) == pytest.approx(math.dist(s, g), abs=1e-12)


def test_around_one_wall_corner() -> None:
    occ = np.zeros((10, 10), dtype=bool)
    occ[2:8, 5] = True  # a vertical wall x in [5, 6], y in [2, 8]
    grid = pb.Grid(occ)
    s, g = (2.4, 5.4), (8.3, 5.7)  # around the bottom end: corners (5, 8) and (6, 8)
    expected = math.dist(s, (5, 8)) + 1.0 + math.dist((6, 8), g)
    length, path = anyangle_optimum(grid, s, g, return_path=True)
    assert length == pytest.approx(expected, abs=1e-12)
    assert np.allclose(path, [s, (5, 8), (6, 8), g])
    s, g = (4.5, 1.5), (6.5, 9.5)  # one corner: down the wall's left side, round (5, 8)
    expected = math.dist(s, (5, 8)) + math.dist((5, 8), g)
    assert anyangle_optimum(grid, s, g) == pytest.approx(expected, abs=1e-12)


def test_unreachable() -> None:
    occ = np.zeros((5, 5), dtype=bool)
    occ[:, 2] = True
    grid = pb.Grid(occ)
    assert anyangle_optimum(grid, (0.5, 0.5), (4.5, 4.5)) == math.inf
    assert octile_optimum(grid, (0.5, 0.5), (4.5, 4.5)) == math.inf
    length, path = anyangle_optimum(grid, (0.5, 0.5), (4.5, 4.5), return_path=True)
    assert length == math.inf and path.shape == (0, 2)


@pytest.mark.parametrize("fn", [octile_optimum, anyangle_optimum])
@pytest.mark.parametrize("point", [(1.5, 0.5), (-0.5, 0.5), (0.5, 3.0), (math.nan, 0.5),
                                   (1.0, 1.0), (0.0, 0.0)])
def test_bad_points_raise(fn, point) -> None:
    """Blocked, outside, not a number, a squeezed corner, the map's corner."""
    grid = pb.Grid(np.array([[False, True, False], [True, False, False]]), id="tiny")
    with pytest.raises(pb.InvalidQueryError, match="start"):
        fn(grid, point, (2.5, 1.5))
    with pytest.raises(pb.InvalidQueryError, match="goal"):
        fn(grid, (2.5, 1.5), point)


@settings(max_examples=400, deadline=None)
@given(queries(max_side=7))
def test_anyangle_matches_lattice_brute_force(query) -> None:
    grid, s, g = query
    length, path = anyangle_optimum(grid, s, g, return_path=True)
    expected = lattice_dijkstra(grid.occupancy, s, g)
    if expected == math.inf:
        assert length == math.inf
    else:
        assert length == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert pb.validate_path(grid, path, s, g)
        assert path_length(path) == pytest.approx(length, rel=1e-12, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(queries(quarter=True))
def test_anyangle_is_euclidean_exactly_when_the_segment_is_free(query) -> None:
    grid, s, g = query
    length = anyangle_optimum(grid, s, g)
    euclid = math.dist(s, g)
    if segment_free(grid.occupancy, s[0], s[1], g[0], g[1]):
        assert length == pytest.approx(euclid, rel=1e-12, abs=1e-12)
    else:
        assert length > euclid


@settings(max_examples=200, deadline=None)
@given(queries())
def test_octile_optimum_is_astar_and_bounds_anyangle(query) -> None:
    grid, s, g = query
    octile = octile_optimum(grid, s, g)
    anyangle = anyangle_optimum(grid, s, g)
    result = pb.make("astar").plan(grid, s, g)
    assert octile == result.length
    assert (octile == math.inf) == (anyangle == math.inf)
    assert anyangle <= octile + 1e-9
    if octile < math.inf:
        sc, gc = grid.cell_of(s), grid.cell_of(g)
        offsets = math.dist(s, grid.centre(sc)) + math.dist(grid.centre(gc), g)
        assert octile == pytest.approx(octile_distance(grid.occupancy, sc, gc) + offsets, abs=1e-9)


@pytest.mark.parametrize("name", ["random-32-32-20", "room-32-32-4", "arena"])
def test_octile_optimum_matches_movingai_lengths(movingai_dir: Path, name: str) -> None:
    """MovingAI's published optimal lengths (no corner cutting, printed to 8 decimals with
    sqrt(2) = 1.414213562, so up to ~1e-7 low); the any-angle optimum never exceeds them."""
    grid = pb.load_map(movingai_dir / f"{name}.map")
    scen = movingai_dir / (f"{name}.map.scen" if name == "arena" else f"{name}-random-1.scen")
    for sc in pb.load_scenarios(scen, grid)[::20]:
        octile = octile_optimum(grid, sc.start, sc.goal)
        assert octile == pytest.approx(sc.optimal_length, abs=1e-6)
        anyangle = anyangle_optimum(grid, sc.start, sc.goal)
        assert math.dist(sc.start, sc.goal) - 1e-9 <= anyangle <= octile + 1e-9


@settings(max_examples=300, deadline=None)
@given(queries(max_side=24))
def test_bounded_bucketed_search_equals_the_unpruned_one(query) -> None:
    """The octile/Theta* bound and the bucket skipping only drop vertices that cannot be on
    a shortest path: the length is the unpruned search's, to 1e-9, on maps up to 24 x 24."""
    grid, s, g = query
    length = anyangle_optimum(grid, s, g)
    unpruned = unpruned_anyangle(grid, s, g)
    assert (length == math.inf) == (unpruned == math.inf)
    if length < math.inf:
        assert length == pytest.approx(unpruned, rel=1e-9, abs=1e-9)
        assert length <= octile_optimum(grid, s, g) + 1e-9


def test_bounded_search_on_a_movingai_map(movingai_dir: Path) -> None:
    """Same on random-64-64-20 (1652 corners, buckets of 8 cells), every 25th scenario."""
    grid = pb.load_map(movingai_dir / "random-64-64-20.map")
    for sc in pb.load_scenarios(movingai_dir / "random-64-64-20-random-1.scen", grid)[::25]:
        s, g = tuple(sc.start), tuple(sc.goal)
        assert anyangle_optimum(grid, s, g) == pytest.approx(unpruned_anyangle(grid, s, g),
                                                             rel=1e-9, abs=1e-9)
