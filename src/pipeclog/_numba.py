"""The one place that holds the numba compilation flags.

Every kernel is compiled with ``jit`` (serial) or ``pjit`` (parallel over trials). fastmath
stays off: the Gauss-Seidel sweep relies on exact IEEE comparisons (``target >= 0``) and on
bitwise-reproducible arithmetic for the determinism guarantees. ``cache=True`` keeps the
compiled kernels on disk so a Snakemake job does not pay the compile time again.

numba invalidates a cached kernel only when its own file changes, not when a kernel it calls
in another file does; a stale cache would silently run old physics. So the cache lives in a
folder named by a hash of every engine source file, in subfolders too, with their paths, and
of this file (``source_hash``; under ``PIPECLOG_CACHE_DIR`` or ``~/.cache/pipeclog``): any
edit, rename or new file in the engine, or a change of the flags, starts a fresh cache.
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


def source_hash(engine_dir: Path = _ENGINE, flags_file: Path = Path(__file__)) -> str:
    """The cache key: 16 hex digits of a hash of numba's version, of every .py file under
    ``engine_dir`` (subfolders too), each with its path relative to it (sorted by that path, so
    a renamed or moved kernel file counts), and of ``flags_file`` (this module)."""
    h = hashlib.sha256(numba.__version__.encode())
    files = sorted((f.relative_to(engine_dir).as_posix(), f) for f in engine_dir.rglob("*.py"))
    for rel, f in files:
        h.update(b"\0" + rel.encode() + b"\0")
        h.update(f.read_bytes())
    h.update(b"\0_numba.py\0")
    h.update(flags_file.read_bytes())
    return h.hexdigest()[:16]


if not os.environ.get("NUMBA_CACHE_DIR"):
    _root = Path(os.environ.get("PIPECLOG_CACHE_DIR", Path.home() / ".cache" / "pipeclog"))
    numba.config.CACHE_DIR = str(_root / f"numba-{source_hash()}")

FLAGS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

jit = numba.njit(**FLAGS)
# small helpers called once per contact: inlined into their caller at numba's level, so a call
# costs no argument passing (each array argument otherwise pays a reference count in and out)
jit_inline = numba.njit(inline="always", **FLAGS)
pjit = numba.njit(parallel=True, **FLAGS)
prange = numba.prange


def cache_is_cold() -> bool:
    """True when the kernel cache of this engine version holds no compiled kernel yet."""
    folder = Path(numba.config.CACHE_DIR or "")
    return not (folder.is_dir() and any(folder.rglob("*.nbi")))


def say_if_compiling(stream=None) -> bool:
    """Print, on ``stream`` (stderr), that the kernels compile now and once, when the cache
    is cold; True if it was."""
    if os.environ.get("NUMBA_DISABLE_JIT") == "1" or not cache_is_cold():
        return False
    print(f"pipeclog: compiling the engine's kernels, once for this engine version (about "
          f"{COMPILE_MINUTES} of CPU time; later runs load them from {numba.config.CACHE_DIR} "
          "in about a second)", file=stream or sys.stderr, flush=True)
    return True


# the cold compile of every kind of trial a shipped config runs (`pipeclog warm`), measured
# in BENCHMARKS.md ("Compiling the kernels")
COMPILE_MINUTES = "1.5 minutes"
