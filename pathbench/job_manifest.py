"""What a job's manifest holds, built from its env and trial specs (pathbench.manifest).

Everything a figure of the job needs is put here once, so ``pathbench-report`` draws from
saved data only: each map (packed bits), each query's env key, start, goal and optima, and for a
dynamic env the obstacle tracks of every trial's world (exact piecewise-linear
breakpoints, by env seed).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from pathbench import provenance
from pathbench.envs import Environment, build_environment
from pathbench.errors import PathbenchError
from pathbench.manifest import encode_map, read_manifest, write_manifest
from pathbench.optima import configured_status
from pathbench.results import MANIFEST_FILE
from pathbench.trial import TrialSpec


class JobFolderError(PathbenchError, ValueError):
    """A job folder holds another configuration than the job about to run in it."""


def obstacle_tracks(world: Any) -> list[dict[str, Any]]:
    """Each obstacle of a dynamic world as {radius, threat, t, x, y}: its centre at every
    turn from its appearance until it leaves or the world's ``max_time`` (linear between)."""
    from pathbench.kernels import dynamic_obstacles as kd

    tracks = []
    for k, obstacle in enumerate(world.obstacles):
        row = world.table[k]
        t_end = min(float(obstacle.t_off), float(world.max_time))
        t = max(0.0, float(obstacle.t_on))
        times: list[float] = []
        if t >= t_end:  # never present before the world ends
            tracks.append({"radius": float(obstacle.radius), "threat": float(obstacle.threat),
                           "t": [], "x": [], "y": []})
            continue
        while t < t_end and len(times) < 100_000:
            times.append(t)
            t = float(kd.next_turn(row, t))
        times.append(t_end)
        points = np.array([kd.position(row, s) for s in times], dtype=float).reshape(-1, 2)
        tracks.append({"radius": float(obstacle.radius), "threat": float(obstacle.threat),
                       "t": times, "x": points[:, 0].tolist(), "y": points[:, 1].tolist()})
    return tracks


def _worlds(env: Environment, specs: Sequence[TrialSpec]) -> dict[str, Any]:
    from pathbench.dynamic import build_world

    worlds: dict[str, Any] = {}
    for spec in specs:
        if str(spec.env_seed) in worlds:
            continue
        q = env.queries[spec.query_index]
        world = build_world(env.name, q.dynamic, q.grid, q.start, q.goal, spec.env_seed)
        worlds[str(spec.env_seed)] = {"robot_speed": world.robot_speed,
                                      "sensor_range": world.sensor_range,
                                      "max_time": world.max_time,
                                      "obstacles": obstacle_tracks(world)}
    return worlds


def job_manifest(env: Environment, env_cfg: Mapping[str, Any], config: Mapping[str, Any],
                 specs: Sequence[TrialSpec]) -> dict[str, Any]:
    """The manifest of a job that runs ``specs`` (all of one planner config on one env)."""
    first = specs[0]
    maps = {q.grid.id: encode_map(q.grid.occupancy) for q in env.queries}
    optima = {s.query_index: (s.optimal_length, s.optimal_anyangle) for s in specs}
    env_of = {s.query_index: s.env for s in specs}  # a MovingAI suite: one env key per map
    queries = [{"scenario_id": int(q.scenario_id), "map_id": q.grid.id,
                "env": env_of.get(i, first.env),
                "start": [float(v) for v in q.start], "goal": [float(v) for v in q.goal],
                "bucket": None if q.bucket is None else int(q.bucket),
                "optimal_length": optima.get(i, (None, None))[0],
                "optimal_anyangle": optima.get(i, (None, None))[1],
                "anyangle_status": configured_status(q.grid, config)}
               for i, q in enumerate(env.queries)]
    return {
        "job": {"planner": first.label or first.planner, "algorithm": first.planner,
                "config_id": first.config_id, "env": first.env, "env_name": env.name,
                "env_kind": env.kind, "env_source": str(env_cfg.get("source", ""))},
        "planner_params": first.params_json, "env_config": dict(env_cfg),
        "config": dict(config), "maps": maps, "queries": queries,
        "worlds": _worlds(env, specs) if env.kind == "dynamic" else {},
        "runs": [],
    }


def run_provenance(timing: str, workers: int) -> dict[str, Any]:
    """Where and how one run of a job measured its trials."""
    return {"started_at": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "pathbench_version": provenance.versions().get("pathbench", ""),
            "versions": provenance.versions(), "git_rev": provenance.git_rev(),
            "host": provenance.host(), "cpu": provenance.cpu(), "pid": os.getpid(),
            "timing": timing, "workers": workers}


def write_job_manifest(out_dir: Path, env_cfg: Mapping[str, Any], config: Mapping[str, Any],
                       specs: Sequence[TrialSpec]) -> None:
    """Write the manifest of the job that runs ``specs`` into ``out_dir``, or check that the
    one there describes the same configuration (a job folder holds one configuration; a
    resume adds runs to it)."""
    manifest = job_manifest(build_environment(env_cfg), env_cfg, config, specs)
    if not (out_dir / MANIFEST_FILE).exists():
        write_manifest(out_dir, manifest)
        return
    old = read_manifest(out_dir)
    if old["job"]["config_id"] != manifest["job"]["config_id"]:
        raise JobFolderError(f"{out_dir / MANIFEST_FILE} describes configuration "
                             f"{old['job']['config_id']} ({old['job']['planner']} on "
                             f"{old['job']['env']}), not {manifest['job']['config_id']}: "
                             f"use another output folder")
