"""sync_bidir_astar (the paper's improved A*, eqs 2-4) against brute-force references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pathbench as pb
from pathbench.maps.movingai import load_map, load_scenarios
from tests.brute_force import legal_move, moves, octile_distance

Cell = tuple[int, int]


@st.composite
def queries(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A grid up to 10 x 10 with 0-45 % blocked cells, and a free start and goal point."""
    h, w = draw(st.integers(1, 10)), draw(st.integers(1, 10))
    density = draw(st.floats(0.0, 0.45))
    noise = draw(arrays(np.float64, (h, w), elements=st.floats(0.0, 1.0)))
    occ = noise > 1.0 - density
    free = [(x, y) for y in range(h) for x in range(w) if not occ[y, x]]
    if not free:
        occ[0, 0], free = False, [(0, 0)]
    offset = st.one_of(st.just(0.5), st.floats(0.001, 0.999))  # off the lattice lines
    points = []
    for _ in range(2):
        x, y = draw(st.sampled_from(free))
        points.append(np.array([x + draw(offset), y + draw(offset)]))
    return occ, points[0], points[1]


def path_cells(path: np.ndarray, start: np.ndarray, goal: np.ndarray) -> list[Cell]:
    """The cells of a grid path: interior points must be cell centres."""
    inner = path[1:-1] - 0.5
    assert np.array_equal(inner, np.round(inner)), f"interior points are not cell centres: {path}"
    cells = [pb.Grid.cell_of(start)] + [tuple(c) for c in inner.astype(int).tolist()]
    cells.append(pb.Grid.cell_of(goal))
    return [c for i, c in enumerate(cells) if i == 0 or c != cells[i - 1]]


def pruned_reach(occ: np.ndarray, root: Cell, ref: np.ndarray, min_cos: float) -> set[Cell]:
    """Cells reachable from ``root`` by legal moves with D = cos(move, ref) >= min_cos."""
    norm = math.hypot(ref[0], ref[1])
    seen, todo = {root}, [root]
    while todo:
        a = todo.pop()
        for b, cost in moves(occ, a):
            d = ((b[0] - a[0]) * ref[0] + (b[1] - a[1]) * ref[1]) / (cost * norm)
            if b not in seen and d >= min_cos:
                seen.add(b)
                todo.append(b)
    return seen


def pruned_searches_meet(occ: np.ndarray, start: np.ndarray, goal: np.ndarray,
                         min_cos: float) -> bool:
    """Whether the pruned searches can meet, independent of expansion order.

    A search that never meets runs both OPEN lists dry, so each side closes exactly its
    pruned-reachable set; it meets iff some legal move joins the two sets.
    """
    s, g = pb.Grid.cell_of(start), pb.Grid.cell_of(goal)
    if s == g:
        return True
    fwd = pruned_reach(occ, s, goal - start, min_cos)
    bwd = pruned_reach(occ, g, start - goal, min_cos)
    return any(legal_move(occ, a, b) for a in fwd for b, _ in moves(occ, a) if b in bwd)


MIN_COS = st.sampled_from([-0.5, 0.0, 0.3, 0.8])
SQRT2 = math.sqrt(2.0)


def octile(a: Cell, b: Cell) -> float:
    dx, dy = abs(a[0] - b[0]), abs(a[1] - b[1])
    return (max(dx, dy) - min(dx, dy)) + SQRT2 * min(dx, dy)


def reference_search(occ: np.ndarray, start: np.ndarray, goal: np.ndarray, min_cos: float,
                     prune: bool, retarget: bool) -> tuple[list[Cell], Cell | None, list[int]]:
    """Readings 1-5 of the planner's docstring in plain Python (no fallback).

    Returns (path cells, meeting cell, [forward, backward] expansions).
    """
    w = occ.shape[1]
    s, t = pb.Grid.cell_of(start), pb.Grid.cell_of(goal)
    if s == t:
        return [s], s, [0, 0]
    index = lambda c: c[1] * w + c[0]  # noqa: E731
    refs = (goal - start, start - goal)
    g: tuple[dict, dict] = ({s: 0.0}, {t: 0.0})
    fkey: tuple[dict, dict] = ({s: octile(s, t)}, {t: octile(s, t)})
    parent: tuple[dict, dict] = ({s: None}, {t: None})
    closed: tuple[set, set] = (set(), set())
    opened: tuple[set, set] = ({s}, {t})
    last, expanded = [s, t], [0, 0]
    while opened[0] or opened[1]:
        targets = (last[1], last[0])
        for side in (0, 1):
            if not opened[side]:
                continue
            gs, aim = g[side], targets[side]

            def key(c: Cell, gs: dict = gs, aim: Cell = aim, side: int = side) -> tuple:
                f = gs[c] + octile(c, aim) if retarget else fkey[side][c]
                return f, -gs[c], index(c)

            n = min(opened[side], key=key)
            opened[side].remove(n)
            closed[side].add(n)
            expanded[side] += 1
            last[side] = n
            other = 1 - side
            links = [(c + g[other][b], index(b), b) for b, c in moves(occ, n) if b in closed[other]]
            if links:
                m = min(links)[2]
                fwd, bwd = (n, m) if side == 0 else (m, n)
                head, tail = [fwd], [bwd]
                while parent[0][head[-1]] is not None:
                    head.append(parent[0][head[-1]])
                while parent[1][tail[-1]] is not None:
                    tail.append(parent[1][tail[-1]])
                return head[::-1] + tail, m, expanded
            rx, ry = refs[side]
            for b, c in moves(occ, n):
                dot = (b[0] - n[0]) * rx + (b[1] - n[1]) * ry
                if b in closed[side] or (prune and dot / (c * math.hypot(rx, ry)) < min_cos):
                    continue
                if gs[n] + c < gs.get(b, math.inf):
                    gs[b], parent[side][b] = gs[n] + c, n
                    fkey[side][b] = gs[b] + octile(b, aim)
                    opened[side].add(b)
    return [], None, expanded


@settings(max_examples=200, deadline=None)
@given(query=queries(), min_cos=MIN_COS, pruning=st.booleans(), retarget=st.booleans())
def test_kernel_matches_reference(query: tuple[np.ndarray, np.ndarray, np.ndarray],
                                  min_cos: float, pruning: bool, retarget: bool) -> None:
    occ, start, goal = query
    grid = pb.Grid(occ)
    res = pb.make("sync_bidir_astar", fallback=False, direction_pruning=pruning,
                  min_cos=min_cos, retarget=retarget).plan(grid, start, goal)
    cells, meet, expanded = reference_search(occ, start, goal, min_cos,
                                             pruning and not np.array_equal(start, goal),
                                             retarget)
    assert res.success == bool(cells)
    assert res.info["meeting_cell"] == meet
    assert [res.info["forward_expansions"], res.info["backward_expansions"]] == expanded
    if cells:
        assert path_cells(res.path, start, goal) == cells


@settings(max_examples=200, deadline=None)
@given(query=queries(), min_cos=MIN_COS)
def test_random_grids_with_fallback(query: tuple[np.ndarray, np.ndarray, np.ndarray],
                                    min_cos: float) -> None:
    occ, start, goal = query
    grid = pb.Grid(occ)
    res = pb.make("sync_bidir_astar", min_cos=min_cos).plan(grid, start, goal)
    optimum = pb.make("astar").plan(grid, start, goal)
    exists = math.isfinite(octile_distance(occ, grid.cell_of(start), grid.cell_of(goal)))
    assert res.success == exists
    assert res.expansions == (res.info["forward_expansions"] + res.info["backward_expansions"]
                              + res.info["fallback_expansions"])
    meets = pruned_searches_meet(occ, start, goal, min_cos)
    assert (res.info["fallback"] == "astar") == (not meets)
    if not exists:
        assert res.status == "no_path"
        return
    assert res.status == "ok" and pb.validate_path(grid, res.path, start, goal)
    cells = path_cells(res.path, start, goal)
    assert cells[0] == grid.cell_of(start) and cells[-1] == grid.cell_of(goal)
    assert all(legal_move(occ, a, b) for a, b in zip(cells, cells[1:], strict=False))
    assert res.length >= optimum.length - 1e-9
    if res.info["fallback"] == "astar":
        assert "direction pruning" in res.info["fallback_reason"]
        assert res.length == pytest.approx(optimum.length, abs=1e-9)
        assert res.info["meeting_cell"] is None
    else:
        assert res.info["meeting_cell"] in cells


@settings(max_examples=150, deadline=None)
@given(query=queries(), min_cos=MIN_COS, pruning=st.booleans())
def test_random_grids_without_fallback(query: tuple[np.ndarray, np.ndarray, np.ndarray],
                                       min_cos: float, pruning: bool) -> None:
    occ, start, goal = query
    grid = pb.Grid(occ)
    planner = pb.make("sync_bidir_astar", fallback=False, direction_pruning=pruning,
                      min_cos=min_cos)
    res = planner.plan(grid, start, goal)
    exists = math.isfinite(octile_distance(occ, grid.cell_of(start), grid.cell_of(goal)))
    meets = pruned_searches_meet(occ, start, goal, min_cos if pruning else -math.inf)
    assert res.success == (exists and meets)
    assert res.info["fallback"] is None and res.info["fallback_expansions"] == 0
    if res.success:
        assert pb.validate_path(grid, res.path, start, goal)
    else:
        assert res.status == "no_path" and len(res.path) == 0
        assert ("reason" in res.info) == pruning


@pytest.mark.parametrize("retarget", [True, False])
def test_kernel_matches_reference_on_seeded_grids(retarget: bool) -> None:
    """Larger grids than hypothesis favours, where ties and multiple meeting links occur."""
    rng = np.random.default_rng(2021)
    for _ in range(300):
        h, w = rng.integers(4, 14, 2)
        occ = rng.random((h, w)) < rng.uniform(0.0, 0.4)
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        (ay, ax), (by, bx) = free[rng.choice(len(free), 2, replace=False)]
        start, goal = np.array([ax + 0.5, ay + 0.5]), np.array([bx + 0.5, by + 0.5])
        res = pb.make("sync_bidir_astar", fallback=False, retarget=retarget).plan(
            pb.Grid(occ), start, goal)
        cells, meet, expanded = reference_search(occ, start, goal, 0.0, True, retarget)
        assert res.info["meeting_cell"] == meet
        assert [res.info["forward_expansions"], res.info["backward_expansions"]] == expanded
        assert (path_cells(res.path, start, goal) if res.success else []) == cells


def u_trap() -> pb.Grid:
    """A U open to the left: reaching the goal on the right needs moves away from it."""
    occ = np.zeros((10, 10), dtype=bool)
    occ[2:8, 6] = True
    occ[2, 3:7] = True
    occ[7, 3:7] = True
    return pb.Grid(occ, id="u-trap")


def test_u_trap_falls_back_to_astar() -> None:
    grid, start, goal = u_trap(), (4.5, 4.5), (9.5, 4.5)
    res = pb.make("sync_bidir_astar").plan(grid, start, goal)
    optimum = pb.make("astar").plan(grid, start, goal)
    assert res.success and res.info["fallback"] == "astar"
    assert "did not meet" in res.info["fallback_reason"]
    assert res.length == pytest.approx(optimum.length)
    assert res.info["fallback_expansions"] == optimum.expansions
    assert res.expansions > optimum.expansions
    # every forward move must have dx >= 0 (D >= 0 against start -> goal = (5, 0)): the
    # forward search is stuck in the cup's 2 x 4 free cells
    assert res.info["forward_expansions"] == 8


def test_u_trap_without_fallback_fails_and_says_why() -> None:
    res = pb.make("sync_bidir_astar", fallback=False).plan(u_trap(), (4.5, 4.5), (9.5, 4.5))
    assert not res.success and res.status == "no_path"
    assert "direction pruning" in res.info["reason"] and res.info["fallback"] is None


def test_u_trap_without_pruning_needs_no_fallback() -> None:
    grid, start, goal = u_trap(), (4.5, 4.5), (9.5, 4.5)
    for params in ({"direction_pruning": False}, {"min_cos": -1.0}):
        res = pb.make("sync_bidir_astar", **params).plan(grid, start, goal)
        assert res.success and res.info["fallback"] is None
        assert pb.validate_path(grid, res.path, start, goal)


def test_pruning_drops_backward_moves() -> None:
    """With min_cos = 0 each side only moves with a non-negative component along its
    reference vector, so a met path never steps against start -> goal, except perhaps on
    the one connecting move."""
    grid = pb.Grid(np.zeros((12, 12), dtype=bool))
    start, goal = np.array([1.5, 2.5]), np.array([10.5, 8.5])
    res = pb.make("sync_bidir_astar").plan(grid, start, goal)
    steps = np.diff(res.path, axis=0)
    along = steps @ (goal - start)
    assert res.info["fallback"] is None and np.sum(along < 0) <= 1


@pytest.mark.parametrize("delta", [(9, 0), (0, -7), (6, 6), (-8, 8), (-5, -5), (-9, 0)])
def test_empty_map_straight_and_diagonal_queries_are_optimal(delta: tuple[int, int]) -> None:
    grid = pb.Grid(np.zeros((20, 20), dtype=bool))
    start = np.array([10.5, 10.5])
    goal = start + delta
    res = pb.make("sync_bidir_astar").plan(grid, start, goal)
    optimum = pb.make("astar").plan(grid, start, goal)
    assert res.length == pytest.approx(optimum.length)
    assert res.expansions == len(res.path) == optimum.expansions


def test_empty_map_other_queries_may_be_suboptimal() -> None:
    """The searches aim at each other's moving frontier, so even on an empty map a knight-
    like query can meet on a longer path than the optimum (reading 3 in the docstring)."""
    grid = pb.Grid(np.zeros((20, 20), dtype=bool))
    lengths = []
    for gx in range(20):
        for gy in range(20):
            if (gx, gy) != (3, 3):
                res = pb.make("sync_bidir_astar").plan(grid, (3.5, 3.5), (gx + 0.5, gy + 0.5))
                opt = pb.make("astar").plan(grid, (3.5, 3.5), (gx + 0.5, gy + 0.5))
                assert res.length >= opt.length - 1e-9
                lengths.append(res.length - opt.length)
    assert max(lengths) > 1e-6


def test_deterministic_and_ignores_rng() -> None:
    occ = np.random.default_rng(5).random((24, 24)) < 0.25
    occ[1, 1] = occ[22, 22] = False
    grid = pb.Grid(occ)
    planner = pb.make("sync_bidir_astar")
    first = planner.plan(grid, (1.5, 1.5), (22.5, 22.5), rng=0)
    for seed in (0, 1, 12345):
        again = planner.plan(grid, (1.5, 1.5), (22.5, 22.5), rng=seed)
        assert np.array_equal(first.path, again.path)
        assert first.expansions == again.expansions and first.info == again.info


def test_same_cell_start_and_goal() -> None:
    grid = pb.Grid(np.zeros((3, 3), dtype=bool))
    res = pb.make("sync_bidir_astar").plan(grid, (1.2, 1.3), (1.7, 1.6))
    assert res.success and res.info["meeting_cell"] == (1, 1) and res.expansions == 0
    assert np.allclose(res.path, [[1.2, 1.3], [1.5, 1.5], [1.7, 1.6]])  # via the centre, as astar


def test_bad_min_cos_is_rejected() -> None:
    with pytest.raises(pb.ParameterError, match="min_cos"):
        pb.make("sync_bidir_astar", min_cos=1.5)


def test_movingai_random_32_scenarios(movingai_dir) -> None:
    """Every scenario of random-32-32-20-random-1 solved; never shorter than the published
    optimum; the fallback fires on a few (measured: 10 of 409) and its paths are optimal."""
    grid = load_map(movingai_dir / "random-32-32-20.map")
    scenarios = load_scenarios(movingai_dir / "random-32-32-20-random-1.scen", grid)
    planner = pb.make("sync_bidir_astar")
    fallbacks, excess = 0, []
    for sc in scenarios:
        res = planner.plan(grid, sc.start, sc.goal)
        assert res.success, sc
        assert res.length >= sc.optimal_length - 1e-6
        if res.info["fallback"] == "astar":
            fallbacks += 1
            assert res.length == pytest.approx(sc.optimal_length, abs=1e-6)
        excess.append(res.length / sc.optimal_length - 1.0)
    assert 0 < fallbacks < 0.1 * len(scenarios)
    assert 0.0 < np.mean(excess) < 0.05
