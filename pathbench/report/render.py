"""Write a report: tables as Markdown, LaTeX and CSV, figures as PNG and SVG, and a README.md.

``write_report`` is the full report of a sweep; ``write_paper_report`` the paper's
reproduction (Tables 1-4, the paper-vs-pathbench table, the key figures). Same trials,
same bytes: rows are sorted, floats have fixed formats, nothing carries a date or a path.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure

from pathbench.analysis.render import Table, markdown_block, slug, write_table
from pathbench.analysis.summary import summary
from pathbench.analysis.sweep import Sweep, obstacle_tracks
from pathbench.report import figures, html, movingai_views, paper_values
from pathbench.report import tables as tb

# ----------------------------------------------------------------- what a report holds

TRIAL_ROWS = 1000  # the per-trial tables list at most this many trials (their averages: all)


UNTABLED = ("path_x", "path_y", "path_t", "convergence", "info", "started_at", "config_id",
            "env_config", "planner_params")  # columns no table reads (not copied per group)


def report_tables(trials: pd.DataFrame) -> list[Table]:
    """Summary, failures, paper vs pathbench (if a paper env ran), buckets and the GPPC-style
    summary (MovingAI), pairwise, trials."""
    trials = trials.drop(columns=[c for c in UNTABLED if c in trials])
    pairs = tb.pairwise(trials)
    out = [summary(trials), tb.failures(trials)]
    if set(trials["env"]) & {t.env for t in paper_values.TABLES}:
        out.append(tb.paper_comparison(trials, pairs))
    buckets = tb.by_bucket(trials)
    if buckets is not None:
        out.append(buckets)
    gppc = movingai_views.gppc_summary(trials)
    if gppc is not None:
        out.append(gppc)
    out.append(pairs)
    out += [tb.paper_layout(trials, env, name=f"trials_{slug(env)}", max_rows=TRIAL_ROWS)
            for env in sorted(trials["env"].unique())]
    return out


Figures = list[tuple[str, str]]  # (file stem, caption)


def _add(out: Figures, directory: Path, name: str, caption: str, fig: Figure | None) -> None:
    """Save ``fig`` (if any) as ``name`` and list it with its caption."""
    if fig is not None:
        figures.save(fig, directory, name)
        out.append((name, caption))


def _scenario_of(g: pd.DataFrame) -> int:
    return int(sorted(g["scenario_id"].unique())[0])


def _tracks_or_note(sweep: Sweep, env: str) -> Callable[[pd.Series], list[dict]]:
    """Trial -> its obstacle tracks (from its job's manifest); a note when none are saved."""
    def tracks(row: pd.Series) -> list[dict]:
        found = obstacle_tracks(sweep, row)
        if not found:
            sweep.notes.append(f"env {env}: the manifest holds no obstacle tracks for some "
                               f"trials; their moving obstacles are not drawn")
        elif not found[0]["times_recorded"]:
            sweep.notes.append(f"env {env}: the trials saved no path times (path_t); the "
                               f"closest approaches assume the robot never waited")
        return found

    return tracks


def env_figures(sweep: Sweep, directory: Path, envs: list[str],
                colours: dict[str, str]) -> Figures:
    """Per env: paths (first scenario), convergence, box plots, with optima a suboptimality ECDF."""
    t = sweep.trials
    out: Figures = []
    with figures.style():
        for env in envs:
            g = t[t["env"] == env]
            if g.empty:
                continue
            dynamic = str(g["env_kind"].iloc[0]) == "dynamic"
            s = _scenario_of(g)
            view = sweep.maps.get((env, s))
            if view is not None and "path_x" in g:
                what = f"{env}, scenario {s}" if g["scenario_id"].nunique() > 1 else env
                tracks = _tracks_or_note(sweep, env) if dynamic else None
                caption = ("Obstacles of the bold trial: tracks dashed; discs where they came "
                           "within 2 cells of the robot; X: the robot at the three closest "
                           "approaches (gap < 0: inside the disc)." if dynamic else "")
                _add(out, directory, f"paths_{slug(env)}", f"Paths on {what}",
                     figures.paths_figure(g[g["scenario_id"] == s], view, colours,
                                          f"Paths on {what} (bold: median-length trial)",
                                          tracks=tracks, caption=caption))
            cost = "f" if dynamic else "length"
            _add(out, directory, f"convergence_{slug(env)}", f"Convergence on {env}",
                 figures.convergence_figure(
                     g, colours, f"Best {cost} per iteration on {env} (median, IQR band)"))
            _add(out, directory, f"box_{slug(env)}", f"Length and time on {env}",
                 figures.boxplot_figure(g, colours,
                                        f"{env}: trials that reached the goal (of all trials)"))
            if g["scenario_id"].nunique() > 1 and g["optimal_length"].notna().any():
                _add(out, directory, f"ecdf_{slug(env)}", f"Suboptimality ECDF on {env}",
                     figures.ecdf_figure(g, colours, f"Suboptimality on {env} (ECDF over trials)"))
    return out


def _provenance(sweep: Sweep) -> str:
    """Trials, envs and planners; the versions, revisions, machines and timing modes of the
    runs that measured them (from the job manifests)."""
    runs = [r for job_runs in sweep.runs.values() for r in job_runs]

    def values(key: str) -> str:
        found = sorted({str(r.get(key)) for r in runs if r.get(key) not in (None, "")})
        return ", ".join(f"`{x}`" for x in found) or "unknown"

    t = sweep.trials
    timing = values("timing")
    what = ("one timed job at a time, one worker (publishable)" if timing == "`isolated`"
            else "jobs side by side: times compare within a job, not across jobs"
            if timing == "`shared`" else "mixed modes: compare times with care")
    return (f"{len(t)} trials, {t['env'].nunique()} envs, {t['planner'].nunique()} planners; "
            f"pathbench {values('pathbench_version')}, git {values('git_rev')}, on "
            f"{values('cpu')}. Timing mode {timing} ({what}).")


def _table_links(written: list[Table]) -> str:
    return "".join(f"- {t.title}: [md](tables/{t.name}.md), [tex](tables/{t.name}.tex), "
                   f"[csv](tables/{t.name}.csv)\n" for t in written)


def _figure_md(figs: Figures) -> str:
    return "".join(f"### {caption}\n\n![{caption}](figures/{name}.png)\n\n"
                   f"([svg](figures/{name}.svg), [pdf](figures/{name}.pdf))\n\n"
                   for name, caption in figs)


def _notes(sweep: Sweep) -> str:
    return "".join(f"- {n}\n" for n in sorted(set(sweep.notes)))


STATISTICS = tb.__doc__.split("\n\n", 1)[1].strip() + "\n"


def write_report(sweep: Sweep, out: str | Path, with_figures: bool = True,
                 with_html: bool = False) -> Path:
    """The full report of a sweep into ``out`` (``with_html``: also the results browser,
    ``out``/index.html, :mod:`pathbench.report.html`); returns its README.md."""
    out = Path(out)
    t = sweep.trials
    tabs = report_tables(t)
    for table in tabs:
        write_table(table, out / "tables")
    figs: Figures = []
    if with_figures:
        colours = figures.palette(t["planner"])
        envs = sorted(t["env"].unique())
        figs = env_figures(sweep, out / "figures", envs, colours)
        with figures.style():
            _add(figs, out / "figures", "time_vs_size", "Planning time against map size",
                 figures.time_vs_size_figure(t, colours))
            for name, caption, fig in movingai_views.views(t, colours):
                _add(figs, out / "figures", name, caption, fig)
    if with_html:
        html.write_html(sweep, out, tabs, _provenance(sweep).replace("`", ""), figs)
    shown = {"summary", "failures", "paper_vs_pathbench", "buckets", "gppc"}
    parts = ["# pathbench report\n\n", _provenance(sweep), "\n\n"]
    parts += [markdown_block(x) + "\n" for x in tabs if x.name in shown]
    parts += ["## All tables\n\n", _table_links(tabs), "\n"]
    if figs:
        parts += ["## Figures\n\n", _figure_md(figs)]
    if sweep.notes:
        parts += ["## Notes\n\n", _notes(sweep), "\n"]
    parts += ["## How the statistics are computed\n\n", STATISTICS]
    readme = out / "README.md"
    readme.write_text("".join(parts).rstrip("\n") + "\n", encoding="utf-8")
    return readme


# ----------------------------------------------------------------- the paper's reproduction

PAPER_COMMAND = ("pathbench -m experiment=paper_static runner.timing=isolated "
                 "hydra.sweep.dir=SWEEP\n"
                 "pathbench -m experiment=paper_dynamic runner.timing=isolated "
                 "hydra.sweep.dir=SWEEP\n"
                 "pathbench-report SWEEP --paper reports/paper")


def paper_table_as_printed(table: paper_values.PaperTable) -> Table:
    """The paper's own Table n (per-run values and printed averages), in the same layout as ours."""
    label = {paper_values.LENGTH: "Length", paper_values.TIME: "Time/s",
             paper_values.F: "Evaluation value f"}
    n = len(next(iter(table.runs[table.baseline].values())))
    data: dict[tuple[str, str], list[object]] = {("", "Number"): [str(i + 1) for i in range(n)]
                                                 + ["Average"]}
    for planner in (table.baseline, table.proposed):
        for metric in table.metrics:
            data[(planner, label[metric])] = [*table.runs[planner][metric],
                                              table.averages[planner][metric]]
    frame = pd.DataFrame(data)
    frame.columns = pd.MultiIndex.from_tuples(frame.columns)
    return Table(f"paper_table{table.number}_{table.env}", f"{table.title} (as printed)",
                       frame, {"Length": ".3f", "Time/s": ".3f", "Evaluation value f": ".3f"})


def _verdicts_in_brief(comparison: Table, hits: Table) -> str:
    """Each claim's verdict as a list, grouped by verdict (reproduces first)."""
    order = ["reproduces", "direction only", "no", "not run"]
    lines = {v: [] for v in order}
    for r in comparison.frame.itertuples(index=False):
        lines[r.verdict].append(f"{r.table}, {r.metric}, on {r.env}: {r.why}")
    for r in hits.frame.itertuples(index=False):
        lines[r.verdict].append(f"{r.table}, {r.planner}'s runs at its best length, on "
                                f"{r.env}: {r.why}")
    parts = ["## Verdicts in brief\n\n"]
    for verdict in order:
        if lines[verdict]:
            parts.append(f"**{verdict}** ({len(lines[verdict])}):\n\n")
            parts += [f"- {line}\n" for line in lines[verdict]]
            parts.append("\n")
    return "".join(parts)


def write_paper_report(sweep: Sweep, out: str | Path, with_figures: bool = True) -> Path:
    """Tables 1-4 in the paper's layout (ours next to the printed ones), the paper-vs-pathbench
    table, a summary of the paper's envs and the key figures; returns README.md."""
    out = Path(out)
    t = sweep.trials
    pairs = tb.pairwise(t)
    comparison = tb.paper_comparison(t, pairs)
    hits = tb.best_hits_comparison(t)
    for table in (comparison, hits):
        write_table(table, out / "tables")
    paper_envs = [x.env for x in paper_values.TABLES]
    paper_envs += sorted({e for also in paper_values.ALSO_ON.values() for e in also})
    parts = ["# Sun & Wang (2021), reproduced with pathbench\n\n",
             "Generated from saved trials by one command (the experiments, then the report):\n\n",
             f"```\n{PAPER_COMMAND}\n```\n\n", _provenance(sweep), "\n\n",
             _verdicts_in_brief(comparison, hits), markdown_block(comparison), "\n",
             markdown_block(hits)]
    for table in paper_values.TABLES:
        ours = None
        if table.env in set(t["env"]):
            ours = tb.paper_layout(t, table.env, [table.baseline, table.proposed],
                                   name=f"table{table.number}_{table.env}",
                                   title=f"Table {table.number} (pathbench): {table.baseline} vs "
                                         f"{table.proposed} on {table.env}", seconds=True)
            write_table(ours, out / "tables")
        printed = paper_table_as_printed(table)
        write_table(printed, out / "tables")
        parts.append(f"\n## Table {table.number}: {table.env}\n\n")
        parts.append(markdown_block(ours, 3) if ours is not None
                     else f"{table.env} is not in this sweep.\n")
        parts.append("\n" + markdown_block(printed, 3))
    in_paper = t[t["env"].isin(paper_envs)]
    if not in_paper.empty:
        whole = summary(in_paper)
        whole = Table("summary_paper_envs", "All planners on the paper's envs (and the maps "
                      "its claims are also tested on)",
                      whole.frame, whole.formats, whole.note)
        write_table(whole, out / "tables")
        parts.append("\n" + markdown_block(whole))
        failed = tb.failures(in_paper)
        write_table(failed, out / "tables")
        parts.append("\n" + markdown_block(failed))
    if with_figures and not in_paper.empty:
        sub = Sweep(in_paper, sweep.maps, sweep.worlds, sweep.runs, sweep.notes)
        figs = env_figures(sub, out / "figures", [e for e in paper_envs if e in set(t["env"])],
                           figures.palette(t["planner"]))
        parts += ["\n## Figures\n\n", _figure_md(figs)]
    if sweep.notes:
        parts += ["## Notes\n\n", _notes(sweep), "\n"]
    parts += ["## How the statistics are computed\n\n", STATISTICS]
    readme = out / "README.md"
    readme.write_text("".join(parts).rstrip("\n") + "\n", encoding="utf-8")
    return readme
