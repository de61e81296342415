"""The end-of-run summary: one row per env x planner, failures counted, never dropped."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from pathbench.tables import to_markdown


def summarize(trials: pd.DataFrame) -> pd.DataFrame:
    """One row per env x planner: trials, success rate, mean/std length over successes,
    mean time, mean f and collisions (dynamic envs), and failures by status."""
    rows = []
    for (env, planner), g in trials.groupby(["env", "planner"], sort=True):
        ok = g[g["success"].astype(bool)]
        failures = g.loc[g["status"] != "ok", "status"].value_counts().sort_index()
        rows.append({
            "env": env, "planner": planner, "trials": len(g),
            "success_rate": ok.shape[0] / len(g),
            "mean_length": ok["length"].mean() if len(ok) else float("nan"),
            "std_length": ok["length"].std(ddof=1) if len(ok) > 1 else float("nan"),
            "mean_time_s": g["time_s"].mean(),
            # dynamic envs: the evaluation value f of the travelled path, and collisions
            "mean_f": _mean_if_any(g, "evaluation_f"),
            "collisions": _mean_if_any(g, "collisions", total=True),
            "failures": ", ".join(f"{s} {n}" for s, n in failures.items()) or "none",
        })
    table = pd.DataFrame(rows)
    dynamic_only = [c for c in ("mean_f", "collisions") if c in table and table[c].isna().all()]
    return table.drop(columns=dynamic_only)


def _mean_if_any(g: pd.DataFrame, column: str, total: bool = False) -> float:
    """Mean (or total) of a column over the group; NaN where the column is absent or empty."""
    if column not in g or g[column].isna().all():
        return float("nan")
    values = pd.to_numeric(g[column], errors="coerce")
    return float(values.sum() if total else values.mean())


def write_summary(trials: pd.DataFrame, directory: str | Path) -> tuple[pd.DataFrame, str]:
    """Write summary.md and summary.csv into ``directory``; return the table and its Markdown."""
    table = summarize(trials)
    text = to_markdown(table, floatfmt=".4g")
    out = Path(directory)
    (out / "summary.md").write_text(text)
    table.to_csv(out / "summary.csv", index=False)
    return table, text
