"""Console scripts. ``pathbench`` is a Hydra app over conf/ (packaged as pathbench/conf).

``planner=all`` and ``env=all`` are expanded here, before Hydra parses the command line,
into the comma list of every option (with ``--config-dir DIR``, DIR's options too), and a
comma list turns on ``-m`` (multirun). Every job's settings are then checked
(pathbench.settings) before Hydra starts, and a multirun into a sweep folder whose every
job is complete launches nothing (pathbench/complete_sweep.py); pathbench's own errors
print as one line, ``pathbench: error: ...``, and exit with status 2
(``HYDRA_FULL_ERROR=1`` shows the traceback instead). ``--dry-run`` counts the jobs and
trials and exits (pathbench/dry_run.py); a first word from SUBCOMMANDS (``list``,
``describe``, ``data``) runs that command instead of Hydra.
"""

from __future__ import annotations

import importlib
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from pathbench.arguments import (  # noqa: F401  (expand_arguments, group_options: public)
    expand_arguments,
    group_options,
    register_plugin_planner_configs,
)
from pathbench.console import reporting_errors
from pathbench.resources import config_dir, register_resolvers

register_resolvers()

# pathbench WORD ...: WORD's command ("module:function", called with the rest of the line,
# returning the exit status) instead of the Hydra app.
SUBCOMMANDS = {
    "list": "pathbench.catalog:list_command",
    "describe": "pathbench.catalog:describe_command",
    "data": "pathbench.data_cli:main",
}


HELP_EXAMPLES = """\
  pathbench planner=astar env=env1                     one planner on one env
  pathbench planner=all env=env1,env2                  a sweep (a comma list turns on -m)
  pathbench --dry-run planner=all env=env1,env2        its jobs and trial counts; runs nothing
  pathbench list planners                              planners (also: envs, experiments)
  pathbench describe aco                               a planner's parameters and defaults
  pathbench -m experiment=paper_static                 the paper's static comparison
  pathbench planner=aco env=random runner=quick seed=3 env.params.density=0.3
  pathbench --config-dir ./conf planner=my_tuned       your own configs (./conf/planner/...)
  pathbench --cfg job planner=astar                    show the composed config, run nothing
  pathbench-report multirun/DATE/TIME                  tables and figures of a sweep
  pathbench-report NEW --against OLD                   what changed between two sweeps"""


def help_text() -> str:
    """``pathbench --help``: examples, the config groups and their options, the settings."""
    groups = [textwrap.fill(", ".join(group_options(g)), width=96,
                            initial_indent=f"  {g + ':':<12}", subsequent_indent=" " * 14)
              for g in ("planner", "env", "runner", "experiment")]
    return "\n".join([
        "usage: pathbench [-m] [--dry-run] [GROUP=OPTION ...] [KEY=VALUE ...] [HYDRA OPTIONS]",
        f"       pathbench {'|'.join(SUBCOMMANDS)} ...   (pathbench list --help)", "",
        "Run path planners on environments; every trial is a row of trials.parquet.", "",
        "examples:", HELP_EXAMPLES, "",
        "config groups (GROUP=OPTION; a comma list or 'all' sweeps):", *groups,
        "  hydra/launcher: joblib (default; a sweep's jobs side by side), slurm", "",
        "settings (KEY=VALUE), each checked before the first trial:",
        "  seed=INT (>= 0)   smooth=none|bspline   runner.trials=INT (>= 1)",
        "  runner.n_jobs=auto|INT   runner.timeout_s=SECONDS|null   runner.memory_limit_mb=MIB",
        "  runner.timing=shared|isolated (isolated: timed jobs one at a time, for published times)",
        "  planner.params.NAME=VALUE   env.select.mode=all|first|buckets|sample   env.KEY=VALUE",
        "  (the keys of each option: conf/*/OPTION.yaml, or pathbench --cfg job GROUP=OPTION)", "",
        "A config is code: Hydra callbacks and _target_ entries run Python. Use only configs "
        "you trust.",
        "Hydra's own options (--cfg, --info, --multirun, --config-dir ...): pathbench --hydra-help",
    ])


@hydra.main(config_path=str(config_dir()), config_name="config", version_base="1.3")
def _pathbench(cfg: DictConfig) -> None:
    from pathbench.app import run_job

    hc = HydraConfig.get()
    multirun = str(hc.mode) == "RunMode.MULTIRUN"
    sweep_dir = Path(hc.sweep.dir) if multirun else None
    where = f"job #{hc.job.num} ({hc.job.override_dirname})" if multirun else ""
    out = reporting_errors("pathbench",
                           lambda: run_job(cfg, Path(hc.runtime.output_dir), sweep_dir), where)
    if out is not None and not multirun:
        from pathbench.analysis.end_of_run import print_summary

        print_summary(out.parent)


def subcommand(word: str) -> Callable[[list[str]], int]:
    """The function SUBCOMMANDS names for ``word``."""
    module, _, function = SUBCOMMANDS[word].partition(":")
    return getattr(importlib.import_module(module), function)


def dry_run(argv: list[str]) -> None:
    """Print every job of ARGV with its trial counts (pathbench/dry_run.py)."""
    from pathbench.dry_run import count_jobs, render

    print(render(reporting_errors("pathbench", lambda: count_jobs(argv))))


def main() -> None:
    """Entry point of the ``pathbench`` command."""
    from pathbench.complete_sweep import complete_sweep
    from pathbench.settings.compose import check_command_line

    argv = sys.argv[1:]
    if argv and argv[0] in SUBCOMMANDS:
        sys.exit(reporting_errors("pathbench", lambda: subcommand(argv[0])(argv[1:])))
    if {"-h", "--help"} & set(argv):
        print(help_text())
        sys.exit(0)
    register_plugin_planner_configs()
    argv = expand_arguments([a for a in argv if a != "--dry-run"])
    if "--dry-run" in sys.argv[1:]:  # composes and checks every job itself
        dry_run(argv)
        sys.exit(0)
    done = reporting_errors("pathbench", lambda: complete_sweep(config_dir(), argv))
    if done is not None:  # a multirun into a sweep whose every job is complete
        done.finish()
        sys.exit(0)
    jobs = reporting_errors("pathbench", lambda: check_command_line(config_dir(), argv))
    if jobs:
        from pathbench.jit_cache import compile_notice

        notice = compile_notice()
        if notice:
            print(notice, file=sys.stderr, flush=True)
    sys.argv = [sys.argv[0], *argv]
    _pathbench()
