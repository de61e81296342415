"""Hypothesis strategies: small occupancy grids with the shapes grid searches get wrong."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays


@st.composite
def tricky_grids(draw: st.DrawFn, max_side: int = 14) -> np.ndarray:
    """A grid (True = blocked) up to ``max_side`` cells a side: random blocked cells (0-35 %),
    then walls across it with one-cell gaps (a gap is entered and left only straight:
    its diagonals cut corners), then diagonal squeezes (two blocked cells touching at a
    corner, with the other two cells of the 2 x 2 block free: no move passes between)."""
    h, w = draw(st.integers(1, max_side)), draw(st.integers(1, max_side))
    density = draw(st.floats(0.0, 0.35))
    noise = draw(arrays(np.float64, (h, w), elements=st.floats(0.0, 1.0)))
    occ = noise > 1.0 - density  # noise shrinks to 0, i.e. towards free cells
    for _ in range(draw(st.integers(0, 3))):
        if draw(st.booleans()):
            x = draw(st.integers(0, w - 1))
            occ[:, x] = True
            for _ in range(draw(st.integers(1, 2))):
                occ[draw(st.integers(0, h - 1)), x] = False
        else:
            y = draw(st.integers(0, h - 1))
            occ[y, :] = True
            for _ in range(draw(st.integers(1, 2))):
                occ[y, draw(st.integers(0, w - 1))] = False
    if h >= 2 and w >= 2:
        for _ in range(draw(st.integers(0, 4))):
            x, y = draw(st.integers(0, w - 2)), draw(st.integers(0, h - 2))
            main = draw(st.booleans())  # blocked on the main diagonal, else the other one
            occ[y:y + 2, x:x + 2] = np.array([[main, not main], [not main, main]])
    return occ
