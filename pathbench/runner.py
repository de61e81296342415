"""Expand a (planner, env) job into seeded trials and run them: on supervised local worker
processes (the default, pathbench/pool.py), in this process, or on a dask cluster.

Finished records reach ``on_records`` as they arrive, so a killed run keeps what it
finished. On the local backend a worker that dies is pinned to the trial it was running
(recorded as ``crashed``), a trial stuck past its limit is ended with its worker
(``timeout``), and the rest goes on.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Any

import joblib
import numpy as np

from pathbench.envs import Environment, build_environment, canonical_json
from pathbench.planners.base import Planner
from pathbench.pool import run_supervised
from pathbench.resume_keys import ResumeKeys
from pathbench.seeding import env_seeds, trial_seeds
from pathbench.trial import TrialSpec, run_trial

# Any-angle optima are exact but cost a visibility-graph search; skip them on large maps.
ANYANGLE_MAX_CELLS = 128 * 128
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


def env_key(env_cfg: Mapping[str, Any], env: Environment) -> str:
    """The env's name in the record; a MovingAI env adds its map (``movingai/den520d``), so
    a sweep over several maps has a row per map."""
    if env_cfg.get("source") == "movingai" and env.queries:
        return f"{env.name}/{env.queries[0].grid.id}"
    return env.name


def _references(env: Environment, compute_anyangle: bool) -> list[tuple[float, float]]:
    """(octile optimum, any-angle optimum) per query; published optima are used when known."""
    from pathbench.reference import anyangle_optimum, octile_optimum

    out = []
    for q in env.queries:
        octile = q.optimal_length
        if octile is None:
            octile = octile_optimum(q.grid, q.start, q.goal)
        small = q.grid.width * q.grid.height <= ANYANGLE_MAX_CELLS
        anyangle = math.nan
        if compute_anyangle and small:
            anyangle = anyangle_optimum(q.grid, q.start, q.goal)
        out.append((float(octile), float(anyangle)))
    return out


class JobTrials:
    """Every (scenario, trial) of one planner config on one env, lazily.

    The trials are known by their identity (scenario, trial, seeds: arrays per query, from
    ``pathbench.seeding``); a TrialSpec is built only when iterated, and the optima
    (``_references``) only when the first spec is, so a job of a million trials never holds
    a million specs and a resume with nothing to do computes no optimum. ``label`` names a
    variant (e.g. tuned parameters) in the records; seeds follow the planner's registered
    name, so a variant meets the same random streams as the defaults.
    """

    def __init__(self, planner_cls: type[Planner], params: Mapping[str, Any],
                 env_cfg: Mapping[str, Any], trials: int, base_seed: int = 0,
                 timeout_s: float | None = None, save_paths: bool = True,
                 compute_anyangle: bool = True, smooth: str = "none", label: str = ""):
        resolved = dict(planner_cls(**params).params)  # validated, defaults filled in
        if smooth not in ("none", "bspline"):
            raise ValueError(f"smooth = {smooth!r} is not allowed; expected 'none' or 'bspline'")
        self.env = build_environment(env_cfg)
        self.planner_cls, self.trials, self.compute_anyangle = planner_cls, trials, compute_anyangle
        self.env_key = env_key(env_cfg, self.env)
        self.config_id = config_id(planner_cls.name, resolved, env_cfg, smooth)
        self.label = label or planner_cls.name
        self.params_json = json.dumps(resolved, sort_keys=True)
        self._common = dict(planner=planner_cls.name, planner_cls=planner_cls,
                            params_json=self.params_json, env=self.env_key,
                            env_json=canonical_json(env_cfg), config_id=self.config_id,
                            timeout_s=timeout_s, save_paths=save_paths, smooth=smooth,
                            label=label)
        numbers = np.arange(trials, dtype=np.int64)
        self.seeds = [trial_seeds(base_seed, planner_cls.name, self.env_key, q.scenario_id,
                                  numbers) for q in self.env.queries]
        self.env_seeds = [env_seeds(base_seed, self.env_key, q.scenario_id, numbers)
                          for q in self.env.queries]
        self._refs: list[tuple[float, float]] | None = None

    def __len__(self) -> int:
        return len(self.env.queries) * self.trials

    def __iter__(self) -> Iterator[TrialSpec]:
        return self.specs()

    def missing(self, done: ResumeKeys) -> list[np.ndarray]:
        """Per query, the trial numbers whose key ``done`` does not hold."""
        numbers = np.arange(self.trials, dtype=np.int64)
        out = []
        for q, seeds in zip(self.env.queries, self.seeds, strict=True):
            held = done.contains(self.label, self.config_id,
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
                yield TrialSpec(**self._common, query_index=i, scenario_id=q.scenario_id,
                                trial=t, seed=int(seeds[t]), env_seed=int(env_seeds_[t]),
                                optimal_length=octile, optimal_anyangle=anyangle, run=run)

    def references(self) -> list[tuple[float, float]]:
        """(octile optimum, any-angle optimum) per query, computed once."""
        if self._refs is None:
            self._refs = _references(self.env, self.compute_anyangle)
        return self._refs


def expand_trials(planner_cls: type[Planner], params: Mapping[str, Any], env_cfg: Mapping[str, Any],
                  trials: int, base_seed: int = 0, timeout_s: float | None = None,
                  save_paths: bool = True, compute_anyangle: bool = True, smooth: str = "none",
                  label: str = "", run: int = 0) -> list[TrialSpec]:
    """Every (scenario, trial) of one planner on one env as a list (``JobTrials``, built)."""
    job = JobTrials(planner_cls, params, env_cfg, trials, base_seed=base_seed,
                    timeout_s=timeout_s, save_paths=save_paths,
                    compute_anyangle=compute_anyangle, smooth=smooth, label=label)
    return list(job.specs(run=run))


def _parallel_context(scheduler: str | None) -> Any:
    from dask.distributed import Client

    client = Client(scheduler) if scheduler else Client(processes=False)
    return _DaskContext(client)


class _DaskContext:
    """Runs joblib on a dask cluster for the duration of a ``with`` block."""

    def __init__(self, client: Any):
        self.client = client
        self._config = joblib.parallel_config(backend="dask")

    def __enter__(self) -> None:
        self._config.__enter__()

    def __exit__(self, *exc: Any) -> None:
        self._config.__exit__(*exc)
        self.client.close()


def run_trials(specs: Iterable[TrialSpec], n_jobs: int = 1, backend: str = "local",
               scheduler: str | None = None,
               on_records: Callable[[list[dict[str, Any]]], None] | None = None,
               progress: Callable[[int], None] | None = None,
               warmup_timeout_s: float | None = WARMUP_TIMEOUT_S) -> list[dict[str, Any]]:
    """Run trials and return their records (in no particular order), one per spec.

    ``backend``: ``local`` (``n_jobs`` supervised worker processes, pathbench/pool.py: a
    crash, an exit or a hang anywhere in a trial becomes its record, and the rest goes on),
    ``sequential`` (this process, unprotected: for debugging) or ``dask`` (a cluster at
    ``scheduler``; only the in-Python time limit applies there, and a crash is dask's to
    handle). ``on_records`` gets each batch of finished records as it arrives; ``progress``
    the number just finished. ``warmup_timeout_s`` limits a worker's warm-up (env, planner,
    JIT) on the local backend; planning has ``spec.timeout_s``.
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
        _run_dask(specs, n_jobs, scheduler, deliver)
    elif specs:
        workers = (os.cpu_count() or 1) if n_jobs == -1 else max(1, n_jobs)
        run_supervised(specs, min(workers, len(specs)), deliver, warmup_timeout_s)
    return records


def _run_dask(specs: list[TrialSpec], n_jobs: int, scheduler: str | None,
              deliver: Callable[[list[dict[str, Any]]], None]) -> None:
    with _parallel_context(scheduler):
        parallel = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")
        chunk: list[dict[str, Any]] = []
        last = time.monotonic()
        for rec in parallel(joblib.delayed(run_trial)(s) for s in specs):
            chunk.append(rec)
            if time.monotonic() - last > 0.2 or len(chunk) >= 256:
                deliver(chunk)
                chunk, last = [], time.monotonic()
        deliver(chunk)
