"""Sense, predict, re-plan, follow: the loop every re-planning navigator runs (Fig. 5).

A global planner's path (optionally B-spline smoothed) is followed at the robot's speed.
Every sensing period the robot looks around; whenever it sees an obstacle it did not know,
it predicts, exactly and in time, whether the rest of its path will come closer than
``trigger`` to any known obstacle. If so a *resolver* gives a new rest of the path:

* :func:`resolve_local` (the paper's step 4): P = the last path vertex before the predicted
  collision that lies outside every known obstacle's swept region by ``margin``, M = the
  first one after it; a local planner goes from P to M, the result is smoothed (kept when it
  scores no worse than the raw local path under the f travels are judged by), checked and
  spliced in. If it still collides the window is widened (``retries`` times); then a grid
  re-plan around the swept regions is tried, then one around where the obstacles are now;
* :func:`resolve_grid`: A* to the goal on the grid with the cells under the known obstacles
  blocked: where they are now (the classical baseline, re-planned every sensing period
  while a collision is predicted), or their whole swept regions (the hybrid's fallback).

A re-plan must keep ``clearance`` from every known obstacle up to where it rejoins the old
path (the grid baseline only avoids where they are now). When no resolver finds one, the
robot holds still while that is safe and tries again ``RETRY_AFTER`` later. Planning takes
no simulated time (its wall time is measured). A sensed obstacle's motion law is known
exactly (the paper's robot knows that its obstacle "only moves between point P and point M").
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pathbench.dynamic.local import LocalPlanner, LocalProblem, LocalResult, LocalTally
from pathbench.dynamic.navigation import StaticPlanner
from pathbench.dynamic.travel import Travel, timed, travel_f
from pathbench.dynamic.world import DynamicWorld
from pathbench.grid import Grid
from pathbench.kernels import dynamic_obstacles as kd
from pathbench.kernels.clearance import point_segment_distance
from pathbench.kernels.line_of_sight import first_bad_segment
from pathbench.smoothing import smooth_path

RETRY_AFTER = 1.0  # time units the robot holds still after every resolver failed


@dataclass(frozen=True)
class Settings:
    """How a navigator re-plans (shared by every pipeline, so variants differ only where named)."""

    global_planner: StaticPlanner  # the global stage (the hybrid's aco_improved)
    grid_planner: StaticPlanner    # the grid re-plans around known obstacles (A*)
    smooth: bool = True
    trigger: float = 0.5        # a predicted pass closer than this to a known disc re-plans
    clearance: float = 0.1      # a re-plan keeps at least this from every known disc
    margin: float = 0.5         # P and M lie this far outside the swept regions
    retries: int = 2            # widened windows before a grid re-plan
    window_growth: float = 3.0  # how far M moves on when a window is widened (cells)
    block_margin: float = 0.25  # a grid re-plan blocks the cells this close to an obstacle
    reach: float = 5.0          # the local planner sees the known discs this close to P-M


@dataclass
class Sim:
    """The state of one navigation: where the robot is, what is left of its path, what it knows."""

    world: DynamicWorld
    goal: np.ndarray
    rest: np.ndarray
    known: np.ndarray
    t: float = 0.0
    points: list[np.ndarray] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    replans: int = 0
    waits: int = 0
    expansions: int = 0
    replan_expansions: list[int] = field(default_factory=list)  # grid expansions per re-plan
    iterations: int = 0
    convergence: np.ndarray | None = None
    notes: dict[str, Any] = field(default_factory=lambda: {"local_f": [], "fallbacks": 0,
                                                           "failed_resolves": 0, "replan_log": []})
    local: LocalTally = field(default_factory=LocalTally)

    @property
    def position(self) -> np.ndarray:
        return self.rest[0]

    def rest_times(self, path: np.ndarray | None = None) -> np.ndarray:
        """Vertex times of ``path`` (default: the rest of the path) followed from now."""
        return timed(self.rest if path is None else path, self.world.robot_speed, self.t)

    def log_replan(self, kind: str, path: np.ndarray, window: np.ndarray | None = None) -> None:
        """Keep a re-plan for the record (``info.replan_log``, drawn by report/animate.py):
        when, how (``local`` between P and M, or ``grid``), its path and its window (P, M)."""
        entry: dict[str, Any] = {"t": round(self.t, 6), "kind": kind,
                                 "path": np.round(path, 4).tolist()}
        if window is not None:
            entry["window"] = np.round(window, 4).tolist()
        self.notes["replan_log"].append(entry)

    def record(self, point: np.ndarray, t: float) -> None:
        if not self.points or np.any(self.points[-1] != point) or self.times[-1] != t:
            self.points.append(np.array(point, dtype=float))
            self.times.append(float(t))

    def first_hit(self, path: np.ndarray, margin: float, after: float = -math.inf) -> int:
        """First segment of ``path`` (followed from now) ending after time ``after`` that comes
        closer than ``margin`` to a known obstacle, or -1."""
        p = np.ascontiguousarray(path)
        times = self.rest_times(p)
        i0 = max(0, int(np.searchsorted(times, after, side="right")) - 1)
        hit = int(kd.first_hit(p[i0:], times[i0:], self.world.table, self.known, margin)[0])
        return hit + i0 if hit >= 0 else -1

    def clear_until(self, path: np.ndarray, segments: int, margin: float) -> bool:
        """True when the first ``segments`` segments of ``path`` are statically free and keep
        ``margin`` from every known obstacle."""
        p = np.ascontiguousarray(path)
        if first_bad_segment(self.world.grid.occupancy, p[: segments + 1]) >= 0:
            return False
        hit = self.first_hit(p, margin)
        return hit < 0 or hit >= segments

    def swept(self, now_only: bool = False) -> list[tuple[int, np.ndarray, float]]:
        """(obstacle, segment its centre covers, radius) for every known obstacle, from now
        until the rest of the path's time (with slack) has passed, or only now."""
        length = float(np.sum(np.hypot(*np.diff(self.rest, axis=0).T)))
        t1 = self.t if now_only else self.t + 1.5 * length / self.world.robot_speed + 10.0
        return [(int(k), np.array(kd.swept_segment(self.world.table[k], self.t, t1)),
                 float(self.world.table[k, kd.RADIUS])) for k in np.flatnonzero(self.known)]


Resolution = tuple[np.ndarray, float]  # (new rest of the path, time up to which it is settled)
Resolver = Callable[[Sim, int, np.random.Generator], "Resolution | None"]


def _outside(point: np.ndarray, swept: list, margin: float) -> bool:
    return all(point_segment_distance(point[0], point[1], *seg) > r + margin for _, seg, r in swept)


def _window(sim: Sim, hit: int, margin: float) -> tuple[int, int]:
    """Indices (P, M) in the rest of the path around the predicted collision at segment ``hit``."""
    swept, rest = sim.swept(), sim.rest
    p = next((j for j in range(hit, -1, -1) if _outside(rest[j], swept, margin)), 0)
    m = next((j for j in range(hit + 1, len(rest)) if _outside(rest[j], swept, margin)),
             len(rest) - 1)
    return p, m


def _further(rest: np.ndarray, m: int, distance: float) -> int:
    """The first vertex at least ``distance`` further along the path than vertex m."""
    arc = np.cumsum(np.hypot(*np.diff(rest[m:], axis=0).T))
    return min(m + int(np.searchsorted(arc, distance)) + 1, len(rest) - 1)


def _segments_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> float:
    """Distance between segments a-b and c-d."""
    def cross(o: np.ndarray, p: np.ndarray, q: np.ndarray) -> float:
        return float((p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]))

    if cross(a, b, c) * cross(a, b, d) < 0 and cross(c, d, a) * cross(c, d, b) < 0:
        return 0.0
    return min(point_segment_distance(a[0], a[1], c[0], c[1], d[0], d[1]),
               point_segment_distance(b[0], b[1], c[0], c[1], d[0], d[1]),
               point_segment_distance(c[0], c[1], a[0], a[1], b[0], b[1]),
               point_segment_distance(d[0], d[1], a[0], a[1], b[0], b[1]))


def _relevant(sim: Sim, start: np.ndarray, goal: np.ndarray, reach: float) -> np.ndarray:
    """Known obstacles whose swept region comes within ``reach`` of the segment start-goal."""
    out = np.zeros_like(sim.known)
    for k, seg, r in sim.swept():
        out[k] = _segments_distance(start, goal, seg[:2], seg[2:]) <= reach + r
    return out


def local_score(problem: LocalProblem, path: np.ndarray) -> float:
    """The f travels are judged by (``travel.travel_f``) of a local path, for the problem's
    obstacles."""
    p = np.ascontiguousarray(path, dtype=float)
    times = timed(p, problem.world.robot_speed, problem.t0)
    known = np.ascontiguousarray(problem.known)
    return travel_f(problem.world, p, times, problem.goal, known)[0]


def _splice(sim: Sim, settings: Settings, problem: LocalProblem, res: LocalResult, p: int,
            m: int) -> Resolution | None:
    """The rest of the path with the local path (smoothed if that scores no worse) in place
    of vertices p..m, if it keeps the clearance from every known disc up to M; else None."""
    rest = sim.rest
    tries = [res.path]
    if settings.smooth:
        smoothed = smooth_path(sim.world.grid, res.path)
        if smoothed.smoothed:
            tries.append(smoothed.path)
    tries.sort(key=lambda path: local_score(problem, path))  # smoothed if no worse
    for local_path in tries:  # kept if safe up to M; later hits are re-planned next
        candidate = np.vstack([rest[:p], local_path, rest[m + 1:]])
        end = p + len(local_path) - 1
        if sim.clear_until(candidate, end, settings.clearance):
            return candidate, float(sim.rest_times(candidate)[end])
    return None


def resolve_local(local: LocalPlanner, settings: Settings) -> Resolver:
    """The paper's local re-planning between P and M, widened on failure, then grid re-plans."""

    def resolve(sim: Sim, hit: int, rng: np.random.Generator) -> Resolution | None:
        rest, times = sim.rest, sim.rest_times()
        p, m = _window(sim, hit, settings.margin)
        for attempt in range(settings.retries + 1):
            seen = _relevant(sim, rest[p], rest[m], settings.reach)
            problem = LocalProblem(sim.world, seen, rest[p].copy(), rest[m].copy(),
                                   float(times[p]), rest[p:m + 1].copy(), settings.clearance)
            res = local.solve_local(problem, rng)
            sim.iterations += res.iterations
            sim.notes["local_f"].append(float(res.f))
            if sim.convergence is None and res.convergence is not None:
                sim.convergence = res.convergence
            out = _splice(sim, settings, problem, res, p, m) if res.free else None
            sim.local.add(res, first_try=attempt == 0, used=out is not None)
            if out is not None:
                local_path = out[0][p:len(out[0]) - (len(rest) - m - 1)]
                sim.log_replan("local", local_path, np.array([rest[p], rest[m]]))
                return out
            if m == len(rest) - 1:
                break
            m = _further(rest, m, settings.window_growth)
        sim.notes["fallbacks"] += 1
        for now_only in (False, True):
            out = resolve_grid(settings, verify=True, now_only=now_only)(sim, hit, rng)
            if out is not None:
                return out
        return None

    return resolve


def blocked_by_obstacles(sim: Sim, margin: float, now_only: bool = False) -> np.ndarray:
    """Occupancy with every cell that comes within radius + margin of a known obstacle's
    swept segment (or of where it is now) blocked; the robot's and the goal's cells stay free."""
    occ = sim.world.grid.occupancy.copy()
    h, w = occ.shape
    for _, seg, r in sim.swept(now_only):
        occ |= kd.capsule_cells(h, w, *seg, r + margin)
    for point in (sim.position, sim.goal):
        occ[int(point[1]), int(point[0])] = False
    return occ


def resolve_grid(settings: Settings, verify: bool, now_only: bool) -> Resolver:
    """A* from the robot to the goal on the grid with the known obstacles blocked: the cells
    within ``block_margin`` of their swept regions, or (``now_only``) of where they are now;
    if that boxes the robot in, the cells they touch. With ``verify`` a path that comes
    closer than ``settings.clearance`` to a known obstacle is refused."""

    def resolve(sim: Sim, hit: int, rng: np.random.Generator) -> Resolution | None:
        for margin in dict.fromkeys((settings.block_margin, 0.0)):  # tighter if boxed in
            occ = blocked_by_obstacles(sim, margin, now_only)
            res = settings.grid_planner.plan(Grid(occ, id=f"{sim.world.grid.id}+obstacles"),
                                             sim.position, sim.goal)
            sim.expansions += res.expansions
            if res.success:
                break
        if not res.success:
            return None
        path = res.path
        if first_bad_segment(sim.world.grid.occupancy, np.ascontiguousarray(path)) >= 0:
            return None
        if verify and sim.first_hit(path, settings.clearance) >= 0:
            return None
        sim.log_replan("grid", path)
        # a path around where obstacles are now is looked at again next period
        return path, (-math.inf if now_only else math.inf)

    return resolve


def _advance(sim: Sim, distance: float) -> None:
    """Move the robot ``distance`` along the rest of its path, recording the vertices passed."""
    rest, speed = sim.rest, sim.world.robot_speed
    done, i = 0.0, 0
    while i + 1 < len(rest):
        seg = float(np.hypot(*(rest[i + 1] - rest[i])))
        if done + seg <= distance:
            done += seg
            i += 1
            sim.record(rest[i], sim.t + done / speed)
            continue
        point = rest[i] + (distance - done) / seg * (rest[i + 1] - rest[i])
        sim.rest = np.vstack([point, rest[i + 1:]])
        return
    sim.rest = rest[-1:]


def initial_path(world: DynamicWorld, start: np.ndarray, goal: np.ndarray,
                 settings: Settings) -> tuple[np.ndarray | None, dict[str, Any], int]:
    """The global stage: (path or None, info, expansions), smoothed when asked.

    Its random stream is the world's (``DynamicWorld.global_rng``), so every pipeline
    variant starts from the same static path in a trial."""
    planner = settings.global_planner
    res = planner.plan(world.grid, start, goal, rng=world.global_rng())
    info: dict[str, Any] = {"global_planner": planner.name, "global_status": res.status,
                            "global_length": float(res.length)}
    if not res.success:
        return None, info, res.expansions
    path = res.path
    if settings.smooth:
        smoothed = smooth_path(world.grid, path)
        info["global_smoothed"] = smoothed.smoothed
        if smoothed.smoothed:
            path = smoothed.path
    return path, info, res.expansions


def _hold(sim: Sim) -> bool:
    """Stand still for one sensing period if no known obstacle comes there meanwhile."""
    world = sim.world
    here = np.vstack([sim.position, sim.position])
    stay = np.array([sim.t, sim.t + world.dt])
    if kd.first_hit(here, stay, world.table, sim.known, 0.0)[0] >= 0:
        return False
    sim.record(sim.position, sim.t)
    sim.t += world.dt
    sim.record(sim.position, sim.t)
    sim.waits += 1
    return True


def run(world: DynamicWorld, start: np.ndarray, goal: np.ndarray, rng: np.random.Generator,
        settings: Settings, resolver: Resolver) -> Travel:
    """Navigate from start to goal: global path, then sense / predict / resolve / follow."""
    clock = time.perf_counter()
    path, info, expansions = initial_path(world, start, goal, settings)
    if path is None:
        return Travel(start.reshape(1, 2).copy(), np.zeros(1), False, expansions=expansions,
                      info=info)
    if world.n_obstacles == 0:  # nothing can ever be sensed: the path is followed as it is
        info["compute_s"] = time.perf_counter() - clock
        return Travel(path, timed(path, world.robot_speed), True, expansions=expansions, info=info,
                      local=LocalTally())
    sim = Sim(world, goal, path, np.zeros(world.n_obstacles, dtype=bool), expansions=expansions)
    sim.record(start, 0.0)
    look_again = math.inf  # when to predict again without a new sighting
    settled = -math.inf  # a look again ignores predicted hits before this time
    while len(sim.rest) > 1 and sim.t < world.max_time:
        seen = world.sensed(sim.t, sim.position) & ~sim.known
        if seen.any():
            sim.known |= seen
            settled = -math.inf
        if seen.any() or sim.t >= look_again:
            look_again = math.inf
            hit = sim.first_hit(sim.rest, settings.trigger, after=settled)
            if hit >= 0:
                sim.replans += 1
                before = sim.expansions
                out = resolver(sim, hit, rng)
                sim.replan_expansions.append(sim.expansions - before)
                if out is None:
                    sim.notes["failed_resolves"] += 1
                    look_again, settled = sim.t + RETRY_AFTER, -math.inf
                else:
                    sim.record(sim.position, sim.t)
                    sim.rest, settled = out
                    if settled < math.inf:  # the rest past the re-planned part may meet more
                        look_again = sim.t
        if sim.t < look_again < math.inf and _hold(sim):
            continue
        _advance(sim, world.robot_speed * world.dt)
        sim.t += world.dt
    reached = len(sim.rest) == 1
    if reached and np.any(sim.points[-1] != goal):
        sim.record(goal, sim.times[-1])
    info.update(sim.notes, compute_s=time.perf_counter() - clock, local_calls=sim.local.calls,
                anneal_worse=sim.local.anneal_worse, anneal_accepted=sim.local.anneal_accepted)
    return Travel(np.array(sim.points), np.array(sim.times), reached, replans=sim.replans,
                  waits=sim.waits, expansions=sim.expansions,
                  replan_expansions=sim.replan_expansions, iterations=sim.iterations,
                  convergence=sim.convergence, info=info, local=sim.local)
