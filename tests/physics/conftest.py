"""Shared fixtures and tolerances of the physics tests (sizes are module constants)."""

import numpy as np

from pipeclog import engine
from pipeclog.settings import EngineSettings

D_DISK = 0.01  # m
R_DISK = 0.5 * D_DISK
RHO = 7800.0  # kg/m^3
G = 9.81  # m/s^2
WEIGHT = RHO * np.pi * R_DISK**2 * G  # N per metre of thickness


def run_disks(x, y, D, mu, base=True, rho=None, H=1.0, **settings):
    """Run hand-placed disks through the protocol kernel; returns (stats dict, disk, contacts)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(x)
    rad = np.full(n, R_DISK)
    rho = np.full(n, RHO) if rho is None else np.asarray(rho, float)
    s = EngineSettings(**settings)
    p = s.kernel(D, H, mu, mu, base_y=0.0)
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, 5))
    cont = np.zeros((cap, 6))
    none = np.zeros(0, np.int64)
    engine.run_trial(x, y, rad, rho, base, p, np.uint64(7), stats, disk, cont, none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    st = dict(zip(engine.STAT_NAMES, stats, strict=True))
    return st, disk, cont[: int(st["contacts_final"])]


def symmetric_arch(D_over_d):
    """Centres of the symmetric three-disk arch of Eq. 1 (wall disks resting at y = R)."""
    D = D_over_d * D_DISK
    theta = np.arccos(0.5 * D_over_d - 0.5)
    x = [R_DISK, 0.5 * D, D - R_DISK]
    y = [R_DISK, R_DISK + D_DISK * np.sin(theta), R_DISK]
    return x, y, D, theta


def bare_arch_threshold(theta):
    """Friction at which a bare symmetric arch of three equal disks just holds.

    Wall disk: f1 + f2 cos(th) = F2 sin(th) + G, F1 = F2 cos(th) + f2 sin(th), torque f1 = f2;
    middle disk: 2 (F2 sin(th) - f2 cos(th)) = G. Hence f = 3G/2,
    F2 = G (1 + 3 cos th) / (2 sin th), F1 = G (3 + cos th) / (2 sin th); the disk-disk contact
    (f/F2) is the binding one: mu_c = 3 sin th / (1 + 3 cos th).
    """
    return 3 * np.sin(theta) / (1 + 3 * np.cos(theta))


def loaded_arch_threshold(theta, k):
    """Same balance with a middle disk k times heavier: mu_c = (k/2 + 1) sin th /
    (k/2 + (k/2 + 1) cos th), which tends to Eq. 7, tan(th/2), as k grows."""
    a = 0.5 * k
    return (a + 1) * np.sin(theta) / (a + (a + 1) * np.cos(theta))
