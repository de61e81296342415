"""What a robot did in a dynamic world (a ``Travel``), and how every planner is judged on it.

A travel is a polyline with a time at each vertex; between vertices the robot moves on a
straight line at constant speed (a repeated point is a wait). ``judge`` checks it and
measures it: length, collisions with blocked cells and with moving discs (exact, in time),
least clearance to any disc over time, and ``travel_f``: eqs 9-11 applied to the whole
travelled path, resampled every ``eval_spacing`` cells. That is *not* the paper's f of
Tables 3-4 (the local planner's objective between P and M, ``LocalTally``): over a whole
travel the length part f2 sums a goal distance at every sample and dominates it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pathbench.dynamic.local import LocalTally
from pathbench.dynamic.world import DynamicWorld, Obstacle
from pathbench.geometry import path_length
from pathbench.grid import Grid
from pathbench.kernels import dynamic_obstacles as kd
from pathbench.kernels.line_of_sight import segment_free
from pathbench.kernels.pio_eval import arrival_times, route_cost, threat

_END_TOLERANCE = 1e-9
_SPEED_TOLERANCE = 1e-6
COLLISION_TOLERANCE = 1e-9  # a pass closer than this inside a disc's edge is not a collision


@dataclass
class Travel:
    """The time-stamped path a robot actually travelled (``points[i]`` at ``times[i]``).

    ``reached`` says whether it got to the goal; ``replans`` counts re-planning calls,
    ``waits`` the sensing periods it stood still, ``replan_expansions`` the grid-search
    expansions of each re-plan (``expansions`` is their sum plus the first plan's);
    ``local`` tallies the local planner's solves (None for a planner that never re-plans).
    """

    points: np.ndarray
    times: np.ndarray
    reached: bool
    replans: int = 0
    waits: int = 0
    expansions: int = 0
    iterations: int = 0
    convergence: np.ndarray | None = None
    info: dict[str, Any] = field(default_factory=dict)
    local: LocalTally | None = None
    replan_expansions: list[int] = field(default_factory=list)


def timed(path: np.ndarray, speed: float, t0: float = 0.0) -> np.ndarray:
    """Vertex times of a path followed at constant ``speed`` from time ``t0``."""
    return arrival_times(np.ascontiguousarray(path, dtype=float), float(t0), float(speed))


@dataclass(frozen=True)
class Judgement:
    """The measures of one travel (see ``judge``)."""

    valid: bool
    reason: str
    length: float
    travel_time: float
    static_collisions: int
    dynamic_collisions: int
    min_clearance_dynamic: float
    travel_f: float
    travel_f1: float
    travel_f2: float

    @property
    def collisions(self) -> int:
        return self.static_collisions + self.dynamic_collisions


def resample(points: np.ndarray, times: np.ndarray,
             spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """The path cut into ceil(L / spacing) equal pieces of arc length, each point with the time
    the robot first gets there (so waits add no points)."""
    seg = np.hypot(*np.diff(points, axis=0).T)
    moving = np.flatnonzero(seg > 0.0)
    if len(moving) == 0:
        return points[:1].copy(), times[:1].copy()
    arc = np.concatenate([[0.0], np.cumsum(seg[moving])])
    n = max(1, math.ceil(arc[-1] / spacing - 1e-9))
    s = np.linspace(0.0, arc[-1], n + 1)
    i = np.clip(np.searchsorted(arc, s, side="left") - 1, 0, len(moving) - 1)
    frac = (s - arc[i]) / seg[moving][i]
    a, b = moving[i], moving[i] + 1
    pts = points[a] + frac[:, None] * (points[b] - points[a])
    ts = times[a] + frac * (times[b] - times[a])
    return pts, ts


def travel_f(world: DynamicWorld, points: np.ndarray, times: np.ndarray, goal: np.ndarray,
             use: np.ndarray | None = None) -> tuple[float, float, float]:
    """(f, f1, f2) of eqs 9-11 for a travelled path: resampled every ``world.eval_spacing``
    cells, each obstacle (all, or those with ``use``) where it is when the robot passes."""
    pts, ts = resample(points, times, world.eval_spacing)
    if use is None:
        use = np.ones(world.n_obstacles, dtype=bool)
    f1 = threat(pts, ts, world.table, use, world.threat_floor, world.eval_spacing)
    f2 = route_cost(pts, float(goal[0]), float(goal[1]))
    return world.f_weight * f1 + (1.0 - world.f_weight) * f2, f1, f2


def _check(world: DynamicWorld, travel: Travel, start: np.ndarray, goal: np.ndarray) -> str:
    """Why a travel is not a possible motion of the robot ('' when it is)."""
    p, t = travel.points, travel.times
    if p.ndim != 2 or p.shape[1] != 2 or len(p) == 0 or t.shape != (len(p),):
        return f"travel must be N x 2 points with N times, got {p.shape} and {t.shape}"
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(t))):
        return "travel has NaN or infinite points or times"
    if np.max(np.abs(p[0] - start)) > _END_TOLERANCE or t[0] != 0.0:
        return f"travel does not start at the start {tuple(start)} at time 0"
    if travel.reached and np.max(np.abs(p[-1] - goal)) > _END_TOLERANCE:
        return f"travel is marked as reaching the goal but ends at {tuple(p[-1])}"
    dt = np.diff(t)
    if np.any(dt < 0):
        return "travel times go backwards"
    seg = np.hypot(*np.diff(p, axis=0).T)
    if np.any(seg > world.robot_speed * dt * (1 + _SPEED_TOLERANCE) + 1e-12):
        i = int(np.argmax(seg - world.robot_speed * dt))
        return f"segment {i} is faster than the robot's speed {world.robot_speed:g}"
    return ""


def judge(world: DynamicWorld, travel: Travel, start: np.ndarray, goal: np.ndarray) -> Judgement:
    """Check a travel and measure it against every obstacle of the world (sensed or not)."""
    p = np.ascontiguousarray(travel.points, dtype=float)
    t = np.ascontiguousarray(travel.times, dtype=float)
    reason = _check(world, Travel(p, t, travel.reached), np.asarray(start, float),
                    np.asarray(goal, float))
    if reason:
        return Judgement(False, reason, math.inf, math.inf, 0, 0, math.nan, math.nan,
                         math.nan, math.nan)
    occ = world.grid.occupancy
    static = sum(not segment_free(occ, p[i, 0], p[i, 1], p[i + 1, 0], p[i + 1, 1])
                 for i in range(len(p) - 1)) if len(p) > 1 else int(
                     not segment_free(occ, p[0, 0], p[0, 1], p[0, 0], p[0, 1]))
    dynamic = sum(kd.collision_events(p, t, world.table[k], COLLISION_TOLERANCE)
                  for k in range(world.n_obstacles))
    use = np.ones(world.n_obstacles, dtype=bool)
    clear = kd.path_clearances(p, t, world.table, use) if len(p) > 1 else np.zeros((0, 0))
    min_clear = float(clear.min()) if clear.size else math.inf
    f, f1, f2 = travel_f(world, p, t, np.asarray(goal, float))
    reason = f"{static} travelled segment(s) cross blocked cells" if static else ""
    return Judgement(not static, reason, path_length(p), float(t[-1]), int(static), int(dynamic),
                     min_clear, float(f), float(f1), float(f2))


def warm_kernels() -> None:
    """Compile the kernels that following and judging a travel use (a tiny world)."""
    world = DynamicWorld(Grid(np.zeros((3, 3), dtype=bool), id="warmup"),
                         (Obstacle((1.5, 1.5), (1.5, 2.5), 0.5, speed=1.0),))
    path = np.array([[0.5, 0.5], [2.5, 2.5]])
    judge(world, Travel(path, timed(path, 1.0), True), path[0], path[-1])
    world.sensed(0.0, path[0])
