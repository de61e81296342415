"""A third-party planner package, installed through the ``pathbench.planners`` entry point, whose
planners misbehave on purpose: the fault campaign of docs/reliability.md runs them through the CLI.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

FAULTY = {
    "pb_segfault": "Segfaults",
    "pb_os_exit": "OsExit",
    "pb_sys_exit": "SysExit",
    "pb_interrupt": "Interrupts",
    "pb_hang_python": "HangsInPython",
    "pb_hang_native": "HangsInNative",
    "pb_hang_warmup": "HangsInWarmup",
    "pb_slow": "Slow",
    "pb_memory_hog": "HogsMemoryOnHalfTheSeeds",
}

_SOURCE = '''
    """Planners that fail in every way a planner can: the supervisor must turn each into a row."""
    import ctypes
    import os
    import sys
    import time

    import numba
    import numpy as np

    import pathbench as pb


    @numba.njit(cache=False)
    def _spin(flag):
        n = 0
        while flag[0] == 0:  # never changes: a loop in native code that no signal interrupts
            n += 1
        return n


    class Segfaults(pb.Planner):
        def _plan(self, grid, start, goal, rng):
            ctypes.string_at(0)


    class OsExit(pb.Planner):
        def _plan(self, grid, start, goal, rng):
            os._exit(7)


    class SysExit(pb.Planner):
        def _plan(self, grid, start, goal, rng):
            sys.exit(3)


    class Interrupts(pb.Planner):
        def _plan(self, grid, start, goal, rng):
            raise KeyboardInterrupt


    class HangsInPython(pb.Planner):
        def warmup(self):
            pass  # the default warm-up plans a 4 x 4 map: this planner hangs in the trial

        def _plan(self, grid, start, goal, rng):
            while True:
                pass


    class HangsInWarmup(HangsInPython):
        warmup = pb.Planner.warmup  # hangs on the warm-up query


    class HangsInNative(pb.Planner):
        def warmup(self):
            _spin(np.ones(1, dtype=np.int64))  # compile outside the time limit

        def _plan(self, grid, start, goal, rng):
            _spin(np.zeros(1, dtype=np.int64))


    def hogs(rng):
        """Whether HogsMemoryOnHalfTheSeeds hogs on a trial whose stream is ``rng``."""
        return int(rng.integers(2)) == 0


    class HogsMemoryOnHalfTheSeeds(pb.Planner):
        """On half the seeds, allocates 64 MiB blocks (every page touched) and keeps them, up
        to 4 GiB, far past any limit the tests set; on the others, A*'s path."""
        stochastic = True

        def warmup(self):
            pb.make("astar").warmup()

        def _plan(self, grid, start, goal, rng):
            if hogs(rng):
                blocks = []
                for _ in range(64):
                    block = np.empty(64 * 2**20, dtype=np.uint8)
                    block[::4096] = 1  # touch every page: resident, not just reserved
                    blocks.append(block)
                    time.sleep(0.005)
            return pb.make("astar").plan(grid, start, goal)


    class Slow(pb.Planner):
        """A straight line after a pause: trials long enough for two runs to overlap."""
        movement = "any_angle"

        def _plan(self, grid, start, goal, rng):
            time.sleep(0.3)
            return pb.PlanResult(True, np.vstack([start, goal]))
'''


def install(folder: Path, broken: bool = False) -> Path:
    """Write the package and its ``.dist-info`` into ``folder`` (put it on PYTHONPATH).

    ``broken`` adds an entry point whose module fails to import.
    """
    info = folder / "faulty_planners-0.1.dist-info"
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: faulty-planners\nVersion: 0.1\n")
    lines = [f"{name} = faulty_planners:{cls}" for name, cls in FAULTY.items()]
    if broken:
        lines.append("pb_broken = pb_no_such_module:Planner")
    (info / "entry_points.txt").write_text("[pathbench.planners]\n" + "\n".join(lines) + "\n")
    (folder / "faulty_planners.py").write_text(textwrap.dedent(_SOURCE))
    return folder
