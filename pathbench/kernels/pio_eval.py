"""The local stage's evaluation function (Sun & Wang 2021, eqs 9-11) and its collision penalty.

For a time-stamped polyline x_0 .. x_n (the robot at x_i at time t_i) and goal e:

* f1 (eq 10) = sum_i (L_i / 5) sum_k t_k sum_{s in .1, .3, .5, .7, .9} 1 / d(s, k)^4, where
  d(s, k) is the distance from the point at fraction s of segment i to the edge of obstacle
  k's disc *at the time the robot is there*, floored at ``floor``; long segments are first
  cut into pieces no longer than ``spacing`` (a finer sum of the same threat, so a path
  cannot slip close to a disc between two sample points);
* f2 (eq 11) = sum_i (L_i + |x_{i+1} - e|);
* f = w f1 + (1 - w) f2 (eq 9; the paper's k is ``w`` here, to keep k for obstacles).

A candidate that enters a blocked cell or comes closer than ``margin`` to an obstacle's disc
scores ``COLLIDING`` plus its violation, so it is worse than any free candidate, whose score
is capped at ``FREE_CAP``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.dynamic_obstacles import (
    RADIUS,
    THREAT,
    next_turn,
    norm,
    position,
    present,
    segment_clearance,
)
from pathbench.kernels.line_of_sight import segment_free

FREE_CAP = 1e9
COLLIDING = 2e9


@nb.njit(cache=True)
def _segment_terms(obs: np.ndarray, x0: float, y0: float, t0: float, x1: float, y1: float,
                   t1: float, floor: float, pieces: int) -> tuple[float, float]:
    """(clearance, sum of 1 / d^4 over the sample points) of one segment against one obstacle.

    The samples are the five points of eq 10 in each of ``pieces`` equal pieces; d is the
    distance to the disc's edge at the sample's time, floored. When the obstacle is present
    and does not turn during the segment both move linearly, and the obstacle's position at
    each sample is interpolated (the common, fast case)."""
    r = obs[RADIUS]
    if present(obs, t0) and present(obs, t1) and next_turn(obs, t0) >= t1:
        ox0, oy0 = position(obs, t0)
        ox1, oy1 = position(obs, t1)
        dx0, dy0 = x0 - ox0, y0 - oy0
        ex, ey = (x1 - ox1) - dx0, (y1 - oy1) - dy0
        ee = ex * ex + ey * ey
        s = 0.0 if ee == 0.0 else min(1.0, max(0.0, -(dx0 * ex + dy0 * ey) / ee))
        clearance = norm(dx0 + s * ex, dy0 + s * ey) - r
        # |d0 + u e|^2 = c0 + c1 u + ee u^2
        c0, c1 = dx0 * dx0 + dy0 * dy0, 2.0 * (dx0 * ex + dy0 * ey)
        acc = 0.0
        for j in range(5 * pieces):
            u = (j + 0.5) / (5 * pieces)  # the points 0.1, 0.3, ..., 0.9 of each piece
            d = max(math.sqrt(max(c0 + u * (c1 + u * ee), 0.0)) - r, floor)
            d2 = d * d
            acc += 1.0 / (d2 * d2)
        return clearance, acc
    clearance = segment_clearance(obs, x0, y0, t0, x1, y1, t1)
    acc = 0.0
    for j in range(5 * pieces):
        u = (j + 0.5) / (5 * pieces)
        t = t0 + u * (t1 - t0)
        if present(obs, t):
            ox, oy = position(obs, t)
            d = max(norm(x0 + u * (x1 - x0) - ox, y0 + u * (y1 - y0) - oy) - r, floor)
            acc += 1.0 / (d * d * d * d)
    return clearance, acc


@nb.njit(cache=True)
def threat(points: np.ndarray, times: np.ndarray, table: np.ndarray, use: np.ndarray,
           floor: float, spacing: float) -> float:
    """f1 of eq 10 for a time-stamped polyline, each segment first cut into equal pieces no
    longer than ``spacing`` (a finer sum of the same threat); obstacles with ``use[k]``."""
    f1 = 0.0
    for i in range(points.shape[0] - 1):
        seg = norm(points[i + 1, 0] - points[i, 0], points[i + 1, 1] - points[i, 1])
        if seg == 0.0:
            continue
        pieces = max(1, math.ceil(seg / spacing - 1e-9))
        for k in range(table.shape[0]):
            if use[k]:
                acc = _segment_terms(table[k], points[i, 0], points[i, 1], times[i],
                                     points[i + 1, 0], points[i + 1, 1], times[i + 1], floor,
                                     pieces)[1]
                f1 += seg / pieces / 5.0 * table[k, THREAT] * acc
    return f1


@nb.njit(cache=True)
def route_cost(points: np.ndarray, gx: float, gy: float) -> float:
    """f2 of eq 11: sum over segments of (its length + the distance from its end to the goal)."""
    f2 = 0.0
    for i in range(points.shape[0] - 1):
        f2 += norm(points[i + 1, 0] - points[i, 0], points[i + 1, 1] - points[i, 1])
        f2 += norm(gx - points[i + 1, 0], gy - points[i + 1, 1])
    return f2


@nb.njit(cache=True)
def score(points: np.ndarray, times: np.ndarray, gx: float, gy: float, occ: np.ndarray,
          table: np.ndarray, use: np.ndarray, weight: float, floor: float, spacing: float,
          margin: float) -> float:
    """The penalised f a local planner minimises (see module docstring).

    The violation is 1 per segment through a blocked cell, plus 1 + shortfall / radius per
    (segment, obstacle) pair closer than ``margin`` to the disc."""
    v = 0.0
    f1 = 0.0
    for i in range(points.shape[0] - 1):
        x0, y0, x1, y1 = points[i, 0], points[i, 1], points[i + 1, 0], points[i + 1, 1]
        if not segment_free(occ, x0, y0, x1, y1):
            v += 1.0
        seg = norm(x1 - x0, y1 - y0)
        pieces = max(1, math.ceil(seg / spacing - 1e-9))
        for k in range(table.shape[0]):
            if not use[k]:
                continue
            if v > 0.0:  # already colliding: only the size of the violation matters
                c = segment_clearance(table[k], x0, y0, times[i], x1, y1, times[i + 1])
            else:
                c, acc = _segment_terms(table[k], x0, y0, times[i], x1, y1, times[i + 1], floor,
                                        pieces)
                f1 += seg / pieces / 5.0 * table[k, THREAT] * acc
            if c < margin:
                v += 1.0 + (margin - c) / table[k, RADIUS]
    if v > 0.0:
        return COLLIDING + v
    return min(weight * f1 + (1.0 - weight) * route_cost(points, gx, gy), FREE_CAP)


@nb.njit(cache=True)
def fill_points(offsets: np.ndarray, ox: float, oy: float, ax: float, ay: float,
                pts: np.ndarray) -> None:
    """Waypoints of one pigeon (Fig. 2) into ``pts`` ((n + 1) x 2): O, then station j of n
    equal parts of OA moved by offsets[j - 1] along the unit normal of OA, then A."""
    n = offsets.shape[0] + 1
    dx, dy = ax - ox, ay - oy
    length = norm(dx, dy)
    nx, ny = (-dy / length, dx / length) if length > 0.0 else (0.0, 0.0)
    pts[0, 0], pts[0, 1] = ox, oy
    for j in range(1, n):
        pts[j, 0] = ox + dx * j / n + offsets[j - 1] * nx
        pts[j, 1] = oy + dy * j / n + offsets[j - 1] * ny
    pts[n, 0], pts[n, 1] = ax, ay


@nb.njit(cache=True)
def fill_times(points: np.ndarray, t0: float, speed: float, times: np.ndarray) -> None:
    """Vertex times into ``times`` for a robot leaving points[0] at t0 at constant speed."""
    times[0] = t0
    for i in range(1, points.shape[0]):
        times[i] = times[i - 1] + norm(points[i, 0] - points[i - 1, 0],
                                       points[i, 1] - points[i - 1, 1]) / speed


@nb.njit(cache=True)
def offsets_to_points(offsets: np.ndarray, ox: float, oy: float, ax: float,
                      ay: float) -> np.ndarray:
    """Waypoints of one pigeon as a new array (see ``fill_points``)."""
    pts = np.empty((offsets.shape[0] + 2, 2))
    fill_points(offsets, ox, oy, ax, ay, pts)
    return pts


@nb.njit(cache=True)
def arrival_times(points: np.ndarray, t0: float, speed: float) -> np.ndarray:
    """Vertex times of a path followed at constant speed from t0, as a new array."""
    times = np.empty(points.shape[0])
    fill_times(points, t0, speed, times)
    return times


@nb.njit(cache=True)
def evaluate_population(offsets: np.ndarray, ox: float, oy: float, ax: float, ay: float,
                        occ: np.ndarray, table: np.ndarray, use: np.ndarray, t0: float,
                        speed: float, weight: float, floor: float, spacing: float,
                        margin: float) -> np.ndarray:
    """Penalised f of every pigeon (rows of ``offsets``) for a local start O and goal A."""
    out = np.empty(offsets.shape[0])
    pts = np.empty((offsets.shape[1] + 2, 2))
    times = np.empty(offsets.shape[1] + 2)
    for p in range(offsets.shape[0]):
        fill_points(offsets[p], ox, oy, ax, ay, pts)
        fill_times(pts, t0, speed, times)
        out[p] = score(pts, times, ax, ay, occ, table, use, weight, floor, spacing, margin)
    return out
