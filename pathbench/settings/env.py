"""The ``env:`` block (conf/env/*.yaml), checked as pathbench/envs.py will read it.

Besides the keys, this finds the size of the work an env makes (cells per map, maps,
scenarios) without building it, for the memory estimate (pathbench.settings.memory).
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pathbench.envs import SOURCES
from pathbench.errors import ConfigError
from pathbench.settings import checks
from pathbench.settings.names import safe_name

KINDS = ("static", "dynamic")
COMMON_KEYS = ("name", "kind", "source", "select", "dynamic")
SOURCE_KEYS: dict[str, tuple[str, ...]] = {  # keys each source of pathbench/envs.py reads
    "paper": ("map",),
    "movingai": ("map", "scen", "suite"),
    "generator": ("generator", "params", "n_maps", "first_seed"),
    "family": ("sizes", "n", "density", "seed", "corner", "max_side", "tolerance"),
}
SELECT_MODES = ("all", "first", "buckets", "sample")
SELECT_KEYS = ("mode", "n", "buckets", "seed")
_MOVINGAI_HEADER_LINES = 8  # 'type', 'height', 'width', 'map' (blank lines allowed between)


@dataclass(frozen=True)
class EnvSettings:
    """A checked ``env:`` block and the size of what it makes."""

    name: str
    kind: str
    source: str
    width: int  # of its largest map (0: not known before the map is read)
    height: int
    n_maps: int
    n_scenarios: int  # an upper bound: scenarios after the selection

    @property
    def cells(self) -> int:
        return self.width * self.height


def _select(block: Mapping[str, Any]) -> tuple[str, int | None]:
    """Check ``env.select``; return (mode, n)."""
    sel = checks.mapping("env.select", block.get("select") or {})
    checks.known_keys("env.select", sel, SELECT_KEYS)
    mode = checks.choice("env.select.mode", sel.get("mode", "all"), SELECT_MODES)
    n = checks.integer("env.select.n", sel["n"], low=1) if "n" in sel else None
    if "buckets" in sel:
        b = sel["buckets"]
        ok = (isinstance(b, list | tuple) and len(b) == 2
              and all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in b)
              and b[0] <= b[1])
        if not ok:
            raise checks.bad("env.select.buckets", b, "an inclusive range [low, high] of "
                                                      "integers with 0 <= low <= high")
    if "seed" in sel:
        checks.integer("env.select.seed", sel["seed"], low=0)
    if mode in ("first", "sample") and n is None:
        raise checks.bad("env.select.n", None, f"an integer >= 1 with env.select.mode = {mode!r}")
    return mode, n


def _selected(mode: str, n: int | None, available: int) -> int:
    return min(n, available) if mode in ("first", "sample") and n is not None else available


def _generator(block: Mapping[str, Any]) -> tuple[int, int, int, int]:
    """Check a generator env; return (width, height, maps, scenarios)."""
    from pathbench.maps.generators import GENERATORS

    gen = checks.choice("env.generator", block.get("generator"), GENERATORS)
    params = checks.mapping("env.params", block.get("params") or {})
    signature = inspect.signature(GENERATORS[gen]).parameters
    allowed = [p for p in signature if p != "seed"]
    checks.known_keys("env.params", params, allowed)
    for p in allowed:
        if p not in params and signature[p].default is inspect.Parameter.empty:
            raise checks.bad(f"env.params.{p}", None, f"a value (generator {gen!r} needs "
                                                       f"{', '.join(allowed)})")
    width = checks.integer("env.params.width", params["width"], low=2)
    height = checks.integer("env.params.height", params["height"], low=2)
    n_maps = checks.integer("env.n_maps", block.get("n_maps", 1), low=1)
    checks.integer("env.first_seed", block.get("first_seed", 0), low=0)
    return width, height, n_maps, n_maps


def _family(block: Mapping[str, Any]) -> tuple[int, int, int, int]:
    """Check a map-family env (pathbench/maps/family.py); return (width, height, maps,
    scenarios) of its largest map size."""
    sizes = block.get("sizes", [32, 40])
    if not isinstance(sizes, list | tuple) or not sizes:
        raise checks.bad("env.sizes", sizes, "a non-empty list of map sides, e.g. [32, 40]")
    sides = [checks.integer("env.sizes", s, low=8) for s in sizes]
    n = checks.integer("env.n", block.get("n", 10), low=1)
    checks.number("env.density", block.get("density", 0.318), low=0.0, high=0.9)
    checks.integer("env.seed", block.get("seed", 2021), low=0)
    return max(sides), max(sides), n * len(sides), n * len(sides)


def _file(block: Mapping[str, Any], key: str) -> Path:
    from pathbench.datasets import DataNotFoundError, find

    value = block.get(key)
    suffix = ".map" if key == "map" else ".scen"
    if value in (None, "", "???") or not isinstance(value, str):
        raise checks.bad(f"env.{key}", value, f"the path of a MovingAI {suffix} file")
    try:
        return find(value)
    except DataNotFoundError as exc:
        raise ConfigError(f"env.{key} = {exc}; expected the path of a MovingAI {suffix} "
                          f"file or a bundled name") from None


def _movingai_size(path: Path) -> tuple[int, int]:
    """(width, height) from a .map header ((0, 0) when it is malformed: the map reader names
    the line when the env is built)."""
    size: dict[str, int] = {}
    with open(path, encoding="latin-1") as f:
        for _, line in zip(range(_MOVINGAI_HEADER_LINES), f, strict=False):
            parts = line.split()
            if len(parts) == 2 and parts[0].lower() in ("height", "width") and parts[1].isdigit():
                size[parts[0].lower()] = int(parts[1])
    return size.get("width", 0), size.get("height", 0)


def _movingai_maps(block: Mapping[str, Any]) -> list[tuple[int, int, int]]:
    """(width, height, scenario lines) of each map of a MovingAI env: env.map, or every map
    of env.suite (pathbench.maps.suite)."""
    from pathbench.errors import EnvConfigError
    from pathbench.maps.suite import suite_pairs

    if block.get("suite") is not None:
        try:
            pairs = suite_pairs(block["suite"])
        except EnvConfigError as exc:
            raise ConfigError(str(exc)) from None
    else:
        pairs = [(_file(block, "map"), _file(block, "scen"))]
    sizes = []
    for map_path, scen_path in pairs:
        with open(scen_path, encoding="latin-1") as f:
            lines = sum(1 for line in f if line.strip())
        sizes.append((*_movingai_size(map_path), max(0, lines - 1)))  # line 1: 'version 1'
    return sizes


def _paper(block: Mapping[str, Any]) -> tuple[int, int, int, int]:
    from pathbench.maps import paper

    name = checks.choice("env.map", block.get("map", block.get("name")), paper.PAPER_ENVS)
    height, width = paper.PAPER_ENVS[name]().grid.shape
    return width, height, 1, 1


_SIZES = {"paper": _paper, "generator": _generator, "family": _family}


def _dynamic(name: str, block: Mapping[str, Any]) -> None:
    from pathbench.dynamic.config import world_settings

    dyn = checks.mapping("env.dynamic", block["dynamic"])
    world_settings(name, dyn)  # the world's scalar settings and its top-level keys
    if not isinstance(dyn.get("obstacles") or [], list | tuple):
        raise checks.bad("env.dynamic.obstacles", dyn["obstacles"], "a list of obstacles")
    if dyn.get("sudden") is not None:
        checks.mapping("env.dynamic.sudden", dyn["sudden"])


def check_env(block: Mapping[str, Any]) -> EnvSettings:
    """The ``env:`` block, every key checked for the sources this module knows."""
    name = safe_name("env.name", block.get("name"))
    source = checks.choice("env.source", block.get("source"), SOURCES)
    kind = checks.choice("env.kind", block.get("kind", "static"), KINDS)
    if source in SOURCE_KEYS:  # a source added to envs.SOURCES without a row here: not checked
        checks.known_keys("env", block, COMMON_KEYS + SOURCE_KEYS[source])
    has_block = block.get("dynamic") is not None
    if (kind == "dynamic") != has_block:
        raise checks.bad("env.kind", kind, "'dynamic' with an env.dynamic block (moving "
                                           "obstacles, robot speed, sensor), 'static' without "
                                           f"one; this env has {'one' if has_block else 'none'}")
    if has_block:
        _dynamic(name, block)
    mode, n = _select(block)
    if source == "movingai":  # the selection applies to each map
        maps = _movingai_maps(block)
        return EnvSettings(name, kind, source, max(m[0] for m in maps), max(m[1] for m in maps),
                           len(maps), sum(_selected(mode, n, m[2]) for m in maps))
    width, height, n_maps, available = _SIZES[source](block) if source in _SIZES else (0, 0, 1, 1)
    return EnvSettings(name, kind, source, width, height, n_maps, _selected(mode, n, available))
