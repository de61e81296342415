"""How much memory a job's process will take, estimated before anything is built, and the
bound on it: ``runner.memory_limit_mb``, the most any one process of the job may hold (a
worker over it during a trial is ended, pathbench/pool.py; a job whose own process is
estimated above it is refused here).

    per process = WORKSPACE_BYTES_PER_CELL x cells + maps x cells
    job process = per process + trials x (RECORD_BYTES + save_paths x PATH_POINT_BYTES x points)

The job's process and every worker build the env (its maps: one byte per cell) and plan on
one map at a time; the job's process also holds the records. The per-cell workspace is the
peak of building a map, whose octile graph (pathbench/maps/generators.py) grows with the
free cells: measured (tracemalloc, and peak RSS ``ru_maxrss`` of a fresh process) at 243
bytes per cell on an open 1024 x 1024 map and 136-195 on the shipped generators' 20% - 30%
obstacle maps, at 256 to 1024 cells a side; astar, theta_star and aco_improved peak below it
on the same maps. 256 bounds it (a test checks every generator on an open map). A trial in
the parent's store was measured with tracemalloc at 6.3 kB with 78 path points (about 1.3 kB
plus 64 bytes per point in the path lists); a grid path has at most width + height points
after tidying, so that is the bound used.
"""

from __future__ import annotations

from dataclasses import dataclass

from pathbench.errors import ConfigError
from pathbench.settings.env import EnvSettings
from pathbench.settings.runner import RunnerSettings

WORKSPACE_BYTES_PER_CELL = 256
RECORD_BYTES = 2048
PATH_POINT_BYTES = 64
GIB = 1024**3


MIB = 1024**2


@dataclass(frozen=True)
class MemoryEstimate:
    """Bytes the job's own process is expected to need, in its parts (a worker needs
    ``workspace``)."""

    workspace: int
    records: int

    @property
    def total(self) -> int:
        return self.workspace + self.records


def estimate(env: EnvSettings, runner: RunnerSettings) -> MemoryEstimate:
    """Memory of the job's process: the maps and planning workspace, and every record."""
    trials = env.n_scenarios * runner.trials
    path_points = env.width + env.height if runner.save_paths else 0
    per_record = RECORD_BYTES + PATH_POINT_BYTES * path_points
    return MemoryEstimate(WORKSPACE_BYTES_PER_CELL * env.cells + env.n_maps * env.cells,
                          trials * per_record)


def check_memory(env: EnvSettings, runner: RunnerSettings) -> None:
    """Refuse a job whose process is estimated above ``runner.memory_limit_mb``, saying what
    to shrink (no bound when it is null)."""
    if runner.memory_limit_mb is None:
        return
    est = estimate(env, runner)
    if est.total <= runner.memory_limit_mb * MIB:
        return
    trials = env.n_scenarios * runner.trials
    raise ConfigError(
        f"this job's process would need about {est.total / GIB:.1f} GiB, above "
        f"runner.memory_limit_mb = {runner.memory_limit_mb:g} (MiB, for any one process): "
        f"{est.workspace / GIB:.1f} GiB for {env.cells:,} map cells, "
        f"{est.records / GIB:.1f} GiB for {trials:,} trials "
        f"({env.n_scenarios:,} scenario(s) x runner.trials = {runner.trials:,}); shrink the map "
        f"(env.params.width/height), runner.trials or env.select, or raise "
        f"runner.memory_limit_mb")
