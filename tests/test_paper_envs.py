"""The paper's static environments (section 4.1): sizes, queries, difficulty and routes."""

from __future__ import annotations

import numpy as np
import pytest

import pathbench as pb
from pathbench.kernels.line_of_sight import segment_free
from pathbench.maps.paper import ENV1, ENV2, PAPER_ENVS, env1, env2, parse_picture

PAPER = {  # name: (width, height, start, goal, best length in Tables 1-2)
    "env1": (32, 32, (5.4, 5.4), (28.1, 28.1), 49.937),
    "env2": (40, 40, (0.8, 36.7), (32.4, 0.6), 66.280),
}
PICTURES = {"env1": ENV1, "env2": ENV2}
# Cells that close the optimal route's corridor, and what the best remaining route costs.
OTHER_ROUTES = {
    "env1": [[(0, 9), (1, 9)],                  # the start pocket's left exit: over the top
             [(0, 14), (1, 14), (2, 14), (3, 14)]],  # below the box under the pocket: above it
    "env2": [[(22, 27), (23, 27)],              # lower wall's near door: the far door
             [(18, 13), (19, 13), (20, 13)]],   # upper wall's door: the far left door
}


def optimum(grid: pb.Grid, start, goal) -> pb.PlanResult:
    return pb.make("astar").plan(grid, start, goal)


@pytest.mark.parametrize("name", sorted(PAPER))
def test_size_and_query_as_in_paper(name):
    env = PAPER_ENVS[name]()
    width, height, start, goal, best = PAPER[name]
    assert env.name == name and env.grid.id == f"paper-{name}"
    assert (env.grid.width, env.grid.height) == (width, height)
    assert env.start == start and env.goal == goal and env.paper_best_length == best
    env.grid.check_point(env.start, "start")
    env.grid.check_point(env.goal, "goal")


@pytest.mark.parametrize("name", sorted(PAPER))
def test_picture_marks_start_and_goal(name):
    env = PAPER_ENVS[name]()
    rows = PICTURES[name].strip("\n").split("\n")
    for mark, point in (("S", env.start), ("G", env.goal)):
        x, y = pb.Grid.cell_of(point)
        assert rows[y][x] == mark
        assert sum(row.count(mark) for row in rows) == 1


@pytest.mark.parametrize("name", sorted(PAPER))
def test_straight_line_blocked(name):
    env = PAPER_ENVS[name]()
    assert not segment_free(env.grid.occupancy, *env.start, *env.goal)


@pytest.mark.parametrize("name, pinned", [("env1", 49.920310), ("env2", 66.644112)])
def test_octile_optimum_on_paper_scale(name, pinned):
    env = PAPER_ENVS[name]()
    res = optimum(env.grid, env.start, env.goal)
    assert res.success
    assert 0.9 * env.paper_best_length <= res.length <= 1.1 * env.paper_best_length
    assert abs(res.length / env.paper_best_length - 1) <= 0.01  # the design target
    assert res.length == pytest.approx(pinned, abs=1e-5)  # the maps have not drifted


@pytest.mark.parametrize("name", sorted(PAPER))
def test_other_route_classes_are_longer(name):
    """Closing the optimal corridor leaves another route 5-15% longer, so a colony can
    settle on a worse corridor (the paper's ACO averages are 6-8% above its best)."""
    env = PAPER_ENVS[name]()
    best = optimum(env.grid, env.start, env.goal).length
    for cut in OTHER_ROUTES[name]:
        occ = env.grid.occupancy.copy()
        for x, y in cut:
            assert not occ[y, x]
            occ[y, x] = True
        other = optimum(pb.Grid(occ), env.start, env.goal)
        assert other.success
        assert 1.05 * best <= other.length <= 1.15 * best


def test_env1_path_runs_through_p_and_m():
    """Section 4.2's local start P and goal M lie on every optimal path of env1, joined by
    its diagonal, with room beside it for a local planner to swerve round an obstacle."""
    env = env1()
    p, m = (9.5, 15.5), (17.5, 23.5)
    res = optimum(env.grid, env.start, env.goal)
    vertices = [tuple(v) for v in res.path]
    assert p in vertices and m in vertices
    i, j = vertices.index(p), vertices.index(m)
    assert vertices[i:j + 1] == [(p[0] + k, p[1] + k) for k in range(9)]
    for x, y in (p, m):
        occ = env.grid.occupancy.copy()
        occ[int(y), int(x)] = True
        assert optimum(pb.Grid(occ), env.start, env.goal).length > res.length + 1e-6
    occ = env.grid.occupancy
    detour = (11.5, 20.5)  # 2.1 cells off the diagonal
    assert segment_free(occ, *p, *detour) and segment_free(occ, *detour, *m)


def test_deterministic():
    for make in (env1, env2):
        a, b = make(), make()
        assert np.array_equal(a.grid.occupancy, b.grid.occupancy)
        assert (a.start, a.goal) == (b.start, b.goal)
    assert int(env1().grid.occupancy.sum()) == 333
    assert int(env2().grid.occupancy.sum()) == 506


def test_parse_picture_rejects_bad_rows():
    with pytest.raises(ValueError, match="row 1 has 2 cells, row 0 has 3"):
        parse_picture("...\n..\n", "bad")
    with pytest.raises(ValueError, match=r"row 0 holds \['@'\]"):
        parse_picture(".@.\n...\n", "bad")
    assert parse_picture("#S\nG.\n", "ok").tolist() == [[True, False], [False, False]]
