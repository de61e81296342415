"""The pathbench command end to end: configs compose, sweeps write parquet, resume (bad input:
test_bad_settings_cli.py)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import pathbench as pb
from pathbench.cli import expand_arguments, group_options
from pathbench.planners import planner_class
from pathbench.resources import config_dir
from pathbench.results import load_sweep


def pathbench_cli(*args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run ``python -m pathbench ARGS`` (the console script's code) in a fresh process."""
    full_env = {**os.environ, **(env or {})}
    return subprocess.run([sys.executable, "-m", "pathbench", *args], cwd=cwd, env=full_env,
                          capture_output=True, text=True, timeout=600)


# For the tests of what a job writes, not of how jobs and trials are spread: the jobs one
# after the other and their trials in the command's own process, no progress line (the small
# multirun, the single run, the plugin planner and the README keep the defaults).
IN_PROCESS = ("hydra/launcher=basic", "runner.backend=sequential", "runner.progress=false")


def _options(group: str) -> list[str]:
    return sorted(p.stem for p in (config_dir() / group).glob("*.yaml"))


def test_planner_and_env_configs_are_independent():
    """No planner config reaches into the env group or the other way round (no ``${env.``
    interpolation, no defaults list, no global package), so every pair composes when each
    option composes with the other group's default: the two tests below."""
    for group, other in (("planner", "env"), ("env", "planner")):
        for option in _options(group):
            text = (config_dir() / group / f"{option}.yaml").read_text()
            assert "${" + other not in text and "_global_" not in text, (group, option)
            assert "defaults:" not in text, (group, option)


@pytest.mark.parametrize("planner", _options("planner"))
def test_every_planner_config_composes(planner):
    with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
        cfg = compose("config", overrides=[f"planner={planner}"])
    assert cfg.planner.get("label", cfg.planner.name) == planner


@pytest.mark.parametrize("env", _options("env"))
def test_every_env_config_composes_and_passes_its_checks(env):
    with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
        cfg = compose("config", overrides=[f"env={env}"])
    assert cfg.env.name == env
    from pathbench.envs import SOURCES
    from pathbench.settings.env import SOURCE_KEYS, check_env

    assert cfg.env.source in SOURCES and cfg.env.source in SOURCE_KEYS  # every source checked
    check_env(OmegaConf.to_container(cfg.env, resolve=True))


@pytest.mark.parametrize("group", ["runner", "experiment"])
def test_every_runner_and_experiment_config_composes(group):
    overrides = {"runner": ["runner.scheduler=tcp://127.0.0.1:1"], "experiment": []}[group]
    for option in _options(group):
        with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
            cfg = compose("config", overrides=[f"{group}={option}", *overrides],
                          return_hydra_config=True)
        assert cfg.runner.trials >= 1


def test_slurm_launcher_config_composes():
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
        cfg = compose("config", overrides=["hydra/launcher=slurm"], return_hydra_config=True)
    assert cfg.hydra.launcher._target_.endswith("SlurmLauncher")
    assert cfg.hydra.launcher.cpus_per_task == 8


@pytest.mark.parametrize("planner", _options("planner"))
def test_planner_yaml_defaults_match_the_planner(planner):
    """A planner's own yaml lists exactly its defaults; a derived one (``label`` = its file
    name, e.g. exported by pathbench-tune) lists a complete, valid set of its parameters."""
    with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
        cfg = compose("config", overrides=[f"planner={planner}"])
    cls = planner_class(str(cfg.planner.name))
    params = dict(cfg.planner.params)
    if cfg.planner.get("label") is None:
        assert cfg.planner.name == planner
        assert params == {k: p.default for k, p in cls.param_spec.items()}
    else:
        assert cfg.planner.label == planner
        assert set(params) == set(cls.param_spec)
        assert cls(**params).params == params


def test_every_registered_planner_has_a_config():
    assert set(pb.list_planners()) <= set(_options("planner"))


def test_all_expands_to_every_option_and_turns_on_multirun():
    args = expand_arguments(["planner=all", "env=env1,env2"])
    assert args[0] == "-m"
    assert args[1] == "planner=" + ",".join(group_options("planner"))
    assert expand_arguments(["planner=astar"]) == ["planner=astar"]
    assert expand_arguments(["-m", "env=all"]).count("-m") == 1


def test_small_multirun_end_to_end_then_resume(small_sweep):
    """conftest.small_sweep: astar and dijkstra (and pio, which runs nothing on static envs)."""
    sweep, first = small_sweep.sweep, small_sweep.run
    trials = load_sweep(sweep)
    assert len(trials) == 2 * 2 * 2 * 3  # planners x envs x scenarios x trials
    assert set(trials["status"]) == {"ok"}
    assert trials.groupby(["planner", "env"]).size().eq(6).all()
    assert (trials["length"] - trials["optimal_length"]).abs().max() < 1e-6
    assert (sweep / "summary.md").read_text().count("| movingai") == 2
    assert (sweep / "summary.csv").exists()
    assert len(list(sweep.glob("*/resolved_config.yaml"))) == 4
    assert "Summary of" in first.stdout

    kept = [*sweep.glob("*/trials.parquet"), *sweep.glob("*/manifest.json"),
            *sweep.glob("*/resolved_config.yaml"), sweep / "summary.md", sweep / "report/README.md"]
    mtimes = {f: f.stat().st_mtime_ns for f in kept}
    again = pathbench_cli(*small_sweep.args, cwd=small_sweep.cwd)
    assert again.returncode == 0, again.stderr
    assert again.stdout.count("0 trials run, 6 already recorded") == 4
    assert "is up to date" in again.stdout  # the report is not rendered again
    assert (sweep / "summary.md").read_text() in again.stdout  # its table is printed
    assert {f: f.stat().st_mtime_ns for f in kept} == mtimes  # a no-op resume writes nothing
    assert len(load_sweep(sweep)) == len(trials)


def test_single_run_writes_trials_and_summary(tmp_path):
    out = tmp_path / "run"
    res = pathbench_cli("planner=astar", "env=movingai", "runner.trials=2", "env.select.n=3",
                        f"hydra.run.dir={out}", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert len(load_sweep(out)) == 6
    assert "| movingai/random-32-32-20 | astar" in res.stdout


def test_third_party_planner_and_config_dir(tmp_path):
    """A planner from an installed entry point, and a user config dir, with no edit to pathbench."""
    plugin = tmp_path / "plugin"
    (plugin / "straight_line-0.1.dist-info").mkdir(parents=True)
    (plugin / "straight_line-0.1.dist-info" / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: straight-line\nVersion: 0.1\n")
    (plugin / "straight_line-0.1.dist-info" / "entry_points.txt").write_text(
        "[pathbench.planners]\nstraight_line = straight_line:StraightLine\n")
    (plugin / "straight_line.py").write_text(textwrap.dedent('''
        import numpy as np
        import pathbench as pb

        class StraightLine(pb.Planner):
            """Goes straight to the goal; the validator judges it."""
            movement = "any_angle"
            param_spec = {"detour": pb.Param(0.0, "unused offset", low=0.0)}

            def _plan(self, grid, start, goal, rng):
                return pb.PlanResult(True, np.vstack([start, goal]))
    '''))
    user_conf = tmp_path / "user_conf" / "env"
    user_conf.mkdir(parents=True)
    (user_conf / "open_field.yaml").write_text(
        "name: open_field\nkind: static\nsource: generator\ngenerator: uniform_random\n"
        "params: {width: 16, height: 16, density: 0.0}\nn_maps: 2\n")
    out = tmp_path / "run"
    res = pathbench_cli(f"--config-dir={tmp_path / 'user_conf'}", "planner=straight_line",
                        "env=open_field", "runner.trials=1", f"hydra.run.dir={out}",
                        cwd=tmp_path, env={"PYTHONPATH": os.pathsep.join(
                            [str(plugin), os.environ.get("PYTHONPATH", "")])})
    assert res.returncode == 0, res.stderr
    trials = load_sweep(out)
    assert set(trials["planner"]) == {"straight_line"} and set(trials["status"]) == {"ok"}
    assert (trials["length"] <= trials["optimal_length"] + 1e-9).all()


def test_a_labelled_planner_config_is_its_own_row(tmp_path):
    """A derived config (label != name, e.g. tuned parameters) runs the same algorithm under
    its own name, with the same random streams as the defaults."""
    conf = tmp_path / "user_conf" / "planner"
    conf.mkdir(parents=True)
    (conf / "sync_loose.yaml").write_text(
        "name: sync_bidir_astar\nlabel: sync_loose\nparams: {direction_pruning: true, "
        "min_cos: -0.5, fallback: true, retarget: true}\n")
    sweep = tmp_path / "sweep"
    res = pathbench_cli(f"--config-dir={tmp_path / 'user_conf'}",
                        "planner=sync_bidir_astar,sync_loose", "env=env1", "runner.trials=1",
                        f"hydra.sweep.dir={sweep}", *IN_PROCESS, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    trials = load_sweep(sweep).set_index("planner")
    assert set(trials.index) == {"sync_bidir_astar", "sync_loose"}
    assert set(trials["algorithm"]) == {"sync_bidir_astar"}
    assert trials.loc["sync_loose", "seed"] == trials.loc["sync_bidir_astar", "seed"]
    assert trials.loc["sync_loose", "config_id"] != trials.loc["sync_bidir_astar", "config_id"]
    jobs = sorted(p.name for p in sweep.iterdir() if (p / "trials.parquet").exists())
    assert jobs == ["0_sync_bidir_astar_env1", "1_sync_loose_env1"]


def test_smoothing_applies_from_the_command_line(tmp_path):
    out = tmp_path / "run"
    res = pathbench_cli("planner=astar", "env=env1", "runner.trials=1", "smooth=bspline",
                        "runner.backend=sequential", f"hydra.run.dir={out}", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    row = load_sweep(out).iloc[0]
    assert row["status"] == "ok" and '"smoothed": true' in row["info"]
    assert row["length"] < row["optimal_length"]  # the B-spline cuts the grid path's corners
