"""Seeded map generators: determinism, connected far-apart endpoints, and each layout's shape."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

import pathbench as pb
from pathbench.errors import ParameterError
from pathbench.maps.generators import (
    GENERATORS,
    cluttered_rectangles,
    generate,
    maze,
    rooms,
    uniform_random,
    warehouse,
)

EXAMPLES = {  # arguments (without seed) with room for randomness
    "uniform_random": dict(width=24, height=16, density=0.25),
    "rooms": dict(width=30, height=23, room_size=6, door_width=2),
    "maze": dict(width=25, height=19, corridor_width=2),
    "warehouse": dict(width=33, height=27, shelf_length=7, shelf_width=2, aisle_width=2),
    "cluttered_rectangles": dict(width=30, height=20, n_rects=8, max_size=6),
}


def reference_distances(occ: np.ndarray, source: tuple[int, int]) -> dict[tuple[int, int], float]:
    """Octile distances from ``source`` by plain Dijkstra; diagonals need both side cells free."""
    h, w = occ.shape

    def free(x: int, y: int) -> bool:
        return 0 <= x < w and 0 <= y < h and not occ[y, x]

    dist = {source: 0.0}
    heap = [(0.0, source)]
    while heap:
        d, (x, y) = heapq.heappop(heap)
        if d > dist[(x, y)]:
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if (dx, dy) == (0, 0) or not free(x + dx, y + dy):
                    continue
                if dx and dy and not (free(x + dx, y) and free(x, y + dy)):
                    continue
                nd = d + (math.sqrt(2.0) if dx and dy else 1.0)
                if nd < dist.get((x + dx, y + dy), math.inf) - 1e-12:
                    dist[(x + dx, y + dy)] = nd
                    heapq.heappush(heap, (nd, (x + dx, y + dy)))
    return dist


def assert_good_endpoints(m) -> None:
    """Start and goal: distinct free cell centres, connected, the goal far from the start."""
    occ = m.grid.occupancy
    (sx, sy), (gx, gy) = pb.Grid.cell_of(m.start), pb.Grid.cell_of(m.goal)
    assert m.start == (sx + 0.5, sy + 0.5) and m.goal == (gx + 0.5, gy + 0.5)
    assert not occ[sy, sx] and not occ[gy, gx] and (sx, sy) != (gx, gy)
    dist = reference_distances(occ, (sx, sy))
    assert (gx, gy) in dist
    assert dist[(gx, gy)] >= 0.9 * max(dist.values()) - 1e-9
    res = pb.make("astar").plan(m.grid, m.start, m.goal)
    assert res.success and res.length == pytest.approx(dist[(gx, gy)])
    # the start lies in the largest connected free region
    labels, n = ndimage.label(~occ)  # 4-connectivity = octile moves without corner cutting
    sizes = np.bincount(labels.ravel())[1:]
    assert sizes[labels[sy, sx] - 1] == sizes.max()


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_same_seed_same_map(name):
    a, b = generate(name, **EXAMPLES[name], seed=7), generate(name, **EXAMPLES[name], seed=7)
    assert np.array_equal(a.grid.occupancy, b.grid.occupancy)
    assert (a.start, a.goal, a.grid.id) == (b.start, b.goal, b.grid.id)


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_different_seeds_differ(name):
    grids = [generate(name, **EXAMPLES[name], seed=s).grid.occupancy for s in range(4)]
    assert not np.array_equal(grids[0], grids[1])
    assert len({g.tobytes() for g in grids}) >= 3


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_example_endpoints(name):
    for seed in range(5):
        assert_good_endpoints(generate(name, **EXAMPLES[name], seed=seed))


seeds = st.integers(0, 2**32 - 1)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 14), st.integers(3, 14), st.floats(0.0, 0.3), seeds)
def test_uniform_random_property(w, h, density, seed):
    m = uniform_random(w, h, density, seed)
    assert m.grid.shape == (h, w)
    assert abs(m.grid.occupancy.mean() - density) <= 0.5 / (w * h) + 1e-12
    assert_good_endpoints(m)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 16), st.integers(3, 16), st.data(), seeds)
def test_rooms_property(w, h, data, seed):
    room = data.draw(st.integers(1, min(w, h)))
    door = data.draw(st.integers(1, room))
    m = rooms(w, h, room, door, seed)
    assert ndimage.label(~m.grid.occupancy)[1] == 1  # every room reachable
    assert_good_endpoints(m)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 16), st.integers(3, 16), st.data(), seeds)
def test_maze_property(w, h, data, seed):
    c = data.draw(st.integers(1, (min(w, h) - 1) // 2))
    m = maze(w, h, c, seed)
    assert_maze_shape(m.grid.occupancy, c)
    assert_good_endpoints(m)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 16), st.integers(3, 16), st.data(), seeds)
def test_warehouse_property(w, h, data, seed):
    aisle = data.draw(st.integers(1, (min(w, h) - 1) // 2))
    length = data.draw(st.integers(1, w - 2 * aisle))
    depth = data.draw(st.integers(1, h - 2 * aisle))
    m = warehouse(w, h, length, depth, aisle, seed)
    assert_warehouse_shape(m.grid.occupancy, length, depth, aisle)
    assert_good_endpoints(m)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 16), st.integers(3, 16), st.data(), seeds)
def test_cluttered_rectangles_property(w, h, data, seed):
    # at most a third of the map blocked: more free cells than any set of pairwise
    # non-adjacent cells can hold, so two free cells always touch
    size = data.draw(st.integers(1, max(1, min(w, h) // 3)))
    n = data.draw(st.integers(0, 3))
    m = cluttered_rectangles(w, h, n, size, seed)
    assert m.grid.occupancy.sum() <= n * size * size
    assert_good_endpoints(m)


def assert_maze_shape(occ: np.ndarray, c: int) -> None:
    """Corridors exactly c wide, walls one cell thick, and one route between any two places."""
    free = ~occ
    square = np.ones((c, c), dtype=bool)
    # every free cell lies in a free c x c square ...
    assert np.array_equal(ndimage.binary_opening(free, square, border_value=0), free)
    # ... and no (c + 1) x (c + 1) square is free
    assert not ndimage.binary_erosion(free, np.ones((c + 1, c + 1)), border_value=0).any()
    # walls one cell thick inside the maze area (the blocked strip at right/bottom aside)
    h, w = occ.shape
    mw, mh = (w + 1) // (c + 1) * (c + 1) - 1, (h + 1) // (c + 1) * (c + 1) - 1
    assert not occ[mh:, :].size or occ[mh:, :].all()
    assert not occ[:, mw:].size or occ[:, mw:].all()
    inner = occ[:mh, :mw]
    assert not (inner[:-1, :-1] & inner[1:, :-1] & inner[:-1, 1:] & inner[1:, 1:]).any()
    # perfect: free space connected and without loops, i.e. every wall touches the border
    assert ndimage.label(free)[1] == 1
    walls, n = ndimage.label(occ, structure=np.ones((3, 3)))
    border = set(np.unique(np.concatenate([walls[0], walls[-1], walls[:, 0], walls[:, -1]])))
    assert set(range(1, n + 1)) <= border


def assert_warehouse_shape(occ: np.ndarray, length: int, depth: int, aisle: int) -> None:
    """Shelves are full length x depth rectangles, aisle_width apart and from the map edge."""
    h, w = occ.shape
    labels, n = ndimage.label(occ)
    assert n == ((w - aisle) // (length + aisle)) * ((h - aisle) // (depth + aisle))
    boxes = ndimage.find_objects(labels)
    for k, (ys, xs) in enumerate(boxes, start=1):
        assert (labels[ys, xs] == k).all()
        assert (ys.stop - ys.start, xs.stop - xs.start) == (depth, length)
        assert min(xs.start, ys.start, w - xs.stop, h - ys.stop) >= aisle
    for i, (ay, ax) in enumerate(boxes):
        for by, bx in boxes[i + 1:]:
            gap_x = max(bx.start - ax.stop, ax.start - bx.stop)
            gap_y = max(by.start - ay.stop, ay.start - by.stop)
            assert max(gap_x, gap_y) >= aisle


def test_uniform_random_density_exact():
    m = uniform_random(64, 64, 0.2, 3)
    assert m.grid.id == "random-64x64-d0.20-s3"
    assert m.grid.occupancy.sum() == round(0.2 * 64 * 64)
    assert uniform_random(10, 10, 0.255, 0).grid.id == "random-10x10-d0.255-s0"  # no clash


def test_rooms_hand_checked():
    """11 x 11 with rooms of 5: one vertical and one horizontal wall, four doors of 2."""
    occ = rooms(11, 11, 5, 2, seed=1).grid.occupancy
    assert occ.sum() == 21 - 4 * 2
    assert not occ[np.ix_([0, 1, 2, 3, 4, 6, 7, 8, 9, 10], [0, 1, 2, 3, 4, 6, 7, 8, 9, 10])].any()
    for wall in (occ[:5, 5], occ[6:, 5], occ[5, :5], occ[5, 6:]):
        gap = np.flatnonzero(~wall)
        assert len(gap) == 2 and gap[1] == gap[0] + 1  # one door, two cells wide


def test_maze_example_shape():
    for c in (1, 2, 3):
        assert_maze_shape(maze(31, 23, c, seed=c).grid.occupancy, c)


def test_maze_check_can_fail():
    """The corridor check rejects a maze whose corridors are wider than claimed."""
    occ = maze(25, 19, 2, seed=0).grid.occupancy
    with pytest.raises(AssertionError):
        assert_maze_shape(occ, 1)
    with pytest.raises(AssertionError):
        assert_maze_shape(occ, 3)


def test_warehouse_example_shape():
    m = warehouse(40, 30, 8, 2, 3, seed=5)
    assert m.grid.id == "warehouse-40x30-l8-w2-a3-s5"
    assert ndimage.label(m.grid.occupancy)[1] == 3 * 5  # (40 - 3) // 11 by (30 - 3) // 5
    assert_warehouse_shape(m.grid.occupancy, 8, 2, 3)


def test_cluttered_rectangles_single_rectangle():
    occ = cluttered_rectangles(20, 20, 1, 5, seed=3).grid.occupancy
    rows, cols = np.flatnonzero(occ.any(axis=1)), np.flatnonzero(occ.any(axis=0))
    assert occ.sum() == len(rows) * len(cols) and 1 <= len(rows) <= 5 and 1 <= len(cols) <= 5
    assert not cluttered_rectangles(9, 7, 0, 3, seed=0).grid.occupancy.any()


@pytest.mark.parametrize("call, needle", [
    (lambda: uniform_random(10, 10, 1.0, 0), "density=1.0"),
    (lambda: uniform_random(10, 10, -0.1, 0), "density=-0.1"),
    (lambda: uniform_random(0, 10, 0.1, 0), "width=0"),
    (lambda: uniform_random(10, 10.5, 0.1, 0), "height=10.5"),
    (lambda: uniform_random(10, 10, 0.1, -1), "seed=-1"),
    (lambda: uniform_random(10, True, 0.1, 0), "height=True"),
    (lambda: rooms(20, 20, 4, 5, 0), "door_width=5"),
    (lambda: rooms(20, 20, 21, 1, 0), "room_size=21"),
    (lambda: maze(20, 20, 0, 0), "corridor_width=0"),
    (lambda: maze(20, 20, 10, 0), "corridor_width=10"),
    (lambda: warehouse(20, 20, 19, 2, 1, 0), "shelf_length=19"),
    (lambda: warehouse(20, 20, 4, 2, 0, 0), "aisle_width=0"),
    (lambda: cluttered_rectangles(20, 20, -1, 3, 0), "n_rects=-1"),
    (lambda: cluttered_rectangles(20, 20, 3, 0, 0), "max_size=0"),
])
def test_bad_arguments_name_the_parameter(call, needle):
    with pytest.raises(ParameterError) as info:
        call()
    assert needle in str(info.value)
    assert "allowed range" in str(info.value) or "must be an integer" in str(info.value)


def test_no_room_for_endpoints_is_an_error():
    with pytest.raises(ParameterError, match="no two connected free cells"):
        uniform_random(3, 3, 0.89, 0)  # 8 of 9 cells blocked
    with pytest.raises(ParameterError, match="no shelf_length fits"):
        warehouse(4, 10, 1, 1, 2, 0)


def test_generate_by_name():
    assert generate("maze", width=9, height=9, corridor_width=1, seed=2).grid.id == "maze-9x9-c1-s2"
    with pytest.raises(ParameterError, match="unknown map generator 'mazes'"):
        generate("mazes", width=9, height=9, corridor_width=1, seed=2)
