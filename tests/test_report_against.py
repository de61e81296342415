"""``pathbench-report NEW --against OLD`` flags a deliberately costlier configuration.

The two sweeps run aco with the same seeds, OLD with 10 iterations, NEW with 20: every
trial's expansions grow, whatever the machine's load, so the flag does not hang on timing.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from cli_run import run_module as _run

ACO = ["planner=aco", "env=movingai", "runner.trials=1", "planner.params.n_ants=5",
       "runner.progress=false", "runner.backend=sequential"]  # the report is tested, not the run


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("against")
    _run("pathbench", *ACO, "planner.params.n_iterations=10", "hydra.run.dir=old", cwd=root)
    _run("pathbench", *ACO, "planner.params.n_iterations=20", "hydra.run.dir=new", cwd=root)
    return root


def test_against_flags_the_costlier_config_and_says_what_differs(sweeps):
    res = _run("pathbench.report.cli", "new", "--against", "old", cwd=sweeps)
    assert "aco on movingai/random-32-32-20: planner parameters differ" in res.stdout
    assert '"n_iterations": 10' in res.stdout and '"n_iterations": 20' in res.stdout
    assert "worse: expansions of aco on movingai/random-32-32-20" in res.stdout
    table = pd.read_csv(sweeps / "new" / "report" / "against" / "regression.csv")
    row = table.set_index("metric").loc["expansions"]
    assert row["design"] == "paired (same seeds)" and row["n_old"] == row["n_new"] == 10
    assert row["change_%"] > 5 and row["p_holm"] < 0.05 and row["flag"] == "worse"
    readme = (sweeps / "new" / "report" / "against" / "README.md").read_text()
    assert "## What differs besides the trials" in readme and "| worse" in readme


def test_a_sweep_against_itself_flags_nothing(sweeps):
    res = _run("pathbench.report.cli", "old", "--against", "old", "--out", "self", cwd=sweeps)
    assert res.stdout.splitlines()[-1].startswith("0 of ")
    table = pd.read_csv(sweeps / "self" / "regression.csv")
    assert set(table["test"]) == {"identical"} and table["flag"].isna().all()
    assert "- nothing: same versions, machines and configs" in (
        sweeps / "self" / "README.md").read_text()


def test_against_a_folder_without_trials_is_one_line(sweeps, tmp_path):
    res = subprocess.run([sys.executable, "-m", "pathbench.report.cli", str(sweeps / "new"),
                          "--against", str(tmp_path)], capture_output=True, text=True)
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    assert res.stderr.startswith("pathbench-report: error: ")
