"""``pathbench-tune``: a Hydra app over sweeps/ (packaged as pathbench/sweeps) that runs one study.

    pathbench-tune study=aco_improved_env env=env1              # tune, evaluate, export, report
    pathbench-tune study=aco_improved_env env=env1 n_trials=100 # resume and extend
    pathbench-tune study=aco_improved_env --export              # also write conf/planner/LABEL.yaml
    pathbench-tune -m study=aco_improved_env,aco_env            # same budget for both; comparison
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig, OmegaConf

from pathbench.resources import register_resolvers

register_resolvers()


def sweeps_dir() -> Path:
    """The packaged study configs (installed wheel) or the checkout's sweeps/ (editable install)."""
    package = Path(__file__).resolve().parent.parent
    packaged = package / "sweeps"
    return packaged if packaged.is_dir() else package.parent / "sweeps"


def expand_arguments(argv: list[str]) -> list[str]:
    """``--export`` becomes the override ``export.to_conf=true``."""
    return ["export.to_conf=true" if a == "--export" else a for a in argv]


@hydra.main(config_path=str(sweeps_dir()), config_name="tune", version_base="1.3")
def _tune(cfg: DictConfig) -> dict[str, Any]:
    from pathbench.tune.config import load_config
    from pathbench.tune.study import run_study

    return run_study(load_config(OmegaConf.to_container(cfg, resolve=True)))


def main() -> None:
    """Entry point of the ``pathbench-tune`` command."""
    sys.argv = [sys.argv[0], *expand_arguments(sys.argv[1:])]
    _tune()
