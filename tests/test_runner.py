"""The trial runner: seeds, records, parallel equals sequential, and faults that lose nothing."""

from __future__ import annotations

import os
import signal
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

import pathbench as pb
from pathbench.results import SCHEMA, records_to_frame
from pathbench.runner import expand_trials, run_trials
from pathbench.seeding import env_seed, trial_seed

TINY_ENV = {"name": "tiny", "kind": "static", "source": "generator", "generator": "uniform_random",
            "params": {"width": 12, "height": 10, "density": 0.2}, "n_maps": 2, "first_seed": 0}


class RandomDetour(pb.Planner):
    """Test planner: an A* path with a random number of dummy iterations (uses rng)."""

    stochastic = True

    def _plan(self, grid, start, goal, rng):
        res = pb.make("astar").plan(grid, start, goal)
        res.iterations = int(rng.integers(0, 1_000_000))
        return res


class Raises(pb.Planner):
    """Test planner that fails on trial seeds it dislikes."""

    def _plan(self, grid, start, goal, rng):
        raise RuntimeError("planner exploded")


class Hangs(pb.Planner):
    """Test planner stuck in Python code (the in-worker time limit stops it)."""

    def warmup(self):
        pass

    def _plan(self, grid, start, goal, rng):
        time.sleep(60)


class HangsDeaf(pb.Planner):
    """Test planner stuck where no signal reaches it (the supervisor must end its worker)."""

    def warmup(self):
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})

    def _plan(self, grid, start, goal, rng):
        time.sleep(60)


class CrashesOnce(pb.Planner):
    """Test planner whose worker process dies on scenario 1, trial 0."""

    def _plan(self, grid, start, goal, rng):
        if rng.random() < 2 and self.params == {} and _is_doomed(rng):
            os._exit(3)
        return pb.make("astar").plan(grid, start, goal)

    def warmup(self):
        pass


_DOOMED_SEED = trial_seed(0, "crashes_once", "tiny", 1, 0)


def _is_doomed(rng: np.random.Generator, seed: int = _DOOMED_SEED) -> bool:
    return rng.bit_generator.seed_seq.entropy == seed


# Far into a run of cheap trials, where every worker holds a chunk and its next one waits in
# its pipe: the one trial (scenario 1, trial 150 of 300) of each planner below that fails.
_MIDWAY = {name: trial_seed(0, name, "tiny", 1, 150)
           for name in ("crashes_midway", "hangs_deaf_midway")}


def _first_time_marker(parent: int) -> Path:
    """A file the workers of the test process ``parent`` share."""
    return Path(tempfile.gettempdir()) / f"pathbench-test-crashed-{parent}"


class CrashesMidway(pb.Planner):
    """Test planner whose worker dies on one trial in the middle of a long run, the first
    time any worker runs it (run again, it plans: only a death pinned to it the first time
    gives it a ``crashed`` row)."""

    def warmup(self):
        pb.make("astar").warmup()  # the JIT, outside the time limit

    def _plan(self, grid, start, goal, rng):
        marker = _first_time_marker(os.getppid())
        if _is_doomed(rng, _MIDWAY["crashes_midway"]) and not marker.exists():
            marker.touch()
            os._exit(3)
        return pb.make("astar").plan(grid, start, goal)


class HangsDeafMidway(CrashesMidway):
    """Test planner stuck, deaf to signals, on one trial in the middle of a long run."""

    def _plan(self, grid, start, goal, rng):
        if _is_doomed(rng, _MIDWAY["hangs_deaf_midway"]):
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
            time.sleep(60)
        return pb.make("astar").plan(grid, start, goal)


@pytest.fixture(autouse=True, scope="module")
def test_planners():
    names = {"random_detour": RandomDetour, "raises": Raises, "hangs": Hangs,
             "hangs_deaf": HangsDeaf, "crashes_once": CrashesOnce, "slow_warmup": SlowWarmup,
             "warmup_hangs": WarmupHangs, "crashes_midway": CrashesMidway,
             "hangs_deaf_midway": HangsDeafMidway}
    for name, cls in names.items():
        pb.register(name)(cls)
    yield
    for name in names:
        pb.planners.registry.unregister(name)


def _by_key(records):
    return {(r["scenario_id"], r["trial"]): r for r in records}


def test_seeds_depend_on_the_trial_identity_only():
    a = trial_seed(0, "aco", "env1", 0, 3)
    assert a == trial_seed(0, "aco", "env1", 0, 3)
    assert len({a, trial_seed(1, "aco", "env1", 0, 3), trial_seed(0, "pio", "env1", 0, 3),
                trial_seed(0, "aco", "env2", 0, 3), trial_seed(0, "aco", "env1", 1, 3),
                trial_seed(0, "aco", "env1", 0, 4)}) == 6
    assert env_seed(0, "env1", 0, 3) == env_seed(0, "env1", 0, 3) != env_seed(0, "env1", 0, 4)


def test_expand_gives_every_scenario_times_trials():
    specs = expand_trials(RandomDetour, {}, TINY_ENV, trials=3)
    assert [(s.scenario_id, s.trial) for s in specs] == [(m, t) for m in (0, 1) for t in range(3)]
    assert len({s.seed for s in specs}) == 6
    assert all(np.isfinite(s.optimal_length) and s.optimal_anyangle <= s.optimal_length + 1e-9
               for s in specs)


def test_records_follow_the_schema():
    records = run_trials(expand_trials(RandomDetour, {}, TINY_ENV, trials=2), backend="sequential")
    frame = records_to_frame(records)
    assert list(frame.columns[: len(SCHEMA)]) == list(SCHEMA)
    row = frame.iloc[0]
    assert row["status"] == "ok" and row["success"]
    assert row["length"] == pytest.approx(row["optimal_length"])
    assert row["suboptimality"] == pytest.approx(0.0, abs=1e-12)
    assert row["run"] == 0 and row["started_at"].endswith("+00:00")  # provenance: the manifest
    assert row["time_s"] > 0 and row["cpu_time_s"] >= 0
    assert len(row["path_x"]) == len(row["path_y"]) >= 2


def test_parallel_run_equals_sequential_run():
    specs = expand_trials(RandomDetour, {}, TINY_ENV, trials=3)
    seq = _by_key(run_trials(specs, backend="sequential"))
    par = _by_key(run_trials(specs, n_jobs=2, backend="local"))
    assert seq.keys() == par.keys()
    for key in seq:
        assert seq[key]["iterations"] == par[key]["iterations"]
        assert seq[key]["length"] == par[key]["length"]


def test_an_exception_becomes_an_error_record():
    records = run_trials(expand_trials(Raises, {}, TINY_ENV, trials=2), n_jobs=2)
    assert len(records) == 4
    assert {r["status"] for r in records} == {"error"}
    assert all(r["error"] == "RuntimeError: planner exploded" for r in records)


def test_a_hanging_trial_becomes_a_timeout_record():
    specs = expand_trials(Hangs, {}, TINY_ENV, trials=1, timeout_s=0.5)
    t0 = time.monotonic()
    records = run_trials(specs, n_jobs=2)
    assert time.monotonic() - t0 < 20
    assert [r["status"] for r in records] == ["timeout", "timeout"]
    assert "runner.timeout_s = 0.5" in records[0]["error"]


def test_a_trial_deaf_to_signals_is_ended_with_its_worker():
    specs = expand_trials(HangsDeaf, {}, TINY_ENV, trials=1, timeout_s=1.0)
    t0 = time.monotonic()
    records = run_trials(specs, n_jobs=2)
    assert time.monotonic() - t0 < 30
    assert sorted(r["status"] for r in records) == ["timeout", "timeout"]
    assert all("its worker was ended" in r["error"] for r in records)


def test_a_crashed_worker_is_recorded_and_the_rest_goes_on():
    specs = expand_trials(CrashesOnce, {}, TINY_ENV, trials=3)
    assert sum(s.seed == _DOOMED_SEED for s in specs) == 1
    records = _by_key(run_trials(specs, n_jobs=2))
    assert len(records) == 6
    assert records[(1, 0)]["status"] == "crashed"
    assert "worker process exited with code 3 during" in records[(1, 0)]["error"]
    assert all(r["status"] == "ok" for k, r in records.items() if k != (1, 0))


@pytest.mark.parametrize("cls, status, error", [
    (CrashesMidway, "crashed", "worker process exited with code 3 during"),
    (HangsDeafMidway, "timeout", "exceeded runner.timeout_s = 1 s; its worker was ended")])
def test_a_fault_deep_in_a_run_of_cheap_trials_is_its_own_row(cls, status, error, monkeypatch):
    """Chunks of 8: each worker holds two at once, the next one in its pipe. The fault is
    pinned to its trial, the rest of both chunks runs again elsewhere, nothing is lost or
    run twice."""
    from pathbench import pool

    monkeypatch.setattr(pool, "_chunk_size", lambda queued, n_workers, trial_s: 8)
    marker = _first_time_marker(os.getpid())
    marker.unlink(missing_ok=True)
    specs = expand_trials(cls, {}, TINY_ENV, trials=300, timeout_s=1.0)
    t0 = time.monotonic()
    try:
        records = run_trials(specs, n_jobs=2)
    finally:
        marker.unlink(missing_ok=True)
    assert time.monotonic() - t0 < 50
    by_key = _by_key(records)
    assert len(records) == len(by_key) == 600
    assert by_key[(1, 150)]["status"] == status and error in by_key[(1, 150)]["error"]
    assert all(r["status"] == "ok" for k, r in by_key.items() if k != (1, 150))


def test_the_pool_freezes_the_parents_objects_while_it_runs_and_thaws_only_those():
    import gc

    specs = expand_trials(RandomDetour, {}, TINY_ENV, trials=2)
    assert gc.get_freeze_count() == 0
    during = []
    run_trials(specs, n_jobs=1, on_records=lambda records: during.append(gc.get_freeze_count()))
    assert during and min(during) > 0 and gc.get_freeze_count() == 0
    gc.freeze()  # someone else's frozen objects: left frozen (as many as are still alive)
    try:
        run_trials(specs, n_jobs=1)
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()


def test_records_stream_out_as_trials_finish():
    batches = []
    run_trials(expand_trials(RandomDetour, {}, TINY_ENV, trials=2), backend="sequential",
               on_records=batches.append)
    assert sum(len(b) for b in batches) == 4 and len(batches) == 4


def test_one_worker_is_supervised_too():
    specs = expand_trials(CrashesOnce, {}, TINY_ENV, trials=3)
    records = _by_key(run_trials(specs, n_jobs=1))
    assert records[(1, 0)]["status"] == "crashed"
    assert "exited with code 3" in records[(1, 0)]["error"]
    assert sum(r["status"] == "ok" for r in records.values()) == 5


class SlowWarmup(pb.Planner):
    """Test planner whose warm-up (standing in for a long JIT compile) outlasts the time limit."""

    def warmup(self):
        time.sleep(1.5)

    def _plan(self, grid, start, goal, rng):
        return pb.make("astar").plan(grid, start, goal)


class WarmupHangs(pb.Planner):
    """Test planner whose warm-up never ends."""

    def warmup(self):
        time.sleep(600)

    def _plan(self, grid, start, goal, rng):
        return pb.make("astar").plan(grid, start, goal)


def test_warm_up_is_outside_the_time_limit():
    records = run_trials(expand_trials(SlowWarmup, {}, TINY_ENV, trials=2, timeout_s=1.0))
    assert [r["status"] for r in records] == ["ok"] * 4
    assert max(r["compile_s"] for r in records) >= 1.5


def test_a_hung_warm_up_is_recorded_and_poisons_nothing():
    specs = expand_trials(WarmupHangs, {}, TINY_ENV, trials=1, timeout_s=1.0)
    specs += expand_trials(RandomDetour, {}, TINY_ENV, trials=1, timeout_s=1.0)
    t0 = time.monotonic()
    # 5 s: the other planner's warm-up in the fresh worker loads A*'s kernels, which took
    # over 1 s at load 8
    records = run_trials(specs, n_jobs=1, warmup_timeout_s=5.0)
    assert time.monotonic() - t0 < 40
    by_planner = {}
    for r in records:
        by_planner.setdefault(r["planner"], []).append(r)
    assert [r["status"] for r in by_planner["warmup_hangs"]] == ["timeout", "timeout"]
    assert all("warm-up (env, planner, JIT) exceeded runner.warmup_timeout_s = 5 s" in r["error"]
               for r in by_planner["warmup_hangs"])
    assert [r["status"] for r in by_planner["random_detour"]] == ["ok", "ok"]


def test_an_unknown_backend_is_refused_by_name():
    with pytest.raises(ValueError, match="runner.backend = 'loky' is not allowed"):
        run_trials([], backend="loky")


def test_a_planner_class_travels_to_a_worker_once_and_warms_once():
    """A class pickled by value (as for a plugin module a worker cannot import) reaches the
    worker through its class table: every chunk finds the same class, its warm planner and
    warm maps."""
    import sys

    import cloudpickle

    class Fresh(RandomDetour):  # a class no worker kept from an earlier test has met
        pass

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        specs = expand_trials(Fresh, {}, TINY_ENV, trials=150)
        records = run_trials(specs, n_jobs=1)
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert len(records) == 300 and {r["status"] for r in records} == {"ok"}
    warmed = [r for r in records if r["compile_s"] > 0]
    assert len(warmed) == 2  # the planner once, then each of the two maps' first plan


def test_the_started_at_text_is_datetimes_isoformat(monkeypatch):
    from datetime import datetime, timedelta, timezone

    from pathbench import trial

    epoch = datetime(1970, 1, 1, tzinfo=timezone.utc)
    for ns in (0, 999_999, 1_000_000, 1_781_234_567_999_999_999, 1_781_234_568_000_000_000,
               1_781_234_568_123_456_789, 951_782_400_500_000_000):  # 2000-02-29
        monkeypatch.setattr(trial.time, "time_ns", lambda ns=ns: ns)
        expected = (epoch + timedelta(microseconds=ns // 1000)).isoformat(timespec="milliseconds")
        assert trial.utc_now_iso() == expected
    monkeypatch.undo()
    before = datetime.now(timezone.utc)
    now = datetime.fromisoformat(trial.utc_now_iso())
    assert before - timedelta(milliseconds=1) <= now <= datetime.now(timezone.utc)


class Allocates(pb.Planner):
    """Test planner: A*'s path after touching every page of ``MIB`` MiB (freed on return)."""

    MIB = 0

    def _plan(self, grid, start, goal, rng):
        block = np.empty(self.MIB * 2**20, dtype=np.uint8)
        block[::4096] = 1
        return pb.make("astar").plan(grid, start, goal)


class Allocates40(Allocates):
    MIB = 40


class Allocates400(Allocates):
    MIB = 400


@pytest.mark.parametrize("backend", ["local", "sequential"])
def test_peak_rss_is_positive_and_grows_with_what_the_planner_allocates(backend):
    import sys

    if not sys.platform.startswith("linux"):
        pytest.skip("the per-trial high-water mark needs Linux's /proc/self/clear_refs")
    peaks = {}
    for cls in (Allocates400, Allocates40):  # the same workers (or process), the big one first
        records = run_trials(expand_trials(cls, {}, TINY_ENV, trials=2), backend=backend)
        assert {r["status"] for r in records} == {"ok"}
        peaks[cls.MIB] = [r["peak_rss_mb"] for r in records]
    assert all(p > 40 for p in peaks[40])
    # 360 MiB more on every trial, and the mark is reset before each plan: no carry-over
    assert min(peaks[400]) - max(peaks[40]) > 300
