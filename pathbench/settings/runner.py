"""The ``runner:`` block (conf/runner/*.yaml): how a job runs its trials (pathbench/runner.py)."""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pathbench.errors import ConfigError, MissingExtraError
from pathbench.optima import ANYANGLE_MAX_CELLS
from pathbench.settings import checks

BACKENDS = ("local", "sequential", "dask")  # local: supervised worker processes (pool.py)
TIMING_MODES = ("shared", "isolated")  # pathbench/app.py: isolated = timed jobs one at a time
KEYS = ("trials", "n_jobs", "backend", "scheduler", "timeout_s", "warmup_timeout_s", "save_paths",
        "anyangle_reference", "progress", "memory_limit_mb", "timing", "anyangle_max_cells")
RENAMED = {"max_memory_gb": "memory_limit_mb"}  # old key -> the key that replaced it


@dataclass(frozen=True)
class RunnerSettings:
    """A checked ``runner:`` block."""

    trials: int
    n_jobs: int | str  # an integer >= 1, -1 (every core) or "auto"
    backend: str
    scheduler: str | None
    timeout_s: float | None  # None: no limit
    warmup_timeout_s: float | None  # a worker's warm-up (env, planner, JIT); None: no limit
    save_paths: bool
    anyangle_reference: bool
    progress: bool
    memory_limit_mb: float | None  # the most one process may hold (MiB); None: no limit
    timing: str
    anyangle_max_cells: int  # any-angle optimum only on maps of at most this many cells


def _n_jobs(value: Any) -> int | str:
    if value == "auto" or (isinstance(value, int) and not isinstance(value, bool)
                           and (value >= 1 or value == -1)):
        return value
    raise checks.bad("runner.n_jobs", value, "'auto', an integer >= 1, or -1 for every core")


def _timeout(value: Any, key: str = "runner.timeout_s") -> float | None:
    if value is None:
        return None
    ok = isinstance(value, int | float) and not isinstance(value, bool) and 0 < value < float("inf")
    if not ok:
        raise checks.bad(key, value,
                         "a number of seconds > 0, or null for no limit")
    return float(value)


def _scheduler(backend: str, value: Any) -> str | None:
    missing = value in (None, "", "???")
    if backend != "dask":
        if not missing and not isinstance(value, str):
            raise checks.bad("runner.scheduler", value, "a dask scheduler address or null")
        return None if missing else value
    if importlib.util.find_spec("distributed") is None:
        raise MissingExtraError("runner.backend = 'dask'", "dask", "distributed")
    if missing:
        raise ConfigError("runner.scheduler is required with runner.backend = 'dask' "
                          "(runner=dask); expected the address of a running dask scheduler, "
                          "e.g. runner.scheduler=tcp://HOST:8786")
    if not isinstance(value, str) or "://" not in value:
        raise checks.bad("runner.scheduler", value,
                         "a dask scheduler address such as tcp://HOST:8786")
    return value


def _memory_limit(value: Any) -> float | None:
    if value is None:
        return None
    return checks.number("runner.memory_limit_mb", value, low=0.0, low_open=True, unit=" of MiB")


def _refuse_renamed(block: Mapping[str, Any]) -> None:
    """A renamed key set to anything (conf/runner/local.yaml keeps it null) is an error
    naming the key that replaced it."""
    for old, new in RENAMED.items():
        if block.get(old) is not None:
            raise ConfigError(
                f"runner.{old} = {block[old]!r}: this setting was replaced by runner.{new} "
                f"(MiB, the most any one process of the job may hold: a worker over it "
                f"during a trial is ended and the trial recorded as status memory); set "
                f"runner.{new} instead, e.g. runner.{new}=8192")


def check_runner(block: Mapping[str, Any]) -> RunnerSettings:
    """The ``runner:`` block, every key checked; unknown keys are an error."""
    _refuse_renamed(block)
    checks.known_keys("runner", {k: v for k, v in block.items() if k not in RENAMED}, KEYS)
    backend = checks.choice("runner.backend", block.get("backend", "local"), BACKENDS)
    return RunnerSettings(
        trials=checks.integer("runner.trials", block.get("trials"), low=1),
        n_jobs=_n_jobs(block.get("n_jobs", "auto")),
        backend=backend,
        scheduler=_scheduler(backend, block.get("scheduler")),
        timeout_s=_timeout(block.get("timeout_s")),
        warmup_timeout_s=_timeout(block.get("warmup_timeout_s", 600.0), "runner.warmup_timeout_s"),
        save_paths=checks.boolean("runner.save_paths", block.get("save_paths", True)),
        anyangle_reference=checks.boolean("runner.anyangle_reference",
                                          block.get("anyangle_reference", True)),
        progress=checks.boolean("runner.progress", block.get("progress", True)),
        memory_limit_mb=_memory_limit(block.get("memory_limit_mb", 8192)),
        timing=checks.choice("runner.timing", block.get("timing", "shared"), TIMING_MODES),
        anyangle_max_cells=checks.integer("runner.anyangle_max_cells",
                                          block.get("anyangle_max_cells", ANYANGLE_MAX_CELLS),
                                          low=0),
    )


def inner_jobs(requested: Any, concurrent_jobs: int) -> int:
    """Trial workers for one job (``runner.n_jobs``): ``auto`` shares the cores among the jobs
    running at once, -1 takes every core."""
    cores = os.cpu_count() or 1
    if requested in (None, "auto"):
        return max(1, cores // max(1, concurrent_jobs))
    n = int(requested)
    return cores if n == -1 else max(1, n)
