"""``pathbench --dry-run ARGS``: the jobs and trials ``pathbench ARGS`` would run, and exit.

Every job is composed as Hydra's basic sweeper composes it and expanded into its trials as
app.run_job expands them (runner.JobTrials, whose optimal lengths are never needed), so the
counts are those of the run: a job's trials are the rows its trials.parquet will hold, and
"to run" leaves out the trials the sweep has recorded already (resume). Nothing is written.
``python -m pathbench.dry_run ARGS`` prints the same counts as JSON (the sweep's progress
line reads them, pathbench/progress.py).
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from pathbench.resources import config_dir


@dataclass(frozen=True)
class JobCount:
    """One job of a command line: what it is, where it writes, how many trials."""

    num: int
    where: str  # the job's swept overrides ("" in a single run)
    out_dir: str
    subdir: str  # the job's folder name in the sweep ("" in a single run)
    scenarios: int
    trials: int  # rows of its trials.parquet after the run
    recorded: int  # of those, recorded already (resume)
    note: str = ""  # why it runs nothing, when it does not

    @property
    def to_run(self) -> int:
        return self.trials - self.recorded


def _out_dirs(cfg: DictConfig) -> tuple[Path, Path | None, str]:
    """(job folder, sweep folder or None, folder name in the sweep) as Hydra will make them."""
    if str(cfg.hydra.mode) == "RunMode.MULTIRUN":
        sweep = Path(str(cfg.hydra.sweep.dir))
        subdir = str(cfg.hydra.sweep.subdir)
        return sweep / subdir, sweep, subdir
    return Path(str(cfg.hydra.run.dir)), None, ""


def _recorded(out_dir: Path, sweep_dir: Path | None, job: Any) -> int:
    """How many of the trials of ``job`` (a runner.JobTrials) the sweep holds already
    (app.run_job's resume rule, app.trials_left)."""
    from pathbench.app import trials_left
    from pathbench.results import is_job_folder, resume_keys
    from pathbench.resume_keys import ResumeKeys

    if not len(job):
        return 0
    held = resume_keys(out_dir) if is_job_folder(out_dir) else ResumeKeys()
    return len(job) - sum(len(t) for t in trials_left(job, held, out_dir, sweep_dir))


def count_job(cfg: DictConfig, num: int, where: str, envs: dict[str, Any]) -> JobCount:
    """The trials of one composed job; ``envs`` caches built environments by their config."""
    from pathbench.envs import build_environment, canonical_json
    from pathbench.planners.registry import planner_class
    from pathbench.runner import JobTrials
    from pathbench.settings.compose import plain

    out_dir, sweep_dir, subdir = _out_dirs(cfg)
    job = plain(cfg)
    env_cfg, planner, run = job["env"], job["planner"], job["runner"]
    cls = planner_class(str(planner["name"]))
    kind = str(env_cfg.get("kind", "static"))
    if kind not in cls.env_kinds:
        return JobCount(num, where, str(out_dir), subdir, 0, 0, 0,
                        f"{cls.name} does not apply to {kind} env {env_cfg['name']}")
    key = canonical_json(env_cfg)
    if key not in envs:
        envs[key] = build_environment(env_cfg)
    trials = JobTrials(cls, planner.get("params") or {}, env_cfg, trials=int(run["trials"]),
                       base_seed=int(job.get("seed", 0)), smooth=str(job.get("smooth", "none")),
                       label=str(planner.get("label") or cls.name), env=envs[key])
    return JobCount(num, where, str(out_dir), subdir, len(envs[key].queries), len(trials),
                    _recorded(out_dir, sweep_dir, trials))


def count_jobs(argv: list[str]) -> list[JobCount]:
    """Every job ``pathbench ARGV`` would run (ARGV as expanded by arguments.expand_arguments),
    each checked as before a run (a bad setting raises its one-line PathbenchError)."""
    from pathbench.errors import ConfigError
    from pathbench.settings.compose import _BASIC_SWEEPER, check_config, job_configs

    envs: dict[str, Any] = {}
    out = []
    jobs = job_configs(config_dir(), argv, every_job=True)
    for num, (cfg, _concurrent, where) in enumerate(jobs):
        multirun = str(cfg.hydra.mode) == "RunMode.MULTIRUN"
        if multirun and OmegaConf.select(cfg, "hydra.sweeper._target_") != _BASIC_SWEEPER:
            raise ConfigError(f"--dry-run counts the jobs of Hydra's basic sweeper only; "
                              f"hydra.sweeper is {OmegaConf.select(cfg, 'hydra.sweeper._target_')}")
        check_config(cfg, where)  # every job's settings, as check_command_line checks them
        out.append(count_job(cfg, num, where, envs))
    return out


def render(jobs: list[JobCount]) -> str:
    """The dry run's text: a line per job, then the totals."""
    trials = sum(j.trials for j in jobs)
    recorded = sum(j.recorded for j in jobs)
    width = max((len(j.where) for j in jobs), default=0)
    lines = []
    for j in jobs:
        per = j.trials // max(j.scenarios, 1)
        what = (f"{j.trials} trials ({j.scenarios} scenario{'s' * (j.scenarios != 1)} x {per})"
                if not j.note else f"0 trials ({j.note})")
        if j.recorded:
            what += f", {j.recorded} already recorded"
        lines.append(f"  #{j.num:<3} {j.where:<{width}}  {what}  -> {j.out_dir}")
    lines.append(f"dry run: {len(jobs)} job{'s' * (len(jobs) != 1)}, {trials} trials "
                 f"({trials - recorded} to run, {recorded} already recorded); nothing was run")
    return "\n".join(lines)


def main() -> None:
    """``python -m pathbench.dry_run ARGS``: the counts as JSON, one object per job."""
    from pathbench.arguments import expand_arguments, register_plugin_planner_configs
    from pathbench.console import reporting_errors

    register_plugin_planner_configs()
    jobs = reporting_errors("pathbench", lambda: count_jobs(expand_arguments(sys.argv[1:])))
    print(json.dumps([asdict(j) for j in jobs]))


if __name__ == "__main__":
    main()
