"""``pathbench-report SWEEP_DIR [--out DIR] [--paper DIR] [--no-figures] [--html]``.

Reads only the saved results of a sweep (or run) folder, so any old sweep can be
reported again; the same trials give the same tables, byte for byte.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from pathlib import Path

from pathbench.analysis.sweep import load
from pathbench.console import EXIT_BAD_INPUT
from pathbench.errors import PathbenchError
from pathbench.report.render import PAPER_COMMAND, write_paper_report, write_report

PROGRAM = "pathbench-report"


EXAMPLES = """examples:
  pathbench-report multirun/2026-01-01/12-00-00             report into SWEEP_DIR/report
  pathbench-report outputs/2026-01-01/12-00-00 --out rep    a single run, report into rep/
  pathbench-report SWEEP --no-figures                       tables only (fast)
  pathbench-report SWEEP --html                             also SWEEP/report/index.html
  pathbench-report NEW --against OLD                        what changed: a regression table
  pathbench-report SWEEP --animate planner=hybrid,trial=0   a trial as a GIF (--out X.mp4)"""


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROGRAM,
        description="Tables (Markdown, LaTeX, CSV), statistics and figures of a pathbench sweep.",
        epilog=f"{EXAMPLES}\n\nThe paper's reproduction:\n"
               f"  {PAPER_COMMAND.replace(chr(10), chr(10) + '  ')}",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep_dir", type=Path, help="a sweep (multirun) or run folder")
    p.add_argument("--out", type=Path, default=None,
                   help="where to write the report (default: SWEEP_DIR/report)")
    p.add_argument("--paper", type=Path, default=None, metavar="DIR",
                   help="also write the paper's reproduction (Tables 1-4, paper vs pathbench, "
                        "key figures, README.md) into DIR, e.g. reports/paper")
    p.add_argument("--no-figures", action="store_true", help="tables only")
    p.add_argument("--html", action="store_true",
                   help="also write the results browser OUT/index.html: sortable, filterable "
                        "tables, the figures and a trial view, self-contained (no server)")
    p.add_argument("--merge", action="store_true",
                   help="report every sweep under SWEEP_DIR together (refused otherwise)")
    p.add_argument("--against", type=Path, default=None, metavar="OLD",
                   help="compare SWEEP_DIR with the sweep OLD instead (per env, planner, map "
                        "and metric; written to --out, default SWEEP_DIR/report/against)")
    p.add_argument("--threshold", type=float, default=5.0, metavar="PCT",
                   help="with --against: flag changes larger than this many %% (default 5)")
    p.add_argument("--alpha", type=float, default=0.05,
                   help="with --against: flag Holm-adjusted p below this (default 0.05)")
    p.add_argument("--animate", default=None, metavar="TRIAL",
                   help="write a GIF (or --out FILE.mp4, with ffmpeg) of the first trial "
                        "matching TRIAL = KEY=VALUE,... (planner, env, scenario_id, trial): a "
                        "dynamic travel with its obstacles and re-plans, or a grid search's "
                        "expansion order")
    return p


def animate(args: argparse.Namespace) -> int:
    """``--animate TRIAL``: the trial's animation, and where it went."""
    from pathbench.report.animate import animate_trial

    file, frames, row = animate_trial(args.sweep_dir, args.animate, args.out)
    print(f"animation of {row['planner']} on {row['env']} (scenario {int(row['scenario_id'])}, "
          f"trial {int(row['trial'])}): {frames} frames -> {file}")
    return 0


def against(args: argparse.Namespace) -> int:
    """``--against OLD``: the regression table of SWEEP_DIR against OLD, and its flags."""
    from pathbench.report.compare import flagged_lines, write_comparison

    new = load(args.sweep_dir, with_maps=False, merge=args.merge)
    old = load(args.against, with_maps=False, merge=args.merge)
    out = args.out if args.out is not None else args.sweep_dir / "report" / "against"
    readme, table, notes = write_comparison(new, old, out, str(args.sweep_dir),
                                            str(args.against), args.alpha, args.threshold)
    for line in [*notes, *flagged_lines(table)]:
        print(line)
    flagged = int((table.frame["flag"] != "").sum())
    print(f"{flagged} of {len(table.frame)} comparisons flagged -> {readme}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pathbench-report``; exit status 2 when the folder holds no trials or
    pathbench finds its content wrong (one line on stderr)."""
    args = parser().parse_args(argv)
    if args.against is not None:
        return _reporting(lambda: against(args))
    if args.animate is not None:
        return _reporting(lambda: animate(args))
    try:
        sweep = load(args.sweep_dir, with_maps=not args.no_figures, merge=args.merge)
    except (FileNotFoundError, ValueError, PathbenchError) as exc:
        if os.environ.get("HYDRA_FULL_ERROR") == "1":
            raise
        print(f"{PROGRAM}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = args.out if args.out is not None else args.sweep_dir / "report"
    readme = write_report(sweep, out, with_figures=not args.no_figures, with_html=args.html)
    print(f"report of {len(sweep.trials)} trials -> {readme}")
    if args.html:
        print(f"results browser -> {out / 'index.html'}")
    if args.paper is not None:
        paper = write_paper_report(sweep, args.paper, with_figures=not args.no_figures)
        print(f"the paper's reproduction -> {paper}")
    return 0


def _reporting(call: Callable[[], int]) -> int:
    """``call()``; a folder without trials or with wrong content: one line, exit status 2."""
    try:
        return call()
    except (FileNotFoundError, ValueError, PathbenchError) as exc:
        if os.environ.get("HYDRA_FULL_ERROR") == "1":
            raise
        print(f"{PROGRAM}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
