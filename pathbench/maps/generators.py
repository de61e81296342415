"""Seeded map generators: ``generator(width, height, ..., seed) -> GeneratedMap``.

Every generator draws all its random numbers from ``np.random.default_rng(seed)``, so the
same arguments give the same map in any process. The start and goal are cell centres in
the largest connected free region, far apart: from a random cell of that region, the
start is the farthest cell and the goal a random cell among those at least 90% of the
start's farthest octile distance away. Connectivity and distances use the planners' move
model (8-connected, no corner cutting). The grid id names the generator and its
arguments, e.g. ``random-64x64-d0.20-s3``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from pathbench.errors import ParameterError
from pathbench.grid import Grid

# Each undirected octile move once: (dx, dy, cost).
_MOVES = ((1, 0, 1.0), (0, 1, 1.0), (1, 1, np.sqrt(2.0)), (-1, 1, np.sqrt(2.0)))
_GOAL_SPREAD = 0.9  # the goal is at least this share of the farthest distance from the start


@dataclass(frozen=True, eq=False)
class GeneratedMap:
    """A generated grid with a connected start and goal (world coordinates, cell centres)."""

    grid: Grid
    start: tuple[float, float]
    goal: tuple[float, float]


# ---------------------------------------------------------------- argument checks

def _check_int(gen: str, name: str, value: Any, low: int, high: int | None = None) -> int:
    """``value`` as an int in [low, high], or a ParameterError naming it."""
    allowed = f"[{low}, {high}]" if high is not None else f">= {low}"
    if high is not None and high < low:
        raise ParameterError(f"{gen}: no {name} fits this map (it would need {low} <= {name} "
                             f"<= {high}); enlarge the map or shrink the other arguments")
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ParameterError(f"{gen}: {name}={value!r} must be an integer {allowed}")
    if value < low or (high is not None and value > high):
        raise ParameterError(f"{gen}: {name}={value} is outside the allowed range {allowed}")
    return int(value)


def _check_density(gen: str, value: Any) -> float:
    """``value`` as a float in [0, 1), or a ParameterError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not 0.0 <= float(value) < 1.0:
        raise ParameterError(f"{gen}: density={value!r} is outside the allowed range [0, 1)")
    return float(value)


def _check_size(gen: str, width: Any, height: Any, seed: Any,
                min_side: int = 2) -> tuple[int, int, int]:
    """Checked (width, height, seed)."""
    return (_check_int(gen, "width", width, min_side), _check_int(gen, "height", height, min_side),
            _check_int(gen, "seed", seed, 0))


# ---------------------------------------------------------------- start and goal

def octile_graph(occ: np.ndarray) -> csr_matrix:
    """Undirected graph of the legal octile moves between free cells; node = y * width + x."""
    h, w = occ.shape
    free = ~occ
    rows, cols, costs = [], [], []
    ys, xs = np.mgrid[0:h, 0:w]
    for dx, dy, cost in _MOVES:
        x0, x1 = max(0, -dx), w - max(0, dx)  # source columns whose target is inside
        ok = np.zeros_like(free)
        ok[: h - dy, x0:x1] = free[: h - dy, x0:x1] & free[dy:, x0 + dx: x1 + dx]
        if dx and dy:  # no corner cutting: both side cells free
            ok[: h - dy, x0:x1] &= free[: h - dy, x0 + dx: x1 + dx] & free[dy:, x0:x1]
        src = (ys * w + xs)[ok]
        rows.append(src)
        cols.append(src + dy * w + dx)
        costs.append(np.full(src.size, cost))
    n = h * w
    return coo_matrix((np.concatenate(costs), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)).tocsr()


def place_endpoints(occ: np.ndarray, rng: np.random.Generator, owner: str = "map"
                    ) -> tuple[tuple[float, float], tuple[float, float]]:
    """A far-apart, connected (start, goal) pair of cell centres in the largest free region
    (see the module docstring); ``owner`` names the caller in the error raised when there
    is no such pair."""
    h, w = occ.shape
    graph = octile_graph(occ)
    _, labels = connected_components(graph, directed=False)
    free = ~occ.reshape(-1)
    sizes = np.bincount(labels[free], minlength=labels.max() + 1) if free.any() else np.zeros(1)
    if sizes.max() < 2:
        raise ParameterError(f"{owner}: the arguments leave no two connected free cells on the "
                             f"{w}x{h} map; choose fewer or smaller obstacles")
    region = np.flatnonzero(free & (labels == int(np.argmax(sizes))))
    probe = int(rng.choice(region))
    d = dijkstra(graph, directed=False, indices=probe)
    start = int(rng.choice(region[d[region] == d[region].max()]))
    d = dijkstra(graph, directed=False, indices=start)
    far = region[d[region] >= _GOAL_SPREAD * d[region].max()]
    goal = int(rng.choice(far[far != start]))
    return _centre(start, w), _centre(goal, w)


def _centre(node: int, width: int) -> tuple[float, float]:
    return node % width + 0.5, node // width + 0.5


def _finish(gen: str, occ: np.ndarray, grid_id: str, rng: np.random.Generator) -> GeneratedMap:
    start, goal = place_endpoints(occ, rng, gen)
    return GeneratedMap(Grid(occ, id=grid_id), start, goal)


# ---------------------------------------------------------------- generators

def uniform_random(width: int, height: int, density: float, seed: int) -> GeneratedMap:
    """Exactly ``round(density * width * height)`` blocked cells, placed uniformly at random."""
    width, height, seed = _check_size("uniform_random", width, height, seed)
    density = _check_density("uniform_random", density)
    rng = np.random.default_rng(seed)
    n = width * height
    occ = np.zeros(n, dtype=bool)
    occ[rng.choice(n, size=round(density * n), replace=False)] = True
    d = f"{density:.2f}" if round(density, 2) == density else f"{density:g}"
    grid_id = f"random-{width}x{height}-d{d}-s{seed}"
    return _finish("uniform_random", occ.reshape(height, width), grid_id, rng)


def _room_walls(length: int, room_size: int) -> list[int]:
    """Wall positions along one axis: rooms of room_size, the last one up to 2 * room_size."""
    walls, pos = [], room_size
    while pos + 1 + room_size <= length:
        walls.append(pos)
        pos += room_size + 1
    return walls


def rooms(width: int, height: int, room_size: int, door_width: int, seed: int) -> GeneratedMap:
    """Rooms of side ``room_size`` (the last row and column of rooms take the remainder, up
    to twice that) separated by one-cell walls; every wall between two neighbouring rooms
    has one door of ``door_width`` cells at a random place. The map edge is the outer wall.
    """
    gen = "rooms"
    width, height, seed = _check_size(gen, width, height, seed)
    room_size = _check_int(gen, "room_size", room_size, 1, min(width, height))
    door_width = _check_int(gen, "door_width", door_width, 1, room_size)
    rng = np.random.default_rng(seed)
    wx, wy = _room_walls(width, room_size), _room_walls(height, room_size)
    occ = np.zeros((height, width), dtype=bool)
    occ[:, wx] = True
    occ[wy, :] = True
    xs, ys = [-1, *wx, width], [-1, *wy, height]  # room i spans (xs[i], xs[i + 1]) exclusive
    for i in range(len(xs) - 1):
        for j in range(len(ys) - 1):
            if i + 1 < len(xs) - 1:  # door in the wall to the right of room (i, j)
                y = int(rng.integers(ys[j] + 1, ys[j + 1] - door_width + 1))
                occ[y: y + door_width, xs[i + 1]] = False
            if j + 1 < len(ys) - 1:  # door in the wall below room (i, j)
                x = int(rng.integers(xs[i] + 1, xs[i + 1] - door_width + 1))
                occ[ys[j + 1], x: x + door_width] = False
    grid_id = f"rooms-{width}x{height}-r{room_size}-d{door_width}-s{seed}"
    return _finish(gen, occ, grid_id, rng)


def maze(width: int, height: int, corridor_width: int, seed: int) -> GeneratedMap:
    """A perfect maze (one route between any two places; randomised depth-first search)
    with corridors ``corridor_width`` cells wide and walls one cell thick. Columns and rows
    left over at the right and bottom edge, fewer than ``corridor_width + 1``, are blocked.
    """
    gen = "maze"
    width, height, seed = _check_size(gen, width, height, seed, min_side=3)
    c = _check_int(gen, "corridor_width", corridor_width, 1, (min(width, height) - 1) // 2)
    rng = np.random.default_rng(seed)
    nx, ny = (width + 1) // (c + 1), (height + 1) // (c + 1)  # maze cells per axis
    occ = np.ones((height, width), dtype=bool)

    def open_block(i: int, j: int, di: int = 0, dj: int = 0) -> None:
        """Free maze cell (i, j), stretched over the wall towards (i + di, j + dj)."""
        x0, y0 = i * (c + 1) + min(di, 0), j * (c + 1) + min(dj, 0)
        occ[y0: y0 + c + abs(dj), x0: x0 + c + abs(di)] = False

    seen = np.zeros((ny, nx), dtype=bool)
    stack = [(int(rng.integers(nx)), int(rng.integers(ny)))]
    seen[stack[0][1], stack[0][0]] = True
    open_block(*stack[0])
    while stack:
        i, j = stack[-1]
        steps = [(di, dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                 if 0 <= i + di < nx and 0 <= j + dj < ny and not seen[j + dj, i + di]]
        if not steps:
            stack.pop()
            continue
        di, dj = steps[int(rng.integers(len(steps)))]
        seen[j + dj, i + di] = True
        open_block(i + di, j + dj, -di, -dj)  # the new cell and the wall back to (i, j)
        stack.append((i + di, j + dj))
    grid_id = f"maze-{width}x{height}-c{c}-s{seed}"
    return _finish(gen, occ, grid_id, rng)


def warehouse(width: int, height: int, shelf_length: int, shelf_width: int, aisle_width: int,
              seed: int) -> GeneratedMap:
    """Rows of shelves (``shelf_length`` along x, ``shelf_width`` along y) with aisles of
    ``aisle_width`` between them and around them. As many shelves as fit; the seed moves the
    layout within the space left over and picks the start and goal.
    """
    gen = "warehouse"
    width, height, seed = _check_size(gen, width, height, seed)
    aisle_width = _check_int(gen, "aisle_width", aisle_width, 1)
    shelf_length = _check_int(gen, "shelf_length", shelf_length, 1, width - 2 * aisle_width)
    shelf_width = _check_int(gen, "shelf_width", shelf_width, 1, height - 2 * aisle_width)
    rng = np.random.default_rng(seed)
    occ = np.zeros((height, width), dtype=bool)
    px, py = shelf_length + aisle_width, shelf_width + aisle_width  # layout pitch
    nx, ny = (width - aisle_width) // px, (height - aisle_width) // py
    ox = aisle_width + int(rng.integers(width - aisle_width - nx * px + 1))
    oy = aisle_width + int(rng.integers(height - aisle_width - ny * py + 1))
    for i in range(nx):
        for j in range(ny):
            x, y = ox + i * px, oy + j * py
            occ[y: y + shelf_width, x: x + shelf_length] = True
    grid_id = f"warehouse-{width}x{height}-l{shelf_length}-w{shelf_width}-a{aisle_width}-s{seed}"
    return _finish(gen, occ, grid_id, rng)


def cluttered_rectangles(width: int, height: int, n_rects: int, max_size: int,
                         seed: int) -> GeneratedMap:
    """``n_rects`` blocked axis-aligned rectangles, sides uniform in [1, max_size], at uniform
    random places (they may overlap; parts outside the map are cut off)."""
    gen = "cluttered_rectangles"
    width, height, seed = _check_size(gen, width, height, seed)
    n_rects = _check_int(gen, "n_rects", n_rects, 0)
    max_size = _check_int(gen, "max_size", max_size, 1, max(width, height))
    rng = np.random.default_rng(seed)
    occ = np.zeros((height, width), dtype=bool)
    for _ in range(n_rects):
        w, h = (int(v) for v in rng.integers(1, max_size + 1, size=2))
        x, y = int(rng.integers(width)), int(rng.integers(height))
        occ[y: y + h, x: x + w] = True
    grid_id = f"rects-{width}x{height}-n{n_rects}-m{max_size}-s{seed}"
    return _finish(gen, occ, grid_id, rng)


GENERATORS: dict[str, Callable[..., GeneratedMap]] = {
    "uniform_random": uniform_random,
    "rooms": rooms,
    "maze": maze,
    "warehouse": warehouse,
    "cluttered_rectangles": cluttered_rectangles,
}


def generate(name: str, **kwargs: Any) -> GeneratedMap:
    """Call the generator registered as ``name`` (a key of GENERATORS) with ``kwargs``."""
    if name not in GENERATORS:
        raise ParameterError(f"unknown map generator {name!r}; known: {', '.join(GENERATORS)}")
    return GENERATORS[name](**kwargs)


def generate_cached(name: str, **kwargs: Any) -> GeneratedMap:
    """``generate(name, **kwargs)`` through the on-disk cache (``pathbench.cache``): keyed by
    the generator's name and arguments and the source of this module and ``grid`` (plus
    numpy's and scipy's versions, whose random streams and searches it uses), so a map is
    drawn once and every process after that reads it (a 2048 x 2048 map: seconds and
    hundreds of MB to draw, a few MB to read)."""
    import scipy

    from pathbench import cache

    version = cache.code_version(__name__, Grid.__module__)
    key = cache.content_key("map", version, generator=name, arguments=kwargs,
                            numpy=np.__version__, scipy=scipy.__version__)
    stored = cache.load("map", key)
    if stored is not None:
        h, w = (int(v) for v in stored["shape"])
        occ = np.unpackbits(stored["bits"], count=h * w).astype(bool).reshape(h, w)
        start, goal = (tuple(float(v) for v in stored[k]) for k in ("start", "goal"))
        return GeneratedMap(Grid(occ, id=str(stored["id"])), start, goal)  # type: ignore[arg-type]
    m = generate(name, **kwargs)
    occ = m.grid.occupancy
    cache.store("map", key, {"bits": np.packbits(occ.ravel()), "shape": np.array(occ.shape),
                             "start": np.array(m.start), "goal": np.array(m.goal),
                             "id": np.array(m.grid.id)})
    return m
