"""``pb.plot.map`` and ``pb.plot.path`` draw in world coordinates: cell (x, y) covers
[x, x + 1] x [y, y + 1], so a path through cell centres lands in the middle of the drawn
cells. Checked with matplotlib's own image lookup (``get_cursor_data``), not pixels."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

import pathbench as pb


def _axes():
    fig = Figure(figsize=(4, 3))
    FigureCanvasAgg(fig)
    return fig, fig.subplots()


def _drawn_value(ax, point) -> int:
    """The image value matplotlib shows under a world point."""
    x, y = ax.transData.transform(point)
    return int(ax.get_images()[0].get_cursor_data(SimpleNamespace(x=x, y=y)))


def test_a_path_through_cell_centres_lands_at_the_centres_of_the_drawn_cells():
    w, h = 7, 5  # not square: x is the column, y the row
    ys, xs = np.mgrid[0:h, 0:w]
    checker = (xs + ys) % 2 == 1  # every cell differs from its four neighbours
    grid = pb.Grid(checker, id="checker")
    cells = [(0, 0), (2, 0), (4, 2), (6, 4), (3, 4)]
    path = np.array([pb.Grid.centre(c) for c in cells])
    fig, ax = _axes()
    pb.plot.map(grid, ax)
    pb.plot.path(path, ax, color="red")
    fig.canvas.draw()
    assert list(ax.get_images()[0].get_extent()) == [0, w, h, 0]
    assert ax.get_xlim() == (0, w) and ax.get_ylim() == (h, 0)  # y down, row 0 on top
    line = ax.get_lines()[-1]
    assert np.array_equal(line.get_xydata(), path)  # drawn where it is: no shift
    for (cx, cy), (px, py) in zip(cells, path, strict=True):
        inside = int(checker[cy, cx])
        for dx, dy in ((0, 0), (0.45, 0), (-0.45, 0), (0, 0.45), (0, -0.45)):
            assert _drawn_value(ax, (px + dx, py + dy)) == inside
        for dx, dy in ((0.55, 0), (-0.55, 0), (0, 0.55), (0, -0.55)):
            if 0 <= px + dx < w and 0 <= py + dy < h:
                assert _drawn_value(ax, (px + dx, py + dy)) == 1 - inside  # the neighbour


def test_the_report_draws_maps_with_the_same_helper():
    from pathbench.analysis.sweep import MapView
    from pathbench.report.figures import draw_map

    occupancy = np.zeros((4, 6), bool)
    occupancy[1, 2] = True
    fig, ax = _axes()
    draw_map(ax, MapView(occupancy, np.array([0.5, 0.5]), np.array([5.5, 3.5])))
    fig.canvas.draw()
    assert list(ax.get_images()[0].get_extent()) == [0, 6, 4, 0]
    assert _drawn_value(ax, (2.5, 1.5)) == 1 and _drawn_value(ax, (1.5, 1.5)) == 0


def test_plot_accepts_a_plan_result_and_refuses_bad_shapes():
    grid = pb.load_map("arena.map")
    res = pb.make("astar").plan(grid, (19.5, 26.5), (19.5, 29.5),
                                rng=np.random.default_rng(0))
    fig, ax = _axes()
    pb.plot.path(res, pb.plot.map(grid, ax))
    assert np.array_equal(ax.get_lines()[-1].get_xydata(), res.path)
    with pytest.raises(ValueError, match=r"path: expected N x 2 world coordinates, got shape"):
        pb.plot.path(np.zeros(3), ax)
    with pytest.raises(ValueError, match=r"grid: expected a pathbench Grid or a non-empty 2-D"):
        pb.plot.map(np.zeros(4), ax)
