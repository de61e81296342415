"""OMPL's planners in the registry: valid paths never shorter than the any-angle optimum on
env1, env2 and a MovingAI map, anytime convergence, repeatability where OMPL allows it, and
the install hint when OMPL is missing."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pathbench as pb
from pathbench.cli import expand_arguments
from pathbench.errors import PlannerUnavailableError
from pathbench.maps import paper
from pathbench.maps.movingai import load_map, load_scenarios
from pathbench.planners.ompl_planners import INSTALL_HINT
from pathbench.reference import anyangle_optimum
from pathbench.results import read_trials
from pathbench.testing import check_planner

OMPL = ("rrt_connect", "rrt_star", "informed_rrt_star", "prm_star", "bit_star")
ANYTIME = OMPL[1:]
DATA = Path(pb.__file__).resolve().parent / "data" / "movingai"
LIMIT = 0.2  # seconds per plan: enough for a first path on these maps


def _queries():
    for env in (paper.env1(), paper.env2()):
        yield env.name, env.grid, env.start, env.goal
    grid = load_map(DATA / "random-32-32-20.map")
    for sc in load_scenarios(DATA / "random-32-32-20.map.scen", grid)[-2:]:  # the longest
        yield f"random-32-32-20#{sc.index}", grid, sc.start, sc.goal


@pytest.fixture(scope="module")
def plans():
    pytest.importorskip("ompl")
    out = {}
    for label, grid, start, goal in _queries():
        optimum = anyangle_optimum(grid, start, goal)
        for name in OMPL:
            res = pb.make(name, time_limit_s=LIMIT).plan(grid, start, goal, rng=3)
            out[name, label] = (res, grid, start, goal, optimum)
    return out


def test_every_planner_returns_valid_paths_no_shorter_than_the_any_angle_optimum(plans):
    for (name, label), (res, grid, start, goal, optimum) in plans.items():
        assert res.status == "ok", (name, label, res.status, res.info)
        assert pb.validate_path(grid, res.path, start, goal), (name, label)
        assert res.length >= optimum - 1e-9, (name, label, res.length, optimum)


def test_anytime_planners_record_their_best_length_over_time(plans):
    for (name, label), (res, *_rest) in plans.items():
        if name not in ANYTIME:
            assert res.convergence is None
            continue
        costs, times = np.asarray(res.convergence), np.asarray(res.info["convergence_time_s"])
        assert len(costs) == len(times) == 20, (name, label)
        assert np.all(np.diff(times) > 0) and times[-1] >= 0.9 * LIMIT, (name, times)
        finite = costs[np.isfinite(costs)]
        assert len(finite) and np.all(np.diff(finite) <= 1e-12), (name, label, costs)
        assert costs[-1] == pytest.approx(res.length), (name, label)  # the path returned


def test_parameters_reach_the_ompl_planner():
    pytest.importorskip("ompl")
    env = paper.env2()
    short = pb.make("rrt_connect", range=0.5).plan(env.grid, env.start, env.goal, rng=1)
    steps = np.hypot(*np.diff(short.path, axis=0).T)
    assert short.success and steps.max() <= 0.5 + 1e-9


_CHILD = """
import pickle, sys
import pathbench as pb
from pathbench.maps import paper
from pathbench.kernels.line_of_sight import point_free, segment_free
name, seed = sys.argv[1], int(sys.argv[2])
env = paper.env2()
point_free(env.grid.occupancy, 0.5, 0.5), segment_free(env.grid.occupancy, 0.5, 0.5, 1.5, 1.5)
res = pb.make(name, time_limit_s=30.0).plan(env.grid, env.start, env.goal, rng=seed)
again = pb.make(name, time_limit_s=30.0).plan(env.grid, env.start, env.goal, rng=seed)
sys.stdout.buffer.write(pickle.dumps((res.path, res.info["ompl_seed"], again.info["ompl_seed"])))
"""


def _fresh(name: str, seed: int):
    pytest.importorskip("ompl")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    done = subprocess.run([sys.executable, "-c", _CHILD, name, str(seed)], capture_output=True,
                          env=env, timeout=300, check=True)
    return pickle.loads(done.stdout)


def test_rrt_connect_repeats_as_the_first_plan_of_a_fresh_process():
    """OMPL seeds once per process: the first plan's seed is used, the second's is not.
    (The kernels are compiled first and the budget is ample, so the clock never stops it.)"""
    a, seed_a, second = _fresh("rrt_connect", 11)
    b, seed_b, _ = _fresh("rrt_connect", 11)
    c, _, _ = _fresh("rrt_connect", 12)
    assert seed_a == seed_b is not None and second is None
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_a_run_through_the_cli_records_convergence(tmp_path):
    pytest.importorskip("ompl")
    out = tmp_path / "run"
    subprocess.run([sys.executable, "-m", "pathbench", "planner=bit_star", "env=env2",
                    "planner.params.time_limit_s=0.1", "planner.params.convergence_samples=5",
                    "runner.trials=2", "runner.n_jobs=1", f"hydra.run.dir={out}"],
                   check=True, capture_output=True, cwd=tmp_path, timeout=600,
                   env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)})
    rows = read_trials(out)
    assert list(rows["status"]) == ["ok", "ok"]
    for conv, info in zip(rows["convergence"], rows["info"], strict=True):
        assert len(conv) == len(json.loads(info)["convergence_time_s"]) == 5


def test_without_ompl_the_planners_are_listed_and_say_how_to_install_it(monkeypatch):
    for name in OMPL:
        cls = pb.planner_class(name)
        monkeypatch.setattr(cls, "unavailable", INSTALL_HINT)
        assert name in pb.list_planners()
        with pytest.raises(PlannerUnavailableError, match=r'pip install "pathbench\[ompl\]"'):
            pb.make(name)
        report = check_planner(name)
        assert not report.passed and "unavailable" in report.skipped["valid paths"]
    swept = expand_arguments(["planner=all", "env=env1"])[1].removeprefix("planner=").split(",")
    assert "astar" in swept and not set(OMPL) & set(swept)  # planner=all leaves them out
