"""The paper's reference curves, drawn on the figures (Zhou et al., main text).

All angles in rad; D/d and mu dimensionless.
"""

from __future__ import annotations

import numpy as np

D_OVER_D_DROP = 2.73  # the sudden drop of J (Fig. 2(a, b) and Fig. S1(b, c), dashed line)
D_OVER_D_TOP = 3.0  # no three-disk arch fits beyond (Fig. S2, red line)
G_DEFAULT = 9.81  # m/s^2, if a dataset does not record its engine settings


def theta_eq1(D_over_d):
    """Eq. 1: angle of a symmetric three-disk arch of equal disks, theta = arccos(0.5 D/d -
    0.5). It exists only for 1 < D/d <= 3 (beyond 3 the middle disk falls through); refused
    outside."""
    x = np.asarray(D_over_d, float)
    if np.any((x <= 1.0) | (x > D_OVER_D_TOP)):
        raise ValueError(f"Eq. 1: D/d = {x[(x <= 1.0) | (x > D_OVER_D_TOP)].ravel()[0]:g} has no "
                         "symmetric three-disk arch: allowed 1 < D/d <= 3")
    return np.arccos(0.5 * x - 0.5)


def D_over_d_eq8(mu):
    """Eq. 8: stability threshold D/d = max((3 - mu^2) / (1 + mu^2), 2) of the three-disk
    arches of equal disks; it says nothing beyond D/d = 3, where no such arch fits."""
    mu = np.asarray(mu, float)
    return np.maximum((3.0 - mu**2) / (1.0 + mu**2), 2.0)


def mu_eq7(theta):
    """Eq. 7: smallest friction for which an arch of angle theta holds, (1 - cos) / sin."""
    return (1.0 - np.cos(theta)) / np.sin(theta)


def ft_from_angle(fn, theta):
    """Fig. 5(a) crosses: f_t = (1 - cos theta) f_n / sin theta."""
    return np.asarray(fn) * mu_eq7(np.asarray(theta))


def free_flow_time(d, g=G_DEFAULT):
    """Supplement: 2 sqrt(2 d / g), the time the flow needs to traverse 2 d (s)."""
    return 2.0 * np.sqrt(2.0 * d / g)
