"""One trial, as a worker runs it: build (or reuse) env and planner, plan, measure, record.

``run_trial`` never raises: an exception becomes a record with status ``error``, a trial
past its time limit one with status ``timeout``.
"""

from __future__ import annotations

import json
import math
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from pathbench import provenance
from pathbench.envs import build_environment
from pathbench.planners.base import Planner, PlanResult


@dataclass(frozen=True)
class TrialSpec:
    """Everything a worker needs to run one trial; small and picklable."""

    planner: str
    planner_cls: type[Planner]
    params_json: str
    env: str
    env_json: str
    query_index: int
    scenario_id: int
    trial: int
    seed: int
    env_seed: int
    config_hash: str
    timeout_s: float | None = None
    save_paths: bool = True
    optimal_length: float = math.nan
    optimal_anyangle: float = math.nan
    inflight_dir: str | None = None  # where the worker notes what it is running (crash detection)

    @property
    def key(self) -> tuple[str, int, int, int]:
        """Identity used for resume: (config_hash, scenario_id, trial, seed)."""
        return self.config_hash, self.scenario_id, self.trial, self.seed


class TrialTimeout(Exception):
    """Raised inside a trial that ran past its time limit."""


_planners: dict[tuple[type[Planner], str], Planner] = {}


def _planner_for(spec: TrialSpec) -> tuple[Planner, float]:
    """This worker's planner for the spec, built and warmed (JIT) on first use; returns warm-up seconds."""
    key = (spec.planner_cls, spec.params_json)
    if key in _planners:
        return _planners[key], 0.0
    planner = spec.planner_cls(**json.loads(spec.params_json))
    t0 = time.perf_counter()
    planner.warmup()
    _planners[key] = planner
    return planner, time.perf_counter() - t0


@contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    """Interrupt Python code after ``seconds`` (SIGALRM; main thread of a POSIX process only).

    Native code (a numba kernel) is interrupted when it returns to Python; the runner's
    watchdog ends workers that stay stuck.
    """
    usable = (seconds is not None and seconds > 0 and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def on_alarm(signum: int, frame: Any) -> None:
        raise TrialTimeout(f"trial exceeded runner.timeout_s = {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextmanager
def _inflight(spec: TrialSpec) -> Iterator[Callable[[], None]]:
    """Note in a file named after this process which trial it runs, so a crash can be pinned on it.

    Yields a function that restarts the clock the runner's watchdog reads.
    """
    if spec.inflight_dir is None:
        yield lambda: None
        return
    marker = Path(spec.inflight_dir) / str(os.getpid())

    def note() -> None:
        marker.write_text(json.dumps({"key": list(spec.key), "started": time.time()}))

    note()
    try:
        yield note
    finally:
        marker.unlink(missing_ok=True)


def base_record(spec: TrialSpec, status: str, error: str = "") -> dict[str, Any]:
    """The identity and provenance columns of a trial's record."""
    return {
        "planner": spec.planner, "planner_params": spec.params_json, "env": spec.env,
        "scenario_id": spec.scenario_id, "trial": spec.trial, "seed": spec.seed,
        "env_seed": spec.env_seed, "status": status, "error": error, "success": False,
        "length": math.inf, "optimal_length": spec.optimal_length,
        "optimal_anyangle": spec.optimal_anyangle, "movement": spec.planner_cls.movement,
        "config_hash": spec.config_hash, "pathbench_version": provenance.versions().get("pathbench", ""),
        "versions": provenance.versions_json(), "git_rev": provenance.git_rev(),
        "host": provenance.host(), "cpu": provenance.cpu(),
        "started_at": datetime.now(timezone.utc).isoformat(timespec="milliseconds"),
    }


def _outcome(record: dict[str, Any], spec: TrialSpec, grid: Any, res: PlanResult) -> None:
    from pathbench.metrics import compute_metrics

    record.update(status=res.status, success=bool(res.success), length=float(res.length),
                  expansions=int(res.expansions), iterations=int(res.iterations),
                  info=json.dumps(res.info, default=_json_default, sort_keys=True))
    if res.convergence is not None:
        record["convergence"] = [float(v) for v in np.asarray(res.convergence)]
    if res.success:
        record.update(compute_metrics(grid, res.path))
        record["suboptimality"] = res.length / spec.optimal_length - 1.0
        record["suboptimality_anyangle"] = res.length / spec.optimal_anyangle - 1.0
        if spec.save_paths:
            record["path_x"] = res.path[:, 0].tolist()
            record["path_y"] = res.path[:, 1].tolist()


def _json_default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def run_trial(spec: TrialSpec) -> dict[str, Any]:
    """Run one trial and return its record (never raises)."""
    record = base_record(spec, "error")
    try:
        env = build_environment(json.loads(spec.env_json))
        query = env.queries[spec.query_index]
        record.update(env_kind=env.kind, map_id=query.grid.id, bucket=query.bucket)
        rng = np.random.default_rng(spec.seed)
        with _inflight(spec) as restart_clock:
            with _time_limit(spec.timeout_s):  # warm-up has a limit of its own
                planner, record["compile_s"] = _planner_for(spec)
            restart_clock()
            with _time_limit(spec.timeout_s):
                t0 = time.perf_counter()
                res = planner.plan(query.grid, query.start, query.goal, rng=rng)
                record["time_s"] = time.perf_counter() - t0
        _outcome(record, spec, query.grid, res)
    except TrialTimeout as exc:
        record.update(status="timeout", error=str(exc))
    except Exception as exc:  # a failing trial is recorded, never lost
        record.update(status="error", error=f"{type(exc).__name__}: {exc}")
    return record
