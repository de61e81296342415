"""Run one of pathbench's commands the way a user does: ``python -m MODULE ARGS`` in a folder,
with this process's environment, and fail with its stderr when it exits non-zero."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def run_module(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    res = subprocess.run([sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True,
                         env=dict(os.environ), timeout=900)
    assert res.returncode == 0, res.stderr
    return res
