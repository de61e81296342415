"""Every job of a ``pathbench`` command line, composed as Hydra will compose it, and checked.

Run before Hydra starts, so a bad value fails before any job folder is made or any trial
runs. In a multirun, jobs are composed the way Hydra's basic sweeper composes them (the
sweeper's ``params`` from an experiment, then the command line), but not all of them:
every value of every swept key is checked once, in the job that takes it and the first
value of every other swept key (13 + 10 - 1 jobs for ``planner=all env=all``, not 130; a
job costs Hydra about 0.1 s to compose). A bad value, or a bad option file, so fails before
any job starts; a combination that is bad in one job only (rare: each value passed once)
fails that job, in one line, when its run_job checks it. Hydra's own composition errors (an
unknown option, a key not in the config) become one line too.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf, open_dict

from pathbench.errors import ConfigError, MissingExtraError, PathbenchError
from pathbench.settings.job import check_job

CONFIG_NAME = "config"
_SLURM_PLUGIN = "hydra_plugins.hydra_submitit_launcher"
_BASIC_SWEEPER = "hydra._internal.core_plugins.basic_sweeper.BasicSweeper"


def _require_launcher_plugin(overrides: list[str]) -> None:
    for arg in overrides:
        key, _, value = arg.partition("=")
        if key.lstrip("+~") == "hydra/launcher" and ("slurm" in value or "submitit" in value):
            if importlib.util.find_spec(_SLURM_PLUGIN) is None:
                raise MissingExtraError(f"hydra/launcher={value}", "slurm",
                                        "hydra-submitit-launcher")


def config_dir_argument(argv: list[str]) -> str | None:
    """The value of Hydra's ``--config-dir``/``-cd`` in ARGV, if any."""
    for i, arg in enumerate(argv):
        for flag in ("--config-dir", "-cd"):
            if arg == flag and i + 1 < len(argv):
                return argv[i + 1]
            if arg.startswith(flag + "="):
                return arg.partition("=")[2]
    return None


def job_configs(config_dir: Path, argv: list[str], config_name: str = CONFIG_NAME,
                task_name: str = "pathbench",
                every_job: bool = False) -> Iterator[tuple[DictConfig, int, str]]:
    """(config, jobs running at once, the job's overrides in a multirun) of the jobs the
    Hydra app over ``config_dir`` would run for ARGV: the covering jobs, or with
    ``every_job`` each job in Hydra's order with its ``hydra.job.num`` (for ``--dry-run``);
    nothing when ARGV runs no job (``--help``, ``--cfg``, ...). Another sweeper than the
    basic one gives the base config only (its jobs are its choice)."""
    from hydra._internal.hydra import Hydra
    from hydra._internal.utils import create_config_search_path, get_args_parser
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from hydra.types import RunMode
    from omegaconf.errors import OmegaConfBaseException

    args = get_args_parser().parse_args(argv)
    if args.help or args.hydra_help or args.cfg or args.info or args.shell_completion:
        return
    _require_launcher_plugin(args.overrides)
    search_path = create_config_search_path(str(config_dir))
    if args.config_dir is not None:
        search_path.prepend("command-line", f"file://{os.path.abspath(args.config_dir)}")
    name = args.config_name or config_name
    GlobalHydra.instance().clear()
    try:
        hydra = Hydra.create_main_hydra2(task_name=task_name, config_search_path=search_path)
        mode = RunMode.MULTIRUN if args.multirun else RunMode.RUN
        base = hydra.compose_config(name, args.overrides, run_mode=mode)
        if not args.multirun and str(base.hydra.mode) != "RunMode.MULTIRUN":
            yield base, 1, ""
            return
        n_jobs = OmegaConf.select(base, "hydra.launcher.n_jobs", default=1)
        concurrent = (os.cpu_count() or 1) if n_jobs in (None, -1) else max(1, int(n_jobs))
        if OmegaConf.select(base, "hydra.sweeper._target_") != _BASIC_SWEEPER:
            yield base, concurrent, ""  # another sweeper chooses the values: check the rest
            return
        params = [f"{k}={v}" for k, v in (base.hydra.sweeper.get("params") or {}).items()]
        overrides = OverridesParser.create().parse_overrides(params + list(args.overrides))
        jobs = all_jobs(overrides) if every_job else covering_jobs(overrides)
        for num, (job, where) in enumerate(jobs):
            cfg = hydra.config_loader.load_sweep_config(base, job)
            if every_job:  # as the launcher sets them
                with open_dict(cfg):
                    cfg.hydra.job.num = num
                    cfg.hydra.mode = RunMode.MULTIRUN
            yield cfg, concurrent, where
    except (HydraException, OmegaConfBaseException) as exc:
        raise ConfigError(one_line(str(exc))) from exc
    finally:
        GlobalHydra.instance().clear()


def covering_jobs(overrides: list[Any]) -> list[tuple[list[str], str]]:
    """(overrides, the swept ones as text) of jobs that take every value of every swept key
    once, the other swept keys at their first value; a later override of a key replaces an
    earlier one, as in Hydra's basic sweeper."""
    values: dict[str, list[str]] = {}
    for o in overrides:
        key = o.get_key_element()
        if o.is_sweep_override() and o.is_discrete_sweep():
            values[key] = [f"{key}={v}" for v in o.sweep_string_iterator()]
        else:
            values[key] = [f"{key}={o.get_value_element_as_str()}"]
    first = [v[0] for v in values.values()]
    jobs = [first]
    for i, options in enumerate(values.values()):
        jobs += [first[:i] + [option] + first[i + 1:] for option in options[1:]]
    swept = [i for i, v in enumerate(values.values()) if len(v) > 1]
    return [(job, " ".join(job[i] for i in swept)) for job in jobs]


def all_jobs(overrides: list[Any]) -> list[tuple[list[str], str]]:
    """(overrides, the swept ones as text) of every job of the basic sweeper, in its order."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper

    jobs = BasicSweeper.split_arguments(overrides, None)[0]
    swept = {o.get_key_element() for o in overrides if o.is_sweep_override()}
    return [(job, " ".join(o for o in job if o.partition("=")[0] in swept)) for job in jobs]


def one_line(message: str) -> str:
    """Hydra's multi-line message (a list of options one per line) as one line."""
    message = message.split("Config search path:")[0]  # Hydra's search path: not the problem
    lines = [line.strip() for line in message.splitlines() if line.strip()]
    return " ".join(line if line.endswith(":") or i == 0 else line + ","
                    for i, line in enumerate(lines)).rstrip(",")


def plain(cfg: DictConfig) -> dict[str, Any]:
    """A job config without its ``hydra`` node, resolved, as plain Python data."""
    keys = [k for k in cfg if k != "hydra"]
    return OmegaConf.to_container(OmegaConf.masked_copy(cfg, keys), resolve=True)


def check_command_line(config_dir: Path, argv: list[str]) -> int:
    """Check every job of ``pathbench ARGV``; returns how many were checked."""
    n = 0
    for cfg, _concurrent, where in job_configs(config_dir, argv):
        try:
            check_job(plain(cfg))
        except PathbenchError as exc:
            if not where:
                raise
            raise ConfigError(f"in the job {where}: {exc}") from exc
        n += 1
    return n
