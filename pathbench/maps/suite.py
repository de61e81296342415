"""A MovingAI suite: every ``X.map`` of some folders or globs, each with its ``X.map.scen``
(the layout of the MovingAI benchmark downloads), for ``env=movingai env.suite=...``.

An entry is a folder (its ``*.map``), a glob (``maps/*.map``), or a ``.map`` file. A bare
name or pattern (no folder) that matches nothing on disk is matched against the bundled
maps (``pathbench data list``), as ``env.map`` is. Maps are paired in entry order, sorted by
name within an entry; a map named twice is taken once.
"""

from __future__ import annotations

import glob
import os
from collections.abc import Sequence
from fnmatch import fnmatch
from pathlib import Path

from pathbench.datasets import MOVINGAI_DIR, bundled_maps
from pathbench.errors import EnvConfigError

SCEN_SUFFIX = ".scen"  # X.map -> X.map.scen


def _entries(suite: str | os.PathLike[str] | Sequence[str | os.PathLike[str]]) -> list[str]:
    if isinstance(suite, str | os.PathLike):
        entries = [str(suite)]
    elif isinstance(suite, Sequence) and all(isinstance(e, str | os.PathLike) for e in suite):
        entries = [str(e) for e in suite]
    else:
        raise EnvConfigError(f"env.suite = {suite!r} is not allowed; expected a folder, a glob "
                             f"or a .map file, or a list of them")
    if not entries or any(not e.strip() for e in entries):
        raise EnvConfigError(f"env.suite = {suite!r}: expected a non-empty folder, glob or "
                             f".map file (or a list of them)")
    return entries


def _maps_of(entry: str) -> list[Path]:
    """The ``.map`` files one entry names (sorted), bundled ones for a bare name or pattern."""
    path = Path(entry).expanduser()
    if path.is_dir():
        found = sorted(path.glob("*.map"))
        if not found:
            raise EnvConfigError(f"env.suite entry {entry!r}: the folder holds no .map file")
        return found
    found = sorted(Path(p) for p in glob.glob(str(path)) if p.endswith(".map")
                   and Path(p).is_file())
    if not found and Path(entry).name == entry:  # a bare name or pattern: the bundled maps
        found = [MOVINGAI_DIR / m for m in bundled_maps() if fnmatch(m, entry)]
    if not found:
        raise EnvConfigError(f"env.suite entry {entry!r} matched no .map file (on disk, or "
                             f"bundled: {', '.join(bundled_maps())})")
    return found


def _scenario_file(map_path: Path) -> Path:
    scen = map_path.with_name(map_path.name + SCEN_SUFFIX)
    if scen.is_file():
        return scen
    others = sorted(p.name for p in map_path.parent.glob(f"{map_path.stem}*{SCEN_SUFFIX}"))
    hint = f"; found {', '.join(others)}: rename one, or run the map alone with env.map and " \
           f"env.scen" if others else ""
    raise EnvConfigError(f"env.suite: map {str(map_path)!r} has no scenario file "
                         f"{scen.name!r} beside it{hint}")


def suite_pairs(suite: str | os.PathLike[str] | Sequence[str | os.PathLike[str]]
                ) -> list[tuple[Path, Path]]:
    """(map, scenario file) of every map the suite names, in order; EnvConfigError naming the
    entry that matched nothing, the map without a scenario file, or two maps of one name
    (their rows, ``<env>/<name>``, would merge)."""
    pairs: dict[Path, Path] = {}
    for entry in _entries(suite):
        for map_path in _maps_of(entry):
            pairs.setdefault(map_path.resolve(), map_path)
    by_name: dict[str, Path] = {}
    for map_path in pairs.values():
        if map_path.stem in by_name:
            raise EnvConfigError(f"env.suite names two maps called {map_path.stem!r}: "
                                 f"{str(by_name[map_path.stem])!r} and {str(map_path)!r}; "
                                 f"expected one map per name (a map's rows are named "
                                 f"after it)")
        by_name[map_path.stem] = map_path
    return [(m, _scenario_file(m)) for m in pairs.values()]
