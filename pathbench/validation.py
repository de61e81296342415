"""The one validator every returned path goes through (docs/architecture.md, "Validity")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.line_of_sight import first_bad_segment

_END_TOLERANCE = 1e-9


@dataclass(frozen=True)
class PathCheck:
    """Outcome of :func:`validate_path`; truthy when the path is valid."""

    valid: bool
    reason: str = ""
    segment: int = -1  # index of the offending segment, -1 if none

    def __bool__(self) -> bool:
        return self.valid


def validate_path(grid: Grid, path: np.ndarray, start: np.ndarray | None = None,
                  goal: np.ndarray | None = None) -> PathCheck:
    """Check a polyline against ``grid``: shape, finiteness, endpoints, and every segment.

    A segment is valid when it lies in free space: it crosses no blocked cell, leaves no
    point outside the map, and never squeezes through a corner between two diagonally
    blocked cells.
    """
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] == 0:
        return PathCheck(False, f"path must be an N x 2 array with N >= 1, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        return PathCheck(False, "path contains NaN or infinite coordinates")
    for name, end, point in (("start", start, p[0]), ("goal", goal, p[-1])):
        if end is not None and np.max(np.abs(point - np.asarray(end, dtype=float))) > _END_TOLERANCE:
            return PathCheck(False, f"path does not {'start' if name == 'start' else 'end'} at the "
                                    f"{name} {tuple(np.round(end, 9))}: it {'starts' if name == 'start' else 'ends'} at "
                                    f"{tuple(np.round(point, 9))}")
    bad = int(first_bad_segment(grid.occupancy, np.ascontiguousarray(p)))
    if bad >= 0:
        a = p[bad]
        b = p[min(bad + 1, len(p) - 1)]
        return PathCheck(False, f"segment {bad} from ({a[0]:g}, {a[1]:g}) to ({b[0]:g}, {b[1]:g}) "
                                f"crosses a blocked cell, leaves the map or squeezes between "
                                f"diagonal obstacles", bad)
    return PathCheck(True)
