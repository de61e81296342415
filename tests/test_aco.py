"""aco and aco_improved (Sun & Wang 2021, eqs 1, 5-8): against a plain-Python reference of the
documented algorithm, on MovingAI maps, on the paper's environments, and at the edges."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pathbench as pb
from pathbench.errors import ParameterError
from pathbench.kernels.aco import legal_moves
from pathbench.kernels.aco_loops import remove_loops_colony
from pathbench.kernels.aco_pheromone import set_on_path, update_pheromone
from pathbench.maps.movingai import load_map, load_scenarios
from pathbench.maps.paper import env1, env2, parse_picture
from pathbench.planners.aco import IMPROVEMENT_PARAMS
from pathbench.reference import anyangle_optimum, octile_optimum
from tests.brute_force import legal_move, octile_distance

Cell = tuple[int, int]
SWITCHES = ("seed_pheromone", "random_selection", "reward_penalty")
ALL_OFF = dict.fromkeys(SWITCHES, False)
# The kernel's neighbour order (pathbench.kernels.octile.DX/DY): the reference must try
# moves in the same order to make the same roulette draws.
ORDER = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))

# A cup open towards the start: goal-greedy ants walk in and get stuck at its bottom.
CUP = parse_picture("""
...............
...............
....#######....
..........#....
..........#....
.S........#..G.
..........#....
..........#....
....#######....
...............
...............
""", "cup")
CUP_QUERY = ((1.5, 5.5), (13.5, 5.5))
# The start sits in a pocket that opens away from the goal: the direction-pruned
# sync_bidir_astar cannot leave it, so seeding falls back to A*.
POCKET = parse_picture("""
...........
.########..
.......#...
...S...#..G
.......#...
.########..
...........
""", "pocket")
POCKET_QUERY = ((3.5, 3.5), (10.5, 3.5))
WALLED = parse_picture("""
.....#.....
.....#.....
.....#.....
.....#.....
""", "walled")
WALLED_QUERY = ((1.5, 1.5), (9.5, 2.5))


# ----------------------------------------------------------------- the reference

def path_cells(path: np.ndarray) -> list[Cell]:
    """The chain of cells of a grid path (exact start, cell centres, exact goal)."""
    cells = [tuple(int(v) for v in np.floor(p)) for p in path]
    return [c for i, c in enumerate(cells) if i == 0 or c != cells[i - 1]]


def chain_length(cells: list[Cell]) -> float:
    return sum(math.sqrt(2.0) if a[0] != b[0] and a[1] != b[1] else 1.0
               for a, b in zip(cells, cells[1:], strict=False))


def without_loops(occ: np.ndarray, cells: list[Cell]) -> list[Cell]:
    """Loop removal as documented: from each kept cell, jump to the latest later cell of
    the chain that is one legal move away."""
    out, i = [cells[0]], 0
    while i < len(cells) - 1:
        i = max(j for j in range(i + 1, len(cells)) if legal_move(occ, cells[i], cells[j]))
        out.append(cells[i])
    return out


def reference_colony(occ: np.ndarray, start: np.ndarray, goal: np.ndarray,
                     p: dict, rng: np.random.Generator) -> tuple[list[Cell], list[float], dict]:
    """The algorithm of the planners' docstrings in plain Python, pheromone in a dict keyed
    by directed edge (a, b) or undirected edge {a, b}. Draws the same random numbers as the
    planner: one seed per iteration from ``rng``, then numpy's legacy Mersenne Twister
    (numba's generator is the same one). Returns the best chain of cells ([] if none), the
    convergence curve and counts of steps, stuck events and dead ants (which every draw
    and every tau affects)."""
    h, w = occ.shape
    s, g = pb.Grid.cell_of(start), pb.Grid.cell_of(goal)
    free = [(x, y) for y in range(h) for x in range(w) if not occ[y, x]]

    def edge(a: Cell, b: Cell) -> tuple | frozenset:
        return (a, b) if p["pheromone"] == "directed" else frozenset((a, b))

    edges = {edge(a, (a[0] + dx, a[1] + dy)) for a in free for dx, dy in ORDER
             if legal_move(occ, a, (a[0] + dx, a[1] + dy))}
    tau = dict.fromkeys(edges, p["C"])
    if p["seed_pheromone"]:
        r = pb.make("sync_bidir_astar").plan(pb.Grid(occ), start, goal)
        if not r.success:
            return [], [], {}
        cells = path_cells(r.path)
        for a, b in zip(cells, cells[1:], strict=False):
            tau[edge(a, b)] = p["k"] * p["C"]
    eta = {c: max(math.hypot(c[0] - g[0], c[1] - g[1]), 0.5) ** -p["beta"] for c in free}
    q1 = p["q1"] if p["random_selection"] else 0.0
    ends = math.dist(start, (s[0] + 0.5, s[1] + 0.5)) + math.dist(goal, (g[0] + 0.5, g[1] + 0.5))
    best, best_len, curve = [], math.inf, []
    counts = {"ant_steps": 0, "stuck_events": 0, "dead_ants": 0}
    n_iter = p["n_iterations"]
    for t in range(1, n_iter + 1):
        rs = np.random.RandomState(int(rng.integers(2**32)))
        walks: list[list[Cell] | None] = []
        for _ in range(p["n_ants"]):
            path, seen, state = [s], {s}, "reached" if s == g else "walking"
            while state == "walking":
                counts["ant_steps"] += 1
                cur = path[-1]
                options = [(cur[0] + dx, cur[1] + dy) for dx, dy in ORDER
                           if legal_move(occ, cur, (cur[0] + dx, cur[1] + dy))
                           and (cur[0] + dx, cur[1] + dy) not in seen]
                if not options:
                    counts["stuck_events"] += 1
                    if p["stuck"] == "die":
                        state = "dead"
                    elif len(path) == 1:
                        return best, curve, counts  # the goal is unreachable
                    else:
                        path.pop()
                    continue
                weights = [(tau[edge(cur, c)] if p["alpha"] == 1.0
                            else tau[edge(cur, c)] ** p["alpha"]) * eta[c] for c in options]
                if q1 > 0.0 and rs.random_sample() <= q1:
                    i = min(int(rs.random_sample() * len(options)), len(options) - 1)
                else:
                    u, total = rs.random_sample(), sum(weights)
                    if total > 0.0:
                        acc, i = 0.0, len(options) - 1
                        for j, wj in enumerate(weights):
                            acc += wj
                            if acc > u * total:
                                i = j
                                break
                    else:
                        i = min(int(u * len(options)), len(options) - 1)
                path.append(options[i])
                seen.add(options[i])
                if options[i] == g:
                    state = "reached"
            if state == "reached" and p["loop_removal"]:
                path = without_loops(occ, path)
            walks.append(path if state == "reached" else None)
            counts["dead_ants"] += state == "dead"
        lengths = [chain_length(c) if c is not None else math.inf for c in walks]
        ok = [k for k, c in enumerate(walks) if c is not None]
        for e in tau:
            tau[e] *= 1.0 - p["rho"]
        for k in ok:
            if len(walks[k]) > 1:
                for a, b in zip(walks[k], walks[k][1:], strict=False):
                    tau[edge(a, b)] += p["Q"] / lengths[k]
        if ok:
            kb = min(ok, key=lambda k: (lengths[k], k))
            kw = max(ok, key=lambda k: (lengths[k], -k))
            if lengths[kb] < best_len - 1e-9:
                best, best_len = walks[kb], lengths[kb]
            if p["reward_penalty"]:
                fade = p["a"] * (math.cos(math.pi * t / n_iter) + 1.0) / 2.0 * p["Q"]
                for k, sign in ((kb, 1.0), (kw, -1.0)):
                    if lengths[k] > 0 and (sign > 0 or lengths[kw] > lengths[kb]):
                        for a, b in zip(walks[k], walks[k][1:], strict=False):
                            tau[edge(a, b)] += sign * fade / lengths[k]
        if p["reward_penalty"]:
            for e in tau:
                tau[e] = min(max(tau[e], p["tau_min"]), p["tau_max"])
        curve.append(best_len + ends)
    return best, curve, counts


@st.composite
def colonies(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    """A grid up to 8 x 8 with 0-40 % blocked cells, a free start and goal, and settings."""
    h, w = draw(st.integers(1, 8)), draw(st.integers(1, 8))
    noise = draw(arrays(np.float64, (h, w), elements=st.floats(0.0, 1.0)))
    occ = noise > 1.0 - draw(st.floats(0.0, 0.4))
    free = [(x, y) for y in range(h) for x in range(w) if not occ[y, x]]
    if not free:
        occ[0, 0], free = False, [(0, 0)]
    points = []
    for _ in range(2):
        x, y = draw(st.sampled_from(free))
        points.append(np.array([x + draw(st.floats(0.01, 0.99)), y + draw(st.floats(0.01, 0.99))]))
    choices = {"alpha": [1.0, 0.5, 2.0], "beta": [0.0, 2.0, 12.0], "rho": [0.0, 0.2, 1.0],
               "Q": [10.0], "C": [0.1, 1.0], "stuck": ["backtrack", "die"], "k": [2.0, 50.0],
               "q1": [0.0, 0.3, 1.0], "a": [0.0, 5.0], "tau_min": [0.001, 0.5],
               "tau_max": [2.0, 1000.0], "pheromone": ["directed", "undirected"],
               "loop_removal": [False, True]}
    p = {name: draw(st.sampled_from(values)) for name, values in choices.items()}
    p.update(n_ants=draw(st.integers(1, 5)), n_iterations=draw(st.integers(1, 5)))
    p.update({s: draw(st.booleans()) for s in SWITCHES})
    return occ, points[0], points[1], p


@settings(max_examples=250, deadline=None)
@given(case=colonies(), seed=st.integers(0, 2**32 - 1))
def test_planner_matches_the_plain_python_reference(case, seed):
    occ, start, goal, p = case
    grid = pb.Grid(occ)
    res = pb.make("aco_improved", **p).plan(grid, start, goal, rng=seed)
    cells, curve, counts = reference_colony(occ, start, goal, p, np.random.default_rng(seed))
    exists = math.isfinite(octile_distance(occ, grid.cell_of(start), grid.cell_of(goal)))
    assert res.success == bool(cells)
    if p["stuck"] == "backtrack":  # a back-tracking ant always finds a reachable goal
        assert res.success == exists
    else:
        assert exists or not res.success
    if not res.success:
        assert res.status == "no_path"
        return
    assert path_cells(res.path) == cells
    assert all(legal_move(occ, a, b) for a, b in zip(cells, cells[1:], strict=False))
    assert len(set(cells)) == len(cells)  # the tabu list: no cell twice
    if p["loop_removal"]:  # no loop closed by one move is left
        assert not any(legal_move(occ, cells[i], cells[j])
                       for i in range(len(cells)) for j in range(i + 2, len(cells)))
    assert {key: res.info[key] for key in counts} == counts
    np.testing.assert_allclose(res.convergence, curve, rtol=0, atol=1e-9)
    assert res.length == pytest.approx(curve[-1], abs=1e-9)
    assert res.length >= octile_optimum(grid, start, goal) - 1e-9


# ----------------------------------------------------------------- hand-checked kernels

# Direction indices (pathbench.kernels.octile.DX/DY, as ORDER above): 0 = +x, 2 = -x,
# 4 = (+1, +1), 6 = (-1, -1).
R2 = 1.0 + math.sqrt(2.0)


@pytest.mark.parametrize("directed", [True, False])
def test_one_deposit_on_a_3x3_grid(directed):
    """Cells (0, 0) -> (1, 1) -> (2, 1) are 0 -> 4 -> 5 (c = 3 y + x), length 1 + sqrt 2.
    With C = 1, rho = 0.2 and Q = 10 every edge evaporates to 0.8 and the path's edges get
    10 / (1 + sqrt 2) = 4.142...: directed, tau[0, 4] and tau[4, 0] only; undirected also
    the way back, tau[4, 6] (4 -> 0) and tau[5, 2] (5 -> 4)."""
    tau = np.ones((9, 8))
    update_pheromone(tau, np.array([[0, 4, 5]]), np.array([3]), np.array([R2]), 0.2, 10.0, 3,
                     directed, -1, 0.0, -1, 0.0, False, 0.0, 1.0)
    expected = np.full((9, 8), 0.8)
    deposit = 10.0 / R2
    expected[0, 4] = expected[4, 0] = 0.8 + deposit
    if not directed:
        expected[4, 6] = expected[5, 2] = 0.8 + deposit
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-12)
    assert deposit == pytest.approx(4.1421356, abs=1e-7)


@pytest.mark.parametrize("directed", [True, False])
def test_seeding_a_3x3_grid(directed):
    """Eq 1 on the same chain: its edges are set to k C = 50, the way back too if undirected."""
    tau = np.ones((9, 8))
    set_on_path(tau, np.array([0, 4, 5]), 3, 50.0, 3, directed)
    expected = np.ones((9, 8))
    expected[0, 4] = expected[4, 0] = 50.0
    if not directed:
        expected[4, 6] = expected[5, 2] = 50.0
    np.testing.assert_array_equal(tau, expected)


def _chain(cells: list[Cell], w: int) -> np.ndarray:
    return np.array([y * w + x for x, y in cells], dtype=np.int64)


@pytest.mark.parametrize(("blocked", "expected"), [
    # free 4 x 3 grid: (0,1)-(1,0) is a diagonal, so are (1,0)-(2,1) and (2,1)-(3,2)
    ((), [(0, 1), (1, 0), (2, 1), (3, 2)]),
    # (1, 1) blocked: the first two diagonals would cut its corner, the third stays
    (((1, 1),), [(0, 1), (0, 0), (1, 0), (2, 0), (2, 1), (3, 2)]),
])
def test_loop_removal_on_a_hand_made_walk(blocked, expected):
    occ = np.zeros((3, 4), bool)
    for x, y in blocked:
        occ[y, x] = True
    walk = [(0, 1), (0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (3, 2)]  # length 6
    paths = np.zeros((2, 12), np.int64)
    paths[0, :7] = _chain(walk, 4)
    paths[1, :3] = 99  # an ant that did not arrive (n_cells 0) is left alone
    n_cells, lengths = np.array([7, 0]), np.array([6.0, np.inf])
    remove_loops_colony(legal_moves(occ), 4, paths, n_cells, lengths, np.full(occ.size, -1))
    assert n_cells.tolist() == [len(expected), 0]
    assert paths[0, :n_cells[0]].tolist() == _chain(expected, 4).tolist()
    assert lengths[0] == pytest.approx(chain_length(expected), abs=1e-12)
    assert lengths[0] == pytest.approx(3 * math.sqrt(2.0) if not blocked else 4 + math.sqrt(2.0))
    assert paths[1, :3].tolist() == [99, 99, 99] and lengths[1] == np.inf


# ----------------------------------------------------------------- real maps

def long_scenarios(movingai_dir, name: str, scen: str, n: int) -> tuple[pb.Grid, list]:
    grid = load_map(movingai_dir / f"{name}.map")
    scenarios = load_scenarios(movingai_dir / scen, grid)
    return grid, sorted(scenarios, key=lambda s: -s.optimal_length)[:n]


@pytest.mark.parametrize("planner", ["aco", "aco_improved"])
@pytest.mark.parametrize(("name", "scen"), [
    ("random-32-32-20", "random-32-32-20-random-1.scen"),
    ("room-32-32-4", "room-32-32-4-random-1.scen"),
    ("arena", "arena.map.scen"),
    ("random-64-64-20", "random-64-64-20-random-1.scen"),
])
def test_valid_grid_paths_on_movingai_maps(movingai_dir, planner, name, scen):
    grid, scenarios = long_scenarios(movingai_dir, name, scen, 3)
    for i, sc in enumerate(scenarios):
        res = pb.make(planner).plan(grid, sc.start, sc.goal, rng=i)
        assert res.success and res.status == "ok", (sc, res.info)
        cells = path_cells(res.path)
        assert cells[0] == sc.start_cell and cells[-1] == sc.goal_cell
        assert all(legal_move(grid.occupancy, a, b) for a, b in zip(cells, cells[1:], strict=False))
        assert len(set(cells)) == len(cells)
        assert res.length >= sc.optimal_length - 1e-6  # the published octile optimum
        assert res.length == pytest.approx(chain_length(cells), abs=1e-9)
        assert res.info["dead_ants"] == 0  # back-tracking ants always arrive


def test_same_seed_same_result_also_in_another_process():
    e = env1()
    results = [pb.make(name).plan(e.grid, e.start, e.goal, rng=seed)
               for name in ("aco", "aco_improved") for seed in (3, 3, 4)]
    for a, b in (results[0:2], results[3:5]):
        np.testing.assert_array_equal(a.path, b.path)
        np.testing.assert_array_equal(a.convergence, b.convergence)
        assert a.info == b.info
    assert not np.array_equal(results[0].convergence, results[2].convergence)
    code = ("import json, pathbench as pb; from pathbench.maps.paper import env1; e = env1(); "
            "r = pb.make('aco_improved').plan(e.grid, e.start, e.goal, rng=3); "
            "print(json.dumps([r.path.tolist(), r.convergence.tolist()]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=300)
    path, curve = json.loads(out.stdout)
    np.testing.assert_array_equal(np.array(path), results[3].path)
    np.testing.assert_array_equal(np.array(curve), results[3].convergence)


@pytest.mark.parametrize("loop_removal", [False, True])
@pytest.mark.parametrize("pheromone", ["directed", "undirected"])
@pytest.mark.parametrize("env", [env1, env2], ids=["env1", "env2"])
def test_all_switches_off_is_aco(env, pheromone, loop_removal):
    e = env()
    common = {"pheromone": pheromone, "loop_removal": loop_removal}
    for seed in range(3):
        a = pb.make("aco", **common).plan(e.grid, e.start, e.goal, rng=seed)
        b = pb.make("aco_improved", **ALL_OFF, **common).plan(e.grid, e.start, e.goal, rng=seed)
        np.testing.assert_array_equal(a.path, b.path)
        np.testing.assert_array_equal(a.convergence, b.convergence)
        assert a.info == b.info


@pytest.mark.parametrize("switch", SWITCHES)
def test_each_switch_alone_changes_the_run(switch):
    e = env1()
    off = pb.make("aco_improved", **ALL_OFF).plan(e.grid, e.start, e.goal, rng=0)
    on = pb.make("aco_improved", **(ALL_OFF | {switch: True})).plan(e.grid, e.start, e.goal, rng=0)
    assert on.info["ant_steps"] != off.info["ant_steps"]  # some walk went differently
    assert (on.info["seed_expansions"] > 0) == (switch == "seed_pheromone")


@pytest.mark.parametrize("pheromone", ["directed", "undirected"])
@pytest.mark.parametrize("env", [env1, env2], ids=["env1", "env2"])
def test_lengths_on_the_paper_envs_are_never_below_the_optimum(env, pheromone):
    e = env()
    optimum = octile_optimum(e.grid, e.start, e.goal)
    for name in ("aco", "aco_improved"):
        planner = pb.make(name, pheromone=pheromone)
        for seed in range(3):
            res = planner.plan(e.grid, e.start, e.goal, rng=seed)
            assert res.success and res.length >= optimum - 1e-9


def test_undirected_trails_lead_ants_back_on_an_empty_map():
    """docs/aco.md's reason for the directed default: with both halves of an edge written,
    a trail also points back to the start. Corner to corner on an empty 32 x 32 map (octile
    optimum 43.84) directed runs are within 3 % of it, undirected ones 8-20 % over it."""
    grid = pb.Grid(np.zeros((32, 32), bool))
    query = ((0.5, 0.5), (31.5, 31.5))
    optimum = octile_optimum(grid, *query)
    mean = {mode: np.mean([pb.make("aco", pheromone=mode).plan(grid, *query, rng=s).length
                           for s in range(5)]) for mode in ("directed", "undirected")}
    assert mean["directed"] < 1.03 * optimum < 1.05 * optimum < mean["undirected"]


def test_result_fields():
    e = env2()
    res = pb.make("aco_improved", n_iterations=12).plan(e.grid, e.start, e.goal, rng=5)
    curve = res.convergence
    assert res.iterations == 12 and curve.shape == (12,)
    assert np.all(np.diff(curve) <= 0)
    assert curve[-1] == pytest.approx(res.length, abs=1e-9)
    t = res.info["best_iteration"]
    assert 1 <= t <= 12 and curve[t - 1] == curve[-1] and (t == 1 or curve[t - 2] > curve[-1])
    assert res.expansions == res.info["ant_steps"] > 0
    assert res.info["movement"] == "octile" and res.info["seed_fallback"] is None
    assert res.info["seed_length"] == pytest.approx(
        pb.make("sync_bidir_astar").plan(e.grid, e.start, e.goal).length)


def test_seeding_records_the_fallback_to_astar():
    grid = pb.Grid(POCKET)
    res = pb.make("aco_improved").plan(grid, *POCKET_QUERY, rng=0)
    assert res.success and res.info["seed_fallback"] == "astar"


def test_shortcut_only_shortens_and_is_any_angle():
    e = env1()
    plain = pb.make("aco").plan(e.grid, e.start, e.goal, rng=2)
    short = pb.make("aco", shortcut=True).plan(e.grid, e.start, e.goal, rng=2)
    assert short.success and short.info["movement"] == "any_angle"
    assert plain.info["movement"] == "octile" and pb.make("aco").movement == "octile"
    assert anyangle_optimum(e.grid, e.start, e.goal) - 1e-9 <= short.length < plain.length
    assert len(short.path) < len(plain.path)
    np.testing.assert_array_equal(short.convergence, plain.convergence)  # same colony


# ----------------------------------------------------------------- edges

@pytest.mark.parametrize("planner", ["aco", "aco_improved"])
@pytest.mark.parametrize("stuck", ["backtrack", "die"])
def test_unreachable_goal_is_a_failure(planner, stuck):
    res = pb.make(planner, stuck=stuck).plan(pb.Grid(WALLED), *WALLED_QUERY, rng=0)
    assert not res.success and res.status == "no_path"
    assert "no path" in res.info["reason"] or "no ant" in res.info["reason"]
    if planner == "aco" and stuck == "die":  # every ant of every iteration dies
        assert res.info["all_dead_iterations"] == list(range(1, 31))
        assert res.info["dead_ants"] == 600 and res.iterations == 30
        assert np.all(np.isinf(res.convergence))
    if planner == "aco" and stuck == "backtrack":  # the first exhausted ant proves it
        assert res.iterations == 1 and "not reachable" in res.info["reason"]


def test_dead_ends_both_stuck_modes():
    grid = pb.Grid(CUP)
    optimum = octile_optimum(grid, *CUP_QUERY)
    back = pb.make("aco", stuck="backtrack").plan(grid, *CUP_QUERY, rng=0)
    die = pb.make("aco", stuck="die").plan(grid, *CUP_QUERY, rng=0)
    assert back.success and die.success
    assert back.length >= optimum - 1e-9 and die.length >= optimum - 1e-9
    assert back.info["stuck_ants"] > 0 and back.info["dead_ants"] == 0
    assert back.info["stuck_events"] >= back.info["stuck_ants"]
    assert die.info["dead_ants"] == die.info["stuck_ants"] == die.info["stuck_events"] > 0
    assert die.info["dead_ants"] < 600


def test_iterations_in_which_every_ant_dies_are_recorded():
    grid = pb.Grid(CUP)
    res = pb.make("aco", stuck="die", n_ants=1).plan(grid, *CUP_QUERY, rng=0)
    dead = res.info["all_dead_iterations"]
    assert res.success and 0 < len(dead) < 30 and res.info["dead_ants"] == len(dead)
    for t in dead:  # no ant arrived, so the best length did not change
        assert res.convergence[t - 1] == (res.convergence[t - 2] if t > 1 else math.inf)


def test_start_and_goal_in_one_cell():
    grid = pb.Grid(CUP)
    res = pb.make("aco_improved").plan(grid, (5.2, 5.2), (5.8, 5.6), rng=0)
    assert res.success and res.length == pytest.approx(math.dist((5.2, 5.2), (5.5, 5.5))
                                                       + math.dist((5.5, 5.5), (5.8, 5.6)))


@pytest.mark.parametrize(("planner", "params", "message"), [
    ("aco", {"n_ants": 0}, "'n_ants' = 0 is not allowed; expected an integer in [1, 10000]"),
    ("aco", {"rho": 1.5}, "'rho' = 1.5 is not allowed; expected a number in [0, 1]"),
    ("aco", {"Q": -1.0}, "'Q' = -1.0 is not allowed; expected a number in (0, inf)"),
    ("aco", {"stuck": "crawl"}, "expected one of 'backtrack', 'die'"),
    ("aco", {"k": 2.0}, "planner 'aco' has no parameter 'k'"),
    ("aco", {"pheromone": "both"}, "expected one of 'directed', 'undirected'"),
    ("aco", {"loop_removal": 1}, "expected true or false"),
    ("aco_improved", {"k": 1.0}, "'k' = 1.0 is not allowed; expected a number in (1, 1000]"),
    ("aco_improved", {"q1": -0.1}, "'q1' = -0.1 is not allowed"),
    ("aco_improved", {"random_selection": "yes"}, "expected true or false"),
    ("aco_improved", {"tau_min": 5.0, "tau_max": 2.0}, "tau_min = 5.0 must be below tau_max = 2.0"),
    ("aco_improved", {"n_ant": 5}, "did you mean 'n_ants'?"),
])
def test_bad_parameters(planner, params, message):
    with pytest.raises(ParameterError) as err:
        pb.make(planner, **params)
    assert message in str(err.value)


def test_improved_params_extend_aco():
    aco, improved = pb.planner_class("aco"), pb.planner_class("aco_improved")
    assert set(improved.param_spec) == set(aco.param_spec) | set(IMPROVEMENT_PARAMS)
    assert set(SWITCHES) <= set(IMPROVEMENT_PARAMS)
    assert aco.stochastic and improved.stochastic
