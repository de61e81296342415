"""The results browser: one self-contained ``index.html`` (``pathbench-report SWEEP --html``).

No server and no network: the data (tables, a bounded sample of trials with their paths,
the maps they ran on, the figures as PNG data) and the page's script and style
(``assets/``) are inlined, and the page's Content-Security-Policy forbids loading anything
else. Tables sort by a click on a column and filter by env, planner, map and status; a
click on a trial draws its path on its map, in pathbench's frame (x right, y down, cell
(c, r) covering [c, c + 1] x [r, r + 1], as the report's figures draw it), and on a dynamic
env the moving obstacles' tracks over its travel (from the job's manifest).

The page stays bounded for big sweeps: every row of the summary, failures, pairwise and
paper tables, but at most TRIALS_SHOWN trials per (env, planner, status), a sample seeded
with figures.REPORT_SEED (the same trials every time), as the page itself says.
"""

from __future__ import annotations

import base64
import hashlib
import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pathbench.analysis.render import Table, cell_text
from pathbench.analysis.sweep import Sweep, obstacle_tracks
from pathbench.manifest import encode_map
from pathbench.report import figures

TRIALS_SHOWN = 100  # trials (with paths) on the page per env, planner and status
DECIMALS = 3        # path coordinates on the page
TRACK_POINTS = 60   # points of each moving obstacle's track drawn in a dynamic trial's view
ASSETS = Path(__file__).with_name("assets")
FILTERED = ("env", "planner", "map_id", "status")  # the columns a table filters on
TRIAL_COLUMNS = [("env", "env"), ("planner", "planner"), ("scenario_id", "scenario"),
                 ("map_id", "map_id"), ("trial", "trial"), ("seed", "seed"),
                 ("status", "status"), ("length", "length"), ("time_ms", "time_ms"),
                 ("expansions", "expansions")]
CSP = ("default-src 'none'; img-src data:; style-src 'unsafe-inline'; "
       "script-src 'unsafe-inline'")


def _header(column: object) -> str:
    if isinstance(column, tuple):
        return " ".join(str(c) for c in column if str(c))
    return str(column)


def _sort_key(value: object) -> float | None:
    """A cell's number for sorting (None: sort by its text)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        return None
    return float(value) if math.isfinite(float(value)) else None


def table_data(table: Table) -> dict[str, Any]:
    """A table as the page holds it: headers, cell texts, sort numbers, filter columns."""
    frame = table.frame
    columns = [_header(c) for c in frame.columns]
    formats = [table.format_of(c) for c in frame.columns]
    rows = [[cell_text(v, f) for v, f in zip(row, formats, strict=True)]
            for row in frame.itertuples(index=False)]
    keys = [[_sort_key(v) for v in row] for row in frame.itertuples(index=False)]
    return {"name": table.name, "title": table.title, "note": table.note, "columns": columns,
            "rows": rows, "keys": keys, "filters": [c for c in columns if c in FILTERED]}


def shown_trials(trials: pd.DataFrame) -> pd.DataFrame:
    """At most TRIALS_SHOWN trials per (env, planner, status), a seeded sample, in order."""
    picked = [g.iloc[figures.drawn_sample(len(g), TRIALS_SHOWN)]
              for _, g in trials.groupby(["env", "planner", "status"], sort=True, observed=True)]
    return pd.concat(picked) if picked else trials.iloc[:0]


def _path(row: pd.Series) -> list[list[float]] | None:
    x, y = row.get("path_x"), row.get("path_y")
    if x is None or y is None or isinstance(x, float) or len(x) == 0:
        return None
    xy = np.round(np.asarray([x, y], float), DECIMALS)
    return xy.tolist() if np.isfinite(xy).all() else None


def _obstacles(sweep: Sweep, row: pd.Series) -> list[dict[str, Any]] | None:
    """A dynamic trial's moving obstacles (``sweep.obstacle_tracks``): each track over the
    robot's travel at TRACK_POINTS points, its radius, and its centre and gap at the closest
    approach; None for a static trial or one without tracks."""
    if str(row["env_kind"]) != "dynamic":
        return None
    out = []
    for tr in obstacle_tracks(sweep, row):
        keep = np.linspace(0, len(tr["x"]) - 1, TRACK_POINTS).round().astype(int)
        xy = np.round(np.asarray([tr["x"], tr["y"]], float)[:, keep], DECIMALS)
        out.append({"track": [[v if np.isfinite(v) else None for v in axis] for axis in
                              xy.tolist()],
                    "radius": tr["radius"], "centre": tr["centre"], "gap": tr["clearance"],
                    "t": tr["t"]})
    return out or None


def trial_data(sweep: Sweep, shown: pd.DataFrame) -> dict[str, Any]:
    """The sampled trials as a table, each with its path (and on a dynamic env its moving
    obstacles), and the maps they ran on (each distinct grid once, as packed bits:
    ``manifest.encode_map``)."""
    t = shown.assign(time_ms=shown["time_s"] * 1000.0)
    columns = [(c, label) for c, label in TRIAL_COLUMNS if c in t]
    maps: dict[str, dict[str, Any]] = {}
    scenes: dict[str, dict[str, Any]] = {}
    paths, scene_of, obstacles = [], [], []
    for _, row in t.iterrows():
        key = f"{row['env']}\t{int(row['scenario_id'])}"
        view = sweep.maps.get((row["env"], int(row["scenario_id"])))
        if view is not None and key not in scenes:
            digest = hashlib.sha1(np.packbits(view.occupancy).tobytes()
                                  + str(view.occupancy.shape).encode()).hexdigest()[:12]
            maps.setdefault(digest, encode_map(view.occupancy))
            scenes[key] = {"map": digest, "start": view.start.tolist(),
                           "goal": view.goal.tolist()}
        scene_of.append(key if view is not None else None)
        paths.append(_path(row))
        obstacles.append(_obstacles(sweep, row))
    formats = {"length": ".3f", "time_ms": ".3f"}
    frame = t[[c for c, _ in columns]]
    rows = [[cell_text(v, formats.get(c, ".3f")) for v, (c, _) in zip(r, columns, strict=True)]
            for r in frame.itertuples(index=False)]
    keys = [[_sort_key(v) for v in r] for r in frame.itertuples(index=False)]
    labels = [label for _, label in columns]
    return {"table": {"name": "trials", "title": "Trials", "note": "", "columns": labels,
                      "rows": rows, "keys": keys,
                      "filters": [c for c in labels if c in FILTERED]},
            "paths": paths, "obstacles": obstacles, "scene": scene_of, "scenes": scenes,
            "maps": maps}


def _figures(directory: Path, figs: Iterable[tuple[str, str]]) -> list[dict[str, str]]:
    return [{"name": name, "caption": caption,
             "png": base64.b64encode((directory / f"{name}.png").read_bytes()).decode("ascii")}
            for name, caption in figs if (directory / f"{name}.png").is_file()]


def bound_text(n_shown: int, n_trials: int) -> str:
    return (f"This page holds every row of the summary and comparison tables, and {n_shown} "
            f"of the {n_trials} trials: at most {TRIALS_SHOWN} per env, planner and status, a "
            f"sample seeded with {figures.REPORT_SEED} (the same trials every time). Every "
            f"trial is in the jobs' trials.parquet.")


def page(data: dict[str, Any]) -> str:
    """The whole page: data as JSON in a script element, the assets inlined."""
    payload = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    payload = payload.replace("<", "\\u003c")  # no "</script>" inside the data
    style = (ASSETS / "report.css").read_text(encoding="utf-8")
    script = (ASSETS / "report.js").read_text(encoding="utf-8")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<title>pathbench report</title>\n"
            f"<style>\n{style}</style>\n</head>\n<body>\n"
            "<noscript>This report needs JavaScript; the same tables are in tables/.</noscript>\n"
            "<main id=\"app\"></main>\n"
            f"<script id=\"pathbench-data\" type=\"application/json\">{payload}</script>\n"
            f"<script>\n{script}</script>\n</body>\n</html>\n")


def write_html(sweep: Sweep, out: str | Path, tables: list[Table], provenance: str,
               figs: Iterable[tuple[str, str]] = ()) -> Path:
    """``out``/index.html from the report's ``tables`` (all but the per-trial layouts), the
    sampled trials and the figures already saved in ``out``/figures; returns its path."""
    out = Path(out)
    shown = shown_trials(sweep.trials)
    trials = trial_data(sweep, shown)
    data = {"provenance": provenance, "bound": bound_text(len(shown), len(sweep.trials)),
            "tables": [table_data(t) for t in tables if not t.name.startswith("trials_")],
            "trials": trials["table"], "paths": trials["paths"],
            "obstacles": trials["obstacles"], "scene": trials["scene"],
            "scenes": trials["scenes"], "maps": trials["maps"],
            "colours": figures.palette(sweep.trials["planner"]),
            "figures": _figures(out / "figures", figs)}
    out.mkdir(parents=True, exist_ok=True)
    index = out / "index.html"
    index.write_text(page(data), encoding="utf-8")
    return index
