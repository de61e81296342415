"""Resident memory of a process: its peak over one planning call, and the current figure.

Python's tracemalloc sees only Python's own allocations, not numba's arrays, OMPL or any
other native code, so a trial's memory is the worker's resident set as the kernel counts
it. On Linux, writing ``5`` to ``/proc/self/clear_refs`` resets the process's high-water
mark (``VmHWM`` in ``/proc/self/status``) to its current resident set; read after the call,
the mark is the peak during the call (the whole process: interpreter, numba, maps
included). Where the mark cannot be reset (not Linux, or ``clear_refs`` not writable),
the peak is NaN: the lifetime maximum (``ru_maxrss``) would be a number, but not the
trial's.

Reading ``/proc/self/status`` costs tens of microseconds, so the mark is read through
``getrusage`` (a few): Linux's ``ru_maxrss`` is the larger of the mark and the marks of
threads that exited (``signal->maxrss``, which nothing resets). Right after the reset,
``ru_maxrss`` no larger than the resident set now (``/proc/self/statm``) shows that no
exited thread's mark is above it, so after the call ``ru_maxrss`` is the call's peak; when
it is larger, that trial's peak is read from ``/proc/self/status`` instead.
"""

from __future__ import annotations

import math
import os
import resource

_KB_PER_MB = 1024.0
_PAGE_KB = os.sysconf("SC_PAGE_SIZE") // 1024 if hasattr(os, "sysconf") else 4


def status_mb(status: bytes, field: bytes) -> float:
    """A ``/proc/PID/status`` memory field (``b"VmHWM"``, ``b"VmRSS"``) in MiB; NaN if absent."""
    at = status.find(field + b":")
    if at < 0:
        return math.nan
    end = status.find(b"kB", at)
    return int(status[at + len(field) + 1:end]) / _KB_PER_MB


class PeakRSS:
    """This process's resident-memory high-water mark, reset before a call and read after.

    The two /proc files stay open (a read of status at offset 0 renders it afresh); they
    are opened again in a forked child, whose /proc/self is another process."""

    def __init__(self) -> None:
        self._pid = -1
        self._clear: int | None = None
        self._status = self._statm = -1
        self._by_rusage = False

    def _open(self) -> None:
        self._pid = os.getpid()
        self._clear = None
        try:
            self._status = os.open("/proc/self/status", os.O_RDONLY)
            self._statm = os.open("/proc/self/statm", os.O_RDONLY)
            self._clear = os.open("/proc/self/clear_refs", os.O_WRONLY)
            os.write(self._clear, b"5")
        except OSError:  # no /proc, or the mark cannot be reset here: peaks are NaN
            self._clear = None

    def reset(self) -> None:
        """Start a measurement: the high-water mark drops to the current resident set."""
        if self._pid != os.getpid():
            self._open()
        if self._clear is None:
            return
        os.write(self._clear, b"5")
        mark_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        resident_kb = int(os.pread(self._statm, 128, 0).split()[1]) * _PAGE_KB
        self._by_rusage = mark_kb <= resident_kb

    def peak_mb(self) -> float:
        """The high-water mark since ``reset`` in MiB; NaN where it could not be reset."""
        if self._clear is None or self._pid != os.getpid():
            return math.nan
        if self._by_rusage:
            return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / _KB_PER_MB
        return status_mb(os.pread(self._status, 4096, 0), b"VmHWM")


def resident_mb(pid: int) -> float:
    """Process ``pid``'s resident memory now (``VmRSS``) in MiB; NaN if it cannot be read."""
    try:
        with open(f"/proc/{pid}/status", "rb") as f:
            return status_mb(f.read(), b"VmRSS")
    except OSError:
        return math.nan
