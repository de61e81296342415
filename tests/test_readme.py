"""Every ```bash and ```python block of README.md runs as written, in order, in one fresh
folder (so a block may use what an earlier one wrote, as a reader's shell would). A block
right after a ``<!-- not-run: REASON -->`` line is skipped with its reason (the pip install
lines, the hours-long sweeps); those are listed in the skip summary and counted below."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
BLOCK = re.compile(r"(?:<!-- not-run: (?P<reason>[^>]*?) -->\n)?```(?P<lang>bash|python)\n"
                   r"(?P<code>.*?)```", re.S)
MAX_NOT_RUN = 5  # the install lines and the few runs too long for a test; keep it small


@dataclass(frozen=True)
class Block:
    line: int
    lang: str
    code: str
    not_run: str | None


def readme_blocks() -> list[Block]:
    text = README.read_text(encoding="utf-8")
    return [Block(text.count("\n", 0, m.start("lang")) + 1, m["lang"], m["code"], m["reason"])
            for m in BLOCK.finditer(text)]


BLOCKS = readme_blocks()


def test_the_readme_has_blocks_and_few_of_them_are_not_run():
    assert sum(b.lang == "python" for b in BLOCKS) >= 1
    assert sum(b.lang == "bash" and b.not_run is None for b in BLOCKS) >= 3
    not_run = [b for b in BLOCKS if b.not_run is not None]
    assert all(b.not_run.strip() for b in not_run)
    assert len(not_run) <= MAX_NOT_RUN, [b.line for b in not_run]
    assert "<!-- not-run" not in BLOCK.sub("", README.read_text(encoding="utf-8")), \
        "a not-run mark must stand on the line right before a code block"


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """The one folder every block runs in (a fresh working directory)."""
    return tmp_path_factory.mktemp("readme")


@pytest.mark.parametrize("block", BLOCKS, ids=[f"line{b.line}-{b.lang}" for b in BLOCKS])
def test_readme_block_runs_as_written(block: Block, folder: Path):
    if block.not_run is not None:
        pytest.skip(f"README line {block.line}: not-run: {block.not_run}")
    env = {**os.environ, "MPLBACKEND": "Agg",
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    command = ([sys.executable, "-c", block.code] if block.lang == "python"
               else ["bash", "-euo", "pipefail", "-c", block.code])
    res = subprocess.run(command, cwd=folder, env=env, capture_output=True, text=True,
                         timeout=1800, stdin=subprocess.DEVNULL)
    assert res.returncode == 0, (f"README line {block.line} ({block.lang}) failed with "
                                 f"{res.returncode}:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}")
