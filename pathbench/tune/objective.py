"""The optuna objective: one optuna trial = the sampled planner on every training scenario and seed.

Trials run through pathbench's runner (``expand_trials`` / ``run_trials``), the same code
as ``pathbench``, so a study's numbers mean what a benchmark's numbers mean. The seeds
run in order, one pruning step each: after seed t the running value of the first
objective (over every env and scenario, seeds 0..t) is reported, and the pruner may stop
the trial there. Multi-objective studies report nothing (optuna cannot prune them).
"""

from __future__ import annotations

import json
import os
import socket
from collections.abc import Sequence
from typing import Any

import optuna

from pathbench.runner import expand_trials, run_trials
from pathbench.trial import TrialSpec
from pathbench.tune.config import EnvSet, StudyConfig
from pathbench.tune.metrics import objective_value, summary


def needs_anyangle(cfg: StudyConfig) -> bool:
    return any(o.metric == "suboptimality_anyangle" for o in cfg.objectives)


def trial_specs(cfg: StudyConfig, params: dict[str, Any], envs: EnvSet) -> list[TrialSpec]:
    """Every (env, scenario, seed) planner trial of ``params`` on an env set."""
    specs: list[TrialSpec] = []
    for env_cfg in envs.envs:
        specs += expand_trials(cfg.planner_cls, params, env_cfg, trials=envs.trials,
                               base_seed=envs.base_seed, timeout_s=cfg.runner["timeout_s"],
                               save_paths=False, compute_anyangle=needs_anyangle(cfg))
    return specs


def run_specs(cfg: StudyConfig, specs: Sequence[TrialSpec], **kwargs: Any) -> list[dict[str, Any]]:
    return run_trials(specs, n_jobs=cfg.runner["n_jobs"], backend=cfg.runner["backend"], **kwargs)


def values(cfg: StudyConfig, records: Sequence[dict[str, Any]]) -> list[float]:
    """The study's objective values over ``records``."""
    return [objective_value(records, o, cfg.failure_factor, cfg.runner["timeout_s"])
            for o in cfg.objectives]


class StudyObjective:
    """Callable optuna objective for a :class:`StudyConfig` (picklable: plain data only)."""

    def __init__(self, cfg: StudyConfig):
        self.cfg = cfg

    def __call__(self, trial: optuna.Trial) -> float | list[float]:
        cfg = self.cfg
        tuned = cfg.space.suggest(trial)
        params = cfg.params(tuned)  # fixed and default values for everything not sampled
        trial.set_user_attr("params", json.dumps(params, sort_keys=True))
        trial.set_user_attr("worker", f"{socket.gethostname()}:{os.getpid()}")
        specs = trial_specs(cfg, params, cfg.train)
        records: list[dict[str, Any]] = []
        for step in range(cfg.train.trials):
            records += run_specs(cfg, [s for s in specs if s.trial == step])
            if cfg.multi_objective:
                continue
            trial.report(values(cfg, records)[0], step)
            if trial.should_prune():
                trial.set_user_attr("summary", summary(records))
                raise optuna.TrialPruned(f"pruned after seed {step + 1} of {cfg.train.trials}")
        trial.set_user_attr("summary", summary(records))
        result = values(cfg, records)
        return result if cfg.multi_objective else result[0]
