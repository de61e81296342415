"""Exact grid planners reproduce MovingAI's published optimal lengths.

Outside truth: the optimal octile lengths printed in the shipped ``.scen`` files. Every
returned path is taken apart into unit moves (each must be a legal 8-connected move
without corner cutting), its length is recomputed from the move counts and compared with
the published number at the precision the file prints it. One test per (planner, file)
loops over the scenarios and lists every failing scenario index.

Files with more than ``SUBSET_ABOVE`` scenarios (maze512: 11960 queries, ~4.5 min for A*)
get a stratified subset in the default run; ``-m slow`` runs them completely (~4.5 min per
planner for maze512 on one core).
"""

from __future__ import annotations

import math
from collections import defaultdict
from functools import cache
from pathlib import Path, PurePosixPath

import numpy as np
import pytest

import pathbench as pb

DATA = Path(__file__).resolve().parent / "data" / "movingai"
SCEN_FILES = sorted(p.name for p in DATA.glob("*.scen"))
PLANNERS = ["astar", "dijkstra", "bidirectional_astar", "jps"]
MOVINGAI_SQRT2 = 1.414213562  # the value the fixed-decimal files were generated with
SUBSET_ABOVE = 2000  # scenarios per file checked completely in the default run
SUBSET_BUCKETS = 150  # buckets kept by the stratified subset


@cache
def scenarios_of(scen_name: str) -> list[pb.Scenario]:
    return pb.load_scenarios(DATA / scen_name)


@cache
def grid_for(map_name: str) -> pb.Grid:
    """The shipped map named by a scenario's map column (a bare name or a path)."""
    return pb.load_map(DATA / PurePosixPath(map_name).name)


LARGE_FILES = [f for f in SCEN_FILES if len(scenarios_of(f)) > SUBSET_ABOVE]


def printed_precision(texts: list[str]) -> tuple[str, int]:
    """How a file prints its lengths, read from the text itself.

    The same number of decimals on every line means ``("decimals", d)``; anything else
    (decimals that vary, or only integers) is a ``%g`` print: ``("significant", 6)``.
    """
    decimals = {len(t.partition(".")[2]) for t in texts}
    if len(decimals) == 1 and all("." in t for t in texts):
        return "decimals", decimals.pop()
    return "significant", 6


def as_printed(value: float, precision: tuple[str, int]) -> str:
    kind, digits = precision
    return f"{value:.{digits}f}" if kind == "decimals" else f"{value:.{digits}g}"


def units_off(value: float, text: str, precision: tuple[str, int]) -> float:
    """|value rounded as the file prints - the printed number|, in units of the last digit."""
    rounded, printed = float(as_printed(value, precision)), float(text)
    if rounded == printed:
        return 0.0
    kind, digits = precision
    if kind == "decimals":
        unit = 10.0 ** -digits
    else:
        unit = 10.0 ** (math.floor(math.log10(max(abs(rounded), abs(printed)))) - digits + 1)
    return abs(rounded - printed) / unit


class BadPath(Exception):
    """The path is not a sequence of legal octile moves between cell centres."""


def count_moves(grid: pb.Grid, path: np.ndarray) -> tuple[int, int]:
    """(straight, diagonal) unit moves of a path through cell centres.

    Raises BadPath when a point is not a cell centre, a segment is not along one of the 8
    directions, or a unit move enters a blocked or outside cell or cuts a corner (a
    diagonal move needs both orthogonal side cells free).
    """
    cells = np.asarray(path, dtype=float) - 0.5
    if not np.array_equal(cells, np.round(cells)):
        raise BadPath("a path point is not a cell centre")
    cells = cells.astype(np.int64)
    steps = np.diff(cells, axis=0)
    ax, ay = np.abs(steps).T
    octile = (ax == 0) | (ay == 0) | (ax == ay)
    if not octile.all():
        i = int(np.argmin(octile))
        raise BadPath(f"segment {i} {steps[i].tolist()} is not along one of the 8 directions")
    unit = np.repeat(np.sign(steps), np.maximum(ax, ay), axis=0)
    prev = cells[0] + np.vstack([np.zeros((1, 2), np.int64), np.cumsum(unit, axis=0)[:-1]])
    nxt = prev + unit
    pad = np.pad(grid.occupancy, 1, constant_values=True)  # outside counts as blocked

    def blocked(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return pad[np.clip(y, -1, grid.height) + 1, np.clip(x, -1, grid.width) + 1]

    diagonal = (unit[:, 0] != 0) & (unit[:, 1] != 0)
    bad = blocked(nxt[:, 0], nxt[:, 1]) | (diagonal & (blocked(nxt[:, 0], prev[:, 1])
                                                       | blocked(prev[:, 0], nxt[:, 1])))
    if bad.any():
        i = int(np.argmax(bad))
        raise BadPath(f"unit move {i} from cell {prev[i].tolist()} by {unit[i].tolist()} "
                      f"enters a blocked cell or cuts a corner")
    return int(np.count_nonzero(~diagonal)), int(np.count_nonzero(diagonal))


def check_scenario(planner: pb.Planner, grid: pb.Grid, sc: pb.Scenario,
                   precision: tuple[str, int]) -> str | None:
    """None when the planner solves ``sc`` optimally, else what went wrong."""
    res = planner.plan(grid, sc.start, sc.goal, rng=0)
    if not res.success:
        return f"no path (status {res.status!r}, info {res.info})"
    if not (np.array_equal(res.path[0], sc.start) and np.array_equal(res.path[-1], sc.goal)):
        return f"path runs {res.path[0]} -> {res.path[-1]}, expected {sc.start} -> {sc.goal}"
    try:
        straight, diagonal = count_moves(grid, res.path)
    except BadPath as err:
        return str(err)
    printed = as_printed(straight + diagonal * MOVINGAI_SQRT2, precision)
    off = units_off(straight + diagonal * MOVINGAI_SQRT2, sc.optimal_length_text, precision)
    if off > 1.0 + 1e-6:
        return (f"{straight} straight + {diagonal} diagonal moves = {printed}, published "
                f"{sc.optimal_length_text} ({off:.3g} units of the last digit off)")
    exact = straight + diagonal * math.sqrt(2.0)
    if abs(res.length - exact) > 1e-9:
        return f"res.length {res.length!r} != {exact!r} from the move counts"
    return None


def stratified_subset(scenarios: list[pb.Scenario], n_buckets: int) -> list[pb.Scenario]:
    """One scenario from every k-th bucket (about ``n_buckets`` of them, always the longest);
    the r-th chosen bucket contributes its scenario number r mod (its size)."""
    by_bucket: dict[int, list[pb.Scenario]] = defaultdict(list)
    for sc in scenarios:
        by_bucket[sc.bucket].append(sc)
    buckets = sorted(by_bucket)
    chosen = buckets[::max(1, math.ceil(len(buckets) / n_buckets))]
    if chosen[-1] != buckets[-1]:
        chosen.append(buckets[-1])
    return [by_bucket[b][r % len(by_bucket[b])] for r, b in enumerate(chosen)]


def assert_optimal(planner_name: str, scen_name: str, scenarios: list[pb.Scenario]) -> None:
    planner = pb.make(planner_name)
    everything = scenarios_of(scen_name)
    precision = printed_precision([sc.optimal_length_text for sc in everything])
    grid = grid_for(everything[0].map_name)
    failures = []
    for sc in scenarios:
        problem = check_scenario(planner, grid, sc, precision)
        if problem is not None:
            failures.append(f"  scenario {sc.index} (bucket {sc.bucket}, {sc.start_cell} -> "
                            f"{sc.goal_cell}): {problem}")
    assert not failures, (f"{planner_name} on {scen_name}: {len(failures)} of {len(scenarios)} "
                          f"scenarios not optimal at {precision}:\n" + "\n".join(failures[:25]))


@pytest.mark.parametrize("scen_name", SCEN_FILES)
@pytest.mark.parametrize("planner_name", PLANNERS)
def test_published_optimal_lengths(planner_name: str, scen_name: str) -> None:
    scenarios = scenarios_of(scen_name)
    if len(scenarios) > SUBSET_ABOVE:
        scenarios = stratified_subset(scenarios, SUBSET_BUCKETS)
    assert_optimal(planner_name, scen_name, scenarios)


@pytest.mark.slow
@pytest.mark.parametrize("scen_name", LARGE_FILES)
@pytest.mark.parametrize("planner_name", PLANNERS)
def test_published_optimal_lengths_complete(planner_name: str, scen_name: str) -> None:
    assert_optimal(planner_name, scen_name, scenarios_of(scen_name))


# The checker itself must be able to fail.

def test_precision_is_read_from_the_text() -> None:
    assert printed_precision(["3.00000000", "2.41421356"]) == ("decimals", 8)
    assert printed_precision(["2", "2.82843", "355.362"]) == ("significant", 6)
    assert printed_precision(["4", "4786"]) == ("significant", 6)
    kinds = {printed_precision([sc.optimal_length_text for sc in scenarios_of(f)])
             for f in SCEN_FILES}
    assert kinds == {("decimals", 8), ("significant", 6)}
    for f in SCEN_FILES:  # a %g file never prints more than 6 significant digits
        texts = [sc.optimal_length_text for sc in scenarios_of(f)]
        if printed_precision(texts) == ("significant", 6):
            assert all(len(t.replace(".", "").lstrip("0")) <= 6 for t in texts), f


def test_units_off_allows_one_unit_and_catches_one_more_move() -> None:
    eight = ("decimals", 8)
    assert units_off(1 + 2 * MOVINGAI_SQRT2, "3.82842712", eight) == 0.0
    assert units_off(1 + 2 * MOVINGAI_SQRT2, "3.82842713", eight) == pytest.approx(1.0)
    assert units_off(1 + 2 * math.sqrt(2.0), "3.82842712", eight) <= 1.0
    assert units_off(2 + 2 * MOVINGAI_SQRT2, "3.82842712", eight) > 1e7
    g6 = ("significant", 6)
    assert units_off(2 * math.sqrt(2.0), "2.82843", g6) == 0.0
    assert units_off(2.0, "2", g6) == 0.0
    assert units_off(2 * MOVINGAI_SQRT2 + 1e-5, "2.82843", g6) == pytest.approx(1.0)
    assert units_off(4787.0, "4786", g6) == pytest.approx(100.0)


def test_count_moves_counts_and_rejects_illegal_paths() -> None:
    occ = np.zeros((4, 4), dtype=bool)
    occ[1, 1] = True
    grid = pb.Grid(occ, id="one-block")
    centres = lambda *cells: np.array(cells, dtype=float) + 0.5  # noqa: E731
    assert count_moves(grid, centres((0, 0), (3, 0), (3, 3))) == (6, 0)
    assert count_moves(grid, centres((2, 0), (3, 1), (3, 3), (1, 3))) == (4, 1)
    with pytest.raises(BadPath, match="cuts a corner"):
        count_moves(grid, centres((0, 0), (0, 1), (1, 2)))
    with pytest.raises(BadPath, match="cuts a corner"):
        count_moves(grid, centres((1, 0), (2, 1)))
    with pytest.raises(BadPath, match="blocked"):
        count_moves(grid, centres((0, 1), (2, 1)))
    with pytest.raises(BadPath, match="blocked"):
        count_moves(grid, centres((3, 3), (5, 3)))
    with pytest.raises(BadPath, match="8 directions"):
        count_moves(grid, centres((0, 0), (2, 3)))
    with pytest.raises(BadPath, match="cell centre"):
        count_moves(grid, np.array([[0.5, 0.5], [1.2, 0.5]]))


def test_stratified_subset_spans_all_path_lengths() -> None:
    scenarios = scenarios_of(LARGE_FILES[0]) if LARGE_FILES else scenarios_of(SCEN_FILES[0])
    subset = stratified_subset(scenarios, SUBSET_BUCKETS)
    buckets = [sc.bucket for sc in subset]
    assert len(set(buckets)) == len(buckets) <= SUBSET_BUCKETS + 1
    assert min(buckets) == min(sc.bucket for sc in scenarios)
    assert max(buckets) == max(sc.bucket for sc in scenarios)
    assert subset == stratified_subset(scenarios, SUBSET_BUCKETS)
