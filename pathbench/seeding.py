"""Seeds for trials. Every random choice of a trial flows from its identity, not from the process.

The planner's stream depends on (base seed, planner, env, scenario, trial); the
environment's stream (e.g. where sudden obstacles appear) leaves the planner out, so every
planner meets the same world in trial t.

Derivation (stable across processes, machines and versions of numpy; pinned by a test):

    word = blake2b-64("planner\\0" + planner + "\\0" + env)   (env stream: "env\\0" + env)
    h    = mix64(word ^ mix64(base_seed))
    h    = mix64(h ^ scenario_id * GOLDEN)
    seed = mix64(h ^ trial * GOLDEN) >> 1   (63 bits: a non-negative int64)

``mix64`` is splitmix64's finaliser (a bijection on 64-bit words with full avalanche) and
GOLDEN = 0x9E3779B97F4A7C15 (odd), all arithmetic modulo 2**64. For one (planner, env, base seed,
scenario) the map from trial to ``h`` is a bijection, so two trials never share a stream
before the last shift (after it, any two seeds of the sweep coincide with probability
2**-63). The two domains ("planner", "env") never give the same word, so a planner's stream
is not its world's. A seed only ever seeds ``numpy.random.default_rng``, whose SeedSequence
hashes it again into the generator's state, so distinct seeds give independent streams in
the sense numpy documents. The word is hashed once per job and the rest is numpy on
arrays: a job's seeds cost microseconds, not a SeedSequence per trial.
"""

from __future__ import annotations

import hashlib

import numpy as np

GOLDEN = np.uint64(0x9E3779B97F4A7C15)  # 2**64 / golden ratio, odd
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_MASK = (1 << 64) - 1


def mix64(z: np.ndarray) -> np.ndarray:
    """splitmix64's finaliser on uint64 words (wraps modulo 2**64)."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def _word(domain: str, *names: str) -> np.uint64:
    """A stable 64-bit word for a domain and names (Python's hash() changes between processes)."""
    text = "\0".join((domain, *names)).encode()
    return np.uint64(int.from_bytes(hashlib.blake2b(text, digest_size=8).digest(), "little"))


def _u64(value: int | np.ndarray) -> np.ndarray:
    """Integers as uint64 words, negative ones modulo 2**64."""
    if isinstance(value, np.ndarray):
        return value.astype(np.int64, copy=False).view(np.uint64)
    return np.uint64(int(value) & _MASK)


def _seeds(word: np.uint64, base_seed: int, scenario_id: int,
           trials: np.ndarray | int) -> np.ndarray:
    with np.errstate(over="ignore"):
        h = mix64(np.asarray(word ^ mix64(_u64(base_seed)), dtype=np.uint64))
        h = mix64(h ^ (_u64(scenario_id) * GOLDEN))
        h = mix64(h ^ (_u64(np.asarray(trials, dtype=np.int64)) * GOLDEN))
    return (h >> np.uint64(1)).astype(np.int64)


def trial_seeds(base_seed: int, planner: str, env: str, scenario_id: int,
                trials: np.ndarray) -> np.ndarray:
    """Seeds of the planner's random stream in trials ``trials`` of one scenario (int64)."""
    return _seeds(_word("planner", planner, env), base_seed, scenario_id, trials)


def env_seeds(base_seed: int, env: str, scenario_id: int, trials: np.ndarray) -> np.ndarray:
    """Seeds of the environment's random stream in trials ``trials`` of one scenario (int64;
    the same for every planner)."""
    return _seeds(_word("env", env), base_seed, scenario_id, trials)


def trial_seed(base_seed: int, planner: str, env: str, scenario_id: int, trial: int) -> int:
    """Seed of the planner's random stream in one trial."""
    return int(trial_seeds(base_seed, planner, env, scenario_id, np.array([trial]))[0])


def env_seed(base_seed: int, env: str, scenario_id: int, trial: int) -> int:
    """Seed of the environment's random stream in one trial (the same for every planner)."""
    return int(env_seeds(base_seed, env, scenario_id, np.array([trial]))[0])
