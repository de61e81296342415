"""MovingAI suites (``env=movingai env.suite=...``): each X.map paired with X.map.scen, the
selection per map, one env key (and one row) per map, clear errors; end to end through the
``pathbench`` command."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pathbench.envs import build_environment
from pathbench.errors import EnvConfigError
from pathbench.maps.suite import suite_pairs
from pathbench.planners import planner_class
from pathbench.results import load_sweep
from pathbench.runner import expand_trials
from pathbench.settings.env import check_env


def _suite_dir(tmp_path: Path, movingai_dir: Path, maps: dict[str, str]) -> Path:
    """A folder of maps, each with the scenario file named in ``maps`` as X.map.scen."""
    folder = tmp_path / "suite"
    folder.mkdir()
    for name, scen in maps.items():
        shutil.copy(movingai_dir / f"{name}.map", folder)
        shutil.copy(movingai_dir / scen, folder / f"{name}.map.scen")
    return folder


def _env(suite, n: int = 3) -> dict:
    return {"name": "movingai", "source": "movingai", "suite": suite,
            "select": {"mode": "first", "n": n}}


def test_a_folder_pairs_every_map_with_its_scenarios(tmp_path, movingai_dir):
    folder = _suite_dir(tmp_path, movingai_dir, {"room-32-32-4": "room-32-32-4-random-2.scen",
                                                 "arena": "arena.map.scen"})
    pairs = suite_pairs(str(folder))
    assert [(m.name, s.name) for m, s in pairs] == [("arena.map", "arena.map.scen"),
                                                   ("room-32-32-4.map", "room-32-32-4.map.scen")]
    assert suite_pairs(str(folder / "*.map")) == pairs
    assert suite_pairs([str(folder / "arena.map"), str(folder)]) == pairs  # each map once
    env = build_environment(_env(str(folder)))
    assert [q.grid.id for q in env.queries] == ["arena"] * 3 + ["room-32-32-4"] * 3
    assert [q.scenario_id for q in env.queries] == [0, 1, 2] * 2  # the line in each file
    specs = expand_trials(planner_class("astar"), {}, _env(str(folder)), trials=2)
    assert sorted({s.env for s in specs}) == ["movingai/arena", "movingai/room-32-32-4"]
    assert len({(s.env, s.scenario_id, s.trial) for s in specs}) == len(specs) == 12
    assert len({s.seed for s in specs}) == 12
    # resume tells the maps apart by env key, not only by a (32-bit) seed
    assert len({s.key for s in specs}) == 12
    assert replace(specs[0], env="movingai/room-32-32-4").key != specs[0].key
    settings = check_env(_env(str(folder)))
    assert (settings.n_maps, settings.n_scenarios, settings.width) == (2, 6, 49)


def test_a_suite_trial_has_the_seed_of_its_map_run_alone(tmp_path, movingai_dir):
    folder = _suite_dir(tmp_path, movingai_dir, {"arena": "arena.map.scen"})
    alone = {"name": "movingai", "source": "movingai", "map": str(folder / "arena.map"),
             "scen": str(folder / "arena.map.scen"), "select": {"mode": "first", "n": 3}}
    suite = expand_trials(planner_class("aco"), {}, _env([str(folder)]), trials=2)
    single = expand_trials(planner_class("aco"), {}, alone, trials=2)
    assert [(s.env, s.seed, s.env_seed) for s in suite] == \
        [(s.env, s.seed, s.env_seed) for s in single]


def test_bare_patterns_name_the_bundled_maps():
    pairs = suite_pairs(["room-*.map", "arena.map"])
    assert [m.name for m, _ in pairs] == ["room-32-32-4.map", "arena.map"]
    env = build_environment({**_env(["room-*.map", "arena.map"]),
                             "select": {"mode": "buckets", "buckets": [2, 3]}})
    assert {q.grid.id for q in env.queries} == {"room-32-32-4", "arena"}
    assert all(2 <= q.bucket <= 3 for q in env.queries)


@pytest.mark.parametrize(("suite", "message"), [
    ("/no/such/*.map", "env.suite entry '/no/such/*.map' matched no .map file (on disk, or "
                       "bundled: arena.map, "),
    ("nomatch-*.map", "env.suite entry 'nomatch-*.map' matched no .map file"),
    ([], "env.suite = []: expected a non-empty folder, glob or .map file"),
    (3, "env.suite = 3 is not allowed; expected a folder, a glob or a .map file"),
])
def test_a_suite_that_names_nothing_is_refused(suite, message):
    with pytest.raises(EnvConfigError, match=message.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[").replace("]", r"\]").replace("*", r"\*")):
        suite_pairs(suite)


def test_a_map_without_its_scenario_file_is_named(tmp_path, movingai_dir):
    folder = tmp_path / "maps"
    folder.mkdir()
    shutil.copy(movingai_dir / "room-32-32-4.map", folder)
    shutil.copy(movingai_dir / "room-32-32-4-random-1.scen", folder)
    with pytest.raises(EnvConfigError, match=r"map '.*room-32-32-4.map' has no scenario file "
                                             r"'room-32-32-4.map.scen' beside it; found "
                                             r"room-32-32-4-random-1.scen"):
        suite_pairs(str(folder))


def test_two_maps_of_one_name_are_refused(tmp_path, movingai_dir):
    for sub in ("a", "b"):
        (tmp_path / sub).mkdir()
        shutil.copy(movingai_dir / "arena.map", tmp_path / sub)
    with pytest.raises(EnvConfigError, match="env.suite names two maps called 'arena'"):
        suite_pairs([str(tmp_path / "a"), str(tmp_path / "b")])


def test_an_empty_selection_on_one_map_names_it(tmp_path, movingai_dir):
    folder = _suite_dir(tmp_path, movingai_dir, {"arena": "arena.map.scen",
                                                 "room-32-32-4": "room-32-32-4-random-1.scen"})
    cfg = {**_env(str(folder)), "select": {"mode": "buckets", "buckets": [13, 13]}}
    with pytest.raises(EnvConfigError, match="is empty on map 'arena'"):
        build_environment(cfg)


def test_a_two_map_suite_gives_two_rows_in_the_summary_and_the_report(tmp_path, movingai_dir):
    folder = _suite_dir(tmp_path, movingai_dir, {"arena": "arena.map.scen",
                                                 "room-32-32-4": "room-32-32-4-random-1.scen"})
    sweep = tmp_path / "sweep"
    command = [sys.executable, "-m", "pathbench", "-m", "planner=astar", "env=movingai",
               f"env.suite={folder}/*.map", "env.select.n=4", "runner.trials=1",
               "runner.progress=false", f"hydra.sweep.dir={sweep}",
               "hydra/launcher=basic", "runner.backend=sequential"]  # all in one process
    res = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=900,
                         env=dict(os.environ))
    assert res.returncode == 0, res.stderr
    assert "astar@movingai (2 maps): 8 trials run" in res.stdout
    again = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=900,
                           env=dict(os.environ))
    assert again.returncode == 0, again.stderr
    assert "astar@movingai (2 maps): 0 trials run, 8 already recorded" in again.stdout
    trials = load_sweep(sweep)
    assert trials.groupby("env").size().to_dict() == {"movingai/arena": 4,
                                                      "movingai/room-32-32-4": 4}
    assert (trials["length"] - trials["optimal_length"]).abs().max() < 1e-6
    summary = (sweep / "summary.md").read_text().splitlines()
    assert [line.split("|")[1].strip() for line in summary if "| movingai" in line] == \
        ["movingai/arena", "movingai/room-32-32-4"]
    report = (sweep / "report" / "README.md").read_text()
    summary_rows = report.split("## Summary per env and planner")[1].split("\n\n")[1]
    assert summary_rows.count("| movingai/arena ") == 1
    assert summary_rows.count("| movingai/room-32-32-4 ") == 1
    gppc = report.split("## MovingAI summary (GPPC style)")[1].split("\n\n")[1]
    assert [line.split("|")[1].strip() for line in gppc.splitlines()[2:]] == \
        ["movingai/arena", "movingai/room-32-32-4", "all maps"]
    figures = sweep / "report" / "figures"
    for name in ("paths_movingai_arena", "paths_movingai_room-32-32-4", "movingai_buckets",
                 "movingai_time_ecdf"):
        assert (figures / f"{name}.png").exists()


def _trial(env, scenario, bucket, time_s, success, subopt, trial=0):
    return {"env": env, "planner": "astar", "scenario_id": scenario, "trial": trial,
            "bucket": bucket, "optimal_length": 10.0, "time_s": time_s, "success": success,
            "status": "ok" if success else "no_path", "suboptimality": subopt}


def test_the_gppc_summary_counts_queries_time_and_failures():
    from pathbench.report.movingai_views import ALL_MAPS, gppc_summary

    trials = pd.DataFrame([
        _trial("movingai/a", 0, 0, 0.002, True, 0.0),
        _trial("movingai/a", 0, 0, 0.004, True, 0.0, trial=1),  # query 0: mean 3 ms
        _trial("movingai/a", 1, 2, 0.010, True, 0.05),
        _trial("movingai/b", 0, 1, 0.001, False, np.nan),
        _trial("movingai/b", 1, 1, 0.003, True, 0.0),
        {**_trial("paper", 0, np.nan, 0.5, True, 0.0), "optimal_length": np.nan},
    ])
    table = gppc_summary(trials).frame.set_index("env")
    assert list(table.index) == ["movingai/a", "movingai/b", ALL_MAPS]  # not the paper env
    a, b, pooled = table.loc["movingai/a"], table.loc["movingai/b"], table.loc[ALL_MAPS]
    assert (a["queries"], a["trials"], a["failures"]) == (2, 3, 0)
    assert a["total_time_s"] == pytest.approx(0.013)
    assert a["time_median_ms"] == pytest.approx(6.5) and a["time_max_ms"] == pytest.approx(10)
    assert a["subopt_mean_%"] == pytest.approx(5 / 3) and a["subopt_max_%"] == pytest.approx(5)
    assert a["at_optimum_%"] == pytest.approx(200 / 3)
    assert (b["failures"], b["subopt_mean_%"]) == (1, 0.0)
    assert b["total_time_s"] == pytest.approx(0.004)  # a failure's time counts
    assert (pooled["maps"], pooled["queries"], pooled["failures"]) == (2, 4, 1)
    assert pooled["total_time_s"] == pytest.approx(0.017)
    assert gppc_summary(trials[trials["env"] == "paper"]) is None


def test_a_bad_suite_stops_the_command_before_any_trial(tmp_path):
    res = subprocess.run([sys.executable, "-m", "pathbench", "planner=astar", "env=movingai",
                          "env.suite=maps/*.map", f"hydra.run.dir={tmp_path / 'run'}"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=600,
                         env=dict(os.environ))
    assert res.returncode == 2
    assert res.stderr.startswith("pathbench: error: env.suite entry 'maps/*.map' matched no "
                                 ".map file")
    assert not (tmp_path / "run").exists()
