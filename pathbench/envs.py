"""Environments a run can name: the paper's maps, MovingAI benchmarks, seeded generators, and
the seeded family of paper-like maps (``pathbench.maps.family``).

An env config (conf/env/*.yaml) has a ``source`` and the fields that source needs; it
becomes an :class:`Environment`, a named list of queries (one per scenario). An env of
``kind: dynamic`` also has a ``dynamic:`` block (moving obstacles, robot speed, sensor; see
``pathbench.dynamic.config``), attached to each query and turned into a seeded world per
trial.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pathbench.dynamic.config import build_world
from pathbench.errors import EnvConfigError
from pathbench.grid import Grid


@dataclass(frozen=True, eq=False)
class Query:
    """One start/goal problem on one map."""

    scenario_id: int
    grid: Grid
    start: np.ndarray
    goal: np.ndarray
    bucket: int | None = None
    optimal_length: float | None = None  # a published octile optimum (MovingAI), if any
    dynamic: Mapping[str, Any] | None = None  # the env's ``dynamic:`` block (kind dynamic)


@dataclass(frozen=True, eq=False)
class Environment:
    """A named set of queries. ``kind`` is ``static`` or ``dynamic``."""

    name: str
    kind: str
    queries: tuple[Query, ...]


def _paper(cfg: Mapping[str, Any]) -> list[Query]:
    from pathbench.maps import paper

    name = cfg.get("map", cfg["name"])
    if name not in paper.PAPER_ENVS:
        raise EnvConfigError(f"env {cfg['name']!r}: env.map = {name!r} is not a paper environment; "
                             f"expected one of {', '.join(map(repr, paper.PAPER_ENVS))}")
    env = paper.PAPER_ENVS[name]()
    return [Query(0, env.grid, np.asarray(env.start, float), np.asarray(env.goal, float))]


def _select(cfg: Mapping[str, Any], scenarios: list[Query]) -> list[Query]:
    """Apply ``select`` (all, first N, a bucket range, or a seeded sample) to an env's queries."""
    sel = dict(cfg.get("select") or {})
    mode = sel.get("mode", "all")
    if mode == "all":
        return scenarios
    if mode == "first":
        return scenarios[: int(sel["n"])]
    if mode == "buckets":
        lo, hi = (int(b) for b in sel["buckets"])
        return [s for s in scenarios if s.bucket is not None and lo <= s.bucket <= hi]
    if mode == "sample":
        n = min(int(sel["n"]), len(scenarios))
        rng = np.random.default_rng(int(sel.get("seed", 0)))
        idx = np.sort(rng.choice(len(scenarios), n, replace=False))
        return [scenarios[i] for i in idx]
    raise EnvConfigError(f"env {cfg['name']!r}: env.select.mode = {mode!r} is not allowed; "
                         f"expected one of 'all', 'first', 'buckets', 'sample'")


def _existing(cfg: Mapping[str, Any], key: str) -> Path:
    from pathbench.datasets import DataNotFoundError, find

    value = cfg.get(key)
    if value in (None, "", "???"):
        raise EnvConfigError(f"env {cfg['name']!r}: env.{key} is required (a path to a MovingAI "
                             f"{'.map' if key == 'map' else '.scen'} file)")
    try:
        return find(str(value))
    except DataNotFoundError as exc:
        raise EnvConfigError(f"env {cfg['name']!r}: env.{key} = {exc}") from None


def _movingai(cfg: Mapping[str, Any]) -> list[Query]:
    """The queries of one map (env.map, env.scen), or of every map of env.suite (each with
    its X.map.scen), the selection applied to each map."""
    from pathbench.maps.movingai import load_map, load_scenarios
    from pathbench.maps.suite import suite_pairs

    if cfg.get("suite") is not None:
        pairs = suite_pairs(cfg["suite"])
    else:
        pairs = [(_existing(cfg, "map"), _existing(cfg, "scen"))]
    queries = []
    for map_path, scen_path in pairs:
        grid = load_map(map_path)
        scenarios = load_scenarios(scen_path, grid=grid)
        chosen = _select(cfg, [Query(s.index, grid, s.start, s.goal, s.bucket, s.optimal_length)
                               for s in scenarios])
        if not chosen:
            raise EnvConfigError(f"env {cfg['name']!r}: the scenario selection "
                                 f"{cfg.get('select')} is empty on map {grid.id!r}")
        queries += chosen
    return queries


def _generator(cfg: Mapping[str, Any]) -> list[Query]:
    from pathbench.maps.generators import generate_cached

    params = dict(cfg.get("params") or {})
    first = int(cfg.get("first_seed", 0))
    queries = []
    for seed in range(first, first + int(cfg.get("n_maps", 1))):
        m = generate_cached(str(cfg["generator"]), seed=seed, **params)
        queries.append(Query(seed, m.grid, np.asarray(m.start, float), np.asarray(m.goal, float)))
    return queries


def _family(cfg: Mapping[str, Any]) -> list[Query]:
    from pathbench.maps.family import paper_family

    keys = ("sizes", "n", "density", "seed", "corner", "max_side", "tolerance")
    unknown = sorted(set(cfg) - set(keys) - {"name", "kind", "source", "select", "dynamic"})
    if unknown:
        raise EnvConfigError(f"env {cfg['name']!r}: env.{unknown[0]} is not a family parameter; "
                             f"expected some of {', '.join(keys)}")
    maps = paper_family(**{k: cfg[k] for k in keys if k in cfg})
    return [Query(m.index, m.grid, np.asarray(m.start, float), np.asarray(m.goal, float),
                  optimal_length=m.optimum) for m in maps]


SOURCES: dict[str, Callable[[Mapping[str, Any]], list[Query]]] = {
    "paper": _paper,
    "movingai": _movingai,
    "generator": _generator,
    "family": _family,
}


@functools.lru_cache(maxsize=16)
def _build_cached(cfg_json: str) -> Environment:
    cfg = json.loads(cfg_json)
    source = cfg.get("source")
    if source not in SOURCES:
        raise EnvConfigError(f"env {cfg.get('name')!r}: env.source = {source!r} is not allowed; "
                             f"expected one of {', '.join(map(repr, SOURCES))}")
    queries = SOURCES[source](cfg)
    if source != "movingai":  # a MovingAI env selects per map
        queries = _select(cfg, queries)
    if not queries:
        raise EnvConfigError(f"env {cfg['name']!r}: the scenario selection "
                             f"{cfg.get('select')} is empty")
    kind = str(cfg.get("kind", "static"))
    queries = _attach_dynamic(cfg, kind, queries)
    return Environment(str(cfg["name"]), kind, tuple(queries))


def _attach_dynamic(cfg: Mapping[str, Any], kind: str, queries: list[Query]) -> list[Query]:
    """Give every query of a dynamic env its ``dynamic:`` block, checked by building one world."""
    import dataclasses

    block = cfg.get("dynamic")
    if kind not in ("static", "dynamic"):
        raise EnvConfigError(f"env {cfg['name']!r}: env.kind = {kind!r} is not allowed; "
                             f"expected 'static' or 'dynamic'")
    if (kind == "dynamic") != bool(block):
        raise EnvConfigError(f"env {cfg['name']!r}: env.kind = {kind!r} with "
                             f"{'a' if block else 'no'} env.dynamic block; a dynamic env needs one "
                             f"(moving obstacles, robot speed, sensor) and a static env has none")
    if kind == "static":
        return queries
    for q in queries:
        build_world(str(cfg["name"]), block, q.grid, q.start, q.goal, env_seed=0)
    return [dataclasses.replace(q, dynamic=block) for q in queries]


def canonical_json(cfg: Mapping[str, Any]) -> str:
    """Key order and spacing fixed, so equal configs give equal strings (and hashes)."""
    return json.dumps(cfg, sort_keys=True, separators=(",", ":"), default=str)


def build_environment(cfg: Mapping[str, Any]) -> Environment:
    """The environment an env config describes (cached per process: workers build it once)."""
    return _build_cached(canonical_json(cfg))
