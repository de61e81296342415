"""Numba inner loops. Kernels take arrays and scalars only; the classes around them speak Grid."""
