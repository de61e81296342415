"""The resume keys of a job's recorded trials, held compactly: O(rows) numpy words, not Python
tuples, so a job of a million trials knows what it holds in tens of megabytes.

A key is (planner label, config_id, env, scenario_id, trial, seed) (``results.KEY``; env:
a MovingAI suite's map). A job's rows share one or a few (label, config_id, env) groups; per
group the keys are three int64 columns, sorted by a 64-bit hash of the three, so a
membership test is a binary search (``np.searchsorted``) followed by an exact comparison of
the columns (equal hashes of different keys are handled, so the answer is exact).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from pathbench.seeding import GOLDEN, mix64

Key = tuple[str, str, str, int, int, int]
Group = tuple[str, str, str]  # (label, config_id, env)


def _hash(scenario: np.ndarray, trial: np.ndarray, seed: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        h = mix64(scenario.view(np.uint64) * GOLDEN)
        h = mix64(h ^ (trial.view(np.uint64) * GOLDEN))
        return mix64(h ^ seed.view(np.uint64))


class _Group:
    """The keys of one (label, config_id, env): three int64 columns sorted by their hash, each
    key once."""

    def __init__(self, scenario: np.ndarray, trial: np.ndarray, seed: np.ndarray):
        cols = [np.ascontiguousarray(c, dtype=np.int64) for c in (scenario, trial, seed)]
        h = _hash(*cols)
        order = np.argsort(h)  # equal hashes are resolved below, whatever their order
        if np.any(h[order][1:] == h[order][:-1]):  # equal hashes: keys equal to each other
            order = np.lexsort((*cols[::-1], h))  # must be neighbours to be found once
        h, cols = h[order], [c[order] for c in cols]
        repeat = np.zeros(len(h), dtype=bool)  # a key equal to the one before it
        repeat[1:] = np.logical_and.reduce([h[1:] == h[:-1], *(c[1:] == c[:-1] for c in cols)])
        self.hash, self.cols = h[~repeat], [c[~repeat] for c in cols]

    def contains(self, scenario: np.ndarray, trial: np.ndarray, seed: np.ndarray) -> np.ndarray:
        query = [np.ascontiguousarray(c, dtype=np.int64) for c in (scenario, trial, seed)]
        h = _hash(*query)
        found = np.zeros(len(h), dtype=bool)
        size = len(self.hash)
        if not size:
            return found
        order = np.argsort(h)  # sorted needles: a cache-friendly binary search
        lo = np.empty(len(h), dtype=np.intp)
        lo[order] = np.searchsorted(self.hash, h[order])
        at = np.minimum(lo, size - 1)
        same = self.hash[at] == h
        found[same] = np.logical_and.reduce([c[at[same]] == q[same]
                                             for c, q in zip(self.cols, query, strict=True)])
        after = np.minimum(at + 1, size - 1)
        for i in np.flatnonzero(same & ~found & (self.hash[after] == h) & (after > at)):
            j = at[i] + 1  # equal hashes of different keys: compare each candidate
            while j < size and self.hash[j] == h[i] and not found[i]:
                found[i] = all(c[j] == q[i] for c, q in zip(self.cols, query, strict=True))
                j += 1
        return found


class ResumeKeys:
    """A set of resume keys: ``key in keys``, ``len(keys)``, ``keys | other``, and
    ``keys.contains(label, config_id, env, scenario, trial, seed)`` on arrays (vectorised)."""

    def __init__(self, columns: Mapping[Group, list[np.ndarray]] | None = None):
        self._groups = {pair: _Group(*cols) for pair, cols in (columns or {}).items()}

    @classmethod
    def from_table(cls, table: Any) -> ResumeKeys:
        """The keys of a pyarrow Table holding the key columns."""
        import pyarrow.compute as pc

        if table.num_rows == 0:
            return cls()
        ints = {c: table.column(c).to_numpy().astype(np.int64, copy=False)
                for c in ("scenario_id", "trial", "seed")}
        groups = table.select(["planner", "config_id", "env"])
        columns = {}
        for row in groups.group_by(["planner", "config_id", "env"]).aggregate([]).to_pylist():
            mask = pc.and_(pc.and_(pc.equal(groups.column("planner"), row["planner"]),
                                   pc.equal(groups.column("config_id"), row["config_id"])),
                           pc.equal(groups.column("env"), row["env"]))
            pick = np.asarray(mask.to_numpy(zero_copy_only=False), dtype=bool)
            columns[(str(row["planner"]), str(row["config_id"]), str(row["env"]))] = [
                v[pick] for v in ints.values()]
        return cls(columns)

    @classmethod
    def from_keys(cls, keys: Iterable[Key]) -> ResumeKeys:
        """The keys of (label, config_id, env, scenario_id, trial, seed) tuples."""
        by_pair: dict[Group, list[tuple[int, int, int]]] = {}
        for label, cid, env, scenario, trial, seed in keys:
            by_pair.setdefault((str(label), str(cid), str(env)), []).append((scenario, trial, seed))
        return cls({pair: list(np.array(rows, dtype=np.int64).T) for pair, rows in by_pair.items()})

    @classmethod
    def from_blocks(cls, blocks: Mapping[Group, list[np.ndarray]]) -> ResumeKeys:
        """The keys of (k, 3) int64 blocks of (scenario_id, trial, seed) per (label, config_id,
        env)."""
        return cls({pair: list(np.concatenate(arrays).T) for pair, arrays in blocks.items()})

    def contains(self, label: str, config_id: str, env: str, scenario: np.ndarray,
                 trial: np.ndarray, seed: np.ndarray) -> np.ndarray:
        """Which of the keys (label, config_id, env, scenario[i], trial[i], seed[i]) are held."""
        group = self._groups.get((label, config_id, env))
        if group is None:
            return np.zeros(len(np.atleast_1d(scenario)), dtype=bool)
        return group.contains(np.atleast_1d(scenario), np.atleast_1d(trial),
                              np.atleast_1d(seed))

    def __contains__(self, key: object) -> bool:
        label, cid, env, scenario, trial, seed = key  # type: ignore[misc]
        return bool(self.contains(str(label), str(cid), str(env), np.array([scenario]),
                                  np.array([trial]), np.array([seed]))[0])

    def __len__(self) -> int:
        return sum(len(g.hash) for g in self._groups.values())

    def __or__(self, other: ResumeKeys) -> ResumeKeys:
        pairs = set(self._groups) | set(other._groups)
        out = ResumeKeys()
        for pair in pairs:
            parts = [g._groups[pair] for g in (self, other) if pair in g._groups]
            out._groups[pair] = _Group(*(np.concatenate([p.cols[k] for p in parts])
                                         for k in range(3)))
        return out
