"""Trials on a real dask cluster (joblib's dask backend) give the same records as a local run."""

from __future__ import annotations

import json
import os
import sys

import pytest

import pathbench as pb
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
