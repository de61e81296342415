"""Jump Point Search with JPS+ jump tables, 8-connected, without corner cutting (numba).

Harabor & Grastien, "Online graph pruning for pathfinding on grid maps", AAAI 2011,
with pruning rules re-derived for moves without corner cutting (a diagonal step needs
both side cells free; the move set of Harabor & Grastien, "Improving jump point
search", ICAPS 2014). With that rule:

* a diagonal step has no forced neighbours: every cell a diagonal arrival could reach
  is reached at least as cheaply without it;
* a straight step in direction d (arriving from the cell behind) forces the side cell s
  and the diagonal d + s when the cell behind-and-beside (behind + s) is blocked and
  the side cell is free: the parent cannot step diagonally to the side cell itself.

Jumps: a straight jump stops at the goal or at a cell with a forced neighbour; a
diagonal jump stops at the goal or at a cell from which one of its two straight
components reaches a jump point. Successors of a jump point reached in direction d are
d's natural moves (d for a straight d; d and its two straight components for a
diagonal d) plus the forced ones; the start expands all 8 directions.

JPS+ (ICAPS 2014; Rabin, "JPS+: over 100x faster than A*", Game AI Pro 2, 2015): every
jump, straight and diagonal, is precomputed per cell and direction (``jump_table``), so a
search makes table lookups only. A jump is one entry plus the goal tests: the goal ahead
on a straight line within reach; for a diagonal, the goal on it, or the goal seen by the
straight jump from the diagonal cell in its row or column (Rabin's interception stops at
that cell whenever the goal's quadrant is in reach; this one looks up that straight jump
too and stops only if it reaches the goal, as the scanning search did). The forced
neighbours are read off the cell's own entries. Jump points, expansions and paths are
those of the scanning JPS.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from pathbench.kernels.borrowed import borrowed
from pathbench.kernels.heap import entry_grow, entry_heap, entry_pop, entry_push, int_key
from pathbench.kernels.octile import COST, DX, DY, octile, padded
from pathbench.kernels.polyline import REPEAT_TOLERANCE

# Direction index (as octile.DX/DY) of the step (dx, dy): _DIRECTION[3 * (dy + 1) + dx + 1].
_DIRECTION = np.array([6, 3, 7, 2, -1, 0, 5, 1, 4], np.int64)
# The lowest set bit of a byte, for looping over a successor mask's directions in order.
_LOWEST_BIT = np.array([0] + [(b & -b).bit_length() - 1 for b in range(1, 256)], np.int64)
# A jump_table record per padded cell, 64 bytes in int32 words: the 8 jump distances, then
# the search's own MARK and PARENT words, its g (float64 word G = int32 words 10-11) and
# point i of the last path (float64 words PATH, PATH + 1 of record i = int32 words 12-15).
WORDS, MARK, PARENT, G, PATH = 16, 8, 9, 5, 6
MAX_STAMP = 2**31 - 2  # the largest MARK word; past it the marks are cleared


@nb.njit(cache=True, inline="always")
def _sign(v: int) -> int:
    return (v > 0) - (v < 0)


@nb.njit(cache=True, inline="always")
def _direction(dx: int, dy: int) -> int:
    return _DIRECTION[3 * (dy + 1) + dx + 1]


@nb.njit(cache=True, inline="always")
def _forced(blocked: np.ndarray, q: int, d: int, wp: int) -> bool:
    """Does a straight step in direction d (0-3, as ``octile.DX``/``DY``) onto free padded
    cell q force a neighbour? (A free side cell whose behind-and-beside cell is blocked.)"""
    if d == 0 or d == 2:
        back = q - DX[d]
        return (not blocked[q + wp] and blocked[back + wp]) or (
            not blocked[q - wp] and blocked[back - wp])
    back = q - DY[d] * wp
    return (not blocked[q + 1] and blocked[back + 1]) or (not blocked[q - 1] and blocked[back - 1])


# jump_table's sweeps: (ascending?, their directions; -1 pads). An entry reads the cell one
# step ahead, so a direction's sweep runs against its step; a diagonal also reads its two
# straight components there, made in the same sweep or an earlier one.
_SWEEPS = ((True, np.array([2, 3, 6, -1])), (False, np.array([0, 1, 4, 5])),
           (True, np.array([7, -1, -1, -1])))


@nb.njit(cache=True)
def jump_table(pad: np.ndarray) -> np.ndarray:
    """Jump distances of a padded grid (``octile.padded``), in one JPS+ node record per
    cell: int32, shape pad.shape + (WORDS,), entry [y, x, d] for free cell (x, y) and
    direction d (``octile.DX``/``DY``). The rest of a record (zero here) is the search's:
    its MARK, PARENT and G words, next to the jumps it reads, and a point of its result
    (``path_rows``); so one search at a time per table.

    Straight d (0-3): k > 0 if the k-th cell along d is the first with a forced
    neighbour; diagonal d (4-7): k > 0 if the k-th cell along d is the first from which a
    straight component of d has a jump point (k > 0 there). Both: -k <= 0 if the walk
    stops first, after k free steps (the next step is blocked, or for a diagonal cuts a
    corner). A jump point is then the k-th cell unless the goal comes first. Blocked
    cells get 0. Three sweeps over the records (``_SWEEPS``), each entry made from the
    entries one step ahead.
    """
    hp, wp = pad.shape
    blocked = pad.reshape(-1)
    n = blocked.size
    table = np.zeros((hp, wp, WORDS), np.int32)
    t = table.reshape(n, WORDS)
    for ascending, dirs in _SWEEPS:
        for i in range(n):
            p = i if ascending else n - 1 - i
            if blocked[p]:
                continue
            for d in dirs:
                if d < 0:
                    break
                dx, dy = DX[d], DY[d]
                q = p + dy * wp + dx
                if blocked[q] or (d >= 4 and (blocked[p + dx] or blocked[p + dy * wp])):
                    t[p, d] = 0
                elif (_forced(blocked, q, d, wp) if d < 4
                      else t[q, 1 - dx] > 0 or t[q, 2 - dy] > 0):  # its straight components
                    t[p, d] = 1
                else:
                    t[p, d] = t[q, d] + 1 if t[q, d] > 0 else t[q, d] - 1
    return table


@nb.njit(cache=True, inline="always")
def _jump(table: np.ndarray, x: int, y: int, d: int, gx: int, gy: int) -> int:
    """Steps from padded cell (x, y) in direction d to its jump point, 0 if none: to the
    goal (gx, gy) when the jump passes it, else to the table's jump point. A diagonal
    passes the goal when the goal lies on it, or when the straight jump from the diagonal
    cell in the goal's row or column reaches it: only that cell, min(|gx - x|, |gy - y|)
    steps on, can see it. Selects instead of branches (the tests are unpredictable)."""
    v = table[y, x, d]
    reach = abs(v)
    dx, dy = DX[d], DY[d]
    ex, ey = gx - x, gy - y
    if d < 4:
        along = ex * dx + ey * dy
        hit = (ex * dy - ey * dx == 0) & (along > 0) & (along <= reach)
        return along if hit else max(v, 0)
    kx, ky = ex * dx, ey * dy
    m = min(kx, ky)
    seen = (m > 0) & (m <= reach)
    k = m if seen else 0  # the diagonal cell in the goal's row or column; else (x, y)
    s = 2 - dy if kx < ky else 1 - dx  # the straight direction from there to the goal
    hit = seen & ((kx == ky) | (abs(table[y + k * dy, x + k * dx, s]) >= abs(ky - kx)))
    return m if hit else max(v, 0)


@nb.njit(cache=True, inline="always")
def _successors(table: np.ndarray, x: int, y: int, px: int, py: int) -> int:
    """Bit d set for each direction d to jump in from padded cell (x, y), reached in
    direction (px, py) ((0, 0) for the start). A straight arrival's cell behind is free,
    so its behind-and-beside cell is blocked exactly when the free side cell's diagonal
    step backwards is not allowed: the forced neighbours come from the cell's own table
    entries."""
    if px == 0 and py == 0:
        return 255
    if px != 0 and py != 0:
        return (1 << _direction(px, py)) | (1 << _direction(px, 0)) | (1 << _direction(0, py))
    bits = 1 << _direction(px, py)
    for side in (-1, 1):
        sx, sy = (0, side) if px != 0 else (side, 0)
        if (table[y, x, _direction(sx, sy)] != 0
                and table[y, x, _direction(sx - px, sy - py)] == 0):
            bits |= (1 << _direction(sx, sy)) | (1 << _direction(sx + px, sy + py))
    return bits


@nb.njit(cache=True, inline="always")
def _new_stamp(words: np.ndarray, n: int) -> int:
    """A stamp above every MARK word (stamp: reached; stamp + 1: closed; so nothing is
    cleared between searches, as ``grid_search.StampedMarks``). The highest mark written is
    kept in the MARK word of padded cell 0, a border corner no search reaches; past
    MAX_STAMP every mark is cleared first (once per ~10^9 searches)."""
    top = words[MARK]
    if top + 2 > MAX_STAMP:
        for p in range(n):
            words[p * WORDS + MARK] = 0
        top = 0
    words[MARK] = top + 2
    return top + 1


@nb.njit(cache=True)
def _search(table: np.ndarray, heap: np.ndarray, sx: int, sy: int, gx: int,
            gy: int) -> tuple[int, int]:
    """A* over jump points from cell (sx, sy) to (gx, gy); ties on f go to the larger g.
    Returns (the padded goal cell, or -1 if unreachable) and the number of jump points
    expanded; the path is in the PARENT words."""
    wp = table.shape[1]
    n = table.shape[0] * wp
    words = borrowed(table, 0, n * WORDS, np.int32)  # cell p's record at p * WORDS
    g = borrowed(table, 0, n * WORDS // 2, np.float64)  # its g at p * WORDS // 2 + G
    stamp = _new_stamp(words, n)
    closed = stamp + 1
    start, goal = (sy + 1) * wp + sx + 1, (gy + 1) * wp + gx + 1
    g[start * WORDS // 2 + G] = 0.0
    words[start * WORDS + PARENT] = start
    words[start * WORDS + MARK] = stamp
    size = entry_push(heap, 0, int_key(octile(sx, sy, gx, gy)), ~int_key(0.0), start)
    expansions = 0
    while size > 0:
        node, size = entry_pop(heap, size)
        r = node * WORDS
        if words[r + MARK] == closed:
            continue
        words[r + MARK] = closed
        expansions += 1
        if node == goal:
            return goal, expansions
        x, y = node % wp, node // wp
        parent = words[r + PARENT]
        bits = _successors(table, x, y, _sign(x - parent % wp), _sign(y - parent // wp))
        while size + 8 > heap.shape[0]:  # room for this node's pushes
            heap = entry_grow(heap)
        while bits:
            d = _LOWEST_BIT[bits]
            bits &= bits - 1
            k = _jump(table, x, y, d, gx + 1, gy + 1)
            jp = node + k * (DY[d] * wp + DX[d])
            q = jp * WORDS
            if k == 0 or words[q + MARK] == closed:
                continue
            cand = g[r // 2 + G] + k * COST[d]  # = octile(node, jp) to the last bit
            if words[q + MARK] != stamp or cand < g[q // 2 + G]:
                g[q // 2 + G] = cand
                words[q + PARENT] = node
                words[q + MARK] = stamp
                h = octile(x + k * DX[d], y + k * DY[d], gx + 1, gy + 1)
                size = entry_push(heap, size, int_key(cand + h), ~int_key(cand), jp)
    return -1, expansions


@nb.njit(cache=True)
def _count(table: np.ndarray, goal: int) -> int:
    """The number of cells on the path that ends at padded cell ``goal`` (its PARENT
    words lead back to the start)."""
    wp = table.shape[1]
    words = borrowed(table, 0, table.size, np.int32)
    m = 1
    node, x, y = goal, goal % wp, goal // wp
    while words[node * WORDS + PARENT] != node:
        node = words[node * WORDS + PARENT]
        px, py = node % wp, node // wp
        m += max(abs(px - x), abs(py - y))
        x, y = px, py
    return m


@nb.njit(cache=True)
def _trace(table: np.ndarray, goal: int, m: int, out: np.ndarray, first: int, stride: int,
           shift: float) -> None:
    """Writes the ``m`` cells (``_count``) of the path that ends at padded cell ``goal``,
    from start to goal, as (x, y) + ``shift`` into flat ``out``: cell i at
    out[first + i * stride] and the next element (walking the PARENT words back)."""
    wp = table.shape[1]
    words = borrowed(table, 0, table.size, np.int32)
    i = first + (m - 1) * stride
    node, x, y = goal, goal % wp, goal // wp
    while words[node * WORDS + PARENT] != node:
        node = words[node * WORDS + PARENT]
        px, py = node % wp, node // wp
        dx, dy = _sign(px - x), _sign(py - y)
        for _ in range(max(abs(px - x), abs(py - y))):
            out[i], out[i + 1] = x + shift, y + shift
            x += dx
            y += dy
            i -= stride
    out[i], out[i + 1] = x + shift, y + shift  # the start


@nb.njit(cache=True)
def jps_search(occ: np.ndarray, sx: int, sy: int, gx: int, gy: int) -> tuple[np.ndarray, int]:
    """Jump Point Search from cell (sx, sy) to (gx, gy) on occupancy ``occ``.

    Returns (every cell of the path, k x 2; empty if there is none) and the number of
    jump points expanded. Allocates its arrays, the jump table too; planners reuse theirs
    (``jps_workspace_path``).
    """
    return jps_workspace_search(jump_table(padded(occ)), entry_heap(1024), sx, sy, gx, gy)


@nb.njit(cache=True)
def jps_workspace_search(table: np.ndarray, heap: np.ndarray, sx: int, sy: int, gx: int,
                         gy: int) -> tuple[np.ndarray, int]:
    """``jps_search`` on ``table = jump_table(padded(occ))``, whose records hold the
    search's state (reused from search to search), with open list storage ``heap``
    (``heap.entry_heap``; a search that fills it continues in its own larger copy)."""
    goal, expansions = _search(table, heap, sx, sy, gx, gy)
    if goal < 0:
        return np.empty((0, 2), np.int64), expansions
    m = _count(table, goal)
    cells = np.empty((m, 2), np.int64)
    _trace(table, goal, m, cells.reshape(-1), 0, 2, -1)  # padded -> map cells
    return cells, expansions


def path_rows(table: np.ndarray) -> np.ndarray:
    """The points ``jps_workspace_path`` leaves in ``table``'s records, as a (cells, 2)
    float64 view (not contiguous: one row per 64-byte record)."""
    return table.reshape(-1, WORDS)[:, 2 * PATH:].view(np.float64)


@nb.njit(cache=True)
def jps_workspace_path(table: np.ndarray, heap: np.ndarray, x0: float, y0: float, x1: float,
                       y1: float) -> tuple[int, int]:
    """``jps_workspace_search`` between the cells of world points (x0, y0) and (x1, y1),
    the path left as the world polyline the planner reports in the first k rows of
    ``path_rows(table)``: ``polyline.tidy_polyline`` of the cells (start, every cell
    centre, goal, repeats dropped), written in place. Consecutive cells differ by one, so
    only the start cell's centre (against the start) and the goal (against the goal
    cell's centre) can be repeats; the path has at most cells + 2 <= records points.
    Returns (k, 0 if there is no path; the jump points expanded): two ints, so the call
    boxes no array."""
    goal, expansions = _search(table, heap, math.floor(x0), math.floor(y0), math.floor(x1),
                               math.floor(y1))
    if goal < 0:
        return 0, expansions
    out = borrowed(table, 0, table.size // 2, np.float64)  # point i at i * WORDS // 2 + PATH
    sx, sy = math.floor(x0) + 0.5, math.floor(y0) + 0.5  # the start cell's centre
    first = abs(sx - x0) > REPEAT_TOLERANCE or abs(sy - y0) > REPEAT_TOLERANCE
    last = (abs(x1 - (math.floor(x1) + 0.5)) > REPEAT_TOLERANCE
            or abs(y1 - (math.floor(y1) + 0.5)) > REPEAT_TOLERANCE)
    o = 1 if first else 0
    m = _count(table, goal)
    row = WORDS // 2
    _trace(table, goal, m, out, o * row + PATH, row, -0.5)  # padded cell -> map cell centre
    out[PATH], out[PATH + 1] = x0, y0  # over the start cell's centre, if dropped
    if last:
        out[(o + m) * row + PATH], out[(o + m) * row + PATH + 1] = x1, y1
    k = o + m + (1 if last else 0)
    if k == 1:
        out[row + PATH], out[row + PATH + 1] = x0, y0
        k = 2
    return k, expansions
