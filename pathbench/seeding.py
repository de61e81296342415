"""Seeds for trials. Every random choice of a trial flows from its identity, not from the process.

The planner's stream depends on (base seed, planner, env, scenario, trial); the
environment's stream (e.g. where sudden obstacles appear) leaves the planner out, so every
planner meets the same world in trial t.
"""

from __future__ import annotations

import hashlib

import numpy as np


def _word(text: str) -> int:
    """A stable 32-bit number for a string (Python's hash() changes between processes)."""
    return int.from_bytes(hashlib.blake2b(text.encode(), digest_size=4).digest(), "little")


def trial_seed(base_seed: int, planner: str, env: str, scenario_id: int, trial: int) -> int:
    """Seed of the planner's random stream in one trial."""
    key = (_word(planner), _word(env), scenario_id, trial)
    seq = np.random.SeedSequence(base_seed, spawn_key=key)
    return int(seq.generate_state(1, np.uint32)[0])


def env_seed(base_seed: int, env: str, scenario_id: int, trial: int) -> int:
    """Seed of the environment's random stream in one trial (the same for every planner)."""
    key = (_word("env"), _word(env), scenario_id, trial)
    seq = np.random.SeedSequence(base_seed, spawn_key=key)
    return int(seq.generate_state(1, np.uint32)[0])
