"""``pathbench-report SWEEP --animate TRIAL``: a trial as a GIF (pillow) or an MP4 (ffmpeg).

A dynamic trial is drawn from what its sweep recorded: the robot along its travelled path
at its recorded times (``path_t``), every moving obstacle at its place on its track (the
job manifest's tracks, drawn in full, faintly), and each re-plan from the time it was made
(``info.replan_log``, pathbench/dynamic/pipeline.py): its window P-M and its new path, the
latest one bright. A static trial of a grid search (astar, dijkstra) is drawn as its
search: the planner is run again on the trial's map and query by a kernel that records the
expansion order (kernels/expansion_order.py), and the frames add the expanded cells in
that order, coloured by it, the path on the last frame. The re-run must expand as many
cells as the trial recorded, or nothing is written.

TRIAL selects a trial by ``KEY=VALUE`` pairs, comma separated (``planner``, ``env``,
``scenario_id``, ``trial``; e.g. ``planner=hybrid,env=dyn_env1,trial=3``): the first trial
of the sweep's sorted table that matches.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pathbench.analysis.render import slug
from pathbench.analysis.sweep import MapView, Sweep, centres_at, robot_times
from pathbench.errors import ConfigError

SELECT_KEYS = ("planner", "env", "scenario_id", "trial")
MAX_FRAMES = 200
STEP = 0.5  # time units between the frames of a dynamic trial (fewer if over MAX_FRAMES)
FPS = 10


def select_trial(trials: pd.DataFrame, selector: str) -> pd.Series:
    """The first row matching ``KEY=VALUE,...`` (module docstring); ConfigError otherwise."""
    mask = pd.Series(True, index=trials.index)
    for part in filter(None, (p.strip() for p in selector.split(","))):
        key, eq, value = part.partition("=")
        if not eq or key not in SELECT_KEYS:
            raise ConfigError(f"--animate {selector!r}: {part!r} is not allowed; expected "
                              f"KEY=VALUE with KEY one of {', '.join(SELECT_KEYS)}")
        column = trials[key]
        mask &= (column.astype(str) == value) if key in ("planner", "env") else (
            pd.to_numeric(column, errors="coerce") == float(value) if _number(value) else False)
    if not mask.any():
        raise ConfigError(f"--animate {selector!r}: no trial of the sweep matches")
    return trials[mask].iloc[0]


def _number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def frame_times(duration: float, step: float = STEP, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """The times of a dynamic trial's frames: every ``step`` from 0 to ``duration`` (both
    included), spread evenly over ``max_frames`` when there would be more."""
    n = min(max_frames, int(math.ceil(duration / step)) + 1) if duration > 0 else 1
    return np.linspace(0.0, duration, n)


def expansion_batches(expansions: int, max_frames: int = MAX_FRAMES) -> list[int]:
    """How many expanded cells each frame of a search shows: frame i the first
    ``batches[i]``, the last frame all of them (with the path)."""
    per = max(1, math.ceil(expansions / max(max_frames - 1, 1)))
    return [min(expansions, i * per) for i in range(math.ceil(expansions / per) + 1)]


def _points(row: pd.Series) -> np.ndarray:
    if row.get("path_x") is None or len(row["path_x"]) == 0:
        raise ConfigError(f"trial {_name(row)} has no saved path (runner.save_paths=false?); "
                          f"nothing to animate")
    return np.column_stack([np.asarray(row["path_x"], float), np.asarray(row["path_y"], float)])


def _name(row: pd.Series) -> str:
    return (f"{row['planner']} on {row['env']}, scenario {int(row['scenario_id'])}, "
            f"trial {int(row['trial'])}")


def _figure(view: MapView) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    from pathbench.report.figures import draw_map

    fig = Figure(figsize=(5.2, 5.6), dpi=90)
    ax = fig.add_subplot()
    draw_map(ax, view)
    return fig, ax


def _save(fig: Any, update: Any, frames: int, out: Path) -> Path:
    """Write the animation; ``.mp4`` needs ffmpeg, anything else is a GIF (pillow)."""
    from matplotlib import animation

    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise ConfigError(f"{out}: writing MP4 needs ffmpeg, which is not installed; "
                              f"write a .gif instead")
        writer: Any = animation.FFMpegWriter(fps=FPS)
    else:
        writer = animation.PillowWriter(fps=FPS)
    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False, repeat=False)
    anim.save(str(out), writer=writer)
    return out


def animate_dynamic(sweep: Sweep, row: pd.Series, out: Path, step: float = STEP,
                    max_frames: int = MAX_FRAMES) -> tuple[Path, int]:
    """A dynamic trial's animation (module docstring); (file, frames)."""
    from matplotlib.patches import Circle

    view = sweep.maps.get((row["env"], int(row["scenario_id"])))
    world = sweep.worlds.get((str(row["job"]), int(row["env_seed"])))
    if view is None or world is None:
        raise ConfigError(f"trial {_name(row)}: its job's manifest holds no map or world")
    points = _points(row)
    times, _ = robot_times(row, points, float(world["robot_speed"]))
    ts = frame_times(float(times[-1]), step, max_frames)
    replans = json.loads(row.get("info") or "{}").get("replan_log", [])
    fig, ax = _figure(view)
    tracks = world["obstacles"]
    centres = [centres_at(track, ts) for track in tracks]
    for track in tracks:  # the whole track, faint
        ax.plot(track["x"], track["y"], color="#7f7f7f", linewidth=0.8, alpha=0.5, zorder=2)
    discs = [ax.add_patch(Circle((np.nan, np.nan), track["radius"], color="#ff7f0e", alpha=0.6,
                                 zorder=3)) for track in tracks]
    travelled, = ax.plot([], [], color="#1f77b4", linewidth=1.8, zorder=4)
    robot, = ax.plot([], [], marker="o", markersize=7, color="#1f77b4",
                     markeredgecolor="black", linestyle="none", zorder=6)
    old_plans = [ax.plot([], [], color="#9467bd", linewidth=0.8, alpha=0.35, zorder=4)[0]
                 for _ in replans]
    latest, = ax.plot([], [], color="#9467bd", linewidth=2.0, zorder=5)
    window, = ax.plot([], [], marker="D", markersize=6, color="#9467bd", linestyle="none",
                      markeredgecolor="black", zorder=6)
    title = ax.set_title("")

    def update(i: int) -> list:
        t = ts[i]
        upto = int(np.searchsorted(times, t, side="right"))
        here = np.array([np.interp(t, times, points[:, k]) for k in (0, 1)])
        path = np.vstack([points[:upto], here])
        travelled.set_data(path[:, 0], path[:, 1])
        robot.set_data([here[0]], [here[1]])
        for disc, c in zip(discs, centres, strict=True):
            disc.center = tuple(c[i])
            disc.set_visible(bool(np.all(np.isfinite(c[i]))))
        made = sum(r["t"] <= t + 1e-9 for r in replans)  # the log is in time order
        for j, (line, r) in enumerate(zip(old_plans, replans, strict=True)):
            p = np.asarray(r["path"], float).reshape(-1, 2) if j < made else np.empty((0, 2))
            line.set_data(p[:, 0], p[:, 1])
        if made:
            p = np.asarray(replans[made - 1]["path"], float).reshape(-1, 2)
            latest.set_data(p[:, 0], p[:, 1])
            w = np.asarray(replans[made - 1].get("window", []), float).reshape(-1, 2)
            window.set_data(w[:, 0], w[:, 1])
        title.set_text(f"{row['planner']} on {row['env']}  t = {t:.1f}  "
                       f"re-plans: {made}/{len(replans)}")
        return [travelled, robot, *discs, latest, window, title]

    return _save(fig, update, len(ts), out), len(ts)


def animate_search(sweep: Sweep, row: pd.Series, out: Path,
                   max_frames: int = MAX_FRAMES) -> tuple[Path, int]:
    """A static grid search's expansion order (module docstring); (file, frames)."""
    from pathbench.kernels.expansion_order import expansion_order
    from pathbench.planners import planner_class
    from pathbench.planners.grid_search import AStar, Dijkstra

    cls = planner_class(str(row["algorithm"]))
    if not issubclass(cls, (AStar, Dijkstra)):
        raise ConfigError(f"trial {_name(row)}: the expansion order is drawn for astar and "
                          f"dijkstra trials, and dynamic trials; {cls.name!r} is neither")
    view = sweep.maps.get((row["env"], int(row["scenario_id"])))
    if view is None:
        raise ConfigError(f"trial {_name(row)}: its job's manifest holds no map")
    sx, sy = (int(math.floor(v)) for v in view.start)
    gx, gy = (int(math.floor(v)) for v in view.goal)
    order = expansion_order(np.ascontiguousarray(view.occupancy), sx, sy, gx, gy, cls.weight)
    if len(order) != int(row["expansions"]):
        raise ConfigError(f"trial {_name(row)}: the re-run expanded {len(order)} cells, the "
                          f"trial recorded {int(row['expansions'])}; not drawn")
    batches = expansion_batches(len(order), max_frames)
    fig, ax = _figure(view)
    rank = np.full(view.occupancy.shape, np.nan)
    shown = ax.imshow(rank, cmap="viridis", vmin=0, vmax=max(len(order) - 1, 1), alpha=0.75,
                      origin="upper", extent=(0, view.width, view.height, 0),
                      interpolation="nearest", zorder=2)
    path, = ax.plot([], [], color="#e31a1c", linewidth=2.0, zorder=4)
    title = ax.set_title("")
    found = row.get("path_x") is not None and len(row["path_x"]) > 0  # none: no path found
    points = _points(row) if found else np.empty((0, 2))

    def update(i: int) -> list:
        k = batches[i]
        rank[order[:k, 1], order[:k, 0]] = np.arange(k)
        shown.set_data(rank)
        if i == len(batches) - 1:
            path.set_data(points[:, 0], points[:, 1])
        title.set_text(f"{row['planner']} on {row['env']}: expanded {k}/{len(order)}")
        return [shown, path, title]

    return _save(fig, update, len(batches), out), len(batches)


def default_path(sweep_dir: Path, row: pd.Series, suffix: str = ".gif") -> Path:
    """SWEEP/report/animations/PLANNER_ENV_sSCENARIO_tTRIAL.gif"""
    name = (f"{slug(str(row['planner']))}_{slug(str(row['env']))}_s{int(row['scenario_id'])}"
            f"_t{int(row['trial'])}{suffix}")
    return sweep_dir / "report" / "animations" / name


def animate_trial(sweep_dir: str | Path, selector: str, out: str | Path | None = None,
                  max_frames: int = MAX_FRAMES) -> tuple[Path, int, pd.Series]:
    """Animate the trial ``selector`` picks in the sweep folder; (file, frames, the trial).

    >>> animate_trial("multirun/DATE/TIME", "planner=hybrid,trial=0")  # doctest: +SKIP
    """
    from pathbench.analysis.sweep import load

    sweep = load(sweep_dir)
    row = select_trial(sweep.trials, selector)
    target = Path(out) if out is not None else default_path(Path(sweep_dir), row)
    if str(row["env_kind"]) == "dynamic":
        file, frames = animate_dynamic(sweep, row, target, max_frames=max_frames)
    else:
        file, frames = animate_search(sweep, row, target, max_frames=max_frames)
    return file, frames, row
