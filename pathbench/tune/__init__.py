"""Hyperparameter studies with optuna: ``pathbench-tune study=NAME`` (configs in sweeps/).

config.py (the study config, checked) -> space.py (search space) -> objective.py (an
optuna trial = the runner on the training trials, reported per seed for pruning) ->
workers.py (processes on one storage, storage.py) -> evaluate.py (tuned vs defaults on
held-out trials) -> export.py (a planner config) -> report.py (figures, tables);
study.py runs them in order, cli.py is the Hydra app, compare.py compares studies.
See docs/tuning.md.
"""

from pathbench.tune.config import StudyConfig, StudyConfigError, load_config
from pathbench.tune.space import SearchSpaceError, parse_space
from pathbench.tune.study import run_study

__all__ = ["SearchSpaceError", "StudyConfig", "StudyConfigError", "load_config", "parse_space",
           "run_study"]
