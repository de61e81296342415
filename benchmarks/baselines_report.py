"""The tables and figure of docs/baselines.md, from sweep folders (on demand, not a test).

    python benchmarks/baselines_report.py --dynamic SWEEP --anytime SWEEP [SWEEP ...] \\
        --figure docs/figures/baselines_convergence.png

``--dynamic``: a sweep of dstar_lite, lpa_star, astar_replan, hybrid on the dynamic envs;
per env and planner: success, collisions, travelled length, re-plans, expansions per
re-plan and in all, planning time (wall and CPU, median of the trials' navigate calls).

``--anytime``: sweeps of the OMPL planners and theta_star (any env); per env and planner:
success, the final length over the exact any-angle optimum (median, IQR), time, and the
anytime planners' best length over the optimum after 0.05, 0.1, 0.25, 0.5 and 1 s (median
over the trials, from ``convergence`` and ``info['convergence_time_s']``, read at the slice
that ends then; a trial with no path yet counts as infinite). ``--figure`` draws those
curves, one panel per env, the other planners (Theta*, RRT-Connect) and the optimum (1.0)
as horizontal lines.
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd

from pathbench.results import load_sweep

CHECKPOINTS = (0.05, 0.1, 0.25, 0.5, 1.0)


def _q(values: pd.Series, fmt: str = ".3f") -> str:
    v = pd.to_numeric(values, errors="coerce").dropna()
    if v.empty:
        return "-"
    lo, mid, hi = np.percentile(v, [25, 50, 75])
    return f"{mid:{fmt}} [{lo:{fmt}}, {hi:{fmt}}]"


def dynamic_table(trials: pd.DataFrame) -> str:
    rows = ["| env | planner | trials | reached without collision | collisions (mean) | "
            "travelled length (median [IQR]) | re-plans (mean) | expansions per re-plan "
            "(mean) | expansions (mean) | time ms (median) | CPU ms (median) |",
            "|---|---|--:|--:|--:|---|--:|--:|--:|--:|--:|"]
    for (env, planner), g in trials.groupby(["env", "planner"]):
        per_replan = pd.to_numeric(g["expansions_per_replan"], errors="coerce")
        rows.append(
            f"| {env} | {planner} | {len(g)} | {int(g['success'].sum())} | "
            f"{g['collisions'].astype(float).mean():.2f} | {_q(g['travelled_length'], '.2f')} | "
            f"{g['replans'].astype(float).mean():.1f} | "
            f"{per_replan.mean() if per_replan.notna().any() else float('nan'):.1f} | "
            f"{g['expansions'].astype(float).mean():.0f} | {1000 * g['time_s'].median():.1f} | "
            f"{1000 * g['cpu_time_s'].median():.1f} |")
    return "\n".join(rows)


SLACK_S = 0.025  # a slice's solve call returns a little after its deadline


def _best_at(conv: list[float], times: list[float], t: float) -> float:
    """The best length recorded by the slice ending at time t (inf before the first)."""
    best = np.inf
    for c, s in zip(conv, times, strict=True):
        if s <= t + SLACK_S:
            best = min(best, c)
    return best


def _ratios_at(g: pd.DataFrame, t: float) -> np.ndarray:
    out = []
    for conv, info, opt in zip(g["convergence"], g["info"], g["optimal_anyangle"], strict=True):
        times = json.loads(info).get("convergence_time_s")
        if conv is None or times is None:
            return np.array([])
        out.append(_best_at(list(conv), times, t) / opt)
    return np.array(out)


def anytime_table(trials: pd.DataFrame) -> str:
    head = " | ".join(f"at {t:g} s" for t in CHECKPOINTS)
    rows = [f"| env | planner | trials | success | length / any-angle optimum (median [IQR]) | "
            f"time ms (median) | CPU ms (median) | {head} |",
            "|---|---|--:|--:|---|--:|--:|" + "--:|" * len(CHECKPOINTS)]
    for (env, planner), g in trials.groupby(["env", "planner"]):
        ok = g[g["success"]]
        ratio = ok["length"] / ok["optimal_anyangle"]
        cells = []
        for t in CHECKPOINTS:
            r = _ratios_at(g, t)
            cells.append("-" if not len(r) else f"{np.median(r):.3f}")
        rows.append(f"| {env} | {planner} | {len(g)} | {len(ok)} | {_q(ratio, '.3f')} | "
                    f"{1000 * g['time_s'].median():.1f} | {1000 * g['cpu_time_s'].median():.1f} | "
                    + " | ".join(cells) + " |")
    return "\n".join(rows)


def figure(trials: pd.DataFrame, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted(trials["planner"].unique())

    def colour(planner: str) -> str:
        return f"C{names.index(planner) % 10}"

    envs = sorted(trials["env"].unique())
    fig, axes = plt.subplots(1, len(envs), figsize=(4.2 * len(envs), 3.6), squeeze=False)
    grid = np.linspace(0.01, 1.0, 100)
    for ax, env in zip(axes[0], envs, strict=True):
        of_env = trials[trials["env"] == env]
        for planner, g in of_env.groupby("planner"):
            if g["convergence"].isna().all():
                ok = g[g["success"]]
                level = float(np.median(ok["length"] / ok["optimal_anyangle"]))
                ax.axhline(level, ls="--", lw=1, color=colour(planner),
                           label=f"{planner} ({level:.3f})")
                continue
            curve = [np.median(_ratios_at(g, t)) for t in grid]
            ax.plot(grid, curve, label=planner, color=colour(planner))
        ax.axhline(1.0, lw=0.8, color="grey", label="any-angle optimum")
        ax.set(title=env, xlabel="time (s)", ylabel="length / any-angle optimum",
               xscale="log", ylim=(0.99, 1.25))
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dynamic", help="sweep folder of the dynamic baselines")
    ap.add_argument("--anytime", nargs="*", default=[], help="sweep folders of OMPL + theta_star")
    ap.add_argument("--figure", help="write the convergence figure here")
    args = ap.parse_args()
    if args.dynamic:
        print(dynamic_table(load_sweep(args.dynamic)))
        print()
    if args.anytime:
        trials = pd.concat([load_sweep(s) for s in args.anytime], ignore_index=True)
        print(anytime_table(trials))
        if args.figure:
            figure(trials, args.figure)


if __name__ == "__main__":
    main()
