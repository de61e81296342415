"""How the trial store scales: N trials of one job, and the sweep-wide done-check of J jobs.

    PYTHONPATH=. python benchmarks/bench_scale.py [--n 1000 10000 100000] [--jobs 32]
        [--before /work/main/pathbench/results.py]
    PYTHONPATH=. python benchmarks/bench_scale.py --real 10000 100000 1000000
    PYTHONPATH=. python benchmarks/bench_scale.py --sweep 128 --sweep-trials 1000

``--real``: N trials of ``astar`` on the paper's env1 (one 32 x 32 query, N seeded trials)
through the real command (``pathbench planner=astar env=env1 runner.trials=N``, its
supervised workers, the store, the summary), each N in a fresh process and folder, then the
same command again (a resume of the complete job). Reported: run_job's time per trial, the
share of it in the store's flushes and compaction, the parent's peak RSS when run_job ends
and when the process ends (after the single-run summary), the resume's run_job time and the
files it changed. ``--sweep J``: a fresh multirun of J jobs (``env=random env.n_maps=1
env.first_seed=0..J-1``, one query each, ``--sweep-trials`` trials), every job's done-check
timed afterwards against the complete sweep (an upper bound on what each job paid during
the run), then the same multirun again (a no-op resume), each as a share of the fresh run.

Each N runs in a fresh subprocess (so its peak RSS is its own): records of a trivial planner
arrive in batches of 100 (as run_trials' on_records delivers them) and the store flushes every
``--flush-rows`` records (the 5 s flush of a real run at ~200 trials/s). Reported: time per
trial, the share of it spent flushing and compacting, the parent's peak RSS, and the time a
resume of the complete job takes to find that nothing is left. ``--before`` runs the same with
another results.py (main's TrialStore) for a side-by-side. The done-check builds J job folders
of 1,000 rows and times what app.py reads to skip trials recorded elsewhere in the sweep.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_START = time.perf_counter()  # the child's imports are timed from here


def _results(path: str | None):
    if path is None:
        from pathbench import results
        return results
    spec = importlib.util.spec_from_file_location("results_before", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _record(i: int) -> dict:
    return {"planner": "trivial", "algorithm": "astar", "config_id": "c0", "env": "bench",
            "env_kind": "static", "map_id": "m", "scenario_id": i % 16, "trial": i // 16,
            "seed": i, "env_seed": 0, "status": "ok", "success": True, "length": 1.0 + i,
            "optimal_length": 1.0 + i, "suboptimality": 0.0, "time_s": 1e-4, "expansions": 10,
            "movement": "octile", "info": "{}", "path_x": [0.0, 1.0], "path_y": [0.0, 1.0],
            "run": 0, "started_at": "2026-01-01T00:00:00+00:00"}


def one_job(n: int, flush_rows: int, before: str | None) -> dict:
    """Run in the child: N trials into one job's store, then a resume of the complete job."""
    results = _results(before)
    with tempfile.TemporaryDirectory() as tmp:
        job = Path(tmp) / "job"
        flush_s = 0.0
        start = time.perf_counter()
        with results.TrialStore(job, flush_every_s=float("inf")) as store:
            for first in range(0, n, 100):
                store.add([_record(i) for i in range(first, min(n, first + 100))])
                if (first + 100) % flush_rows == 0:
                    t = time.perf_counter()
                    store.flush()
                    flush_s += time.perf_counter() - t
            t = time.perf_counter()
        flush_s += time.perf_counter() - t  # the final flush (and compaction) on leaving
        total = time.perf_counter() - start
        t = time.perf_counter()
        with results.TrialStore(job) as store:
            keys = store.keys()
        resume = time.perf_counter() - t
        assert len(keys) == n, (len(keys), n)
    return {"per_trial_us": 1e6 * total / n, "flush_share": flush_s / total,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "resume_s": resume}


def done_check(jobs: int, rows: int, before: str | None) -> float:
    """Seconds one job of a J-job sweep spends on the keys other jobs recorded."""
    results = _results(None)
    with tempfile.TemporaryDirectory() as tmp:
        sweep = Path(tmp)
        for j in range(jobs):
            folder = sweep / str(j)
            recs = [{**_record(i), "config_id": f"c{j}"} for i in range(rows)]
            results.write_trials(results.records_to_frame(recs), folder)
            job = {"config_id": f"c{j}", "schema_version": results.SCHEMA_VERSION}
            (folder / results.MANIFEST_FILE).write_text(json.dumps({"job": job, **job}))
        from pathbench.app import _recorded_elsewhere  # imported before the clock starts

        start = time.perf_counter()
        if before is None:
            _recorded_elsewhere(sweep, sweep / "0", "c0", "")  # (no env digests written)
        else:
            old = _results(before)
            old.done_keys(old.load_sweep(sweep, exclude=sweep / "0"))
        return time.perf_counter() - start


def _child_real(argv: list[str], report: str, summary: bool) -> None:
    """In the child: run the pathbench command ``argv``, timing run_job and the store, and
    the pre-pass of a complete multirun (pathbench/complete_sweep.py): its job configs, the
    jobs' settings checks, their done-checks, the end of the multirun."""
    import atexit

    from pathbench import app, cli, complete_sweep, results
    from pathbench.settings import compose

    out: dict = {"flush_s": 0.0, "imports_s": time.perf_counter() - _START}

    def timed(name: str, fn):
        def wrapper(*args, **kwargs):
            t, cpu = time.perf_counter(), _cpu_s()
            try:
                return fn(*args, **kwargs)
            finally:
                out[name] = out.get(name, 0.0) + time.perf_counter() - t
                if name == "run_job_s":
                    out["rss_after_job_mb"] = _peak_rss_mb()
                    out["run_job_cpu_s"] = _cpu_s() - cpu
        return wrapper

    if not summary:  # the single-run summary loads the whole job (pathbench.analysis)
        from pathbench.analysis import end_of_run

        end_of_run.print_summary = lambda *a, **k: None
    app.run_job = timed("run_job_s", app.run_job)
    app.nothing_left = timed("done_checks_s", app.nothing_left)
    compose.check_config = timed("settings_checks_s", compose.check_config)
    compose.SweepConfigs.compose = timed("job_configs_s", compose.SweepConfigs.compose)
    complete_sweep.complete_sweep = timed("pre_pass_s", complete_sweep.complete_sweep)
    complete_sweep.CompleteSweep.finish = timed("end_s", complete_sweep.CompleteSweep.finish)
    results.TrialStore.flush = timed("flush_s", results.TrialStore.flush)
    results.TrialStore.compact = timed("flush_s", results.TrialStore.compact)

    def dump() -> None:
        out["rss_at_exit_mb"] = _peak_rss_mb()
        Path(report).write_text(json.dumps(out))

    atexit.register(dump)
    sys.argv = ["pathbench", *argv]
    cli.main()


def _cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _snapshot(folder: Path, hydra: bool = False) -> dict[str, int]:
    """mtimes of the folder's files: pathbench's, or (``hydra``) Hydra's .hydra/ and logs."""
    return {str(f.relative_to(folder)): f.stat().st_mtime_ns for f in folder.rglob("*")
            if f.is_file() and hydra == (".hydra" in f.parts or f.suffix == ".log")}


def _run_child(argv: list[str], summary: bool = True) -> tuple[dict, float]:
    with tempfile.NamedTemporaryFile(suffix=".json") as report:
        start = time.perf_counter()
        flags = [] if summary else ["--no-summary"]
        res = subprocess.run([sys.executable, __file__, "--child-real", report.name, *flags,
                              "--", *argv], check=True, capture_output=True, text=True)
        wall = time.perf_counter() - start
        out = json.loads(Path(report.name).read_text())
        out["launched"] = "nothing was launched" not in res.stdout
        return out, wall


def real(n: int, keep: Path | None, summary: bool) -> None:
    """N astar trials through the real command, then a resume of the complete job."""
    with tempfile.TemporaryDirectory(dir=keep) as tmp:
        folder = Path(tmp) / "run"
        argv = ["planner=astar", "env=env1", f"runner.trials={n}", "runner.progress=false",
                f"hydra.run.dir={folder}"]
        fresh, _ = _run_child(argv, summary)
        before = _snapshot(folder)
        again, again_wall = _run_child(argv, summary)
        changed = sorted(k for k, v in _snapshot(folder).items() if before.get(k) != v)
        print(f"real N={n:>9,d}: {1e6 * fresh['run_job_s'] / n:8.1f} us/trial "
              f"({1e6 * fresh['run_job_cpu_s'] / n:6.1f} us parent CPU), flush share "
              f"{100 * fresh['flush_s'] / fresh['run_job_s']:5.1f} %, peak RSS "
              f"{fresh['rss_after_job_mb']:6.0f} MB (job) {fresh['rss_at_exit_mb']:6.0f} MB "
              f"(at exit{'' if summary else ', no summary'}); resume: run_job "
              f"{again['run_job_s']:6.2f} s (whole process {again_wall:5.1f} s), peak RSS "
              f"{again['rss_at_exit_mb']:5.0f} MB, changed: {', '.join(changed) or 'nothing'}",
              flush=True)


def _done_check_before(root: Path, folder: Path) -> None:
    """The done-check of the parent commit (c9ed1c3): its own keys and every other job's
    whole manifest parsed, as Python sets of tuples."""
    from pathbench.results import KEY, read_trials

    def keys(job: Path) -> set:
        return set(read_trials(job, columns=KEY).itertuples(index=False, name=None))

    mine = json.loads((folder / "manifest.json").read_text())["job"]["config_id"]
    done = keys(folder)
    for manifest in root.rglob("manifest.json"):
        if manifest.parent != folder and json.loads(manifest.read_text())["job"]["config_id"] \
                == mine:
            done |= keys(manifest.parent)


def sweep(jobs: int, trials: int, keep: Path | None) -> None:
    """A fresh J-job multirun, its done-checks, and a no-op resume of it."""
    from pathbench.app import _recorded_elsewhere
    from pathbench.manifest import read_identity
    from pathbench.results import TrialStore

    with tempfile.TemporaryDirectory(dir=keep) as tmp:
        root = Path(tmp) / "sweep"
        argv = ["-m", "planner=astar", "env=random", "env.n_maps=1",
                f"env.first_seed=range(0,{jobs})", f"runner.trials={trials}",
                "runner.progress=false", f"hydra.sweep.dir={root}"]
        fresh, fresh_wall = _run_child(argv)
        folders = sorted(m.parent for m in root.glob("*/manifest.json"))
        assert len(folders) == jobs, (len(folders), jobs)
        checks, before_checks = [], []
        for folder in folders:
            t = time.perf_counter()
            with TrialStore(folder) as store:
                store.keys()
                identity = read_identity(folder)
                _recorded_elsewhere(root, folder, identity["config_id"], identity["env_digest"])
            checks.append(time.perf_counter() - t)
            t = time.perf_counter()
            _done_check_before(root, folder)
            before_checks.append(time.perf_counter() - t)
        before = _snapshot(root)
        hydra_before = _snapshot(root, hydra=True)
        again, again_wall = _run_child(argv)
        changed = sorted(k for k, v in _snapshot(root).items() if before.get(k) != v)
        locks = [k for k in changed if k.endswith("/.trials.lock")]  # the holder's pid
        changed = [f"{len(locks)} jobs' .trials.lock"] * bool(locks) + [
            k for k in changed if k not in locks]
        hydra_changed = sum(hydra_before.get(k) != v
                            for k, v in _snapshot(root, hydra=True).items())
        parts = ", ".join(f"{name} {again.get(key, 0.0):.2f} s" for name, key in (
            ("imports", "imports_s"), ("pre-pass", "pre_pass_s"),
            ("job configs", "job_configs_s"), ("settings checks", "settings_checks_s"),
            ("done-checks", "done_checks_s"), ("end", "end_s")))
        print(f"sweep {jobs} jobs x {trials} trials: fresh {fresh_wall:7.1f} s; done-checks "
              f"{sum(checks):6.2f} s in all ({100 * sum(checks) / fresh_wall:4.1f} %, median "
              f"{1e3 * statistics.median(checks):5.1f} ms per job; before: "
              f"{sum(before_checks):6.2f} s); no-op resume "
              f"{again_wall:6.1f} s ({100 * again_wall / fresh_wall:4.1f} %; "
              f"{'launched' if again['launched'] else 'nothing launched'}; {parts}), changed: "
              f"{', '.join(changed) or 'nothing'}; Hydra's files changed: {hydra_changed}",
              flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[1000, 10_000, 100_000])
    parser.add_argument("--flush-rows", type=int, default=1000)
    parser.add_argument("--jobs", type=int, default=32)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--before", help="another results.py to compare (main's TrialStore)")
    parser.add_argument("--real", type=int, nargs="+", help="N: trials through the real command")
    parser.add_argument("--sweep", type=int, help="J: a multirun of J jobs, and its resume")
    parser.add_argument("--sweep-trials", type=int, default=1000)
    parser.add_argument("--keep", type=Path, help="folder for the runs' temp folders")
    parser.add_argument("--no-summary", action="store_true",
                        help="--real: skip the single-run summary (it loads the whole job)")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--child-real", help=argparse.SUPPRESS)
    parser.add_argument("argv", nargs="*", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child_real is not None:
        _child_real(args.argv, args.child_real, not args.no_summary)
        return
    if args.real or args.sweep:
        for n in args.real or []:
            real(n, args.keep, not args.no_summary)
        if args.sweep:
            sweep(args.sweep, args.sweep_trials, args.keep)
        return
    if args.child is not None:
        print(json.dumps(one_job(args.child, args.flush_rows, args.before)))
        return
    for label, before in [("after", None)] + ([("before", args.before)] if args.before else []):
        for n in args.n:
            cmd = [sys.executable, __file__, "--child", str(n)]
            cmd += ["--flush-rows", str(args.flush_rows)] + (["--before", before] if before else [])
            runs = [json.loads(subprocess.run(cmd, check=True, capture_output=True,
                                              text=True).stdout) for _ in range(args.repeats)]
            med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
            print(f"{label:6s} N={n:>7,d}: {med['per_trial_us']:8.1f} us/trial, flush share "
                  f"{100 * med['flush_share']:5.1f} %, peak RSS {med['peak_rss_mb']:6.0f} MB, "
                  f"resume {med['resume_s']:6.3f} s", flush=True)
        checks = [done_check(args.jobs, 1000, before) for _ in range(args.repeats)]
        print(f"{label:6s} done-check, {args.jobs} jobs x 1,000 rows: "
              f"{statistics.median(checks):.3f} s", flush=True)


if __name__ == "__main__":
    main()
