"""Report figures and files: written, non-empty, and the same bytes when rendered twice."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pathbench.analysis.identity import prepare
from pathbench.analysis.sweep import MapView, Sweep
from pathbench.maps import paper
from pathbench.report import figures, render
from pathbench.results import records_to_frame

DATA = Path(__file__).resolve().parent / "data" / "report"


def synthetic_sweep() -> Sweep:
    """The synthetic trials, with straight-ish paths on env1 and env1's map to draw them on."""
    with open(DATA / "trials.jsonl", encoding="utf-8") as f:
        trials = prepare(records_to_frame(json.loads(line) for line in f))
    env1 = paper.PAPER_ENVS["env1"]()
    on_env1 = trials.index[(trials["env"] == "env1") & trials["success"]]
    start, goal = np.asarray(env1.start, float), np.asarray(env1.goal, float)
    trials["path_x"] = pd.Series([None] * len(trials), dtype=object)
    trials["path_y"] = pd.Series([None] * len(trials), dtype=object)
    for i in on_env1:
        bend = 2.0 + 0.2 * int(trials.at[i, "trial"])
        trials.at[i, "path_x"] = [start[0], start[0] + bend, goal[0]]
        trials.at[i, "path_y"] = [start[1], goal[1] - bend, goal[1]]
    view = MapView(env1.grid.occupancy, start, goal)
    return Sweep(trials, maps={("env1", 0): view, ("dyn_env1", 0): view})


EXPECTED = {"paths_env1", "paths_dyn_env1", "convergence_env1", "box_env1", "box_dyn_env1",
            "box_movingai", "ecdf_movingai", "movingai_buckets", "movingai_time_ecdf"}


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    sweep = synthetic_sweep()
    first, second = tmp_path_factory.mktemp("first"), tmp_path_factory.mktemp("second")
    render.write_report(sweep, first)
    render.write_report(sweep, second)
    return first, second


def test_figures_are_written_and_not_empty(rendered: tuple[Path, Path]):
    out = rendered[0] / "figures"
    written = {p.stem for p in out.glob("*.png")}
    assert written == EXPECTED  # no convergence data on dyn_env1 / movingai, one map size only
    for stem in EXPECTED:
        png, svg = (out / f"{stem}.png").read_bytes(), (out / f"{stem}.svg").read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 5000
        assert b"<svg" in svg[:2000] and len(svg) > 5000
    readme = (rendered[0] / "README.md").read_text()
    assert all(f"figures/{stem}.png" in readme for stem in EXPECTED)


def test_rendering_twice_gives_the_same_bytes(rendered: tuple[Path, Path]):
    first, second = rendered
    files = sorted(p.relative_to(first) for p in first.rglob("*") if p.is_file())
    assert {p.suffix for p in files} == {".md", ".tex", ".csv", ".png", ".svg", ".pdf"}
    for rel in files:
        assert (first / rel).read_bytes() == (second / rel).read_bytes(), rel
    svg = (first / "figures" / "box_env1.svg").read_text()
    assert "<dc:date>" not in svg


def test_palette_is_fixed_and_distinct():
    colours = figures.palette(["aco", "zz_plugin", "astar", "aco[beta=1.0]"])
    assert colours["aco"] == figures.PLANNER_COLOURS["aco"]
    assert colours["astar"] == figures.PLANNER_COLOURS["astar"]
    assert len(set(colours.values())) == 4
    assert figures.palette(["zz_plugin", "aco[beta=1.0]"]) == {
        "aco[beta=1.0]": colours["aco[beta=1.0]"], "zz_plugin": colours["zz_plugin"]}


def test_map_is_drawn_with_y_down_and_origin_top_left():
    env1 = paper.PAPER_ENVS["env1"]()
    fig = figures.Figure()
    ax = fig.subplots()
    figures.draw_map(ax, MapView(env1.grid.occupancy, np.asarray(env1.start),
                                 np.asarray(env1.goal)))
    image = ax.get_images()[0]
    assert image.get_extent() == [0, env1.grid.width, env1.grid.height, 0]
    assert ax.get_ylim() == (env1.grid.height, 0)  # y grows downwards
    assert np.array_equal(image.get_array(), env1.grid.occupancy)  # row y at height y


def test_obstacle_tracks_in_the_manifest_are_the_worlds_motion():
    """The manifest keeps each obstacle's turns; interpolating them gives the world's centres
    at any time, and the report's closest approach is the one against the world."""
    pytest.importorskip("pathbench.dynamic")
    from omegaconf import OmegaConf

    from pathbench.analysis.sweep import obstacle_tracks
    from pathbench.dynamic import build_world
    from pathbench.job_manifest import obstacle_tracks as manifest_tracks

    conf = Path(__file__).resolve().parents[1] / "conf" / "env" / "dyn_env1.yaml"
    cfg = OmegaConf.to_container(OmegaConf.load(conf))
    env1 = paper.PAPER_ENVS["env1"]()
    start, goal = np.asarray(env1.start, float), np.asarray(env1.goal, float)
    world = build_world("dyn_env1", cfg["dynamic"], env1.grid, start, goal, 7)
    saved = manifest_tracks(world)
    ts = np.random.default_rng(0).uniform(0.0, world.max_time, 200)
    for k, track in enumerate(saved):
        for t in ts:
            x = np.interp(t, track["t"], track["x"])
            y = np.interp(t, track["t"], track["y"])
            assert np.allclose([x, y], world.positions(float(t))[k], atol=1e-9)
    sweep = Sweep(pd.DataFrame(), worlds={("job", 7): {"robot_speed": world.robot_speed,
                                                       "obstacles": saved}})
    row = pd.Series({"job": "job", "success": True, "env_seed": 7,
                     "path_x": [5.4, 9.5, 17.5, 28.1], "path_y": [5.4, 15.5, 23.5, 28.1]})
    (track,) = obstacle_tracks(sweep, row)
    assert track["radius"] == 1.0 and not track["times_recorded"]
    points = np.column_stack([row["path_x"], row["path_y"]])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    robot = np.array([np.interp(track["t"] * world.robot_speed, arc, points[:, k]) for k in (0, 1)])
    assert np.allclose(robot, track["robot"])
    centre = world.positions(track["t"])[0]
    assert np.allclose(centre, track["centre"])
    assert track["clearance"] == pytest.approx(np.hypot(*(robot - centre)) - 1.0)
    assert track["clearance"] < 0  # robot and disc share the segment P-M: they meet


def _many_paths_sweep(n: int) -> tuple[pd.DataFrame, MapView]:
    """``n`` successful astar trials on env1, each with its own path and length."""
    sweep = synthetic_sweep()
    one = sweep.trials[(sweep.trials["env"] == "env1") & sweep.trials["success"]].iloc[[0]]
    many = one.loc[one.index.repeat(n)].reset_index(drop=True)
    many["trial"] = np.arange(n)
    many["length"] = 50.0 + np.arange(n) % 7 + np.arange(n) / n
    many["path_x"] = [[5.0, 5.0 + 0.01 * i, 28.0] for i in range(n)]
    many["path_y"] = [[5.0, 20.0 - 0.01 * i, 28.0] for i in range(n)]
    return many, sweep.maps[("env1", 0)]


def test_a_panel_with_more_paths_than_the_cap_draws_the_cap_and_the_median(tmp_path: Path):
    n = figures.PATHS_DRAWN * 3
    trials, view = _many_paths_sweep(n)
    colours = figures.palette(trials["planner"])
    with figures.style():  # built and saved in the report's settings, as render does
        fig = figures.paths_figure(trials, view, colours, "many")
        again = figures.paths_figure(trials, view, colours, "many")
    ax = fig.axes[0]
    thin = [line for line in ax.get_lines() if line.get_linewidth() == 0.8]
    bold = [line for line in ax.get_lines() if line.get_linewidth() == 2.0]
    assert len(thin) == figures.PATHS_DRAWN and len(bold) == 1
    drawn = {float(line.get_xdata()[1]) for line in thin}
    expected = trials.iloc[figures.drawn_sample(n, figures.PATHS_DRAWN)]["path_x"]
    assert drawn == {float(x[1]) for x in expected}  # the seeded sample, not the first rows
    median = trials.sort_values(["length", "trial"]).iloc[(n - 1) // 2]
    assert list(bold[0].get_xdata()) == median["path_x"]
    assert f"{figures.PATHS_DRAWN} of {n} trials drawn" in ax.get_title()
    with figures.style():
        first = figures.save(fig, tmp_path / "a", "paths")
        second = figures.save(again, tmp_path / "b", "paths")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_box_plot_points_are_capped_and_boxes_use_every_trial():
    n = figures.POINTS_DRAWN + 500
    trials, _ = _many_paths_sweep(n)
    fig = figures.boxplot_figure(trials, figures.palette(trials["planner"]), "box")
    points = [c for c in fig.axes[0].collections if c.get_offsets().shape[0] > 1]
    assert [p.get_offsets().shape[0] for p in points] == [figures.POINTS_DRAWN]
    # the median line spans the box's full width (0.6); whisker caps are half as wide
    (median_line,) = [line for line in fig.axes[0].get_lines()
                      if np.ptp(line.get_ydata()) == pytest.approx(0.6)]
    assert median_line.get_xdata()[0] == pytest.approx(np.median(trials["length"]))
    assert "sampled" in fig._suptitle.get_text()


def test_the_sample_is_every_row_up_to_the_cap_and_seeded_beyond():
    assert list(figures.drawn_sample(5, 10)) == [0, 1, 2, 3, 4]
    first = figures.drawn_sample(1000, 10)
    assert len(set(first)) == 10 and list(first) == sorted(first)
    assert np.array_equal(first, figures.drawn_sample(1000, 10))
