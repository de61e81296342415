"""``pathbench-report NEW --against OLD``: what changed between two sweeps (a regression view).

A row per (env, planner, map, metric) that both sweeps recorded: the mean in each, the
change in % of OLD's mean with a seeded bootstrap 95% CI, and a two-sided test: Wilcoxon
signed-rank over the trials that pair (same scenario, trial, seed and env seed: the same
random streams, e.g. the same command run by two pathbench versions), Mann-Whitney U over
all trials when none pair. p-values are Holm-adjusted over the whole table (one family: is
anything different?). A row is flagged ``worse`` or ``better`` (by the metric's direction,
pathbench.analysis.metrics) when the adjusted p is below ``alpha`` *and* the change is larger
than ``threshold`` %. Above the table: what differs besides the trials, i.e. the pathbench
versions and git revisions, the machines, timing modes, and each (env, planner)'s
configuration, as the sweeps' manifests and records hold them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from pathbench.analysis import stats
from pathbench.analysis.metrics import METRICS, has_values, metric_values
from pathbench.analysis.render import Table, markdown_block, write_table
from pathbench.analysis.summary import mean_or_nan
from pathbench.analysis.sweep import Sweep

COMPARED = ("length", "expansions", "iterations", "time_s", "cpu_time_s", "local_f", "travel_f",
            "collisions")
GROUP = ["env", "planner", "map_id"]
PAIR_KEY = ["scenario_id", "trial", "seed", "env_seed"]
PAIRED, UNPAIRED = "paired (same seeds)", "unpaired"


def _units(g: pd.DataFrame, metric: str) -> pd.Series:
    """A metric's values over the measured trials of ``g``, indexed by the pairing key."""
    values = metric_values(g, metric)
    key = pd.MultiIndex.from_frame(g.loc[values.index, PAIR_KEY].astype("int64"))
    return pd.Series(values.to_numpy(float), index=key).groupby(level=[0, 1, 2, 3]).mean()


def _flag(row: dict, alpha: float, threshold: float) -> str:
    change = row["change_%"]
    if row["test"] in ("identical", "none") or not math.isfinite(change):
        return ""
    if row["p_holm"] < alpha and abs(change) > threshold:
        lower_better = METRICS[row["metric"]].direction == "lower"
        return "worse" if (change > 0) == lower_better else "better"
    return ""


def _row(new: pd.DataFrame, old: pd.DataFrame, metric: str) -> dict:
    un, uo = _units(new, metric), _units(old, metric)
    common = un.index.intersection(uo.index).sort_values()
    if len(common):
        y, x = un.loc[common].to_numpy(float), uo.loc[common].to_numpy(float)
        test, design = stats.wilcoxon_paired(y, x), PAIRED
    else:
        y, x = un.to_numpy(float), uo.to_numpy(float)
        test, design = stats.mann_whitney(y, x), UNPAIRED
    mean_old, mean_new = mean_or_nan(x), mean_or_nan(y)
    change = 100 * (mean_new - mean_old) / mean_old if mean_old else math.nan
    low, high = stats.change_ci(x, y, paired=design == PAIRED)
    return {"metric": metric, "unit": METRICS[metric].unit, "design": design,
            "n_old": int(x.size), "n_new": int(y.size), "mean_old": mean_old,
            "mean_new": mean_new, "change_%": change, "ci_low_%": low, "ci_high_%": high,
            "test": test.test, "p": test.p}


def _success(g: pd.DataFrame) -> float:
    return 100 * float(g["success"].fillna(False).astype(bool).mean()) if len(g) else math.nan


def regression_table(new: Sweep, old: Sweep, alpha: float = 0.05,
                     threshold: float = 5.0) -> Table:
    """The table of the module docstring (new vs old)."""
    rows = []
    old_groups = dict(iter(old.trials.groupby(GROUP, sort=True)))
    for key, gn in new.trials.groupby(GROUP, sort=True):
        go = old_groups.get(key)
        if go is None:
            continue
        head = dict(zip(GROUP, key, strict=True)) | {
            "success_old_%": _success(go), "success_new_%": _success(gn)}
        for metric in COMPARED:
            column = METRICS[metric].column
            if has_values(gn[gn["measured"]], column) and has_values(go[go["measured"]], column):
                rows.append(head | _row(gn, go, metric))
    for row, adjusted in zip(rows, stats.holm([r["p"] for r in rows]), strict=True):
        row["p_holm"] = adjusted
        row["flag"] = _flag(row, alpha, threshold)
    columns = [*GROUP, "metric", "unit", "design", "n_old", "n_new", "success_old_%",
               "success_new_%", "mean_old", "mean_new", "change_%", "ci_low_%", "ci_high_%",
               "test", "p", "p_holm", "flag"]
    formats = {"change_%": "+.2f", "ci_low_%": "+.2f", "ci_high_%": "+.2f", "p": ".3g",
               "p_holm": ".3g", "success_old_%": ".1f", "success_new_%": ".1f",
               "mean_old": ".4g", "mean_new": ".4g"}
    return Table("regression", "NEW against OLD", pd.DataFrame(rows, columns=columns), formats,
                 note=f"change = 100 (mean_new - mean_old) / mean_old over measured trials, "
                      f"seeded bootstrap 95% CI. Paired: Wilcoxon signed-rank over the trials "
                      f"with the same scenario, trial, seed and env seed in both; unpaired: "
                      f"Mann-Whitney U. p Holm-adjusted over the table. flag: Holm p < "
                      f"{alpha:g} and |change| > {threshold:g}% (worse/better by the metric's "
                      f"direction).")


def _provenance(sweep: Sweep, fields: tuple[str, ...]) -> set[str]:
    return {" ".join(str(run.get(f)) for f in fields)
            for runs in sweep.runs.values() for run in runs}


def differences(new: Sweep, old: Sweep) -> list[str]:
    """What differs between the sweeps besides their trials, one line each."""
    out = []
    for what, fields in (("pathbench version and git revision", ("pathbench_version", "git_rev")),
                         ("machine (host, cpu)", ("host", "cpu")), ("timing mode", ("timing",)),
                         ("package versions", ("versions",))):
        a, b = _provenance(old, fields), _provenance(new, fields)
        if a != b:
            out.append(f"{what} differ: old {', '.join(sorted(a))}; new {', '.join(sorted(b))}")
    configs = {}
    for label, sweep in (("old", old), ("new", new)):
        for (env, planner), g in sweep.trials.groupby(["env", "planner"], sort=True):
            configs.setdefault((env, planner), {})[label] = (
                sorted(set(g["planner_params"])), sorted(set(g["env_config"])))
    for (env, planner), both in sorted(configs.items()):
        if len(both) == 1:
            only = next(iter(both))
            out.append(f"{planner} on {env}: only in the {only} sweep")
            continue
        (p_old, e_old), (p_new, e_new) = both["old"], both["new"]
        if p_old != p_new:
            out.append(f"{planner} on {env}: planner parameters differ: old {_params(p_old)}; "
                       f"new {_params(p_new)}")
        if e_old != e_new:
            out.append(f"{planner} on {env}: env config differs")
    return out


def _params(values: list[str]) -> str:
    return " | ".join(json.dumps(json.loads(v), sort_keys=True) for v in values)


def write_comparison(new: Sweep, old: Sweep, out: Path, new_name: str, old_name: str,
                     alpha: float = 0.05, threshold: float = 5.0) -> tuple[Path, Table, list[str]]:
    """regression.md / .csv / .tex and README.md (differences, then the table) in ``out``."""
    table = regression_table(new, old, alpha, threshold)
    notes = differences(new, old)
    write_table(table, out)
    flagged = table.frame[table.frame["flag"] != ""]
    lines = [f"# {new_name} against {old_name}", "",
             f"{len(flagged)} of {len(table.frame)} comparisons flagged "
             f"(Holm p < {alpha:g} and |change| > {threshold:g}%).", "",
             "## What differs besides the trials", ""]
    lines += [f"- {n}" for n in notes] or ["- nothing: same versions, machines and configs"]
    if flagged.size:
        lines += ["", markdown_block(Table("flagged", "Flagged", flagged, table.formats), 2)]
    lines += ["", markdown_block(table, 2)]
    readme = out / "README.md"
    readme.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return readme, table, notes


def flagged_lines(table: Table) -> list[str]:
    """``worse: length of astar on env1 (map): +12.30% (Holm p = 0.002)``, one per flag."""
    f = table.frame
    return [f"{r['flag']}: {r['metric']} of {r['planner']} on {r['env']} ({r['map_id']}): "
            f"{r['change_%']:+.2f}% (Holm p = {r['p_holm']:.3g})"
            for r in f[f["flag"] != ""].to_dict("records")]

