"""Loop removal on ants' paths (numba); not in the paper (an option of both ACO planners).

The tabu list already keeps an ant from entering a cell twice, so a path never repeats a
cell. What it can still contain are loops closed by one move: cells i < j - 1 of the path
that are neighbours (a legal move from cell i to cell j). Removing such a loop replaces the
detour i -> ... -> j (two steps or more, length >= 2) by the single step i -> j (length
<= sqrt 2), so the path gets strictly shorter and stays a legal, repetition-free chain.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.aco import grid_length
from pathbench.kernels.octile import DX, DY


@nb.njit(cache=True)
def remove_loops(mask: np.ndarray, w: int, path: np.ndarray, n: int,
                 position: np.ndarray, keep: np.ndarray) -> int:
    """Cut the loops out of the cell chain ``path[:n]`` in place; return its new length.

    From the start, each kept cell jumps to the latest later cell of the path that is one
    legal move away (``mask`` from ``kernels.aco.legal_moves``); the next cell of the path
    always is, so the result is a chain of legal moves from ``path[0]`` to ``path[n - 1]``.
    Scratch: ``position`` has one entry per grid cell, all -1 on entry and on return;
    ``keep`` has room for ``n`` indices.
    """
    offset = DY * w + DX
    for i in range(n):
        position[path[i]] = i
    keep[0] = 0
    m = 1
    i = 0
    while i < n - 1:
        c = path[i]
        j = i + 1
        for d in range(8):
            if mask[c] >> d & 1:
                j = max(j, position[c + offset[d]])
        keep[m] = j
        m += 1
        i = j
    for i in range(n):
        position[path[i]] = -1
    for i in range(m):
        path[i] = path[keep[i]]
    return m


@nb.njit(cache=True)
def remove_loops_colony(mask: np.ndarray, w: int, paths: np.ndarray, n_cells: np.ndarray,
                        lengths: np.ndarray, position: np.ndarray) -> None:
    """``remove_loops`` on every ant that reached the goal (``n_cells[k] > 0``), in place,
    with ``n_cells`` and ``lengths`` (grid length between cell centres) updated to match.
    ``position`` is ``remove_loops``'s scratch (one int64 per cell, all -1, and left so)."""
    keep = np.empty(paths.shape[1], np.int64)
    for k in range(paths.shape[0]):
        if n_cells[k] > 0:
            n_cells[k] = remove_loops(mask, w, paths[k], n_cells[k], position, keep)
            lengths[k] = grid_length(paths[k], n_cells[k], w)
