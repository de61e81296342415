"""The data shipped inside pathbench (pathbench/data/): real MovingAI maps, each with its
scenario file, usable by name on a fresh install (``pb.data_path("den520d.map")``,
``pb.load_map("den520d.map")``, ``env.map=den520d.map``; ``pathbench data list``).

A path that exists always wins: a bare file name is looked up among the bundled files only
when no such file exists where it points.
"""

from __future__ import annotations

import os
from pathlib import Path

from pathbench.errors import PathbenchError

DATA_DIR = Path(__file__).resolve().parent / "data"
MOVINGAI_DIR = DATA_DIR / "movingai"
DATA_SUFFIXES = (".map", ".scen")


class DataNotFoundError(PathbenchError, FileNotFoundError):
    """A data file is neither at the given path nor among the bundled files."""


def bundled() -> list[str]:
    """Names of the bundled MovingAI files (maps and scenario files), sorted."""
    return sorted(p.name for p in MOVINGAI_DIR.iterdir() if p.suffix in DATA_SUFFIXES)


def bundled_maps() -> list[str]:
    """Names of the bundled MovingAI maps (``X.map``; each has its ``X.map.scen``)."""
    return [n for n in bundled() if n.endswith(".map")]


def _listing() -> str:
    return f"the bundled files are {', '.join(bundled())} (pathbench data list)"


def data_path(name: str | os.PathLike[str]) -> Path:
    """The path of a bundled file, named ``den520d.map`` or ``movingai/den520d.map`` (its
    place under pathbench/data); DataNotFoundError listing what is bundled otherwise."""
    text = str(name).replace("\\", "/")
    bare = text.removeprefix(f"{MOVINGAI_DIR.name}/")
    if bare in bundled():
        return MOVINGAI_DIR / bare
    raise DataNotFoundError(f"{str(name)!r} is not a bundled data file; {_listing()}")


def find(path: str | os.PathLike[str]) -> Path:
    """``path`` when it names an existing file; else, for a bare file name (no folder), the
    bundled file of that name; else DataNotFoundError naming the path and what is bundled."""
    given = Path(path).expanduser()
    if given.is_file():
        return given
    if given.name == str(path) and given.name in bundled():
        return MOVINGAI_DIR / given.name
    raise DataNotFoundError(f"{str(path)!r}: no such file, and not a bundled name; "
                            f"{_listing()}")
