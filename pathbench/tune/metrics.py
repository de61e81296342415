"""What a study optimises: one metric per planner trial, aggregated over all of them.

Failures always count; none is dropped:

* ``length``: a failed trial (no path, invalid, error, timeout, crash) counts as
  ``failure_factor`` x the scenario's octile optimum (default 3: longer than any path
  a working configuration returns), so a configuration cannot look good by failing.
* ``suboptimality`` / ``suboptimality_anyangle``: length / optimum - 1, a failure counts
  as ``failure_factor - 1``.
* ``time_s``: planning time; a trial with no measured time (error, timeout, crash)
  counts as the runner's time limit (infinite without one).
* ``success``: 1 for a success, 0 otherwise; its mean is the success rate (maximise it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

METRICS = ("length", "suboptimality", "suboptimality_anyangle", "time_s", "success")
AGGREGATES: dict[str, Callable[[np.ndarray], float]] = {
    "mean": np.mean, "median": np.median, "max": np.max, "min": np.min}
DIRECTIONS = ("minimize", "maximize")


@dataclass(frozen=True)
class Objective:
    """One objective of a study: ``aggregate`` of ``metric`` over trials, to ``direction``."""

    metric: str
    aggregate: str = "mean"
    direction: str = "minimize"

    @property
    def label(self) -> str:
        return f"{self.aggregate}_{self.metric}"


def per_trial(records: Sequence[Mapping[str, Any]], metric: str, failure_factor: float,
              time_limit_s: float | None) -> np.ndarray:
    """The metric of each trial record, failures replaced as the module docstring says."""
    out = np.empty(len(records))
    for i, rec in enumerate(records):
        ok = bool(rec.get("success", False))
        if metric == "success":
            out[i] = 1.0 if ok else 0.0
        elif metric == "length":
            out[i] = rec["length"] if ok else failure_factor * rec["optimal_length"]
        elif metric in ("suboptimality", "suboptimality_anyangle"):
            ref = rec["optimal_length" if metric == "suboptimality" else "optimal_anyangle"]
            out[i] = rec["length"] / ref - 1.0 if ok else failure_factor - 1.0
        elif metric == "time_s":
            t = rec.get("time_s")
            missing = t is None or not math.isfinite(t)
            out[i] = (time_limit_s if time_limit_s else math.inf) if missing else t
        else:
            raise ValueError(f"unknown metric {metric!r}; expected one of {', '.join(METRICS)}")
    return out


def objective_value(records: Sequence[Mapping[str, Any]], objective: Objective,
                    failure_factor: float, time_limit_s: float | None) -> float:
    """The aggregated value of one objective over ``records``."""
    values = per_trial(records, objective.metric, failure_factor, time_limit_s)
    return float(AGGREGATES[objective.aggregate](values))


def summary(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Success rate, mean and std of the successes' lengths, mean time, failures by status."""
    ok = [r for r in records if r.get("success")]
    times = [r["time_s"] for r in records
             if r.get("time_s") is not None and math.isfinite(r["time_s"])]
    statuses: dict[str, int] = {}
    for r in records:
        if r["status"] != "ok":
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    return {"trials": len(records), "success_rate": len(ok) / len(records) if records else math.nan,
            "mean_length": float(np.mean([r["length"] for r in ok])) if ok else math.nan,
            "std_length": float(np.std([r["length"] for r in ok], ddof=1)) if len(ok) > 1
            else math.nan,
            "mean_time_s": float(np.mean(times)) if times else math.nan, "failures": statuses}
