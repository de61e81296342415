"""Draw a map and a path in pathbench's world coordinates (``pb.plot.map``, ``pb.plot.path``).

Cell (x, y) covers [x, x + 1] x [y, y + 1], so its centre is (x + 0.5, y + 0.5), where
``Grid.centre``, the scenarios and every planner put it; x grows to the right and y down
(row 0 at the top), as in a MovingAI file. A path (N x 2 world points) is drawn as it is,
so a path through cell centres lands in the middle of the drawn cells (a plain ``imshow``
puts pixel centres at integers, half a cell off).

    >>> import numpy as np, pathbench as pb
    >>> grid = pb.load_map("arena.map")
    >>> ax = pb.plot.map(grid)
    >>> ax = pb.plot.path(np.array([[1.5, 1.5], [4.5, 3.5]]), ax=ax, color="red")
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap

FREE_COLOUR, BLOCKED_COLOUR, LINE_COLOUR = "#ffffff", "#3a3a3a", "#c8c8c8"
CELL_LINES_UP_TO = 64  # cell borders are drawn on maps up to this many cells a side


def occupancy_of(grid: Any) -> np.ndarray:
    """``occupancy[y, x]`` (True = blocked) of a Grid, anything with ``.occupancy``, or a
    2-D array; ValueError otherwise."""
    occupancy = np.asarray(getattr(grid, "occupancy", grid))
    if occupancy.ndim != 2 or occupancy.size == 0:
        raise ValueError(f"grid: expected a pathbench Grid or a non-empty 2-D occupancy array "
                         f"(True = blocked), got shape {occupancy.shape}")
    return occupancy.astype(bool)


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots()[1]


def map(grid: Any, ax: Axes | None = None, cell_lines: bool | None = None) -> Axes:
    """Draw ``grid`` (blocked cells dark) over [0, width] x [0, height], y down; returns the
    axes (a new figure's when ``ax`` is None). ``cell_lines``: draw cell borders (default:
    on maps up to CELL_LINES_UP_TO cells a side)."""
    occupancy = occupancy_of(grid)
    ax = _axes(ax)
    h, w = occupancy.shape
    ax.imshow(occupancy, cmap=ListedColormap([FREE_COLOUR, BLOCKED_COLOUR]), vmin=0, vmax=1,
              origin="upper", extent=(0, w, h, 0), interpolation="nearest")
    if cell_lines if cell_lines is not None else max(w, h) <= CELL_LINES_UP_TO:
        ax.vlines(np.arange(1, w), 0, h, colors=LINE_COLOUR, linewidths=0.3, zorder=1)
        ax.hlines(np.arange(1, h), 0, w, colors=LINE_COLOUR, linewidths=0.3, zorder=1)
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.set_aspect("equal")
    return ax


def path(points: Any, ax: Axes | None = None, **style: Any) -> Axes:
    """Draw a path: N x 2 world points, or anything with ``.path`` (a PlanResult), as a line
    through its points (``style``: matplotlib line options); returns the axes."""
    xy = np.asarray(getattr(points, "path", points), dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError(f"path: expected N x 2 world coordinates, got shape {xy.shape}")
    ax = _axes(ax)
    ax.plot(xy[:, 0], xy[:, 1], **{"zorder": 2, **style})
    return ax
