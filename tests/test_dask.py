"""Trials on a real dask cluster (one client, batches of trials) equal a local run."""

from __future__ import annotations

import json
import os
import sys

import pytest

import pathbench as pb
from pathbench import runner
from pathbench.runner import _close_clients as close_clients
from pathbench.runner import expand_trials, run_trials

distributed = pytest.importorskip("distributed")
cloudpickle = pytest.importorskip("cloudpickle")

ENV = {"name": "tiny", "kind": "static", "source": "generator", "generator": "uniform_random",
       "params": {"width": 16, "height": 12, "density": 0.25}, "n_maps": 3}


class SeededJitter(pb.Planner):
    """Test planner whose result depends on its random stream."""

    stochastic = True

    def _plan(self, grid, start, goal, rng):
        res = pb.make("astar").plan(grid, start, goal)
        res.iterations = int(rng.integers(0, 2**31))
        res.info["pid"] = os.getpid()
        return res


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as c:
        yield c
        close_clients()  # before the scheduler goes


def test_dask_cluster_run_equals_local_run(cluster):
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    pb.register("seeded_jitter")(SeededJitter)
    try:
        specs = expand_trials(SeededJitter, {}, ENV, trials=2)
        local = run_trials(specs, backend="sequential")
        remote = run_trials(specs, backend="dask", scheduler=cluster.scheduler_address, n_jobs=2)
    finally:
        pb.planners.registry.unregister("seeded_jitter")
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])

    def key(r):
        return r["scenario_id"], r["trial"]

    assert len(remote) == len(local) == 6
    assert all(json.loads(r["info"])["pid"] != os.getpid() for r in remote)  # ran on the workers
    for a, b in zip(sorted(local, key=key), sorted(remote, key=key), strict=True):
        assert (a["status"], a["length"], a["iterations"], a["seed"]) == \
               (b["status"], b["length"], b["iterations"], b["seed"])


def test_jobs_share_one_client_and_send_trials_in_batches(cluster):
    specs = expand_trials(pb.planner_class("astar"), {}, ENV, trials=20, compute_anyangle=False)
    address = cluster.scheduler_address
    client = runner._dask_client(address)
    with distributed.get_task_stream(client=client) as stream:
        first = run_trials(specs, backend="dask", scheduler=address)
    second = run_trials(specs, backend="dask", scheduler=address)
    assert runner._dask_client(address) is client  # the same client for both jobs
    assert len(first) == len(second) == 60 and {r["status"] for r in first} == {"ok"}
    tasks = [t for t in stream.data if t["key"].startswith("run_batch")]
    threads = sum(client.nthreads().values())
    size = len(specs) // (runner.DASK_BATCHES_PER_THREAD * threads)  # 60 // 8 = 7 trials each
    assert len(tasks) == -(-len(specs) // size) == 9  # not one task per trial
