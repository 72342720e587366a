"""When two coordinate values are the same grid point: one rule for the whole package.

A grid coordinate (d in m, D/d, mu) is identified by its key, the value rounded to 1e-6
(``round(x * 1e6)``): the resolution of the trial seed rule (``model.protocol.seed_sequence``
seeds a trial from these keys), so two values are the same point exactly when they give the
same trials. The config checks refuse grid values closer than that, the readers (sweeps for
the figures and checks, ``load_sweep``) find a point by its key, and the archive selects
points by it.
"""

from __future__ import annotations

import numpy as np

SCALE = 1e6  # 1 / the resolution of a coordinate key


def coordinate_key(x) -> int:
    """The integer key of a coordinate value (d in m, D/d, mu)."""
    return int(round(float(x) * SCALE))


def same(a, b) -> bool:
    """Whether two coordinate values are the same grid point."""
    return coordinate_key(a) == coordinate_key(b)


def is_point(values, x) -> np.ndarray:
    """Which of ``values`` (an array of coordinate values) are the point ``x`` (booleans)."""
    return np.rint(np.asarray(values, dtype=float) * SCALE).astype(np.int64) == coordinate_key(x)


def matches(values, x) -> np.ndarray:
    """The indices of ``values`` (a 1-D array of coordinate values) that are the point ``x``."""
    return np.flatnonzero(is_point(np.atleast_1d(values), x))
