"""Array views without reference counting, for use inside one compiled call.

Every view numba makes of an array takes and drops a reference to its memory (atomic
operations), and calls it cannot see through keep the compiler from holding the view's
pointer in registers; in a JPS query of a few hundred ns that was 0.15-0.4 µs. A
``borrowed`` view is a plain pointer and shape (``numba.carray``): it does not keep the
array alive, so it may only be used inside the compiled call that was given the array,
and never returned from it.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.core import cgutils, types
from numba.extending import intrinsic


@intrinsic
def _address(typingctx, array, offset):
    """A void pointer to element ``offset`` (in memory order) of a C-contiguous array."""
    if not (isinstance(array, types.Array) and array.layout == "C"):
        return None

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        return builder.bitcast(builder.gep(data, [args[1]]), cgutils.voidptr_t)

    return types.voidptr(array, types.intp), codegen


@nb.njit(cache=True, inline="always")
def borrowed(array: np.ndarray, offset: int, shape: int | tuple[int, ...],
             dtype: type) -> np.ndarray:
    """The memory of C-contiguous ``array`` from its element ``offset`` on, as a C array
    of ``shape`` and ``dtype`` (which must fit in it), without reference counting."""
    return nb.carray(_address(array, offset), shape, dtype)
