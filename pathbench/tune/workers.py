"""Worker processes on one study: each claims trials until ``n_trials`` of them have finished.

``n_trials`` is the size of the whole study (finished = complete or pruned), counted over
every invocation and every worker, so running the same command again resumes a stopped
or killed study and stops at the same budget; raising ``n_trials`` extends it.

A worker claims a trial under a file lock (count the finished and running trials; if
the budget allows, optuna asks for a new trial, which is then running), so workers
together never start more than the budget. When the rest of the budget is running in
other workers, a worker waits for them: a trial whose worker was killed stops sending
heartbeats (or never sent one), is failed after the grace period and re-queued with the
same parameters, and the waiting worker then runs it.
"""

from __future__ import annotations

import multiprocessing
import time
import warnings
from typing import Any

import optuna
from optuna.trial import TrialState

from pathbench.errors import ParameterError
from pathbench.tune.config import StudyConfig
from pathbench.tune.objective import StudyObjective
from pathbench.tune.samplers import make_pruner, make_sampler, worker_seed
from pathbench.tune.storage import ClaimLock, claim_lock_path, open_storage

FINISHED = (TrialState.COMPLETE, TrialState.PRUNED)
MAX_FAILED_IN_A_ROW = 20  # sampled parameter sets the planner rejected (ParameterError)
_POLL_S = 0.5


def load(cfg: StudyConfig, worker: int = 0) -> optuna.Study:
    """The study in its storage, with this worker's sampler and the configured pruner."""
    storage = open_storage(cfg.storage, **cfg.storage_options)
    study = optuna.load_study(study_name=cfg.name, storage=storage, pruner=make_pruner(cfg.pruner))
    seed = worker_seed(int(cfg.sampler.get("seed") or 0), worker, len(study.trials))
    study.sampler = make_sampler(cfg.sampler, seed)
    return study


def _counts(study: optuna.Study) -> tuple[int, int]:
    finished = len(study.get_trials(deepcopy=False, states=FINISHED))
    running = len(study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)))
    return finished, running


class _ReleasingObjective:
    """Releases the claim lock as the trial starts (optuna has created it: it now counts)."""

    def __init__(self, objective: StudyObjective, lock: ClaimLock):
        self.objective, self.lock = objective, lock

    def __call__(self, trial: optuna.Trial) -> Any:
        self.lock.release()
        return self.objective(trial)


def work(cfg: StudyConfig, worker: int = 0) -> int:
    """Run trials of the study until its budget is finished (or ``cfg.timeout_s`` passes).

    Returns the number of trials this worker ran.
    """
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    study = load(cfg, worker)
    objective = StudyObjective(cfg)
    lock = ClaimLock(claim_lock_path(cfg.storage, cfg.out_dir))
    started, ran, failed_in_a_row = time.monotonic(), 0, [0]

    def note(_: optuna.Study, trial: optuna.trial.FrozenTrial) -> None:
        failed_in_a_row[0] = failed_in_a_row[0] + 1 if trial.state == TrialState.FAIL else 0

    while cfg.timeout_s is None or time.monotonic() - started < cfg.timeout_s:
        optuna.storages.fail_stale_trials(study)
        lock.acquire()
        finished, running = _counts(study)
        if finished >= cfg.n_trials:
            lock.release()
            break
        if finished + running >= cfg.n_trials:  # the rest is running elsewhere
            lock.release()
            time.sleep(_POLL_S)
            continue
        try:
            study.optimize(_ReleasingObjective(objective, lock), n_trials=1,
                           catch=(ParameterError,), callbacks=[note])
        finally:
            lock.release()
        ran += 1
        if failed_in_a_row[0] >= MAX_FAILED_IN_A_ROW:
            raise ParameterError(f"study {cfg.name!r}: the planner rejected the last "
                                 f"{MAX_FAILED_IN_A_ROW} sampled parameter sets (see the log); "
                                 f"narrow the search space")
    return ran


def run_workers(cfg: StudyConfig) -> int:
    """Run ``cfg.n_workers`` workers (this process alone when 1); returns the trials they ran."""
    if cfg.n_workers == 1:
        return work(cfg, 0)
    ctx = multiprocessing.get_context("spawn")  # fresh interpreters: no forked DB connections
    with ctx.Pool(cfg.n_workers) as pool:
        return sum(pool.starmap(work, [(cfg, w) for w in range(cfg.n_workers)]))
