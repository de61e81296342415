"""What a cheap trial costs, part by part (on demand, not part of the tests).

A planner that returns the straight segment on an empty 8 x 8 map, so every microsecond
is the runner's own:

1. record + metrics: ``base_record`` and ``_outcome`` (metrics, info JSON, path lists,
   started_at) for one finished plan, in this process (CPU time per trial);
   the whole ``run_trial`` in this process, and the planning call alone.
2. cheap trials on 1 and 2 supervised workers, in turn (order shuffled per repeat), with
   the runner's default memory limit (so the pool reads each busy worker's memory every
   50 ms): wall time per trial, the CPU per trial of the parent (its receive path) and of
   the workers (``/proc/PID/task/*/schedstat``, all threads; the parent's part in the
   cyclic garbage collector, ``gc.callbacks``, apart), the share of its wall time a
   worker spent blocked (neither running nor waiting for a CPU: waiting for the parent),
   the cores the whole job got (parent + workers CPU over wall time), and the ratio of wall
   times. ``--against REV`` runs the pool of git revision REV (its pathbench/pool.py, a
   module of its own that its workers boot) beside this tree's, in the same turns.
3. the same trials on a local dask cluster (2 worker processes, 1 thread each) against
   2 supervised workers: wall time per trial of each, and their ratio.

Every number is the median of ``--repeats`` runs, measured alternately.

Under Linux's autogroup scheduling (``/proc/sys/kernel/sched_autogroup_enabled``) the
processes of one session share one session's part of a busy machine: then the job gets
about the same cores with 2 workers as with 1, and its wall time follows its CPU per
trial. ``--own-sessions`` (an experiment; the pool does not do this) starts each worker
in a session of its own, so each gets a share.

    python benchmarks/bench_lean.py [--repeats 5] [--trials 5000] [--no-dask]
                                    [--against REV] [--own-sessions]
"""

from __future__ import annotations

import argparse
import functools
import gc
import glob
import importlib
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
import types

import numpy as np
from bench_runner import OPEN_ENV  # benchmarks/ is on sys.path when run as a script

import pathbench as pb
from pathbench import pool
from pathbench.runner import WARMUP_TIMEOUT_S, expand_trials, run_trials
from pathbench.settings.runner import check_runner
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



def sched_s(pid: int) -> tuple[float, float]:
    """(seconds on a CPU, seconds runnable but waiting for one) of process ``pid``, summed
    over its threads."""
    run = wait = 0
    for path in glob.glob(f"/proc/{pid}/task/*/schedstat"):
        on_cpu, waiting, _ = open(path).read().split()
        run, wait = run + int(on_cpu), wait + int(waiting)
    return run / 1e9, wait / 1e9


def pool_at(rev: str) -> types.ModuleType:
    """pathbench/pool.py of git revision ``rev`` as a module of its own, whose workers boot
    it (not this tree's pool)."""
    source = subprocess.run(["git", "show", f"{rev}:pathbench/pool.py"], capture_output=True,
                            text=True, check=True, cwd=os.path.dirname(__file__)).stdout
    name = "pool_at_" + "".join(c if c.isalnum() else "_" for c in rev)
    boot = "import pathbench.pool as p;"
    if boot not in source:
        raise SystemExit(f"{rev}: its pool does not boot workers with {boot!r}")
    folder = tempfile.mkdtemp(prefix="bench_lean_")
    with open(os.path.join(folder, f"{name}.py"), "w") as f:
        f.write(source.replace(boot, f"import {name} as p;"))
    sys.path.insert(0, folder)  # workers get the parent's sys.path
    return importlib.import_module(name)


def own_sessions(module: types.ModuleType) -> None:
    """Have ``module``'s pool start each worker in a session of its own."""
    module.subprocess = types.SimpleNamespace(
        Popen=functools.partial(subprocess.Popen, start_new_session=True),
        TimeoutExpired=subprocess.TimeoutExpired)


class GCTime:
    """CPU seconds this thread spends in the cyclic garbage collector (``gc.callbacks``)."""

    def __init__(self) -> None:
        self.total, self._start = 0.0, 0.0
        gc.callbacks.append(self._note)

    def _note(self, phase: str, info: dict) -> None:
        if phase == "start":
            self._start = time.thread_time()
        else:
            self.total += time.thread_time() - self._start


def supervised(specs, repeats: int, pools: dict[str, types.ModuleType]
               ) -> dict[tuple[str, int], dict[str, float]]:
    """Per (pool, workers): medians of wall, parent CPU (and its part in the garbage
    collector), worker CPU (us per trial), a worker's blocked share and the job's cores."""
    collector = GCTime()
    memory_limit = check_runner({"trials": 1}).memory_limit_mb  # the runner's default
    for module in pools.values():  # start and warm both workers of each pool
        module.run_supervised(specs[:200], 2, lambda records: None, WARMUP_TIMEOUT_S,
                              memory_limit)
    runs = [(name, n) for name in pools for n in (1, 2)]
    out: dict[tuple[str, int], dict[str, list[float]]] = {run: {} for run in runs}
    me = os.getpid()
    for _ in range(repeats):
        random.shuffle(runs)
        for name, n_jobs in runs:
            module, records = pools[name], []
            pids = [w.proc.pid for w in module._idle]
            before = {pid: sched_s(pid) for pid in [me, *pids]}
            gc0, t0 = collector.total, time.perf_counter()
            module.run_supervised(specs, n_jobs, records.extend, WARMUP_TIMEOUT_S, memory_limit)
            wall, in_gc = time.perf_counter() - t0, collector.total - gc0
            after = {pid: sched_s(pid) for pid in [me, *pids]}
            assert len(records) == len(specs) and {r["status"] for r in records} == {"ok"}
            used = [pid for pid in pids if after[pid][0] > before[pid][0]]
            cpu = {pid: after[pid][0] - before[pid][0] for pid in [me, *used]}
            waiting = sum(after[pid][1] - before[pid][1] for pid in used)
            worker = sum(cpu[pid] for pid in used)
            row = out[(name, n_jobs)]
            for key, value in (("wall", 1e6 * wall / len(specs)),
                               ("parent", 1e6 * cpu[me] / len(specs)),
                               ("gc", 1e6 * in_gc / len(specs)),
                               ("worker", 1e6 * worker / len(specs)),
                               ("blocked", 1 - (worker + waiting) / (len(used) * wall)),
                               ("cores", (cpu[me] + worker) / wall)):
                row.setdefault(key, []).append(value)
    return {run: {k: statistics.median(v) for k, v in row.items()} for run, row in out.items()}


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
    ap.add_argument("--against", metavar="REV", help="also run the pool of git revision REV")
    ap.add_argument("--own-sessions", action="store_true",
                    help="start each worker in a session of its own (an experiment)")
    args = ap.parse_args()
    pb.register("bench_straight")(Straight)
    specs = expand_trials(Straight, {}, OPEN_ENV, trials=args.trials, compute_anyangle=False)
    for name, us in in_process(specs, args.repeats).items():
        print(f"in process  {name:>17}: {us:6.1f} us/trial (CPU)")
    pools = {"this tree": pool}
    if args.against:
        pools[args.against] = pool_at(args.against)
    if args.own_sessions:
        for module in pools.values():
            own_sessions(module)
    sup = supervised(specs, args.repeats, pools)
    for name in pools:
        for n_jobs in (1, 2):
            m = sup[(name, n_jobs)]
            print(f"supervised  {name:>9}, {n_jobs} worker(s): wall {m['wall']:6.1f} us/trial, "
                  f"CPU parent {m['parent']:5.1f} us/trial (GC {m['gc']:4.1f}), workers "
                  f"{m['worker']:6.1f} us/trial; "
                  f"a worker blocked {100 * m['blocked']:4.1f} % of the time; "
                  f"{m['cores']:.2f} cores")
        print(f"supervised  {name:>9}: 2 workers over 1, wall: "
              f"{sup[(name, 1)]['wall'] / sup[(name, 2)]['wall']:.2f}x")
    if not args.no_dask:
        d = dask_against_local(specs, args.repeats)
        print(f"dask        {d['dask']:6.1f} us/trial against local {d['local']:6.1f} us/trial "
              f"(2 workers each): {d['dask'] / d['local']:.2f}x")
    print(f"load average {os.getloadavg()[0]:.1f}, cores {os.cpu_count()}, "
          f"{len(specs)} trials per run")


if __name__ == "__main__":
    main()
