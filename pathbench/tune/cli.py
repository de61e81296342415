"""``pathbench-tune``: a Hydra app over sweeps/ (packaged as pathbench/sweeps) that runs one study.

    pathbench-tune study=aco_improved_env env=env1              # tune, evaluate, export, report
    pathbench-tune study=aco_improved_env env=env1 n_trials=100 # resume and extend
    pathbench-tune study=aco_improved_env --export              # also ./conf/planner/NAME.yaml
    pathbench-tune -m study=aco_improved_env,aco_env            # same budget for both; comparison

The names that become paths (the study's ``name``, ``export.name``) are checked before
Hydra makes the study's folder; pathbench's own errors print as one line and exit 2.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig, OmegaConf

from pathbench.console import reporting_errors
from pathbench.errors import ConfigError
from pathbench.resources import register_resolvers

register_resolvers()

PROGRAM = "pathbench-tune"


def sweeps_dir() -> Path:
    """The packaged study configs (installed wheel) or the checkout's sweeps/ (editable install)."""
    package = Path(__file__).resolve().parent.parent
    packaged = package / "sweeps"
    return packaged if packaged.is_dir() else package.parent / "sweeps"


def expand_arguments(argv: list[str]) -> list[str]:
    """``--export`` becomes ``export.to_conf=true`` and, unless ``export.dir`` is given,
    ``export.dir=DIR/planner`` with DIR the ``--config-dir`` or ./conf here."""
    if "--export" not in argv:
        return list(argv)
    from pathbench.settings.compose import config_dir_argument
    from pathbench.tune.export import planner_conf_dir

    out = ["export.to_conf=true" if a == "--export" else a for a in argv]
    if not any(a.startswith("export.dir=") for a in argv):
        out.append(f"export.dir={planner_conf_dir(config_dir_argument(argv))}")
    return out


def _options(group: str) -> str:
    return ", ".join(sorted(p.stem for p in (sweeps_dir() / group).glob("*.yaml")))


def help_text() -> str:
    """``pathbench-tune --help``: examples, the study/sampler/pruner options, where output goes."""
    return "\n".join([
        "usage: pathbench-tune [-m] study=NAME [KEY=VALUE ...] [--export] [HYDRA OPTIONS]", "",
        "Tune a planner's hyperparameters with optuna, compare the best with the defaults on",
        "held-out trials, and export the best as a planner config (docs/tuning.md).", "",
        "examples:",
        "  pathbench-tune study=aco_improved_env env=env1               tune, evaluate, report",
        "  pathbench-tune study=aco_improved_env env=env1 n_trials=100  resume and extend",
        "  pathbench-tune study=aco_improved_env --export               also ./conf/planner/"
        "aco_improved_tuned.yaml",
        "  pathbench --config-dir ./conf planner=aco_improved_tuned     run the exported config",
        "  pathbench-tune -m study=aco_improved_env,aco_env             the same budget; compared",
        "", "config groups:",
        f"  study:   {_options('study')}", f"  sampler: {_options('sampler')}",
        f"  pruner:  {_options('pruner')}", "",
        "--export writes DIR/planner/NAME.yaml, DIR the --config-dir or ./conf in the current",
        "directory (export.dir=FOLDER sets it), never into pathbench's own files.", "",
        "A config is code: Hydra callbacks and _target_ entries run Python. Use only configs "
        "you trust.",
        "Hydra's own options (--cfg, --info, --config-dir ...): pathbench-tune --hydra-help",
    ])


def check_command_line(argv: list[str]) -> None:
    """Check the names that become paths in every study ARGV runs, before Hydra makes folders."""
    from pathbench.settings.compose import job_configs
    from pathbench.settings.names import safe_name

    for cfg, _, where in job_configs(sweeps_dir(), argv, config_name="tune",
                                     task_name="pathbench-tune"):
        prefix = f"in the job {where}: " if where else ""
        for key in ("name", "export.name"):
            value = OmegaConf.select(cfg, key, throw_on_missing=False)
            if value is not None and value != "???":
                try:
                    safe_name(key, value)
                except ConfigError as exc:
                    raise ConfigError(prefix + str(exc)) from None


def _report_export(result: dict[str, Any]) -> None:
    conf = (result.get("exported") or {}).get("conf")
    if conf:
        path = Path(conf)
        print(f"exported {path}; run it with: pathbench --config-dir {path.parent.parent} "
              f"planner={path.stem}")


@hydra.main(config_path=str(sweeps_dir()), config_name="tune", version_base="1.3")
def _tune(cfg: DictConfig) -> dict[str, Any]:
    from pathbench.tune.config import load_config
    from pathbench.tune.study import run_study

    def run() -> dict[str, Any]:
        return run_study(load_config(OmegaConf.to_container(cfg, resolve=True)))

    result = reporting_errors(PROGRAM, run)
    _report_export(result)
    return result


def main() -> None:
    """Entry point of the ``pathbench-tune`` command."""
    if {"-h", "--help"} & set(sys.argv[1:]):
        print(help_text())
        sys.exit(0)
    argv = expand_arguments(sys.argv[1:])
    reporting_errors(PROGRAM, lambda: check_command_line(argv))
    sys.argv = [sys.argv[0], *argv]
    _tune()
