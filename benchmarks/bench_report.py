"""How report time and file sizes grow with the number of trials.

Builds a synthetic prepared trials table of N rows (two planners on env1, two scenarios,
every trial with a path and a convergence curve), then times each figure function (build and
save: PNG, SVG, PDF), the tables, the whole write_report and the results browser
(write_html), and prints seconds (wall, and CPU where a shared machine makes wall noisy) and
bytes. The paths and curves come
from a pool of 1000 distinct ones shared between rows, so memory stays small at 1M rows; the
plotting cost per row is the same as with distinct ones.

    python benchmarks/bench_report.py --sizes 1000 10000 100000 1000000
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from pathbench.analysis.identity import prepare
from pathbench.analysis.sweep import MapView, Sweep
from pathbench.maps import paper
from pathbench.report import figures, html, render

POOL = 1000  # distinct paths and curves, shared between rows


def synthetic_sweep(n: int, seed: int = 0) -> Sweep:
    """N trials of astar and aco on env1 (scenarios 0 and 1), each with a path and a curve."""
    rng = np.random.default_rng(seed)
    env1 = paper.PAPER_ENVS["env1"]()
    start, goal = np.asarray(env1.start, float), np.asarray(env1.goal, float)
    t = np.linspace(0.0, 1.0, 12)
    bends = rng.uniform(-4.0, 4.0, POOL)
    pool_x = [start[0] + (goal[0] - start[0]) * t + b * np.sin(np.pi * t) for b in bends]
    pool_y = [start[1] + (goal[1] - start[1]) * t - b * np.sin(np.pi * t) for b in bends]
    pool_c = [50.0 + 30.0 * np.exp(-np.arange(30) / rng.uniform(2.0, 8.0)) for _ in range(POOL)]
    which = rng.integers(0, POOL, n)
    planner = np.where(np.arange(n) % 2 == 0, "astar", "aco")
    scenario = (np.arange(n) // 2) % 2
    optimal = np.where(scenario == 0, 49.92, 47.5)
    length = optimal * (1.0 + rng.gamma(2.0, 0.02, n))
    time_s = rng.lognormal(-4.0, 0.8, n)
    raw = pd.DataFrame({
        "env": "env1", "env_kind": "static", "planner": planner, "planner_params": "{}",
        "scenario_id": scenario, "trial": np.arange(n) // 4, "env_seed": 1000 + np.arange(n) // 4,
        "seed": np.arange(n), "run": 0, "status": "ok", "success": True, "error": "",
        "length": length, "optimal_length": optimal, "optimal_anyangle": optimal * 0.9,
        "suboptimality": length / optimal - 1.0, "time_s": time_s, "cpu_time_s": time_s,
        "compile_s": 0.0, "expansions": rng.integers(100, 10000, n), "iterations": 30,
        "movement": "octile", "map_id": "paper-env1", "bucket": None, "info": "{}",
        "config_id": "h", "started_at": "",
    })
    raw["suboptimality_anyangle"] = raw["length"] / raw["optimal_anyangle"] - 1.0
    raw["path_x"] = pd.Series([pool_x[i] for i in which], dtype=object)
    raw["path_y"] = pd.Series([pool_y[i] for i in which], dtype=object)
    raw["convergence"] = pd.Series([pool_c[i] for i in which], dtype=object)
    view = MapView(env1.grid.occupancy, start, goal)
    return Sweep(prepare(raw), maps={("env1", 0): view})


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def _timed_cpu(fn):
    """``fn()`` and its wall and CPU seconds as text (CPU: this process's, less swayed by the
    other loads of a shared machine)."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, f"{time.perf_counter() - w0:7.2f} s wall, {time.process_time() - c0:7.2f} s CPU"


def _sizes(directory: Path, stem: str) -> str:
    return " ".join(f"{ext} {(directory / f'{stem}.{ext}').stat().st_size / 1e6:.2f} MB"
                    for ext in ("png", "svg", "pdf"))


def bench(n: int, with_tables: bool) -> None:
    sweep, t_build = _timed(lambda: synthetic_sweep(n))
    t = sweep.trials
    colours = figures.palette(t["planner"])
    view = sweep.maps[("env1", 0)]
    print(f"\nN = {n} trials (table built in {t_build:.1f} s)")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        jobs = {
            "paths": lambda: figures.paths_figure(t[t["scenario_id"] == 0], view, colours, "p"),
            "convergence": lambda: figures.convergence_figure(t, colours, "c"),
            "box": lambda: figures.boxplot_figure(t, colours, "b"),
            "ecdf": lambda: figures.ecdf_figure(t, colours, "e"),
        }
        with figures.style():
            for name, make in jobs.items():
                fig, t_make = _timed(make)
                _, t_save = _timed(lambda fig=fig, name=name: figures.save(fig, out, name))
                print(f"  {name:12s} build {t_make:7.2f} s  save {t_save:7.2f} s  "
                      f"{_sizes(out, name)}")
        if not with_tables:
            return
        tabs, took = _timed_cpu(lambda: render.report_tables(t))
        print(f"  {'tables':12s} {took}")
        _, took = _timed_cpu(lambda: render.write_report(sweep, out / "r"))
        print(f"  {'write_report':12s} {took} (tables and every figure, written)")
        figs = [(p.stem, p.stem) for p in sorted((out / "r" / "figures").glob("*.png"))]
        index, took = _timed_cpu(lambda: html.write_html(sweep, out / "r", tabs, "", figs))
        print(f"  {'write_html':12s} {took}  index.html {index.stat().st_size / 1e6:.2f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    parser.add_argument("--figures-only", action="store_true",
                        help="skip the tables and write_report")
    args = parser.parse_args()
    for n in args.sizes:
        bench(n, not args.figures_only)


if __name__ == "__main__":
    main()
