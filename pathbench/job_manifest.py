"""What a job's manifest holds, built from its env and trial specs (pathbench.manifest).

Everything a figure of the job needs is put here once, so ``pathbench-report`` draws from
saved data only: each map (packed bits), each query's env key, start, goal and optima, and for a
dynamic env the obstacle tracks of every trial's world (exact piecewise-linear
breakpoints, by env seed).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from pathbench import provenance
from pathbench.errors import PathbenchError
from pathbench.manifest import (
    encode_map,
    read_identity,
    same_env,
    write_identity,
    write_manifest,
)
from pathbench.optima import configured_status
from pathbench.results import MANIFEST_FILE
from pathbench.runner import JobTrials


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


def _worlds(job: JobTrials) -> dict[str, Any]:
    from pathbench.dynamic import build_world

    worlds: dict[str, Any] = {}
    env = job.env
    for q, seeds in zip(env.queries, job.env_seeds, strict=True):
        for seed in seeds.tolist():
            if str(seed) in worlds:
                continue
            world = build_world(env.name, q.dynamic, q.grid, q.start, q.goal, seed)
            worlds[str(seed)] = {"robot_speed": world.robot_speed,
                                 "sensor_range": world.sensor_range,
                                 "max_time": world.max_time,
                                 "obstacles": obstacle_tracks(world)}
    return worlds


def job_manifest(job: JobTrials, env_cfg: Mapping[str, Any],
                 config: Mapping[str, Any]) -> dict[str, Any]:
    """The manifest of a job (all of one planner config on one env)."""
    env = job.env
    maps = {q.grid.id: encode_map(q.grid.occupancy) for q in env.queries}
    optima = job.references()
    queries = [{"scenario_id": int(q.scenario_id), "map_id": q.grid.id,
                "env": job.env_keys[i],
                "start": [float(v) for v in q.start], "goal": [float(v) for v in q.goal],
                "bucket": None if q.bucket is None else int(q.bucket),
                "optimal_length": optima[i][0], "optimal_anyangle": optima[i][1],
                "anyangle_status": configured_status(q.grid, config)}
               for i, q in enumerate(env.queries)]
    return {
        "job": {"planner": job.label, "algorithm": job.planner_cls.name,
                "config_id": job.config_id, "env_digest": job.env_digest,
                "env": job.env_key, "env_name": env.name,
                "env_kind": env.kind, "env_source": str(env_cfg.get("source", ""))},
        "planner_params": job.params_json, "env_config": dict(env_cfg),
        "config": dict(config), "maps": maps, "queries": queries,
        "worlds": _worlds(job) if env.kind == "dynamic" else {},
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
                       job: JobTrials) -> None:
    """Write the manifest (and identity) of ``job`` into ``out_dir``, or check that the folder
    holds the same configuration (a job folder holds one configuration; a resume adds runs
    to it). The check reads only the small identity file, and builds nothing."""
    if not (out_dir / MANIFEST_FILE).exists():
        manifest = job_manifest(job, env_cfg, config)
        write_manifest(out_dir, manifest)
        write_identity(out_dir, manifest["job"])
        return
    old = read_identity(out_dir)
    if old["config_id"] != job.config_id:
        raise JobFolderError(f"{out_dir / MANIFEST_FILE} describes configuration "
                             f"{old['config_id']} ({old['planner']} on {old['env']}), not "
                             f"{job.config_id} ({job.label} on {job.env_key}): "
                             f"use another output folder")
    if not same_env(old, job.env_digest):
        raise JobFolderError(f"{out_dir}: its trials ran on other maps or queries than "
                             f"{job.label} on {job.env_key} has now (same config: a map or "
                             f"scenario file changed since?): use another output folder")
