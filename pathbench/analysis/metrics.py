"""Every metric declared once: its column, unit, direction, which trials count, how a failure
counts. Tables, figures, statistics and tuning objectives all read metrics through here.

Which trials count (``measured``): successes, and on a dynamic env also the travels that
reached the goal after a collision (the paper reports those; their collisions are counted
apart). Statistics are over measured trials, with the success rate beside them, so a failure
never disappears. An *objective* (pathbench-tune) must rank every trial, so there a failure
counts by the metric's ``failure`` rule:

* ``optimum_multiple``: ``failure_factor`` x the scenario's octile optimum (length);
* ``constant``: ``failure_factor - 1`` (suboptimality: what that length would give);
* ``time_limit``: the runner's time limit (infinite without one) for a trial with no time;
* ``zero``: 0 (success).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

FAILURE_RULES = ("optimum_multiple", "constant", "time_limit", "zero", "none")


@dataclass(frozen=True)
class Metric:
    """One metric: record ``column`` x ``scale`` is its value in ``unit``; ``direction`` says
    which way is better; ``failure`` how a failed trial counts in an objective."""

    name: str
    column: str
    label: str
    unit: str = ""
    scale: float = 1.0
    direction: str = "lower"
    failure: str = "none"
    fmt: str = ".3f"

    @property
    def title(self) -> str:
        return f"{self.label} ({self.unit})" if self.unit else self.label


METRICS: dict[str, Metric] = {m.name: m for m in (
    Metric("length", "length", "Length", "cells", failure="optimum_multiple"),
    Metric("suboptimality", "suboptimality", "Suboptimality", "%", 100.0, failure="constant",
           fmt=".2f"),
    Metric("suboptimality_anyangle", "suboptimality_anyangle", "Suboptimality (any-angle)", "%",
           100.0, failure="constant", fmt=".2f"),
    Metric("time_s", "time_s", "Time", "ms", 1000.0, failure="time_limit"),
    Metric("cpu_time_s", "cpu_time_s", "CPU time", "ms", 1000.0, failure="time_limit"),
    Metric("peak_rss_mb", "peak_rss_mb", "Peak memory (worker resident set)", "MiB", fmt=".1f"),
    Metric("expansions", "expansions", "Expansions", fmt=".1f"),
    Metric("iterations", "iterations", "Iterations", fmt=".1f"),
    Metric("expansions_per_replan", "expansions_per_replan", "Expansions per re-plan",
           fmt=".1f"),
    Metric("local_f", "local_f", "Local f (eq 9, the local planner's objective)", fmt=".3f"),
    Metric("travel_f", "travel_f", "Travel f (eqs 9-11 on the whole travelled path)",
           fmt=".3f"),
    Metric("collisions", "collisions", "Collisions", fmt=".2f"),
    Metric("success", "success", "Success", "%", 100.0, "higher", failure="zero", fmt=".1f"),
)}
# what the report compares planners on, when recorded
COMPARED = ("length", "time_s", "cpu_time_s", "local_f", "travel_f", "collisions")


def metric(name: str) -> Metric:
    """The metric called ``name``; ValueError listing the known ones otherwise."""
    try:
        return METRICS[name]
    except KeyError:
        raise ValueError(f"unknown metric {name!r}; expected one of "
                         f"{', '.join(METRICS)}") from None


def measured(trials: pd.DataFrame) -> pd.Series:
    """Which trials a metric's statistics count (module docstring)."""
    success = trials["success"].fillna(False).astype(bool)
    return success | (trials["status"].astype(str) == "collided")


def has_values(trials: pd.DataFrame, column: str) -> bool:
    """True when ``column`` exists and holds at least one non-missing value."""
    return column in trials and bool(trials[column].notna().any())


def metric_values(trials: pd.DataFrame, name: str) -> pd.Series:
    """A metric over the measured trials of ``trials`` (their index), in the metric's unit."""
    m = metric(name)
    ok = trials[measured(trials)]
    if m.column not in ok:
        return pd.Series(dtype=float)
    return pd.to_numeric(ok[m.column], errors="coerce").astype(float) * m.scale



def objective_values(trials: pd.DataFrame, name: str, failure_factor: float,
                     time_limit_s: float | None) -> np.ndarray:
    """A metric over *every* trial in the record's units, failures counted by its rule."""
    m = metric(name)
    if m.failure == "none":
        raise ValueError(f"metric {name!r} has no rule for failed trials, so it cannot be an "
                         f"objective; use one of "
                         f"{', '.join(k for k, v in METRICS.items() if v.failure != 'none')}")
    ok = trials["success"].fillna(False).astype(bool).to_numpy()
    if m.failure == "zero":
        return ok.astype(float)
    raw = pd.to_numeric(trials[m.column], errors="coerce").to_numpy(float)
    if m.failure == "optimum_multiple":
        fallback = failure_factor * pd.to_numeric(trials["optimal_length"]).to_numpy(float)
        return np.where(ok, raw, fallback)
    if m.failure == "constant":
        return np.where(ok, raw, failure_factor - 1.0)
    limit = time_limit_s if time_limit_s else math.inf
    return np.where(np.isfinite(raw), raw, limit)
