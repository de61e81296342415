"""A process's peak resident memory over a call: reset before it, exact after it."""

from __future__ import annotations

import os
import sys
import threading

import numpy as np
import pytest

from pathbench.peak_memory import PeakRSS, resident_mb

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the high-water mark reset needs Linux's /proc")


def touch(mib: int) -> None:
    block = np.empty(mib * 2**20, dtype=np.uint8)
    block[::4096] = 1


def test_the_peak_is_the_calls_not_the_processs():
    peak = PeakRSS()
    touch(300)  # an earlier, larger peak of this process
    peak.reset()
    base = resident_mb(os.getpid())
    touch(60)
    assert 50 < peak.peak_mb() - base < 300  # 60 MiB touched, some of it resident already


def test_a_thread_that_exited_after_a_larger_peak_does_not_leak_into_the_next_call():
    """Linux keeps an exited thread's mark apart (``ru_maxrss`` includes it, the reset does
    not clear it): the peak is then read from /proc/self/status."""
    thread = threading.Thread(target=touch, args=(600,))
    thread.start()
    thread.join()
    peak = PeakRSS()
    peak.reset()
    base = resident_mb(os.getpid())
    touch(40)
    assert 30 < peak.peak_mb() - base < 300  # 40 MiB touched, not the thread's 600
