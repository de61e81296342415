"""Expand a (planner, env) job into seeded trials and run them: on supervised local worker
processes (the default, pathbench/pool.py), in this process, or on a dask cluster (one
client per process, kept between jobs; trials sent in batches).

Finished records reach ``on_records`` as they arrive, so a killed run keeps what it
finished. On the local backend a worker that dies is pinned to the trial it was running
(recorded as ``crashed``), a trial stuck past its limit is ended with its worker
(``timeout``), and the rest goes on.
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from functools import cached_property
from typing import Any

import numpy as np

from pathbench import cache
from pathbench.envs import Environment, Query, build_environment, canonical_json
from pathbench.optima import ANYANGLE_MAX_CELLS, map_digest, query_optima
from pathbench.planners.base import Planner
from pathbench.pool import run_supervised
from pathbench.resume_keys import ResumeKeys
from pathbench.seeding import env_seeds, trial_seeds
from pathbench.trial import TrialSpec, run_trial

BACKENDS = ("local", "sequential", "dask")
# A worker's warm-up (env, planner, JIT compile; seconds to a minute here) past this is stuck.
WARMUP_TIMEOUT_S = 600.0


def config_id(algorithm: str, resolved_params: Mapping[str, Any], env_cfg: Mapping[str, Any],
              smooth: str = "none") -> str:
    """Short stable hash of what defines a configuration's results: the registered planner,
    its *resolved* parameters (defaults filled in, so two spellings of one configuration are
    one), the env config and the smoothing step. A label is a name, not part of it."""
    what: dict[str, Any] = {"planner": algorithm, "params": dict(resolved_params),
                            "env": dict(env_cfg), "smooth": smooth}
    return hashlib.sha1(canonical_json(what).encode()).hexdigest()[:16]


def env_key(env_cfg: Mapping[str, Any], env: Environment, query: Query) -> str:
    """The env's name in a query's records; a MovingAI env adds the query's map
    (``movingai/den520d``), so a sweep or a suite over several maps has a row per map."""
    if env_cfg.get("source") == "movingai":
        return f"{env.name}/{query.grid.id}"
    return env.name


class JobTrials:
    """Every (scenario, trial) of one planner config on one env, lazily.

    The trials are known by their identity (scenario, trial, seeds: arrays per query, from
    ``pathbench.seeding``); a TrialSpec is built only when iterated, and the optima
    (``optima.query_optima``: cached, the missing ones on ``reference_jobs`` threads) only
    when the first spec is, so a job of a million trials never holds a million specs and a
    resume with nothing to do computes no optimum. ``label`` names a variant (e.g. tuned
    parameters) in the records; seeds follow the planner's registered name, so a variant
    meets the same random streams as the defaults. A MovingAI suite has one env key per map
    (``env_key`` per query). ``env``: the env ``env_cfg`` builds, if built already.
    """

    def __init__(self, planner_cls: type[Planner], params: Mapping[str, Any],
                 env_cfg: Mapping[str, Any], trials: int, base_seed: int = 0,
                 timeout_s: float | None = None, save_paths: bool = True,
                 compute_anyangle: bool = True, smooth: str = "none", label: str = "",
                 anyangle_max_cells: int = ANYANGLE_MAX_CELLS, reference_jobs: int = 1,
                 env: Environment | None = None):
        resolved = dict(planner_cls(**params).params)  # validated, defaults filled in
        if smooth not in ("none", "bspline"):
            raise ValueError(f"smooth = {smooth!r} is not allowed; expected 'none' or 'bspline'")
        self.env = env if env is not None else build_environment(env_cfg)
        self.planner_cls, self.trials, self.compute_anyangle = planner_cls, trials, compute_anyangle
        self.anyangle_max_cells, self.reference_jobs = anyangle_max_cells, reference_jobs
        self.env_keys = [env_key(env_cfg, self.env, q) for q in self.env.queries]
        keys = sorted(set(self.env_keys))
        self.env_key = (keys[0] if len(keys) == 1
                        else f"{env_cfg['name']} ({len(keys)} maps)")  # a suite: its maps
        self.config_id = config_id(planner_cls.name, resolved, env_cfg, smooth)
        self.label = label or planner_cls.name
        self.params_json = json.dumps(resolved, sort_keys=True)
        self._common = dict(planner=planner_cls.name, planner_cls=planner_cls,
                            params_json=self.params_json, env_json=canonical_json(env_cfg),
                            config_id=self.config_id, timeout_s=timeout_s,
                            save_paths=save_paths, smooth=smooth, label=label)
        numbers = np.arange(trials, dtype=np.int64)
        self.seeds = [trial_seeds(base_seed, planner_cls.name, key, q.scenario_id, numbers)
                      for q, key in zip(self.env.queries, self.env_keys, strict=True)]
        self.env_seeds = [env_seeds(base_seed, key, q.scenario_id, numbers)
                          for q, key in zip(self.env.queries, self.env_keys, strict=True)]
        self._refs: list[tuple[float, float]] | None = None

    @cached_property
    def env_digest(self) -> str:
        """Hash of what the trials run on: every query's map cells, start and goal. The
        config_id hashes the env's config, which names a map or scenario file but not what
        it holds: a file edited in place is the same config on another env."""
        queries = self.env.queries
        return cache.content_key("env", "", maps=[map_digest(q.grid) for q in queries],
                                 starts=np.array([q.start for q in queries], np.float64),
                                 goals=np.array([q.goal for q in queries], np.float64))

    def __len__(self) -> int:
        return len(self.env.queries) * self.trials

    def __iter__(self) -> Iterator[TrialSpec]:
        return self.specs()

    def missing(self, done: ResumeKeys) -> list[np.ndarray]:
        """Per query, the trial numbers whose key ``done`` does not hold."""
        numbers = np.arange(self.trials, dtype=np.int64)
        out = []
        for q, key, seeds in zip(self.env.queries, self.env_keys, self.seeds, strict=True):
            held = done.contains(self.label, self.config_id, key,
                                 np.full(self.trials, q.scenario_id, dtype=np.int64), numbers,
                                 seeds)
            out.append(numbers[~held])
        return out

    def specs(self, which: list[np.ndarray] | None = None, run: int = 0) -> Iterator[TrialSpec]:
        """The TrialSpecs of trials ``which`` (per query, as ``missing`` gives; all when None);
        ``run`` is the index of this run in the job manifest's provenance list."""
        for i, q in enumerate(self.env.queries):
            numbers = range(self.trials) if which is None else which[i].tolist()
            if not len(numbers):
                continue
            octile, anyangle = self.references()[i]
            seeds, env_seeds_ = self.seeds[i], self.env_seeds[i]
            for t in numbers:
                yield TrialSpec(**self._common, env=self.env_keys[i], query_index=i,
                                scenario_id=q.scenario_id, trial=t, seed=int(seeds[t]),
                                env_seed=int(env_seeds_[t]), optimal_length=octile,
                                optimal_anyangle=anyangle, run=run)

    def references(self) -> list[tuple[float, float]]:
        """(octile optimum, any-angle optimum) per query, computed (or read) once."""
        if self._refs is None:
            self._refs = query_optima(self.env.queries, self.compute_anyangle,
                                      self.anyangle_max_cells, self.reference_jobs)
        return self._refs


def expand_trials(planner_cls: type[Planner], params: Mapping[str, Any], env_cfg: Mapping[str, Any],
                  trials: int, base_seed: int = 0, timeout_s: float | None = None,
                  save_paths: bool = True, compute_anyangle: bool = True, smooth: str = "none",
                  label: str = "", run: int = 0, anyangle_max_cells: int = ANYANGLE_MAX_CELLS,
                  reference_jobs: int = 1) -> list[TrialSpec]:
    """Every (scenario, trial) of one planner on one env as a list (``JobTrials``, built)."""
    job = JobTrials(planner_cls, params, env_cfg, trials, base_seed=base_seed,
                    timeout_s=timeout_s, save_paths=save_paths,
                    compute_anyangle=compute_anyangle, smooth=smooth, label=label,
                    anyangle_max_cells=anyangle_max_cells, reference_jobs=reference_jobs)
    return list(job.specs(run=run))


_clients: dict[str | None, Any] = {}  # scheduler address -> this process's dask Client
DASK_BATCHES_PER_THREAD = 4  # a job's trials go out in about this many tasks per dask thread
MAX_DASK_BATCH = 1024


def _dask_client(scheduler: str | None) -> Any:
    """This process's client of ``scheduler`` (None: an in-process cluster), connected on
    first use and kept for every later job (closed at exit)."""
    client = _clients.get(scheduler)
    if client is None or client.status != "running":
        from dask.distributed import Client

        client = Client(scheduler) if scheduler else Client(processes=False)
        _clients[scheduler] = client
    return client


@atexit.register
def _close_clients() -> None:
    for client in _clients.values():
        client.close()
    _clients.clear()


def run_batch(specs: list[TrialSpec]) -> list[dict[str, Any]]:
    """One dask task: the records of a batch of trials, run one after another."""
    return [run_trial(spec) for spec in specs]


def run_trials(specs: Iterable[TrialSpec], n_jobs: int = 1, backend: str = "local",
               scheduler: str | None = None,
               on_records: Callable[[list[dict[str, Any]]], None] | None = None,
               progress: Callable[[int], None] | None = None,
               warmup_timeout_s: float | None = WARMUP_TIMEOUT_S,
               memory_limit_mb: float | None = None) -> list[dict[str, Any]]:
    """Run trials and return their records (in no particular order), one per spec.

    ``backend``: ``local`` (``n_jobs`` supervised worker processes, pathbench/pool.py: a
    crash, an exit or a hang anywhere in a trial becomes its record, and the rest goes on),
    ``sequential`` (this process, unprotected: for debugging) or ``dask`` (a cluster at
    ``scheduler``, through one client per process, the trials sent in batches; only the
    in-Python time limit applies there, and a crash is dask's to handle; ``n_jobs`` is the
    cluster's to set). ``on_records`` gets each batch of finished records as it arrives;
    ``progress`` the number just finished. ``warmup_timeout_s`` limits a worker's warm-up
    (env, planner, JIT) on the local backend; planning has ``spec.timeout_s``. On the local
    backend a worker holding more than ``memory_limit_mb`` MiB during a trial is ended and
    the trial recorded with status ``memory`` (None: no limit).
    """
    if backend not in BACKENDS:
        raise ValueError(f"runner.backend = {backend!r} is not allowed; "
                         f"expected one of {', '.join(BACKENDS)}")
    specs = list(specs)
    records: list[dict[str, Any]] = []

    def deliver(new: list[dict[str, Any]]) -> None:
        if not new:
            return
        records.extend(new)
        if on_records:
            on_records(new)
        if progress:
            progress(len(new))

    if backend == "sequential":
        for spec in specs:
            deliver([run_trial(spec)])
    elif backend == "dask":
        _run_dask(specs, scheduler, deliver)
    elif specs:
        workers = (os.cpu_count() or 1) if n_jobs == -1 else max(1, n_jobs)
        run_supervised(specs, min(workers, len(specs)), deliver, warmup_timeout_s,
                       memory_limit_mb)
    return records


def _run_dask(specs: list[TrialSpec], scheduler: str | None,
              deliver: Callable[[list[dict[str, Any]]], None]) -> None:
    """The trials as batches on the cluster's threads (``DASK_BATCHES_PER_THREAD`` batches
    per thread, for balance); each batch's records are delivered as it finishes."""
    from dask.distributed import as_completed

    if not specs:
        return
    client = _dask_client(scheduler)
    threads = max(1, sum(client.nthreads().values()))
    size = max(1, min(MAX_DASK_BATCH, len(specs) // (DASK_BATCHES_PER_THREAD * threads)))
    batches = [specs[i:i + size] for i in range(0, len(specs), size)]
    for future in as_completed(client.map(run_batch, batches, pure=False)):
        deliver(future.result())
