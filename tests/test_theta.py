"""Theta* and Lazy Theta*: valid paths, complete, and between the exact any-angle optimum and
the octile optimum."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from test_reference import queries

import pathbench as pb
from pathbench.reference import anyangle_optimum, octile_optimum

PLANNERS = ["theta_star", "lazy_theta_star"]


def check_bounds(grid: pb.Grid, name: str, s, g) -> pb.PlanResult:
    """Plan and check: valid, success iff a path exists, anyangle <= length <= octile."""
    result = pb.make(name).plan(grid, s, g)
    octile = octile_optimum(grid, s, g)
    anyangle = anyangle_optimum(grid, s, g)
    assert result.status in ("ok", "no_path"), result.info
    assert result.success == (anyangle < math.inf)
    assert result.info["movement"] == "any_angle"
    if result.success:
        assert pb.validate_path(grid, result.path, s, g)
        assert anyangle - 1e-9 <= result.length <= octile + 1e-9, (anyangle, result.length, octile)
    return result


@pytest.mark.parametrize("name", PLANNERS)
@settings(max_examples=500, deadline=None)
@given(query=queries(max_side=10))
def test_random_grids(name: str, query) -> None:
    grid, s, g = query
    check_bounds(grid, name, s, g)


@pytest.mark.parametrize("name", PLANNERS)
@settings(max_examples=50, deadline=None)
@given(query=queries(max_side=10))
def test_same_query_same_result(name: str, query) -> None:
    grid, s, g = query
    a = pb.make(name).plan(grid, s, g)
    b = pb.make(name).plan(grid, s, g)
    assert a.success == b.success and a.expansions == b.expansions
    assert np.array_equal(a.path, b.path)


@pytest.mark.parametrize("name", PLANNERS)
def test_straight_line_when_visible(name: str) -> None:
    grid = pb.Grid(np.zeros((8, 8), dtype=bool))
    result = pb.make(name).plan(grid, (5.4, 5.4), (0.3, 1.7))
    assert np.allclose(result.path, [(5.4, 5.4), (0.3, 1.7)])
    same_cell = pb.make(name).plan(grid, (5.4, 5.4), (5.9, 5.1))
    assert np.allclose(same_cell.path, [(5.4, 5.4), (5.9, 5.1)])


@pytest.mark.parametrize("name", PLANNERS)
def test_no_path(name: str) -> None:
    occ = np.zeros((5, 5), dtype=bool)
    occ[:, 2] = True
    result = pb.make(name).plan(pb.Grid(occ), (0.5, 0.5), (4.5, 4.5))
    assert not result.success and result.status == "no_path"


@pytest.mark.parametrize("name", PLANNERS)
@pytest.mark.parametrize("map_name", ["random-32-32-20", "room-32-32-4", "arena"])
def test_movingai_maps(movingai_dir: Path, name: str, map_name: str) -> None:
    grid = pb.load_map(movingai_dir / f"{map_name}.map")
    scen = movingai_dir / (f"{map_name}.map.scen" if map_name == "arena"
                           else f"{map_name}-random-1.scen")
    for sc in pb.load_scenarios(scen, grid)[::15]:
        result = check_bounds(grid, name, sc.start, sc.goal)
        assert result.success
        # an off-centre start and goal in the same cells
        check_bounds(grid, name, sc.start + (0.3, -0.2), sc.goal + (-0.4, 0.1))
