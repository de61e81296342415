"""Exact reference optima for a query, the yardsticks planners' lengths are compared with.

``octile_optimum`` is the best 8-connected grid path (what A* returns); ``anyangle_optimum``
is the true shortest path through free space under the validator's model (obstacle
interiors and diagonal squeezes forbidden, obstacle boundaries allowed, outside the map
blocked). Every any-angle planner's length lies between the two.
"""

from __future__ import annotations

import math

import numpy as np

from pathbench.geometry import path_length, tidy_path
from pathbench.grid import Grid
from pathbench.kernels.astar import astar_search
from pathbench.kernels.theta_star import theta_star_search
from pathbench.kernels.visibility import (
    BUCKET,
    bucket_corners,
    convex_corners,
    visibility_astar,
)
from pathbench.planners.grid_search import cells_to_path

_SLACK = 1e-9  # relative and absolute widening of the octile bound


def octile_optimum(grid: Grid, start: object, goal: object) -> float:
    """Length of the shortest 8-connected path between the cells of ``start`` and ``goal``
    (diagonal moves only between free side cells), plus the straight pieces from the exact
    start to its cell centre and from the goal cell centre to the exact goal, as the grid
    planners report it; ``inf`` when there is none.

    Raises InvalidQueryError when ``start`` or ``goal`` is not a free point (outside the
    map, in a blocked cell, or on a squeezed corner).
    """
    s, g = grid.check_point(start, "start"), grid.check_point(goal, "goal")
    (sx, sy), (gx, gy) = grid.cell_of(s), grid.cell_of(g)
    cells, _ = astar_search(grid.occupancy, sx, sy, gx, gy, 1.0)
    if len(cells) == 0:
        return float("inf")
    return path_length(cells_to_path(cells, s, g))


def visibility_vertices(corners: np.ndarray, s: np.ndarray,
                        g: np.ndarray) -> tuple[np.ndarray, ...]:
    """(x, y, bisector x, bisector y) of the visibility graph's vertices: the convex corners
    (``kernels.visibility.convex_corners``), then start and goal (no bisector)."""
    return tuple(np.concatenate([corners[:, j].astype(float), ends])
                 for j, ends in enumerate(([s[0], g[0]], [s[1], g[1]], [0.0, 0.0], [0.0, 0.0])))


def unpruned_anyangle(grid: Grid, s: np.ndarray, g: np.ndarray) -> float:
    """The any-angle optimum by the visibility search with no bound and one bucket (the
    search before the octile/Theta* bound and the buckets): the pruned one's check."""
    corners = convex_corners(grid.occupancy)
    k, side = len(corners), max(grid.width, grid.height) + 1
    order, first, nx = bucket_corners(corners, grid.width, grid.height, side)
    return visibility_astar(grid.occupancy, *visibility_vertices(corners, s, g), k, k + 1,
                            math.inf, order, first, nx, side)[0]


def anyangle_optimum(grid: Grid, start: object, goal: object, return_path: bool = False,
                     octile: float | None = None) -> float | tuple[float, np.ndarray]:
    """Exact length of the shortest path from ``start`` to ``goal`` through free space.

    The path bends only at convex obstacle corners, so A* over the visibility graph of
    {start, goal, convex corners} (edges tangent at their corner ends, line of sight checked
    on demand) is exact. The octile optimum (``octile``, computed when not given) is a
    free-space path, so it bounds the search (kernels/visibility.py). ``inf`` when no path
    exists. With ``return_path`` also returns the path (N x 2 world coordinates, empty
    when none), which passes ``validate_path``.

    Raises InvalidQueryError when ``start`` or ``goal`` is not a free point (outside the
    map, in a blocked cell, or on a squeezed corner).
    """
    s, g = grid.check_point(start, "start"), grid.check_point(goal, "goal")
    if octile is None:
        octile = octile_optimum(grid, s, g)
    if octile == math.inf:
        return (math.inf, np.zeros((0, 2))) if return_path else math.inf
    occ = grid.occupancy
    corners = convex_corners(occ)
    k = len(corners)
    vx, vy, bx, by = visibility_vertices(corners, s, g)
    order, first, nx = bucket_corners(corners, grid.width, grid.height, BUCKET)
    theta, _ = theta_star_search(occ, float(s[0]), float(s[1]), float(g[0]), float(g[1]), False)
    upper = min(octile, path_length(theta)) if len(theta) else octile
    bound = upper * (1.0 + _SLACK) + _SLACK  # rounding must not cut off an equal path
    length, vertices, _ = visibility_astar(occ, vx, vy, bx, by, k, k + 1, bound, order, first,
                                           nx, BUCKET)
    path = np.zeros((0, 2))
    if len(vertices):
        path = tidy_path(np.column_stack([vx[vertices], vy[vertices]]), s, g)
    return (float(length), path) if return_path else float(length)
