"""D* Lite and LPA*: after every change of the grid, the repaired path is as short as A*'s
from scratch, for fewer expansions; as dynamic-env baselines through the trial runner."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import pathbench as pb
from pathbench.geometry import path_length
from pathbench.kernels.astar import astar_search
from pathbench.planners.incremental import METHODS, IncrementalSearch
from pathbench.results import records_to_frame
from pathbench.runner import expand_trials, run_trials

CONF = Path(__file__).resolve().parent.parent / "conf"


def env_cfg(name: str) -> dict:
    return yaml.safe_load((CONF / "env" / f"{name}.yaml").read_text())


def planner_params(name: str) -> dict:
    return yaml.safe_load((CONF / "planner" / f"{name}.yaml").read_text())["params"]


def _astar_length(occ: np.ndarray, start: np.ndarray, goal: np.ndarray) -> tuple[float, int]:
    """A* from scratch between the cells of ``start`` and ``goal``: (length, expansions)."""
    cells, expansions = astar_search(occ, int(start[0]), int(start[1]), int(goal[0]),
                                     int(goal[1]), 1.0)
    return (path_length(cells + 0.5) if len(cells) else np.inf), int(expansions)


def _free_cell(rng: np.random.Generator, occ: np.ndarray) -> np.ndarray:
    free = np.argwhere(~occ)
    y, x = free[rng.integers(len(free))]
    return np.array([x + 0.5, y + 0.5])


@pytest.mark.parametrize("method", METHODS)
def test_every_repair_is_as_short_as_astar_from_scratch_and_expands_less(method):
    """Random grids, random sequences of cells blocked and freed while the robot walks its
    path: after each change the repaired path has A*'s length (1e-9), or neither has one."""
    rng = np.random.default_rng(20021)
    repaired, scratch, compared, no_path = [], [], 0, 0
    for _ in range(25):
        h, w = rng.integers(6, 28, size=2)
        occ = rng.random((h, w)) < rng.uniform(0.1, 0.35)
        occ[0, 0] = False
        start, goal = _free_cell(rng, occ), _free_cell(rng, occ)
        search = IncrementalSearch(method)
        for step in range(12):
            res = search.search(occ, start, goal)
            expected, astar_expansions = _astar_length(occ, start, goal)
            assert res.success == np.isfinite(expected), (method, step)
            if res.success:
                assert pb.validate_path(pb.Grid(occ), res.path, start, goal)
                assert abs(path_length(res.path) - expected) <= 1e-9, (method, step)
                compared += 1
            else:
                no_path += 1
            if step:
                repaired.append(res.expansions)
                scratch.append(astar_expansions)
            if res.success and len(res.path) > 2 and rng.random() < 0.5:
                start = res.path[1].copy()  # the robot moves one cell on
            for _ in range(rng.integers(1, 5)):  # cells blocked or freed, not the robot's or goal's
                x, y = rng.integers(w), rng.integers(h)
                if (x, y) not in {(int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))}:
                    occ[y, x] = not occ[y, x]
    assert compared > 150 and no_path > 5  # both outcomes were exercised
    assert np.mean(repaired) < np.mean(scratch), (np.mean(repaired), np.mean(scratch))


@pytest.mark.parametrize("method", METHODS)
def test_a_new_goal_or_map_starts_the_search_afresh(method):
    search = IncrementalSearch(method)
    occ = np.zeros((8, 9), dtype=bool)
    first = search.search(occ, np.array([0.5, 0.5]), np.array([8.5, 7.5]))
    again = search.search(occ, np.array([0.5, 0.5]), np.array([8.5, 7.5]))
    assert again.expansions <= 1 and again.length == first.length  # nothing changed
    moved_goal = search.search(occ, np.array([0.5, 0.5]), np.array([3.5, 7.5]))
    assert moved_goal.length == pytest.approx(_astar_length(occ, [0.5, 0.5], [3.5, 7.5])[0])
    other = search.search(np.zeros((4, 4), dtype=bool), np.array([0.5, 0.5]), np.array([3.5, 3.5]))
    assert other.success and other.length == pytest.approx(3 * np.sqrt(2))


@pytest.fixture(scope="module")
def dynamic_trials():
    specs = [s for p in ("dstar_lite", "lpa_star", "astar_replan") for e in ("dyn_env1", "dyn_env2")
             for s in expand_trials(pb.planner_class(p), planner_params(p), env_cfg(e), trials=4,
                                    compute_anyangle=False)]
    return records_to_frame(run_trials(specs, backend="sequential"))


def test_incremental_replanners_travel_and_record_expansions_per_replan(dynamic_trials):
    rows = dynamic_trials
    assert set(rows["status"]) <= {"ok", "collided"}, rows[["planner", "status", "error"]]
    replanned = rows[rows["replans"] > 0]
    assert len(replanned) and replanned["expansions_per_replan"].notna().all()
    assert rows.loc[rows["replans"] == 0, "expansions_per_replan"].isna().all()
    mean = replanned.groupby("planner")["expansions_per_replan"].mean()
    assert mean["dstar_lite"] < mean["astar_replan"] and mean["lpa_star"] < mean["astar_replan"]


def test_on_a_static_grid_the_first_search_is_an_optimal_octile_path():
    from pathbench.maps import paper

    env = paper.env2()
    exact = pb.make("astar").plan(env.grid, env.start, env.goal).length
    for name in METHODS:
        res = pb.make(name).plan(env.grid, env.start, env.goal, rng=0)
        assert res.success and res.length == pytest.approx(exact, abs=1e-9)
