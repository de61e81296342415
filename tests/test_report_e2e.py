"""End to end: a real small sweep on disk (runner -> trials.parquet + resolved_config.yaml),
reported by the ``pathbench-report`` entry point and by the end-of-multirun callback."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from pathbench.analysis.sweep import obstacle_tracks
from pathbench.hydra_callbacks import SweepSummary
from pathbench.job_manifest import write_job_manifest
from pathbench.planners import planner_class
from pathbench.report import cli, load, write_report
from pathbench.results import records_to_frame, write_trials
from pathbench.runner import JobTrials, run_trials


def _tiny(width: int) -> dict:
    return {"name": "tiny", "kind": "static", "source": "generator", "generator": "uniform_random",
            "params": {"width": width, "height": 16, "density": 0.2}, "n_maps": 2, "first_seed": 0,
            "select": {"mode": "all"}}


def _job(root: Path, name: str, planner: str, env_cfg: dict, trials: int = 2) -> None:
    job = JobTrials(planner_class(planner), {}, env_cfg, trials=trials, base_seed=0,
                    timeout_s=None, compute_anyangle=True)
    frame = records_to_frame(run_trials(list(job), backend="sequential"))
    write_trials(frame, root / name)
    cfg = {"seed": 0, "planner": {"name": planner, "params": {}}, "env": env_cfg}
    write_job_manifest(root / name, env_cfg, cfg, job)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("sweep")
    _job(root, "0_astar_tiny", "astar", _tiny(16))
    _job(root, "1_theta_star_tiny", "theta_star", _tiny(16))
    _job(root, "2_astar_tiny", "astar", _tiny(24))  # the same env name at another size
    _job(root, "3_theta_star_tiny", "theta_star", _tiny(24))
    return root


def test_pathbench_report_writes_the_report(sweep: Path, capsys: pytest.CaptureFixture):
    assert cli.main([str(sweep)]) == 0
    assert "report of 16 trials" in capsys.readouterr().out
    out = sweep / "report"
    summary = pd.read_csv(out / "tables" / "summary.csv")
    assert sorted(summary["env"]) == ["tiny[params.width=16]"] * 2 + ["tiny[params.width=24]"] * 2
    # the summary's means are the trials' means
    trials = load(sweep, with_maps=False).trials
    for row in summary.itertuples():
        g = trials[(trials["env"] == row.env) & (trials["planner"] == row.planner)]
        assert row.trials == 4 and row.mean == pytest.approx(g["length"].mean(), rel=1e-9)
    figures = {p.name for p in (out / "figures").iterdir()}
    for stem in ("paths_tiny_params.width_16", "paths_tiny_params.width_24", "time_vs_size",
                 "box_tiny_params.width_16", "ecdf_tiny_params.width_24"):
        assert f"{stem}.png" in figures and f"{stem}.svg" in figures
    readme = (out / "README.md").read_text()
    assert "## Summary per env and planner" in readme and "figures/time_vs_size.png" in readme
    assert str(sweep) not in readme  # no absolute paths: the report is the same wherever it lives


def test_maps_come_from_the_manifests(sweep: Path):
    from pathbench.envs import build_environment

    s = load(sweep)
    view = s.maps[("tiny[params.width=24]", 1)]
    assert (view.width, view.height) == (24, 16)
    grid = build_environment(_tiny(24)).queries[1].grid
    assert np.array_equal(view.occupancy, grid.occupancy)
    t = s.trials
    row = t[(t["env"] == "tiny[params.width=24]") & (t["scenario_id"] == 1)].iloc[0]
    assert row["map_id"] == grid.id
    assert np.allclose([row["path_x"][0], row["path_y"][0]], view.start)
    assert set(s.trials["width"]) == {16.0, 24.0}


def test_a_sweep_report_is_reproducible(sweep: Path, tmp_path: Path):
    assert cli.main([str(sweep), "--out", str(tmp_path / "a"), "--no-figures"]) == 0
    assert cli.main([str(sweep), "--out", str(tmp_path / "b"), "--no-figures"]) == 0
    for f in sorted((tmp_path / "a").rglob("*.*")):
        assert f.read_bytes() == (tmp_path / "b" / f.relative_to(tmp_path / "a")).read_bytes()


def test_the_paper_report_is_one_command(sweep: Path, tmp_path: Path):
    paper = tmp_path / "paper"
    assert cli.main([str(sweep), "--out", str(tmp_path / "r"), "--paper", str(paper)]) == 0
    readme = (paper / "README.md").read_text()
    for n in (1, 2, 3, 4):
        assert f"## Table {n}:" in readme
    assert "env1 is not in this sweep" in readme and "The paper's averages vs pathbench's" in readme
    assert (paper / "tables" / "paper_vs_pathbench.tex").is_file()
    assert (paper / "tables" / "paper_table1_env1.md").read_text().count("49.937") == 11


def test_a_folder_without_trials_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture):
    assert cli.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert str(tmp_path) in err and "trials.parquet" in err
    assert cli.main([str(tmp_path / "nowhere")]) == 2
    assert "nowhere is not a folder" in capsys.readouterr().err


def test_the_multirun_callback_writes_summary_and_report(sweep: Path,
                                                         capsys: pytest.CaptureFixture):
    import shutil

    shutil.rmtree(sweep / "report", ignore_errors=True)  # other tests report into it too
    config = OmegaConf.create({"hydra": {"sweep": {"dir": str(sweep)}}})
    SweepSummary().on_multirun_end(config)
    printed = capsys.readouterr().out
    assert "Summary of" in printed and "report:" in printed
    assert (sweep / "summary.md").is_file() and (sweep / "report" / "README.md").is_file()
    SweepSummary().on_multirun_end(config)  # nothing new ran: the report is not redone
    assert "is up to date" in capsys.readouterr().out


def test_a_dynamic_sweep_is_reported_with_collisions_and_obstacles(tmp_path: Path):
    pytest.importorskip("pathbench.dynamic")
    conf = Path(__file__).resolve().parents[1] / "conf" / "env" / "dyn_env1.yaml"
    env_cfg = OmegaConf.to_container(OmegaConf.load(conf))
    _job(tmp_path, "0_astar_dyn_env1", "astar", env_cfg)  # follows its static path blindly
    _job(tmp_path, "1_astar_replan_dyn_env1", "astar_replan", env_cfg)
    s = load(tmp_path)
    astar = s.trials[s.trials["planner"] == "astar"]
    assert set(astar["status"]) == {"collided"} and astar["measured"].all()
    readme = write_report(s, tmp_path / "report")
    layout = (tmp_path / "report" / "tables" / "trials_dyn_env1.md").read_text()
    assert "astar Collisions" in layout and "| Success |" in layout
    assert (tmp_path / "report" / "figures" / "paths_dyn_env1.png").stat().st_size > 5000
    assert "path_t" not in readme.read_text()  # the travels' times were saved and used
    (track,) = obstacle_tracks(s, astar.iloc[0])
    assert track["times_recorded"] and track["clearance"] < 0  # the collision is shown
    # the manifest's tracks (no simulator imported) give the recorded least clearance
    assert track["clearance"] == pytest.approx(astar.iloc[0]["min_clearance_dynamic"], abs=0.05)
