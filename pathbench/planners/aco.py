"""Ant colony planners on the 8-connected grid: Ant System and the paper's improved A*-ACO.

Both run one implementation; ``aco_improved`` adds three switches (eq 1 seeding, eq 5
random selection, eqs 6-8 reward and penalty), and with all three off it is ``aco``,
step for step, in either pheromone mode. Kernels: ``pathbench.kernels.aco`` (walk),
``aco_pheromone`` (update), ``aco_loops`` and ``aco_shortcut`` (optional post-processing).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pathbench.errors import ParameterError
from pathbench.grid import Grid
from pathbench.kernels.aco import (
    EXHAUSTED,
    REACHED,
    STEP_LIMIT,
    heuristic_power,
    legal_moves,
    walk_colony,
)
from pathbench.kernels.aco_loops import remove_loops_colony
from pathbench.kernels.aco_pheromone import set_on_path, update_pheromone
from pathbench.kernels.aco_shortcut import string_pull
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.grid_search import cells_to_path, thread_workspace
from pathbench.planners.params import Param
from pathbench.planners.registry import make, register

# A safety net only: with the tabu list an ant enters each cell at most once and backs out
# of it at most once, so no walk takes more than 2 * free cells steps.
MAX_STEPS_PER_FREE_CELL = 4

ANT_SYSTEM_PARAMS = {
    "n_ants": Param(20, "ants per iteration, m (paper: 20)", low=1, high=10_000),
    "n_iterations": Param(30, "iterations, Nc (paper: 30)", low=1, high=100_000),
    "alpha": Param(1.0, "pheromone exponent in the transition rule, eq 5 (paper: 1)",
                   low=0.0, high=20.0),
    "beta": Param(12.0, "heuristic exponent, eta = 1 / d(next, goal), eq 5 (paper: 12)",
                  low=0.0, high=30.0),
    "rho": Param(0.2, "evaporation rate, eq 6 (paper: 0.2)", low=0.0, high=1.0),
    "Q": Param(10.0, "deposit intensity: Q / L per ant, eq 8 (paper: 10)", low=0.0, low_open=True),
    "C": Param(1.0, "initial pheromone on every edge, eq 1 (not given in the paper)",
               low=0.0, low_open=True),
    "stuck": Param("backtrack", "an ant with no allowed move steps back along its path, or dies",
                   choices=("backtrack", "die")),
    "shortcut": Param(False, "post-process the best path by line-of-sight string pulling "
                             "(any-angle result; off keeps the paper's comparison)"),
    "pheromone": Param("directed", "deposits on the edge in the ant's walking direction only, "
                                   "or on both directions (the paper does not say)",
                       choices=("directed", "undirected")),
    "loop_removal": Param(False, "not in the paper: cut loops closed by one move out of each "
                                 "arrived ant's path before its length counts and it deposits"),
}

IMPROVEMENT_PARAMS = {
    "seed_pheromone": Param(True, "start edges on sync_bidir_astar's path R at k * C (eq 1)"),
    "k": Param(100.0, "pheromone factor on R, eq 1 (k > 1; not given in the paper)",
               low=1.0, high=1000.0, low_open=True),
    "random_selection": Param(True, "with probability q1 move to a uniformly random allowed "
                                    "cell (eq 5)"),
    "q1": Param(0.01, "probability of the random move, eq 5 (not given in the paper)",
                low=0.0, high=1.0),
    "reward_penalty": Param(True, "+b on the iteration-best path, -b on the worst, with tau "
                                  "clipped to [tau_min, tau_max] (eqs 6-7)"),
    "a": Param(1.0, "weight of b = a (cos(pi t / Nc) + 1) / 2 * Q / L, eq 7 (not given)",
               low=0.0),
    "tau_min": Param(0.001, "lower pheromone bound with reward_penalty", low=0.0, low_open=True),
    "tau_max": Param(1000.0, "upper pheromone bound with reward_penalty", low=0.0, low_open=True),
}

# What aco_improved's extra parameters mean for plain aco: every improvement off.
_ANT_SYSTEM = {name: p.default for name, p in IMPROVEMENT_PARAMS.items()} | {
    "seed_pheromone": False, "random_selection": False, "reward_penalty": False}


class ColonyWorkspace:
    """The per-cell arrays of the ant colony on one grid, reused from trial to trial (one
    per grid and thread, as ``grid_search.SearchWorkspace``): the legal move masks and the
    free cell count (the grid's own), buffers for tau and eta^beta (refilled by each
    trial), the tabu lists (``visited``, reused by raising ``tabu``: see
    ``kernels.aco.walk_colony``), loop removal's scratch and the ants' path rows."""

    def __init__(self, grid: Grid) -> None:
        self.grid = grid
        occ = grid.occupancy
        n = occ.size
        self.mask = legal_moves(occ)
        self.n_free = int(np.count_nonzero(~occ))
        self.tau = np.empty((n, 8))
        self.eta_beta = np.empty(n)
        self.visited = np.zeros(n, np.int64)
        self.tabu = 0
        self.position = np.full(n, -1, np.int64)
        self._paths = np.empty((0, self.n_free), np.int64)

    def paths(self, n_ants: int) -> np.ndarray:
        """Room for ``n_ants`` paths of up to every free cell (kept for the next trial)."""
        if self._paths.shape[0] < n_ants:
            self._paths = np.empty((n_ants, self.n_free), np.int64)
        return self._paths[:n_ants]


def _cells(path: np.ndarray) -> tuple[tuple[int, int], ...]:
    """The chain of cells a grid planner's polyline visits (start and goal points included)."""
    cells = [tuple(int(v) for v in np.floor(p)) for p in path]
    return tuple(c for i, c in enumerate(cells) if i == 0 or c != cells[i - 1])


def _seed(tau: np.ndarray, grid: Grid, start: np.ndarray, goal: np.ndarray, value: float,
          directed: bool, info: dict[str, Any]) -> bool:
    """Eq 1: set the edges of sync_bidir_astar's path R to ``value`` (k C), in R's direction
    only when ``directed``; record the search in ``info``. False when it found no path (its
    A* fallback is complete: none exists)."""
    res = make("sync_bidir_astar").plan(grid, start, goal)
    info.update(seed_fallback=res.info.get("fallback"), seed_expansions=res.expansions,
                seed_length=res.length)
    if not res.success:
        info["reason"] = "no path: sync_bidir_astar (with its A* fallback) found none"
        return False
    w = grid.width
    r = np.array([y * w + x for x, y in _cells(res.path)], dtype=np.int64)
    set_on_path(tau, r, len(r), value, w, directed)
    return True


def _reward_penalty(a: float, q: float, t: int, n_iter: int, best: float,
                    worst: float) -> tuple[float, float]:
    """Eq 7 as read here: b = a (cos(pi t / Nc) + 1) / 2 * Q / L for the iteration-best
    (L_b) and -worst (L_w) paths; no penalty when the worst is no longer than the best."""
    fade = a * (math.cos(math.pi * t / n_iter) + 1.0) / 2.0 * q
    return (fade / best if best > 0 else 0.0), (fade / worst if worst > best else 0.0)


class _AntColony(Planner):
    """The shared ant colony; subclasses choose which parameters exist (see ``aco_improved``)."""

    stochastic = True
    movement = "octile"

    def _settings(self) -> dict[str, Any]:
        return _ANT_SYSTEM | dict(self.params)

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator) -> PlanResult:
        p = self._settings()
        occ, w = grid.occupancy, grid.width
        (sx, sy), (gx, gy) = grid.cell_of(start), grid.cell_of(goal)
        n_iter = p["n_iterations"]
        info: dict[str, Any] = {"seed_fallback": None, "seed_expansions": 0}
        directed = p["pheromone"] == "directed"
        ws = thread_workspace(grid, ColonyWorkspace)
        tau = ws.tau
        tau.fill(p["C"])
        if p["seed_pheromone"] and not _seed(tau, grid, start, goal, p["k"] * p["C"],
                                             directed, info):
            return PlanResult.failure(expansions=info["seed_expansions"], **info)

        eta_beta = heuristic_power(occ, gx, gy, p["beta"], ws.eta_beta)
        mask, n_free = ws.mask, ws.n_free
        paths = ws.paths(p["n_ants"])
        q1 = p["q1"] if p["random_selection"] else 0.0
        backtrack = p["stuck"] == "backtrack"
        # grid lengths run between cell centres; the reported path adds the two end pieces
        ends = (math.dist(start, grid.centre((sx, sy))) + math.dist(goal, grid.centre((gx, gy))))

        best_len, best_cells, best_iter = math.inf, np.zeros(0, np.int64), 0
        convergence = np.full(n_iter, math.inf)
        stuck_events = stuck_ants = dead_ants = step_limit_ants = steps = 0
        all_dead: list[int] = []
        t = 0
        for t in range(1, n_iter + 1):
            outcome, n_cells, lengths, stuck, n_steps = walk_colony(
                mask, w, tau, eta_beta, p["alpha"], q1, backtrack, sy * w + sx, gy * w + gx,
                MAX_STEPS_PER_FREE_CELL * n_free, int(rng.integers(2**32)), paths, ws.visited,
                ws.tabu)
            ws.tabu += len(paths)
            if p["loop_removal"]:
                remove_loops_colony(mask, w, paths, n_cells, lengths, ws.position)
            steps += int(n_steps)
            stuck_events += int(stuck.sum())
            stuck_ants += int(np.count_nonzero(stuck))
            dead_ants += int(np.count_nonzero(outcome != REACHED))
            step_limit_ants += int(np.count_nonzero(outcome == STEP_LIMIT))
            reached = np.flatnonzero(outcome == REACHED)
            if len(reached) == 0:
                all_dead.append(t)
            if np.any(outcome == EXHAUSTED):  # a back-tracking ant searched the whole component
                info["reason"] = "no path: the goal is not reachable from the start"
                break
            best = worst = -1
            b_best = b_worst = 0.0
            if len(reached):
                best = int(reached[np.argmin(lengths[reached])])
                worst = int(reached[np.argmax(lengths[reached])])
                if lengths[best] < best_len - 1e-9:
                    best_len, best_iter = float(lengths[best]), t
                    best_cells = paths[best, :n_cells[best]].copy()
                if p["reward_penalty"]:
                    b_best, b_worst = _reward_penalty(p["a"], p["Q"], t, n_iter,
                                                      lengths[best], lengths[worst])
            convergence[t - 1] = best_len + ends
            update_pheromone(tau, paths, n_cells, lengths, p["rho"], p["Q"], w, directed,
                             best if b_best else -1, b_best, worst if b_worst else -1, b_worst,
                             p["reward_penalty"], p["tau_min"], p["tau_max"])

        info.update(best_iteration=best_iter, stuck_events=stuck_events, stuck_ants=stuck_ants,
                    dead_ants=dead_ants, step_limit_ants=step_limit_ants,
                    all_dead_iterations=all_dead, ant_steps=steps)
        if len(best_cells) == 0:
            info.setdefault("reason", "no ant reached the goal")
            res = PlanResult.failure(expansions=steps, iterations=t, **info)
            res.convergence = convergence[:t]
            return res
        cells = np.column_stack([best_cells % w, best_cells // w])
        path = cells_to_path(cells, start, goal)
        if p["shortcut"]:
            path = path[string_pull(occ, path[:, 0].copy(), path[:, 1].copy())]
            info["movement"] = "any_angle"
        return PlanResult(True, path, expansions=steps, iterations=t,
                          convergence=convergence[:t], info=info)


@register("aco")
class AntSystem(_AntColony):
    """Ant System (Dorigo, Maniezzo & Colorni 1996) on the 8-connected grid, the paper's
    "traditional ACO" (Sun & Wang 2021, section 2.3).

    Moves go between cell centres, diagonals only between free side cells. Each of
    ``n_iterations`` iterations walks ``n_ants`` ants from the start cell; an ant keeps a
    tabu list (the cells it has visited) and moves by roulette over tau^alpha * eta^beta,
    eta = 1 / d(next, goal) (Euclidean distance between cell centres; 1 / 0.5 at the goal
    cell itself). Then tau <- (1 - rho) tau + sum_k Q / L_k on the edges of every ant's
    path (L_k: its length between cell centres; eqs 6, 8 without b).

    Pheromone is a (H * W) x 8 array indexed by (cell, direction); every edge starts at C.
    The paper does not say whether an edge's pheromone has a direction, and the two
    readings differ a lot. ``pheromone="directed"`` (default; Ant System's usual reading
    for a walk on a graph) deposits on the edge in the direction the ant walked it, so a
    trail leads from the start to the goal. ``"undirected"`` writes both directions: a
    trail then also leads back towards the start, and an ant that meets another ant's
    trail is drawn along it both ways alike (docs/aco.md has the numbers).

    ``loop_removal`` (off by default; not in the paper): each arrived ant's path is cut
    short wherever it passes a cell one legal move away from an earlier cell of the path
    (``kernels/aco_loops.py``), right after the walk: the cut path is the one whose length
    is compared and which deposits. The walk itself (steps, stuck events) is unchanged.

    Stuck ants (no allowed move): ``stuck="backtrack"`` (default) steps back along the
    ant's path, the dead end staying tabu; ``"die"`` drops the ant, which deposits
    nothing. Back-tracking is the default because it makes every ant reach the goal when
    it is reachable (the walk is then a randomised depth-first search), so the planner
    never fails where A* succeeds; with ``"die"`` and beta = 12, goal-greedy ants die in
    dead-end pockets and on mazes whole iterations die. A back-tracking ant that ends up
    stuck at the start proves the goal unreachable, and the run stops there. Each ant
    also stops after 4 x (free cells) steps, a bound a correct walk never reaches.

    Randomness: each iteration draws a 32-bit seed from ``rng`` and the walk kernel seeds
    numba's own generator with it on entry, so the result depends on ``rng`` alone.

    The result: the best path over the run (cell centres between the exact start and
    goal; ``shortcut`` string-pulls it by line of sight, and ``info["movement"]`` becomes
    ``any_angle``), ``convergence`` (best length after each iteration), ``iterations``,
    ``expansions`` (ant steps, back-tracking included) and ``info``: ``best_iteration``
    (1-based, when the final best length was first found), ``stuck_events``,
    ``stuck_ants`` (ants stuck at least once), ``dead_ants``, ``step_limit_ants``,
    ``all_dead_iterations`` (those in which no ant reached the goal), ``ant_steps``.
    """

    param_spec = ANT_SYSTEM_PARAMS


@register("aco_improved")
class ImprovedAntColony(_AntColony):
    """The paper's improved A*-ACO (Sun & Wang 2021, eqs 1 and 5-8), on ``aco``'s walk.

    Three switches, each usable alone (all off gives ``aco`` exactly, seed for seed):

    * ``seed_pheromone`` (eq 1): every edge starts at C, the edges of the path R found by
      ``sync_bidir_astar`` (which falls back to A* when its pruned searches fail to meet:
      ``info["seed_fallback"]``) at k * C.
    * ``random_selection`` (eq 5): each step draws q0 ~ U(0, 1); if q0 <= q1 the ant takes
      a uniformly random allowed move, otherwise the roulette.
    * ``reward_penalty`` (eqs 6-7): after the deposit, b = a (cos(pi t / Nc) + 1) / 2 * Q / L
      is added on the edges of the iteration-best path (L = L_b) and subtracted on the
      iteration-worst one (L = L_w), t = 1..Nc the iteration; this reads the garbled
      printed eq 7 as a reward that fades from full strength to 0 at t = Nc. Ties: no
      penalty when the worst is as short as the best. Then tau is clipped to
      [tau_min, tau_max] so the penalty cannot make it negative.

    The paper does not give C, k, q1, a or the tau bounds. k, q1 and a were found by a
    grid search (``benchmarks/aco_tuning.py``) on a tuning set of generated maps of the
    paper's sizes and obstacle density, seeds 9000-9005, kept apart from every map used to
    report results, with directed pheromone (docs/aco.md has the tables):

    * k = 100, q1 = 0.01, a = 1: the lowest mean length over the octile optimum on the
      tuning set, both on the search's seeds 0-4 and on fresh seeds 5-14 (0.16 %). The
      whole plateau k >= 50, q1 <= 0.02 is within 0.2 % of it; k <= 20 or q1 >= 0.05 is
      worse.
    * C = 1: plain ACO hardly depends on it.
    * tau_min = 0.001 and tau_max = 1000 are guards. tau_min is below 0.8^30 C, the
      floor evaporation reaches in 30 iterations; tau_max is above k C and above the
      steady state of an edge every ant uses.
    """

    param_spec = ANT_SYSTEM_PARAMS | IMPROVEMENT_PARAMS

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        lo, hi = self.params["tau_min"], self.params["tau_max"]
        if not lo < hi:
            raise ParameterError(f"planner {self.name!r}: tau_min = {lo!r} must be below "
                                 f"tau_max = {hi!r}")
