"""One trial, as a worker runs it: build (or reuse) env and planner, plan, measure, record.

``run_trial`` never raises: an exception (or a planner's ``sys.exit``) becomes a record with
status ``error``, planning past its time limit one with status ``timeout``; warm-up is
outside the limit. ``peak_rss_mb`` is the process's peak resident memory over the planning
call (pathbench/peak_memory.py). Faults that end or freeze the process, or take more
memory than ``runner.memory_limit_mb``, are the supervised pool's to record
(pathbench/pool.py). On a dynamic env the planner navigates a
world seeded by the trial's env seed (``pathbench.dynamic.navigate``) and the record
judges the path it travelled.
"""

from __future__ import annotations

import json
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timedelta, timezone
from typing import Any

import numpy as np

from pathbench.envs import Environment, build_environment
from pathbench.peak_memory import PeakRSS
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
    config_id: str
    timeout_s: float | None = None
    save_paths: bool = True
    optimal_length: float = math.nan
    optimal_anyangle: float = math.nan
    smooth: str = "none"  # post-process every static plan: none | bspline (pathbench.smoothing)
    label: str = ""  # the config's name for the planner (a tuned variant); "" = the planner's name
    run: int = 0  # which of the job manifest's runs (provenance) this trial belongs to

    @property
    def key(self) -> tuple[str, str, str, int, int, int]:
        """Identity used for resume: (planner label, config_id, env key, scenario_id, trial,
        seed); the env key tells a MovingAI suite's maps apart (their scenario ids repeat)."""
        return (self.label or self.planner, self.config_id, self.env, self.scenario_id,
                self.trial, self.seed)


class TrialTimeout(Exception):
    """Raised inside a trial that ran past its time limit."""


_planners: dict[tuple[type[Planner], str], Planner] = {}


def _planner_for(spec: TrialSpec) -> tuple[Planner, float]:
    """This worker's planner for the spec, built and warmed (JIT) on first use.

    Returns the planner and the warm-up seconds paid now (0 when it was cached)."""
    key = (spec.planner_cls, spec.params_json)
    if key in _planners:
        return _planners[key], 0.0
    planner = spec.planner_cls(**json.loads(spec.params_json))
    t0 = time.perf_counter()
    planner.warmup()
    _planners[key] = planner
    return planner, time.perf_counter() - t0


_memory = PeakRSS()  # the process's peak resident memory over each planning call

_dynamic_warm: list[bool] = []


def _warm_dynamic() -> float:
    """Compile the dynamic world's kernels (following, judging) once per worker; returns seconds."""
    if _dynamic_warm:
        return 0.0
    from pathbench.dynamic.travel import warm_kernels

    t0 = time.perf_counter()
    warm_kernels()
    _dynamic_warm.append(True)
    return time.perf_counter() - t0


_warm_queries: set[tuple[type[Planner], str, str]] = set()


def _warm_key(spec: TrialSpec, query: Any) -> tuple[type[Planner], str, str]:
    return spec.planner_cls, spec.params_json, query.grid.id


def _warm_query(spec: TrialSpec, planner: Planner, query: Any) -> float:
    """Plan the trial's query once, untimed, the first time this worker meets its (planner,
    map): what a first call pays on a new map (workspaces sized to the map, caches, JIT paths
    the tiny warm-up query missed) is never a trial's time. Returns the seconds paid."""
    key = _warm_key(spec, query)
    if key in _warm_queries:
        return 0.0
    t0 = time.perf_counter()
    planner.plan(query.grid, query.start, query.goal, rng=np.random.default_rng(spec.seed))
    _warm_queries.add(key)
    return time.perf_counter() - t0


@contextmanager
def _time_limit(seconds: float | None, what: str = "trial") -> Iterator[None]:
    """Interrupt Python code after ``seconds`` (SIGALRM; main thread of a POSIX process only).

    Native code (a numba kernel) is interrupted when it returns to Python; the supervised
    pool (pathbench/pool.py) kills workers that stay stuck.
    """
    usable = (seconds is not None and seconds > 0 and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def on_alarm(signum: int, frame: Any) -> None:
        raise TrialTimeout(f"{what} exceeded runner.timeout_s = {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


_last_env: list[Any] = [None, None]  # (env JSON, env) of the last trial: a job's trials share it


def _environment(env_json: str) -> Environment:
    """The env of a spec's (canonical) env JSON: the last trial's when it is the same, else
    from ``build_environment`` (whose own cache is bounded)."""
    if _last_env[0] != env_json:
        _last_env[:] = [env_json, build_environment(json.loads(env_json))]
    return _last_env[1]


_EPOCH = datetime(1970, 1, 1, tzinfo=timezone.utc)
_second: list[Any] = [None, ""]  # the last whole second formatted, and its text


def utc_now_iso() -> str:
    """``datetime.now(timezone.utc).isoformat(timespec="milliseconds")``, the same text (the
    clock read in nanoseconds, floored to milliseconds as datetime floors it), with the
    date and time of day formatted once per second."""
    seconds, nanos = divmod(time.time_ns(), 1_000_000_000)
    if seconds != _second[0]:
        _second[:] = [seconds, (_EPOCH + timedelta(seconds=seconds)).isoformat()[:19]]
    return f"{_second[1]}.{nanos // 1_000_000:03d}+00:00"


def base_record(spec: TrialSpec, status: str, error: str = "") -> dict[str, Any]:
    """The identity columns of a trial's record (provenance is in the job's manifest, by
    ``run``)."""
    return {
        "planner": spec.label or spec.planner, "algorithm": spec.planner,
        "planner_params": spec.params_json, "config_id": spec.config_id, "env": spec.env,
        "scenario_id": spec.scenario_id, "trial": spec.trial, "seed": spec.seed,
        "env_seed": spec.env_seed, "status": status, "error": error, "success": False,
        "length": math.inf, "optimal_length": spec.optimal_length,
        "optimal_anyangle": spec.optimal_anyangle, "movement": spec.planner_cls.movement,
        "run": spec.run,
        "started_at": utc_now_iso(),
    }


def _smoothing(spec: TrialSpec) -> bool:
    if spec.smooth not in ("none", "bspline"):
        raise ValueError(f"smooth = {spec.smooth!r} is not allowed; expected 'none' or 'bspline'")
    return spec.smooth == "bspline"


def _smooth(grid: Any, res: PlanResult) -> PlanResult:
    """A plan with its path B-spline smoothed (section 3.5); the result's info says whether."""
    from pathbench.geometry import path_length
    from pathbench.smoothing import smooth_path

    if not res.success:
        return res
    smoothed = smooth_path(grid, res.path)
    res.info["smoothed"] = smoothed.smoothed
    if smoothed.smoothed:
        res.path, res.length = smoothed.path, path_length(smoothed.path)
    else:
        res.info["smooth_reason"] = smoothed.reason
    return res


def _outcome(record: dict[str, Any], spec: TrialSpec, grid: Any, res: PlanResult) -> None:
    from pathbench.metrics import compute_metrics

    record.update(status=res.status, success=bool(res.success), length=float(res.length),
                  movement=res.info.get("movement", record["movement"]),
                  expansions=int(res.expansions), iterations=int(res.iterations),
                  info=_INFO_JSON.encode(res.info))
    if res.convergence is not None:
        record["convergence"] = np.asarray(res.convergence, dtype=float).tolist()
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


# json.dumps(info, default=_json_default, sort_keys=True), without building an encoder per call
_INFO_JSON = json.JSONEncoder(default=_json_default, sort_keys=True)


def _travel_outcome(record: dict[str, Any], spec: TrialSpec, world: Any, query: Any,
                    travel: Any) -> None:
    """Judge a dynamic trial on the path actually travelled (``pathbench.dynamic.judge``).

    ok: reached the goal without a collision; collided: reached it, but hit something on the
    way; no_path: never reached it; invalid: the travel is not a possible motion of the robot.
    ``length`` is the travelled length whenever the robot reached the goal on a valid travel.
    """
    from pathbench.dynamic import judge
    from pathbench.metrics import compute_metrics

    j = judge(world, travel, query.start, query.goal)
    if not travel.reached:
        status, error = "no_path", "the robot did not reach the goal"
    elif not j.valid:
        status, error = "invalid", j.reason
    elif j.collisions:
        status = "collided"
        error = (f"{j.dynamic_collisions} collision(s) with moving obstacles, "
                 f"{j.static_collisions} with blocked cells")
    else:
        status, error = "ok", ""
    arrived = travel.reached and j.valid
    info = dict(travel.info, static_collisions=j.static_collisions,
                dynamic_collisions=j.dynamic_collisions)
    record.update(status=status, error=error, success=status == "ok",
                  length=j.length if arrived else math.inf, travelled_length=j.length,
                  travel_time=j.travel_time, collisions=j.collisions, replans=int(travel.replans),
                  waits=int(travel.waits), travel_f=j.travel_f, travel_f1=j.travel_f1,
                  travel_f2=j.travel_f2, min_clearance_dynamic=j.min_clearance_dynamic,
                  expansions=int(travel.expansions), iterations=int(travel.iterations),
                  info=_INFO_JSON.encode(info))
    if travel.local is not None:
        local_f, local_f1, local_f2 = travel.local.means()
        record.update(local_solves=travel.local.solves,
                      local_first_try_collisions=travel.local.first_try_collisions,
                      local_f=local_f, local_f1=local_f1, local_f2=local_f2)
    if travel.replan_expansions:
        record["expansions_per_replan"] = float(np.mean(travel.replan_expansions))
    if travel.convergence is not None:
        record["convergence"] = np.asarray(travel.convergence, dtype=float).tolist()
    if arrived:
        record.update(compute_metrics(query.grid, travel.points))
        record["suboptimality"] = j.length / spec.optimal_length - 1.0
        record["suboptimality_anyangle"] = j.length / spec.optimal_anyangle - 1.0
    if spec.save_paths:
        record["path_x"] = travel.points[:, 0].tolist()
        record["path_y"] = travel.points[:, 1].tolist()
        record["path_t"] = travel.times.tolist()


def run_trial(spec: TrialSpec, mark: Callable[[str], None] | None = None,
              catch_interrupts: bool = False) -> dict[str, Any]:
    """Run one trial and return its record (never raises, but see ``catch_interrupts``).

    Building the env and planner and the JIT warm-up come first and have no time limit here
    (the supervised pool gives them one of their own); the untimed first plan of a map and
    the timed plan each run under ``spec.timeout_s``. ``mark("warmup")``,
    ``mark("first_plan")`` and ``mark("plan")`` are called as each phase starts (the
    supervised pool times them). A planner that calls
    ``sys.exit`` gets an ``error`` record; so does a KeyboardInterrupt when
    ``catch_interrupts`` (in a worker, where Ctrl-C is ignored and only a planner can raise
    one); otherwise that propagates, so Ctrl-C stops an in-process run.
    """
    mark = mark or (lambda phase: None)
    faults: tuple[type[BaseException], ...] = (Exception, SystemExit)
    if catch_interrupts:
        faults += (KeyboardInterrupt,)
    record = base_record(spec, "error")
    try:
        mark("warmup")
        env = _environment(spec.env_json)
        query = env.queries[spec.query_index]
        record.update(env_kind=env.kind, map_id=query.grid.id, bucket=query.bucket)
        rng = np.random.default_rng(spec.seed)
        world = None
        if env.kind == "dynamic":
            from pathbench.dynamic import build_world

            world = build_world(env.name, query.dynamic, query.grid, query.start, query.goal,
                                spec.env_seed)
        planner, record["compile_s"] = _planner_for(spec)
        if world is not None:
            record["compile_s"] += _warm_dynamic()
        elif _warm_key(spec, query) not in _warm_queries:
            mark("first_plan")
            with _time_limit(spec.timeout_s, "the untimed first plan of this map (warm-up)"):
                record["compile_s"] += _warm_query(spec, planner, query)
        mark("plan")
        with _time_limit(spec.timeout_s):
            _memory.reset()
            t0, c0 = time.perf_counter(), time.thread_time()
            if world is not None:  # planning, sensing and re-planning: the total compute time
                from pathbench.dynamic import navigate

                res = navigate(planner, world, query.start, query.goal, rng,
                               smooth=_smoothing(spec))
            else:
                res = planner.plan(query.grid, query.start, query.goal, rng=rng)
                if _smoothing(spec):
                    res = _smooth(query.grid, res)
            record["time_s"] = time.perf_counter() - t0
            record["cpu_time_s"] = time.thread_time() - c0
            record["peak_rss_mb"] = _memory.peak_mb()
        if world is not None:
            _travel_outcome(record, spec, world, query, res)
            return record
        _outcome(record, spec, query.grid, res)
    except TrialTimeout as exc:
        record.update(status="timeout", error=str(exc))
    except faults as exc:  # a failing trial is recorded, never lost
        record.update(status="error", error=_describe(exc))
    return record


def _describe(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".rstrip(": ")
    if not isinstance(exc, Exception):
        text += " (the planner tried to stop its process)"
    return text
