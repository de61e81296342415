"""One iteration of ant walks on the 8-connected grid (numba): the transition rule, eq 5.

Cells are indexed ``c = y * W + x``. Pheromone ``tau`` is a (H * W) x 8 array: ``tau[c, d]``
is the edge from cell c in direction d (``octile.DX/DY``), what an ant at c reads for that
step (with undirected pheromone the planners keep the two halves of an edge equal).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.octile import DX, DY, move_allowed

# Per-ant outcome codes returned by ``walk_colony``.
WALKING = -1     # (internal) still on its way
REACHED = 0      # the ant reached the goal
DIED_STUCK = 1   # stuck with stuck = "die"
EXHAUSTED = 2    # back-tracked to the start and found no way out: the goal is unreachable
STEP_LIMIT = 3   # ran out of steps (a safety net; tabu bounds a walk by 2 * free cells)


@nb.njit(cache=True)
def heuristic_power(occ: np.ndarray, gx: int, gy: int, beta: float,
                    out: np.ndarray) -> np.ndarray:
    """eta^beta per cell written to ``out`` (flat, H * W) and returned, eta = 1 / d with d
    the Euclidean distance between the cell's centre and the goal cell's centre. d is
    floored at 0.5, so the goal cell itself has eta = 2, more than any other cell (d >= 1
    there)."""
    h, w = occ.shape
    for y in range(h):
        for x in range(w):
            d = max(math.hypot(x - gx, y - gy), 0.5)
            out[y * w + x] = d ** -beta
    return out


@nb.njit(cache=True)
def legal_moves(occ: np.ndarray) -> np.ndarray:
    """Per cell (flat, H * W), a bit mask of its legal moves: bit d set when the step in
    direction d obeys the no-corner-cutting rule (``octile.move_allowed``)."""
    h, w = occ.shape
    mask = np.zeros(h * w, np.uint8)
    for y in range(h):
        for x in range(w):
            if not occ[y, x]:
                for d in range(8):
                    if move_allowed(occ, x, y, DX[d], DY[d]):
                        mask[y * w + x] |= 1 << d
    return mask


@nb.njit(cache=True, inline="always")
def _roulette(weight: np.ndarray, n: int, total: float, u: float) -> int:
    """Index in [0, n) drawn with probability weight[i] / total (uniform if all weights are 0)."""
    if not total > 0.0:
        return min(int(u * n), n - 1)
    target = u * total
    acc = 0.0
    for i in range(n):
        acc += weight[i]
        if acc > target:
            return i
    return n - 1


@nb.njit(cache=True)
def walk_colony(mask: np.ndarray, w: int, tau: np.ndarray, eta_beta: np.ndarray,
                alpha: float, q1: float, backtrack: bool, start: int, goal: int,
                max_steps: int, seed: int, paths: np.ndarray, visited: np.ndarray, tabu: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Walk ``paths.shape[0]`` ants from cell ``start`` towards cell ``goal``, one after another.

    Each step an ant looks at its allowed moves (legal by ``mask``, from ``legal_moves``,
    into a cell it has not visited: the tabu list). With probability ``q1`` it takes one
    of them uniformly (eq 5, q0 <= q1; with ``q1`` = 0 no q0 is drawn at all), otherwise
    it draws one by roulette over tau^alpha * eta^beta (eq 5, Ant System). An ant with no
    allowed move is stuck: with ``backtrack`` it steps back to the previous cell of its
    path (the dead end stays tabu), otherwise it dies. Every ant stops after ``max_steps``.

    The tabu lists live in ``visited`` (one int64 per cell, every entry <= ``tabu``):
    ``visited[c] == tabu + k + 1`` means cell c is on ant k's list, so the caller reuses
    the array by raising ``tabu`` by the number of ants after each call, never clearing it.

    Random numbers come from numba's generator, seeded here from ``seed``: the walk is a
    pure function of its arguments. Writes ant k's path (cell indices, start first) to
    ``paths[k, :n_cells[k]]``. Returns (outcome code per ant, n_cells (0 unless the ant
    reached the goal), grid length of each path (inf unless reached), stuck events per
    ant, total steps taken, back-tracking steps included).
    """
    np.random.seed(seed)
    n_ants = paths.shape[0]
    offset = DY * w + DX
    outcome = np.empty(n_ants, np.int64)
    n_cells = np.zeros(n_ants, np.int64)
    lengths = np.full(n_ants, np.inf)
    stuck = np.zeros(n_ants, np.int64)
    moves = np.empty(8, np.int64)
    weight = np.empty(8)
    steps = 0
    for ant in range(n_ants):
        cur = start
        mine = tabu + ant + 1  # visited[c] == mine: c is on this ant's tabu list
        visited[cur] = mine
        paths[ant, 0] = cur
        top = 1
        state = REACHED if cur == goal else WALKING
        for _ in range(max_steps):
            if state != WALKING:
                break
            steps += 1
            n = 0
            total = 0.0
            for d in range(8):
                if mask[cur] >> d & 1:
                    nxt = cur + offset[d]
                    if visited[nxt] != mine:
                        t = tau[cur, d] if alpha == 1.0 else tau[cur, d] ** alpha
                        moves[n] = d
                        weight[n] = t * eta_beta[nxt]
                        total += weight[n]
                        n += 1
            if n == 0:
                stuck[ant] += 1
                if not backtrack:
                    state = DIED_STUCK
                elif top == 1:
                    state = EXHAUSTED
                else:
                    top -= 1
                    cur = paths[ant, top - 1]
                continue
            if q1 > 0.0 and np.random.random() <= q1:
                i = min(int(np.random.random() * n), n - 1)
            else:
                i = _roulette(weight, n, total, np.random.random())
            cur += offset[moves[i]]
            visited[cur] = mine
            paths[ant, top] = cur
            top += 1
            if cur == goal:
                state = REACHED
        outcome[ant] = STEP_LIMIT if state == WALKING else state
        if state == REACHED:
            n_cells[ant] = top
            lengths[ant] = grid_length(paths[ant], top, w)
    return outcome, n_cells, lengths, stuck, steps


@nb.njit(cache=True)
def grid_length(path: np.ndarray, n: int, w: int) -> float:
    """Length of the chain of cells ``path[:n]`` (each step 1 or sqrt(2))."""
    total = 0.0
    for i in range(1, n):
        a, b = path[i - 1], path[i]
        total += math.sqrt(2.0) if (a % w != b % w and a // w != b // w) else 1.0
    return total
