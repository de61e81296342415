"""Hydra callbacks: the summary table and the full report at the end of every multirun."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from pathbench.results import load_sweep
from pathbench.summary import write_summary


class SweepSummary(Callback):
    """Print the env x planner summary, write summary.md / summary.csv in the sweep folder,
    and the full report (``pathbench-report``) into SWEEP/report."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep = Path(config.hydra.sweep.dir)
        try:
            trials = load_sweep(sweep)
        except FileNotFoundError:
            print(f"no trials were recorded under {sweep}")
            return
        _, text = write_summary(trials, sweep)
        print(f"\nSummary of {sweep} ({len(trials)} trials):\n{text}")
        from pathbench.report import load, write_report

        try:
            readme = write_report(load(sweep), sweep / "report")
        except Exception as exc:  # the trials are saved; a failed report must not hide them
            print(f"the report of {sweep} failed ({type(exc).__name__}: {exc}); "
                  f"retry with: pathbench-report {sweep}")
            return
        print(f"report: {readme}")
