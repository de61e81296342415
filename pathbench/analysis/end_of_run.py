"""The table a run prints when it ends: the sweep's summary (``analysis.summary``), written
as summary.md and summary.csv beside its jobs."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from pathbench.results import written_after_trials

if TYPE_CHECKING:
    from pathbench.analysis.sweep import Sweep


def print_summary(directory: str | Path, sweep: Sweep | None = None) -> Path | None:
    """Summarise the trials under ``directory`` (``sweep``, when already loaded from it):
    print the table, write summary.md (the short view) and summary.csv (every column); None
    when no trial was recorded. A summary.md newer than every trials file is printed as it
    is (a resume that ran nothing reads no trials, nor imports pandas)."""
    folder = Path(directory)
    if sweep is None and written_after_trials(folder / "summary.md", folder):
        print(f"\nSummary of {folder} (no trial recorded since it was written):\n"
              f"{(folder / 'summary.md').read_text()}")
        return folder / "summary.md"
    from pathbench.analysis.render import to_csv, to_markdown
    from pathbench.analysis.summary import COLUMNS, short, summary
    from pathbench.analysis.sweep import load

    if sweep is None:
        try:
            sweep = load(folder, with_maps=False, with_lists=False, columns=COLUMNS)
        except FileNotFoundError:
            print(f"no trials were recorded under {folder}")
            return None
    table = summary(sweep.trials)
    text = to_markdown(short(table))
    (folder / "summary.md").write_text(text)
    (folder / "summary.csv").write_text(to_csv(table))
    print(f"\nSummary of {folder} ({len(sweep.trials)} trials):\n{text}")
    return folder / "summary.md"
