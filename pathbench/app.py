"""One Hydra job: a planner on an env, every scenario x ``runner.trials`` seeded trials.

Writes the job folder's trials (appended as trials finish, under the folder's lock) and
resolved_config.yaml; trials that any job of the sweep with the same configuration already
recorded are skipped (resume), and a run with nothing left to do writes nothing.
``nothing_left`` applies the same rule (``trials_left``) to a multirun's jobs before Hydra
launches them (pathbench/complete_sweep.py).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from itertools import islice
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from pathbench import cache
from pathbench.manifest import read_identity, same_env
from pathbench.optima import ANYANGLE_MAX_CELLS
from pathbench.planners.registry import planner_class
from pathbench.progress import job_progress
from pathbench.results import (
    MANIFEST_FILE,
    TRIALS_FILE,
    SchemaVersionError,
    TrialStore,
    is_job_folder,
    resume_keys,
)
from pathbench.resume_keys import ResumeKeys
from pathbench.runner import WARMUP_TIMEOUT_S, JobTrials, run_trials
from pathbench.settings import check_job
from pathbench.settings.runner import inner_jobs

# Trials handed to the runner at a time: the parent holds this many specs (and their records
# until they are delivered), not the job's; workers stay warm from one window to the next.
SPEC_WINDOW = 5_000


def _concurrent_jobs() -> int:
    """How many Hydra jobs run side by side (the joblib launcher's n_jobs in a multirun)."""
    from hydra.core.hydra_config import HydraConfig

    if not HydraConfig.initialized():
        return 1
    hc = HydraConfig.get()
    if str(hc.mode) != "RunMode.MULTIRUN":
        return 1
    n = OmegaConf.select(hc, "launcher.n_jobs", default=1)
    return (os.cpu_count() or 1) if n in (None, -1) else max(1, int(n))


@contextmanager
def _timing_slot(mode: str, sweep_dir: Path) -> Iterator[None]:
    """``isolated`` timing: hold the sweep's timing lock while trials run, so timed jobs
    run one at a time (``shared``: no lock, jobs run side by side)."""
    if mode != "isolated":
        yield
        return
    import fcntl

    sweep_dir.mkdir(parents=True, exist_ok=True)
    with open(sweep_dir / ".timing.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def run_job(cfg: DictConfig, out_dir: Path, sweep_dir: Path | None = None) -> Path | None:
    """Run one job into ``out_dir``; returns its trials.parquet (None: planner does not apply).

    Every setting is checked first (pathbench.settings): a bad one raises a ConfigError.
    """
    from pathbench.job_manifest import run_provenance, write_job_manifest
    from pathbench.manifest import add_run

    resolved_cfg = OmegaConf.to_container(cfg, resolve=True)
    check_job(resolved_cfg)
    skip = _does_not_apply(resolved_cfg)
    if skip:
        print(skip)
        return None
    run = cfg.runner
    timing = str(run.get("timing", "shared"))  # checked by pathbench.settings.runner
    n_jobs = 1 if timing == "isolated" else inner_jobs(run.n_jobs, _concurrent_jobs())
    job = _job_trials(cfg, resolved_cfg, sweep_dir or out_dir, n_jobs)
    out_dir.mkdir(parents=True, exist_ok=True)
    _write_resolved_config(cfg, out_dir)
    write_job_manifest(out_dir, resolved_cfg["env"], resolved_cfg, job)
    label = f"{job.label}@{job.env_key}"
    with TrialStore(out_dir) as store:  # this job's lock: one run at a time extends its rows
        todo = trials_left(job, store.keys(), out_dir, sweep_dir)
        left = sum(len(t) for t in todo)
        if left:
            index = add_run(out_dir, run_provenance(timing, n_jobs))
            specs = job.specs(todo, run=index)
            with _timing_slot(timing, sweep_dir or out_dir.parent), \
                    job_progress(left, label, bool(run.progress), sweep_dir is not None) as bar:
                while window := list(islice(specs, SPEC_WINDOW)):
                    run_trials(window, n_jobs=n_jobs, backend=str(run.backend),
                               scheduler=run.scheduler, on_records=store.add,
                               progress=bar.update,
                               warmup_timeout_s=run.get("warmup_timeout_s", WARMUP_TIMEOUT_S),
                               memory_limit_mb=run.get("memory_limit_mb"))
    print(_job_line(job, store, left))
    return store.directory / TRIALS_FILE if store.counts()[0] else None


def nothing_left(cfg: DictConfig, out_dir: Path, sweep_dir: Path) -> str | None:
    """The line run_job prints for the job ``cfg`` of a multirun when it has nothing left to
    run in ``out_dir`` (its planner does not apply, or ``trials_left`` finds none; its
    resolved_config.yaml is brought up to date, as run_job does); None when run_job would
    run trials, or make or refuse the folder (no job in it yet, another configuration's, a
    file it cannot read). ``cfg``'s settings are checked already (check_job)."""
    resolved_cfg = OmegaConf.to_container(cfg, resolve=True)
    skip = _does_not_apply(resolved_cfg)
    if skip:
        return skip
    if not (out_dir / MANIFEST_FILE).exists():
        return None
    job = _job_trials(cfg, resolved_cfg, sweep_dir, 1)
    try:
        identity = read_identity(out_dir)
        if identity["config_id"] != job.config_id or not same_env(identity, job.env_digest):
            return None
        with TrialStore(out_dir) as store:
            if any(len(t) for t in trials_left(job, store.keys(), out_dir, sweep_dir)):
                return None
    except (OSError, ValueError, KeyError):  # run_job reports it, in its job
        return None
    _write_resolved_config(cfg, out_dir)
    return _job_line(job, store, 0)


def trials_left(job: JobTrials, held: ResumeKeys, out_dir: Path,
                sweep_dir: Path | None) -> list[np.ndarray]:
    """Per query, the trial numbers of ``job`` to run: those its folder does not hold
    (``held``, its store's keys) and, when some are missing, that no other job folder of the
    sweep with the same configuration holds either (the resume rule)."""
    todo = job.missing(held)
    if any(len(t) for t in todo):  # only then look for them in the sweep's other jobs
        todo = job.missing(held | _recorded_elsewhere(sweep_dir, out_dir, job.config_id,
                                                      job.env_digest))
    return todo


def _does_not_apply(resolved_cfg: dict) -> str | None:
    """Why the job's planner does not run on its env (its env kind), when it does not."""
    env_cfg = resolved_cfg["env"]
    cls = planner_class(str(resolved_cfg["planner"]["name"]))
    kind = str(env_cfg.get("kind", "static"))
    if kind in cls.env_kinds:
        return None
    return (f"skip: planner {cls.name!r} does not apply to {kind} env {env_cfg['name']!r} "
            f"(it runs on: {', '.join(cls.env_kinds)})")


def _job_trials(cfg: DictConfig, resolved_cfg: dict, cache_dir: Path,
                reference_jobs: int) -> JobTrials:
    """The job's trials (built lazily); maps and optima cached in ``cache_dir``/.cache,
    shared by the sweep's jobs."""
    run = cfg.runner
    cls = planner_class(str(cfg.planner.name))
    cache.use_directory(cache_dir / ".cache")
    return JobTrials(cls, resolved_cfg["planner"].get("params") or {}, resolved_cfg["env"],
                     trials=int(run.trials), base_seed=int(cfg.seed),
                     timeout_s=run.timeout_s, save_paths=bool(run.save_paths),
                     compute_anyangle=bool(run.anyangle_reference),
                     smooth=str(cfg.get("smooth", "none")),
                     label=str(cfg.planner.get("label") or cls.name),
                     anyangle_max_cells=int(run.get("anyangle_max_cells", ANYANGLE_MAX_CELLS)),
                     reference_jobs=reference_jobs)


def _write_resolved_config(cfg: DictConfig, out_dir: Path) -> None:
    resolved = out_dir / "resolved_config.yaml"
    text = OmegaConf.to_yaml(cfg, resolve=True)
    if not resolved.exists() or resolved.read_text() != text:
        resolved.write_text(text)


def _job_line(job: JobTrials, store: TrialStore, left: int) -> str:
    rows, ok = store.counts()
    return (f"{job.label}@{job.env_key}: {left} trials run, {len(job) - left} already "
            f"recorded; {ok}/{rows} ok -> {store.directory / TRIALS_FILE}")


def _recorded_elsewhere(sweep_dir: Path | None, out_dir: Path, config_id: str,
                        env_digest: str) -> ResumeKeys:
    """Resume keys other job folders of the sweep with this configuration and env content
    hold (a re-ordered multirun gives a job another folder); reads each folder's identity
    file and only the key columns of those with the same configuration."""
    keys = ResumeKeys()
    if sweep_dir is None or not sweep_dir.exists():
        return keys
    mine = out_dir.resolve()
    for manifest in sweep_dir.rglob(MANIFEST_FILE):
        folder = manifest.parent
        if folder.resolve() == mine or not is_job_folder(folder):
            continue
        try:
            identity = read_identity(folder)
            if identity["config_id"] != config_id or not same_env(identity, env_digest):
                continue
            keys |= resume_keys(folder)
        except SchemaVersionError:
            raise
        except (OSError, ValueError, KeyError) as exc:  # incl. UnreadableTrialsError
            print(f"resume: left out {folder} ({type(exc).__name__}: {exc})")
    return keys
