"""The bundled MovingAI data: named lookups, the resolution of bare names (a real path wins),
clear errors, and ``pathbench data``."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

import pathbench as pb
from pathbench import datasets
from pathbench.envs import build_environment
from pathbench.errors import EnvConfigError
from pathbench.maps import load_map, load_scenarios


def test_every_bundled_map_has_its_scenario_file_and_they_fit():
    maps = datasets.bundled_maps()
    assert {"den520d.map", "arena.map", "random-32-32-20.map"} <= set(maps)
    for name in maps:
        grid = load_map(datasets.data_path(name))
        scenarios = load_scenarios(datasets.data_path(f"{name}.scen"), grid=grid)
        assert grid.id == name.removesuffix(".map") and scenarios
    assert "maze512-1-0.map" not in maps  # kept out: the package stays small
    size = sum(p.stat().st_size for p in datasets.MOVINGAI_DIR.iterdir())
    assert size < 1_000_000


def test_data_path_names_and_errors():
    assert pb.data_path("den520d.map") == datasets.MOVINGAI_DIR / "den520d.map"
    assert pb.data_path("movingai/arena.map.scen") == datasets.MOVINGAI_DIR / "arena.map.scen"
    with pytest.raises(FileNotFoundError, match=r"'den520.map' is not a bundled data file; "
                                                r"the bundled files are arena.map, "):
        pb.data_path("den520.map")
    with pytest.raises(datasets.DataNotFoundError, match="den520d.map.scen"):
        pb.data_path("../README.md")  # only the bundled files, never a path out of the folder


def test_a_bare_bundled_name_loads_and_a_real_path_wins(tmp_path, movingai_dir, monkeypatch):
    grid = pb.load_map("den520d.map")
    assert (grid.id, grid.shape) == ("den520d", (257, 256))
    assert len(pb.load_scenarios("den520d.map.scen", grid)) == 888
    # a file of that name in the working folder is the one read
    shutil.copy(movingai_dir / "empty-16-16.map", tmp_path / "den520d.map")
    monkeypatch.chdir(tmp_path)
    assert pb.load_map("den520d.map").shape == (16, 16)
    # a name with a folder is a path only: no bundled fallback
    with pytest.raises(FileNotFoundError, match=r"'maps/arena.map': no such file, and not a "
                                                r"bundled name; the bundled files are"):
        pb.load_map("maps/arena.map")


def test_env_map_resolves_bundled_names():
    env = build_environment({"name": "movingai", "source": "movingai", "map": "arena.map",
                             "scen": "arena.map.scen", "select": {"mode": "first", "n": 2}})
    assert [q.grid.id for q in env.queries] == ["arena", "arena"]
    with pytest.raises(EnvConfigError, match=r"env.map = 'arena': no such file, and not a "
                                             r"bundled name; the bundled files are arena.map"):
        build_environment({"name": "movingai", "source": "movingai", "map": "arena",
                           "scen": "arena.map.scen"})


def _data_command(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pathbench", "data", *args],
                          capture_output=True, text=True, timeout=300, env=dict(os.environ))


def test_pathbench_data_list_and_path():
    listed = _data_command("list")
    assert listed.returncode == 0, listed.stderr
    assert "| den520d.map | 256 x 257 | 888 | 0-88 | den520d.map.scen |" in listed.stdout
    assert listed.stdout.count(".map |") == len(datasets.bundled_maps())
    path = _data_command("path", "arena.map")
    assert path.returncode == 0 and path.stdout.strip() == str(pb.data_path("arena.map"))
    bad = _data_command("path", "nope.map")
    assert bad.returncode == 2
    assert bad.stderr.startswith("pathbench: error: 'nope.map' is not a bundled data file")
    unknown = _data_command("lst")
    assert unknown.returncode == 2 and "usage: pathbench data list" in unknown.stderr
