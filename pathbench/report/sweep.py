"""A saved sweep, ready to report: its trials, labelled, and the maps they ran on.

Reads only what a sweep wrote: every job's trials.parquet (``results.load_sweep``) and
its resolved_config.yaml, from which the env is rebuilt (``envs.build_environment``) to
draw paths over maps. When one planner (or env) name ran with several configurations,
each gets its own label, e.g. ``aco[beta=1.0]``, so no two configurations are pooled.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pathbench.grid import Grid
from pathbench.results import load_sweep

CONFIG_FILE = "resolved_config.yaml"
SORT_KEY = ["env", "planner", "scenario_id", "trial", "env_seed", "seed"]


@dataclass(frozen=True, eq=False)
class MapView:
    """The map, start and goal of one scenario, for drawing."""

    grid: Grid
    start: np.ndarray
    goal: np.ndarray


@dataclass(eq=False)
class Sweep:
    """Labelled trials (sorted), maps by (env label, scenario_id), and notes on what is missing."""

    trials: pd.DataFrame
    maps: dict[tuple[str, int], MapView] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def _flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = json.dumps(v, sort_keys=True) if isinstance(v, (list, tuple)) else v
    return out


def variant_labels(name: str, configs: list[Mapping[str, Any]]) -> list[str]:
    """``name`` for each config when all are equal, else ``name[k=v, ...]`` over differing keys."""
    flat = [_flatten(c) for c in configs]
    keys = sorted({k for f in flat for k in f})
    differing = [k for k in keys if len({repr(f.get(k)) for f in flat}) > 1]
    if not differing:
        return [name] * len(configs)
    return [f"{name}[{', '.join(f'{k}={f.get(k)}' for k in differing)}]" for f in flat]


def _read_env_config(path: Path) -> dict[str, Any] | None:
    from omegaconf import OmegaConf

    if not path.is_file():
        return None
    cfg = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
    env = cfg.get("env") if isinstance(cfg, dict) else None
    return env if isinstance(env, dict) else None


def _label_column(trials: pd.DataFrame, name_col: str, config_col: str,
                  unknown: str | None = None) -> pd.Series:
    """Per row, the name, or the variant label when the name ran with several configs.

    Rows whose config is ``unknown`` keep the plain name.
    """
    labels = pd.Series(trials[name_col].astype(str).to_numpy(), index=trials.index, dtype=object)
    for name, g in trials.groupby(name_col, sort=True):
        g = g[g[config_col] != unknown]
        distinct = sorted(set(g[config_col]))
        if len(distinct) > 1:
            labels_of = variant_labels(str(name), [json.loads(c) for c in distinct])
            named = dict(zip(distinct, labels_of, strict=True))
            labels[g.index] = g[config_col].map(named)
    return labels


def prepare(trials: pd.DataFrame, env_configs: Mapping[str, str] | None = None) -> pd.DataFrame:
    """Labelled, sorted copy of a trials table.

    ``env`` and ``planner`` become labels (variants named), the raw names kept in
    ``env_name`` / ``planner_name``; ``env_config`` holds each job's env config (JSON), when
    known; ``measured`` marks the trials whose metrics count (successes, and on dynamic envs
    travels that reached the goal with collisions: the paper reports those too).
    """
    t = trials.copy()
    t["env_name"] = t["env"].astype(str)
    t["planner_name"] = t["planner"].astype(str)
    jobs = t["job"].astype(str) if "job" in t else pd.Series("", index=t.index)
    known = dict(env_configs or {})
    t["env_config"] = [known.get(j, "{}") for j in jobs]
    t["planner_params"] = t["planner_params"].fillna("{}").astype(str)
    t["env"] = _label_column(t, "env_name", "env_config", unknown="{}")
    t["planner"] = _label_column(t, "planner_name", "planner_params")
    t["env_kind"] = t["env_kind"].astype(object).where(t["env_kind"].notna(), None)
    kinds = t.groupby("env")["env_kind"].agg(lambda s: next((k for k in s if k), "static"))
    t["env_kind"] = t["env"].map(kinds)
    t["success"] = t["success"].fillna(False).astype(bool)
    # measured: a travel that reached the goal but collided still has a length and an f
    t["measured"] = t["success"] | (t["status"].astype(str) == "collided")
    return t.sort_values(SORT_KEY, kind="stable").reset_index(drop=True)


def _maps_for(env_label: str, cfg: dict[str, Any],
              notes: list[str]) -> dict[tuple[str, int], MapView]:
    from pathbench.envs import build_environment

    try:
        env = build_environment(cfg)
    except Exception as exc:  # an old sweep whose map files moved: report without its maps
        notes.append(f"env {env_label}: its maps could not be rebuilt from {CONFIG_FILE} "
                     f"({type(exc).__name__}: {exc}); path figures and map sizes are left out")
        return {}
    return {(env_label, int(q.scenario_id)): MapView(q.grid, np.asarray(q.start, float),
                                                     np.asarray(q.goal, float))
            for q in env.queries}


def load(directory: str | Path, with_maps: bool = True) -> Sweep:
    """A sweep folder as a :class:`Sweep`; FileNotFoundError (naming it) when it holds no trials."""
    root = Path(directory)
    if not root.is_dir():
        raise FileNotFoundError(f"{root} is not a folder: expected a pathbench sweep or run folder")
    raw = load_sweep(root)
    configs: dict[str, str] = {}
    notes: list[str] = []
    for job in sorted(raw["job"].astype(str).unique()):
        cfg = _read_env_config(root / job / CONFIG_FILE)
        if cfg is None:
            notes.append(f"job {job}: no {CONFIG_FILE}; its maps are not drawn")
        else:
            configs[job] = json.dumps(cfg, sort_keys=True)
    trials = prepare(raw, configs)
    sweep = Sweep(trials, notes=notes)
    if with_maps:
        attach_maps(sweep)
    return sweep


def attach_maps(sweep: Sweep) -> None:
    """Rebuild each env's maps from its config; add ``width`` and ``height`` columns."""
    t = sweep.trials
    for (label, cfg_json), _ in t.groupby(["env", "env_config"], sort=True):
        cfg = json.loads(cfg_json)
        if cfg:
            sweep.maps.update(_maps_for(str(label), cfg, sweep.notes))
    keys = list(zip(t["env"], t["scenario_id"].astype(int), strict=True))
    t["width"] = [sweep.maps[k].grid.width if k in sweep.maps else np.nan for k in keys]
    t["height"] = [sweep.maps[k].grid.height if k in sweep.maps else np.nan for k in keys]


def _robot_times(row: pd.Series, points: np.ndarray, speed: float) -> tuple[np.ndarray, bool]:
    """The travel's vertex times: the recorded ``path_t`` when the trial saved it, else the
    times of constant ``speed`` along the path (False: assumed, waits unknown)."""
    saved = row.get("path_t")
    missing = saved is None or (isinstance(saved, float) and np.isnan(saved))
    if not missing and len(saved) == len(points):
        return np.asarray(saved, float), True
    seg = np.hypot(*np.diff(points, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)]) / speed, False


class WorldMismatch(RuntimeError):
    """The world rebuilt from a trial's config does not give the trial's recorded measures."""


def _check_world(world: Any, row: pd.Series, points: np.ndarray, times: np.ndarray,
                 view: MapView) -> None:
    """Judge the saved travel in the rebuilt world; its least clearance must be the recorded one."""
    from pathbench.dynamic import Travel, judge

    recorded = row.get("min_clearance_dynamic")
    if recorded is None or pd.isna(recorded) or not np.isfinite(recorded):
        return
    again = judge(world, Travel(points, times, True), view.start, view.goal).min_clearance_dynamic
    if not abs(again - float(recorded)) <= 1e-6 * max(1.0, abs(float(recorded))):
        raise WorldMismatch(f"trial {int(row['trial'])} of {row['planner']}: the saved path has "
                            f"least clearance {again:.4f} in the rebuilt world, the record says "
                            f"{float(recorded):.4f} (did the dynamic-world code change since "
                            f"the sweep?)")


def obstacle_tracks(row: pd.Series, view: MapView, samples: int = 1000) -> list[dict[str, Any]]:
    """The moving obstacles of a dynamic trial, rebuilt from its env config and env seed
    (``pathbench.dynamic.build_world``), each with its track over the robot's travel and the
    moment of closest approach: {"x", "y", "radius", "t", "robot", "centre", "clearance",
    "times_recorded"}. Empty for a static env or a trial without a path. Raises WorldMismatch
    when the rebuilt world does not reproduce the trial's recorded least clearance."""
    cfg = json.loads(str(row.get("env_config") or "{}"))
    block = cfg.get("dynamic")
    if not block or row.get("path_x") is None or not bool(row.get("measured", row.get("success"))):
        return []
    from pathbench.dynamic import build_world

    world = build_world(str(cfg.get("name")), block, view.grid, view.start, view.goal,
                        int(row["env_seed"]))
    points = np.column_stack([np.asarray(row["path_x"], float), np.asarray(row["path_y"], float)])
    times, recorded = _robot_times(row, points, world.robot_speed)
    if recorded:
        _check_world(world, row, points, times, view)
    ts = np.linspace(0.0, float(times[-1]), samples)
    robot = np.column_stack([np.interp(ts, times, points[:, k]) for k in (0, 1)])
    centres = np.stack([world.positions(float(t)) for t in ts], axis=1)  # K x samples x 2
    tracks = []
    for k, obstacle in enumerate(world.obstacles):
        gap = np.hypot(*(robot - centres[k]).T) - obstacle.radius
        i = int(np.nanargmin(gap)) if np.any(np.isfinite(gap)) else None
        tracks.append({
            "x": centres[k, :, 0].tolist(), "y": centres[k, :, 1].tolist(),
            "radius": float(obstacle.radius), "times_recorded": recorded,
            "t": float(ts[i]) if i is not None else None,
            "robot": robot[i].tolist() if i is not None else None,
            "centre": centres[k, i].tolist() if i is not None else None,
            "clearance": float(gap[i]) if i is not None else None,
        })
    return tracks
