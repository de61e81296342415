"""The standard views of MovingAI runs (the envs whose scenarios carry a bucket, one env per
map): suboptimality and time per difficulty bucket, the ECDF of planning time, and a
GPPC-style summary (the Grid-Based Path Planning Competition's totals: Sturtevant et al.,
"The Grid-Based Path Planning Competition: 2014 Entries and Results", SoCS 2015).

A MovingAI bucket is the scenario's optimal length // 4, so buckets grow with difficulty.
Times are the planning call's wall time (``time_s``). A query's time is the mean over its
trials (one per query unless ``runner.trials`` > 1), so totals do not grow with repetitions.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from pathbench.analysis import stats
from pathbench.analysis.metrics import metric_values
from pathbench.analysis.render import Table
from pathbench.analysis.summary import mean_or_nan
from pathbench.report.figures import _figure, _log_axis, linestyle

ALL_MAPS = "all maps"
AT_OPTIMUM_PCT = 1e-3  # a published length is printed to 6 digits at least: 5e-4 % rounding


def movingai_trials(trials: pd.DataFrame) -> pd.DataFrame:
    """The trials of MovingAI envs: every env whose trials all have a bucket and an optimum."""
    known = trials["bucket"].notna() & trials["optimal_length"].notna()
    envs = known.groupby(trials["env"]).all()
    return trials[trials["env"].isin(envs.index[envs])]


def _gppc_row(g: pd.DataFrame) -> dict[str, object]:
    per_query = g.dropna(subset=["time_s"]).groupby(["env", "scenario_id"])["time_s"].mean()
    sub = stats.clean(metric_values(g, "suboptimality"))
    times = per_query.to_numpy(float) * 1000.0
    return {
        "maps": int(g["env"].nunique()), "queries": int(g.groupby("env")["scenario_id"]
                                                        .nunique().sum()),
        "trials": len(g), "failures": int((~g["success"]).sum()),
        "total_time_s": float(per_query.sum()),
        "time_mean_ms": mean_or_nan(times),
        "time_median_ms": float(np.median(times)) if times.size else math.nan,
        "time_max_ms": float(times.max()) if times.size else math.nan,
        "subopt_mean_%": mean_or_nan(sub),
        "subopt_max_%": float(sub.max()) if sub.size else math.nan,
        "at_optimum_%": (100.0 * float(np.mean(np.abs(sub) <= AT_OPTIMUM_PCT)) if sub.size
                         else math.nan),
    }


def gppc_summary(trials: pd.DataFrame) -> Table | None:
    """Per map and planner, and over all maps (with several): queries, failures, total and
    per-query time, suboptimality. None without MovingAI trials."""
    t = movingai_trials(trials)
    if t.empty:
        return None
    rows = [{"env": env, "planner": planner, **_gppc_row(g)}
            for (env, planner), g in t.groupby(["env", "planner"], sort=True)]
    if t["env"].nunique() > 1:
        rows += [{"env": ALL_MAPS, "planner": planner, **_gppc_row(g)}
                 for planner, g in t.groupby("planner", sort=True)]
    return Table("gppc", "MovingAI summary (GPPC style): time and suboptimality per planner",
                 pd.DataFrame(rows),
                 {"total_time_s": ".4f", "subopt_mean_%": ".3f", "subopt_max_%": ".3f",
                  "at_optimum_%": ".1f"},
                 note=f"A query's time is the mean wall time of its trials' planning calls; "
                      f"total_time_s sums them, time_*_ms are over queries. failures: trials "
                      f"without a valid path (of trials). Suboptimality over the trials that "
                      f"succeeded, against the published octile optimum (below 0: shorter, as "
                      f"an any-angle path can be); at_optimum_%: |suboptimality| at most "
                      f"{AT_OPTIMUM_PCT:g} % (the published lengths' printed precision). "
                      f"'{ALL_MAPS}': every map of the sweep pooled.")


def _bucket_curve(g: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Median and quartiles of a metric (its unit) per bucket, over measured trials."""
    values = metric_values(g, metric)
    if metric == "suboptimality":  # below the published precision: at the optimum
        values = values.where(values.abs() > AT_OPTIMUM_PCT, 0.0)
    by = g.loc[values.index, "bucket"].astype(int).to_numpy()
    grouped = pd.Series(values.to_numpy(float), index=by).groupby(level=0, sort=True)
    return pd.DataFrame({"median": grouped.median(), "q1": grouped.quantile(0.25),
                         "q3": grouped.quantile(0.75)})


def _panel_grid(n: int, width: float, height: float, cols: int) -> tuple[Figure, np.ndarray]:
    cols = min(n, cols)
    rows = math.ceil(n / cols)
    fig = _figure(width * cols, height * rows + 0.4)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes


def bucket_figure(trials: pd.DataFrame, colours: Mapping[str, str]) -> Figure | None:
    """Per map (a row): suboptimality and planning time per bucket, median and IQR band per
    planner. None without MovingAI trials."""
    t = movingai_trials(trials)
    if t.empty:
        return None
    envs = sorted(t["env"].unique())
    fig = _figure(9.0, 2.6 * len(envs) + 0.4)
    axes = np.atleast_2d(fig.subplots(len(envs), 2, squeeze=False))
    for row, env in zip(axes, envs, strict=True):
        ge = t[t["env"] == env]
        for ax, metric, label in ((row[0], "suboptimality", "suboptimality (%)"),
                                  (row[1], "time_s", "planning time (ms)")):
            shown = []
            for planner, g in ge.groupby("planner", sort=True):
                curve = _bucket_curve(g, metric)
                if curve.empty:
                    continue
                ax.plot(curve.index, curve["median"], marker="o", markersize=3,
                        color=colours[planner], linestyle=linestyle(colours, planner),
                        linewidth=1.4, label=planner)
                ax.fill_between(curve.index, curve["q1"], curve["q3"], color=colours[planner],
                                alpha=0.2, linewidth=0)
                shown.append(curve.to_numpy(float).ravel())
            if metric == "time_s" and shown:
                _log_axis(ax, "y", np.concatenate(shown))
            if metric == "suboptimality":  # at least 0-1 %, so ties at 0 read as such
                low, high = ax.get_ylim()
                ax.set_ylim(min(low, -0.05), max(high, 1.0))
            ax.set_xlim(ge["bucket"].min() - 0.5, ge["bucket"].max() + 0.5)
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.set_xlabel("bucket (optimal length // 4)")
            ax.set_ylabel(label)
            ax.set_title(env)
            ax.grid(color="#e0e0e0", linewidth=0.5)
        row[0].legend(loc="upper left")
    fig.suptitle("MovingAI: suboptimality and planning time per bucket (median, IQR band)")
    return fig


def time_ecdf_figure(trials: pd.DataFrame, colours: Mapping[str, str]) -> Figure | None:
    """Per map: the ECDF of planning time per planner, over all its trials (failures keep the
    curve below 1). None without MovingAI trials."""
    t = movingai_trials(trials)
    if t.empty:
        return None
    envs = sorted(t["env"].unique())
    fig, axes = _panel_grid(len(envs), 4.0, 3.0, cols=3)
    for ax, env in zip(axes, envs, strict=False):
        ge = t[t["env"] == env]
        shown = []
        for planner, g in ge.groupby("planner", sort=True):
            v = np.sort(stats.clean(metric_values(g, "time_s")))
            if not v.size:
                continue
            y = np.arange(1, v.size + 1) / len(g)
            ax.step(np.concatenate([[v[0]], v]), np.concatenate([[0.0], y]), where="post",
                    color=colours[planner], linestyle=linestyle(colours, planner),
                    linewidth=1.4, label=f"{planner} ({v.size}/{len(g)})",
                    rasterized=v.size > 1000)
            shown.append(v)
        if shown:
            _log_axis(ax, "x", np.concatenate(shown))
        ax.set_xlabel("planning time (ms)")
        ax.set_ylabel("fraction of trials")
        ax.set_ylim(0, 1.02)
        ax.set_title(env)
        ax.grid(color="#e0e0e0", linewidth=0.5)
        ax.legend(loc="lower right")
    fig.suptitle("MovingAI: planning time, ECDF over trials")
    return fig


def views(trials: pd.DataFrame, colours: Mapping[str, str]
          ) -> list[tuple[str, str, Figure | None]]:
    """The MovingAI figures as (file stem, caption, figure or None)."""
    return [("movingai_buckets", "MovingAI: suboptimality and time per bucket",
             bucket_figure(trials, colours)),
            ("movingai_time_ecdf", "MovingAI: planning time ECDF",
             time_ecdf_figure(trials, colours))]
