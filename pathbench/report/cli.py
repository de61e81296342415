"""``pathbench-report SWEEP_DIR [--out DIR] [--paper DIR] [--no-figures] [--html]``.

Reads only the saved results of a sweep (or run) folder, so any old sweep can be
reported again; the same trials give the same tables, byte for byte.
"""

from __future__ import annotations

import argparse
import os
import sys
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
  pathbench-report SWEEP --html                             also SWEEP/report/index.html"""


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
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pathbench-report``; exit status 2 when the folder holds no trials or
    pathbench finds its content wrong (one line on stderr)."""
    args = parser().parse_args(argv)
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


if __name__ == "__main__":
    sys.exit(main())
