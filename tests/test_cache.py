"""The on-disk cache (pathbench/cache.py) of generated maps and reference optima: keys follow
the content, writers never corrupt an entry, and a sweep's second job and a resume read the
optima instead of computing them."""

from __future__ import annotations

import json
import math
import multiprocessing
from pathlib import Path

import numpy as np
import pytest
from test_cli import pathbench_cli

import pathbench as pb
from pathbench import cache
from pathbench.envs import Query
from pathbench.maps.generators import generate, generate_cached
from pathbench.optima import query_optima, reference_key
from pathbench.reference import anyangle_optimum, octile_optimum
from pathbench.results import load_sweep

MAP = {"width": 20, "height": 16, "density": 0.2}


@pytest.fixture()
def cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENV_VAR, str(folder))
    cache.STATS.clear()
    return folder


def _query(seed: int) -> Query:
    m = generate("uniform_random", seed=seed, **MAP)
    return Query(seed, m.grid, np.asarray(m.start, float), np.asarray(m.goal, float))


def test_the_same_content_gives_the_same_key_and_any_change_another() -> None:
    q = _query(1)
    key = reference_key("anyangle", q.grid, q.start, q.goal)
    assert reference_key("anyangle", pb.Grid(q.grid.occupancy.copy(), id="renamed"),
                         list(q.start), tuple(q.goal)) == key  # content, not names or types
    flipped = np.array(q.grid.occupancy)
    flipped[7, 9] = not flipped[7, 9]
    assert reference_key("anyangle", pb.Grid(flipped), q.start, q.goal) != key  # one cell
    assert reference_key("anyangle", pb.Grid(q.grid.occupancy.T.copy()), q.start, q.goal) != key
    assert reference_key("anyangle", q.grid, q.start + [1e-9, 0], q.goal) != key  # the query
    assert reference_key("anyangle", q.grid, q.goal, q.start) != key
    assert reference_key("octile", q.grid, q.start, q.goal) != key  # the kind
    assert cache.content_key("map", "v1", seed=1) != cache.content_key("map", "v2", seed=1)
    assert cache.content_key("map", "v1", seed=1) != cache.content_key("map", "v1", seed=2)
    same_bytes = np.zeros(4, np.uint8)
    assert cache.content_key("k", "v", a=same_bytes) != cache.content_key(
        "k", "v", a=same_bytes.view(np.int32))  # dtype and shape are part of an array's key


def test_a_changed_map_never_meets_the_old_optimum(cache_dir: Path, capsys) -> None:
    q = _query(2)
    first = query_optima([q])
    assert "2 computed, 0 read" in capsys.readouterr().out  # octile and any-angle
    assert query_optima([q]) == first
    assert "0 computed, 2 read" in capsys.readouterr().out
    _, path = anyangle_optimum(q.grid, q.start, q.goal, return_path=True)
    a, b = next((a, b) for a, b in zip(path[:-1], path[1:], strict=True)
                if np.hypot(*(b - a)) > 3)
    x, y = np.floor(a + 0.5 * (b - a)).astype(int)  # a cell the shortest path crosses
    occ = np.array(q.grid.occupancy)
    occ[y, x] = True
    changed = Query(0, pb.Grid(occ, id=q.grid.id), q.start, q.goal)
    octile, anyangle = query_optima([changed])[0]
    assert "2 computed, 0 read" in capsys.readouterr().out
    assert octile == octile_optimum(changed.grid, q.start, q.goal)
    assert anyangle == anyangle_optimum(changed.grid, q.start, q.goal) > first[0][1]


def test_a_job_arriving_while_another_computes_reads_what_it_stored(
        cache_dir: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Job A computes four queries' optima; job B asks for the same queries once A has
    stored the first: B waits for A and computes none (each optimum is computed once)."""
    import threading

    from pathbench import optima

    queries = [_query(seed) for seed in range(10, 14)]
    first_stored, b_started = threading.Event(), threading.Event()
    calls: list[int] = []
    compute = optima._compute

    def observed(grid, start, goal, anyangle):
        calls.append(1)
        if len(calls) == 2:  # A's second query: let B in once the first is stored
            first_stored.set()
            b_started.wait(10)
        return compute(grid, start, goal, anyangle)

    monkeypatch.setattr(optima, "_compute", observed)
    results = {}
    a = threading.Thread(target=lambda: results.setdefault("a", query_optima(queries)))
    a.start()
    assert first_stored.wait(30)

    def job_b() -> None:
        b_started.set()
        results["b"] = query_optima(queries)

    b = threading.Thread(target=job_b)
    b.start()
    a.join(60)
    b.join(60)
    assert len(calls) == len(queries)  # B computed nothing
    assert results["a"] == results["b"]


def test_generated_maps_are_drawn_once_and_keyed_by_arguments_and_code(
        cache_dir: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    drawn = generate_cached("uniform_random", seed=3, **MAP)
    again = generate_cached("uniform_random", seed=3, **MAP)
    assert cache.STATS["map", "miss"] == 1 and cache.STATS["map", "hit"] == 1
    fresh = generate("uniform_random", seed=3, **MAP)
    for m in (drawn, again):
        assert np.array_equal(m.grid.occupancy, fresh.grid.occupancy)
        assert (m.grid.id, m.start, m.goal) == (fresh.grid.id, fresh.start, fresh.goal)
    other_seed = generate_cached("uniform_random", seed=4, **MAP)
    denser = generate_cached("uniform_random", seed=3, **{**MAP, "density": 0.3})
    assert cache.STATS["map", "miss"] == 3
    assert not np.array_equal(other_seed.grid.occupancy, drawn.grid.occupancy)
    assert denser.grid.occupancy.sum() > drawn.grid.occupancy.sum()
    monkeypatch.setattr(cache, "code_version", lambda *modules: "edited generator code")
    generate_cached("uniform_random", seed=3, **MAP)
    assert cache.STATS["map", "miss"] == 4  # new code: drawn again, not read
    assert len(list((cache_dir / "map").rglob("*.npz"))) == 4


def test_an_unreadable_entry_is_computed_again(cache_dir: Path, capsys) -> None:
    q = _query(5)
    expected = query_optima([q])
    for entry in cache_dir.rglob("*.npz"):
        entry.write_bytes(entry.read_bytes()[:20])  # cut short, as by a full disk
    assert query_optima([q]) == expected
    assert "is unreadable" in capsys.readouterr().err
    assert query_optima([q]) == expected
    assert "0 computed, 2 read" in capsys.readouterr().out


def test_without_a_cache_folder_nothing_is_written(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(cache.ENV_VAR, cache.OFF)
    monkeypatch.chdir(tmp_path)
    q = _query(5)
    assert query_optima([q]) == query_optima([q])
    assert cache.directory() is None and not list(tmp_path.iterdir())


def _writer(folder: str, seed: int, rounds: int, out: multiprocessing.Queue) -> None:
    """Write and read one key over and over; report every torn or wrong value seen."""
    import os

    os.environ[cache.ENV_VAR] = folder
    value = np.arange(200_000, dtype=np.int64)  # 1.6 MB: a write takes a while
    bad = 0
    for i in range(rounds):
        cache.store("test", "k" * 64, {"value": value})
        got = cache.load("test", "k" * 64)
        bad += got is None or not np.array_equal(got["value"], value)
        if (i + seed) % 3 == 0:
            got = cache.load("test", "k" * 64)
            bad += got is None or not np.array_equal(got["value"], value)
    out.put(bad)


def test_concurrent_writers_of_one_key_never_leave_a_torn_entry(tmp_path: Path) -> None:
    ctx = multiprocessing.get_context("fork")
    out = ctx.Queue()
    procs = [ctx.Process(target=_writer, args=(str(tmp_path), s, 40, out)) for s in range(4)]
    for p in procs:
        p.start()
    bad = [out.get(timeout=300) for _ in procs]
    for p in procs:
        p.join(timeout=60)
    assert bad == [0, 0, 0, 0]
    assert [p.exitcode for p in procs] == [0, 0, 0, 0]
    files = sorted(f.name for f in (tmp_path / "test").rglob("*") if f.is_file())
    assert files == ["k" * 64 + ".npz"]  # no temporary file left behind


def test_the_cap_gives_a_not_computed_any_angle_optimum_with_its_reason(cache_dir) -> None:
    from pathbench.job_manifest import job_manifest
    from pathbench.planners.registry import planner_class
    from pathbench.runner import JobTrials, expand_trials

    env_cfg = {"name": "capped", "kind": "static", "source": "generator",
               "generator": "uniform_random", "params": MAP, "n_maps": 2}
    specs = expand_trials(planner_class("astar"), {}, env_cfg, trials=1,
                          anyangle_max_cells=20 * 16 - 1)
    assert all(math.isnan(s.optimal_anyangle) and math.isfinite(s.optimal_length)
               for s in specs)
    config = {"runner": {"anyangle_reference": True, "anyangle_max_cells": 319}}
    job = JobTrials(planner_class("astar"), {}, env_cfg, 1, anyangle_max_cells=319)
    queries = job_manifest(job, env_cfg, config)["queries"]
    assert {q["anyangle_status"] for q in queries} == {
        "not computed: the map has 320 cells, more than runner.anyangle_max_cells = 319"}
    specs = expand_trials(planner_class("astar"), {}, env_cfg, trials=1,
                          anyangle_max_cells=20 * 16)
    assert all(s.optimal_anyangle <= s.optimal_length + 1e-9 for s in specs)
    config["runner"]["anyangle_max_cells"] = 320
    job = JobTrials(planner_class("astar"), {}, env_cfg, 1, anyangle_max_cells=320)
    queries = job_manifest(job, env_cfg, config)["queries"]
    assert {q["anyangle_status"] for q in queries} == {"computed"}


def test_a_sweeps_second_job_reads_the_optima_and_a_resume_needs_none(tmp_path: Path,
                                                                     monkeypatch) -> None:
    """Two planners on one generated env: the optima are computed by one job and read by
    the other (they may run at once: the cache lock makes one wait); a resume computes
    none, and a third planner's job runs its trials without drawing a map again."""
    sweep = tmp_path / "sweep"
    args = ["planner=astar,theta_star", "env=random", "env.n_maps=3", "runner.trials=1",
            f"hydra.sweep.dir={sweep}", "runner.progress=false"]
    monkeypatch.delenv(cache.ENV_VAR, raising=False)  # the run picks SWEEP/.cache itself
    first = pathbench_cli(*args, cwd=tmp_path, env={})
    assert first.returncode == 0, first.stderr
    assert first.stdout.count("reference optima: 6 computed, 0 read") == 1
    assert first.stdout.count("reference optima: 0 computed, 6 read from the cache "
                              f"({sweep / '.cache'})") == 1
    entries = {f: f.stat().st_mtime_ns for f in (sweep / ".cache").rglob("*.npz")}
    kinds = sorted(f.parent.parent.name for f in entries)
    assert kinds == ["anyangle"] * 3 + ["map"] * 3 + ["octile"] * 3

    trials = load_sweep(sweep)
    for scenario, rows in trials.groupby("scenario_id"):
        m = generate("uniform_random", width=64, height=64, density=0.2, seed=int(scenario))
        assert (rows["optimal_anyangle"] == anyangle_optimum(m.grid, m.start, m.goal)).all()
        assert (rows["optimal_length"] == octile_optimum(m.grid, m.start, m.goal)).all()
    manifest = json.loads(next(sweep.glob("*/manifest.json")).read_text())
    assert {q["anyangle_status"] for q in manifest["queries"]} == {"computed"}

    in_process = "hydra/launcher=basic"  # one job at a time from here: nothing to race for
    again = pathbench_cli(*args, in_process, cwd=tmp_path, env={})
    assert again.returncode == 0, again.stderr
    assert "reference optima:" not in again.stdout  # nothing to run: no optimum is needed
    assert {f: f.stat().st_mtime_ns for f in (sweep / ".cache").rglob("*.npz")} == entries

    for entry in (sweep / ".cache" / "map").rglob("*.npz"):  # mark what the cache holds
        with np.load(entry) as stored:
            arrays = {name: stored[name] for name in stored.files}
        arrays["id"] = np.array(f"from-the-cache-{arrays['id']}")
        with open(entry, "wb") as out:
            np.savez(out, **arrays)
    entries = {f: f.stat().st_mtime_ns for f in (sweep / ".cache").rglob("*.npz")}
    third = pathbench_cli("-m", "planner=dijkstra", *args[1:], in_process, cwd=tmp_path, env={})
    assert third.returncode == 0, third.stderr
    assert "dijkstra@random: 3 trials run" in third.stdout
    dijkstra = load_sweep(sweep).query("planner == 'dijkstra'")
    assert len(dijkstra) == 3 and dijkstra["map_id"].str.startswith("from-the-cache-").all()
    # its workers read the maps (the records carry the marked ids), nothing was written again
    assert {f: f.stat().st_mtime_ns for f in (sweep / ".cache").rglob("*.npz")} == entries
