"""The one place that holds the numba compilation flags.

Every kernel is compiled with ``jit`` (serial) or ``pjit`` (parallel over trials). fastmath
stays off: the Gauss-Seidel sweep relies on exact IEEE comparisons (``target >= 0``) and on
bitwise-reproducible arithmetic for the determinism guarantees. ``cache=True`` keeps the
compiled kernels on disk so a Snakemake job does not pay the compile time again.

numba invalidates a cached kernel only when its own file changes, not when a kernel it calls
in another file does; a stale cache would silently run old physics. So the cache lives in a
folder named by a hash of every engine source file (``PIPECLOG_CACHE_DIR`` or
``~/.cache/pipeclog``): any edit of the engine starts a fresh cache.
Setting ``NUMBA_DISABLE_JIT=1`` runs every kernel as plain Python (used by a few tests).

Start-up: the first kernel a process loads makes numba import ``numba.np.arraymath``, which
probes for a BLAS by importing ``scipy.linalg`` (0.2-0.35 s of CPU time, a fifth of a
simulation job's start-up). No kernel here does linear algebra, and the probe's answer only
picks how ``np.convolve``/``np.correlate`` are compiled, which no kernel calls; so that
module is imported here with ``scipy.linalg`` hidden for the moment of the probe, and then
unhidden: scipy stays importable and works as usual in the same process.
"""

import hashlib
import os
import sys
from pathlib import Path

import numba


def _import_arraymath_without_blas_probe():
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return  # already decided, or scipy.linalg is loaded and the probe is free
    sys.modules["scipy.linalg"] = None  # makes `import scipy.linalg...` raise ImportError
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules["scipy.linalg"]


_import_arraymath_without_blas_probe()

_ENGINE = Path(__file__).parent / "engine"


def _source_hash() -> str:
    h = hashlib.sha256(numba.__version__.encode())
    for f in sorted(_ENGINE.glob("*.py")) + [Path(__file__)]:
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


if not os.environ.get("NUMBA_CACHE_DIR"):
    _root = Path(os.environ.get("PIPECLOG_CACHE_DIR", Path.home() / ".cache" / "pipeclog"))
    numba.config.CACHE_DIR = str(_root / f"numba-{_source_hash()}")

FLAGS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

jit = numba.njit(**FLAGS)
# small helpers called once per contact: inlined into their caller at numba's level, so a call
# costs no argument passing (each array argument otherwise pays a reference count in and out)
jit_inline = numba.njit(inline="always", **FLAGS)
pjit = numba.njit(parallel=True, **FLAGS)
prange = numba.prange
