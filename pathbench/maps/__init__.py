"""Maps and benchmark queries: MovingAI ``.map`` / ``.scen`` I/O."""

from pathbench.maps.movingai import Scenario, load_map, load_scenarios, save_map

__all__ = ["Scenario", "load_map", "load_scenarios", "save_map"]
