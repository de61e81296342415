"""The occupancy grid every planner works on.

Coordinates follow the MovingAI convention (see docs/architecture.md): x is the column,
y is the row, the origin is the top-left corner of cell (0, 0), and cell (x, y) covers
[x, x + 1) x [y, y + 1) in world units (one world unit = one cell).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pathbench.errors import InvalidQueryError
from pathbench.kernels.line_of_sight import point_free


@dataclass(frozen=True, eq=False)
class Grid:
    """Read-only occupancy grid: ``occupancy[y, x]`` is True where the cell is blocked."""

    occupancy: np.ndarray
    id: str = "grid"

    def __post_init__(self) -> None:
        occ = np.array(self.occupancy, dtype=bool, copy=True, order="C")
        if occ.ndim != 2 or occ.shape[0] == 0 or occ.shape[1] == 0:
            raise ValueError(f"grid {self.id!r}: occupancy must be a non-empty 2-D array, "
                             f"got shape {occ.shape}")
        occ.setflags(write=False)
        object.__setattr__(self, "occupancy", occ)

    @property
    def height(self) -> int:
        return int(self.occupancy.shape[0])

    @property
    def width(self) -> int:
        return int(self.occupancy.shape[1])

    @property
    def shape(self) -> tuple[int, int]:
        """(height, width), the numpy order."""
        return self.height, self.width

    def in_bounds(self, x: int, y: int) -> bool:
        """True when cell (x, y) lies inside the map."""
        return 0 <= x < self.width and 0 <= y < self.height

    def is_free(self, x: int, y: int) -> bool:
        """True when cell (x, y) is inside the map and not blocked."""
        return self.in_bounds(x, y) and not bool(self.occupancy[y, x])

    @staticmethod
    def cell_of(point: np.ndarray | tuple[float, float]) -> tuple[int, int]:
        """The cell (x, y) that contains a world point."""
        return math.floor(point[0]), math.floor(point[1])

    @staticmethod
    def centre(cell: tuple[int, int]) -> np.ndarray:
        """World coordinates of a cell's centre."""
        return np.array([cell[0] + 0.5, cell[1] + 0.5])

    def check_point(self, point: object, name: str = "point") -> np.ndarray:
        """Return ``point`` as a float array, or raise if it is outside the map or blocked."""
        # This runs twice per query: a copy (writable, contiguous) reshaped only when it is
        # not flat already (reshape costs as much again), and the tests on Python floats.
        p = np.array(point, dtype=float)
        if p.ndim != 1:
            p = p.reshape(-1)
        if p.shape != (2,):
            raise InvalidQueryError(f"{name} must be two finite numbers (x, y), got {point!r}")
        x, y = p.tolist()
        if not (math.isfinite(x) and math.isfinite(y)):
            raise InvalidQueryError(f"{name} must be two finite numbers (x, y), got {point!r}")
        h, w = self.occupancy.shape
        if not (0.0 <= x < w and 0.0 <= y < h):
            raise InvalidQueryError(
                f"{name} ({x:g}, {y:g}) is outside map {self.id!r}; expected "
                f"0 <= x < {w} and 0 <= y < {h}")
        cx, cy = math.floor(x), math.floor(y)
        if self.occupancy[cy, cx]:
            raise InvalidQueryError(
                f"{name} ({x:g}, {y:g}) lies in blocked cell ({cx}, {cy}) of map {self.id!r}")
        # Inside its free cell a point is free; on a cell boundary the neighbours decide.
        if (x == cx or y == cy) and not point_free(self.occupancy, x, y):
            raise InvalidQueryError(
                f"{name} ({x:g}, {y:g}) lies on a cell boundary between blocked cells of map "
                f"{self.id!r} (a corner squeezed by diagonal obstacles or the map's corner)")
        return p

    def free_fraction(self) -> float:
        """Share of free cells, in [0, 1]."""
        return float(1.0 - self.occupancy.mean())
