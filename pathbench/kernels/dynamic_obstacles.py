"""Moving circular obstacles: where they are, and exact distance to a robot moving on a segment.

An obstacle is one row of a float table (columns below). Its centre shuttles back and forth
between A and B at ``speed`` (a triangle wave), starting at ``phase`` in [0, 2) of the
cycle (0 = at A heading for B, 1 = at B), from time ``t_on`` (it appears) to ``t_off``.
A == B or speed 0 is an obstacle standing at A. Between two turns the centre moves on a
straight line at constant velocity, and so does the robot on one segment of its path, so
the distance between them on such a piece is the distance from the origin to a segment:
every clearance here is exact, with no sampling in time.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.clearance import segment_hits_square

AX, AY, BX, BY, SPEED, PHASE, T_ON, T_OFF, RADIUS, THREAT = range(10)
N_COLUMNS = 10

_TIME_EPS = 1e-12
_MIN_LEG = 1e-9  # a leg shorter than this (in time) counts as standing still: no turns to walk


@nb.njit(cache=True, inline="always")
def norm(x: float, y: float) -> float:
    """sqrt(x^2 + y^2); faster than math.hypot, and safe at the magnitudes of a map."""
    return math.sqrt(x * x + y * y)


@nb.njit(cache=True)
def _cycle(obs: np.ndarray, t: float) -> float:
    """Position in the back-and-forth cycle at time t (grows by 1 per A-to-B leg)."""
    length = norm(obs[BX] - obs[AX], obs[BY] - obs[AY])
    if length == 0.0 or obs[SPEED] == 0.0:
        return 0.0
    return obs[PHASE] + obs[SPEED] * (t - obs[T_ON]) / length


@nb.njit(cache=True)
def position(obs: np.ndarray, t: float) -> tuple[float, float]:
    """Centre of the obstacle at time t (its motion law; presence is not checked)."""
    w = _cycle(obs, t) % 2.0
    f = w if w <= 1.0 else 2.0 - w
    return obs[AX] + f * (obs[BX] - obs[AX]), obs[AY] + f * (obs[BY] - obs[AY])


@nb.njit(cache=True)
def present(obs: np.ndarray, t: float) -> bool:
    """True while the obstacle exists: t_on <= t <= t_off."""
    return obs[T_ON] <= t <= obs[T_OFF]


@nb.njit(cache=True)
def next_turn(obs: np.ndarray, t: float) -> float:
    """The first time after t at which the obstacle reaches A or B and turns (inf if it stands,
    or if a leg takes less than 1e-9 time units, so loops over turns always end)."""
    length = norm(obs[BX] - obs[AX], obs[BY] - obs[AY])
    if length == 0.0 or obs[SPEED] == 0.0 or length / obs[SPEED] < _MIN_LEG:
        return math.inf
    m = math.floor(_cycle(obs, t)) + 1.0
    turn = obs[T_ON] + (m - obs[PHASE]) * length / obs[SPEED]
    if turn <= t + _TIME_EPS:
        turn += length / obs[SPEED]
    return max(turn, t + _TIME_EPS)


@nb.njit(cache=True, inline="always")
def _origin_segment_distance(dx0: float, dy0: float, dx1: float, dy1: float) -> float:
    """Distance from the origin to the segment (dx0, dy0)-(dx1, dy1)."""
    ex, ey = dx1 - dx0, dy1 - dy0
    ee = ex * ex + ey * ey
    s = 0.0 if ee == 0.0 else min(1.0, max(0.0, -(dx0 * ex + dy0 * ey) / ee))
    return norm(dx0 + s * ex, dy0 + s * ey)


@nb.njit(cache=True)
def segment_clearance(obs: np.ndarray, x0: float, y0: float, t0: float,
                      x1: float, y1: float, t1: float) -> float:
    """Least distance from the robot's centre to the obstacle's disc while the robot moves
    from (x0, y0) at time t0 to (x1, y1) at time t1 (> 0 outside, < 0 inside the disc).

    Only the time the obstacle is present counts; inf if it is absent throughout.
    """
    lo = max(t0, obs[T_ON])
    hi = min(t1, obs[T_OFF])
    if lo > hi:
        return math.inf
    span = t1 - t0
    best = math.inf
    a = lo
    while True:
        b = min(hi, next_turn(obs, a))
        fa = 0.0 if span <= 0.0 else (a - t0) / span
        fb = 0.0 if span <= 0.0 else (b - t0) / span
        ox0, oy0 = position(obs, a)
        ox1, oy1 = position(obs, b)
        d = _origin_segment_distance(x0 + fa * (x1 - x0) - ox0, y0 + fa * (y1 - y0) - oy0,
                                     x0 + fb * (x1 - x0) - ox1, y0 + fb * (y1 - y0) - oy1)
        best = min(best, d)
        if b >= hi:
            break
        a = b
    return best - obs[RADIUS]


@nb.njit(cache=True)
def path_clearances(points: np.ndarray, times: np.ndarray, table: np.ndarray,
                    use: np.ndarray) -> np.ndarray:
    """Clearance (see ``segment_clearance``) of every segment of a time-stamped path to every
    obstacle with ``use[k]``: an (N - 1) x K array, inf where unused or absent."""
    n, k = points.shape[0], table.shape[0]
    out = np.full((max(n - 1, 0), k), math.inf)
    for i in range(n - 1):
        for j in range(k):
            if use[j]:
                out[i, j] = segment_clearance(table[j], points[i, 0], points[i, 1], times[i],
                                              points[i + 1, 0], points[i + 1, 1], times[i + 1])
    return out


@nb.njit(cache=True)
def first_hit(points: np.ndarray, times: np.ndarray, table: np.ndarray, use: np.ndarray,
              margin: float) -> tuple[int, int]:
    """(segment, obstacle) of the first segment whose clearance to a used obstacle is below
    ``margin``, or (-1, -1)."""
    for i in range(points.shape[0] - 1):
        for j in range(table.shape[0]):
            if use[j] and segment_clearance(table[j], points[i, 0], points[i, 1], times[i],
                                            points[i + 1, 0], points[i + 1, 1],
                                            times[i + 1]) < margin:
                return i, j
    return -1, -1


@nb.njit(cache=True)
def _inside_interval(dx0: float, dy0: float, dx1: float, dy1: float,
                     r: float) -> tuple[float, float]:
    """Sub-interval [s0, s1] of [0, 1] where |d0 + s (d1 - d0)| < r; (1, 0) when empty."""
    ex, ey = dx1 - dx0, dy1 - dy0
    a = ex * ex + ey * ey
    b = 2.0 * (dx0 * ex + dy0 * ey)
    c = dx0 * dx0 + dy0 * dy0 - r * r
    if a == 0.0:
        return (0.0, 1.0) if c < 0.0 else (1.0, 0.0)
    disc = b * b - 4.0 * a * c
    if disc <= 0.0:
        return 1.0, 0.0
    root = math.sqrt(disc)
    s0 = max(0.0, (-b - root) / (2.0 * a))
    s1 = min(1.0, (-b + root) / (2.0 * a))
    return (s0, s1) if s0 < s1 else (1.0, 0.0)


@nb.njit(cache=True)
def collision_events(points: np.ndarray, times: np.ndarray, obs: np.ndarray,
                     tolerance: float) -> int:
    """How many separate times the robot's centre enters the obstacle's disc (shrunk by
    ``tolerance``) along a time-stamped path; a stay that spans segments counts once."""
    r = obs[RADIUS] - tolerance
    count = 0
    inside = False  # inside at the end of the last piece looked at
    for i in range(points.shape[0] - 1):
        x0, y0, t0 = points[i, 0], points[i, 1], times[i]
        x1, y1, t1 = points[i + 1, 0], points[i + 1, 1], times[i + 1]
        lo, hi = max(t0, obs[T_ON]), min(t1, obs[T_OFF])
        if lo > hi:
            inside = False
            continue
        span = t1 - t0
        a = lo
        while True:
            b = min(hi, next_turn(obs, a))
            fa = 0.0 if span <= 0.0 else (a - t0) / span
            fb = 0.0 if span <= 0.0 else (b - t0) / span
            ox0, oy0 = position(obs, a)
            ox1, oy1 = position(obs, b)
            s0, s1 = _inside_interval(x0 + fa * (x1 - x0) - ox0, y0 + fa * (y1 - y0) - oy0,
                                      x0 + fb * (x1 - x0) - ox1, y0 + fb * (y1 - y0) - oy1, r)
            if s0 <= s1:
                if not (inside and s0 == 0.0):
                    count += 1
                inside = s1 == 1.0
            else:
                inside = False
            if b >= hi:
                break
            a = b
        if hi < t1:
            inside = False
    return count


@nb.njit(cache=True)
def sense(table: np.ndarray, t: float, x: float, y: float, sensor_range: float) -> np.ndarray:
    """Obstacles present at time t whose disc comes within ``sensor_range`` of (x, y)."""
    out = np.zeros(table.shape[0], dtype=np.bool_)
    for j in range(table.shape[0]):
        if present(table[j], t):
            ox, oy = position(table[j], t)
            out[j] = norm(ox - x, oy - y) - table[j, RADIUS] <= sensor_range
    return out


@nb.njit(cache=True)
def swept_segment(obs: np.ndarray, t0: float, t1: float) -> tuple[float, float, float, float]:
    """The stretch of its track the obstacle's centre covers in [t0, t1], as a segment."""
    lo, hi = 2.0, -1.0  # fractions along A-B
    a = t0
    while True:
        b = min(t1, next_turn(obs, a))
        for t in (a, b):
            w = _cycle(obs, t) % 2.0
            f = w if w <= 1.0 else 2.0 - w
            lo, hi = min(lo, f), max(hi, f)
        if b >= t1:
            break
        a = b
    dx, dy = obs[BX] - obs[AX], obs[BY] - obs[AY]
    return obs[AX] + lo * dx, obs[AY] + lo * dy, obs[AX] + hi * dx, obs[AY] + hi * dy


@nb.njit(cache=True)
def capsule_cells(height: int, width: int, ax: float, ay: float, bx: float, by: float,
                  radius: float) -> np.ndarray:
    """Mask of the cells whose closed square comes within ``radius`` of segment a-b."""
    out = np.zeros((height, width), dtype=np.bool_)
    x_lo = max(0, int(math.floor(min(ax, bx) - radius)) - 1)
    x_hi = min(width - 1, int(math.floor(max(ax, bx) + radius)) + 1)
    y_lo = max(0, int(math.floor(min(ay, by) - radius)) - 1)
    y_hi = min(height - 1, int(math.floor(max(ay, by) + radius)) + 1)
    for cy in range(y_lo, y_hi + 1):
        for cx in range(x_lo, x_hi + 1):
            if segment_hits_square(ax, ay, bx, by, cx, cy):
                out[cy, cx] = True
                continue
            d = math.inf
            for px, py in ((ax, ay), (bx, by)):
                ex = max(cx - px, 0.0, px - (cx + 1))
                ey = max(cy - py, 0.0, py - (cy + 1))
                d = min(d, norm(ex, ey))
            for qx, qy in ((cx, cy), (cx + 1, cy), (cx, cy + 1), (cx + 1, cy + 1)):
                d = min(d, _origin_segment_distance(ax - qx, ay - qy, bx - qx, by - qy))
            out[cy, cx] = d < radius
    return out
