"""Where a study lives: an SQLite file by default, any SQLAlchemy URL otherwise.

SQLite with several worker processes (optuna's advice for an RDB on one machine): every
connection waits up to ``lock_timeout_s`` for the file lock instead of failing with
"database is locked"; the file is switched to write-ahead logging, so readers do not
block the writer; every running trial records a heartbeat, and a trial whose worker died
(no heartbeat for ``grace_period_s``) is failed and re-queued with the same parameters
(``RetryHeartbeatStaleTrialCallback``). That includes a trial whose worker died before its
first heartbeat (:class:`HeartbeatStorage`). Finished trials are committed one by one, so
a killed study loses only the trials that were running.

PostgreSQL (``postgresql://user@host/db``) is the storage for workers on many machines.
"""

from __future__ import annotations

import fcntl
import os
import sqlite3
import time
import warnings
from pathlib import Path
from typing import Any

import optuna
import sqlalchemy
from optuna.storages._rdb.models import TrialHeartbeatModel
from optuna.trial import TrialState

try:  # optuna >= 4.9
    from optuna.storages import RetryHeartbeatStaleTrialCallback as _Retry
    _RETRY_ARG = "heartbeat_stale_trial_callback"
except ImportError:  # optuna 4.0 - 4.8
    from optuna.storages import RetryFailedTrialCallback as _Retry
    _RETRY_ARG = "failed_trial_callback"


def storage_url(storage: str) -> str:
    """A storage URL: a plain path becomes ``sqlite:////absolute/path``."""
    text = str(storage)
    if "://" in text:
        return text
    return "sqlite:///" + str(Path(text).expanduser().resolve())


def sqlite_file(url: str) -> Path | None:
    """The database file of an ``sqlite:///`` URL (None for other databases or in-memory)."""
    prefix = "sqlite:///"
    if not url.startswith(prefix) or url[len(prefix):] in ("", ":memory:"):
        return None
    return Path(url[len(prefix):])


class HeartbeatStorage(optuna.storages.RDBStorage):
    """optuna's RDBStorage; a running trial that never sent a heartbeat also goes stale.

    optuna fails a running trial whose last heartbeat is older than the grace period, but
    skips one with no heartbeat at all. A worker killed after its trial became running and
    before the trial's heartbeat thread first wrote leaves such a trial, and it would stay
    running forever: a worker waiting for the rest of the budget would wait forever. Here
    it is stale once this process has seen it without a heartbeat for the grace period,
    timed by this process's own clock (no clocks of two machines are compared).
    """

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._silent_since: dict[int, float] = {}  # trial id -> first seen with no heartbeat

    def _get_stale_trial_ids(self, study_id: int) -> list[int]:
        stale = super()._get_stale_trial_ids(study_id)
        running = {t._trial_id for t in self.get_all_trials(study_id, deepcopy=False,
                                                            states=(TrialState.RUNNING,))}
        with self.engine.connect() as con:
            beating = set(con.execute(sqlalchemy.select(TrialHeartbeatModel.trial_id).where(
                TrialHeartbeatModel.trial_id.in_(running))).scalars())
        now = time.monotonic()
        self._silent_since = {i: self._silent_since.get(i, now) for i in running - beating}
        grace = self.grace_period if self.grace_period is not None else 2 * self.heartbeat_interval
        return stale + [i for i, since in self._silent_since.items() if now - since > grace]


def open_storage(url: str, heartbeat_interval_s: int = 5, grace_period_s: int = 20,
                 lock_timeout_s: float = 60.0, max_retry: int = 3) -> HeartbeatStorage:
    """An RDB storage with heartbeats and retry of trials whose worker died."""
    engine_kwargs: dict[str, Any] = {}
    path = sqlite_file(url)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        con = sqlite3.connect(path, timeout=lock_timeout_s)
        try:
            con.execute("PRAGMA journal_mode=WAL")  # persistent: set once per file
        finally:
            con.close()
        engine_kwargs["connect_args"] = {"timeout": lock_timeout_s}
    else:
        engine_kwargs["pool_pre_ping"] = True
    with warnings.catch_warnings():  # heartbeats are "experimental" in optuna 4-5
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return HeartbeatStorage(
            url, engine_kwargs=engine_kwargs, heartbeat_interval=int(heartbeat_interval_s),
            grace_period=int(grace_period_s), **{_RETRY_ARG: _Retry(max_retry=max_retry)})


class ClaimLock:
    """An exclusive lock on a local file (``fcntl.flock``), held while a worker claims a trial.

    Workers count the study's finished and running trials and start a new one under this
    lock, so together they never run more than ``n_trials``.
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self._fd: int | None = None

    def acquire(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        fcntl.flock(fd, fcntl.LOCK_EX)
        self._fd = fd

    def release(self) -> None:
        """Release the lock (a no-op when it is not held)."""
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> ClaimLock:
        self.acquire()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()


def claim_lock_path(url: str, out_dir: Path) -> Path:
    """The claim lock sits next to an SQLite file (it covers every process on this machine)."""
    path = sqlite_file(url)
    return path.with_name(path.name + ".claim.lock") if path is not None else out_dir / "claim.lock"
