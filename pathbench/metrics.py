"""Path metrics: plain functions of a path (N x 2 world coordinates) and its Grid.

``METRICS`` maps a column name to a function ``(grid, path) -> float`` of a checked path
(finite, N x 2 floats, N >= 1); ``compute_metrics`` checks the path once and evaluates them
all, so the runner adds a column by adding an entry here.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
from scipy.ndimage import distance_transform_edt

from pathbench.geometry import path_length
from pathbench.grid import Grid
from pathbench.kernels.clearance import path_clearance
from pathbench.kernels.turning import turning_terms

_DEGENERATE = 1e-12  # segments shorter than this have no direction (as in tidy_path)

__all__ = ["METRICS", "compute_metrics", "min_clearance", "path_length", "turning_angle_sum"]


def _as_path(path: np.ndarray) -> np.ndarray:
    p = np.ascontiguousarray(path, dtype=float)
    if p.size == 0:
        return p.reshape(0, 2)
    if p.ndim != 2 or p.shape[1] != 2 or not np.isfinite(p).all():
        raise ValueError(f"path must be a finite N x 2 array of world coordinates, "
                         f"got shape {p.shape}")
    return p


def turning_angle_sum(path: np.ndarray) -> float:
    """Smoothness: the sum of absolute turning angles (radians, each in [0, pi]) between
    consecutive segments, after dropping zero-length segments. 0 for a straight path."""
    return _turning(_as_path(path))


def _turning(p: np.ndarray) -> float:
    cross, dot = turning_terms(p, _DEGENERATE)
    return float(np.sum(np.arctan2(cross, dot))) if len(cross) else 0.0


def min_clearance(grid: Grid, path: np.ndarray) -> float:
    """Least Euclidean distance from any point of the polyline to an obstacle; NaN if empty.

    Obstacles are the blocked cells as closed unit squares, and everything outside the map
    (the robot cannot leave it), so a path along an obstacle edge or the map edge has
    clearance 0, as has a path that enters a blocked cell. Exact: the distance transform
    of the cell centres only bounds which blocked squares are measured
    (``pathbench.kernels.clearance``).
    """
    p = _as_path(path)
    return _clearance(grid, p) if len(p) else float("nan")


def _clearance(grid: Grid, p: np.ndarray) -> float:
    centre_dist, near_x, near_y = _nearest_obstacles(grid)
    return float(path_clearance(grid.occupancy, p, centre_dist, near_x, near_y))


@functools.lru_cache(maxsize=16)
def _nearest_obstacles(grid: Grid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance transform of a grid (cached: a Grid is immutable, and trials reuse it)."""
    occ = grid.occupancy
    if occ.any():
        centre_dist, (near_y, near_x) = distance_transform_edt(~occ, return_indices=True)
    else:
        centre_dist = np.full(occ.shape, np.inf)
        near_y = near_x = np.zeros(occ.shape, dtype=np.int64)
    return centre_dist, near_x, near_y


METRICS: dict[str, Callable[[Grid, np.ndarray], float]] = {
    "length": lambda grid, path: path_length(path),
    "smoothness": lambda grid, path: _turning(path),
    "min_clearance": _clearance,
}


def compute_metrics(grid: Grid, path: np.ndarray) -> dict[str, float]:
    """Every metric in ``METRICS`` for one path; all NaN for an empty path (no path found)."""
    p = _as_path(path)
    if len(p) == 0:
        return {name: float("nan") for name in METRICS}
    return {name: float(fn(grid, p)) for name, fn in METRICS.items()}
