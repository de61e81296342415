"""The paper's improved global search: synchronous bidirectional A* with direction pruning."""

from __future__ import annotations

import math

import numpy as np

from pathbench.grid import Grid
from pathbench.kernels.astar import astar_search
from pathbench.kernels.sync_bidir_astar import sync_bidir_search
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.grid_search import cells_to_path
from pathbench.planners.params import Param
from pathbench.planners.registry import register

_NOT_MET = ("the two searches did not meet: both OPEN lists ran dry under direction "
            "pruning (D(n) < min_cos), which can cut off every path")


@register("sync_bidir_astar")
class SyncBidirAStar(Planner):
    """Synchronous bidirectional A* with direction evaluation (Sun & Wang 2021, 2.1-2.2).

    Moves are the 8-connected cell moves without corner cutting, as for ``astar``; the
    path is a contiguous chain of cell centres, the seed R of the improved ACO (eq 1).
    The printed text (Fig. 1 is lost) leaves several forks; pathbench reads them so:

    1. Synchronous steps (Fig. 1 text). Each step expands one node of the forward search
       from the start, then one of the backward search from the goal. "The previous
       node of the current node in both directions is used as the target node for the
       opposite direction" (S_3 aims at e_2, e_4 at S_3): in step k the forward heuristic
       aims at the node the backward search expanded in step k - 1, and vice versa; both
       targets are fixed at the start of the step (step 1 aims at the goal and the start).
    2. Heuristic: octile distance to that target. With ``retarget`` (default) every
       OPEN node's f is evaluated against the current target when the next node is
       chosen; with ``retarget`` False f is computed once, against the target of the
       step in which the node entered OPEN (the cheaper heap-style reading; its paths
       are longer: about 4 % over the optimum on random-32-32-20 scenario set 1, against
       about 1 % for the default). Ties on f go to the larger g, then to the smaller
       cell index y * W + x.
    3. Meeting: when a side expands a node with a (legal) neighbour already closed by
       the other side, the searches stop. Among such neighbours the one with the least
       step cost plus the other side's g is taken (ties: smaller cell index); it is
       ``info["meeting_cell"]``. The connecting move is not subject to pruning. The
       first meeting is not optimal in general: paths may be longer than the octile
       optimum even without pruning, even on an empty map.
    4. Direction evaluation (eqs 2-4): D(n) = cos(theta), theta the angle between the
       move (parent -> child) and the reference vector from the exact start point to the
       exact goal point (world coordinates); the backward search uses goal -> start. A
       child with D(n) < ``min_cos`` is not put on OPEN from that parent (the paper
       keeps D(n) >= 0, so ``min_cos`` = 0). Pruning is per move: the same cell may
       still enter OPEN from another parent. Start and goal points that coincide give no
       reference vector and no pruning.
    5. A side whose OPEN is empty skips its turn; the search fails when both are empty.
    6. Pruning makes the search incomplete: on failure it falls back to plain A*
       (``pathbench.kernels.astar``) and records ``info["fallback"] = "astar"`` and
       ``info["fallback_reason"]``; with ``fallback`` False the failure's
       ``info["reason"]`` says the same. Without pruning (``direction_pruning`` False or
       ``min_cos`` = -1) the search is complete, so a failure proves there is no path
       and no fallback is run.

    ``expansions`` counts both searches plus the fallback's; ``info`` also holds
    ``forward_expansions``, ``backward_expansions`` and ``fallback_expansions``.
    """

    param_spec = {
        "direction_pruning": Param(True, "drop children with D(n) < min_cos (eqs 2-4)"),
        "min_cos": Param(0.0, "pruning threshold on D(n) = cos(theta); the paper uses 0",
                         low=-1.0, high=1.0),
        "fallback": Param(True, "run plain A* when the pruned searches fail to meet"),
        "retarget": Param(True, "re-evaluate OPEN's f against the moving target at every "
                                "selection (else keep the f computed at insertion)"),
    }

    def _plan(self, grid: Grid, start: np.ndarray, goal: np.ndarray,
              rng: np.random.Generator) -> PlanResult:
        (sx, sy), (gx, gy) = grid.cell_of(start), grid.cell_of(goal)
        rx, ry = float(goal[0] - start[0]), float(goal[1] - start[1])
        prune = (self.params["direction_pruning"] and self.params["min_cos"] > -1.0
                 and math.hypot(rx, ry) > 0.0)
        cells, meet, exp_f, exp_b = sync_bidir_search(
            grid.occupancy, sx, sy, gx, gy, rx, ry, self.params["min_cos"], prune,
            self.params["retarget"])
        w = grid.width
        info = {"forward_expansions": int(exp_f), "backward_expansions": int(exp_b),
                "meeting_cell": (int(meet % w), int(meet // w)) if meet >= 0 else None,
                "fallback": None, "fallback_expansions": 0}
        expansions = int(exp_f + exp_b)
        if len(cells) == 0 and prune and self.params["fallback"]:
            cells, exp_a = astar_search(grid.occupancy, sx, sy, gx, gy, 1.0)
            info.update(fallback="astar", fallback_reason=_NOT_MET, fallback_expansions=int(exp_a))
            expansions += int(exp_a)
        elif len(cells) == 0 and prune:
            info["reason"] = _NOT_MET
        if len(cells) == 0:
            return PlanResult.failure(expansions=expansions, **info)
        return PlanResult(True, cells_to_path(cells, start, goal), expansions=expansions, info=info)
