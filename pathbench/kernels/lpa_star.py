"""Lifelong Planning A* (Koenig, Likhachev & Furcy 2004) on the 8-connected grid (numba).

The search runs on ``octile.padded`` occupancy (flattened, ``blocked``), from a *root*
(rhs = 0; the goal) towards a *target* (the robot's cell), the way D* Lite (Koenig &
Likhachev 2002) uses it. Moves are A*'s: 8-connected, a diagonal needs both side cells free,
so every edge touching a blocked cell, or passing a blocked cell's corner, costs infinity.

State per padded cell, in ``val`` (4 x n): g, rhs, and the key the cell is queued with;
``inq`` says whether it is in the queue. Every finite g and rhs is a + b sqrt(2) for whole
numbers of straight (a) and diagonal (b) moves, kept in ``cnt`` (4 x n: a and b of g, of
rhs), and each float is computed from its counts the one same way (``length``): equal
distances are bitwise equal, and two distinct ones below L differ by at least 1 / (2 L)
(|p - q sqrt(2)| = |p^2 - 2 q^2| / (|p| + |q| sqrt(2)) for integers), far beyond rounding:
no key comparison (and no termination test) depends on the order floats were summed in.
Summed floats did: a top key one ulp above the target's stopped a repair early with a wrong
g (the property test in tests/test_incremental.py found it). The queue is ``heap.py``'s
binary heap with lazy deletion: an entry whose cell is no longer queued with that key is
stale and dropped at the top. Keys are the paper's
``k(s) = [min(g, rhs) + h(s, target) + km; min(g, rhs)]`` with the octile distance as h;
``km`` is D* Lite's key modifier, also counted (``kma`` straight, ``kmb`` diagonal moves;
0 for LPA*).

``compute_shortest_path`` is Fig. 4 of the D* Lite paper (the optimised rhs updates, an
outdated key re-inserted), ``update_cells`` makes the vertices around cells whose
occupancy changed consistent with it again (rhs recomputed from their successors),
``rekey`` re-queues every queued cell under new keys (LPA*'s answer to a moved target).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.heap import heap_grow, heap_pop, heap_push
from pathbench.kernels.octile import COST, DX, DY, SQRT2

G, RHS, K1, K2 = 0, 1, 2, 3  # rows of val
GA, GB, RA, RB = 0, 1, 2, 3  # rows of cnt: straight and diagonal moves of g, of rhs
INF = math.inf


@nb.njit(cache=True, inline="always")
def length(a: int, b: int) -> float:
    """a straight and b diagonal moves, computed one way (see the module docstring)."""
    return a + b * SQRT2


@nb.njit(cache=True, inline="always")
def octile_counts(wp: int, u: int, v: int) -> tuple[int, int]:
    """The octile distance between padded cells u and v as (straight, diagonal) moves."""
    dx = abs(u % wp - v % wp)
    dy = abs(u // wp - v // wp)
    return max(dx, dy) - min(dx, dy), min(dx, dy)


@nb.njit(cache=True, inline="always")
def _cost(blocked: np.ndarray, wp: int, u: int, d: int) -> float:
    """Cost of move d from padded cell u (A*'s rule; infinite when not allowed)."""
    if blocked[u] or blocked[u + DY[d] * wp + DX[d]]:
        return INF
    if d >= 4 and (blocked[u + DX[d]] or blocked[u + DY[d] * wp]):
        return INF
    return COST[d]


@nb.njit(cache=True, inline="always")
def _before(a1: float, a2: float, b1: float, b2: float) -> bool:
    return a1 < b1 or (a1 == b1 and a2 < b2)


@nb.njit(cache=True, inline="always")
def _key(val: np.ndarray, cnt: np.ndarray, u: int, wp: int, target: int, kma: int,
         kmb: int) -> tuple[float, float]:
    """[min(g, rhs) + h(u, target) + km; min(g, rhs)] (inf, inf when both are inf)."""
    row = G if val[G, u] <= val[RHS, u] else RHS
    m = val[row, u]
    if m == INF:
        return INF, INF
    ha, hb = octile_counts(wp, u, target)
    return length(cnt[2 * row, u] + ha + kma, cnt[2 * row + 1, u] + hb + kmb), m


@nb.njit(cache=True, inline="always")
def _queue(val: np.ndarray, cnt: np.ndarray, inq: np.ndarray, k1: np.ndarray, k2: np.ndarray,
           items: np.ndarray, size: int, u: int, wp: int, target: int, kma: int,
           kmb: int) -> int:
    """UpdateVertex's queue part: u queued under its key if locally inconsistent, else not."""
    if val[G, u] == val[RHS, u]:
        inq[u] = False
        return size
    a, b = _key(val, cnt, u, wp, target, kma, kmb)
    if inq[u] and val[K1, u] == a and val[K2, u] == b:
        return size
    inq[u] = True
    val[K1, u], val[K2, u] = a, b
    return heap_push(k1, k2, items, size, a, b, u)


@nb.njit(cache=True, inline="always")
def _set_rhs(val: np.ndarray, cnt: np.ndarray, v: int, a: int, b: int) -> None:
    cnt[RA, v], cnt[RB, v] = a, b
    val[RHS, v] = length(a, b)


@nb.njit(cache=True, inline="always")
def _through(cnt: np.ndarray, u: int, d: int) -> tuple[int, int]:
    """Counts of g(u) plus move d."""
    return cnt[GA, u] + (d < 4), cnt[GB, u] + (d >= 4)


@nb.njit(cache=True, inline="always")
def _recompute_rhs(blocked: np.ndarray, val: np.ndarray, cnt: np.ndarray, wp: int,
                   v: int) -> None:
    """rhs(v) = min over successors s of c(v, s) + g(s)."""
    best, ba, bb = INF, 0, 0
    for d in range(8):
        s = v + DY[d] * wp + DX[d]
        if _cost(blocked, wp, v, d) < INF and val[G, s] < INF:
            a, b = _through(cnt, s, d)
            f = length(a, b)
            if f < best:
                best, ba, bb = f, a, b
    val[RHS, v] = best
    cnt[RA, v], cnt[RB, v] = ba, bb


@nb.njit(cache=True)
def _drop_stale(val: np.ndarray, inq: np.ndarray, k1: np.ndarray, k2: np.ndarray,
                items: np.ndarray, size: int) -> int:
    while size > 0:
        u = items[0]
        if inq[u] and val[K1, u] == k1[0] and val[K2, u] == k2[0]:
            break
        _, _, size = heap_pop(k1, k2, items, size)
    return size


@nb.njit(cache=True)
def reset(blocked: np.ndarray, wp: int, val: np.ndarray, cnt: np.ndarray, inq: np.ndarray,
          k1: np.ndarray, k2: np.ndarray, items: np.ndarray, root: int, target: int) -> int:
    """Initialize: g = rhs = inf, rhs(root) = 0, the queue holds the root. Returns its size."""
    val[G, :] = INF
    val[RHS, :] = INF
    cnt[:, :] = 0
    inq[:] = False
    _set_rhs(val, cnt, root, 0, 0)
    return _queue(val, cnt, inq, k1, k2, items, 0, root, wp, target, 0, 0)


@nb.njit(cache=True)
def compute_shortest_path(blocked: np.ndarray, wp: int, val: np.ndarray, cnt: np.ndarray,
                          inq: np.ndarray, k1: np.ndarray, k2: np.ndarray, items: np.ndarray,
                          size: int, root: int, target: int, kma: int,
                          kmb: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int]:
    """Expand until the target is consistent and no queued key is below its key.

    Returns the (possibly grown) heap arrays, its size and the number of expansions (cells
    made consistent or underconsistent; a re-queued outdated key is not one).
    """
    expansions = 0
    while True:
        size = _drop_stale(val, inq, k1, k2, items, size)
        t1, t2 = _key(val, cnt, target, wp, target, kma, kmb)
        top1, top2 = (k1[0], k2[0]) if size > 0 else (INF, INF)
        if not (_before(top1, top2, t1, t2) or val[RHS, target] != val[G, target]):
            break
        if size + 9 > k1.shape[0]:
            k1, k2, items = heap_grow(k1, k2, items)
        u, _, size = heap_pop(k1, k2, items, size)
        inq[u] = False
        new1, new2 = _key(val, cnt, u, wp, target, kma, kmb)
        if _before(top1, top2, new1, new2):  # queued before km grew: re-queue, not an expansion
            size = _queue(val, cnt, inq, k1, k2, items, size, u, wp, target, kma, kmb)
            continue
        expansions += 1
        if val[G, u] > val[RHS, u]:  # overconsistent: settle it, offer it to its neighbours
            val[G, u] = val[RHS, u]
            cnt[GA, u], cnt[GB, u] = cnt[RA, u], cnt[RB, u]
            for d in range(8):
                v = u + DY[d] * wp + DX[d]
                if v != root and _cost(blocked, wp, u, d) < INF:
                    a, b = _through(cnt, u, d)
                    if length(a, b) < val[RHS, v]:
                        _set_rhs(val, cnt, v, a, b)
                        size = _queue(val, cnt, inq, k1, k2, items, size, v, wp, target, kma,
                                      kmb)
        else:  # underconsistent: raise it, and every neighbour whose rhs came through it
            old = val[G, u]
            val[G, u] = INF
            for d in range(8):
                v = u + DY[d] * wp + DX[d]
                if v != root and _cost(blocked, wp, u, d) < INF:
                    a, b = cnt[GA, u] + (d < 4), cnt[GB, u] + (d >= 4)
                    if old < INF and cnt[RA, v] == a and cnt[RB, v] == b:
                        _recompute_rhs(blocked, val, cnt, wp, v)
                        size = _queue(val, cnt, inq, k1, k2, items, size, v, wp, target, kma,
                                      kmb)
            size = _queue(val, cnt, inq, k1, k2, items, size, u, wp, target, kma, kmb)
    return k1, k2, items, size, expansions


@nb.njit(cache=True)
def update_cells(blocked: np.ndarray, wp: int, val: np.ndarray, cnt: np.ndarray,
                 inq: np.ndarray, k1: np.ndarray, k2: np.ndarray, items: np.ndarray, size: int,
                 cells: np.ndarray, root: int, target: int, kma: int,
                 kmb: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """After the occupancy of padded ``cells`` changed in ``blocked``: recompute rhs of each
    cell and its 8 neighbours (every edge whose cost changed touches those), re-queue them."""
    for c in cells:
        if size + 9 > k1.shape[0]:
            k1, k2, items = heap_grow(k1, k2, items)
        for d in range(-1, 8):
            v = c if d < 0 else c + DY[d] * wp + DX[d]
            if v != root:
                _recompute_rhs(blocked, val, cnt, wp, v)
            size = _queue(val, cnt, inq, k1, k2, items, size, v, wp, target, kma, kmb)
    return k1, k2, items, size


@nb.njit(cache=True)
def rekey(val: np.ndarray, cnt: np.ndarray, inq: np.ndarray, k1: np.ndarray, k2: np.ndarray,
          items: np.ndarray, size: int, wp: int, target: int, kma: int, kmb: int) -> int:
    """Re-queue every queued cell once under its key for ``target`` and km (drops stale
    entries). Returns the new size; the arrays are reused."""
    cells = np.empty(size, np.int64)
    n = 0
    for i in range(size):
        u = items[i]
        if inq[u]:
            inq[u] = False
            cells[n] = u
            n += 1
    size = 0
    for i in range(n):
        size = _queue(val, cnt, inq, k1, k2, items, size, cells[i], wp, target, kma, kmb)
    return size


@nb.njit(cache=True)
def extract_path(blocked: np.ndarray, wp: int, val: np.ndarray, root: int,
                 target: int) -> np.ndarray:
    """Map cells (k x 2: x, y) from the target to the root, each step to the successor
    minimising c + g; 0 x 2 when the target's g is infinite."""
    n = blocked.shape[0]
    out = np.empty((n, 2), np.int64)
    if val[G, target] == INF:
        return out[:0]
    u, k = target, 0
    while True:
        out[k, 0], out[k, 1] = u % wp - 1, u // wp - 1
        k += 1
        if u == root:
            return out[:k].copy()
        if k >= n:
            return out[:0]
        best, nxt = INF, -1
        for d in range(8):
            c = _cost(blocked, wp, u, d)
            if c < INF:
                f = c + val[G, u + DY[d] * wp + DX[d]]
                if f < best:
                    best, nxt = f, u + DY[d] * wp + DX[d]
        if nxt < 0:
            return out[:0]
        u = nxt


@nb.njit(cache=True)
def lpa_star_repair(blocked: np.ndarray, wp: int, val: np.ndarray, cnt: np.ndarray,
                    inq: np.ndarray, k1: np.ndarray, k2: np.ndarray, items: np.ndarray,
                    size: int, cells: np.ndarray, root: int, last: int,
                    target: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int]:
    """One LPA* repair: re-key the queue if the target moved from ``last``, update the
    vertices around changed ``cells``, search. Returns heap arrays, size, expansions."""
    if target != last:
        size = rekey(val, cnt, inq, k1, k2, items, size, wp, target, 0, 0)
    k1, k2, items, size = update_cells(blocked, wp, val, cnt, inq, k1, k2, items, size, cells,
                                       root, target, 0, 0)
    return compute_shortest_path(blocked, wp, val, cnt, inq, k1, k2, items, size, root, target,
                                 0, 0)
