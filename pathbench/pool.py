"""The supervised pool of trial worker processes: the default way a job runs its trials.

The parent owns every worker. It hands a worker chunks of trials over a pipe, reads from a
small page of memory shared with it which trial it runs, in which phase (warm-up or
planning) and since when, and kills a worker whose trial runs past ``timeout_s`` plus
``GRACE_S`` (or whose warm-up runs past the warm-up limit), or whose resident memory, read
every ``MEMORY_EVERY_S`` while it runs a trial, is above ``runner.memory_limit_mb`` (that
trial's row: status ``memory``, with the memory read). A worker that exits is pinned to
the trial it was running, which is recorded as ``crashed``; the unfinished rest of what
it was given goes back in the queue and a fresh worker takes its place. Records come back
batched, in the order the worker ran them: at the end of a chunk, every ``SEND_EVERY_S``,
or when a batch holds ``BATCH_MAX`` records. A chunk is sized to about ``CHUNK_S`` of work
once trials have been timed, and a worker holds up to ``IN_FLIGHT`` chunks (the next one
waits in its pipe), so cheap trials cost few round trips and a worker never waits for the
parent between chunks; the pipes are widened to ``PIPE_BYTES`` so that neither side blocks
on a chunk or a batch of cheap trials half-written. A planner class travels to each worker
once (cloudpickle), not with every chunk. While the pool runs, what the parent held before
(interpreter, numba, the caller's specs and records) is frozen out of the cyclic garbage
collector (``gc.freeze``): each record brings three containers the collector tracks, and
the full collections they set off scanned all of it, as much of the parent's CPU per
cheap trial as the rest of its receive path.

Workers are plain interpreters started with ``subprocess`` (not ``multiprocessing``, which
cannot start children from inside the loky worker that runs a job of a Hydra multirun).
Idle workers are kept for the next call in the same process, so a multirun's jobs reuse
warm workers.
"""

from __future__ import annotations

import array
import atexit
import dataclasses
import fcntl
import gc
import mmap
import operator
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
import termios
import time
from collections import deque
from collections.abc import Callable
from multiprocessing.connection import Connection, wait
from typing import Any

import cloudpickle

from pathbench.peak_memory import resident_mb
from pathbench.trial import TrialSpec, base_record

GRACE_S = 1.0  # past timeout_s, the time the in-worker limit gets to report before the kill
SEND_EVERY_S = 0.2  # a worker sends the records it holds at least this often
BATCH_MAX = 1024  # ... and as soon as it holds this many (about 340 KB of cheap records)
CHUNK_S = 0.5  # once trials are timed, a chunk holds about this many seconds of them
FIRST_CHUNK = 64  # at most this many trials before any was timed
MAX_CHUNK = 4096  # about 280 KB of specs
IN_FLIGHT = 2  # chunks a worker holds: it runs one while the next waits in its pipe
PIPE_BYTES = 1 << 20  # each pipe's buffer: two full chunks, or two full batches of cheap records
_PIPE_SLACK = 3 * 4096  # a message's header and the pages the pipe's partly read ones leave unused
MEMORY_EVERY_S = 0.05  # with a memory limit: how often a busy worker's resident memory is read
_POLL_S = 0.25

# The shared page: (sequence, phase, trial index, monotonic start); a seqlock, the worker
# makes the sequence odd while it writes. A trial's index counts the trials sent to that
# worker before it (``_pack``'s ``first``), so it names the trial across the chunks it holds.
_STATE = struct.Struct("=dddd")
IDLE, WARMUP, FIRST_PLAN, PLAN = 0.0, 1.0, 2.0, 3.0
_PHASES = {"warmup": WARMUP, "first_plan": FIRST_PLAN, "plan": PLAN}
_DOING = {WARMUP: "warm-up (env, planner, JIT)", FIRST_PLAN: "the untimed first plan of this map "
          "(warm-up)", PLAN: "the trial"}
# What a worker's message says about its chunk.
MORE, DONE, RETIRE = "more", "done", "retire"


class _State:
    """A worker's shared page: the worker writes, the parent reads."""

    def __init__(self, fd: int):
        self.page = mmap.mmap(fd, mmap.PAGESIZE)
        self.seq = 0.0

    def set(self, phase: float, index: int) -> None:
        self.seq += 1
        _STATE.pack_into(self.page, 0, self.seq, phase, index, time.monotonic())
        self.seq += 1
        struct.pack_into("=d", self.page, 0, self.seq)

    def read(self) -> tuple[float, int, float] | None:
        """(phase, index, start), or None while the worker is writing it."""
        seq, phase, index, start = _STATE.unpack_from(self.page, 0)
        if int(seq) % 2 or _STATE.unpack_from(self.page, 0)[0] != seq:
            return None
        return phase, int(index), start


_FIELDS = tuple(f.name for f in dataclasses.fields(TrialSpec))
_CLASS = _FIELDS.index("planner_cls")
_fields_of = operator.attrgetter(*_FIELDS)


def _pack(chunk: list[TrialSpec], first: int, sent: dict[type, int]) -> bytes:
    """A chunk as rows of field values (cheap to pickle), each planner class replaced by its
    number in the worker's class table; classes the worker does not hold yet travel beside
    the rows (cloudpickle, so a class defined in a script or test still arrives). ``first``
    is the worker's index of the chunk's first trial (the shared page names trials by it)."""
    new: dict[int, bytes] = {}
    rows = []
    for spec in chunk:
        row = list(_fields_of(spec))
        cls = row[_CLASS]
        if cls not in sent:
            sent[cls] = len(sent)
            new[sent[cls]] = cloudpickle.dumps(cls, protocol=pickle.HIGHEST_PROTOCOL)
        row[_CLASS] = sent[cls]
        rows.append(row)
    return pickle.dumps((first, new, rows), protocol=pickle.HIGHEST_PROTOCOL)


def _unpack(data: bytes, classes: dict[int, type]) -> tuple[int, list[TrialSpec]]:
    """The worker's side of ``_pack``; ``classes`` is its class table, extended here."""
    first, new, rows = pickle.loads(data)
    classes.update((k, cloudpickle.loads(v)) for k, v in new.items())
    chunk = []
    for row in rows:
        row[_CLASS] = classes[row[_CLASS]]
        chunk.append(TrialSpec(*row))
    return first, chunk


def _widen(fd: int) -> int:
    """Give a pipe a ``PIPE_BYTES`` buffer where the system allows it (Linux; else, or past
    the user's pipe quota, it keeps its default and a large message is written in turns);
    returns the buffer's size in bytes (0 where it cannot be read: nothing is pipelined)."""
    try:
        return fcntl.fcntl(fd, fcntl.F_SETPIPE_SZ, PIPE_BYTES)
    except (AttributeError, OSError):  # not Linux, or past the quota
        pass
    try:
        return fcntl.fcntl(fd, fcntl.F_GETPIPE_SZ)
    except (AttributeError, OSError):
        return 0


class _Worker:
    """The parent's handle on one worker process and the trials it was given.

    ``pending`` holds the trials sent and not yet reported, in the order the worker runs
    them; records come back in that order, so the reported ones are always a prefix, and
    the worker's index of ``pending[0]`` is ``first``."""

    def __init__(self) -> None:
        task_r, task_w = os.pipe()
        result_r, result_w = os.pipe()
        self.capacity = _widen(task_w)
        _widen(result_w)
        page = tempfile.TemporaryFile()
        page.truncate(mmap.PAGESIZE)
        boot = (f"import sys; sys.path[:] = {sys.path!r}; import pathbench.pool as p; "
                f"p.worker_main({task_r}, {result_w}, {page.fileno()}, {os.getpid()})")
        self.proc = subprocess.Popen([sys.executable, "-c", boot],
                                     pass_fds=(task_r, result_w, page.fileno()))
        os.close(task_r)
        os.close(result_w)
        self.tasks = Connection(task_w, readable=False)
        self.results = Connection(result_r, writable=False)
        self.state = _State(page.fileno())
        page.close()
        self.pending: list[TrialSpec] = []
        self.first = 0
        self.chunks: deque[int] = deque()  # the sizes of the chunks it holds, oldest first
        # it gets no next chunk before this one is done: it runs a suspect (a trial run
        # alone), or the next chunk did not fit its pipe
        self.full = False
        self.since = 0.0  # when it started on its oldest chunk
        self.classes: dict[type, int] = {}  # planner classes this worker holds -> their ids

    def alive(self) -> bool:
        return self.proc.poll() is None

    def holds(self, index: int) -> bool:
        """Whether the worker's trial ``index`` is unreported."""
        return 0 <= index - self.first < len(self.pending)

    def spec(self, index: int) -> TrialSpec:
        return self.pending[index - self.first]

    def assign(self, chunk: list[TrialSpec], alone: bool) -> bool:
        """Send ``chunk``; it counts as held from then on, so a send that fails requeues it.

        A next chunk (one is held already) is sent only if it fits the room left in the
        pipe, so the write never waits for a worker busy with a trial (that wait could last
        as long as the trial, limits unchecked); False when it did not fit."""
        classes = dict(self.classes)
        data = _pack(chunk, self.first + len(self.pending), classes)
        if self.chunks and len(data) + _PIPE_SLACK > self.room():
            self.full = True
            return False
        if not self.chunks:
            self.since = time.monotonic()
        self.classes = classes
        self.pending.extend(chunk)
        self.chunks.append(len(chunk))
        self.full = alone
        self.tasks.send_bytes(data)
        return True

    def room(self) -> int:
        """Bytes the task pipe takes now without blocking (its buffer less what is unread)."""
        unread = array.array("i", [0])
        fcntl.ioctl(self.tasks.fileno(), termios.FIONREAD, unread, True)
        return self.capacity - unread[0]

    def reported(self, n: int) -> None:
        """The next ``n`` trials have their records."""
        del self.pending[:n]
        self.first += n

    def end(self) -> int:
        """Kill the process (if still running), reap it; returns its exit code."""
        if self.proc.poll() is None:
            self.proc.kill()
        code = self.proc.wait()
        self.tasks.close()
        self.results.close()
        return code


_idle: list[_Worker] = []  # live workers kept between calls in this process


@atexit.register
def _close_idle() -> None:
    for w in _idle:
        w.tasks.close()  # the worker reads EOF and exits
    for w in _idle:
        try:
            w.proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            w.end()
    _idle.clear()


def _died(code: int) -> str:
    if code < 0:
        try:
            return f"was killed by signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with code {code}"


def _chunk_size(queued: int, n_workers: int, trial_s: float | None) -> int:
    """A quarter of each worker's share of the queue, at most ``CHUNK_S`` of trials that
    take ``trial_s`` each (``FIRST_CHUNK`` trials while none was timed)."""
    most = FIRST_CHUNK if trial_s is None else CHUNK_S / max(trial_s, 1e-9)
    return max(1, min(MAX_CHUNK, int(most), queued // (4 * n_workers)))


def run_supervised(specs: list[TrialSpec], n_workers: int,
                   deliver: Callable[[list[dict[str, Any]]], None],
                   warmup_timeout_s: float | None, memory_limit_mb: float | None = None) -> None:
    """Run ``specs`` on ``n_workers`` supervised processes; ``deliver`` gets each batch of
    records. Every spec ends as exactly one record, whatever its planner does."""
    queue: deque[TrialSpec] = deque(specs)
    alone: deque[TrialSpec] = deque()  # unfinished when a worker died between trials
    # (planner, params, env) whose warm-up hung or killed its worker -> (status, error)
    broken: dict[tuple[type, str, str], tuple[str, str]] = {}
    pace: list[float] = []  # seconds per trial of the last chunk a worker finished

    def config(spec: TrialSpec) -> tuple[type, str, str]:
        return spec.planner_cls, spec.params_json, spec.env_json

    def take(n: int) -> list[TrialSpec]:
        """Up to ``n`` trials to run; trials of a broken planner config get its record now."""
        source = alone if alone else queue
        if not broken:  # the usual case: no trial to look at
            return [source.popleft() for _ in range(min(n, len(source)))]
        chunk, failed = [], []
        while source and len(chunk) < n:
            spec = source.popleft()
            if config(spec) in broken:
                status, error = broken[config(spec)]
                failed.append(base_record(spec, status, error))
            else:
                chunk.append(spec)
        deliver(failed)
        return chunk

    workers: list[_Worker] = []
    while _idle and len(workers) < n_workers:
        w = _idle.pop()
        if w.alive():
            workers.append(w)
        else:
            w.end()

    def retire(w: _Worker, records: list[dict[str, Any]], blame: int | None,
               known: bool = False) -> None:
        """Take ``w`` out; requeue its unfinished trials except ``blame``, whose record is
        given. Unless ``known`` (the worker said why it left), a death with no trial to
        blame makes every unfinished trial a suspect, to be run alone."""
        workers.remove(w)
        rest = [spec for i, spec in enumerate(w.pending, w.first) if i != blame]
        suspects = blame is None and not known and len(rest) > 1
        (alone if suspects else queue).extendleft(reversed(rest))
        deliver(records)

    def on_exit(w: _Worker) -> None:
        code = w.end()
        seen = w.state.read() or (IDLE, 0, 0.0)
        phase, index, _ = seen
        if phase == IDLE and len(w.pending) == 1:  # died alone with one trial: that one
            phase, index = PLAN, w.first
        if phase == IDLE or not w.holds(index):
            retire(w, [], None)
            return
        spec = w.spec(index)
        error = f"the worker process {_died(code)} during {_DOING[phase]}"
        if phase == WARMUP:
            broken[config(spec)] = ("crashed", f"{error} of an earlier trial of this planner "
                                               "config on this env")
        retire(w, [base_record(spec, "crashed", error)], index)

    def on_message(w: _Worker) -> bool:
        """Take one message; False when the worker is gone (exited or retiring)."""
        try:
            records, note = pickle.loads(w.results.recv_bytes())
        except (EOFError, OSError):
            on_exit(w)
            return False
        w.reported(len(records))
        deliver(records)
        if note == DONE:
            now = time.monotonic()
            pace[:] = [(now - w.since) / w.chunks.popleft()]
            w.since, w.full = now, False  # it goes on with the next chunk it holds, if any
        elif note == RETIRE:  # it timed out in Python and leaves (no half-compiled state kept)
            w.end()
            retire(w, [], None, known=True)
            return False
        return True

    def running(w: _Worker) -> tuple[float, int, float] | None:
        """(phase, index, start) of the trial ``w`` runs or warms up for; None between trials."""
        seen = w.state.read()
        if seen is None or seen[0] == IDLE or not w.holds(seen[1]):
            return None
        return seen

    def check_limits(w: _Worker, now: float) -> float:
        """Kill ``w`` if its trial or warm-up is past its limit; else seconds until it is."""
        seen = running(w)
        if seen is None:
            return _POLL_S
        phase, index, start = seen
        spec = w.spec(index)
        if phase == WARMUP:
            limit = warmup_timeout_s
            what = f"exceeded runner.warmup_timeout_s = {limit:g} s" if limit else ""
        else:
            limit = spec.timeout_s + GRACE_S if spec.timeout_s else None
            what = f"exceeded runner.timeout_s = {spec.timeout_s:g} s" if limit else ""
        if limit is None:
            return _POLL_S
        what = f"{_DOING[phase]} {what}"
        if now - start < limit:
            return limit - (now - start)
        w.end()
        if phase == WARMUP:
            broken[config(spec)] = ("timeout", f"{what} on an earlier trial of this planner "
                                               "config on this env")
        retire(w, [base_record(spec, "timeout", f"{what}; its worker was ended")], index)
        return 0.0

    def check_memory(w: _Worker, limit: float) -> None:
        """End ``w`` if it holds more than ``limit`` MiB while it runs a trial."""
        seen = running(w)
        if seen is None:
            return
        rss = resident_mb(w.proc.pid)
        if not rss > limit:  # NaN: it just exited (on_exit records it) or no /proc
            return
        phase, index, _ = seen
        spec = w.spec(index)
        what = (f"{_DOING[phase]}: the worker's resident memory reached {rss:.0f} MiB, above "
                f"runner.memory_limit_mb = {limit:g}")
        w.end()
        if phase == WARMUP:
            broken[config(spec)] = ("memory", f"{what} on an earlier trial of this planner "
                                              "config on this env")
        record = base_record(spec, "memory", f"{what}; its worker was ended")
        record["peak_rss_mb"] = rss
        retire(w, [record], index)

    def wants(w: _Worker | None) -> bool:
        """Whether ``w`` (None: a worker yet to start) takes a chunk now: when it holds none,
        or one of ordinary trials while no suspect waits (a suspect runs alone)."""
        return w is None or not w.chunks or (len(w.chunks) < IN_FLIGHT and not w.full
                                             and not alone)

    # objects someone else froze stay so: then nothing is frozen (or thawed) here
    freeze = gc.get_freeze_count() == 0
    if freeze:
        gc.freeze()
    next_memory_check = 0.0
    try:
        while queue or alone or any(w.chunks for w in workers):
            idle_first = sorted(workers, key=lambda w: len(w.chunks))
            for w in idle_first + [None] * (n_workers - len(workers)):
                if not wants(w):
                    continue
                single = bool(alone)
                chunk = take(1 if single else _chunk_size(len(queue), n_workers,
                                                          pace[0] if pace else None))
                if not chunk:
                    break
                if w is None:
                    w = _Worker()
                    workers.append(w)
                try:
                    if not w.assign(chunk, single):  # no room in its pipe yet: later
                        queue.extendleft(reversed(chunk))
                except OSError:
                    on_exit(w)
            busy = [w for w in workers if w.chunks]
            now = time.monotonic()
            pause = min([_POLL_S, *(check_limits(w, now) for w in list(busy))])
            if memory_limit_mb is not None:
                if now >= next_memory_check:
                    for w in [w for w in workers if w.chunks]:
                        check_memory(w, memory_limit_mb)
                    next_memory_check = now + MEMORY_EVERY_S
                pause = min(pause, MEMORY_EVERY_S)
            busy = [w for w in workers if w.chunks]
            for conn in wait([w.results for w in busy], timeout=max(0.0, pause)):
                w = next(w for w in busy if w.results is conn)
                while on_message(w) and w.chunks and w.results.poll():
                    pass
    finally:
        for w in workers:
            if w.chunks:  # interrupted mid-chunk: its trials are abandoned
                w.end()
            else:
                _idle.append(w)
        if freeze:
            gc.unfreeze()


def _die_with(parent: int) -> None:
    """Have the kernel kill this process when its parent dies (Linux), so a worker stuck in a
    planner never outlives a killed job."""
    if sys.platform.startswith("linux"):
        import ctypes

        pr_set_pdeathsig = 1
        ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGKILL)
    if os.getppid() != parent:  # the parent died before the call above
        os._exit(1)


def worker_main(task_fd: int, result_fd: int, page_fd: int, parent: int) -> None:
    """A worker's loop: run each chunk it is given, report records in batches."""
    _die_with(parent)
    from pathbench.trial import run_trial

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    tasks = Connection(task_fd, writable=False)
    results = Connection(result_fd, readable=False)
    state = _State(page_fd)
    os.close(page_fd)

    def send(batch: list, note: str) -> None:
        results.send_bytes(pickle.dumps((batch, note), protocol=pickle.HIGHEST_PROTOCOL))

    classes: dict[int, type] = {}
    while True:
        try:
            first, chunk = _unpack(tasks.recv_bytes(), classes)
        except EOFError:
            return
        batch: list[dict[str, Any]] = []
        last = time.monotonic()
        end = first + len(chunk)
        for i, spec in enumerate(chunk, first):
            record = run_trial(spec, mark=lambda phase, i=i: state.set(_PHASES[phase], i),
                               catch_interrupts=True)
            state.set(IDLE, i)
            batch.append(record)
            if record["status"] == "timeout":
                send(batch, RETIRE)
                return
            if i + 1 < end and (len(batch) >= BATCH_MAX
                                or time.monotonic() - last >= SEND_EVERY_S):
                send(batch, MORE)
                batch, last = [], time.monotonic()
        send(batch, DONE)
