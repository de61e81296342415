"""Every job of a ``pathbench`` command line, composed as Hydra will compose it, and checked.

Run before Hydra starts, so a bad value fails before any job folder is made or any trial
runs. In a multirun, jobs are composed the way Hydra's basic sweeper composes them (the
sweeper's ``params`` from an experiment, then the command line), but not all of them:
every value of every swept key is checked once, in the job that takes it and the first
value of every other swept key (13 + 10 - 1 jobs for ``planner=all env=all``, not 130; a
job costs Hydra about 0.1 s to compose). A bad value, or a bad option file, so fails before
any job starts; a combination that is bad in one job only (rare: each value passed once)
fails that job, in one line, when its run_job checks it. Hydra's own composition errors (an
unknown option) become one line too; a key not in the config (``runner.trails=2``) is
composed again as ``+KEY=VALUE``, so the checks' line names the closest key and the allowed
ones instead of Hydra's advice to append it.

Hydra composes each job from scratch (its defaults tree, every yaml file, the merges: 0.1 s,
0.4 s under load); jobs that differ in values only (``env.first_seed=0..127``) share that
work here: ``SweepConfigs`` composes once per choice of config groups and applies each job's
value overrides to a copy, with Hydra's own functions, as its ``load_sweep_config`` does.
"""

from __future__ import annotations

import copy
import importlib.util
import os
import re
from collections import Counter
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
    for cfg, concurrent, where, _base in _configs(config_dir, argv, config_name, task_name,
                                                  every_job):
        yield cfg, concurrent, where


def multirun_jobs(config_dir: Path, argv: list[str]) -> Iterator[tuple[DictConfig, DictConfig,
                                                                       str]]:
    """(the multirun's own config, a job's config, its swept overrides) of every job of the
    ``pathbench ARGV`` multirun in Hydra's order, numbered as its launcher numbers them;
    nothing when ARGV is no multirun of Hydra's basic sweeper."""
    for cfg, _concurrent, where, base in _configs(config_dir, argv, CONFIG_NAME, "pathbench",
                                                  every_job=True):
        if cfg is base:
            return
        yield base, cfg, where


def _configs(config_dir: Path, argv: list[str], config_name: str, task_name: str,
             every_job: bool) -> Iterator[tuple[DictConfig, int, str, DictConfig]]:
    """job_configs' items, each with the command's own (base) config."""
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
            yield base, 1, "", base
            return
        n_jobs = OmegaConf.select(base, "hydra.launcher.n_jobs", default=1)
        concurrent = (os.cpu_count() or 1) if n_jobs in (None, -1) else max(1, int(n_jobs))
        if OmegaConf.select(base, "hydra.sweeper._target_") != _BASIC_SWEEPER:
            yield base, concurrent, "", base  # another sweeper chooses the values: check the rest
            return
        # the basic sweeper's arguments: its params, then the command line's task overrides
        params = [f"{k}={v}" for k, v in (base.hydra.sweeper.get("params") or {}).items()]
        task = OmegaConf.to_container(base.hydra.overrides.task, resolve=False)
        overrides = OverridesParser.create(config_loader=hydra.config_loader).parse_overrides(
            params + list(task))
        jobs = all_jobs(overrides) if every_job else covering_jobs(overrides)
        configs = SweepConfigs(hydra.config_loader, base, [job for job, _ in jobs])
        for num, (job, where) in enumerate(jobs):
            cfg = configs.compose(job)
            if every_job:  # as the launcher sets them
                with open_dict(cfg):
                    cfg.hydra.job.id = f"{cfg.hydra.job.name}_{num}"
                    cfg.hydra.job.num = num
                    cfg.hydra.mode = RunMode.MULTIRUN
            yield cfg, concurrent, where, base
    except (HydraException, OmegaConfBaseException) as exc:
        added = _key_added(argv, exc)
        if added is not None:  # the checks name the key and the closest one
            for cfg, _, where, _ in _configs(config_dir, added, config_name, task_name, False):
                check_config(cfg, where)
        raise ConfigError(one_line(str(exc))) from exc
    finally:
        GlobalHydra.instance().clear()


def _key_added(argv: list[str], exc: Exception) -> list[str] | None:
    """``argv`` with the override Hydra "could not override" (its node has no such key: a
    typo, as a rule) written ``+KEY=VALUE``, as Hydra advises; None for any other error.
    Composed so, the job's settings checks say what is wrong with the key, the closest
    allowed one and all of them, which Hydra's advice alone does not."""
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError

    match = re.match(r"Could not override '([^']+)'", str(exc))
    if match is None or not isinstance(exc.__cause__, ConfigAttributeError | ConfigKeyError):
        return None
    at = [i for i, a in enumerate(argv) if a.split("=", 1)[0] == match.group(1)]
    if not at:  # not from the command line (an experiment's sweeper params)
        return None
    return [f"+{a}" if i in at else a for i, a in enumerate(argv)]


class SweepConfigs:
    """The configs Hydra's ``load_sweep_config(base, job)`` composes for the ``jobs`` of one
    sweep. Jobs that make the same choice of config groups (the overrides naming a group,
    which alone decide the defaults list) share one composition by Hydra: each job's config
    is a copy with its other overrides applied, then the records Hydra derives from the
    overrides (``hydra.overrides``, ``hydra.job.override_dirname``), as Hydra's
    ``_load_configuration_impl`` does. A job alone in its choice, or a ``hydra.searchpath``
    (it changes the repository per composition), is composed by Hydra in full."""

    def __init__(self, loader: Any, base: DictConfig, jobs: list[list[str]]):
        from hydra.core.override_parser.overrides_parser import OverridesParser

        self.loader, self.base = loader, base
        self._parser = OverridesParser.create()
        self._overrides: dict[str, tuple[Any, bool]] = {}
        hydra = list(base.hydra.overrides.hydra)
        parsed = {tuple(job): [self._override(line) for line in hydra + list(job)]
                  for job in jobs}
        choices = {job: tuple(o.input_line for o, group in p if group)
                   for job, p in parsed.items()}
        shared = Counter(choices.values())
        full = bool(OmegaConf.select(base, "hydra.searchpath")) or any(
            o.key_or_group == "hydra.searchpath" for p in parsed.values() for o, _ in p)
        self._shared = {} if full else {job: (parsed[job], groups)
                                        for job, groups in choices.items() if shared[groups] > 1}
        self._templates: dict[tuple[str, ...], DictConfig] = {}

    def _override(self, line: str) -> tuple[Any, bool]:
        """A parsed override, and whether it names a config group (Hydra's rule,
        defaults_list.Overrides); each distinct line parsed once."""
        if line not in self._overrides:
            o = self._parser.parse_overrides([line])[0]
            group = (self.loader.repository.group_exists(o.key_or_group)
                     and not isinstance(o.value(), dict))
            self._overrides[line] = (o, group)
        return self._overrides[line]

    def compose(self, job: list[str]) -> DictConfig:
        from hydra._internal.config_loader_impl import ConfigLoaderImpl, get_overrides_dirname
        from hydra.types import RunMode

        if tuple(job) not in self._shared:
            return self.loader.load_sweep_config(self.base, list(job))
        parsed, groups = self._shared[tuple(job)]
        if groups not in self._templates:
            self._templates[groups] = self.loader.load_configuration(
                config_name=self.base.hydra.job.config_name, overrides=list(groups),
                run_mode=RunMode.RUN)
        cfg = copy.deepcopy(self._templates[groups])
        ConfigLoaderImpl._apply_overrides_to_config([o for o, group in parsed if not group], cfg)
        task = [o for o, _ in parsed if not o.is_hydra_override()]
        names = cfg.hydra.job.config.override_dirname
        cfg.hydra.overrides.hydra = [o.input_line for o, _ in parsed if o.is_hydra_override()]
        cfg.hydra.overrides.task = [o.input_line for o in task]
        cfg.hydra.job.override_dirname = get_overrides_dirname(
            overrides=task, kv_sep=names.kv_sep, item_sep=names.item_sep,
            exclude_keys=names.exclude_keys)
        OmegaConf.copy_cache(from_config=self.base, to_config=cfg)  # ${now:} as the sweep's
        return cfg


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


def check_config(cfg: DictConfig, where: str) -> None:
    """Check one composed job's settings; a multirun's job (``where``: its swept overrides)
    is named in the error."""
    try:
        check_job(plain(cfg))
    except PathbenchError as exc:
        if not where:
            raise
        raise ConfigError(f"in the job {where}: {exc}") from exc


def check_command_line(config_dir: Path, argv: list[str]) -> int:
    """Check every job of ``pathbench ARGV``; returns how many were checked."""
    n = 0
    for cfg, _concurrent, where in job_configs(config_dir, argv):
        check_config(cfg, where)
        n += 1
    return n
