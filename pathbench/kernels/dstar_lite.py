"""D* Lite (Koenig & Likhachev 2002) on the 8-connected grid (numba).

D* Lite is LPA* (``kernels.lpa_star``) searched from the goal towards the robot: when the
robot has moved from ``last`` to ``target``, the heuristic of every queued key has shrunk by
at most h(last, target), so instead of re-keying the queue it adds that to the key modifier
``km`` (Fig. 3/4, "km = km + h(s_last, s_start)"), and an outdated key found at the top is
re-queued there (``lpa_star.compute_shortest_path``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from pathbench.kernels.lpa_star import compute_shortest_path, octile_counts, update_cells


@nb.njit(cache=True)
def dstar_lite_repair(blocked: np.ndarray, wp: int, val: np.ndarray, cnt: np.ndarray,
                      inq: np.ndarray, k1: np.ndarray, k2: np.ndarray, items: np.ndarray,
                      size: int, cells: np.ndarray, root: int, last: int, target: int, kma: int,
                      kmb: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int, int, int]:
    """One D* Lite repair: raise km (straight ``kma``, diagonal ``kmb`` moves) by the robot's
    move, update the vertices around changed ``cells``, search. Returns heap arrays, size,
    expansions and the new km."""
    da, db = octile_counts(wp, last, target)
    kma, kmb = kma + da, kmb + db
    k1, k2, items, size = update_cells(blocked, wp, val, cnt, inq, k1, k2, items, size, cells,
                                       root, target, kma, kmb)
    k1, k2, items, size, expansions = compute_shortest_path(blocked, wp, val, cnt, inq, k1, k2,
                                                            items, size, root, target, kma, kmb)
    return k1, k2, items, size, expansions, kma, kmb
