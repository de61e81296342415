"""Report tables on a small synthetic results table with known answers, and golden Markdown files.

The synthetic trials (tests/data/report/trials.jsonl) hold the paper's own Table 1 runs
(aco, aco_improved on env1) and Table 3 runs (pio, pio_improved on dyn_env1), a jps with one
no_path and one error, and a three-scenario MovingAI env with buckets.

Golden files: tests/data/report/golden/*.md. After an intended change of the tables,
regenerate them with

    PATHBENCH_UPDATE_GOLDEN=1 pytest tests/test_report_tables.py

and review the diff before committing it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from pathbench.analysis import render, stats
from pathbench.analysis.identity import prepare, variant_labels
from pathbench.analysis.summary import summary
from pathbench.report import paper_values
from pathbench.report import render as report_render
from pathbench.report import tables as tb
from pathbench.results import records_to_frame

DATA = Path(__file__).resolve().parent / "data" / "report"
GOLDEN = DATA / "golden"
T1, T3 = paper_values.TABLES[0], paper_values.TABLES[2]


def synthetic() -> pd.DataFrame:
    with open(DATA / "trials.jsonl", encoding="utf-8") as f:
        return prepare(records_to_frame(json.loads(line) for line in f))


@pytest.fixture(scope="module")
def trials() -> pd.DataFrame:
    return synthetic()


@pytest.fixture(scope="module")
def pairs(trials: pd.DataFrame) -> pd.DataFrame:
    return tb.pairwise(trials).frame


def _row(frame: pd.DataFrame, **match: object) -> pd.Series:
    mask = np.ones(len(frame), dtype=bool)
    for k, v in match.items():
        mask &= (frame[k] == v).to_numpy()
    assert mask.sum() == 1, match
    return frame[mask].iloc[0]


def test_paper_values_agree_with_the_papers_text():
    for table in paper_values.TABLES:
        for planner, by_metric in table.runs.items():
            for metric, runs in by_metric.items():
                assert len(runs) == 10
                # the printed averages are the runs' means to within the paper's rounding slips
                assert np.mean(runs) == pytest.approx(table.averages[planner][metric], abs=0.0065)
    # "reduced by 7.71%" and "6.38%" (section 4.1), "reduced by 2.977km and 5.078km"
    t1, t2 = paper_values.TABLES[0].averages, paper_values.TABLES[1].averages
    assert 1 - t1["aco_improved"]["time_s"] / t1["aco"]["time_s"] == pytest.approx(0.0771, abs=5e-5)
    assert 1 - t2["aco_improved"]["time_s"] / t2["aco"]["time_s"] == pytest.approx(0.0638, abs=5e-5)
    assert t1["aco"]["length"] - t1["aco_improved"]["length"] == pytest.approx(2.979, abs=2e-3)
    assert t2["aco"]["length"] - t2["aco_improved"]["length"] == pytest.approx(5.078, abs=1e-9)


def test_paper_layout_rows_and_averages(trials: pd.DataFrame):
    table = tb.paper_layout(trials, "env1")
    f = table.frame
    assert list(f[("", "Number")]) == [str(i) for i in range(1, 11)] + ["Average", "Success"]
    assert f[("aco", "Length")].iloc[:10].tolist() == list(T1.runs["aco"]["length"])
    assert f[("aco", "Length")].iloc[10] == pytest.approx(np.mean(T1.runs["aco"]["length"]))
    assert f[("aco", "CPU time/ms")].iloc[0] == pytest.approx(2761.0)
    assert f[("jps", "Length")].iloc[8:10].tolist() == ["no_path", "error"]
    assert f[("jps", "Length")].iloc[11] == "80%"
    md = render.to_markdown(table)
    assert "52.914" in md.splitlines()[-2]  # Average row: mean of Table 1's runs, 52.9144


def test_paper_layout_lists_at_most_max_rows_trials_and_averages_them_all(trials: pd.DataFrame):
    full, capped = tb.paper_layout(trials, "env1"), tb.paper_layout(trials, "env1", max_rows=3)
    assert list(capped.frame[("", "Number")]) == ["1", "2", "3", "Average", "Success"]
    assert capped.frame.iloc[:3].equals(full.frame.iloc[:3])
    assert capped.frame.iloc[3:].reset_index(drop=True).equals(
        full.frame.iloc[10:].reset_index(drop=True))  # Average and Success: every trial
    assert capped.note.startswith("The first 3 of 10 trials") and full.note == ""


def test_paper_layout_of_a_dynamic_env_shows_f_and_collisions(trials: pd.DataFrame):
    f = tb.paper_layout(trials, "dyn_env1").frame
    assert ("pio_improved", "Evaluation value f") in f.columns
    # pio collided in trials 1, 4, 7, 10: those travels keep their length and f (the paper's
    # Table 3 reports them), and count their collisions
    assert f[("pio", "Length")].iloc[:10].tolist() == list(T3.runs["pio"]["length"])
    assert f[("pio", "Collisions")].iloc[:10].tolist() == [1, 0, 0, 1, 0, 0, 1, 0, 0, 1]
    average = f[("pio", "Evaluation value f")].iloc[10]
    assert average == pytest.approx(np.mean(T3.runs["pio"]["local_f"]))
    assert f[("pio", "Length")].iloc[11] == "60%"  # Success row: collision-free arrivals
    assert f[("pio_improved", "Collisions")].iloc[11] == "100%"


def test_summary_counts_failures_and_best_hits(trials: pd.DataFrame):
    s = summary(trials).frame
    jps = _row(s, env="env1", planner="jps")
    assert jps["trials"] == 10 and jps["success_%"] == 80.0
    assert jps["at_best"] == 8  # last-bit noise on the same length is still the best length
    assert jps["mean"] == pytest.approx(49.920310216782966)
    improved = _row(s, env="env1", planner="aco_improved")
    assert improved["at_best"] == 10 and improved["std"] == 0.0
    aco = _row(s, env="env1", planner="aco")
    assert aco["at_best"] == 1 and aco["best"] == 52.523 and aco["worst"] == 53.438
    assert aco["ci95_low"] < aco["mean"] < aco["ci95_high"]
    pio = _row(s, env="dyn_env1", planner="pio")
    assert pio["success_%"] == 60.0  # 4 collided, but their travels are measured (paper: Table 3)
    assert pio["mean"] == pytest.approx(np.mean(T3.runs["pio"]["length"]))
    assert pio["collisions"] == pytest.approx(0.4) and pio["local_f"] == pytest.approx(2.7889)
    theta = _row(s, env="movingai", planner="theta_star")
    lengths = [5.0 + 0.01, 7.6 + 0.02]
    optima = [5.414213562373095, 8.242640687119286]
    expected = np.mean([0.0, lengths[0] / optima[0] - 1, lengths[1] / optima[1] - 1])
    assert theta["subopt_%"] == pytest.approx(100 * expected)


def test_pairwise_designs_and_p_values(trials: pd.DataFrame, pairs: pd.DataFrame):
    x, y = np.array(T1.runs["aco"]["length"]), np.array(T1.runs["aco_improved"]["length"])
    static = _row(pairs, env="env1", metric="length", a="aco", b="aco_improved")
    assert static["design"] == tb.UNPAIRED and static["test"] == "mann-whitney"
    assert static["p"] == pytest.approx(sps.mannwhitneyu(x, y).pvalue, rel=1e-12)
    assert static["a12"] == 1.0 and static["verdict"] == "a > b"
    fx = np.array(T3.runs["pio"]["local_f"])
    fy = np.array(T3.runs["pio_improved"]["local_f"])
    dyn = _row(pairs, env="dyn_env1", metric="local_f", a="pio", b="pio_improved")
    assert dyn["design"] == tb.PAIRED_TRIAL and dyn["test"] == "wilcoxon" and dyn["n_a"] == 10
    assert dyn["p"] == pytest.approx(sps.wilcoxon(np.round(fx - fy, 9)).pvalue, rel=1e-12)
    moving = _row(pairs, env="movingai", metric="length", a="astar", b="theta_star")
    assert moving["design"] == tb.PAIRED_SCENARIO and moving["n_a"] == 3  # units are scenarios
    family = pairs[(pairs["env"] == "env1") & (pairs["metric"] == "length")]
    assert family["p_holm"].to_numpy() == pytest.approx(stats.holm(family["p"].to_numpy()))
    jps = _row(pairs, env="env1", metric="length", a="aco_improved", b="jps")
    assert jps["n_b"] == 8  # jps's failures are left out of its sample, not counted as lengths


def test_paper_comparison_says_what_reproduces(trials: pd.DataFrame):
    table = tb.paper_comparison(trials, tb.pairwise(trials)).frame
    length1 = _row(table, table="Table 1", metric="Length")
    assert length1["ours_baseline"] == pytest.approx(np.mean(T1.runs["aco"]["length"]))
    assert length1["paper_change_%"] == pytest.approx(100 * (49.937 - 52.916) / 52.916)
    # the synthetic trials are the paper's own runs: its change lies inside our CI of it
    assert length1["ours_ci95_low_%"] <= length1["paper_change_%"] <= length1["ours_ci95_high_%"]
    assert length1["verdict"] == "reproduces" and "lies in our 95% CI" in length1["why"]
    assert _row(table, table="Table 1", metric="Time/s")["ours_proposed"] == pytest.approx(
        np.mean(T1.runs["aco_improved"]["time_s"]))
    assert _row(table, table="Table 3", metric="Length")["verdict"] == "no"  # not significant
    assert set(table.loc[table["table"].isin(["Table 2", "Table 4"]), "verdict"]) == {"not run"}


def test_best_hits_next_to_the_papers(trials: pd.DataFrame):
    hits = tb.best_hits_comparison(trials).frame
    improved = _row(hits, table="Table 1", planner="aco_improved")
    assert (improved["paper_runs_at_best"], improved["ours_runs_at_best"]) == ("10/10", "10/10")
    assert improved["verdict"] == "reproduces"
    # the paper's best, 49.937, is not our env1's octile optimum (49.920): no run reaches that
    assert improved["ours_runs_at_optimum"] == "0/10"
    aco = _row(hits, table="Table 1", planner="aco")
    assert aco["ours_best"] == 52.523 and aco["ours_runs_at_best"] == "1/10"
    assert aco["verdict"] == "no" and "1/10 runs at the best length" in aco["why"]
    assert _row(hits, table="Table 2", planner="aco")["verdict"] == "not run"


def test_failures_and_buckets(trials: pd.DataFrame):
    failed = tb.failures(trials)
    jps = _row(failed.frame, env="env1", planner="jps")
    assert (jps["ok"], jps["no_path"], jps["error"]) == (8, 1, 1)
    assert "env1: astar, pio, pio_improved, theta_star" in failed.note
    buckets = tb.by_bucket(trials).frame
    one = _row(buckets, env="movingai", bucket=1, planner="astar")
    assert one["scenarios"] == 2 and one["trials"] == 4
    assert one["optimal"] == pytest.approx((5.414213562373095 + 8.242640687119286) / 2)


def test_variant_labels_name_only_what_differs():
    labels = variant_labels("aco", [{"beta": 1.0, "rho": 0.2}, {"beta": 12.0, "rho": 0.2}])
    assert labels == ["aco[beta=1.0]", "aco[beta=12.0]"]
    assert variant_labels("astar", [{}, {}]) == ["astar", "astar"]


def test_variants_are_not_pooled(trials: pd.DataFrame):
    raw = trials[trials["planner"] == "aco"].copy()
    raw["planner"] = raw["planner_name"]
    raw["env"] = raw["env_name"]
    raw.loc[raw["trial"] >= 5, "planner_params"] = '{"beta": 1.0}'
    again = prepare(raw.drop(columns=["env_name", "planner_name", "env_config"]))
    assert sorted(again["planner"].unique()) == ["aco[beta=1.0]", "aco[beta=None]"]


def test_markdown_and_latex_formats(trials: pd.DataFrame):
    table = tb.paper_layout(trials, "env1")
    tex = render.to_latex(table)
    body = [line for line in tex.splitlines() if line.endswith(r"\\")]
    n_cols = table.frame.shape[1]
    assert all(line.count("&") == n_cols - 1 for line in body[1:])  # after the group row
    assert r"\multicolumn{2}{c}{aco\_improved}" in tex and r"\midrule" in tex
    assert render.cell_text(-1e-12, ".2f") == "0.00"
    assert render.cell_text(float("inf"), ".3f") == "inf"
    csv = render.to_csv(table)
    assert csv.splitlines()[0].startswith("Number,aco Length,aco CPU time/ms")


def _golden_tables(trials: pd.DataFrame) -> dict[str, str]:
    return {t.name: render.markdown_block(t, 1) for t in report_render.report_tables(trials)}


def test_markdown_tables_match_the_golden_files(trials: pd.DataFrame):
    produced = _golden_tables(trials)
    if os.environ.get("PATHBENCH_UPDATE_GOLDEN"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        for name, text in produced.items():
            (GOLDEN / f"{name}.md").write_text(text, encoding="utf-8")
    expected = {p.stem: p.read_text(encoding="utf-8") for p in sorted(GOLDEN.glob("*.md"))}
    assert sorted(produced) == sorted(expected)
    for name, text in produced.items():
        assert text == expected[name], f"{name}.md differs from its golden file (docstring)"
