"""Composing every job config of a J-job sweep: one shared composition per choice of config
groups (settings.compose.SweepConfigs) against Hydra's load_sweep_config for each job.

    PYTHONPATH=. python benchmarks/bench_compose.py [--jobs 128] [--rounds 3]

The sweep is bench_scale.py's (``planner=astar env=random env.n_maps=1
env.first_seed=range(0,J)``): jobs that differ in a value only. Both contenders run in this
process, interleaved, in a shuffled order each round, over the same base config; reported:
the median wall and thread CPU seconds of composing all J configs, and that both give the
same configs.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=128)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()

    from omegaconf import OmegaConf

    from pathbench.resources import config_dir, register_resolvers
    from pathbench.settings.compose import SweepConfigs, all_jobs

    register_resolvers()
    from hydra._internal.hydra import Hydra
    from hydra._internal.utils import create_config_search_path
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.types import RunMode

    argv = ["planner=astar", "env=random", "env.n_maps=1",
            f"env.first_seed=range(0,{args.jobs})", "runner.trials=1000",
            "runner.progress=false", "hydra.sweep.dir=/tmp/bench_compose"]
    GlobalHydra.instance().clear()
    hydra = Hydra.create_main_hydra2(task_name="pathbench",
                                     config_search_path=create_config_search_path(
                                         str(config_dir())))
    base = hydra.compose_config("config", argv, run_mode=RunMode.MULTIRUN)
    task = list(OmegaConf.to_container(base.hydra.overrides.task, resolve=False))
    jobs = [job for job, _ in all_jobs(OverridesParser.create().parse_overrides(task))]

    def shared() -> list[str]:
        configs = SweepConfigs(hydra.config_loader, base, jobs)
        return [OmegaConf.to_yaml(configs.compose(job)) for job in jobs]

    def each() -> list[str]:
        return [OmegaConf.to_yaml(hydra.config_loader.load_sweep_config(base, job))
                for job in jobs]

    times: dict[str, list[tuple[float, float]]] = {"shared": [], "each": []}
    results = {}
    for _ in range(args.rounds):
        for name in random.sample(sorted(times), 2):
            wall, cpu = time.perf_counter(), time.thread_time()
            results[name] = {"shared": shared, "each": each}[name]()
            times[name].append((time.perf_counter() - wall, time.thread_time() - cpu))
    assert results["shared"] == results["each"], "the configs differ"
    for name, label in (("each", "Hydra's load_sweep_config per job"),
                        ("shared", "SweepConfigs (shared compositions)")):
        wall = statistics.median(t[0] for t in times[name])
        cpu = statistics.median(t[1] for t in times[name])
        print(f"{args.jobs} job configs, {label}: {wall:6.2f} s wall, {cpu:6.2f} s CPU "
              f"({1e3 * wall / args.jobs:5.1f} ms a job)", flush=True)
    GlobalHydra.instance().clear()


if __name__ == "__main__":
    main()
