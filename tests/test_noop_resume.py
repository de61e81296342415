"""A multirun run again into its complete sweep launches nothing (pathbench/complete_sweep.py),
and the job configs it looks at are the ones Hydra composes, in Hydra's order."""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import yaml
from cli_run import run_module
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from omegaconf import OmegaConf

from pathbench.cli import expand_arguments
from pathbench.complete_sweep import complete_sweep
from pathbench.resources import config_dir
from pathbench.settings.compose import SweepConfigs, job_configs, multirun_jobs

DATA = Path(__file__).resolve().parent / "data"


def _configs(argv: list[str]) -> list[str]:
    return [OmegaConf.to_yaml(cfg) for cfg, _, _ in job_configs(config_dir(), argv,
                                                                  every_job=True)]


def test_shared_compositions_are_the_configs_hydra_composes(monkeypatch, tmp_path):
    """Jobs that differ in values only share one composition; each job's config (its hydra
    node too: overrides, override_dirname, job.num) is what Hydra's load_sweep_config gives."""
    sweeps = [
        ["-m", "planner=astar,dijkstra", "env=random", "env.first_seed=0,1,2", "seed=3",
         "env.params={density:0.1}", "hydra.job.config.override_dirname.exclude_keys=[seed]",
         f"hydra.sweep.dir={tmp_path}"],
        ["-m", "planner=aco,astar", "env=env1", "++planner.params.n_ants=5,10", "~smooth"],
    ]
    full = []
    real = ConfigLoaderImpl.load_sweep_config
    monkeypatch.setattr(ConfigLoaderImpl, "load_sweep_config",
                        lambda self, *a: full.append(a) or real(self, *a))
    shared = [_configs(argv) for argv in sweeps]
    assert not full  # every job here shares its choice of groups with another
    monkeypatch.setattr(SweepConfigs, "compose",
                        lambda self, job: self.loader.load_sweep_config(self.base, list(job)))
    assert [_configs(argv) for argv in sweeps] == shared
    assert [len(s) for s in shared] == [6, 4] and len(full) == 10


def _user_conf(tmp_path, min_cos: float, copy: str):
    conf = tmp_path / "user_conf"
    (conf / "planner").mkdir(parents=True, exist_ok=True)
    (conf / "env").mkdir(exist_ok=True)
    (conf / "planner" / "sync_loose.yaml").write_text(
        f"name: sync_bidir_astar\nlabel: sync_loose\nparams: {{direction_pruning: true, "
        f"min_cos: {min_cos}, fallback: true, retarget: true}}\n")
    for folder in ("a", "b"):  # two files of one map (a scenario names its map's file name)
        (tmp_path / folder).mkdir(exist_ok=True)
        shutil.copy(DATA / "movingai" / "empty-16-16.map", tmp_path / folder)
    (conf / "env" / "small_map.yaml").write_text(textwrap.dedent(f"""\
        name: small_map
        kind: static
        source: movingai
        map: {tmp_path / copy / "empty-16-16.map"}
        scen: {DATA / "movingai" / "empty-16-16-random-1.scen"}
        suite: null
        select: {{mode: first, n: 1, buckets: [0, 1000], seed: 0}}
        """))
    return conf


def _files(folder):
    return {f: f.stat().st_mtime_ns for f in folder.rglob("*")
            if f.is_file() and f.name != ".trials.lock"}


def test_a_complete_multirun_launches_nothing_and_a_changed_one_launches(tmp_path):
    conf = _user_conf(tmp_path, -0.5, "a")
    sweep = tmp_path / "sweep"
    args = [f"--config-dir={conf}", "planner=astar,sync_loose", "env=env1,small_map",
            "runner.trials=1", "runner.progress=false", f"hydra.sweep.dir={sweep}"]
    first = run_module("pathbench", *args, cwd=tmp_path)
    assert "nothing was launched" not in first.stdout
    argv = expand_arguments(args)
    jobs = list(multirun_jobs(config_dir(), argv))
    assert [str(cfg.hydra.sweep.subdir) for _, cfg, _ in jobs] == [
        "0_astar_env1", "1_astar_small_map", "2_sync_loose_env1", "3_sync_loose_small_map"]
    for _, cfg, _ in jobs:  # each folder holds the job Hydra ran under that number
        ran = yaml.safe_load((sweep / str(cfg.hydra.sweep.subdir) / ".hydra/overrides.yaml")
                             .read_text())
        assert ran == list(cfg.hydra.overrides.task)

    before = _files(sweep)
    again = run_module("pathbench", *args, cwd=tmp_path)
    assert (f"pathbench: all 4 jobs of this multirun are complete in {sweep}: nothing was "
            f"launched") in again.stdout
    assert again.stdout.count("0 trials run, 1 already recorded") == 4
    assert "is up to date" in again.stdout  # the end of the multirun, as before
    assert (f"Summary of {sweep} (no trial recorded since it was written):\n"
            f"{(sweep / 'summary.md').read_text()}") in again.stdout  # the table, as saved
    assert "Launching" not in again.stdout + again.stderr
    assert _files(sweep) == before  # no job folder, .hydra/ file or multirun.yaml touched

    assert complete_sweep(config_dir(), argv) is not None
    with_pio = complete_sweep(config_dir(), expand_arguments(
        [a.replace("sync_loose", "sync_loose,pio") for a in args]))
    assert [line.startswith("skip: planner 'pio'") for line in with_pio.lines] == [
        False] * 4 + [True] * 2  # a planner that does not apply has nothing left either
    for change in (["runner.trials=2"], ["seed=1"], ["smooth=bspline"]):
        assert complete_sweep(config_dir(), argv + change) is None, change
    _user_conf(tmp_path, -0.4, "a")  # a planner's config file changed
    assert complete_sweep(config_dir(), argv) is None
    _user_conf(tmp_path, -0.5, "b")  # the env's map file is another
    assert complete_sweep(config_dir(), argv) is None
    _user_conf(tmp_path, -0.5, "a")
    assert _files(sweep) == before

    more = run_module("pathbench", *[a.replace("sync_loose", "sync_loose,dijkstra")
                                     for a in args], cwd=tmp_path)
    assert "nothing was launched" not in more.stdout
    assert more.stdout.count("0 trials run, 1 already recorded") == 4
    assert more.stdout.count("1 trials run, 0 already recorded") == 2  # the two new jobs
    assert (sweep / "5_dijkstra_small_map" / "trials.parquet").exists()


def test_a_map_file_edited_in_place_is_another_env_not_a_complete_job(tmp_path):
    """The config names the map file, not its cells: after one cell of the file changes, the
    multirun is not complete, and the job refuses the folder whose trials ran on the old map
    (its identity's env_digest) instead of counting them as its own."""
    source = (DATA / "movingai/random-32-32-20.map").read_text()
    scen = (DATA / "movingai/random-32-32-20-random-1.scen").read_text().splitlines()[:4]
    (tmp_path / "my.map").write_text(source)
    (tmp_path / "my.map.scen").write_text("\n".join(scen).replace("random-32-32-20.map",
                                                                  "my.map") + "\n")
    sweep = tmp_path / "sweep"
    args = ["-m", "planner=astar", "env=movingai", f"env.map={tmp_path / 'my.map'}",
            f"env.scen={tmp_path / 'my.map.scen'}", "env.select.mode=all", "runner.trials=1",
            "runner.progress=false", f"hydra.sweep.dir={sweep}"]
    run_module("pathbench", *args, cwd=tmp_path)  # (unchanged, it launches nothing: above)

    used = {tuple(line.split("\t")[4:8]) for line in scen[1:]}
    lines = source.splitlines()
    row = lines.index("map") + 1 + 16  # block a free cell of row 16 that no scenario uses
    x = next(x for x, c in enumerate(lines[row]) if c == "."
             and not any((str(x), "16") in ((u[0], u[1]), (u[2], u[3])) for u in used))
    lines[row] = lines[row][:x] + "@" + lines[row][x + 1:]
    (tmp_path / "my.map").write_text("\n".join(lines) + "\n")
    again = subprocess.run([sys.executable, "-m", "pathbench", *args], cwd=tmp_path,
                           capture_output=True, text=True, timeout=900)
    assert "nothing was launched" not in again.stdout
    assert "its trials ran on other maps or queries than astar on movingai/my" in again.stderr
    assert "0 trials run" not in again.stdout
