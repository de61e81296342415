"""The report's tables, built from a prepared trials table (``analysis.identity.prepare``).

Every statistic is over a planner's *successful* trials (on a dynamic env also the travels
that reached the goal but collided, as the paper reports them; their collisions are counted
apart); the success rate stands next to it, and failures have a table of their own, so no
planner is dropped. Rows are sorted
(env, planner, ...), so the same trials give the same tables.

How two planners are compared on an env depends on how its trials pair up:

- a dynamic env: trial t of every planner meets the same world (the same ``env_seed``),
  so the unit is (scenario, trial), paired;
- a static env with several scenarios: the unit is the scenario (a planner's mean over
  its trials there), paired by scenario; repeated trials of one query are not independent units;
- a static env with one scenario: the trials differ only in the planners' own seeds, so
  they are independent samples, compared unpaired.

Paired units: Wilcoxon signed-rank; unpaired: Mann-Whitney U; Holm's correction over all
pairs of planners within each (env, metric); Vargha-Delaney A12 (for paired units, over the
pairs: P(a_i > b_i) + P(a_i = b_i) / 2).

95% confidence intervals of a mean, a difference of means and a relative change of means:
the BCa bootstrap (9999 resamples from a fixed seed, so the same trials give the same
interval) while a sample has at most 5000 values; above that, the normal-theory interval,
estimate +- 1.96 standard errors (for a relative change the delta-method standard error),
whose coverage of the mean is 95% to within simulation error at that size even for
strongly skewed values (tests/test_report_ci.py checks both on data with a known mean).
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import combinations

import numpy as np
import pandas as pd

from pathbench.analysis import stats
from pathbench.analysis.metrics import COMPARED, METRICS, has_values, metric_values
from pathbench.analysis.render import Table
from pathbench.analysis.summary import best_hits, mean_or_nan
from pathbench.analysis.verdict import change_verdict, count_verdict
from pathbench.report import paper_values
from pathbench.results import STATUSES

ALPHA = 0.05
KEY = ("scenario_id", "trial", "env_seed")  # one trial of the paper's layout
PAIRED_TRIAL = "paired (scenario, trial)"
PAIRED_SCENARIO = "paired (scenario)"
UNPAIRED = "unpaired"


def metrics_for(g: pd.DataFrame) -> list[str]:
    """The metrics an env's trials can be compared on (those recorded)."""
    ok = g[g["measured"]]
    return [m for m in COMPARED if has_values(ok, METRICS[m].column)]


def design_of(g: pd.DataFrame) -> str:
    """How an env's trials pair up across planners (module docstring)."""
    if str(g["env_kind"].iloc[0]) == "dynamic":
        return PAIRED_TRIAL
    return PAIRED_SCENARIO if g["scenario_id"].nunique() > 1 else UNPAIRED


def _units(g: pd.DataFrame, metric: str, design: str) -> pd.Series:
    """One planner's values per comparison unit: indexed by the pairing key, or by position."""
    values = metric_values(g, metric)
    ok = g.loc[values.index]
    if design == PAIRED_SCENARIO:
        return values.groupby(ok["scenario_id"].to_numpy(), sort=True).mean()
    if design == PAIRED_TRIAL:
        key = pd.MultiIndex.from_arrays([ok["scenario_id"], ok["trial"], ok["env_seed"]])
        return pd.Series(values.to_numpy(), index=key).groupby(level=[0, 1, 2], sort=True).mean()
    return values.reset_index(drop=True)


def pairwise(trials: pd.DataFrame) -> Table:
    """Every pair of planners on every env and metric: test, Holm-adjusted p, A12, CI of diff."""
    rows = []
    for env, ge in trials.groupby("env", sort=True):
        design = design_of(ge)
        planners = sorted(ge["planner"].unique())
        for metric in metrics_for(ge):
            units = {p: _units(ge[ge["planner"] == p], metric, design) for p in planners}
            family = []
            for a, b in combinations(planners, 2):
                ua, ub = units[a], units[b]
                if design == UNPAIRED:
                    x, y = ua.to_numpy(float), ub.to_numpy(float)
                    test = stats.mann_whitney(x, y)
                else:
                    common = ua.index.intersection(ub.index).sort_values()
                    x, y = ua.loc[common].to_numpy(float), ub.loc[common].to_numpy(float)
                    test = stats.wilcoxon_paired(x, y)
                low, high = stats.diff_ci(x, y, paired=design != UNPAIRED)
                a12 = stats.a12(x, y) if design == UNPAIRED else stats.a12_paired(x, y)
                family.append({
                    "env": env, "metric": metric, "a": a, "b": b, "design": design,
                    "n_a": int(x.size), "n_b": int(y.size),
                    "mean_a": mean_or_nan(x), "mean_b": mean_or_nan(y),
                    "diff": mean_or_nan(x) - mean_or_nan(y) if x.size and y.size else float("nan"),
                    "diff_ci_low": low, "diff_ci_high": high, "test": test.test,
                    "statistic": test.statistic, "p": test.p, "a12": a12,
                    "effect": stats.a12_magnitude(a12),
                })
            for row, adjusted in zip(family, stats.holm([r["p"] for r in family]), strict=True):
                row["p_holm"] = adjusted
                row["verdict"] = _verdict(row)
            rows.extend(family)
    columns = ["env", "metric", "a", "b", "design", "n_a", "n_b", "mean_a", "mean_b", "diff",
               "diff_ci_low", "diff_ci_high", "test", "statistic", "p", "p_holm", "a12", "effect",
               "verdict"]
    formats = {"statistic": ".1f", "p": ".3g", "p_holm": ".3g", "a12": ".2f"}
    return Table("pairwise", "Pairwise comparisons (Holm-adjusted within env and metric)",
                       pd.DataFrame(rows, columns=columns), formats,
                       note="a vs b on measured trials (as in the summary). diff = mean_a - "
                            "mean_b with a 95% CI (seeded BCa bootstrap; normal theory above "
                            f"{stats.NORMAL_ABOVE} units); A12 = P(a > b) + P(a = b)/2, over "
                            "the pairs in paired designs (below 0.5: a lower). Paired designs: "
                            "Wilcoxon signed-rank on the units both planners solved; unpaired: "
                            "Mann-Whitney U. 'identical': every pair (or value) ties.")


def _verdict(row: Mapping[str, object]) -> str:
    if row["test"] == "identical":
        return "identical"
    if row["test"] == "none":
        return "no data"
    if float(row["p_holm"]) < ALPHA:
        return "a < b" if float(row["diff"]) < 0 else "a > b"
    return "n.s."


def paper_layout(trials: pd.DataFrame, env: str, planners: list[str] | None = None,
                 name: str | None = None, title: str | None = None,
                 seconds: bool = False, max_rows: int | None = None) -> Table:
    """The paper's layout: a row per trial (the first ``max_rows`` trials, if given, said in
    the note), an Average row, and per planner Length and Time
    (static envs; Tables 1-2) or Length and Evaluation value f (dynamic envs; Tables 3-4: the
    local planner's own objective, eq 9, as the paper evaluates its local paths).

    A failed trial shows its status instead of numbers (a dynamic travel that collided keeps
    them, with a Collisions column); the Average is over measured trials, and a Success row
    appears when any trial failed. Times are the planning call's CPU time (the paper's
    "Time" compares compute), in ms or in s (the paper's unit).
    """
    ge = trials[trials["env"] == env]
    planners = sorted(ge["planner"].unique()) if planners is None else list(planners)
    dynamic = not ge.empty and str(ge["env_kind"].iloc[0]) == "dynamic"
    with_f = dynamic and has_values(ge, "local_f")
    metrics = ["length", "local_f" if with_f else "cpu_time_s"]
    if dynamic and has_values(ge, "collisions"):
        metrics.append("collisions")
    labels = {"length": "Length", "cpu_time_s": "CPU time/s" if seconds else "CPU time/ms",
              "local_f": "Evaluation value f", "collisions": "Collisions"}
    ids = ge[list(KEY)].astype(int)
    every = pd.MultiIndex.from_frame(ids.drop_duplicates()).sort_values()
    keys = every[:max_rows]
    scenario = pd.Series(keys.get_level_values(0))
    several = every.get_level_values(0).nunique() > 1
    # the run's number within its scenario, as the paper counts runs
    number = (scenario.groupby(scenario).cumcount() + 1).astype(str).tolist()
    frame = pd.DataFrame({("", "Number"): number}, dtype=object)
    if several:
        frame.insert(0, ("", "Scenario"), scenario.astype(str).tolist())
    averages: dict[tuple[str, str], object] = {("", "Number"): "Average"}
    success: dict[tuple[str, str], object] = {("", "Number"): "Success"}
    any_failed = False
    for planner in planners:
        g = ge[ge["planner"] == planner]
        rows = g[~pd.MultiIndex.from_frame(ids.loc[g.index]).duplicated(keep="last")]
        at = keys.get_indexer(pd.MultiIndex.from_frame(ids.loc[rows.index]))
        rows, at = rows[at >= 0], at[at >= 0]  # the trials shown
        measured = rows["measured"].to_numpy(bool)
        for metric in metrics:
            column, scale = METRICS[metric].column, METRICS[metric].scale
            if seconds and metric == "cpu_time_s":
                scale = 1.0
            cells = np.full(len(keys), "missing", dtype=object)  # no trial of this planner
            cells[at[~measured]] = rows["status"].astype(str).to_numpy()[~measured]
            if column in rows:
                v = pd.to_numeric(rows[column], errors="coerce").to_numpy(float)[measured]
            else:
                v = np.full(int(measured.sum()), np.nan)
            if metric == "collisions":
                cells[at[measured]] = [x if np.isnan(x) else int(x) for x in v.tolist()]
            else:
                cells[at[measured]] = (v * scale).tolist()
            frame[(planner, labels[metric])] = pd.Series(cells, dtype=object)
            average = mean_or_nan(stats.clean(metric_values(g, metric)))
            if seconds and metric == "cpu_time_s":
                average /= 1000.0
            averages[(planner, labels[metric])] = average
            n_ok = int(g["success"].sum())
            success[(planner, labels[metric])] = f"{100.0 * n_ok / len(g):.0f}%" if len(g) else ""
            any_failed |= n_ok < len(every)
    tail = [averages, success] if any_failed else [averages]
    frame = pd.concat([frame, pd.DataFrame(tail, dtype=object)], ignore_index=True)
    frame = frame.fillna("")
    frame.columns = pd.MultiIndex.from_tuples(frame.columns)
    note = (f"The first {len(keys)} of {len(every)} trials (by scenario, trial, env seed); "
            f"Average and Success over all of them. Every trial: the jobs' trials.parquet."
            if len(keys) < len(every) else "")
    return Table(name or f"trials_{env}", title or f"Trials on {env} (the paper's layout)",
                 frame, {"Length": ".3f", "CPU time/ms": ".3f", "CPU time/s": ".4f",
                         "Evaluation value f": ".3f", "Collisions": ".2f"}, note)


def _change_ci(ge: pd.DataFrame, baseline: str, proposed: str, metric: str) -> tuple[float, float]:
    """Our 95% CI of the relative change (proposed vs baseline), on the env's comparison units."""
    design = design_of(ge)
    ub = _units(ge[ge["planner"] == baseline], metric, design)
    up = _units(ge[ge["planner"] == proposed], metric, design)
    if design == UNPAIRED:
        return stats.change_ci(ub.to_numpy(float), up.to_numpy(float), paired=False)
    common = ub.index.intersection(up.index).sort_values()
    return stats.change_ci(ub.loc[common].to_numpy(float),
                                     up.loc[common].to_numpy(float), paired=True)


def paper_comparison(trials: pd.DataFrame, pairs: Table) -> Table:
    """The paper's averages (Tables 1-4) next to ours, and whether each claimed change
    reproduces (``analysis.verdict.change_verdict``): on the paper's env, and on every env of
    ``paper_values.ALSO_ON`` the sweep ran (the same claim tested on other maps)."""
    p = pairs.frame
    rows = []
    ran = set(trials["env"])
    for table, env in [(t, e) for t in paper_values.TABLES
                       for e in [t.env] + [x for x in paper_values.ALSO_ON.get(t.env, ())
                                           if x in ran]]:
        ge = trials[trials["env"] == env]
        for metric in table.metrics:
            ours_metric = "cpu_time_s" if metric == paper_values.TIME else metric
            scale = 1e-3 if metric == paper_values.TIME else 1.0  # ours in the paper's unit
            base = table.averages[table.baseline][metric]
            prop = table.averages[table.proposed][metric]
            ours = {}
            for planner in (table.baseline, table.proposed):
                v = stats.clean(metric_values(ge[ge["planner"] == planner], ours_metric)) * scale
                ours[planner] = mean_or_nan(v)
            ob, op = ours[table.baseline], ours[table.proposed]
            match = p[(p["env"] == env) & (p["metric"] == ours_metric)
                      & (((p["a"] == table.baseline) & (p["b"] == table.proposed))
                         | ((p["a"] == table.proposed) & (p["b"] == table.baseline)))]
            p_holm = float(match["p_holm"].iloc[0]) if len(match) else float("nan")
            paper_change = 100.0 * (prop - base) / base
            ours_change = 100.0 * (op - ob) / ob if np.isfinite(ob) and ob else float("nan")
            low, high = (_change_ci(ge, table.baseline, table.proposed, ours_metric)
                         if np.isfinite(ours_change) else (float("nan"), float("nan")))
            verdict, why = change_verdict(paper_change, ours_change, low, high, p_holm, ALPHA)
            rows.append({
                "table": f"Table {table.number}", "env": env,
                "metric": paper_values.METRIC_LABELS[metric],
                "baseline": table.baseline, "proposed": table.proposed,
                "paper_baseline": base, "paper_proposed": prop, "paper_change_%": paper_change,
                "ours_baseline": ob, "ours_proposed": op, "ours_change_%": ours_change,
                "ours_ci95_low_%": low, "ours_ci95_high_%": high, "p_holm": p_holm,
                "verdict": verdict, "why": why,
            })
    formats = {"paper_baseline": ".5g", "paper_proposed": ".5g", "ours_baseline": ".5g",
               "ours_proposed": ".5g", "paper_change_%": ".2f", "ours_change_%": ".2f",
               "ours_ci95_low_%": ".2f", "ours_ci95_high_%": ".2f", "p_holm": ".3g"}
    return Table("paper_vs_pathbench", "The paper's averages vs pathbench's",
                 pd.DataFrame(rows), formats,
                 note="change_% = (proposed - baseline) / baseline; negative is the paper's "
                      "claimed improvement; ours with a 95% CI over the env's comparison units "
                      f"(seeded BCa bootstrap; normal theory above {stats.NORMAL_ABOVE} units). "
                      "verdict: reproduces = same direction, Holm-adjusted p < 0.05 and the "
                      "paper's change inside our CI; direction only = same direction and "
                      "significant, but the paper's change outside our CI; no = "
                      "otherwise. Times are CPU seconds of the planning call; the paper's are "
                      "MATLAB 2017b seconds, so only their direction can be compared.")


def _at_optimum(g: pd.DataFrame) -> int:
    """Measured trials whose length is the scenario's octile optimum (to 1e-6 relative)."""
    ok = g[g["measured"]]
    lengths, optima = ok["length"].to_numpy(float), ok["optimal_length"].to_numpy(float)
    return int(np.isclose(lengths, optima, rtol=1e-6, atol=0.0).sum())


def best_hits_comparison(trials: pd.DataFrame) -> Table:
    """The paper's "finds the optimal path L for k times" (Tables 1-2; its "optimal" is the
    best length the planner found) next to ours: runs at the planner's own best length, the
    verdict on that count (``analysis.verdict.count_verdict``), and runs at the octile
    optimum."""
    rows = []
    for table in paper_values.TABLES:
        for planner, (best, hits) in sorted((table.best_hits or {}).items()):
            g = trials[(trials["env"] == table.env) & (trials["planner"] == planner)]
            ok = g[g["measured"]]
            ours_hits = best_hits(ok)
            verdict, why = count_verdict(hits, 10, ours_hits, len(g))
            rows.append({"table": f"Table {table.number}", "env": table.env, "planner": planner,
                         "paper_best": best, "paper_runs_at_best": f"{hits}/10",
                         "ours_best": float(ok["length"].min()) if len(ok) else float("nan"),
                         "optimum": float(g["optimal_length"].iloc[0]) if len(g)
                         else float("nan"),
                         "ours_runs_at_best": f"{ours_hits}/{len(g)}" if len(g) else "not run",
                         "ours_runs_at_optimum": f"{_at_optimum(g)}/{len(g)}" if len(g)
                         else "not run", "verdict": verdict, "why": why})
    return Table("paper_best_hits", "Runs that reached the best length found",
                 pd.DataFrame(rows), {"paper_best": ".3f", "ours_best": ".3f", "optimum": ".3f"},
                 note="The paper's counts are from its text (section 4.1), whose \"optimal "
                      "path\" is the best length the planner found; ours count the runs within "
                      "1e-9 of the planner's own best length (the verdict's count), and apart "
                      "the runs at the env's octile optimum (within 1e-6 relative).")


def failures(trials: pd.DataFrame) -> Table:
    """Per env x planner that ran, trials by status and the most common error; the note names
    the env x planner pairs of the sweep that did not run."""
    rows = []
    for (env, planner), g in trials.groupby(["env", "planner"], sort=True):
        counts = g["status"].astype(str).value_counts()
        errors = g.loc[g["status"] != "ok", "error"].dropna().astype(str)
        errors = errors[errors != ""]
        top = ""
        if len(errors):
            count, text = sorted((-n, e) for e, n in errors.value_counts().items())[0]
            top = f"{-count}x {text[:80]}"
        row = {"env": env, "planner": planner, "trials": len(g)}
        row.update({s: int(counts.get(s, 0)) for s in STATUSES})
        row["success_%"] = 100.0 * int(g["success"].sum()) / len(g)
        row["most_common_error"] = top
        rows.append(row)
    planners = sorted(trials["planner"].unique())
    missing = []
    for env, g in trials.groupby("env", sort=True):
        absent = [p for p in planners if p not in set(g["planner"])]
        if absent:
            missing.append(f"{env}: {', '.join(absent)}")
    note = "Not run: " + "; ".join(missing) + "." if missing else "Every planner ran on every env."
    return Table("failures", "Failures and missing runs", pd.DataFrame(rows),
                       {"success_%": ".1f"}, note=note)


def by_bucket(trials: pd.DataFrame) -> Table | None:
    """MovingAI runs by difficulty bucket (None when no trial has a bucket)."""
    t = trials[trials["bucket"].notna()]
    if t.empty:
        return None
    rows = []
    for (env, bucket, planner), g in t.groupby(["env", "bucket", "planner"], sort=True):
        ok = g[g["measured"]]
        sub = stats.clean(ok["suboptimality"]) * 100.0
        rows.append({
            "env": env, "bucket": int(bucket), "planner": planner,
            "scenarios": int(g["scenario_id"].nunique()), "trials": len(g),
            "success_%": 100.0 * int(g["success"].sum()) / len(g),
            "length": mean_or_nan(stats.clean(ok["length"])),
            "optimal": mean_or_nan(stats.clean(g.groupby("scenario_id")["optimal_length"].first())),
            "subopt_mean_%": mean_or_nan(sub),
            "subopt_median_%": float(np.median(sub)) if sub.size else float("nan"),
            "subopt_max_%": float(sub.max()) if sub.size else float("nan"),
            "time_median_ms": float(np.median(stats.clean(ok["time_s"] * 1000.0)))
            if ok["time_s"].notna().any() else float("nan"),
        })
    return Table("buckets", "MovingAI results by difficulty bucket", pd.DataFrame(rows),
                       {"success_%": ".1f", "subopt_mean_%": ".2f", "subopt_median_%": ".2f",
                        "subopt_max_%": ".2f"},
                       note="Suboptimality against the published octile optimum of each scenario.")
