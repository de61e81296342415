"""Where a result came from: package versions, git revision, host and CPU."""

from __future__ import annotations

import functools
import json
import platform
import socket
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

_PACKAGES = ("pathbench", "numpy", "numba", "scipy", "pandas", "joblib", "hydra-core", "optuna")


@functools.cache
def versions() -> dict[str, str]:
    """Versions of Python and the packages that shape results (absent ones omitted)."""
    out = {"python": platform.python_version()}
    for name in _PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            continue
    return out


@functools.cache
def versions_json() -> str:
    return json.dumps(versions(), sort_keys=True)


@functools.cache
def git_rev() -> str:
    """The pathbench checkout's commit (with ``-dirty`` if modified), or "" when not in git."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return rev + ("-dirty" if dirty else "")


@functools.cache
def host() -> str:
    return socket.gethostname()


@functools.cache
def cpu() -> str:
    """CPU model name (from /proc/cpuinfo on Linux) and the number of logical cores."""
    import os

    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model} x{os.cpu_count()}"
