"""The trial store is an append-only dataset: flushes add part files, a run's end compacts
them once, and a kill at any point loses nothing and counts nothing twice."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from pathbench import resume_keys
from pathbench.planners.registry import planner_class
from pathbench.results import (
    KEY,
    LIST_COLUMNS,
    PARTS_DIR,
    TRIALS_FILE,
    TrialStore,
    load_sweep,
    read_trials,
)
from pathbench.resume_keys import ResumeKeys
from pathbench.runner import JobTrials
from pathbench.trial import base_record


def record(i: int) -> dict:
    return {"planner": "p", "algorithm": "astar", "config_id": "c", "env": "e",
            "env_kind": "static", "map_id": "m", "scenario_id": 0, "trial": i, "seed": i,
            "env_seed": 0, "status": "ok", "success": True, "length": float(i),
            "convergence": [1.0, 0.5] if i % 2 else None}


def run(directory, trials, flush_every_s=0.0) -> None:
    """Add ``trials`` one flush each, skipping those the store holds (a resume)."""
    with TrialStore(directory, flush_every_s=flush_every_s) as store:
        done = store.keys()
        for i in trials:
            if ("p", "c", "e", 0, i, i) not in done:
                store.add([record(i)])


def trials_of(directory) -> list[int]:
    return sorted(read_trials(directory)["trial"].tolist())


def test_a_flush_comes_every_flush_rows_records_however_fast_they_arrive(tmp_path):
    """Records arriving faster than the flush interval do not pile up in memory."""
    with TrialStore(tmp_path, flush_every_s=float("inf"), flush_rows=3) as store:
        for i in range(0, 8, 2):
            store.add([record(i), record(i + 1)])
        sizes = [len(read_trials(p)) for p in
                 sorted((tmp_path / PARTS_DIR).glob("part-*.parquet"))]
        assert sizes == [4, 4] and store._new == []  # a flush once 3 or more were waiting
    assert trials_of(tmp_path) == list(range(8))


def test_flushes_append_parts_and_the_end_compacts_them(tmp_path):
    with TrialStore(tmp_path, flush_every_s=0.0) as store:
        store.add([record(0)])
        store.add([record(1)])
        parts = sorted((tmp_path / PARTS_DIR).glob("part-*.parquet"))
        assert len(parts) == 2 and not (tmp_path / TRIALS_FILE).exists()
        first = parts[0].stat().st_mtime_ns
        store.add([record(2)])
        assert parts[0].stat().st_mtime_ns == first  # written parts are never rewritten
        assert store._new == []  # flushed records are not kept in memory
        assert len(store.frame()) == 3 and len(store.keys()) == 3
    assert not list((tmp_path / PARTS_DIR).glob("part-*"))
    assert trials_of(tmp_path) == [0, 1, 2]
    run(tmp_path, range(5))  # a resume adds only the missing rows, after the compacted ones
    assert trials_of(tmp_path) == [0, 1, 2, 3, 4]


def test_a_kill_between_parts_loses_nothing(tmp_path):
    store = TrialStore(tmp_path, flush_every_s=0.0).__enter__()
    store.add([record(0)])
    store.add([record(1)])
    store._unlock()  # killed: parts written, never compacted
    assert trials_of(tmp_path) == [0, 1]  # load_sweep and read_trials see leftover parts
    assert sorted(load_sweep(tmp_path)["trial"]) == [0, 1]
    run(tmp_path, range(3))
    assert trials_of(tmp_path) == [0, 1, 2]


@pytest.mark.parametrize("killed", ["before_rename", "before_deleting_parts"])
def test_a_kill_during_compaction_loses_and_duplicates_nothing(tmp_path, killed):
    run(tmp_path, range(2))  # compacted: trials 0, 1
    old = (tmp_path / TRIALS_FILE).read_bytes()
    store = TrialStore(tmp_path, flush_every_s=0.0).__enter__()
    store.add([record(2)])
    store.add([record(3)])
    parts = [(p, p.read_bytes()) for p in sorted((tmp_path / PARTS_DIR).glob("part-*.parquet"))]
    store.compact()
    store._unlock()
    for path, data in parts:  # killed before the parts were deleted ...
        path.write_bytes(data)
    if killed == "before_rename":  # ... or even before the compacted file replaced the old one
        (tmp_path / TRIALS_FILE).write_bytes(old)
        (tmp_path / f".{TRIALS_FILE}.4242.tmp").write_bytes(b"PAR1 half written")
    assert trials_of(tmp_path) == [0, 1, 2, 3]  # each row counted once
    assert sorted(load_sweep(tmp_path)["trial"]) == [0, 1, 2, 3]
    run(tmp_path, range(5))
    assert trials_of(tmp_path) == [0, 1, 2, 3, 4]
    assert not list((tmp_path / PARTS_DIR).glob("*"))
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_resume_with_nothing_to_do_writes_nothing(tmp_path):
    run(tmp_path, range(3))
    before = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.name != ".trials.lock"}
    run(tmp_path, range(3))
    after = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.name != ".trials.lock"}
    assert after == before


def test_a_corrupt_part_is_moved_aside_and_its_trials_run_again(tmp_path):
    store = TrialStore(tmp_path, flush_every_s=0.0).__enter__()
    store.add([record(0)])
    store.add([record(1)])
    store._unlock()
    bad = sorted((tmp_path / PARTS_DIR).glob("part-*.parquet"))[1]
    bad.write_bytes(b"not parquet")
    run(tmp_path, range(2))
    assert trials_of(tmp_path) == [0, 1]
    assert len(list((tmp_path / PARTS_DIR).glob("part-*.corrupt-*"))) == 1


def test_load_sweep_counts_each_row_of_every_job_once(tmp_path):
    run(tmp_path / "0", range(3))  # compacted
    shutil.copytree(tmp_path / "0", tmp_path / "1")
    store = TrialStore(tmp_path / "1", flush_every_s=0.0).__enter__()
    store.add([record(3)])  # job 1 killed with a part after its compacted file
    store._unlock()
    trials = load_sweep(tmp_path)
    assert trials.groupby("job").size().to_dict() == {"0": 3, "1": 4}
    assert trials.duplicated(["job", *KEY]).sum() == 0


def test_load_sweep_without_the_list_columns_reads_the_same_rows(tmp_path):
    run(tmp_path / "0", range(3))  # compacted
    store = TrialStore(tmp_path / "0", flush_every_s=0.0).__enter__()
    store.add([record(3)])  # and a part
    store._unlock()
    full, lean = load_sweep(tmp_path), load_sweep(tmp_path, without=LIST_COLUMNS)
    assert "convergence" in full and not set(LIST_COLUMNS) & set(lean)
    assert lean.equals(full.drop(columns=[c for c in LIST_COLUMNS if c in full]))


TINY = {"name": "tiny", "kind": "static", "source": "generator", "generator": "uniform_random",
        "params": {"width": 12, "height": 10, "density": 0.2}, "n_maps": 3, "first_seed": 0}


def test_a_job_killed_between_parts_resumes_exactly_its_missing_trials(tmp_path):
    job = JobTrials(planner_class("astar"), {}, TINY, trials=40, compute_anyangle=False)
    specs = list(job)
    store = TrialStore(tmp_path, flush_every_s=0.0).__enter__()
    for spec in specs[::3]:  # every third trial, one part each, then killed
        store.add([base_record(spec, "ok")])
    store._unlock()
    with TrialStore(tmp_path) as store:
        missing = job.missing(store.keys())
        assert sum(len(m) for m in missing) == len(specs) - len(specs[::3])
        rest = list(job.specs(missing))
        assert {s.key for s in rest} == {s.key for s in specs} - {s.key for s in specs[::3]}
        store.add([base_record(s, "ok") for s in rest])
    rows = read_trials(tmp_path, columns=KEY)
    assert len(rows) == len(specs) and not rows.duplicated().any()  # nothing lost or twice
    assert store.counts() == (len(specs), len(specs))

    before = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.name != ".trials.lock"}
    with TrialStore(tmp_path) as store:  # the complete job: nothing to run, nothing written
        assert all(len(m) == 0 for m in job.missing(store.keys()))
        assert store.counts() == (len(specs), len(specs))
    after = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.name != ".trials.lock"}
    assert after == before


def test_resume_keys_are_exact_even_when_hashes_collide(monkeypatch):
    rng = np.random.default_rng(0)
    held = {("p", "c", "e", int(s), int(t), int(z)) for s, t, z in rng.integers(0, 50, (300, 3))}
    asked = [("p", "c", "e", int(s), int(t), int(z)) for s, t, z in rng.integers(0, 50, (600, 3))]
    asked += [("q", "c", "e", 1, 2, 3), ("p", "d", "e", 1, 2, 3), ("p", "c", "f", 1, 2, 3),
              *list(held)[:5]]
    for weak in (False, True):
        if weak:  # every key in one of 3 buckets: the exact comparison decides
            monkeypatch.setattr(resume_keys, "_hash", lambda s, t, z: (s % 3).view(np.uint64))
        keys = ResumeKeys.from_keys(held)
        assert len(keys) == len(held)
        assert [k in keys for k in asked] == [k in held for k in asked]
        both = keys | ResumeKeys.from_keys([("q", "c", "e", 1, 2, 3), *list(held)[:10]])
        assert len(both) == len(held) + 1 and ("q", "c", "e", 1, 2, 3) in both
