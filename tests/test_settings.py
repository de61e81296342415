"""The settings schema in process: shipped configs pass, bad values name their key, the memory
estimate bounds what a generator really allocates, names and export folders stay safe."""

from __future__ import annotations

import importlib.util
import tracemalloc

import pytest
from hydra import compose, initialize_config_dir

from pathbench.errors import ConfigError, MissingExtraError
from pathbench.maps.generators import generate
from pathbench.resources import config_dir
from pathbench.settings import check_job, safe_name
from pathbench.settings.compose import _require_launcher_plugin, plain
from pathbench.settings.memory import WORKSPACE_BYTES_PER_CELL
from pathbench.tune import export
from pathbench.tune.cli import expand_arguments


def _options(group: str) -> list[str]:
    return sorted(p.stem for p in (config_dir() / group).glob("*.yaml"))


def _job(*overrides: str) -> dict:
    with initialize_config_dir(config_dir=str(config_dir()), version_base="1.3"):
        return plain(compose("config", overrides=list(overrides)))


@pytest.mark.parametrize("overrides", [
    *([f"planner={p}", "env=env1"] for p in _options("planner")),
    *(["planner=astar", f"env={e}"] for e in _options("env")),
    ["runner=quick"], ["runner=dask", "runner.scheduler=tcp://127.0.0.1:8786"],
    ["runner.timeout_s=null"], ["runner.n_jobs=-1"], ["runner.n_jobs=3"],
])
def test_every_shipped_config_passes(overrides):
    job = check_job(_job(*overrides))
    assert job.runner.trials >= 1 and job.env.cells > 0


@pytest.mark.parametrize(("change", "message"), [
    (lambda c: c.update(sede=1), "sede: no such setting; did you mean 'seed'?"),
    (lambda c: c["env"].update(sorce="paper"), "env.sorce: no such setting; did you mean"),
    (lambda c: c["env"]["select"].update(mode="first", n=0), "env.select.n = 0"),
    (lambda c: c["env"]["select"].update(buckets=[5, 2]), "env.select.buckets = [5, 2]"),
    (lambda c: c["env"].update(name="a/b"), "env.name = 'a/b'"),
    (lambda c: c["env"].update(source="nowhere"), "env.source = 'nowhere'"),
    (lambda c: c["planner"].update(name="astr"), "did you mean 'astar'"),
    (lambda c: c["planner"].update(label=".hidden"), "planner.label = '.hidden'"),
    (lambda c: c["runner"].update(save_paths="yes"), "runner.save_paths = 'yes'"),
    (lambda c: c["runner"].update(backend="dask", scheduler="localhost"),
     "runner.scheduler = 'localhost'"),
    (lambda c: c["runner"].update(timeout_s=float("inf")), "runner.timeout_s = inf"),
])
def test_a_bad_value_names_its_key(change, message):
    cfg = _job()
    change(cfg)
    with pytest.raises(ConfigError, match=None) as info:
        check_job(cfg)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_generator_params_must_be_complete():
    cfg = _job("env=rooms")
    del cfg["env"]["params"]["door_width"]
    with pytest.raises(ConfigError, match=r"env.params.door_width = None"):
        check_job(cfg)


def test_a_job_whose_process_is_estimated_past_the_memory_limit_is_refused():
    cfg = _job("env=random", "env.params.width=2048", "env.params.height=2048",
               "runner.memory_limit_mb=1024")
    with pytest.raises(ConfigError, match=r"about 1\.0 GiB, above runner.memory_limit_mb = "
                                          r"1024 \(MiB, for any one process\)"):
        check_job(cfg)  # 4 M cells x (256 + 1) bytes, and the records
    cfg["runner"]["memory_limit_mb"] = 1200
    check_job(cfg)
    cfg["runner"]["memory_limit_mb"] = None  # no limit
    check_job(cfg)


def test_the_old_memory_setting_names_the_one_that_replaced_it():
    cfg = _job("runner.max_memory_gb=8")
    with pytest.raises(ConfigError, match=r"runner.max_memory_gb = 8: this setting was replaced "
                                          r"by runner.memory_limit_mb"):
        check_job(cfg)


@pytest.mark.parametrize(("generator", "args"), [
    ("uniform_random", {"density": 0.0}),  # an open map: the most edges, the worst case
    ("uniform_random", {"density": 0.2}),
    ("rooms", {"room_size": 12, "door_width": 2}),
    ("maze", {"corridor_width": 2}),
    ("warehouse", {"shelf_length": 10, "shelf_width": 2, "aisle_width": 3}),
    ("cluttered_rectangles", {"n_rects": 0, "max_size": 8}),
])
def test_workspace_per_cell_bounds_what_a_generator_allocates(generator, args):
    """The estimate's bytes per cell is at least the traced peak of building a map."""
    side = 256
    generate(generator, width=32, height=32, seed=0, **args)  # imports and caches first
    tracemalloc.start()
    try:
        generate(generator, width=side, height=side, seed=0, **args)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak / side**2 <= WORKSPACE_BYTES_PER_CELL


@pytest.mark.parametrize("name", ["astar", "aco_improved_tuned", "env-1", "v1.2", "a+b", "_x"])
def test_safe_names_pass(name):
    assert safe_name("planner.label", name) == name


@pytest.mark.parametrize("name", ["../x", "a/b", "a\\b", "..", ".hidden", "-rf", "", "a b",
                                  "x" * 101, 3, None, "a..b"])
def test_unsafe_names_are_refused_naming_the_key(name):
    with pytest.raises(ConfigError, match=r"^export.name = "):
        safe_name("export.name", name)


def test_export_goes_to_the_users_config_dir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert expand_arguments(["study=tiny", "--export"]) == [
        "study=tiny", "export.to_conf=true", f"export.dir={tmp_path / 'conf' / 'planner'}"]
    mine = tmp_path / "mine"
    assert expand_arguments(["--config-dir", str(mine), "--export"])[-1] == \
        f"export.dir={mine / 'planner'}"
    assert expand_arguments(["--export", "export.dir=/x"]) == ["export.to_conf=true",
                                                               "export.dir=/x"]


def test_export_refuses_pathbench_own_files(tmp_path):
    for own in (config_dir() / "planner", export.protected_dirs()[0] / "conf"):
        with pytest.raises(ConfigError, match=r"^export.dir = .* outside pathbench's own files"):
            export.write_config("name: astar\n", own, "x")
    with pytest.raises(ConfigError, match=r"^export.name = '../config'"):
        export.write_config("name: astar\n", tmp_path, "../config")
    assert export.write_config("name: astar\n", tmp_path, "ok").read_text() == "name: astar\n"


def test_missing_extras_name_what_to_install(monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name.startswith(("distributed", "hydra_plugins"))
                        else real(name, *a))
    cfg = _job("runner=dask", "runner.scheduler=tcp://127.0.0.1:8786")
    with pytest.raises(MissingExtraError, match=r'pip install "pathbench\[dask\]"'):
        check_job(cfg)
    with pytest.raises(MissingExtraError, match=r'pip install "pathbench\[slurm\]"'):
        _require_launcher_plugin(["hydra/launcher=slurm"])


def test_a_multirun_is_checked_on_every_value_of_every_swept_key():
    from hydra.core.override_parser.overrides_parser import OverridesParser

    from pathbench.settings.compose import covering_jobs

    parsed = OverridesParser.create().parse_overrides(
        ["planner=a,b,c", "seed=1", "env=x,y", "planner=a,b,d"])
    jobs = covering_jobs(parsed)
    assert [j for j, _ in jobs] == [["planner=a", "seed=1", "env=x"],
                                    ["planner=b", "seed=1", "env=x"],
                                    ["planner=d", "seed=1", "env=x"],
                                    ["planner=a", "seed=1", "env=y"]]
    assert jobs[3][1] == "planner=a env=y"
