"""A saved sweep, ready to read: its trials, labelled, and what its manifests say.

Reads only what a sweep wrote, and only inside its folder: every job's trials.parquet
(``results.load_sweep``) and manifest.json (``pathbench.manifest``): the maps, starts and
goals to draw paths on, each dynamic trial's obstacle tracks, and the runs' provenance.
Nothing is rebuilt, executed or instantiated from a config, and no planner, kernel or
simulator module is imported.
"""

from __future__ import annotations

import json
from collections.abc import Collection
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pathbench.analysis.identity import prepare
from pathbench.manifest import decode_map, read_manifest
from pathbench.results import LIST_COLUMNS, SCHEMA, load_sweep


@dataclass(frozen=True, eq=False)
class MapView:
    """The map (``occupancy[y, x]``, True = blocked), start and goal of one scenario."""

    occupancy: np.ndarray
    start: np.ndarray
    goal: np.ndarray

    @property
    def width(self) -> int:
        return int(self.occupancy.shape[1])

    @property
    def height(self) -> int:
        return int(self.occupancy.shape[0])


@dataclass(eq=False)
class Sweep:
    """Labelled trials (sorted); maps by (env label, scenario_id); obstacle tracks by (job,
    env seed); the manifests' runs by job; and notes on what is missing."""

    trials: pd.DataFrame
    maps: dict[tuple[str, int], MapView] = field(default_factory=dict)
    worlds: dict[tuple[str, int], dict[str, Any]] = field(default_factory=dict)
    runs: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def _inside(root: Path, job: str) -> Path:
    """The job folder, refusing one that resolves outside the sweep folder."""
    folder = (root / job).resolve()
    if folder != root.resolve() and root.resolve() not in folder.parents:
        raise ValueError(f"job folder {job!r} lies outside the sweep folder {root}")
    return folder


def load(directory: str | Path, with_maps: bool = True, merge: bool = False,
         with_lists: bool = True, columns: Collection[str] | None = None) -> Sweep:
    """A sweep folder as a :class:`Sweep`; FileNotFoundError (naming it) when it holds no
    trials, ValueError when it holds several sweeps and ``merge`` is False. ``with_lists``
    False leaves out the per-trial paths and curves (``LIST_COLUMNS``), which a summary does
    not read and which take most of the memory; ``columns`` reads only those of the trial
    schema (``results.SCHEMA``; e.g. ``summary.COLUMNS``)."""
    root = Path(directory)
    if not root.is_dir():
        raise FileNotFoundError(f"{root} is not a folder: expected a pathbench sweep or run folder")
    without = () if with_lists else LIST_COLUMNS
    if columns is not None:
        without = (*without, *(c for c in SCHEMA if c not in columns))
    raw = load_sweep(root, merge=merge, without=without)
    manifests: dict[str, dict[str, Any]] = {}
    notes: list[str] = []
    for job in sorted(raw["job"].astype(str).unique()):
        try:
            manifests[job] = read_manifest(_inside(root, job))
        except FileNotFoundError:
            notes.append(f"job {job}: no manifest.json; its maps and provenance are unknown")
    configs = {job: json.dumps(m.get("env_config", {}), sort_keys=True)
               for job, m in manifests.items()}
    sweep = Sweep(prepare(raw, configs, copy=False), notes=notes,
                  runs={job: list(m.get("runs", [])) for job, m in manifests.items()})
    if with_maps:
        _attach_maps(sweep, manifests)
    return sweep


def _attach_maps(sweep: Sweep, manifests: dict[str, dict[str, Any]]) -> None:
    """Maps and worlds from the manifests; ``width`` and ``height`` columns on the trials."""
    t = sweep.trials
    label_of = t.groupby(["job", "env_name"])["env"].first().to_dict()  # raw env key -> label
    for job, manifest in manifests.items():
        job_env = manifest.get("job", {}).get("env")
        grids = {map_id: decode_map(entry) for map_id, entry in manifest.get("maps", {}).items()}
        for q in manifest.get("queries", []):
            env = label_of.get((job, q.get("env", job_env)))  # per query: a suite's maps
            if q["map_id"] in grids and env is not None:
                sweep.maps[(env, int(q["scenario_id"]))] = MapView(
                    grids[q["map_id"]], np.asarray(q["start"], float), np.asarray(q["goal"], float))
        for seed, world in manifest.get("worlds", {}).items():
            sweep.worlds[(job, int(seed))] = world
    keys = list(zip(t["env"], t["scenario_id"].astype(int), strict=True))
    t["width"] = [sweep.maps[k].width if k in sweep.maps else np.nan for k in keys]
    t["height"] = [sweep.maps[k].height if k in sweep.maps else np.nan for k in keys]


def robot_times(row: pd.Series, points: np.ndarray, speed: float) -> tuple[np.ndarray, bool]:
    """The travel's vertex times: the recorded ``path_t`` when the trial saved it, else the
    times of constant ``speed`` along the path (False: assumed, waits unknown)."""
    saved = row.get("path_t")
    missing = saved is None or (isinstance(saved, float) and np.isnan(saved))
    if not missing and len(saved) == len(points):
        return np.asarray(saved, float), True
    seg = np.hypot(*np.diff(points, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)]) / speed, False


def centres_at(track: dict[str, Any], ts: np.ndarray) -> np.ndarray:
    """A track's centres at times ``ts`` (NaN while the obstacle is absent)."""
    t = np.asarray(track["t"], float)
    out = np.full((ts.size, 2), np.nan)
    if t.size == 0:
        return out
    inside = (ts >= t[0]) & (ts <= t[-1])
    out[inside, 0] = np.interp(ts[inside], t, np.asarray(track["x"], float))
    out[inside, 1] = np.interp(ts[inside], t, np.asarray(track["y"], float))
    return out


def obstacle_tracks(sweep: Sweep, row: pd.Series, samples: int = 1000) -> list[dict[str, Any]]:
    """The moving obstacles of a dynamic trial, from its job's manifest, each with its track
    over the robot's travel and the moment of closest approach: {"x", "y", "radius", "t",
    "robot", "centre", "clearance", "times_recorded"}. Empty for a static env, a trial
    without a path, or a job whose manifest has no world for the trial's env seed."""
    world = sweep.worlds.get((str(row.get("job")), int(row["env_seed"])))
    if (not world or row.get("path_x") is None
            or not bool(row.get("measured", row.get("success")))):
        return []
    points = np.column_stack([np.asarray(row["path_x"], float), np.asarray(row["path_y"], float)])
    times, recorded = robot_times(row, points, float(world["robot_speed"]))
    ts = np.linspace(0.0, float(times[-1]), samples)
    robot = np.column_stack([np.interp(ts, times, points[:, k]) for k in (0, 1)])
    tracks = []
    for track in world["obstacles"]:
        centres = centres_at(track, ts)
        gap = np.hypot(*(robot - centres).T) - float(track["radius"])
        i = int(np.nanargmin(gap)) if np.any(np.isfinite(gap)) else None
        tracks.append({
            "x": centres[:, 0].tolist(), "y": centres[:, 1].tolist(),
            "radius": float(track["radius"]), "times_recorded": recorded,
            "t": float(ts[i]) if i is not None else None,
            "robot": robot[i].tolist() if i is not None else None,
            "centre": centres[i].tolist() if i is not None else None,
            "clearance": float(gap[i]) if i is not None else None,
        })
    return tracks
