"""Planners. Importing this package imports every module in it, which registers the built-ins."""

import importlib
import pkgutil

from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.params import Param
from pathbench.planners.registry import list_planners, make, planner_class, register

_INFRASTRUCTURE = {"base", "params", "registry"}
for _module in pkgutil.iter_modules(__path__):
    if _module.name not in _INFRASTRUCTURE and not _module.name.startswith("_"):
        importlib.import_module(f"{__name__}.{_module.name}")

__all__ = ["Param", "PlanResult", "Planner", "list_planners", "make", "planner_class", "register"]
