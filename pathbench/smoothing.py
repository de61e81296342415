"""Cubic B-spline smoothing with the collision re-planning of Sun & Wang (2021), section 3.5.

The path's vertices are the control points of a clamped uniform cubic B-spline, sampled
``samples_per_span`` times per span into a polyline (the smoothed path, which starts and
ends exactly at the path's ends). Where that polyline leaves free space, the span at fault
depends on four control points; the midpoints of the three sides they form are inserted
as new control points, which pulls the curve towards the (free) control polygon, and the
curve is re-smoothed. After ``max_rounds`` rounds without success the original path is
returned, and the result says so. Works on any planner's path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.line_of_sight import first_bad_segment

DEGREE = 3


@dataclass(frozen=True)
class Smoothed:
    """A smoothing outcome: the smoothed polyline, or the input when not ``smoothed``."""

    path: np.ndarray
    smoothed: bool
    rounds: int
    reason: str = ""


def _distinct(path: np.ndarray) -> np.ndarray:
    p = np.asarray(path, dtype=float).reshape(-1, 2)
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(p, axis=0)) > 1e-12, axis=1)
    return p[keep]


def bspline_curve(control: np.ndarray, samples_per_span: int = 6) -> np.ndarray:
    """Sample the clamped uniform B-spline (cubic, or lower for fewer than 4 points) of
    ``control``; the first and last samples are the first and last control points."""
    from scipy.interpolate import BSpline  # here: scipy.interpolate costs every start ~0.4 s

    c = np.asarray(control, dtype=float)
    degree = min(DEGREE, len(c) - 1)
    if degree < 2:
        return c.copy()
    spans = len(c) - degree
    knots = np.concatenate([np.zeros(degree), np.linspace(0.0, 1.0, spans + 1), np.ones(degree)])
    curve = BSpline(knots, c, degree)(np.linspace(0.0, 1.0, spans * samples_per_span + 1))
    curve[0], curve[-1] = c[0], c[-1]
    return curve


def _refine(control: np.ndarray, span: int) -> np.ndarray:
    """Insert the midpoints of the three sides formed by control points span .. span + 3."""
    last = min(span + DEGREE, len(control) - 1)
    mids = (control[span:last] + control[span + 1:last + 1]) / 2.0
    out = [control[: span + 1]]
    for i, mid in enumerate(mids):
        out += [mid[None, :], control[span + 1 + i][None, :]]
    out.append(control[last + 1:])
    return np.vstack(out)


def smooth_path(grid: Grid, path: np.ndarray, samples_per_span: int = 6,
                max_rounds: int = 12) -> Smoothed:
    """Smooth ``path`` (N x 2 world coordinates) on ``grid``, re-planning collisions (3.5)."""
    control = _distinct(path)
    occ = grid.occupancy
    if len(control) < 3:
        return Smoothed(np.asarray(path, float), False, 0, "fewer than 3 distinct points")
    if first_bad_segment(occ, np.ascontiguousarray(control)) >= 0:
        return Smoothed(np.asarray(path, float), False, 0, "the path itself is not free")
    for rounds in range(max_rounds + 1):
        curve = bspline_curve(control, samples_per_span)
        bad = int(first_bad_segment(occ, np.ascontiguousarray(curve)))
        if bad < 0:
            return Smoothed(curve, True, rounds)
        spans = len(control) - min(DEGREE, len(control) - 1)
        control = _refine(control, min(bad // samples_per_span, spans - 1))
    return Smoothed(np.asarray(path, float), False, max_rounds,
                    f"the curve still leaves free space after {max_rounds} re-planning rounds")
