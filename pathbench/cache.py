"""A content-addressed on-disk cache: generated maps and reference optima, computed once.

An entry's key is the SHA-256 of everything its value depends on: its kind, the version
of the code that computes it (``code_version``: a hash of those modules' source, so any
edit makes new keys) and its inputs, arrays by dtype, shape and bytes, the rest as
canonical JSON. A changed map, query, parameter or code gives another key, so it can
never meet an old entry; there is nothing to invalidate by hand.

Where: ``$PATHBENCH_CACHE_DIR`` when set (``off`` turns the cache off), otherwise the
directory a run chose with ``use_directory`` (``pathbench`` uses ``SWEEP/.cache``, or the
run folder's ``.cache`` for a single run); outside a run, with neither, nothing is cached.
``use_directory`` sets the variable, so worker processes started afterwards share it.

Entries are ``DIR/KIND/ab/<key>.npz``, written to a temporary file in the same folder and
renamed over (atomic on POSIX): several processes may write one key at once, and a reader
sees a whole entry or none. An unreadable entry counts as missing and is written again.
"""

from __future__ import annotations

import fcntl
import functools
import hashlib
import importlib
import json
import os
import sys
import tempfile
import zipfile
from collections import Counter
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

ENV_VAR = "PATHBENCH_CACHE_DIR"
OFF = "off"
# Per process: (kind, "hit" | "miss") -> count; tests read it, nothing depends on it.
STATS: Counter[tuple[str, str]] = Counter()


@functools.lru_cache(maxsize=64)
def code_version(*modules: str) -> str:
    """Hash of the named modules' source files (e.g. ``"pathbench.reference"``)."""
    digest = hashlib.sha256()
    for name in modules:
        digest.update(name.encode())
        digest.update(Path(importlib.import_module(name).__file__ or "").read_bytes())
    return digest.hexdigest()[:16]


def content_key(kind: str, version: str, **parts: Any) -> str:
    """The key of an entry of ``kind`` computed by code ``version`` from ``parts``
    (numpy arrays, or values ``json.dumps`` takes)."""
    digest = hashlib.sha256(json.dumps([kind, version]).encode())
    for name in sorted(parts):
        value = parts[name]
        digest.update(name.encode() + b"\0")
        if isinstance(value, np.ndarray):
            array = np.ascontiguousarray(value)
            digest.update(f"{array.dtype.str}{array.shape}".encode() + b"\0")
            digest.update(array.tobytes())
        else:
            digest.update(json.dumps(value, sort_keys=True, separators=(",", ":")).encode())
        digest.update(b"\0")
    return digest.hexdigest()


def directory() -> Path | None:
    """The cache folder in use, or None when caching is off."""
    value = os.environ.get(ENV_VAR, "")
    if value in ("", OFF):
        return None
    return Path(value).expanduser()


_chosen: list[str] = []  # the folders use_directory put in $PATHBENCH_CACHE_DIR


def use_directory(path: Path) -> Path | None:
    """Cache in ``path`` from now on, in this process and the workers it starts, unless the
    user's ``$PATHBENCH_CACHE_DIR`` names a folder or ``off``. Returns the folder in use."""
    current = os.environ.get(ENV_VAR)
    if current is None or (_chosen and current == _chosen[-1]):
        os.environ[ENV_VAR] = str(path)
        _chosen.append(str(path))
    return directory()


def _entry(kind: str, key: str) -> Path | None:
    root = directory()
    return None if root is None else root / kind / key[:2] / f"{key}.npz"


def load(kind: str, key: str) -> dict[str, np.ndarray] | None:
    """The arrays stored under ``key``, or None (no cache, no entry, or an unreadable one)."""
    path = _entry(kind, key)
    if path is None or not path.is_file():
        STATS[kind, "miss"] += 1
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:  # e.g. cut short
        print(f"cache: {path} is unreadable ({type(exc).__name__}); computing it again",
              file=sys.stderr)
        STATS[kind, "miss"] += 1
        return None
    STATS[kind, "hit"] += 1
    return arrays


def store(kind: str, key: str, arrays: Mapping[str, np.ndarray]) -> None:
    """Write ``arrays`` under ``key`` atomically (nothing when caching is off)."""
    path = _entry(kind, key)
    if path is None:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{key[:16]}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            np.savez(out, **arrays)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextmanager
def locked(name: str) -> Iterator[None]:
    """Hold the cache's lock ``name`` (``fcntl.flock``), so processes about to compute the
    same entries take turns and the later ones find them stored; no-op without a cache."""
    root = directory()
    if root is None:
        yield
        return
    (root / "locks").mkdir(parents=True, exist_ok=True)
    with open(root / "locks" / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
