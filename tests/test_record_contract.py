"""The trial record is the one contract between running and reading: one identity per
configuration, one summary everywhere, a reader that needs no planner, a versioned schema."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from pathbench.analysis.end_of_run import print_summary
from pathbench.analysis.sweep import load
from pathbench.manifest import decode_map, read_manifest
from pathbench.results import SchemaVersionError, load_sweep, read_trials, write_trials
from pathbench.tune.metrics import summary as tune_summary


def pathbench_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pathbench", *args], cwd=cwd,
                          env={**os.environ}, capture_output=True, text=True, timeout=600)


def test_importing_the_report_loads_no_planner_kernel_or_simulator():
    code = ("import sys, pathbench.report, pathbench.report.cli, pathbench.results, "
            "pathbench.analysis; "
            "print('\\n'.join(sorted(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    heavy = [m for m in out if m.startswith(("pathbench.planners", "pathbench.kernels",
                                             "pathbench.dynamic", "numba"))]
    assert heavy == []


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real multirun: aco (stochastic) on env1, with the planner's defaults left implicit;
    its jobs one after the other in the command's process (hydra/launcher=basic)."""
    root = tmp_path_factory.mktemp("sweep")
    run = pathbench_cli("-m", "planner=aco", "env=env1,env2", "runner.trials=4",
                        "planner.params.n_iterations=5", f"hydra.sweep.dir={root}",
                        "hydra/launcher=basic", "runner.progress=false", cwd=root)
    assert run.returncode == 0, run.stderr
    return root


def test_end_of_run_report_and_tuning_give_the_same_summary(sweep: Path):
    end = pd.read_csv(sweep / "summary.csv").set_index("env")
    report = pd.read_csv(sweep / "report" / "tables" / "summary.csv").set_index("env")
    trials = load_sweep(sweep)
    for env in ("env1", "env2"):
        records = trials[trials["env"] == env].to_dict("records")
        tuned = tune_summary(records)
        for column in ("trials", "success_%", "mean", "std", "median", "time_median_ms",
                       "cpu_median_ms"):
            a, b = end.loc[env, column], report.loc[env, column]
            assert a == pytest.approx(b, rel=1e-9, nan_ok=True), column
            assert tuned[column] == pytest.approx(a, rel=1e-9, nan_ok=True), column


def test_explicit_defaults_are_the_same_configuration_and_resume_runs_nothing(tmp_path: Path):
    common = ["planner=sync_bidir_astar", "env=env1", "runner.trials=2",
              "runner.backend=sequential"]  # the identity, not the workers, is tested here
    explicit = pathbench_cli(*common, "planner.params.min_cos=0.0", f"hydra.run.dir={tmp_path}/b",
                             cwd=tmp_path)
    default = pathbench_cli(*common, f"hydra.run.dir={tmp_path}/c", cwd=tmp_path)
    assert explicit.returncode == 0 and default.returncode == 0, explicit.stderr
    b, c = read_trials(tmp_path / "b"), read_trials(tmp_path / "c")
    assert set(b["config_id"]) == set(c["config_id"]) and b["config_id"].nunique() == 1
    assert json.loads(b["planner_params"].iloc[0]) == json.loads(c["planner_params"].iloc[0])
    assert "min_cos" in json.loads(c["planner_params"].iloc[0])  # the resolved parameters
    # the other spelling, into the same folder: nothing left to run
    again = pathbench_cli(*common, "planner.params.min_cos=0.0", f"hydra.run.dir={tmp_path}/c",
                          cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert "0 trials run, 2 already recorded" in again.stdout
    assert len(read_trials(tmp_path / "c")) == 2
    assert len(read_manifest(tmp_path / "c")["runs"]) == 1  # a run that ran nothing adds none
    # ... and prints the summary it wrote, reading no trials; a new trial makes it anew
    assert "(no trial recorded since it was written)" in again.stdout
    assert (tmp_path / "c" / "summary.md").read_text().strip() in again.stdout
    more = pathbench_cli("planner=sync_bidir_astar", "env=env1", "runner.trials=3",
                         f"hydra.run.dir={tmp_path}/c", cwd=tmp_path)
    assert more.returncode == 0, more.stderr
    assert "(3 trials)" in more.stdout and "since it was written" not in more.stdout


def test_the_manifest_holds_provenance_maps_and_queries(sweep: Path):
    job = next(p for p in sweep.iterdir() if p.name.endswith("_aco_env1"))
    manifest = read_manifest(job)
    (run,) = manifest["runs"]
    assert run["pathbench_version"] and run["host"] and run["cpu"] and run["timing"] == "shared"
    assert "numpy" in run["versions"]
    trials = read_trials(job)
    assert set(trials["run"]) == {0}
    assert not {"host", "cpu", "git_rev", "versions"} & set(trials.columns)  # not per row
    (query,) = manifest["queries"]
    occupancy = decode_map(manifest["maps"][query["map_id"]])
    assert occupancy.shape == (32, 32) and occupancy.any()
    s = load(sweep)
    assert s.maps[("env1", 0)].occupancy.tolist() == occupancy.tolist()
    assert trials["cpu_time_s"].notna().all() and (trials["cpu_time_s"] > 0).all()


def test_a_newer_schema_is_refused_with_a_clear_message(tmp_path: Path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    write_trials(pd.DataFrame({"planner": ["astar"]}), tmp_path)
    table = pq.read_table(tmp_path / "trials.parquet")
    meta = {**table.schema.metadata, b"pathbench_schema": b"3.0"}
    pq.write_table(table.replace_schema_metadata(meta), tmp_path / "trials.parquet")
    with pytest.raises(SchemaVersionError, match=r"schema 3\.0.*upgrade pathbench"):
        read_trials(tmp_path)
    pa.table({"planner": ["astar"]})  # a file with no version at all: an older pathbench
    pq.write_table(pa.table({"planner": ["astar"]}), tmp_path / "trials.parquet")
    with pytest.raises(SchemaVersionError, match="re-run the sweep"):
        read_trials(tmp_path)


def test_a_folder_with_two_sweeps_is_refused_unless_merged(tmp_path: Path):
    for sweep in ("a", "b"):
        write_trials(pd.DataFrame({"planner": ["astar"], "x": [1.0]}), tmp_path / sweep / "0_job")
    with pytest.raises(ValueError, match=r"holds 2 sweeps \(a, b\)"):
        load_sweep(tmp_path)
    assert len(load_sweep(tmp_path, merge=True)) == 2
    assert len(load_sweep(tmp_path / "a")) == 1


def test_an_empty_summary_folder_says_so(tmp_path: Path, capsys: pytest.CaptureFixture):
    assert print_summary(tmp_path) is None
    assert "no trials were recorded" in capsys.readouterr().out


def test_a_movingai_env_key_names_its_map():
    from pathbench.planners import planner_class
    from pathbench.runner import expand_trials

    data = Path(__file__).resolve().parent / "data" / "movingai"
    keys = set()
    for name in ("random-32-32-20", "room-32-32-4"):
        cfg = {"name": "movingai", "kind": "static", "source": "movingai",
               "map": str(data / f"{name}.map"), "scen": str(data / f"{name}-random-1.scen"),
               "select": {"mode": "first", "n": 2}}
        specs = expand_trials(planner_class("astar"), {}, cfg, trials=1, compute_anyangle=False)
        keys |= {s.env for s in specs}
    assert keys == {"movingai/random-32-32-20", "movingai/room-32-32-4"}


def test_isolated_timing_runs_timed_jobs_one_at_a_time(tmp_path: Path):
    run = pathbench_cli("-m", "planner=astar,theta_star,jps", "env=env1", "runner.trials=30",
                        "runner.timing=isolated", "hydra.launcher.n_jobs=3",
                        "runner.progress=false", f"hydra.sweep.dir={tmp_path}", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    windows = []
    for job in sorted(p for p in tmp_path.iterdir() if (p / "trials.parquet").exists()):
        (info,) = read_manifest(job)["runs"]
        assert (info["timing"], info["workers"]) == ("isolated", 1)
        started = pd.to_datetime(read_trials(job)["started_at"])
        windows.append((started.min(), started.max()))
    windows.sort()
    assert len(windows) == 3
    assert all(a[1] < b[0] for a, b in zip(windows, windows[1:], strict=False))  # one at a time
    readme = (tmp_path / "report" / "README.md").read_text()
    assert "Timing mode `isolated`" in readme
