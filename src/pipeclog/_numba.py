"""The one place that holds the numba compilation flags.

Every kernel is compiled with ``jit`` (serial) or ``pjit`` (parallel over trials). fastmath
stays off: the Gauss-Seidel sweep relies on exact IEEE comparisons (``target >= 0``) and on
bitwise-reproducible reductions for the determinism guarantees. ``cache=True`` keeps the
compiled kernels on disk so a Snakemake job does not pay the compile time again.
Setting ``NUMBA_DISABLE_JIT=1`` runs every kernel as plain Python (used by a few tests).
"""

import numba

FLAGS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

jit = numba.njit(**FLAGS)
pjit = numba.njit(parallel=True, **FLAGS)
prange = numba.prange
