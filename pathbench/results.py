"""The trial record schema, atomic parquet I/O, and loading a whole sweep as one table.

One row per trial (docs/architecture.md, "The trial record"); each job folder also holds
a ``manifest.json`` (``pathbench.manifest``) with what is the same for all its trials.
Columns may be added within a major schema version; renaming or removing one is a new major
version, which readers of the old one refuse.
"""

from __future__ import annotations

import fcntl
import logging
import os
import time
from collections.abc import Iterable, Mapping, Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pathbench.resume_keys import ResumeKeys

TRIALS_FILE = "trials.parquet"  # a job's trials, compacted once at the end of each run
PARTS_DIR = "trials.parts"  # part-NNNNNN.parquet: what each flush appended since
MANIFEST_FILE = "manifest.json"
# major.minor: a reader refuses a newer major version (docs/architecture.md, "The trial record").
SCHEMA_VERSION = "2.1"
_METADATA_KEY = b"pathbench_schema"
_PARTS_KEY = b"pathbench_parts_through"  # in a compacted file: the last part number it holds
LOCK_FILE = ".trials.lock"  # a run holds it (fcntl.flock) while it reads and extends the store

log = logging.getLogger("pathbench")

# collided: on a dynamic env, the robot reached the goal but hit an obstacle on the way.
# memory: its worker held more than runner.memory_limit_mb during the trial (pathbench/pool.py).
STATUSES = ("ok", "no_path", "invalid", "error", "timeout", "crashed", "collided", "memory")

# column -> pandas dtype; order is the order in the files. Integer columns are nullable
# ("Int64"), so a trial that failed before it measured anything still fits.
SCHEMA: dict[str, str] = {
    "planner": "string",              # the config's label (a tuned variant) or the planner's name
    "algorithm": "string",            # the registered planner that ran
    "planner_params": "string",       # JSON of the resolved hyperparameters (defaults filled in)
    "config_id": "string",            # hash of algorithm, resolved parameters, env, smoothing
    "env": "string",                  # env key: the env's name, plus /MAP for a MovingAI env
    "env_kind": "string",             # static | dynamic
    "map_id": "string",
    "scenario_id": "int64",
    "bucket": "Int64",                # MovingAI difficulty bucket, when known
    "trial": "int64",
    "seed": "int64",                  # the planner's random stream
    "env_seed": "int64",              # the environment's random stream (same for every planner)
    "status": "string",               # one of STATUSES
    "error": "string",
    "success": "bool",
    "length": "float64",
    "optimal_length": "float64",      # octile optimum (published for MovingAI, else computed)
    "optimal_anyangle": "float64",    # exact any-angle optimum, when computed
    "suboptimality": "float64",       # length / optimal_length - 1
    "suboptimality_anyangle": "float64",
    "time_s": "float64",              # wall time of the planning call; warm-up excluded
    "cpu_time_s": "float64",          # CPU time of the planning call (time.thread_time)
    "compile_s": "float64",           # warm-up (JIT, caches) this worker paid before the trial
    "peak_rss_mb": "float64",         # the worker's peak resident memory in the planning call
    "expansions": "Int64",
    "iterations": "Int64",
    "smoothness": "float64",          # sum of absolute turning angles, radians
    "min_clearance": "float64",
    "movement": "string",             # octile | any_angle | continuous
    "info": "string",                 # JSON of the planner's extra information
    "convergence": "object",          # list of best cost per iteration (swarm planners)
    "path_x": "object",               # list of the path's x coordinates (runner.save_paths)
    "path_y": "object",
    "run": "Int64",                   # index into the manifest's ``runs`` (provenance)
    "started_at": "string",           # ISO 8601, UTC
    # dynamic envs (pathbench/dynamic): every planner is judged on the path it travelled
    "travelled_length": "float64",    # length travelled (= length when it reached the goal)
    "travel_time": "float64",         # simulated time at which the robot stopped
    "collisions": "Int64",            # disc entries (exact, in time) + segments through walls
    "replans": "Int64",               # re-planning calls
    "waits": "Int64",                 # sensing periods the robot stood still
    "travel_f": "float64",            # eqs 9-11 on the whole travelled path (not the paper's f)
    "travel_f1": "float64",           # its threat cost f1 (eq 10)
    "travel_f2": "float64",           # its route cost f2 (eq 11)
    "local_solves": "Int64",          # re-plans the local planner was asked to resolve
    "local_first_try_collisions": "Int64",  # of those, first local path collided (before retries)
    "local_f": "float64",             # local objective f of eq 9 (mean over free first tries)
    "local_f1": "float64",            # its threat part f1 (eq 10)
    "local_f2": "float64",            # its length part f2 (eq 11)
    "min_clearance_dynamic": "float64",  # least distance to a moving disc's edge (< 0: inside)
    "path_t": "object",               # list of the travelled path's vertex times
    "expansions_per_replan": "float64",  # mean grid-search expansions per re-plan (dynamic)
}

# The per-trial lists: most of a trials table's memory once read into pandas (Python lists
# per row); summaries leave them out (``load_sweep(..., without=LIST_COLUMNS)``).
LIST_COLUMNS = ("convergence", "path_x", "path_y", "path_t")

# A trial's identity for resume: the same configuration, query, trial and seed.
KEY = ("planner", "config_id", "env", "scenario_id", "trial", "seed")  # env: a suite's map


class SchemaVersionError(ValueError):
    """A results file was written by a pathbench whose record schema this one cannot read."""


class UnreadableTrialsError(ValueError):
    """A trials.parquet is not a readable parquet file (truncated, empty, overwritten)."""


def check_schema_version(found: str | None, where: str | os.PathLike) -> None:
    """Refuse a record of another major schema version, naming the file and both versions."""
    if found is None:
        raise SchemaVersionError(f"{where}: no pathbench schema version (written by pathbench "
                                 f"0.1, schema 1); this pathbench reads schema {SCHEMA_VERSION}: "
                                 f"re-run the sweep (resume cannot mix the two)")
    major, ours = str(found).split(".")[0], SCHEMA_VERSION.split(".")[0]
    if major != ours:
        newer = int(major) > int(ours) if major.isdigit() else True
        hint = "upgrade pathbench" if newer else "re-run the sweep"
        raise SchemaVersionError(f"{where}: record schema {found}, but this pathbench reads "
                                 f"schema {SCHEMA_VERSION}: {hint}")


def records_to_frame(records: Iterable[Mapping[str, Any]]) -> pd.DataFrame:
    """Trial records as a DataFrame with the schema's columns, order and dtypes.

    Columns a record does not have are missing values; extra keys are kept after them.
    """
    frame = pd.DataFrame.from_records(list(records))
    for column in SCHEMA:
        if column not in frame:
            frame[column] = None
    extra = [c for c in frame.columns if c not in SCHEMA]
    frame = frame[list(SCHEMA) + extra]
    return frame.astype({c: t for c, t in SCHEMA.items() if t != "object"})


def write_trials(frame: pd.DataFrame, directory: str | os.PathLike,
                 name: str = TRIALS_FILE, parts_through: int | None = None) -> Path:
    """Write ``directory/name`` atomically (a kill mid-write leaves the old file or the new one),
    stamped with the record's schema version (and, for a compacted file, the last part it
    holds)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    target = Path(directory) / name
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{name}.{os.getpid()}.tmp")
    table = pa.Table.from_pandas(frame, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[_METADATA_KEY] = SCHEMA_VERSION.encode()
    if parts_through is not None:
        meta[_PARTS_KEY] = str(parts_through).encode()
    pq.write_table(table.replace_schema_metadata(meta), tmp)
    os.replace(tmp, target)
    return target


def read_trials(path: str | os.PathLike, columns: Sequence[str] | None = None,
                without: Sequence[str] = ()) -> pd.DataFrame:
    """One job's trials: a trials file, or a job folder (its compacted trials.parquet plus the
    part files a killed run left, each row once); only ``columns`` when given, and none of
    ``without``.

    SchemaVersionError when a file was written with another major schema version,
    UnreadableTrialsError when one is no parquet file at all.
    """
    p = Path(path)
    if not p.is_dir():
        return _to_pandas(_read_file(p, columns, without))
    tables = [_to_pandas(_read_file(f, columns, without)) for f in job_files(p)]
    if not tables:
        raise FileNotFoundError(f"no {TRIALS_FILE} and no {PARTS_DIR} in {p}")
    return pd.concat(tables, ignore_index=True) if len(tables) > 1 else tables[0]


def _to_pandas(table: Any) -> pd.DataFrame:
    """An Arrow table read for this call as a DataFrame, freeing each column once converted
    and keeping one block per column: at 1M trials 820 instead of 1010 MB peak, in 2.6
    instead of 9.7 s (benchmarks, "A million trials through the real command")."""
    import pyarrow as pa

    frame = table.to_pandas(self_destruct=True, split_blocks=True)
    del table
    pa.default_memory_pool().release_unused()
    return frame


def _open_file(p: Path) -> Any:
    """A trials file's ParquetFile, its schema version checked (only the footer is read)."""
    import pyarrow.parquet as pq

    try:
        pf = pq.ParquetFile(p)
    except (OSError, ValueError) as exc:  # pyarrow's ArrowInvalid is a ValueError
        raise UnreadableTrialsError(f"{p} is not a readable parquet file "
                                    f"({type(exc).__name__}: {exc})") from None
    found = (pf.schema_arrow.metadata or {}).get(_METADATA_KEY)
    check_schema_version(found.decode() if found else None, p)
    return pf


def _read_file(p: Path, columns: Sequence[str] | None = None, without: Sequence[str] = (),
               dictionary: Sequence[str] = ()) -> Any:
    """A trials file's Table; ``dictionary`` string columns stay dictionary-encoded (a key
    column of a million rows is then a few values and their indices, not a million strings)."""
    import pyarrow.parquet as pq

    pf = _open_file(p)
    if without:
        columns = [c for c in (columns or pf.schema_arrow.names) if c not in without]
    encoded = [c for c in dictionary if c in pf.schema_arrow.names]
    try:
        if encoded:
            pf = pq.ParquetFile(p, read_dictionary=encoded)
        return pf.read(columns=list(columns) if columns is not None else None)
    except (OSError, ValueError) as exc:
        raise UnreadableTrialsError(f"{p} is not a readable parquet file "
                                    f"({type(exc).__name__}: {exc})") from None


def _compacted_through(p: Path) -> int:
    """The highest part number a compacted file holds (-1: none); a part at or below it
    was compacted and is left over from a kill before its deletion."""
    try:
        meta = _open_file(p).schema_arrow.metadata or {}
    except UnreadableTrialsError:
        return -1
    return int(meta.get(_PARTS_KEY, b"-1"))


def _part_number(p: Path) -> int:
    return int(p.name[len("part-"):-len(".parquet")])


def job_files(directory: Path) -> list[Path]:
    """A job folder's trials files, each row in exactly one of them: the compacted
    trials.parquet and the parts written after it (parts it already holds are skipped)."""
    compacted = directory / TRIALS_FILE
    through = _compacted_through(compacted) if compacted.exists() else -1
    parts = sorted((f for f in (directory / PARTS_DIR).glob("part-*.parquet")
                    if _part_number(f) > through), key=_part_number)
    return ([compacted] if compacted.exists() else []) + parts


def is_job_folder(directory: Path) -> bool:
    return (directory / TRIALS_FILE).exists() or any((directory / PARTS_DIR).glob("part-*.parquet"))


def written_after_trials(written: Path, folder: Path) -> bool:
    """``written`` (a summary or a report) is newer than every trials file under ``folder``:
    no trial was recorded since, so it still holds."""
    if not written.exists():
        return False
    files = [*folder.rglob(TRIALS_FILE), *folder.rglob(f"{PARTS_DIR}/part-*.parquet")]
    return bool(files) and max(f.stat().st_mtime for f in files) < written.stat().st_mtime


def sweep_roots(files: Iterable[Path]) -> list[Path]:
    """The sweeps a set of trials files belongs to: a sweep is the folder holding its jobs."""
    return sorted({f.parent.parent for f in files})


def load_sweep(directory: str | os.PathLike, merge: bool = False,
               exclude: str | os.PathLike | None = None,
               without: Sequence[str] = ()) -> pd.DataFrame:
    """Every trial of one sweep (or run) folder as one tidy DataFrame.

    Adds ``job`` (the job folder relative to ``directory``). Raises FileNotFoundError
    naming the folder when it holds no trials, and ValueError naming the sweeps when it
    holds several (``merge=True`` reads them together). An unreadable file is left out
    with a warning naming it; ``exclude`` leaves out one job folder, ``without`` columns
    (e.g. ``LIST_COLUMNS``).
    """
    root = Path(directory)
    skip = Path(exclude).resolve() if exclude is not None else None
    jobs = sorted({f.parent for f in root.rglob(TRIALS_FILE)}
                  | {d.parent for d in root.rglob(PARTS_DIR) if is_job_folder(d.parent)})
    jobs = [j for j in jobs if j.resolve() != skip]
    if not jobs:
        raise FileNotFoundError(f"no {TRIALS_FILE} under {root}: "
                                f"is it a pathbench sweep or run folder?")
    roots = sweep_roots(j / TRIALS_FILE for j in jobs)
    if len(roots) > 1 and not merge:
        names = ", ".join(str(r.relative_to(root)) if r != root else "." for r in roots[:6])
        more = f" and {len(roots) - 6} more" if len(roots) > 6 else ""
        raise ValueError(f"{root} holds {len(roots)} sweeps ({names}{more}); name one of them, "
                         f"or merge them explicitly (pathbench-report --merge, "
                         f"load_sweep(..., merge=True))")
    frames = []
    for job in jobs:
        for f in job_files(job):
            try:
                frame = read_trials(f, without=without)
            except UnreadableTrialsError as exc:
                log.warning("left out: %s", exc)
                continue
            frame["job"] = str(job.relative_to(root))
            frames.append(frame)
    if not frames:
        raise FileNotFoundError(f"no readable {TRIALS_FILE} under {root}")
    return pd.concat(frames, ignore_index=True)


class TrialStore:
    """A job folder's trials as an append-only dataset, held under the folder's lock.

    ``with TrialStore(folder) as store:`` waits for the folder's lock (``fcntl.flock`` on
    ``.trials.lock``), so two runs of one job never interleave. Under the lock it removes
    temp files that killed writes left and parts a compaction already holds, and checks
    each file's footer (a file that cannot be read is moved aside to
    ``NAME.corrupt-TIMESTAMP`` with a warning, and its trials run again). New records are
    appended as a part file (``trials.parts/part-NNNNNN.parquet``, tmp + rename) every
    ``flush_every_s`` seconds or ``flush_rows`` records, whichever comes first, so a killed
    job keeps what it wrote, a flush costs only its new rows, and the records waiting for
    one are bounded however fast trials arrive (about 8 KB each as Python dicts; at 9,000
    cheap trials/s, 5 s of them held 350 MB); flushed records are not kept in memory. On
    leaving, a run that added parts compacts them into ``trials.parquet`` (tmp + rename,
    stamped with the last part it holds, then the parts are deleted: a reader skips parts a
    compacted file holds, so no row is counted twice at any moment). A run that added
    nothing writes nothing.
    """

    def __init__(self, directory: str | os.PathLike, flush_every_s: float = 5.0,
                 flush_rows: int = 10_000):
        self.directory = Path(directory)
        self.flush_every_s, self.flush_rows = flush_every_s, flush_rows
        self._lock_fd: int | None = None
        self._new: list[Mapping[str, Any]] = []
        self._next_part = 0
        self._last_flush = time.monotonic()
        self._on_disk: tuple[ResumeKeys, int, int] | None = None
        self._added = self._added_ok = 0
        self._added_keys: dict[tuple[str, str, str], list[np.ndarray]] = {}

    @property
    def parts(self) -> Path:
        return self.directory / PARTS_DIR

    def __enter__(self) -> TrialStore:
        self.directory.mkdir(parents=True, exist_ok=True)
        self._lock_fd = _lock(self.directory / LOCK_FILE)
        try:
            self._open()
        except BaseException:
            self._unlock()
            raise
        return self

    def __exit__(self, *exc: Any) -> None:
        try:
            self.flush()
            self.compact()
        finally:
            self._unlock()

    def _open(self) -> None:
        for tmp in [*self.directory.glob(f".{TRIALS_FILE}.*.tmp"), *self.parts.glob(".*.tmp")]:
            tmp.unlink(missing_ok=True)  # a write killed before its rename
        compacted = self.directory / TRIALS_FILE
        through = -1
        if compacted.exists():
            try:
                _open_file(compacted)
                through = _compacted_through(compacted)
            except UnreadableTrialsError as exc:
                _move_aside(compacted, exc)
        last = through
        for part in sorted(self.parts.glob("part-*.parquet"), key=_part_number):
            number = _part_number(part)
            last = max(last, number)
            if number <= through:
                part.unlink()  # compacted by a run killed before it deleted its parts
                continue
            try:
                _open_file(part)
            except UnreadableTrialsError as exc:
                _move_aside(part, exc)
        self._next_part = last + 1

    def _unlock(self) -> None:
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing the file releases the flock
            self._lock_fd = None

    def keys(self) -> ResumeKeys:
        """Resume keys of every row the store holds (the files' key columns, read once)."""
        disk = self._disk()[0]
        return disk | ResumeKeys.from_blocks(self._added_keys) if self._added_keys else disk

    def counts(self) -> tuple[int, int]:
        """(rows, ok rows) the store holds, without reading its files again."""
        _, rows, ok = self._disk()
        return rows + self._added, ok + self._added_ok

    def _disk(self) -> tuple[ResumeKeys, int, int]:
        """The keys, row count and ok count of the rows on disk when the run began."""
        if self._on_disk is None:
            try:
                table = read_columns(self.directory, [*KEY, "status"])
            except FileNotFoundError:
                self._on_disk = (ResumeKeys(), 0, 0)
            else:
                import pyarrow.compute as pc

                ok = pc.sum(pc.equal(table.column("status"), "ok")).as_py() or 0
                self._on_disk = (ResumeKeys.from_table(table), table.num_rows, int(ok))
        return self._on_disk

    def add(self, records: Iterable[Mapping[str, Any]]) -> None:
        self._disk()  # what was there before this run's rows
        records = list(records)
        by_pair: dict[tuple[str, str, str], list[tuple[int, int, int]]] = {}
        for r in records:
            by_pair.setdefault((str(r["planner"]), str(r["config_id"]), str(r["env"])), []).append(
                (int(r["scenario_id"]), int(r["trial"]), int(r["seed"])))
        for pair, rows in by_pair.items():  # kept as int64 blocks, not one tuple per row
            self._added_keys.setdefault(pair, []).append(np.array(rows, dtype=np.int64))
        self._new.extend(records)
        self._added += len(records)
        self._added_ok += sum(r.get("status") == "ok" for r in records)
        if (len(self._new) >= self.flush_rows
                or time.monotonic() - self._last_flush >= self.flush_every_s):
            self.flush()

    def frame(self, columns: Sequence[str] | None = None) -> pd.DataFrame:
        """Every row the store holds (on disk and not yet flushed), read from its files."""
        try:
            old = read_trials(self.directory, columns=columns)
        except FileNotFoundError:
            old = None
        new = records_to_frame(self._new) if self._new else None
        if new is not None and columns is not None:
            new = new[list(columns)]
        parts = [p for p in (old, new) if p is not None]
        if parts:
            return pd.concat(parts, ignore_index=True)
        empty = records_to_frame([])
        return empty if columns is None else empty[list(columns)]

    def flush(self) -> Path | None:
        """Append the records that arrived since the last flush as one part file."""
        if self._lock_fd is None:
            raise RuntimeError(f"{self.directory}: TrialStore writes only inside 'with'")
        self._last_flush = time.monotonic()
        if not self._new:
            return None
        name = f"part-{self._next_part:06d}.parquet"
        path = write_trials(records_to_frame(self._new), self.parts, name=name)
        self._next_part += 1
        self._new = []
        return path

    def compact(self) -> Path | None:
        """Fold the parts into trials.parquet: write it (tmp + rename), then delete them."""
        if self._lock_fd is None:
            raise RuntimeError(f"{self.directory}: TrialStore writes only inside 'with'")
        parts = sorted(self.parts.glob("part-*.parquet"), key=_part_number)
        if not parts:
            return None
        path = _compact(self.directory, job_files(self.directory), _part_number(parts[-1]))
        for part in parts:
            part.unlink()
        return path


def _compact(directory: Path, files: list[Path], parts_through: int) -> Path:
    """Stream ``files`` into one compacted trials.parquet (temp file + rename), one file open
    and one row group in memory at a time, so memory stays that of the largest part, not of
    the job."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schemas = [_open_file(f).schema_arrow for f in files]  # footers only
    if len({tuple(s.names) for s in schemas}) > 1:  # columns differ: let pandas align them
        return write_trials(read_trials(directory), directory, parts_through=parts_through)
    unified = pa.unify_schemas(schemas, promote_options="permissive")  # null -> list etc.
    meta = dict(schemas[0].metadata or {})
    meta[_PARTS_KEY] = str(parts_through).encode()
    unified = unified.with_metadata(meta)
    target = directory / TRIALS_FILE
    tmp = target.with_name(f".{TRIALS_FILE}.{os.getpid()}.tmp")
    with pq.ParquetWriter(tmp, unified) as writer:
        for f in files:
            with pq.ParquetFile(f) as pf:
                for group in range(pf.num_row_groups):
                    writer.write_table(pf.read_row_group(group).cast(unified))
    os.replace(tmp, target)
    return target


def _move_aside(path: Path, exc: Exception) -> None:
    """Move an unreadable trials file aside (its trials run again), with a warning."""
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    aside = path.with_name(f"{path.name}.corrupt-{stamp}")
    if aside.exists():
        aside = aside.with_name(f"{aside.name}-{os.getpid()}")
    os.replace(path, aside)
    log.warning("%s; moved it aside to %s, its trials will run again", exc, aside.name)


def _lock(path: Path) -> int:
    """Hold ``path``'s exclusive flock (waiting, with a note, while another run has it)."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
        log.warning("%s is held by another run (pid %s); waiting for it to finish", path, holder)
        fcntl.flock(fd, fcntl.LOCK_EX)
    os.ftruncate(fd, 0)
    os.pwrite(fd, str(os.getpid()).encode(), 0)
    return fd


def read_columns(directory: str | os.PathLike, columns: Sequence[str]) -> Any:
    """``columns`` of every row of a job folder as one pyarrow Table (each row once; no pandas,
    so a million rows stay a few arrays). FileNotFoundError when the folder holds no trials."""
    import pyarrow as pa

    files = job_files(Path(directory))
    if not files:
        raise FileNotFoundError(f"no {TRIALS_FILE} and no {PARTS_DIR} in {directory}")
    strings = [c for c in columns if SCHEMA.get(c) == "string"]
    tables = [_read_file(f, columns, dictionary=strings) for f in files]
    return pa.concat_tables(tables, promote_options="permissive") if len(tables) > 1 else tables[0]


def resume_keys(directory: str | os.PathLike) -> ResumeKeys:
    """Resume keys of every row of a job folder (reads only the key columns)."""
    return ResumeKeys.from_table(read_columns(directory, KEY))
