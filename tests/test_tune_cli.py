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
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from optuna.trial import TrialState

from pathbench.results import load_sweep, read_trials
from pathbench.tune import load_config
from pathbench.tune.cli import sweeps_dir
from pathbench.tune.storage import open_storage


def command(module: str, *args: str, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", module, *args], cwd=cwd, capture_output=True,
                          text=True, timeout=600)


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


def states(db) -> dict[str, int]:
    """Trials by state in an optuna SQLite file, read without touching its schema."""
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
        try:
            return dict(con.execute("SELECT state, COUNT(*) FROM trials GROUP BY state").fetchall())
        finally:
            con.close()
    except sqlite3.OperationalError:  # no file or no table yet
        return {}


def test_a_killed_study_resumes_without_losing_a_finished_trial(tmp_path):
    out = tmp_path / "study"
    args = ["study=tiny", "n_trials=12", "report.figures=false", f"hydra.run.dir={out}",
            "storage_options.heartbeat_interval_s=1", "storage_options.grace_period_s=2"]
    url = f"sqlite:///{out / 'study.db'}"
    proc = subprocess.Popen([sys.executable, "-m", "pathbench.tune", *args], cwd=tmp_path,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while proc.poll() is None and time.monotonic() < deadline:
            now = states(out / "study.db")
            if now.get("COMPLETE", 0) >= 3 and now.get("RUNNING"):  # kill it inside a trial
                break
            time.sleep(0.02)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    study = optuna.load_study(study_name="tiny", storage=open_storage(url))
    before = {t.number: (t.params, t.value)
              for t in study.get_trials(states=(TrialState.COMPLETE,))}
    running = [t.number for t in study.get_trials(states=(TrialState.RUNNING,))]
    assert 3 <= len(before) < 12
    print("running at the kill:", running)

    res = command("pathbench.tune", *args, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    trials = optuna.load_study(study_name="tiny", storage=open_storage(url)).trials
    assert sum(t.state == TrialState.COMPLETE for t in trials) == 12
    for number, (params, value) in before.items():
        assert trials[number].state == TrialState.COMPLETE
        assert (trials[number].params, trials[number].value) == (params, value)
    for number in running:  # the trial the kill interrupted: failed, then run again
        assert trials[number].state == TrialState.FAIL
        retry = [t for t in trials if t.system_attrs.get("failed_trial") == number]
        assert len(retry) == 1 and retry[0].state == TrialState.COMPLETE
        assert retry[0].params == trials[number].params or not trials[number].params
