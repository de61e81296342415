"""pathbench-tune as a command: a comparison multirun whose exported configs ``pathbench`` runs,
and a study killed mid-run that resumes without losing a finished trial."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import optuna
import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from optuna.trial import TrialState

from pathbench.results import load_sweep, read_trials
from pathbench.tune import load_config
from pathbench.tune.cli import sweeps_dir
from pathbench.tune.storage import open_storage


def command(module: str, *args: str, cwd, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", module, *args], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)


def test_comparison_multirun_exports_configs_that_pathbench_runs(tmp_path):
    sweep, conf = tmp_path / "tuning", tmp_path / "conf"
    res = command("pathbench.tune", "-m", "study=tiny", "name=tiny_a,tiny_b", "n_trials=4",
                  "enqueue_defaults=false", "report.figures=false", f"hydra.sweep.dir={sweep}",
                  "export.name=${name}_tuned", "--export", f"export.dir={conf / 'planner'}",
                  cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    table = (sweep / "comparison_tiny_a__tiny_b.md").read_text()
    assert "| tiny_a" in table and "| tiny_b" in table
    assert "Every study had the same budget" in table
    exported = OmegaConf.load(conf / "planner" / "tiny_a_tuned.yaml")
    assert exported == OmegaConf.load(sweep / "tiny_a" / "tiny_a_tuned.yaml")
    result = json.loads((sweep / "tiny_a" / "result.json").read_text())
    assert dict(exported.params) == result["params"] != result["evaluation"]["params"]["defaults"]

    # the held-out env as a pathbench env config; the tuned planner on the held-out seeds
    with initialize_config_dir(config_dir=str(sweeps_dir()), version_base="1.3"):
        raw = compose("tune", overrides=["study=tiny", f"out_dir={tmp_path}"])
    heldout = load_config(OmegaConf.to_container(raw, resolve=True)).heldout
    (conf / "env").mkdir()
    OmegaConf.save(OmegaConf.create(heldout.envs[0]), conf / "env" / "tiny_heldout.yaml")
    run = tmp_path / "run"
    res = command("pathbench", f"--config-dir={conf}", "planner=tiny_a_tuned", "env=tiny_heldout",
                  f"seed={heldout.base_seed}", f"runner.trials={heldout.trials}",
                  "runner.progress=false", "runner.backend=sequential", f"hydra.run.dir={run}",
                  cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    ran = load_sweep(run).set_index(["scenario_id", "trial"]).sort_index()
    study = read_trials(sweep / "tiny_a" / "evaluation" / "heldout_tuned")
    study = study.set_index(["scenario_id", "trial"]).sort_index()
    assert len(ran) == len(study) == 6
    assert all(json.loads(p) == result["params"] for p in ran["planner_params"])
    assert (ran["seed"] == study["seed"]).all()
    pd.testing.assert_series_equal(ran["length"], study["length"])


def query(db, sql: str, *args) -> list[tuple]:
    """Rows of an optuna SQLite file, read without touching its schema ([] before it exists)."""
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
        try:
            return con.execute(sql, args).fetchall()
        finally:
            con.close()
    except sqlite3.OperationalError:  # no file or no table yet
        return []


def heartbeats(db, number: int) -> int:
    """Heartbeat rows of trial ``number`` (optuna keeps one per trial, from its first beat)."""
    rows = query(db, "SELECT COUNT(*) FROM trial_heartbeats h JOIN trials t "
                     "ON h.trial_id = t.trial_id WHERE t.number = ?", number)
    return rows[0][0] if rows else 0


KILLED_TRIAL = 3  # trials 0-2 finish before the kill

# pathbench-tune, stopped at a chosen moment of one trial: it writes MARKER and sleeps
# there, so the test's SIGKILL lands exactly at that moment, whatever the machine's load.
#   before_first_heartbeat: the trial is running (optuna's ask returned), its heartbeat
#                           thread has not started, no parameter is sampled yet
#   after_a_seed:           inside the objective, the first seed reported, heartbeats beating
STOPPED_TUNE = """
import sys, time
from pathlib import Path
import optuna
from pathbench.tune.cli import main

marker, number, moment = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
ask, report = optuna.Study.ask, optuna.Trial.report

def stop(trial):
    if trial.number == number:
        marker.touch()
        time.sleep(3600)

def stopping_ask(self, *args, **kwargs):
    trial = ask(self, *args, **kwargs)
    stop(trial)
    return trial

def stopping_report(self, value, step):
    report(self, value, step)
    stop(self)

if moment == "before_first_heartbeat":
    optuna.Study.ask = stopping_ask
else:
    optuna.Trial.report = stopping_report
sys.argv = [sys.argv[0], *sys.argv[4:]]
main()
"""


@pytest.mark.parametrize("moment", ["before_first_heartbeat", "after_a_seed"])
def test_a_killed_study_resumes_without_losing_a_finished_trial(tmp_path, moment):
    out = tmp_path / "study"
    db = out / "study.db"
    args = ["study=tiny", "n_trials=6", "report.figures=false", f"hydra.run.dir={out}",
            "storage_options.heartbeat_interval_s=1", "storage_options.grace_period_s=2"]
    marker, log = tmp_path / "stopped", tmp_path / "killed.log"
    with open(log, "w") as err:
        proc = subprocess.Popen([sys.executable, "-c", STOPPED_TUNE, str(marker),
                                 str(KILLED_TRIAL), moment, *args],
                                cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=err)
    try:
        deadline = time.monotonic() + 120
        while not (marker.exists() and (moment == "before_first_heartbeat"
                                        or heartbeats(db, KILLED_TRIAL))):
            assert proc.poll() is None, log.read_text()
            assert time.monotonic() < deadline, log.read_text()
            time.sleep(0.05)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    url = f"sqlite:///{db}"
    study = optuna.load_study(study_name="tiny", storage=open_storage(url))
    before = {t.number: (t.params, t.value)
              for t in study.get_trials(states=(TrialState.COMPLETE,))}
    assert sorted(before) == list(range(KILLED_TRIAL))
    assert [t.number for t in study.get_trials(states=(TrialState.RUNNING,))] == [KILLED_TRIAL]
    assert heartbeats(db, KILLED_TRIAL) == (moment == "after_a_seed")

    res = command("pathbench.tune", *args, cwd=tmp_path, timeout=120)  # a hang fails fast
    assert res.returncode == 0, res.stderr
    trials = optuna.load_study(study_name="tiny", storage=open_storage(url)).trials
    assert sum(t.state == TrialState.COMPLETE for t in trials) == 6
    for number, (params, value) in before.items():
        assert trials[number].state == TrialState.COMPLETE
        assert (trials[number].params, trials[number].value) == (params, value)
    # the interrupted trial: failed, then run again with the parameters it had (if any)
    killed = trials[KILLED_TRIAL]
    assert killed.state == TrialState.FAIL
    assert bool(killed.params) == (moment == "after_a_seed")
    retry = [t for t in trials if t.system_attrs.get("failed_trial") == KILLED_TRIAL]
    assert len(retry) == 1 and retry[0].state == TrialState.COMPLETE
    if killed.params:
        assert retry[0].params == killed.params
