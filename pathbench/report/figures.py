"""The report's figures (matplotlib, Agg): paths over maps, convergence, box plots, ECDFs, scaling.

One colour per planner in every figure (:func:`palette`). Maps are drawn in pathbench's
frame: x to the right, y down, origin at the top-left corner of cell (0, 0). Files are
reproducible: SVGs carry no date and a fixed hash salt, PNGs no software stamp.
"""

from __future__ import annotations

import contextlib
import math
import textwrap
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from pathbench import plot
from pathbench.analysis import stats
from pathbench.analysis.metrics import metric_values
from pathbench.analysis.sweep import MapView

# Fixed colours for the planners pathbench ships (baseline light, its improvement dark).
PLANNER_COLOURS: dict[str, str] = {
    "astar": "#1f77b4", "dijkstra": "#6baed6", "bidirectional_astar": "#17becf",
    "sync_bidir_astar": "#0b6e79", "jps": "#8c564b", "theta_star": "#9467bd",
    "lazy_theta_star": "#c09ad8", "aco": "#f5a142", "aco_improved": "#d95f02",
    "pio": "#7fc97f", "pio_improved": "#1b7837", "hybrid": "#d62728", "astar_replan": "#7f7f7f",
}
# Colours for any other planner (plugins, variants), handed out in sorted order.
EXTRA_COLOURS = ("#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#1b9e77", "#7570b3", "#bcbd22",
                 "#f781bf", "#4d4d4d", "#b2182b", "#2166ac", "#35978f")
# Figures stay O(1) in the number of trials: each path panel draws at most PATHS_DRAWN paths
# (plus the bold median one), each box plot at most POINTS_DRAWN points per planner, chosen
# by a sample seeded from REPORT_SEED so that reports stay byte-identical; statistics (boxes,
# medians, ECDFs) always use every trial. Dense layers are rasterised in SVG and PDF.
PATHS_DRAWN = 50
POINTS_DRAWN = 1000
REPORT_SEED = 0
RC = {"svg.hashsalt": "pathbench", "svg.fonttype": "path", "font.size": 9,
      "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8}


def palette(planners: Iterable[str]) -> dict[str, str]:
    """Planner -> colour: a known planner's fixed colour, else the next extra one (sorted)."""
    names = sorted(set(planners))
    out = {p: PLANNER_COLOURS[p] for p in names if p in PLANNER_COLOURS}
    extra = [c for c in EXTRA_COLOURS if c not in out.values()]
    for i, p in enumerate(p for p in names if p not in out):
        out[p] = extra[i % len(extra)]
    return out


LINESTYLES = ("-", "--", "-.", ":")


def linestyle(colours: Mapping[str, str], planner: str) -> str:
    """A line style per planner (by its place in the palette), so coinciding curves stay visible."""
    return LINESTYLES[sorted(colours).index(planner) % len(LINESTYLES)]


def save(fig: Figure, directory: Path, name: str) -> list[Path]:
    """Write ``name``.png, .svg and .pdf, reproducibly; returns the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    png, svg, pdf = (directory / f"{name}.{ext}" for ext in ("png", "svg", "pdf"))
    with style():
        fig.savefig(png, dpi=150, metadata={"Software": None})
        fig.savefig(svg, metadata={"Date": None})
        fig.savefig(pdf, metadata={"CreationDate": None, "ModDate": None, "Producer": None})
    return [png, svg, pdf]


def style() -> contextlib.AbstractContextManager:
    """The report's matplotlib settings; build and save figures inside it."""
    return matplotlib.rc_context(RC)


def _figure(width: float, height: float) -> Figure:
    return Figure(figsize=(width, height), layout="constrained")


def _log_axis(ax, which: str, values: np.ndarray | None = None) -> None:
    """Log scale on axis ``which`` (x or y), ticks at 1, 2, 5 x 10^k with plain labels (no
    mathtext); a linear axis instead when ``values`` span less than a factor of 20."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    v = None if values is None else values[np.isfinite(values) & (values > 0)]
    if v is not None and (v.size == 0 or v.max() < 20 * v.min()):
        return
    decades = math.log10(v.max() / v.min()) if v is not None else 3.0
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0) if decades < 2.5 else (1.0,)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def draw_map(ax, view: MapView) -> None:
    """The grid (blocked cells dark) in pathbench's frame, with start (S) and goal (G)."""
    w = view.width
    plot.map(view.occupancy, ax)
    ax.plot(*view.start, marker="o", markersize=7, color="#2ca02c", markeredgecolor="black",
            linestyle="none", zorder=5)
    ax.plot(*view.goal, marker="*", markersize=11, color="#e31a1c", markeredgecolor="black",
            linestyle="none", zorder=5)
    for text, p in (("S", view.start), ("G", view.goal)):  # label inside the map, off its edge
        offset = (-11 if p[0] > w - 2.5 else 4, -11 if p[1] < 2.5 else 4)
        ax.annotate(text, p, xytext=offset, textcoords="offset points", fontsize=8,
                    fontweight="bold")


def drawn_sample(n: int, cap: int) -> np.ndarray:
    """Sorted positions of the rows to draw out of ``n``: all when ``n <= cap``, else ``cap``
    of them, sampled without replacement from a generator seeded with REPORT_SEED."""
    if n <= cap:
        return np.arange(n)
    return np.sort(np.random.default_rng(REPORT_SEED).choice(n, cap, replace=False))


def _median_trial(g: pd.DataFrame) -> pd.Series:
    """The measured trial of median length (the lower median; ties by trial order)."""
    ok = g[g["measured"]].sort_values(["length", "trial", "env_seed"], kind="stable")
    return ok.iloc[(len(ok) - 1) // 2]


def _draw_obstacles(ax, tracks: list[dict], near: float = 2.0, labelled: int = 3) -> None:
    """Obstacle tracks (dashed) from ``sweep.obstacle_tracks``; each disc that came within
    ``near`` cells of the robot at that moment; the robot (X) and the gap at the ``labelled``
    closest approaches."""
    from matplotlib.patches import Circle

    close = sorted((tr for tr in tracks if tr["clearance"] is not None and tr["clearance"] <= near),
                   key=lambda tr: tr["clearance"])
    for tr in tracks:
        ax.plot(tr["x"], tr["y"], color="#1f78b4", linewidth=1.0, linestyle="--", zorder=3)
    for tr in close:
        ax.add_patch(Circle(tr["centre"], tr["radius"], facecolor="#a6cee3", edgecolor="#1f78b4",
                            alpha=0.6, zorder=3))
    for i, tr in enumerate(close[:labelled]):
        ax.plot(*tr["robot"], marker="X", markersize=7, color="#e31a1c", markeredgecolor="black",
                linestyle="none", zorder=6)
        ax.annotate(f"t={tr['t']:.1f}, gap {tr['clearance']:.2f}", tr["robot"],
                    xytext=(6, -12 if i % 2 == 0 else 6),
                    textcoords="offset points", fontsize=7, color="#b2182b", zorder=7,
                    bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "alpha": 0.85,
                          "linewidth": 0})


def paths_figure(trials: pd.DataFrame, view: MapView, colours: Mapping[str, str],
                 title: str, planners: list[str] | None = None,
                 tracks: Callable[[pd.Series], list[dict]] | None = None,
                 caption: str = "") -> Figure:
    """One panel per planner: the successful paths thin (at most PATHS_DRAWN of them, a seeded
    sample, said in the title), the median-length one bold, and (``tracks``: trial ->
    obstacle tracks) the moving obstacles of that trial."""
    planners = sorted(trials["planner"].unique()) if planners is None else planners
    n = len(planners)
    cols = min(n, 4)
    rows = math.ceil(n / cols)
    aspect = view.height / view.width
    fig = _figure(3.0 * cols, (3.0 * aspect + 0.45) * rows + (0.7 if caption else 0.35))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    for ax, planner in zip(axes, planners, strict=False):  # spare axes are hidden
        g = trials[trials["planner"] == planner]
        draw_map(ax, view)
        colour = colours[planner]
        ok = g[g["measured"] & g["path_x"].notna()]
        drawn = ok.iloc[drawn_sample(len(ok), PATHS_DRAWN)]
        for x, y in zip(drawn["path_x"], drawn["path_y"], strict=True):
            plot.path(np.column_stack([x, y]), ax, color=colour, linewidth=0.8, alpha=0.35,
                      rasterized=True)
        label = f"{planner}\n{int(g['success'].sum())}/{len(g)} solved"
        collided = int((g["status"] == "collided").sum())
        if len(ok):
            best = _median_trial(ok)
            plot.path(np.column_stack([best["path_x"], best["path_y"]]), ax, color=colour,
                      linewidth=2.0, zorder=4)
            label += f", median length {best['length']:.3f}"
            if tracks is not None:
                _draw_obstacles(ax, tracks(best))
            if len(drawn) < len(ok):
                label += f"\n{len(drawn)} of {len(ok)} trials drawn"
        elif g["measured"].any():
            label += " (paths not saved)"
        if collided:
            label += f"\n{collided} reached the goal after a collision"
        ax.set_title(label)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(title)
    if caption:
        fig.supxlabel(textwrap.fill(caption, width=int(15 * 3.0 * cols)), fontsize=8)
    return fig


def padded_curves(curves: list[np.ndarray]) -> np.ndarray:
    """Curves of best-so-far values as rows, shorter ones extended by their last value
    (non-finite values NaN; an empty curve a row of NaN); one pass over all values at once."""
    lengths = np.fromiter((len(c) for c in curves), dtype=np.int64, count=len(curves))
    flat = np.concatenate([np.asarray(c, float) for c in curves]) if lengths.sum() else np.empty(0)
    flat = np.where(np.isfinite(flat), flat, np.nan)
    inside = np.arange(int(lengths.max(initial=0)))[None, :] < lengths[:, None]
    last = np.full(len(curves), np.nan)
    last[lengths > 0] = flat[np.cumsum(lengths)[lengths > 0] - 1]
    out = np.repeat(last[:, None], inside.shape[1], axis=1)
    out[inside] = flat  # row-major: each row's values in order, as concatenated
    return out


def convergence_figure(trials: pd.DataFrame, colours: Mapping[str, str],
                       title: str) -> Figure | None:
    """Median and interquartile band of the best cost per iteration, per planner (None without
    data). The cost is the length on a static env, the local planner's f on a dynamic one.

    With several scenarios each curve is divided by its scenario's octile optimum.
    """
    t = trials[["planner", "scenario_id", "optimal_length", "env_kind", "convergence"]]
    with_curve = t[t["convergence"].map(lambda c: c is not None and len(c) > 0)]
    if with_curve.empty:
        return None
    relative = (with_curve["scenario_id"].nunique() > 1
                and with_curve["optimal_length"].notna().all())
    fig = _figure(5.5, 3.6)
    ax = fig.subplots()
    shown = []
    for planner, g in with_curve.groupby("planner", sort=True):
        scale = g["optimal_length"].to_numpy(float) if relative else np.ones(len(g))
        curves = padded_curves(list(g["convergence"])) / scale[:, None]
        it = np.arange(1, curves.shape[1] + 1)
        quartiles = np.nanpercentile if np.isnan(curves).any() else np.percentile  # same
        with np.errstate(all="ignore"):  # values; the NaN-aware one is slower by far
            q1, median, q3 = quartiles(curves, [25, 50, 75], axis=0)
        ax.plot(it, median, color=colours[planner], linewidth=1.8,
                linestyle=linestyle(colours, planner), label=f"{planner} (n={len(g)})")
        ax.fill_between(it, q1, q3, color=colours[planner], alpha=0.25, linewidth=0)
        shown.append(np.concatenate([median, q1, q3]))
    _log_axis(ax, "y", np.concatenate(shown))  # penalties can lift early values by decades
    ax.set_xlabel("iteration")
    dynamic = str(with_curve["env_kind"].iloc[0]) == "dynamic"
    ax.set_ylabel("best f of the local plans so far" if dynamic else
                  "best length / octile optimum" if relative else "best length so far")
    ax.grid(color="#e0e0e0", linewidth=0.5)
    ax.legend(loc="upper right")
    ax.set_title(title)
    return fig


def boxplot_figure(trials: pd.DataFrame, colours: Mapping[str, str], title: str) -> Figure:
    """Box plots per planner of length (or suboptimality, with several scenarios), time and f;
    the boxes from every trial, the points a seeded sample of at most POINTS_DRAWN."""
    planners = sorted(trials["planner"].unique())
    relative = trials["scenario_id"].nunique() > 1 and trials["optimal_length"].notna().all()
    panels = [("length", "length / octile optimum - 1 (%)" if relative else "length")]
    panels.append(("cpu_time_s", "CPU time of the planning call (ms)"))
    if "local_f" in trials and trials["local_f"].notna().any():
        panels.append(("local_f", "local f (eq 9, the local planner's objective)"))
    fig = _figure(3.6 * len(panels), 1.2 + 0.35 * len(planners))
    axes = np.atleast_1d(fig.subplots(1, len(panels), sharey=True))
    rng = np.random.default_rng(REPORT_SEED)  # jitter of the points: fixed
    sampled = False
    for ax, (metric, label) in zip(axes, panels, strict=True):
        data = []
        for planner in planners:
            g = trials[trials["planner"] == planner]
            v = metric_values(g, metric)
            if relative and metric == "length":
                v = (v / g.loc[v.index, "optimal_length"] - 1.0) * 100.0
            data.append(stats.clean(v))
        positions = np.arange(1, len(planners) + 1)
        boxes = ax.boxplot([d if d.size else [np.nan] for d in data], positions=positions,
                           orientation="horizontal", widths=0.6, patch_artist=True,
                           showfliers=False, medianprops={"color": "black"})
        for patch, planner in zip(boxes["boxes"], planners, strict=True):
            patch.set_facecolor(colours[planner])
            patch.set_alpha(0.6)
        for pos, d in zip(positions, data, strict=True):
            drawn = d[drawn_sample(d.size, POINTS_DRAWN)]
            sampled |= drawn.size < d.size
            if drawn.size:
                ax.scatter(drawn, pos + rng.uniform(-0.18, 0.18, drawn.size), s=6,
                           color="black", alpha=0.6, zorder=3, linewidths=0, rasterized=True)
        if metric in ("cpu_time_s", "local_f"):  # log scale when they span a factor > 20
            _log_axis(ax, "x", np.concatenate(data))
        ax.set_xlabel(label)
        ax.grid(axis="x", color="#e0e0e0", linewidth=0.5)
    axes[0].set_yticks(np.arange(1, len(planners) + 1),
                       [f"{p} ({int(trials.loc[trials['planner'] == p, 'measured'].sum())}/"
                        f"{int((trials['planner'] == p).sum())})" for p in planners])
    axes[0].invert_yaxis()
    fig.suptitle(title + (f"\npoints: {POINTS_DRAWN} sampled trials per planner where it ran "
                          f"more; boxes from all" if sampled else ""))
    return fig


def ecdf_figure(trials: pd.DataFrame, colours: Mapping[str, str], title: str) -> Figure | None:
    """ECDF of suboptimality against the octile optimum per planner (failures keep it below 1)."""
    t = trials[trials["optimal_length"].notna()]
    if t.empty:
        return None
    fig = _figure(5.5, 3.6)
    ax = fig.subplots()
    for planner, g in t.groupby("planner", sort=True):
        v = np.sort(stats.clean(metric_values(g, "length") / g["optimal_length"] - 1.0) * 100.0)
        if not v.size:
            continue
        y = np.arange(1, v.size + 1) / len(g)
        ax.step(np.concatenate([[v[0]], v]), np.concatenate([[0.0], y]), where="post",
                color=colours[planner], linewidth=1.6, linestyle=linestyle(colours, planner),
                label=f"{planner} ({v.size}/{len(g)})", rasterized=v.size > POINTS_DRAWN)
    ax.set_xlabel("length / octile optimum - 1 (%)")
    ax.set_ylabel("fraction of trials")
    ax.set_ylim(0, 1.02)
    ax.grid(color="#e0e0e0", linewidth=0.5)
    ax.legend(loc="lower right")
    ax.set_title(title)
    return fig


def time_vs_size_figure(trials: pd.DataFrame, colours: Mapping[str, str]) -> Figure | None:
    """Median planning time against map cells (W x H) per planner, over the envs a sweep ran at
    several sizes (e.g. a generator env with ``env.params.width=32,64,128``); else None."""
    if "width" not in trials:
        return None
    t = trials[trials["success"] & trials["width"].notna() & (trials["env_kind"] == "static")]
    t = t.assign(cells=t["width"] * t["height"], time_ms=t["time_s"] * 1000.0)
    varied = t.groupby("env_name")["cells"].nunique()  # an env run at several sizes
    t = t[t["env_name"].isin(varied.index[varied > 1])]
    if t.empty:
        return None
    fig = _figure(5.5, 3.8)
    ax = fig.subplots()
    for planner, g in t.groupby("planner", sort=True):
        med = g.groupby("cells", sort=True)["time_ms"].median()
        drawn = g.iloc[drawn_sample(len(g), POINTS_DRAWN)]
        ax.scatter(drawn["cells"], drawn["time_ms"], s=5, color=colours[planner], alpha=0.3,
                   linewidths=0, rasterized=True)
        ax.plot(med.index, med.to_numpy(), marker="o", markersize=3, color=colours[planner],
                linewidth=1.4, linestyle=linestyle(colours, planner), label=planner)
    _log_axis(ax, "x", t["cells"].to_numpy(float))
    _log_axis(ax, "y", t["time_ms"].to_numpy(float))
    ax.set_xlabel("map cells (width x height)")
    ax.set_ylabel("planning time (ms)")
    ax.grid(color="#e0e0e0", linewidth=0.5, which="both")
    ax.legend(loc="upper left")
    ax.set_title("Planning time against map size (medians; points: a sample of trials)")
    return fig
