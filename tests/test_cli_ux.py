"""The pathbench command for its users: --dry-run counts, the sweep's progress line, the
first-run compile notice, ``list`` / ``describe``, and ``planner=all`` with --config-dir
(what ``--help`` says: test_bad_settings_cli.test_help_of_every_command)."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pathbench.cli import expand_arguments
from pathbench.dry_run import count_jobs
from pathbench.planners import list_planners, planner_class
from pathbench.progress import PlainProgress, plain_line
from pathbench.resources import config_dir
from pathbench.results import load_sweep


def pathbench(*args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pathbench", *args], cwd=cwd,
                          env={**os.environ, **(env or {})}, capture_output=True, text=True,
                          timeout=900)


def test_dry_run_counts_are_the_real_runs_rows(small_sweep):
    """Every job's count equals the rows its trials.parquet holds after the run; a planner
    that does not apply counts 0; run again, everything is "already recorded"
    (conftest.small_sweep: the dry run, then the run)."""
    dry, run, sweep = small_sweep.dry, small_sweep.run, small_sweep.sweep
    assert not small_sweep.dry_wrote  # a dry run writes nothing
    assert dry.stdout.splitlines()[-1] == (
        "dry run: 6 jobs, 24 trials (24 to run, 0 already recorded); nothing was run")
    assert "0 trials (pio does not apply to static env movingai)" in dry.stdout
    counts = count_jobs(expand_arguments(list(small_sweep.args)))  # the dry run's, per job

    rows = load_sweep(sweep).groupby("job").size().to_dict()
    assert {j.subdir: j.trials for j in counts if j.trials} == rows
    assert "sweep: 24/24 trials (100%)" in run.stderr  # the sweep's one line, off a terminal
    assert "@" not in run.stderr  # no job's own progress line

    again = pathbench("--dry-run", *small_sweep.args, cwd=small_sweep.cwd)
    assert again.stdout.splitlines()[-1] == (
        "dry run: 6 jobs, 24 trials (0 to run, 24 already recorded); nothing was run")


def test_dry_run_of_a_single_run_and_of_a_bad_setting(tmp_path):
    res = pathbench("--dry-run", "planner=astar", "env=env1", "runner.trials=4", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[-1] == (
        "dry run: 1 job, 4 trials (4 to run, 0 already recorded); nothing was run")
    assert not (tmp_path / "outputs").exists()
    bad = pathbench("--dry-run", "runner.trials=0", cwd=tmp_path)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1
    assert "runner.trials = 0" in bad.stderr


def test_plain_progress_lines_say_done_total_rate_and_eta():
    out = io.StringIO()
    with PlainProgress(10, "astar@env1", out, every_s=0.05) as bar:
        time.sleep(0.3)  # nothing finishes: lines come all the same
        bar.update(4)
    lines = out.getvalue().splitlines()
    assert len(lines) >= 3 and lines[0].startswith("astar@env1: 0/10 trials (0%)")
    assert re.fullmatch(r"astar@env1: 4/10 trials \(40%\), [0-9.e+-]+ trials/s, ETA \S+",
                        lines[-1])
    assert plain_line("sweep", 5, 20, 0.5) == "sweep: 5/20 trials (25%), 0.5 trials/s, ETA 30s"
    assert plain_line("sweep", 20, 20, 0.5) == "sweep: 20/20 trials (100%), 0.5 trials/s"
    assert "counting" in plain_line("sweep", 3, None, 1.0)


def test_compile_notice_counts_the_kernels_not_in_an_empty_cache(tmp_path):
    code = ("from pathbench.jit_cache import compile_notice, kernels; "
            "print(len(kernels())); print(compile_notice())")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "empty")},
                         check=True)
    n, notice = res.stdout.splitlines()
    assert int(n) > 20
    assert notice.startswith("compiling kernels (first run only, up to about ")
    assert f": {n} numba kernels are not in the cache yet" in notice


def test_no_compile_notice_once_most_kernels_are_cached(monkeypatch):
    """Kernels of optional steps may never be compiled; they alone do not bring it back."""
    import pathbench.jit_cache as jc

    few = {id(k) for k in jc.kernels()[: len(jc.kernels()) // 3]}
    monkeypatch.setattr(jc, "is_cached", lambda k: id(k) not in few)
    assert jc.compile_notice() is None
    monkeypatch.setattr(jc, "is_cached", lambda k: id(k) in few)
    assert jc.compile_notice().startswith("compiling kernels")


def test_list_planners_shows_every_registered_planner(tmp_path):
    res = pathbench("list", "planners", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    rows = {line.split()[0] for line in res.stdout.splitlines() if line.startswith("  ")
            and not line.startswith("   ")}
    assert set(list_planners()) <= rows


@pytest.mark.parametrize("group", ["envs", "experiments"])
def test_list_envs_and_experiments_shows_every_config(tmp_path, group):
    res = pathbench("list", group, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    folder = {"envs": "env", "experiments": "experiment"}[group]
    for path in (config_dir() / folder).glob("*.yaml"):
        assert re.search(rf"^  {path.stem} +\S", res.stdout, re.M), path.stem


def test_describe_aco_shows_each_parameter_with_default_range_and_doc(tmp_path):
    res = pathbench("describe", "aco", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    text = " ".join(res.stdout.split())
    for name, p in planner_class("aco").param_spec.items():
        assert f"{name} default {p.default!r}; {p.allowed()}" in text
        assert " ".join(p.doc.split()) in text
    assert "n_ants default 20; an integer in [1, 10000]" in text


def test_describe_an_unknown_planner_is_one_line(tmp_path):
    res = pathbench("describe", "acoo", cwd=tmp_path)
    assert res.returncode == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1
    assert res.stderr.startswith("pathbench: error: no planner named 'acoo'; did you mean 'aco'")


def test_a_tuned_config_joins_planner_all_only_with_its_config_dir(tmp_path):
    planners = tmp_path / "conf" / "planner"
    planners.mkdir(parents=True)
    (planners / "astar_mine.yaml").write_text("name: astar\nlabel: astar_mine\nparams: {}\n")
    without = expand_arguments(["planner=all"])[1].split("=")[1].split(",")
    with_dir = expand_arguments(["--config-dir", str(tmp_path / "conf"), "planner=all"])
    assert "astar_mine" not in without
    assert "astar_mine" in with_dir[-1].split("=")[1].split(",")
    res = pathbench("list", "planners", "--config-dir", str(tmp_path / "conf"), cwd=tmp_path)
    assert re.search(r"^  astar_mine +astar with its own parameters", res.stdout, re.M)


def test_warming_kernels_names_the_share_that_failed():
    from pathbench.jit_cache import warm

    with pytest.raises(RuntimeError, match=r"warming the kernels of \['no_such_planner'\] "
                                           r"failed: .*no_such_planner"):
        warm(["no_such_planner", "astar"], jobs=2)  # astar: the other share, which works
