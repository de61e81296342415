"""Shared fixtures. NUMBA_CACHE_DIR defaults to a folder in the checkout so kernels compile once."""

from __future__ import annotations

import os
from pathlib import Path

_ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("NUMBA_CACHE_DIR", str(_ROOT / ".numba_cache"))

import pytest  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The MovingAI maps and scenarios shipped with the tests."""
    return DATA / "movingai"
