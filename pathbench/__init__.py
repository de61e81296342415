"""pathbench: a benchmark suite for mobile-robot path planning.

>>> import numpy as np, pathbench as pb
>>> grid = pb.Grid(np.zeros((8, 8), dtype=bool), id="empty-8")
>>> res = pb.make("astar").plan(grid, (0.5, 0.5), (7.5, 3.5), rng=np.random.default_rng(0))
>>> res.success, round(res.length, 6)
(True, 8.242641)
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# Public names and the module each lives in, imported on first use (PEP 562), so that
# ``import pathbench.report`` or ``import pathbench.results`` loads no planner or kernel.
_EXPORTS = {
    "InvalidQueryError": "pathbench.errors", "MapFormatError": "pathbench.errors",
    "ScenarioFormatError": "pathbench.errors",
    "ParameterError": "pathbench.errors", "PathbenchError": "pathbench.errors",
    "UnknownPlannerError": "pathbench.errors", "Grid": "pathbench.grid",
    "Scenario": "pathbench.maps", "load_map": "pathbench.maps",
    "load_scenarios": "pathbench.maps", "save_map": "pathbench.maps",
    "Param": "pathbench.planners", "Planner": "pathbench.planners",
    "PlanResult": "pathbench.planners", "list_planners": "pathbench.planners",
    "make": "pathbench.planners", "planner_class": "pathbench.planners",
    "register": "pathbench.planners", "PathCheck": "pathbench.validation",
    "validate_path": "pathbench.validation",
    "data_path": "pathbench.datasets",
}
_SUBMODULES = ("plot",)  # ``pb.plot.map``, ``pb.plot.path``

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f"pathbench.{name}")
    raise AttributeError(f"module 'pathbench' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS, *_SUBMODULES])
