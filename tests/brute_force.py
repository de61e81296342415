"""Brute-force octile shortest paths: the outside truth for grid planners on small maps.

Plain Python, written without pathbench's kernels. Moves go between the 8 neighbouring
cells; a diagonal move needs both orthogonal side cells free (no corner cutting); costs
are 1 and sqrt(2). Distances come from Bellman-Ford: relax every edge until nothing
changes, which needs no priority queue and no heuristic to trust.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

Cell = tuple[int, int]


def is_free(occ: np.ndarray, cell: Cell) -> bool:
    """True for a cell (x, y) inside the map that is not blocked (``occ[y, x]`` False)."""
    x, y = cell
    return 0 <= y < occ.shape[0] and 0 <= x < occ.shape[1] and not occ[y][x]


def legal_move(occ: np.ndarray, a: Cell, b: Cell) -> bool:
    """True when the robot may step from cell ``a`` to a neighbouring cell ``b``."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    if max(abs(dx), abs(dy)) != 1 or not (is_free(occ, a) and is_free(occ, b)):
        return False
    if dx != 0 and dy != 0:
        return is_free(occ, (a[0] + dx, a[1])) and is_free(occ, (a[0], a[1] + dy))
    return True


def moves(occ: np.ndarray, cell: Cell) -> Iterator[tuple[Cell, float]]:
    """Legal moves out of ``cell`` as (neighbour, cost)."""
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            b = (cell[0] + dx, cell[1] + dy)
            if (dx or dy) and legal_move(occ, cell, b):
                yield b, (math.sqrt(2.0) if dx and dy else 1.0)


def octile_distances(occ: np.ndarray, source: Cell) -> dict[Cell, float]:
    """Shortest octile distance from ``source`` to every cell it can reach (Bellman-Ford)."""
    occ = np.asarray(occ, dtype=bool)
    cells = [(x, y) for y in range(occ.shape[0]) for x in range(occ.shape[1])
             if is_free(occ, (x, y))]
    edges = [(a, b, c) for a in cells for b, c in moves(occ, a)]
    dist = {cell: math.inf for cell in cells}
    if source in dist:
        dist[source] = 0.0
    for _ in range(len(cells)):
        changed = False
        for a, b, c in edges:
            if dist[a] + c < dist[b]:
                dist[b] = dist[a] + c
                changed = True
        if not changed:
            break
    return {cell: d for cell, d in dist.items() if d < math.inf}


def octile_distance(occ: np.ndarray, start_cell: Cell, goal_cell: Cell) -> float:
    """Shortest octile distance between two free cells; ``inf`` when the goal is unreachable."""
    return octile_distances(occ, tuple(start_cell)).get(tuple(goal_cell), math.inf)
