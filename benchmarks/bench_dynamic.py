"""Dynamic-world benchmarks (on demand, not part of the tests).

1. One local solve of ``pio_improved`` with the paper's settings (N_pmax = 150,
   N_cmax1 = 150, N_cmax2 = 100): the P-M problem the pipeline meets on dyn_env1 (trial 0,
   global stage A*, so that the static path runs through P and M as in the paper); median
   over repeats after compilation. Target: <= 100 ms.
2. One whole ``hybrid`` run on dyn_env2 (global aco_improved, smoothing, every re-plan):
   the navigation of each of the 10 trials of the experiment, median and worst, after
   compilation. Target: <= 2 s.

    python benchmarks/bench_dynamic.py [--repeats 9]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
import yaml

import pathbench as pb
from pathbench.dynamic import build_world, navigate
from pathbench.dynamic.local import LocalProblem
from pathbench.dynamic.pipeline import resolve_local, run
from pathbench.envs import build_environment
from pathbench.seeding import env_seed, trial_seed

CONF = Path(__file__).resolve().parent.parent / "conf"


def query(env: str):
    cfg = yaml.safe_load((CONF / "env" / f"{env}.yaml").read_text())
    return build_environment(cfg).queries[0]


def world(env: str, trial: int):
    q = query(env)
    return build_world(env, q.dynamic, q.grid, q.start, q.goal, env_seed(0, env, 0, trial))


def first_local_problem(planner) -> LocalProblem:
    """The first LocalProblem the pipeline hands its local planner on dyn_env1, trial 0."""
    seen: list[LocalProblem] = []

    class Spy:
        def solve_local(self, problem, rng):
            seen.append(problem)
            return planner.solve_local(problem, rng)

    q, settings = query("dyn_env1"), planner.pipeline_settings()
    run(world("dyn_env1", 0), q.start, q.goal, np.random.default_rng(0), settings,
        resolve_local(Spy(), settings))
    return seen[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=9)
    args = ap.parse_args()

    local = pb.make("pio_improved", global_planner="astar")
    local.warmup()
    problem = first_local_problem(local)
    times, fs = [], []
    for seed in range(args.repeats):
        t0 = time.perf_counter()
        res = local.solve_local(problem, np.random.default_rng(seed))
        times.append(time.perf_counter() - t0)
        fs.append(res.f)
    chord = float(np.hypot(*(problem.goal - problem.start)))
    p, m = (tuple(round(float(v), 2) for v in x) for x in (problem.start, problem.goal))
    print(f"local pio_improved solve, P {p} -> M {m} (chord {chord:.2f}), "
          f"{res.evaluations} evaluations: "
          f"median {1e3 * statistics.median(times):.1f} ms (min {1e3 * min(times):.1f}, "
          f"max {1e3 * max(times):.1f}; {args.repeats} seeds); mean best f {np.mean(fs):.3f}")

    hybrid = pb.make("hybrid")
    hybrid.warmup()
    q = query("dyn_env2")
    walls, replans = [], []
    for trial in range(10):
        w = world("dyn_env2", trial)
        rng = np.random.default_rng(trial_seed(0, "hybrid", "dyn_env2", 0, trial))
        t0 = time.perf_counter()
        travel = navigate(hybrid, w, q.start, q.goal, rng)
        walls.append(time.perf_counter() - t0)
        replans.append(travel.replans)
    print(f"whole hybrid run on dyn_env2 (10 trials): median {statistics.median(walls):.3f} s, "
          f"worst {max(walls):.3f} s, mean re-plans {np.mean(replans):.1f}")


if __name__ == "__main__":
    main()
