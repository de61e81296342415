"""The one validator every returned path goes through (docs/architecture.md, "Validity")."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.polyline import BAD_GOAL, BAD_START, NOT_FINITE, VALID, check_polyline


@dataclass(frozen=True)
class PathCheck:
    """Outcome of :func:`validate_path`; truthy when the path is valid."""

    valid: bool
    reason: str = ""
    segment: int = -1  # index of the offending segment, -1 if none

    def __bool__(self) -> bool:
        return self.valid


_VALID = PathCheck(True)


def validate_path(grid: Grid, path: np.ndarray, start: np.ndarray | None = None,
                  goal: np.ndarray | None = None) -> PathCheck:
    """Check a polyline against ``grid``: shape, finiteness, endpoints, and every segment.

    A segment is valid when it lies in free space: it crosses no blocked cell, leaves no
    point outside the map, and never squeezes through a corner between two diagonally
    blocked cells.
    """
    return validate_and_measure(grid, path, start, goal)[0]


def validate_and_measure(grid: Grid, path: np.ndarray, start: np.ndarray | None = None,
                         goal: np.ndarray | None = None) -> tuple[PathCheck, float]:
    """``validate_path``'s verdict and, for a valid path, its length (``path_length``;
    ``inf`` otherwise), from one compiled pass (``polyline.check_polyline``)."""
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] == 0:
        shape = f"path must be an N x 2 array with N >= 1, got shape {p.shape}"
        return PathCheck(False, shape), math.inf
    p = np.ascontiguousarray(p)
    sx, sy = _xy(start)
    gx, gy = _xy(goal)
    status, bad, length = check_polyline(grid.occupancy, p, sx, sy, start is not None, gx, gy,
                                         goal is not None)
    if status == VALID:
        return _VALID, length
    if status == NOT_FINITE:
        return PathCheck(False, "path contains NaN or infinite coordinates"), math.inf
    if status in (BAD_START, BAD_GOAL):
        end, point, word = (start, p[0], "start") if status == BAD_START else (goal, p[-1], "end")
        name = "start" if status == BAD_START else "goal"
        end = np.asarray(end, dtype=float).reshape(2)
        return PathCheck(False, f"path does not {word} at the {name} {_point(end)}: "
                                f"it {word}s at {_point(point)}"), math.inf
    a = p[bad]
    b = p[min(bad + 1, len(p) - 1)]
    return PathCheck(False, f"segment {bad} from ({a[0]:g}, {a[1]:g}) to ({b[0]:g}, {b[1]:g}) "
                            f"crosses a blocked cell, leaves the map or squeezes between "
                            f"diagonal obstacles", bad), math.inf


def _xy(point: np.ndarray | None) -> tuple[float, float]:
    """An end point as two Python floats, (0, 0) for None (not checked). Runs twice per
    plan(): a float array of shape (2,), what plan() passes, is neither copied nor reshaped."""
    if point is None:
        return 0.0, 0.0
    xy = np.asarray(point, dtype=float)
    if xy.shape != (2,):
        xy = xy.reshape(2)
    x, y = xy.tolist()
    return x, y


def _point(p: np.ndarray) -> str:
    """``(x, y)`` to 9 decimals, as plain numbers (numpy 2 would print ``np.float64(x)``)."""
    x, y = (round(float(v), 9) for v in p)
    return f"({x:g}, {y:g})"
