"""The fast paths of the grid searches give the results of the plain ones they replaced:
the hole-sift heap (float and integer keys) pops like the swapping heap, A*'s open list
pops in its total order like a brute-force minimum, the A* kernel expands like a plain
Python A* in that order, the reused workspace searches like fresh arrays, the JPS+ jump
table holds the cell-by-cell walks it replaces, jps's path left in the workspace is the
tidy polyline of its cells, and the compiled polyline helpers equal the numpy expressions
bit for bit."""

from __future__ import annotations

import numba as nb
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pathbench as pb
from pathbench.geometry import tidy_path
from pathbench.kernels.astar import astar_search, astar_workspace_search
from pathbench.kernels.borrowed import borrowed
from pathbench.kernels.heap import (
    entry_heap,
    entry_pop,
    entry_push,
    heap_new,
    heap_pop,
    heap_push,
    int_key,
)
from pathbench.kernels.jps import (
    MARK,
    MAX_STAMP,
    jps_search,
    jps_workspace_path,
    jps_workspace_search,
    jump_table,
)
from pathbench.kernels.octile import DX, DY, move_allowed, move_masks, padded
from pathbench.kernels.open_list import (
    open_clear,
    open_list,
    open_lower,
    open_pop,
    open_push,
    open_words,
)
from pathbench.kernels.polyline import polyline_length, tidy_polyline
from pathbench.planners.grid_search import SearchWorkspace
from tests.brute_force import is_free, legal_move, moves
from tests.grid_strategies import tricky_grids


def swap_heap_order(ops: list[tuple[float, float, int] | None]) -> list[int]:
    """Pop order of the textbook swapping binary heap (the heap's first implementation)."""
    heap: list[tuple[float, float, int]] = []
    out = []

    def less(a, b):
        return a[0] < b[0] or (a[0] == b[0] and a[1] < b[1])

    for op in ops:
        if op is not None:
            heap.append(op)
            i = len(heap) - 1
            while i > 0 and less(heap[i], heap[(i - 1) // 2]):
                heap[i], heap[(i - 1) // 2] = heap[(i - 1) // 2], heap[i]
                i = (i - 1) // 2
        elif heap:
            out.append(heap[0][2])
            heap[0] = heap[-1]
            heap.pop()
            i = 0
            while 2 * i + 1 < len(heap):
                c = 2 * i + 1
                if c + 1 < len(heap) and less(heap[c + 1], heap[c]):
                    c += 1
                if not less(heap[c], heap[i]):
                    break
                heap[i], heap[c] = heap[c], heap[i]
                i = c
    return out


def run_heap(ops: list[tuple[float, float, int] | None], ints: bool) -> list[int]:
    """Pop order of ``heap_push``/``heap_pop`` with float keys, or with the (f, -g) keys as
    ``int_key`` integers on the interleaved storage (``entry_push``/``entry_pop``, JPS's)."""
    k1, k2, items = heap_new(len(ops) + 1)
    h = entry_heap(len(ops) + 1)
    size, out = 0, []
    for op in ops:
        if op is not None:
            a, b, item = op
            if ints:  # f's bits, and g's bits inverted
                size = entry_push(h, size, int_key(a), ~int_key(-b), item)
            else:
                size = heap_push(k1, k2, items, size, a, b, item)
        elif size:
            if ints:
                item, size = entry_pop(h, size)
            else:
                item, _, size = heap_pop(k1, k2, items, size)
            out.append(int(item))
    return out


small_keys = st.sampled_from([0.0, 1.0, 1.5, 2.0, 2.5, 3.0])  # many exact ties


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.none(), st.tuples(small_keys, small_keys)), max_size=80))
def test_heap_pops_in_the_swapping_heaps_order(raw) -> None:
    ops = [None if op is None else (op[0], -op[1], i) for i, op in enumerate(raw)]
    expected = swap_heap_order(ops)
    assert run_heap(ops, ints=False) == expected
    assert run_heap(ops, ints=True) == expected


@given(st.floats(0.0, 1e300), st.floats(0.0, 1e300))
def test_int_key_orders_like_nonnegative_floats(a: float, b: float) -> None:
    assert (int_key(a) < int_key(b)) == (a < b)  # signed, as the heaps compare
    assert (int_key(a) == int_key(b)) == (a == b)
    assert (~int_key(a) < ~int_key(b)) == (a > b)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.none(), st.tuples(st.integers(0, 40), small_keys, small_keys)),
                max_size=200), st.booleans())
def test_open_list_pops_in_its_total_order(raw, aligned: bool) -> None:
    """Pushes, lowerings and pops, many with equal f and g: every pop is the listed cell
    least in (f ascending, g descending, cell ascending), found by brute force. An op
    (cell, f, g) pushes a cell that is not listed, or lowers a listed one to keys that come
    before its own (else it is skipped), as A* does."""
    cells = 41
    h = open_list(cells) if aligned else np.empty(open_words(cells), np.int64)
    h[:] = np.iinfo(np.int64).min  # garbage from an earlier search: below every key
    pos = np.full(cells, -1, np.int32)
    size = open_clear(h)
    listed: dict[int, tuple[float, float, int]] = {}
    for op in raw:
        if op is None:
            if not listed:
                continue
            want = min(listed.values())
            cell, size = open_pop(h, pos, size)
            assert cell == want[2]
            del listed[cell]
        else:
            cell, f, g = op
            key = (f, -g, cell)
            if cell in listed and not key < listed[cell]:
                continue
            if cell in listed:
                open_lower(h, pos, int_key(f), ~int_key(g), cell)
            else:
                size = open_push(h, pos, size, int_key(f), ~int_key(g), cell)
            listed[cell] = key
        assert size == len(listed)
    while listed:  # and it empties in order
        want = min(listed.values())
        cell, size = open_pop(h, pos, size)
        assert cell == want[2]
        del listed[cell]


def python_astar(occ: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
                 weight: float) -> tuple[list[tuple[int, int]], int]:
    """Textbook A* in plain Python: the open cell least in (f, -g, y, x) by brute force
    (row-major (y, x) orders like a cell index), a cell reached again more cheaply
    while open takes the new g. (Path cells (x, y), expansions.)"""
    sq2 = 2.0 ** 0.5

    def f(cell: tuple[int, int], g: float) -> float:  # g + weight * octile, as the kernel
        dx, dy = abs(goal[0] - cell[0]), abs(goal[1] - cell[1])
        return g + weight * ((max(dx, dy) - min(dx, dy)) + sq2 * min(dx, dy))

    g, parent = {start: 0.0}, {start: start}
    listed = {start: (f(start, 0.0), -0.0, start[1], start[0])}
    closed, expansions = set(), 0
    while listed:
        cell = min(listed, key=listed.__getitem__)
        del listed[cell]
        closed.add(cell)
        expansions += 1
        if cell == goal:
            path = [cell]
            while path[-1] != start:
                path.append(parent[path[-1]])
            return path[::-1], expansions
        for v, cost in moves(occ, cell):
            cand = g[cell] + cost
            if v in closed or (v in listed and not cand < g[v]):
                continue
            g[v], parent[v] = cand, cell
            listed[v] = (f(v, cand), -cand, v[1], v[0])
    return [], expansions


@settings(max_examples=150, deadline=None)
@given(tricky_grids(max_side=12), st.data())
def test_astar_expands_like_python_astar_in_the_same_order(occ: np.ndarray, data) -> None:
    """The A* kernel (padded grid and move masks alike) returns the plain A*'s cells and
    expansions: the queue and its ties leave nothing to chance."""
    free = np.argwhere(~occ)
    if len(free) == 0:
        return
    ws = SearchWorkspace(pb.Grid(occ))
    for _ in range(4):
        (sy, sx), (gy, gx) = (free[data.draw(st.integers(0, len(free) - 1))] for _ in range(2))
        weight = data.draw(st.sampled_from([0.0, 1.0, 2.5]))
        path, expansions = python_astar(occ, (int(sx), int(sy)), (int(gx), int(gy)), weight)
        want = np.array(path, np.int64).reshape(-1, 2)
        got = astar_search(occ, sx, sy, gx, gy, weight)
        assert np.array_equal(got[0], want) and got[1] == expansions
        got = astar_workspace_search(ws.moves, sx, sy, gx, gy, weight, ws.g, ws.parent,
                                     ws.mark, ws.open, ws.pos, ws.stamp())
        assert np.array_equal(got[0], want) and got[1] == expansions


grids = arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12)),
               elements=st.sampled_from([False, False, True]))  # a third blocked


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_reused_workspace_searches_like_fresh_arrays(data) -> None:
    """Many queries on few grids through one workspace per grid, in any order."""
    occs = [data.draw(grids) for _ in range(2)]
    spaces = [SearchWorkspace(pb.Grid(o)) for o in occs]
    for _ in range(12):
        k = data.draw(st.integers(0, 1))
        occ, ws = occs[k], spaces[k]
        free = np.argwhere(~occ)
        if len(free) == 0:
            continue
        (sy, sx), (gy, gx) = (free[data.draw(st.integers(0, len(free) - 1))] for _ in range(2))
        weight = data.draw(st.sampled_from([0.0, 1.0, 2.5]))
        got = astar_workspace_search(ws.moves, sx, sy, gx, gy, weight, ws.g, ws.parent,
                                     ws.mark, ws.open, ws.pos, ws.stamp())
        want = astar_search(occ, sx, sy, gx, gy, weight)
        assert np.array_equal(got[0], want[0]) and got[1] == want[1]
        got = jps_workspace_search(ws.jumps, ws.heap, sx, sy, gx, gy)
        want = jps_search(occ, sx, sy, gx, gy)
        assert np.array_equal(got[0], want[0]) and got[1] == want[1]


@settings(max_examples=100, deadline=None)
@given(grids)
def test_move_masks_hold_move_allowed(occ: np.ndarray) -> None:
    """Bit d of a cell's mask is octile.move_allowed for direction d; blocked cells and the
    border have no moves."""
    pad = padded(occ)
    masks = move_masks(pad)
    for y in range(pad.shape[0]):
        for x in range(pad.shape[1]):
            inside = 0 < y < pad.shape[0] - 1 and 0 < x < pad.shape[1] - 1
            for d in range(8):
                allowed = inside and not pad[y, x] and move_allowed(pad, x, y, DX[d], DY[d])
                assert bool(masks[y, x] >> d & 1) == allowed


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_workspace_edge_cases_search_like_fresh_arrays(data) -> None:
    """A JPS heap too small for the search (it continues in its own larger copy) and stamps
    running past int32 (mark is cleared and they start again) change no result; A*'s open
    list holds every cell, and one with less room is refused."""
    occ = data.draw(grids)
    free = np.argwhere(~occ)
    if len(free) == 0:
        return
    ws = SearchWorkspace(pb.Grid(occ))
    ws.heap = entry_heap(1)
    ws._stamp = SearchWorkspace.MAX_STAMP - 5  # wraps within the next queries
    ws.jumps[0, 0, MARK] = MAX_STAMP - 5  # jps's own, in padded cell 0's record
    for _ in range(6):
        (sy, sx), (gy, gx) = (free[data.draw(st.integers(0, len(free) - 1))] for _ in range(2))
        got = astar_workspace_search(ws.moves, sx, sy, gx, gy, 1.0, ws.g, ws.parent, ws.mark,
                                     ws.open, ws.pos, ws.stamp())
        want = astar_search(occ, sx, sy, gx, gy, 1.0)
        assert np.array_equal(got[0], want[0]) and got[1] == want[1]
        got = jps_workspace_search(ws.jumps, ws.heap, sx, sy, gx, gy)
        want = jps_search(occ, sx, sy, gx, gy)
        assert np.array_equal(got[0], want[0]) and got[1] == want[1]
    assert 0 < ws._stamp < 20 and 0 < ws.jumps[0, 0, MARK] < 20  # the stamps did wrap
    with pytest.raises(ValueError, match="open list"):
        astar_workspace_search(ws.moves, sx, sy, gx, gy, 1.0, ws.g, ws.parent, ws.mark,
                               ws.open[:-1], ws.pos, ws.stamp())


@nb.njit
def write_borrowed(array: np.ndarray, offset: int, n: int) -> None:
    view = borrowed(array, offset, n, np.float64)
    view[:] = np.arange(n) + 0.5


@settings(deadline=None)
@given(st.integers(0, 20), st.integers(0, 20))
def test_borrowed_is_the_arrays_memory(offset: int, n: int) -> None:
    """A borrowed view writes exactly its part of the array's memory."""
    array = np.zeros(2 * (offset + n + 3), np.int32)
    write_borrowed(array, 2 * offset, n)
    got = array.view(np.float64)
    assert np.array_equal(got[offset:offset + n], np.arange(n) + 0.5)
    assert not got[:offset].any() and not got[offset + n:].any()


def walked_jump(occ: np.ndarray, x: int, y: int, d: int) -> int:
    """``jump_table``'s entry for map cell (x, y) and direction d, by walking cell by cell
    (the scan the table replaces): k > 0 at the first cell with a forced neighbour
    (straight d) or whose straight components have a jump point (diagonal d), else -k
    after the k legal steps there are."""
    dx, dy = int(DX[d]), int(DY[d])
    k = 0
    while legal_move(occ, (x + k * dx, y + k * dy), (x + (k + 1) * dx, y + (k + 1) * dy)):
        k += 1
        cx, cy = x + k * dx, y + k * dy
        if d < 4:  # a free side cell whose cell behind-and-beside is blocked
            sides = [(dy, dx), (-dy, -dx)]
            stop = any(is_free(occ, (cx + sx, cy + sy))
                       and not is_free(occ, (cx - dx + sx, cy - dy + sy)) for sx, sy in sides)
        else:
            stop = any(walked_jump(occ, cx, cy, s) > 0 for s in (1 - dx, 2 - dy))
        if stop:
            return k
    return -k


@settings(max_examples=150, deadline=None)
@given(tricky_grids(max_side=10))
def test_jump_table_holds_the_walks(occ: np.ndarray) -> None:
    table = jump_table(padded(occ))
    h, w = occ.shape
    assert table.shape[:2] == (h + 2, w + 2)
    for y in range(h + 2):
        for x in range(w + 2):
            for d in range(8):
                inside = 0 < y <= h and 0 < x <= w and not occ[y - 1, x - 1]
                want = walked_jump(occ, x - 1, y - 1, d) if inside else 0
                assert table[y, x, d] == want, (x - 1, y - 1, d)


offsets = st.sampled_from([0.0, 0.25, 0.5, 0.999])


@settings(max_examples=100, deadline=None)
@given(tricky_grids(), st.data())
def test_jps_path_is_the_tidy_polyline_of_its_cells(occ: np.ndarray, data) -> None:
    """What jps_workspace_path leaves in the workspace (and plan() copies) is
    ``tidy_polyline`` of jps_search's cells, bit for bit; start == goal too."""
    free = np.argwhere(~occ)
    if len(free) == 0:
        return
    ws = SearchWorkspace(pb.Grid(occ))
    for _ in range(6):
        (sy, sx), (gy, gx) = (free[data.draw(st.integers(0, len(free) - 1))] for _ in range(2))
        x0, y0 = sx + data.draw(offsets), sy + data.draw(offsets)
        x1, y1 = gx + data.draw(offsets), gy + data.draw(offsets)
        k, expansions = jps_workspace_path(ws.jumps, ws.heap, x0, y0, x1, y1)
        cells, want_expansions = jps_search(occ, sx, sy, gx, gy)
        want = tidy_polyline(cells, 0.5, x0, y0, x1, y1) if len(cells) else np.empty((0, 2))
        assert np.array_equal(ws.jump_path[:k], want) and expansions == want_expansions


def numpy_tidy(points: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """tidy_path as it was written with numpy."""
    p = np.vstack([start, np.asarray(points, dtype=float).reshape(-1, 2), goal])
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(p, axis=0)) > 1e-12, axis=1)
    out = p[keep]
    return np.vstack([out, out]) if len(out) == 1 else out


coords = st.sampled_from([0.0, 0.5, 1.0, 1.0 + 5e-13, 1.0 + 2e-12, 2.5, 7.25])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coords, coords), max_size=40), st.tuples(coords, coords),
       st.tuples(coords, coords))
def test_tidy_polyline_is_the_numpy_tidy(points, start, goal) -> None:
    p = np.array(points, dtype=float).reshape(-1, 2)
    want = numpy_tidy(p, np.array(start), np.array(goal))
    assert np.array_equal(tidy_polyline(p, 0.0, *start, *goal), want)
    assert np.array_equal(tidy_path(p, start, goal), want)


@settings(max_examples=200, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(0, 600), st.just(2)),
              elements=st.floats(-1e3, 1e3)))
def test_polyline_length_is_numpys_sum(path: np.ndarray) -> None:
    want = float(np.sum(np.hypot(*np.diff(path, axis=0).T))) if len(path) >= 2 else 0.0
    assert polyline_length(np.ascontiguousarray(path)) == want  # bit for bit
