"""The one summary of a sweep: a row per env x planner, used by the end-of-run table, the
report and pathbench-tune alike, so the same trials give the same numbers everywhere.

Statistics are over measured trials (``analysis.metrics``); success_% counts only
successes; failures are listed by status, so no trial is dropped silently. Times are the
planning call's, warm-up excluded: median and interquartile range, wall and CPU.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pathbench.analysis import stats
from pathbench.analysis.identity import COLUMNS as COLUMNS_PREPARED
from pathbench.analysis.metrics import has_values, metric_values
from pathbench.analysis.render import Table

DYNAMIC_EXTRAS = ("local_f", "local_f1", "local_f2", "travel_f", "collisions", "replans",
                  "waits", "min_clearance_dynamic")
SHORT = ["env", "planner", "trials", "success_%", "mean", "std", "median", "time_median_ms",
         "time_iqr_ms", "cpu_median_ms", "failures"]  # what the end-of-run table prints
# the trial columns a summary reads, prepare's included: the end-of-run table loads only
# these (a third of a trial's columns; at 1M trials 1.66 GB peak was the whole table's)
COLUMNS = (*COLUMNS_PREPARED, "length", "suboptimality", "suboptimality_anyangle", "time_s",
           "cpu_time_s", "expansions", "iterations", *DYNAMIC_EXTRAS, "local_solves",
           "local_first_try_collisions")


def mean_or_nan(a: np.ndarray) -> float:
    """The mean, NaN for no values."""
    return float(np.mean(a)) if a.size else float("nan")


def _median_iqr(a: np.ndarray) -> tuple[float, float]:
    if not a.size:
        return float("nan"), float("nan")
    q1, q2, q3 = np.percentile(a, [25, 50, 75])
    return float(q2), float(q3 - q1)


def best_hits(ok: pd.DataFrame) -> int:
    """Measured trials whose length equals the planner's best on that scenario (to 1e-9)."""
    hits = 0
    for _, g in ok.groupby("scenario_id", sort=True):
        lengths = g["length"].to_numpy(float)
        hits += int(np.isclose(lengths, lengths.min(), rtol=1e-9, atol=0.0).sum())
    return hits


def failure_counts(g: pd.DataFrame) -> str:
    """``status n`` for every status but ok, or ``none``."""
    counts = g.loc[g["status"] != "ok", "status"].astype(str).value_counts().sort_index()
    return ", ".join(f"{s} {n}" for s, n in counts.items()) or "none"


def summary_row(g: pd.DataFrame, extras: tuple[str, ...] = ()) -> dict[str, object]:
    """The summary's statistics of one group of prepared trials (see :func:`summary`)."""
    ok = g[g["measured"]]
    length = stats.clean(metric_values(g, "length"))
    low, high = stats.mean_ci(length)
    t_med, t_iqr = _median_iqr(stats.clean(metric_values(g, "time_s")))
    c_med, c_iqr = _median_iqr(stats.clean(metric_values(g, "cpu_time_s")))
    row: dict[str, object] = {
        "trials": len(g),
        "success_%": 100.0 * int(g["success"].sum()) / len(g) if len(g) else float("nan"),
        "mean": mean_or_nan(length), "ci95_low": low, "ci95_high": high,
        "std": float(np.std(length, ddof=1)) if length.size > 1 else float("nan"),
        "median": float(np.median(length)) if length.size else float("nan"),
        "best": float(length.min()) if length.size else float("nan"),
        "worst": float(length.max()) if length.size else float("nan"),
        "at_best": best_hits(ok),
        "subopt_%": mean_or_nan(stats.clean(metric_values(g, "suboptimality"))),
        "subopt_anyangle_%": mean_or_nan(stats.clean(metric_values(g, "suboptimality_anyangle"))),
        "time_median_ms": t_med, "time_iqr_ms": t_iqr,
        "cpu_median_ms": c_med, "cpu_iqr_ms": c_iqr,
        "expansions": mean_or_nan(stats.clean(metric_values(g, "expansions"))),
        "iterations": mean_or_nan(stats.clean(metric_values(g, "iterations"))),
    }
    for column in extras:
        row[column] = mean_or_nan(stats.clean(pd.to_numeric(ok[column], errors="coerce")))
    if has_values(g, "local_solves"):
        solves = pd.to_numeric(g["local_solves"], errors="coerce").sum()
        collided = pd.to_numeric(g["local_first_try_collisions"], errors="coerce").sum()
        row["first_try_collision_%"] = 100.0 * collided / solves if solves else float("nan")
    row["failures"] = failure_counts(g)
    return row


def summary(trials: pd.DataFrame) -> Table:
    """One row per env x planner of a prepared trials table (``analysis.identity.prepare``)."""
    extras = tuple(c for c in DYNAMIC_EXTRAS if has_values(trials, c))
    rows = [{"env": env, "planner": planner, **summary_row(g, extras)}
            for (env, planner), g in trials.groupby(["env", "planner"], sort=True)]
    formats = {"success_%": ".1f", "subopt_%": ".2f", "subopt_anyangle_%": ".2f",
               "time_median_ms": ".3f", "time_iqr_ms": ".3f", "cpu_median_ms": ".3f",
               "cpu_iqr_ms": ".3f", "expansions": ".1f", "iterations": ".1f",
               "collisions": ".2f", "replans": ".2f", "waits": ".2f",
               "min_clearance_dynamic": ".3f", "local_f": ".3f", "local_f1": ".3f",
               "local_f2": ".3f", "travel_f": ".3f", "first_try_collision_%": ".1f"}
    return Table("summary", "Summary per env and planner", pd.DataFrame(rows), formats,
                 note="Statistics over measured trials: successes, and on dynamic envs also "
                      "travels that reached the goal after a collision (success_% counts "
                      "only collision-free arrivals). mean, ci95 (95% interval of the mean: "
                      f"seeded BCa bootstrap, normal theory above {stats.NORMAL_ABOVE} trials), "
                      "std, median, best, worst: path length. at_best "
                      "counts trials at the planner's own best length on their scenario; "
                      "subopt_% is the mean excess over the octile optimum, "
                      "subopt_anyangle_% over the exact any-angle optimum. Times are the "
                      "planning call's (warm-up excluded): median and IQR, wall and CPU, "
                      "in ms. Dynamic envs: local_f (f1, f2) is the local planner's own objective "
                      "(eq 9) on its first try of each re-plan, averaged per trial; travel_f "
                      "is eqs 9-11 on the whole travelled path, mostly its length; "
                      "first_try_collision_% counts first local paths that could not be "
                      "used (before the window was widened).")


def short(table: Table) -> Table:
    """The end-of-run view of the summary: the same numbers, fewer columns."""
    columns = [c for c in SHORT if c in table.frame]
    return Table(table.name, table.title, table.frame[columns], table.formats, table.note)
