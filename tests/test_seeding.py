"""Trial seeds come from the trial's identity through a fixed, documented hash
(pathbench/seeding.py): the same everywhere, different for every trial and stream."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from pathbench.seeding import env_seed, env_seeds, trial_seed, trial_seeds

# Pinned: changing the derivation changes every stochastic result, so it must be deliberate.
PINNED = {"trial": (0, "aco", "env1", 0, 3, 5887971158737261551),
          "env": (0, "env1", 0, 3, 1145643506365323864)}


def test_a_known_identity_gives_the_pinned_seed_in_any_process():
    *ident, seed = PINNED["trial"]
    *env_ident, world = PINNED["env"]
    assert trial_seed(*ident) == seed and env_seed(*env_ident) == world
    code = ("from pathbench.seeding import trial_seed, env_seed; "
            f"print(trial_seed(*{ident!r}), env_seed(*{env_ident!r}))")
    for hash_seed in ("1", "2"):  # Python's own hash() differs between these processes
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, env={**os.environ, "PYTHONHASHSEED": hash_seed})
        assert out.stdout.split() == [str(seed), str(world)]


def test_every_part_of_the_identity_changes_the_seed():
    a = trial_seed(0, "aco", "env1", 0, 3)
    assert a == trial_seed(0, "aco", "env1", 0, 3)
    others = {trial_seed(1, "aco", "env1", 0, 3), trial_seed(0, "pio", "env1", 0, 3),
              trial_seed(0, "aco", "env2", 0, 3), trial_seed(0, "aco", "env1", 1, 3),
              trial_seed(0, "aco", "env1", 0, 4), env_seed(0, "env1", 0, 3)}
    assert a not in others and len(others) == 6
    assert trial_seed(-1, "aco", "env1", -2, 3) >= 0  # negative inputs wrap, seeds stay int64


def test_the_vectorised_seeds_are_the_scalar_ones_and_never_repeat():
    trials = np.arange(200_000)
    seeds = trial_seeds(7, "astar", "random", 3, trials)
    assert seeds.dtype == np.int64 and seeds.min() >= 0
    assert len(np.unique(seeds)) == len(trials)
    assert [trial_seed(7, "astar", "random", 3, t) for t in (0, 1, 199_999)] == \
        seeds[[0, 1, 199_999]].tolist()
    worlds = env_seeds(7, "random", 3, trials)
    assert env_seed(7, "random", 3, 5) == worlds[5]
    assert not np.isin(worlds, seeds).any()  # the world's stream is never the planner's


def test_neighbouring_seeds_give_uncorrelated_streams():
    seeds = trial_seeds(0, "aco", "env1", 0, np.arange(64))
    draws = np.array([np.random.default_rng(int(s)).random(2000) for s in seeds])
    corr = np.corrcoef(draws)
    assert np.abs(corr[np.triu_indices(64, 1)]).max() < 0.12  # 5.4 sigma at n = 2000
