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
# the trial columns ``prepare`` reads (with ``job``, which load_sweep adds)
COLUMNS = (*SORT_KEY, "planner_params", "env_kind", "success", "status")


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

    Rows whose config is ``unknown`` keep the plain name. Labelled per distinct (name,
    config) pair, so a million rows hold references to a few label strings.
    """
    # factorized as they are (a missing value is one more value), the uniques made str:
    # ``astype(str)`` first would copy a million JSON strings
    name_codes, names = pd.factorize(trials[name_col], use_na_sentinel=False)
    config_codes, configs = pd.factorize(trials[config_col], use_na_sentinel=False)
    width = max(len(configs), 1)
    pairs, inverse = np.unique(name_codes.astype(np.int64) * width + config_codes,
                               return_inverse=True)
    owner = pairs // width  # each pair's name
    labels = np.empty(len(pairs), dtype=object)
    for n in np.unique(owner):
        own = {i: str(configs[pairs[i] % width]) for i in np.flatnonzero(owner == n)}
        distinct = sorted({c for c in own.values() if c != unknown})
        named = (dict(zip(distinct, variant_labels(str(names[n]),
                                                   [json.loads(c) for c in distinct]),
                          strict=True))
                 if len(distinct) > 1 else {})
        for i, config in own.items():
            labels[i] = named.get(config, str(names[n]))
    return pd.Series(labels[inverse.reshape(-1)], index=trials.index, dtype=object)


def _sorted_in_place(t: pd.DataFrame) -> pd.DataFrame:
    """``t`` in SORT_KEY order (stable, missing values last, as ``sort_values``), column by
    column, so sorting a million rows holds one extra column, not a copy of the table."""
    order = np.arange(len(t))
    for column in reversed(SORT_KEY):  # stable sorts, the least significant key first
        codes, uniques = pd.factorize(t[column].to_numpy()[order], sort=True)
        codes[codes < 0] = len(uniques)
        order = order[np.argsort(codes, kind="stable")]
    if not np.array_equal(order, np.arange(len(t))):
        for column in t.columns:
            t[column] = t[column].array.take(order)
    return t.reset_index(drop=True)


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
    values = [known.get(j, "{}") for j in names]
    configs = list(dict.fromkeys(values))
    # a categorical: pandas would store a string column as a copy of the string per row
    t["env_config"] = pd.Categorical.from_codes(
        np.array([configs.index(v) for v in values], dtype=np.int32)[codes], configs)
    t["planner_params"] = t["planner_params"].fillna("{}").astype(str)
    t["env"] = _label_column(t, "env_name", "env_config", unknown="{}")
    t["planner"] = _label_column(t, "planner_name", "planner_params")
    given = t.loc[t["env_kind"].notna() & (t["env_kind"] != ""), ["env", "env_kind"]]
    kinds = dict(given.drop_duplicates("env").itertuples(index=False))  # each env's first
    t["env_kind"] = np.array([kinds.get(e, "static") for e in pd.unique(t["env"])],
                             dtype=object)[pd.factorize(t["env"])[0]]
    t["success"] = t["success"].fillna(False).astype(bool)
    t["measured"] = measured(t)
    return _sorted_in_place(t)


