"""Hydra callbacks: the sweep's progress line while a multirun runs; the summary table and
the full report at its end."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from pathbench.results import written_after_trials


class SweepSummary(Callback):
    """Print the env x planner summary, write summary.md / summary.csv in the sweep folder,
    and the full report (``pathbench-report``) into SWEEP/report."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from pathbench.analysis.end_of_run import print_summary

        sweep = Path(config.hydra.sweep.dir)
        if written_after_trials(sweep / "report" / "README.md", sweep):
            print_summary(sweep)  # the saved summary.md, when it is up to date too
            print(f"report: {sweep / 'report'} is up to date (no trial of this sweep is newer)")
            return
        from pathbench.analysis.sweep import load  # pandas, scipy.stats: not for a report
        from pathbench.report import write_report  # that is up to date

        try:
            loaded = load(sweep)  # once, for the summary and the report
        except FileNotFoundError:
            print(f"no trials were recorded under {sweep}")
            return
        except Exception as exc:  # the trials are saved; print them, say why no report
            print_summary(sweep)
            print(f"the report of {sweep} failed ({type(exc).__name__}: {exc}); "
                  f"retry with: pathbench-report {sweep}")
            return
        print_summary(sweep, loaded)
        try:
            readme = write_report(loaded, sweep / "report")
        except Exception as exc:  # the trials are saved; a failed report must not hide them
            print(f"the report of {sweep} failed ({type(exc).__name__}: {exc}); "
                  f"retry with: pathbench-report {sweep}")
            return
        print(f"report: {readme}")


class SweepProgress(Callback):
    """One line for the whole sweep (pathbench/progress.py): recorded/total trials, rate,
    time left; plain lines off a terminal. Off with ``runner.progress=false``. The launcher
    pickles callbacks to its workers, so the monitor lives in pathbench.progress, by sweep."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        if OmegaConf.select(config, "runner.progress", default=True):
            from pathbench.progress import start_sweep_monitor

            start_sweep_monitor(Path(config.hydra.sweep.dir), sys.argv[1:])

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from pathbench.progress import stop_sweep_monitor

        stop_sweep_monitor(Path(config.hydra.sweep.dir))
