"""A multirun into a sweep folder whose every job is complete: nothing is launched.

``pathbench -m ... hydra.sweep.dir=DIR`` run again after its sweep finished would start
Hydra's launcher, which composes every job again (twice: the sweeper checks each, then its
worker composes it) and starts each in a worker, to find that it has nothing to do (0.1 s a
job on an idle machine, 0.4 s under load). Instead, before Hydra starts, each job's folder
(DIR and the subdir Hydra gives job #num, from the job's config as the launcher sets it) is
looked at with the rule the job itself applies (app.nothing_left: the folder holds this
configuration and every one of its trials). When every job has nothing left, the command
prints each job's line (as the job would), one line saying nothing was launched, and ends
as the multirun ends: its callbacks' ``on_multirun_end`` (the sweep's summary and report,
or the line saying the report is up to date). A job with trials left, a folder not made
yet (a new sweep, a time-stamped DIR) or a folder it cannot read: the multirun launches as
before, and its complete jobs are cheap no-ops.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from omegaconf import DictConfig, open_dict, read_write

from pathbench.errors import PathbenchError


@dataclass
class CompleteSweep:
    """A multirun whose every job has nothing left: its config, folder and jobs' lines."""

    config: DictConfig
    folder: Path
    lines: list[str]

    def finish(self) -> None:
        """Print the jobs' lines, that nothing was launched, and the end of the multirun."""
        from hydra._internal.callbacks import Callbacks

        for line in self.lines:
            print(line)
        n = len(self.lines)
        print(f"pathbench: all {n} job{'s' * (n != 1)} of this multirun are complete in "
              f"{self.folder}: nothing was launched", flush=True)
        Callbacks(self.config).on_multirun_end(config=self.config,
                                               config_name=self.config.hydra.job.config_name)


def complete_sweep(config_dir: Path, argv: list[str]) -> CompleteSweep | None:
    """The multirun ``pathbench ARGV`` when every one of its jobs has nothing left to run in
    its folder (each job's settings checked, as check_command_line checks them); None when
    ARGV is no multirun, or some job has trials to run."""
    from pathbench.settings.compose import check_config, multirun_jobs

    if not {"-m", "--multirun"} & set(argv):
        return None
    config, folder, lines = None, None, []
    for base, cfg, where in multirun_jobs(config_dir, argv):
        config = base
        folder = Path(str(cfg.hydra.sweep.dir))
        if not folder.is_dir():
            return None
        from pathbench.app import nothing_left  # (pandas, the store) once a sweep folder is there

        check_config(cfg, where)
        out_dir = Path(os.path.abspath(folder / str(cfg.hydra.sweep.subdir)))  # as run_job's
        with read_write(cfg), open_dict(cfg):
            del cfg["hydra"]  # the job's own config, as Hydra hands it to the job
        try:
            line = nothing_left(cfg, out_dir, folder)
        except PathbenchError:  # e.g. a map it cannot read: the job says so when it runs
            return None
        if line is None:
            return None
        lines.append(line)
    return None if config is None else CompleteSweep(config, folder, lines)
