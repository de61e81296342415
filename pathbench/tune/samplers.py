"""Optuna samplers and pruners by name, with their keyword arguments from the study config.

    sampler: {name: tpe, seed: 0, multivariate: true, constant_liar: true}
    pruner:  {name: median, n_startup_trials: 5, n_warmup_steps: 1}

Only samplers and pruners that need nothing beyond optuna are offered. Pruners compare the
running aggregate reported after each training seed; optuna cannot prune multi-objective
studies, so those need ``pruner.name: none`` (checked).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np
import optuna

SAMPLERS: dict[str, type[optuna.samplers.BaseSampler]] = {
    "tpe": optuna.samplers.TPESampler,
    "random": optuna.samplers.RandomSampler,
    "qmc": optuna.samplers.QMCSampler,
    "nsgaii": optuna.samplers.NSGAIISampler,
}
PRUNERS: dict[str, type[optuna.pruners.BasePruner]] = {
    "none": optuna.pruners.NopPruner,
    "median": optuna.pruners.MedianPruner,
    "percentile": optuna.pruners.PercentilePruner,
    "successive_halving": optuna.pruners.SuccessiveHalvingPruner,
    "hyperband": optuna.pruners.HyperbandPruner,
    "threshold": optuna.pruners.ThresholdPruner,
}


def _kwargs(spec: Mapping[str, Any], drop: tuple[str, ...]) -> dict[str, Any]:
    return {k: v for k, v in spec.items() if k not in drop}


def worker_seed(seed: int, worker: int, trials_so_far: int) -> int:
    """A sampler seed per worker and per invocation: a resumed study does not repeat the
    random start-up draws of its first invocation, and two workers do not draw alike."""
    return int(np.random.SeedSequence([seed, worker, trials_so_far]).generate_state(1)[0])


def make_sampler(spec: Mapping[str, Any], seed: int) -> optuna.samplers.BaseSampler:
    """The sampler ``spec["name"]`` seeded with ``seed`` (ExperimentalWarnings silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return SAMPLERS[spec["name"]](seed=seed, **_kwargs(spec, ("name", "seed")))


def make_pruner(spec: Mapping[str, Any]) -> optuna.pruners.BasePruner:
    """The pruner ``spec["name"]`` with its keyword arguments."""
    return PRUNERS[spec["name"]](**_kwargs(spec, ("name",)))
