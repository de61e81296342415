"""The fault campaign of docs/reliability.md, through the real ``pathbench`` command: planners
that crash, exit or hang; two runs racing on one job folder; a corrupt trials file; a broken
plugin. Every fault ends as a stored row (or a warning), and the command exits 0."""

from __future__ import annotations

import os
import subprocess
import sys

import pandas as pd
import pytest
from fault_plugins import install
from test_cli import pathbench_cli

from pathbench.results import LOCK_FILE, TRIALS_FILE, load_sweep

QUICK = ["env=env1", "runner.timeout_s=1", "runner.progress=false"]
FAST = [*QUICK, "runner.trials=2"]
# A multirun whose jobs run one after the other in the command's own process: for the tests
# of what a job does with its folder or its workers, not of how the launcher spreads jobs
# (the faulty planners' multirun keeps the default launcher).
IN_PROCESS = "hydra/launcher=basic"
SEQUENTIAL = "runner.backend=sequential"  # the trials too: for a test of the job's folder


@pytest.fixture(scope="module")
def plugin_env(tmp_path_factory) -> dict[str, str]:
    folder = install(tmp_path_factory.mktemp("plugin"))
    return {"PYTHONPATH": f"{folder}:{':'.join(p for p in sys.path if p)}"}


# planner -> (status, words in the error)
EXPECTED = {
    "pb_segfault": ("crashed", "killed by signal 11 (SIGSEGV) during"),
    "pb_os_exit": ("crashed", "exited with code 7 during"),
    "pb_sys_exit": ("error", "SystemExit: 3 (the planner tried to stop its process)"),
    "pb_interrupt": ("error", "KeyboardInterrupt (the planner tried to stop its process)"),
    "pb_hang_python": ("timeout", "exceeded runner.timeout_s = 1 s"),
    "pb_hang_native": ("timeout", "exceeded runner.timeout_s = 1 s; its worker was ended"),
    "pb_hang_warmup": ("timeout", "warm-up (env, planner, JIT) exceeded "
                                  "runner.warmup_timeout_s = 3 s"),
}


def test_a_multirun_with_faulty_planners_stores_every_row(tmp_path, plugin_env):
    sweep = tmp_path / "sweep"
    # one trial each: every fault's row (the pool going on after a fault in the same job:
    # test_runner.test_a_crashed_worker_is_recorded_and_the_rest_goes_on and the hang tests)
    res = pathbench_cli("-m", f"planner=astar,{','.join(EXPECTED)}", *QUICK, "runner.trials=1",
                        "runner.warmup_timeout_s=3", f"hydra.sweep.dir={sweep}", cwd=tmp_path,
                        env=plugin_env)
    assert res.returncode == 0, res.stderr[-3000:]
    trials = load_sweep(sweep)
    scenarios = trials.loc[trials["planner"] == "astar", "scenario_id"].nunique()
    counts = trials.groupby("planner").size()
    assert set(counts.index) == {"astar", *EXPECTED}
    assert (counts == scenarios).all()
    assert set(trials.loc[trials["planner"] == "astar", "status"]) == {"ok"}
    for planner, (status, words) in EXPECTED.items():
        rows = trials[trials["planner"] == planner]
        assert set(rows["status"]) == {status}, (planner, rows["error"].tolist())
        assert all(words in e for e in rows["error"]), (planner, rows["error"].tolist())
    # the end-of-run summary and the report list every failure, by status
    summary = pd.read_csv(sweep / "summary.csv").set_index("planner")
    failures = pd.read_csv(sweep / "report" / "tables" / "failures.csv").set_index("planner")
    for planner, (status, _) in EXPECTED.items():
        n = int(counts[planner])
        assert summary.loc[planner, "failures"] == f"{status} {n}"
        assert summary.loc[planner, "success_%"] == 0.0
        assert failures.loc[planner, status] == n and failures.loc[planner, "trials"] == n
    readme = (sweep / "report" / "README.md").read_text()
    assert all(planner in readme for planner in EXPECTED)


def test_two_runs_racing_on_one_job_folder_lose_and_duplicate_nothing(tmp_path, plugin_env):
    out = tmp_path / "run"
    args = [sys.executable, "-m", "pathbench", "planner=pb_slow", "env=env1", "runner.trials=6",
            "runner.progress=false", f"hydra.run.dir={out}"]
    env = {**os.environ, **plugin_env}
    runs = [subprocess.Popen(args, cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outputs = [r.communicate(timeout=300) for r in runs]
    assert [r.returncode for r in runs] == [0, 0], [o[1][-2000:] for o in outputs]
    trials = load_sweep(out)
    keys = trials[["scenario_id", "trial", "seed"]]
    assert not keys.duplicated().any()
    assert len(trials) == 6 * trials["scenario_id"].nunique()
    said = "".join(o[0] for o in outputs)
    assert said.count("0 trials run,") == 1  # the second run found every trial recorded
    assert "is held by another run" in said + "".join(o[1] for o in outputs)  # it did wait
    assert (out / LOCK_FILE).exists()


def test_a_corrupt_trials_file_is_moved_aside_and_rerun(tmp_path):
    sweep = tmp_path / "sweep"
    args = ["-m", "planner=astar,dijkstra", *FAST, f"hydra.sweep.dir={sweep}", IN_PROCESS,
            SEQUENTIAL]
    assert pathbench_cli(*args, cwd=tmp_path).returncode == 0
    before = load_sweep(sweep)
    bad, good = sorted(p for p in sweep.iterdir() if (p / TRIALS_FILE).exists())
    (bad / TRIALS_FILE).write_bytes(b"not parquet")
    leftover = good / f".{TRIALS_FILE}.12345.tmp"
    leftover.write_bytes(b"half a write")

    partial = load_sweep(sweep)  # the report still reads every other job (with a warning)
    assert set(partial["job"]) == {good.name}

    res = pathbench_cli(*args, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    aside = list(bad.glob(f"{TRIALS_FILE}.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == b"not parquet"
    assert f"moved it aside to {aside[0].name}" in res.stderr + res.stdout
    assert not leftover.exists()
    assert "2 trials run, 0 already recorded" in res.stdout  # the corrupt job, again
    assert "0 trials run, 2 already recorded" in res.stdout  # the other one, untouched
    after = load_sweep(sweep)
    cols = ["planner", "scenario_id", "trial", "seed", "status", "length"]
    pd.testing.assert_frame_equal(after[cols].sort_values(cols).reset_index(drop=True),
                                  before[cols].sort_values(cols).reset_index(drop=True))


def test_an_empty_trials_file_is_moved_aside_too(tmp_path):
    out = tmp_path / "run"
    args = ["planner=astar", *FAST, SEQUENTIAL, f"hydra.run.dir={out}"]
    out.mkdir()
    (out / TRIALS_FILE).write_bytes(b"")
    res = pathbench_cli(*args, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    assert len(list(out.glob(f"{TRIALS_FILE}.corrupt-*"))) == 1
    assert len(load_sweep(out)) >= 2


def test_a_broken_plugin_is_one_warning_and_everything_else_works(tmp_path):
    folder = install(tmp_path / "plugin", broken=True)
    out = tmp_path / "run"
    res = pathbench_cli("planner=astar", *FAST, f"hydra.run.dir={out}", cwd=tmp_path,
                        env={"PYTHONPATH": f"{folder}:{':'.join(p for p in sys.path if p)}"})
    assert res.returncode == 0, res.stderr[-3000:]
    lines = [ln for ln in res.stderr.splitlines() if "pb_broken" in ln]
    assert len(lines) == 1, res.stderr
    assert "pb_no_such_module:Planner" in lines[0] and "ModuleNotFoundError" in lines[0]
    assert set(load_sweep(out)["status"]) == {"ok"}


def test_a_planner_past_the_memory_limit_is_a_memory_row_and_the_sweep_goes_on(tmp_path,
                                                                               plugin_env):
    import numpy as np

    sweep = tmp_path / "sweep"
    res = pathbench_cli("-m", "planner=pb_memory_hog,astar", "env=env1", "runner.trials=6",
                        "runner.progress=false", "runner.memory_limit_mb=1024",
                        "runner.n_jobs=1", IN_PROCESS,  # one hog at a time (1 job x 1 worker)
                        f"hydra.sweep.dir={sweep}", cwd=tmp_path, env=plugin_env)
    assert res.returncode == 0, res.stderr[-3000:]
    trials = load_sweep(sweep)
    hog = trials[trials["planner"] == "pb_memory_hog"]
    hogging = {s for s in hog["seed"] if int(np.random.default_rng(s).integers(2)) == 0}
    memory, ok = hog[hog["status"] == "memory"], hog[hog["status"] == "ok"]
    assert set(memory["seed"]) == hogging and set(ok["seed"]) == set(hog["seed"]) - hogging
    assert len(memory) and len(ok) and len(memory) + len(ok) == len(hog) == 6
    assert all("above runner.memory_limit_mb = 1024; its worker was ended" in e
               for e in memory["error"])
    assert ((memory["peak_rss_mb"] > 1024) & (memory["peak_rss_mb"] < 4096)).all()
    assert ((ok["peak_rss_mb"] > 0) & (ok["peak_rss_mb"] < 1024)).all()
    first_memory = pd.to_datetime(memory["started_at"]).min()
    assert (pd.to_datetime(ok["started_at"]) > first_memory).any()  # trials after it passed
    assert set(trials.loc[trials["planner"] == "astar", "status"]) == {"ok"}
    summary = pd.read_csv(sweep / "summary.csv").set_index("planner")
    assert summary.loc["pb_memory_hog", "failures"] == f"memory {len(memory)}"
