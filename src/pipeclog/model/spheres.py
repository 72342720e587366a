"""The pipe scene in three dimensions (beyond the paper; López et al., Phys. Rev. E 102,
010902(R) (2020), the study the paper starts from): N solid steel spheres of diameter d in a
vertical cylinder of diameter D, with the 2D protocol (engine/spheres/trial.py).

Preparation: as in 2D, one sphere a row, row pitch d (1 + gap) with the lowest a gap d above
the plate, so no two overlap; each at a uniformly random point of the cross-section that keeps
it inside the tube (radius r = (D/2 - d/2) sqrt(u1), azimuth 2 pi u2 from the axis, u1 and u2
uniform on [0, 1), drawn in that order from the trial's generator, the 2D draw's seed rule).
The tube's height is the 2D pipe's (pipe_height).

phi_b, the packing fraction of the bed: the spheres' volume over the bed's,
N (pi d^3 / 6) / (pi D^2 / 4 h_p).

Only the paper's scene's choices that the sphere engine implements are allowed: equal spheres
filled at once, the Gauss-Seidel solver (nlgs) in detection or reversed order.
"""

from __future__ import annotations

import numpy as np

from pipeclog.engine import NSTATS
from pipeclog.engine import spheres as kernels

DIMENSIONS = (2, 3)
SPHERE_ORDERS = ("detection", "reversed")


def check_point(point) -> None:
    """A 3D point's scene must be one the sphere engine implements (ValueError naming it)."""
    if point.dispersity != 0:
        raise ValueError(f"dispersity={point.dispersity!r}: spheres (dimension 3) are equal; "
                         "allowed 0")
    if point.filling != "simultaneous":
        raise ValueError(f"filling={point.filling!r}: spheres (dimension 3) are filled at "
                         "once; allowed 'simultaneous'")


def check_settings(settings) -> None:
    """The sphere engine runs nonlinear Gauss-Seidel in detection or reversed order."""
    if settings.solver != "nlgs":
        raise ValueError(f"solver={settings.solver!r}: the sphere engine (dimension 3) has "
                         "one solver; allowed 'nlgs'")
    if settings.order not in SPHERE_ORDERS:
        raise ValueError(f"order={settings.order!r}: the sphere engine (dimension 3) allows "
                         f"{list(SPHERE_ORDERS)}")
    dep = getattr(settings, "deposition_solver", None)
    if dep not in (None, "nlgs"):
        raise ValueError(f"deposition_solver={dep!r}: the sphere engine (dimension 3) "
                         "allows 'nlgs'")


def initial_column(point, rng: np.random.Generator) -> np.ndarray:
    """Centres X[N, 3] (m) of the initial column (the module's docstring)."""
    d, D, n = point.d, point.D, point.N
    r = (0.5 * D - 0.5 * d) * np.sqrt(rng.random(n))
    a = 2.0 * np.pi * rng.random(n)
    X = np.empty((n, 3))
    X[:, 0] = 0.5 * D + r * np.cos(a)
    X[:, 1] = 0.5 * d + point.gap * d + d * (1.0 + point.gap) * np.arange(n)
    X[:, 2] = r * np.sin(a)
    return X


def batch_arrays(point, rngs, keep_state: bool):
    """Inputs and buffers of a batch of sphere trials, one generator a trial: (X0[T, N, 3],
    RAD, RHO, stats[T, NSTATS], disks[T or 1, N, NSPHERE], conts[T or 1, cap, NCONT],
    conts_rel (the same shape: the bed's contacts at the plate's removal))."""
    T, n = len(rngs), point.N
    X0 = np.stack([initial_column(point, rng) for rng in rngs]) if T else np.empty((0, n, 3))
    RAD = np.full((T, n), 0.5 * point.d)
    RHO = np.full((T, n), point.density)
    stats = np.zeros((T, NSTATS))
    disks = np.zeros((T if keep_state else 1, n, kernels.NSPHERE))
    conts = np.zeros((T if keep_state else 1, kernels.contact_capacity(n), kernels.NCONT))
    return X0, RAD, RHO, stats, disks, conts, np.zeros_like(conts)


def run_batch(X0, RAD, RHO, pd, p, stats, disks, conts, conts_rel, keep_state):
    kernels.run_batch(X0, RAD, RHO, pd, p, kernels.CYLINDER, 0.0, stats, disks, conts,
                      conts_rel, keep_state)


def phi_b(point, h_p) -> np.ndarray:
    """The bed's packing fraction (volume) at bed height(s) h_p (m)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return point.N * (point.d**3 / 6.0) / (point.D**2 / 4.0 * np.asarray(h_p, float))
