"""Shared fixtures. NUMBA_CACHE_DIR defaults to a folder in the checkout so kernels compile once."""

from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

_ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("NUMBA_CACHE_DIR", str(_ROOT / ".numba_cache"))

import pytest  # noqa: E402
from cli_run import run_module  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels() -> None:
    """On a cold numba cache (CI's fresh clone), compile the planners' kernels first, once, in
    a process per core (``jit_cache.warm``): otherwise each test process compiles what it
    meets first, the workers of a ``pathbench`` command several at once."""
    import pathbench as pb
    from pathbench.jit_cache import compile_notice, warm

    if compile_notice() is not None:
        warm([n for n in pb.list_planners() if not pb.planner_class(n).unavailable],
             os.cpu_count() or 1)


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The MovingAI maps and scenarios shipped with the tests."""
    return DATA / "movingai"


@dataclass(frozen=True)
class SmallSweep:
    """A small multirun through the real ``pathbench`` command, after its ``--dry-run``."""

    args: tuple[str, ...]  # the command line of both
    cwd: Path
    sweep: Path
    dry: subprocess.CompletedProcess  # ``pathbench --dry-run ARGS``
    dry_wrote: bool  # the sweep folder existed after the dry run
    run: subprocess.CompletedProcess  # ``pathbench ARGS``, after the dry run


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory: pytest.TempPathFactory) -> SmallSweep:
    """Two planners on two static envs (2 scenarios x 3 trials) and pio, which does not
    apply to them (its jobs count and run 0 trials): the sweep of test_cli's end-to-end run
    and resume and of test_cli_ux's dry-run counts, run once for both; the default launcher,
    backend and progress line, as a user runs it. The tests that read it only add to it
    what a resume or a dry run writes (nothing)."""
    cwd = tmp_path_factory.mktemp("small_sweep")
    sweep = cwd / "sweep"
    args = ("planner=astar,dijkstra,pio", "env=movingai,random", "runner.trials=3",
            "env.select.mode=first", "env.select.n=2", f"hydra.sweep.dir={sweep}")
    dry = run_module("pathbench", "--dry-run", *args, cwd=cwd)
    wrote = sweep.exists()
    return SmallSweep(args, cwd, sweep, dry, wrote, run_module("pathbench", *args, cwd=cwd))
