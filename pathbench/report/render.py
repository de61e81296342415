"""Write a report: tables as Markdown, LaTeX and CSV, figures as PNG and SVG, and a README.md.

``write_report`` is the full report of a sweep; ``write_paper_report`` the paper's
reproduction (Tables 1-4, the paper-vs-pathbench table, the key figures). Same trials,
same bytes: rows are sorted, floats have fixed formats, nothing carries a date or a path.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from pathbench.report import figures, paper_values
from pathbench.report import tables as tb
from pathbench.report.sweep import MapView, Sweep, obstacle_tracks
from pathbench.report.tables import ReportTable

# ----------------------------------------------------------------- table formats


def cell_text(value: object, fmt: str) -> str:
    """A cell as text: missing -> empty, floats with ``fmt``, infinities as inf."""
    if value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        text = format(float(value), fmt)
        return text[1:] if text.startswith("-") and float(text) == 0.0 else text  # no "-0.00"
    return str(value)


def _header(column: object) -> str:
    if isinstance(column, tuple):
        return " ".join(str(c) for c in column if str(c))
    return str(column)


def _numeric(series: pd.Series) -> bool:
    """Right-align a column holding numbers (possibly mixed with status words)."""
    return any(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
               and not (isinstance(v, float) and math.isnan(v)) for v in series)


def _cells(table: ReportTable) -> tuple[list[str], list[list[str]], list[bool]]:
    frame = table.frame
    header = [_header(c) for c in frame.columns]
    fmts = [table.format_of(c) for c in frame.columns]
    rows = [[cell_text(v, f) for v, f in zip(row, fmts, strict=True)]
            for row in frame.itertuples(index=False)]
    numeric = [_numeric(frame.iloc[:, i]) for i in range(frame.shape[1])]
    return header, rows, numeric


def to_markdown(table: ReportTable) -> str:
    """The table in GitHub-flavoured Markdown (numbers right-aligned)."""
    header, rows, numeric = _cells(table)
    esc = [[c.replace("|", "\\|") for c in r] for r in [header, *rows]]
    widths = [max(len(r[i]) for r in esc) for i in range(len(header))]

    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.rjust(w) if num else c.ljust(w)
                                 for c, w, num in zip(cells, widths, numeric, strict=True)) + " |"

    rule = "| " + " | ".join(("-" * (w - 1) + ":") if num else "-" * w
                             for w, num in zip(widths, numeric, strict=True)) + " |"
    return "\n".join([line(esc[0]), rule, *(line(r) for r in esc[1:])]) + "\n"


_TEX = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
        "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}


def tex_escape(text: str) -> str:
    return "".join(_TEX.get(ch, ch) for ch in text)


def to_latex(table: ReportTable) -> str:
    """The table as a LaTeX ``table`` (booktabs rules); column groups get a \\multicolumn row."""
    _, rows, numeric = _cells(table)
    cols = list(table.frame.columns)
    lines = [r"\begin{table}[htbp]", r"\centering", rf"\caption{{{tex_escape(table.title)}}}",
             rf"\label{{tab:{table.name}}}",
             r"\begin{tabular}{" + "".join("r" if n else "l" for n in numeric) + "}", r"\toprule"]
    if cols and isinstance(cols[0], tuple):
        groups: list[tuple[str, int, int]] = []  # label, first column (1-based), span
        for i, c in enumerate(cols):
            if groups and groups[-1][0] == c[0]:
                groups[-1] = (c[0], groups[-1][1], groups[-1][2] + 1)
            else:
                groups.append((c[0], i + 1, 1))
        lines.append(" & ".join(rf"\multicolumn{{{n}}}{{c}}{{{tex_escape(str(g))}}}" if n > 1
                                else tex_escape(str(g)) for g, _, n in groups) + r" \\")
        lines.extend(rf"\cmidrule(lr){{{s}-{s + n - 1}}}" for g, s, n in groups if str(g))
        labels = [str(c[-1]) for c in cols]
    else:
        labels = [str(c) for c in cols]
    lines.append(" & ".join(tex_escape(x) for x in labels) + r" \\")
    lines.append(r"\midrule")
    for r in rows:
        if r and r[0] == "Average" or (len(r) > 1 and r[1] == "Average"):
            lines.append(r"\midrule")
        lines.append(" & ".join(tex_escape(c) for c in r) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def to_csv(table: ReportTable) -> str:
    """The raw values as CSV (grouped headers joined by a space; floats to 10 digits)."""
    frame = table.frame.copy()
    frame.columns = [_header(c) for c in frame.columns]
    return frame.to_csv(index=False, float_format="%.10g", lineterminator="\n")


def markdown_block(table: ReportTable, level: int = 2) -> str:
    """Title, table and note, as a section of a Markdown document."""
    note = f"\n{table.note}\n" if table.note else ""
    return f"{'#' * level} {table.title}\n\n{to_markdown(table)}{note}"


def write_table(table: ReportTable, directory: Path) -> list[Path]:
    """``name``.md / .tex / .csv in ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, text in (("md", markdown_block(table, 1)), ("tex", to_latex(table)),
                      ("csv", to_csv(table))):
        path = directory / f"{table.name}.{ext}"
        path.write_text(text, encoding="utf-8")
        out.append(path)
    return out


def slug(text: str) -> str:
    """A file-name-safe form of an env or planner label."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_")


# ----------------------------------------------------------------- what a report holds


def report_tables(trials: pd.DataFrame) -> list[ReportTable]:
    """Summary, failures, paper vs pathbench (if a paper env ran), buckets, pairwise, trials."""
    pairs = tb.pairwise(trials)
    out = [tb.summary(trials), tb.failures(trials)]
    if set(trials["env"]) & {t.env for t in paper_values.TABLES}:
        out.append(tb.paper_comparison(trials, pairs))
    buckets = tb.by_bucket(trials)
    if buckets is not None:
        out.append(buckets)
    out.append(pairs)
    out += [tb.paper_layout(trials, env, name=f"trials_{slug(env)}")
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


def _tracks_or_note(sweep: Sweep, view: MapView, env: str) -> Callable[[pd.Series], list[dict]]:
    """Trial -> its obstacle tracks; a world that cannot be rebuilt leaves a note, not a crash."""
    def tracks(row: pd.Series) -> list[dict]:
        try:
            found = obstacle_tracks(row, view)
        except Exception as exc:
            sweep.notes.append(f"env {env}: the moving obstacles are not drawn: they could not "
                               f"be rebuilt faithfully ({type(exc).__name__}: {exc})")
            return []
        if found and not found[0]["times_recorded"]:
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
                tracks = _tracks_or_note(sweep, view, env) if dynamic else None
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


def _provenance(trials: pd.DataFrame) -> str:
    def values(col: str) -> str:
        if col not in trials:
            return "unknown"
        v = sorted({str(x) for x in trials[col].dropna()})
        return ", ".join(f"`{x}`" for x in v) or "unknown"

    return (f"{len(trials)} trials, {trials['env'].nunique()} envs, "
            f"{trials['planner'].nunique()} planners; pathbench {values('pathbench_version')}, "
            f"git {values('git_rev')}, on {values('cpu')}.")


def _table_links(written: list[ReportTable]) -> str:
    return "".join(f"- {t.title}: [md](tables/{t.name}.md), [tex](tables/{t.name}.tex), "
                   f"[csv](tables/{t.name}.csv)\n" for t in written)


def _figure_md(figs: Figures) -> str:
    return "".join(f"### {caption}\n\n![{caption}](figures/{name}.png)\n\n"
                   f"([svg](figures/{name}.svg))\n\n" for name, caption in figs)


def _notes(sweep: Sweep) -> str:
    return "".join(f"- {n}\n" for n in sorted(set(sweep.notes)))


STATISTICS = tb.__doc__.split("\n\n", 1)[1].strip() + "\n"


def write_report(sweep: Sweep, out: str | Path, with_figures: bool = True) -> Path:
    """The full report of a sweep into ``out``; returns its README.md."""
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
    shown = {"summary", "failures", "paper_vs_pathbench", "buckets"}
    parts = ["# pathbench report\n\n", _provenance(t), "\n\n"]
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

PAPER_COMMAND = ("pathbench -m experiment=paper_static hydra.sweep.dir=SWEEP\n"
                 "pathbench -m experiment=paper_dynamic hydra.sweep.dir=SWEEP\n"
                 "pathbench-report SWEEP --paper reports/paper")


def paper_table_as_printed(table: paper_values.PaperTable) -> ReportTable:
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
    return ReportTable(f"paper_table{table.number}_{table.env}", f"{table.title} (as printed)",
                       frame, {"Length": ".3f", "Time/s": ".3f", "Evaluation value f": ".3f"})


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
    parts = ["# Sun & Wang (2021), reproduced with pathbench\n\n",
             "Generated from saved trials by one command (the experiments, then the report):\n\n",
             f"```\n{PAPER_COMMAND}\n```\n\n", _provenance(t), "\n\n",
             markdown_block(comparison), "\n", markdown_block(hits)]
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
        summary = tb.summary(in_paper)
        summary = ReportTable("summary_paper_envs", "All planners on the paper's envs",
                              summary.frame, summary.formats, summary.note)
        write_table(summary, out / "tables")
        parts.append("\n" + markdown_block(summary))
        failed = tb.failures(in_paper)
        write_table(failed, out / "tables")
        parts.append("\n" + markdown_block(failed))
    if with_figures and not in_paper.empty:
        sub = Sweep(in_paper, sweep.maps, sweep.notes)
        figs = env_figures(sub, out / "figures", [e for e in paper_envs if e in set(t["env"])],
                           figures.palette(t["planner"]))
        parts += ["\n## Figures\n\n", _figure_md(figs)]
    if sweep.notes:
        parts += ["## Notes\n\n", _notes(sweep), "\n"]
    parts += ["## How the statistics are computed\n\n", STATISTICS]
    readme = out / "README.md"
    readme.write_text("".join(parts).rstrip("\n") + "\n", encoding="utf-8")
    return readme
