"""``pathbench-report SWEEP --animate TRIAL``: a GIF of a dynamic travel and of a search."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_run import run_module as _run
from PIL import Image

import pathbench as pb
from pathbench.kernels.expansion_order import expansion_order
from pathbench.maps.generators import uniform_random
from pathbench.report.animate import animate_trial, expansion_batches, frame_times
from pathbench.results import load_sweep


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("animate")
    common = ["runner.trials=1", "runner.progress=false",
              "runner.backend=sequential"]  # what is animated, not how the trials ran
    _run("pathbench", "planner=astar_replan", "env=dyn_env1", *common, "hydra.run.dir=dyn",
         cwd=root)
    _run("pathbench", "planner=dijkstra", "env=movingai", "env.select.n=9", *common,
         "hydra.run.dir=static", cwd=root)  # scenario 0: 783 expansions, scenario 8: 15
    return root


def test_a_dynamic_trial_animates_with_one_frame_per_step_of_its_travel(runs):
    res = _run("pathbench.report.cli", "dyn", "--animate", "planner=astar_replan,trial=0",
               "--out", "dyn.gif", cwd=runs)
    row = load_sweep(runs / "dyn").iloc[0]
    expected = len(frame_times(float(row["path_t"][-1])))
    assert f"{expected} frames -> dyn.gif" in res.stdout
    assert Image.open(runs / "dyn.gif").n_frames == expected > 10


def test_every_successful_replan_is_in_the_record(runs):
    row = load_sweep(runs / "dyn").iloc[0]
    info = json.loads(row["info"])
    assert row["replans"] >= 1  # the disc meets A*'s path on dyn_env1
    assert len(info["replan_log"]) == row["replans"] - info["failed_resolves"]
    for entry in info["replan_log"]:
        path = np.asarray(entry["path"])
        assert path.ndim == 2 and path.shape[1] == 2 and entry["kind"] in ("local", "grid")


def test_a_search_animates_its_expansions_in_order(runs):
    file, frames, row = animate_trial(runs / "static", "scenario_id=0", runs / "search.gif",
                                      max_frames=30)  # the CLI call below draws the default
    assert frames == len(expansion_batches(int(row["expansions"]), max_frames=30))
    assert Image.open(file).n_frames == frames
    # a short search, one frame per expansion (scenario 0's 783 would fill the 200 frames)
    default = _run("pathbench.report.cli", "static", "--animate", "planner=dijkstra,scenario_id=8",
                   cwd=runs)
    row = load_sweep(runs / "static").query("scenario_id == 8").iloc[0]
    expected = len(expansion_batches(int(row["expansions"])))
    assert expected == int(row["expansions"]) + 1
    assert (f"{expected} frames -> static/report/animations/"
            f"dijkstra_movingai_random-32-32-20_s8_t0.gif") in default.stdout


def test_a_bad_selector_is_one_line(runs):
    res = subprocess.run([sys.executable, "-m", "pathbench.report.cli", "static", "--animate",
                          "planer=astar"], cwd=runs, capture_output=True, text=True)
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    assert "'planer=astar' is not allowed; expected KEY=VALUE" in res.stderr


@pytest.mark.parametrize("name", ["astar", "dijkstra"])
@pytest.mark.parametrize("seed", range(4))
def test_expansion_order_expands_as_many_cells_as_the_planner(name, seed):
    m = uniform_random(40, 40, 0.25, seed=seed)
    res = pb.make(name).plan(m.grid, np.array(m.start), np.array(m.goal))
    cls = pb.planner_class(name)
    order = expansion_order(m.grid.occupancy, int(m.start[0]), int(m.start[1]), int(m.goal[0]),
                            int(m.goal[1]), cls.weight)
    assert len(order) == res.expansions
    assert tuple(order[-1]) == (int(m.goal[0]), int(m.goal[1]))
    assert len({tuple(c) for c in order}) == len(order)  # each cell expanded once


def test_frame_counts():
    assert len(frame_times(10.0, step=0.5)) == 21
    assert len(frame_times(1000.0, step=0.5, max_frames=50)) == 50
    assert expansion_batches(5, max_frames=10) == [0, 1, 2, 3, 4, 5]
    batches = expansion_batches(1000, max_frames=11)
    assert batches[-1] == 1000 and len(batches) == 11
