"""The paper's whole method and the baselines on the dynamic envs, through the trial runner.

The experiment paper_dynamic in miniature: 10 seeded trials of each planner on dyn_env1 and
dyn_env2, with the configured defaults; every assertion reads the trial records.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from omegaconf import OmegaConf

import pathbench as pb
from pathbench.dynamic import build_world
from pathbench.envs import build_environment
from pathbench.geometry import path_length
from pathbench.results import SCHEMA, records_to_frame
from pathbench.runner import expand_trials, run_trials

CONF = Path(__file__).resolve().parent.parent / "conf"
ENVS = ("dyn_env1", "dyn_env2")
PLANNERS = ("hybrid", "pio", "pio_improved", "astar_replan", "astar")


def env_cfg(name: str) -> dict:
    return yaml.safe_load((CONF / "env" / f"{name}.yaml").read_text())


def planner_params(name: str) -> dict:
    """The planner's yaml params, resolved as the CLI resolves them (without a sweep-wide
    ``global_planner``, a pipeline's global stage is its own default)."""
    path = CONF / "planner" / f"{name}.yaml"
    if not path.exists():
        return {}
    return OmegaConf.to_container(OmegaConf.load(path), resolve=True)["params"] or {}


def _specs(planner: str, env: str, trials: int = 10):
    return expand_trials(pb.planner_class(planner), planner_params(planner), env_cfg(env),
                         trials=trials, compute_anyangle=False)


@pytest.fixture(scope="module")
def trials():
    specs = [s for p in PLANNERS for e in ENVS for s in _specs(p, e)]
    return records_to_frame(run_trials(specs, backend="sequential"))


def _of(trials, planner, env):
    return trials[(trials["planner"] == planner) & (trials["env"] == env)]


@pytest.mark.parametrize("env", ENVS)
def test_hybrid_travels_without_a_collision_in_every_trial(trials, env):
    rows = _of(trials, "hybrid", env)
    assert len(rows) == 10
    assert set(rows["status"]) == {"ok"}, rows[["trial", "status", "error"]]
    assert (rows["collisions"] == 0).all() and (rows["min_clearance_dynamic"] > 0).all()


@pytest.mark.parametrize("env", ENVS)
def test_both_pios_record_the_papers_local_f_for_every_trial(trials, env):
    """The paper's f (Tables 3-4): the local planner's own objective between P and M (eq 9),
    recorded for every trial whose first local tries found free paths (docs: LocalStats).
    Which PIO has the lower f is the
    paper's claim, judged with its statistics in reports/paper (Tables 3-4 verdicts), not
    here: a 10-trial comparison of means is a sample outcome (it flipped on dyn_env1 when
    the seed derivation changed: 33.9 against 30.7)."""
    for planner in ("pio", "pio_improved"):
        rows = _of(trials, planner, env)
        f = rows["local_f"]
        assert (f.isna() | (f > 0)).all()  # NaN: no first try found a free path
        all_used = (rows["local_solves"] > 0) & (rows["local_first_try_collisions"] == 0)
        assert all_used.any()
        assert np.isfinite(f[all_used]).all()  # a used path is a free one


def test_every_reported_length_is_the_travelled_validated_path(trials):
    queries = {env: build_environment(env_cfg(env)).queries[0] for env in ENVS}
    for _, row in trials.iterrows():
        path = np.column_stack([row["path_x"], row["path_y"]])
        q = queries[row["env"]]
        assert row["travelled_length"] == pytest.approx(path_length(path), rel=1e-12)
        steps = np.hypot(*np.diff(path, axis=0).T)
        assert np.all(steps <= np.diff(row["path_t"]) * 1.0 * (1 + 1e-6) + 1e-12)  # robot speed 1
        assert row["travel_time"] == pytest.approx(row["path_t"][-1])
        if row["status"] == "no_path":  # never reached the goal: no length is reported
            assert row["length"] == np.inf
            continue
        assert row["status"] in ("ok", "collided"), (row["planner"], row["env"], row["error"])
        assert pb.validate_path(q.grid, path, q.start, q.goal)
        assert row["length"] == row["travelled_length"]


def test_a_static_planner_does_not_replan_and_its_collisions_show(trials):
    rows = _of(trials, "astar", "dyn_env1")
    assert (rows["replans"] == 0).all()
    assert (rows["status"] == "collided").all() and (rows["collisions"] >= 1).all()
    assert not rows["success"].any()
    assert (rows["length"] == rows["optimal_length"]).all()


def test_records_carry_the_dynamic_columns(trials):
    assert list(trials.columns[: len(SCHEMA)]) == list(SCHEMA)
    rows = _of(trials, "pio_improved", "dyn_env2")
    assert (rows["replans"] >= 1).all() and rows["travel_f"].notna().all()
    assert np.allclose(rows["travel_f"], 0.5 * rows["travel_f1"] + 0.5 * rows["travel_f2"])
    assert np.allclose(rows["local_f"], 0.5 * rows["local_f1"] + 0.5 * rows["local_f2"])
    info = json.loads(rows.iloc[0]["info"])
    assert info["local_f"] and info["global_planner"] == "aco_improved"
    assert info["local_calls"] >= rows.iloc[0]["local_solves"]


def test_a_pipeline_that_did_not_replan_never_came_within_the_trigger(trials):
    """The trigger is exact: a travel without a re-plan kept at least ``trigger`` (0.5) from
    every disc, so a trial that does not re-plan is one whose disc never met its path."""
    pipelines = trials[trials["planner"].isin(["hybrid", "pio", "pio_improved", "astar_replan"])]
    quiet = pipelines[pipelines["replans"] == 0]
    assert (quiet["min_clearance_dynamic"] >= 0.5).all()


def test_local_solves_are_counted_per_replan(trials):
    """Every re-plan of a PIO pipeline starts with one local solve (a first try); a first
    try that collided is one of them; planners without a local stage record none."""
    pipelines = trials[trials["planner"].isin(["hybrid", "pio", "pio_improved"])]
    assert (pipelines["local_solves"] == pipelines["replans"]).all()
    assert (pipelines["local_first_try_collisions"] <= pipelines["local_solves"]).all()
    assert (_of(trials, "astar_replan", "dyn_env2")["local_solves"] == 0).all()
    assert _of(trials, "astar", "dyn_env2")["local_solves"].isna().all()


def test_every_planner_meets_the_same_world_in_a_trial(trials):
    for env in ENVS:
        seeds = trials[trials["env"] == env].groupby("trial")["env_seed"].nunique()
        assert (seeds == 1).all()


def test_same_seed_same_run():
    spec = _specs("hybrid", "dyn_env2", trials=2)[1]
    a, b = run_trials([spec], backend="sequential")[0], run_trials([spec], backend="sequential")[0]
    for key in ("path_x", "path_y", "path_t", "travel_f", "local_f", "replans", "length"):
        assert a[key] == b[key]


def test_pio_variants_start_from_the_same_static_path():
    """The global stage draws from the env's stream, so only the local stage differs."""
    q = build_environment(env_cfg("dyn_env1")).queries[0]
    world = build_world("dyn_env1", q.dynamic, q.grid, q.start, q.goal, 5)
    paths = [pb.make("aco_improved").plan(q.grid, q.start, q.goal, rng=world.global_rng()).path
             for _ in range(2)]
    assert np.array_equal(*paths)


@pytest.mark.parametrize("name", ["hybrid", "pio_improved", "astar_replan"])
def test_on_a_static_grid_a_navigator_returns_its_followed_global_path(name):
    from pathbench.maps import paper

    env = paper.env2()
    res = pb.make(name).plan(env.grid, env.start, env.goal, rng=0)
    assert res.success and pb.validate_path(env.grid, res.path, env.start, env.goal)
    if name == "astar_replan":  # plain A*, not smoothed
        exact = pb.make("astar").plan(env.grid, env.start, env.goal).length
        assert res.length == pytest.approx(exact)
    else:  # aco_improved's path, B-spline smoothed
        assert res.info["global_smoothed"] and res.length < res.info["global_length"]


def _diagonal_env(tmp_path: Path) -> dict:
    """dyn_env1's disc (its ``dynamic:`` block verbatim) on an open 30 x 34 MovingAI map whose
    only octile-shortest path runs down the diagonal y = x + 6 through P (9.5, 15.5) and
    M (17.5, 23.5): the static path runs along the disc's track, whatever env1 looks like."""
    (tmp_path / "open.map").write_text("type octile\nheight 34\nwidth 30\nmap\n"
                                       + "\n".join(["." * 30] * 34) + "\n")
    (tmp_path / "open.scen").write_text(f"version 1\n0\topen.map\t30\t34\t2\t8\t26\t32\t"
                                        f"{24 * np.sqrt(2):.8f}\n")
    cfg = env_cfg("dyn_env1")
    return {**cfg, "name": "dyn_env1_diagonal", "source": "movingai",
            "map": str(tmp_path / "open.map"), "scen": str(tmp_path / "open.scen")}


def test_every_trial_replans_when_the_static_path_runs_through_p_m(tmp_path):
    """Given a static path along P-M, the disc meets it whatever its phase: every one of the
    10 trials re-plans with the local planner, and travels without a collision."""
    env = _diagonal_env(tmp_path)
    q = build_environment(env).queries[0]
    static = pb.make("astar").plan(q.grid, q.start, q.goal).path
    on_track = [i for i, p in enumerate(static) if 9.5 <= p[0] <= 17.5]
    assert np.allclose(static[on_track, 1] - static[on_track, 0], 6.0)  # the premise
    specs = expand_trials(pb.planner_class("hybrid"),
                          planner_params("hybrid") | {"global_planner": "astar"}, env,
                          trials=10, compute_anyangle=False)
    rows = records_to_frame(run_trials(specs, backend="sequential"))
    assert len(rows) == 10 and rows["env_seed"].nunique() == 10
    assert (rows["replans"] >= 1).all() and (rows["local_solves"] >= 1).all(), rows["replans"]
    assert set(rows["status"]) == {"ok"}, rows[["trial", "status", "error"]]


def test_a_sweep_sets_the_global_stage_of_every_pipeline_through_the_cli(tmp_path):
    """``global_planner=...`` in the experiment's sweep reaches every pipeline's global stage,
    while a swept planner without one (astar) runs as it is: no "not in struct" error."""
    out = tmp_path / "sweep"
    done = subprocess.run(
        [sys.executable, "-m", "pathbench", "-m", "experiment=paper_dynamic",
         "planner=hybrid,astar", "env=dyn_env1", "global_planner=astar,aco_improved",
         "runner.trials=1", f"hydra.sweep.dir={out}", "hydra/launcher=basic",
         "runner.backend=sequential", "runner.progress=false"],
        cwd=tmp_path, env=dict(os.environ), capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    rows = pd.concat([pd.read_parquet(p) for p in out.glob("*/trials.parquet")])
    hybrid = rows[rows["planner"] == "hybrid"]
    stages = sorted(json.loads(p)["global_planner"] for p in hybrid["planner_params"])
    assert stages == ["aco_improved", "astar"]
    assert sorted(json.loads(i)["global_planner"] for i in hybrid["info"]) == stages
    assert set(rows["planner"]) == {"hybrid", "astar"}
