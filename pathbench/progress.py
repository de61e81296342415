"""Progress while trials run: one line for a job, or one line for a whole sweep.

A single run shows its job's trials: a tqdm bar on a terminal, a plain line every
``PLAIN_EVERY_S`` seconds elsewhere (CI logs, files). A multirun's jobs run in other
processes (the joblib launcher's workers), so they show nothing themselves; the Hydra
process shows the sweep's line instead (``SweepMonitor``, started by the SweepProgress
callback): trials recorded in the sweep's job folders out of the trials of every job, as
``python -m pathbench.dry_run`` counts them (the ``--dry-run`` counts, computed once,
in a child process, while the jobs start), with the rate and the time left.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any, TextIO

PLAIN_EVERY_S = 10.0  # off a terminal: a line this often
TTY_EVERY_S = 0.5  # on a terminal: the sweep line's refresh
POLL_S = 1.0  # off a terminal: how often the sweep's trials files are looked at


def duration(seconds: float) -> str:
    """``1h02m``, ``3m05s``, ``12s``."""
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    return f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s"


def plain_line(label: str, done: int, total: int | None, rate: float) -> str:
    """``LABEL: 40/100 trials (40%), 3.2 trials/s, ETA 19s``; total None: not known yet."""
    if total is None:
        return f"{label}: {done} trials, {rate:.2g} trials/s (counting the sweep's trials)"
    share = f" ({100 * done / total:.0f}%)" if total else ""
    eta = f", ETA {duration((total - done) / rate)}" if rate > 0 and done < total else ""
    return f"{label}: {done}/{total} trials{share}, {rate:.2g} trials/s{eta}"


class PlainProgress:
    """tqdm's ``update`` / ``close`` / context-manager interface for logs: a plain line every
    ``every_s`` seconds, from a daemon thread (so lines come while a trial or a compile
    runs long and nothing finishes), and a last one at ``close``."""

    def __init__(self, total: int | None, label: str, file: TextIO, initial: int = 0,
                 every_s: float = PLAIN_EVERY_S):
        self.total, self.label, self.file, self.every_s = total, label, file, every_s
        self.n = self._first = initial
        self._start = time.monotonic()
        self._closed = threading.Event()
        self._ticker = threading.Thread(target=self._tick, name="progress-lines", daemon=True)
        self._ticker.start()

    def _tick(self) -> None:
        while not self._closed.wait(self.every_s):
            self.print()

    def rate(self) -> float:
        elapsed = time.monotonic() - self._start
        return (self.n - self._first) / elapsed if elapsed > 0 else 0.0

    def update(self, n: int = 1) -> None:
        self.n += n

    def print(self) -> None:
        print(plain_line(self.label, self.n, self.total, self.rate()), file=self.file,
              flush=True)

    def close(self) -> None:
        if not self._closed.is_set():
            self._closed.set()
            self._ticker.join()
            self.print()

    def __enter__(self) -> PlainProgress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class _Silent:
    def update(self, n: int = 1) -> None:
        pass

    def __enter__(self) -> _Silent:
        return self

    def __exit__(self, *exc: Any) -> None:
        pass


def progress_bar(total: int | None, label: str, file: TextIO = sys.stderr, initial: int = 0,
                 leave: bool = False, every_s: float = PLAIN_EVERY_S) -> Any:
    """A tqdm bar on a terminal (``leave``: kept when done), else a PlainProgress."""
    if file.isatty():
        from tqdm.auto import tqdm

        return tqdm(total=total, initial=initial, desc=label, unit="trial", leave=leave,
                    file=file, dynamic_ncols=True)
    return PlainProgress(total, label, file, initial, every_s)


def job_progress(total: int, label: str, enabled: bool, multirun: bool) -> Any:
    """A job's progress: its own line in a single run; nothing in a multirun, whose
    sweep line the Hydra process shows (SweepMonitor)."""
    if not enabled or multirun or total == 0:
        return _Silent()
    return progress_bar(total, label)


class _RowCounter:
    """Rows of the trials files under a sweep's job folders (footers read once per file)."""

    def __init__(self, sweep: Path):
        self.sweep = sweep
        self._rows: dict[tuple[str, int, int], int] = {}

    def folder(self, job: Path) -> int:
        import pyarrow.parquet as pq

        from pathbench.results import job_files

        n = 0
        for f in job_files(job):
            st = f.stat()
            key = (str(f), st.st_mtime_ns, st.st_size)
            if key not in self._rows:
                self._rows[key] = pq.ParquetFile(f).metadata.num_rows
            n += self._rows[key]
        return n

    def count(self, plan: list[dict[str, Any]] | None) -> int:
        """Recorded trials: of each planned job (at most its trials, at least what the
        sweep held of it at the count), or of every job folder while no plan is known."""
        try:
            if plan is None:
                return sum(self.folder(d) for d in self.sweep.iterdir() if d.is_dir())
            return sum(min(j["trials"], max(j["recorded"], self.folder(self.sweep / j["subdir"])))
                       for j in plan)
        except (OSError, ValueError):  # a part compacted away while read: the next poll sees
            return -1


class SweepMonitor:
    """The sweep's one progress line, refreshed by a daemon thread until ``stop``."""

    def __init__(self, sweep: Path, argv: list[str], file: TextIO = sys.stderr):
        self.sweep, self.file = sweep, file
        self._stop = threading.Event()
        self._counter = _RowCounter(sweep)
        self._plan: list[dict[str, Any]] | None = None
        self._out = tempfile.TemporaryFile("w+")  # a file, not a pipe: no size limit
        self._count = subprocess.Popen(
            [sys.executable, "-m", "pathbench.dry_run", *argv, f"hydra.sweep.dir={sweep}"],
            stdout=self._out, stderr=subprocess.DEVNULL, text=True)
        self._thread = threading.Thread(target=self._run, name="sweep-progress", daemon=True)

    def start(self) -> SweepMonitor:
        self._thread.start()
        return self

    def _read_plan(self) -> None:
        if self._plan is not None or self._count.poll() is None:
            return
        self._out.seek(0)
        out = self._out.read()
        self._out.close()
        try:
            self._plan = json.loads(out) if self._count.returncode == 0 else []
        except ValueError:
            self._plan = []

    def _run(self) -> None:
        tty = self.file.isatty()
        first = max(self._counter.count(None), 0)
        bar = progress_bar(None, "sweep", self.file, initial=first, leave=True)
        while True:
            stopping = self._stop.wait(TTY_EVERY_S if tty else POLL_S)
            self._read_plan()
            if self._plan and bar.total is None:
                bar.total = sum(j["trials"] for j in self._plan)
            done = self._counter.count(self._plan or None)
            if done > bar.n:
                bar.update(done - bar.n)
            if stopping:
                break
            if tty:
                bar.refresh()
        bar.close()

    def stop(self) -> None:
        """Show the last count and end the line; end the count if it still runs."""
        if self._count.poll() is None:
            self._count.kill()
            self._count.wait()
        self._stop.set()
        self._thread.join(timeout=30)


_MONITORS: dict[Path, SweepMonitor] = {}


def start_sweep_monitor(sweep: Path, argv: list[str]) -> None:
    """Show the line of the sweep ``pathbench ARGV`` runs into ``sweep``."""
    _MONITORS[sweep] = SweepMonitor(sweep, argv).start()


def stop_sweep_monitor(sweep: Path) -> None:
    """End the sweep's line (nothing when it has none)."""
    monitor = _MONITORS.pop(sweep, None)
    if monitor is not None:
        monitor.stop()
