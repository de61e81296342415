"""What a cheap trial costs, part by part (on demand, not part of the tests).

A planner that returns the straight segment on an empty 8 x 8 map, so every microsecond
is the runner's own:

1. record + metrics: ``base_record`` and ``_outcome`` (metrics, info JSON, path lists,
   started_at) for one finished plan, in this process (CPU time per trial);
   the whole ``run_trial`` in this process, and the planning call alone.
2. worker CPU per trial on the supervised pool (1 worker; its /proc/PID/stat CPU time
   over the run) and the parent's CPU per trial (its receive path).
3. cheap trials on 1 and 2 supervised workers: the ratio of wall times.
4. the same trials on a local dask cluster (2 worker processes, 1 thread each) against
   2 supervised workers: wall time per trial of each, and their ratio.

Every number is the median of ``--repeats`` runs, measured alternately.

    python benchmarks/bench_lean.py [--repeats 5] [--trials 5000] [--no-dask]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np
from bench_runner import OPEN_ENV  # benchmarks/ is on sys.path when run as a script

import pathbench as pb
from pathbench import pool
from pathbench.runner import expand_trials, run_trials
from pathbench.trial import _outcome, base_record, run_trial


class Straight(pb.Planner):
    """Returns the segment start-goal (valid on the open map used here)."""

    movement = "any_angle"

    def _plan(self, grid, start, goal, rng):
        return pb.PlanResult(True, np.vstack([start, goal]))


def per_trial_us(fn, items) -> float:
    """CPU microseconds per item of ``fn`` over ``items`` (this thread)."""
    c0 = time.thread_time()
    for item in items:
        fn(item)
    return 1e6 * (time.thread_time() - c0) / len(items)


def proc_cpu_s(pid: int) -> float:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def in_process(specs, repeats: int) -> dict[str, float]:
    env = pb.envs.build_environment(OPEN_ENV)
    query = env.queries[0]
    planner = Straight()
    res = planner.plan(query.grid, query.start, query.goal)

    def record(spec):
        _outcome(base_record(spec, "error"), spec, query.grid, res)

    def plan(spec):
        planner.plan(query.grid, query.start, query.goal, rng=np.random.default_rng(spec.seed))

    for spec in specs[:100]:
        run_trial(spec)
    out: dict[str, list[float]] = {"record + metrics": [], "run_trial": [], "plan call": []}
    for _ in range(repeats):
        out["record + metrics"].append(per_trial_us(record, specs))
        out["run_trial"].append(per_trial_us(run_trial, specs))
        out["plan call"].append(per_trial_us(plan, specs))
    return {k: statistics.median(v) for k, v in out.items()}


def supervised(specs, repeats: int) -> dict[str, float]:
    run_trials(specs[:200], n_jobs=2)  # start and warm both workers
    out: dict[str, list[float]] = {"worker": [], "parent": [], "wall 1": [], "wall 2": []}
    for _ in range(repeats):
        for n_jobs in (1, 2):
            cpu0 = {w.proc.pid: proc_cpu_s(w.proc.pid) for w in pool._idle}
            p0, t0 = time.process_time(), time.perf_counter()
            records = run_trials(specs, n_jobs=n_jobs)
            wall, parent = time.perf_counter() - t0, time.process_time() - p0
            assert len(records) == len(specs) and {r["status"] for r in records} == {"ok"}
            out[f"wall {n_jobs}"].append(1e6 * wall / len(specs))
            if n_jobs == 1:
                worker = sum(proc_cpu_s(pid) - c for pid, c in cpu0.items())
                out["worker"].append(1e6 * worker / len(specs))
                out["parent"].append(1e6 * parent / len(specs))
    return {k: statistics.median(v) for k, v in out.items()}


def dask_against_local(specs, repeats: int) -> dict[str, float]:
    import sys

    import cloudpickle
    from dask.distributed import LocalCluster

    from pathbench.runner import _close_clients

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    out: dict[str, list[float]] = {"dask": [], "local": []}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        run_trials(specs[:200], backend="dask", scheduler=address, n_jobs=2)  # warm
        run_trials(specs[:200], n_jobs=2)
        for _ in range(repeats):
            for name, kwargs in (("dask", {"backend": "dask", "scheduler": address}),
                                 ("local", {"backend": "local"})):
                t0 = time.perf_counter()
                records = run_trials(specs, n_jobs=2, **kwargs)
                out[name].append(1e6 * (time.perf_counter() - t0) / len(specs))
                assert len(records) == len(specs)
        _close_clients()  # before the cluster goes
    return {k: statistics.median(v) for k, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--trials", type=int, default=5000)
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    pb.register("bench_straight")(Straight)
    specs = expand_trials(Straight, {}, OPEN_ENV, trials=args.trials, compute_anyangle=False)
    for name, us in in_process(specs, args.repeats).items():
        print(f"in process  {name:>17}: {us:6.1f} us/trial (CPU)")
    sup = supervised(specs, args.repeats)
    print(f"supervised  worker CPU: {sup['worker']:6.1f} us/trial, parent CPU: "
          f"{sup['parent']:6.1f} us/trial")
    print(f"supervised  wall 1 worker {sup['wall 1']:6.1f} us/trial, 2 workers "
          f"{sup['wall 2']:6.1f} us/trial: {sup['wall 1'] / sup['wall 2']:.2f}x")
    if not args.no_dask:
        d = dask_against_local(specs, args.repeats)
        print(f"dask        {d['dask']:6.1f} us/trial against local {d['local']:6.1f} us/trial "
              f"(2 workers each): {d['dask'] / d['local']:.2f}x")
    print(f"load average {os.getloadavg()[0]:.1f}, cores {os.cpu_count()}")


if __name__ == "__main__":
    main()
