"""One identity and labelling for every reader: who ran (planner, label, config_id), where
(env, map), and which trials count.

When one planner label ran with several configurations (config_id), or one env name with
several env configs, each gets its own label, e.g. ``aco[beta=1.0]`` or
``tiny[params.width=16]``, so no two configurations are ever pooled; the raw names stay in
``planner_name`` and ``env_name``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from pathbench.analysis.metrics import measured

SORT_KEY = ["env", "planner", "scenario_id", "trial", "env_seed", "seed"]


def _flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = json.dumps(v, sort_keys=True) if isinstance(v, (list, tuple)) else v
    return out


def variant_labels(name: str, configs: list[Mapping[str, Any]]) -> list[str]:
    """``name`` for each config when all are equal, else ``name[k=v, ...]`` over differing keys."""
    flat = [_flatten(c) for c in configs]
    keys = sorted({k for f in flat for k in f})
    differing = [k for k in keys if len({repr(f.get(k)) for f in flat}) > 1]
    if not differing:
        return [name] * len(configs)
    return [f"{name}[{', '.join(f'{k}={f.get(k)}' for k in differing)}]" for f in flat]


def _label_column(trials: pd.DataFrame, name_col: str, config_col: str,
                  unknown: str | None = None) -> pd.Series:
    """Per row, the name, or the variant label when the name ran with several configs.

    Rows whose config is ``unknown`` keep the plain name.
    """
    labels = pd.Series(trials[name_col].astype(str).to_numpy(), index=trials.index, dtype=object)
    for name, g in trials.groupby(name_col, sort=True):
        g = g[g[config_col] != unknown]
        distinct = sorted(set(g[config_col]))
        if len(distinct) > 1:
            labels_of = variant_labels(str(name), [json.loads(c) for c in distinct])
            named = dict(zip(distinct, labels_of, strict=True))
            labels[g.index] = g[config_col].map(named)
    return labels


def prepare(trials: pd.DataFrame, env_configs: Mapping[str, str] | None = None,
            copy: bool = True) -> pd.DataFrame:
    """Labelled, sorted copy of a trials table.

    ``env`` and ``planner`` become labels (variants named), the raw names kept in
    ``env_name`` / ``planner_name``; ``env_config`` holds each job's env config (JSON), when
    known; ``measured`` marks the trials whose metrics count (successes, and on dynamic envs
    travels that reached the goal with collisions: the paper reports those too).
    ``copy`` False labels ``trials`` itself (a table read for this call: saves a copy).
    """
    t = trials.copy() if copy else trials
    t["env_name"] = t["env"].astype(str)
    t["planner_name"] = t["planner"].astype(str)
    jobs = t["job"].astype(str) if "job" in t else pd.Series("", index=t.index)
    known = dict(env_configs or {})
    codes, names = pd.factorize(jobs)  # few jobs, many rows
    t["env_config"] = np.array([known.get(j, "{}") for j in names], dtype=object)[codes]
    t["planner_params"] = t["planner_params"].fillna("{}").astype(str)
    t["env"] = _label_column(t, "env_name", "env_config", unknown="{}")
    t["planner"] = _label_column(t, "planner_name", "planner_params")
    t["env_kind"] = t["env_kind"].astype(object).where(t["env_kind"].notna(), None)
    kinds = t.groupby("env")["env_kind"].agg(lambda s: next((k for k in s if k), "static"))
    t["env_kind"] = t["env"].map(kinds)
    t["success"] = t["success"].fillna(False).astype(bool)
    t["measured"] = measured(t)
    return t.sort_values(SORT_KEY, kind="stable").reset_index(drop=True)


