"""Shared fixtures and tolerances of the physics tests (sizes are module constants)."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.model.settings import EngineSettings

D_DISK = 0.01  # m
R_DISK = 0.5 * D_DISK
RHO = 7800.0  # kg/m^3
G = 9.81  # m/s^2
WEIGHT = RHO * np.pi * R_DISK**2 * G  # N per metre of thickness


# the contact solvers (engine setting ``solver``): the key physics tests run with each
SOLVERS = ("nlgs", "nncg", "newton")


@pytest.fixture(params=SOLVERS)
def solver(request):
    """The contact solver a test runs with (each in turn)."""
    return request.param


def force_rtol(tol):
    """Relative accuracy of forces from a Gauss-Seidel solve stopped at ``tol``: the error of a
    linearly converging iteration is its last change over (1 - rate); a wedged three-disk arch
    converges at a rate below 0.99 a sweep, so the forces are within 100 tol of the balance
    (measured: 4e-6 to 2e-5 at tol = 1e-6)."""
    return 100 * tol


def run_disks(x, y, D, mu, base=True, rho=None, H=1.0, mu_w=None, mu_b=None, rad=None,
              **settings):
    """Run hand-placed disks through the protocol kernel; returns (stats dict, disk, contacts).
    ``mu`` is the disk-disk friction; the wall's (``mu_w``) and the plate's (``mu_b``) default
    to it; radii ``rad`` (m) default to R_DISK."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(x)
    rad = np.full(n, R_DISK) if rad is None else np.asarray(rad, float)
    rho = np.full(n, RHO) if rho is None else np.asarray(rho, float)
    s = EngineSettings(**settings)
    mu_w = mu if mu_w is None else mu_w
    p = s.kernel(D, H, mu, mu_w, mu_b=mu if mu_b is None else mu_b, base_y=0.0)
    pd = s.deposition().kernel(D, H, mu, mu_w, mu_b=mu if mu_b is None else mu_b, base_y=0.0)
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, 5))
    cont = np.zeros((cap, 6))
    none = np.zeros(0, np.int64)
    engine.run_trial(x, y, rad, rho, base, pd, p, np.uint64(7), stats, disk, cont, none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    st = dict(zip(engine.STAT_NAMES, stats, strict=True))
    return st, disk, cont[: int(st["contacts_final"])]


def assert_exit_within_a_step(t_end, drop, dt, g=G):
    """A disk released at rest whose top is ``drop`` (m) above the open end leaves in free fall.
    At theta = 1/2 the discrete free fall from rest is exact at the step times (y_n = y_0 -
    g h^2 (n (n - 1) / 2 + n / 2) = y_0 - g (n h)^2 / 2), and the exit is seen at the end of the
    first step past it: t_end - sqrt(2 drop / g) lies in [0, dt)."""
    late = t_end - np.sqrt(2 * drop / g)
    assert -1e-12 <= late < dt, (t_end, late, dt)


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


def bare_arch_wall_threshold(theta):
    """Wall friction at which the bare symmetric arch just holds when the disk-disk contacts
    have friction to spare: the same balance, read at the wall contact, f / F1 =
    (3G/2) / (G (3 + cos th) / (2 sin th)) = 3 sin th / (3 + cos th). It is below the
    disk-disk ratio (3 + cos th > 1 + 3 cos th for th > 0), so with one mu the disk-disk
    contact binds first; only a smaller wall friction makes the wall bind."""
    return 3 * np.sin(theta) / (3 + np.cos(theta))


def loaded_arch_threshold(theta, k):
    """Same balance with a middle disk k times heavier: mu_c = (k/2 + 1) sin th /
    (k/2 + (k/2 + 1) cos th), which tends to Eq. 7, tan(th/2), as k grows."""
    a = 0.5 * k
    return (a + 1) * np.sin(theta) / (a + (a + 1) * np.cos(theta))


class Bodies:
    """Disks stepped directly with the engine's step (no protocol around it), for the exact
    discrete solutions. Mass and inertia come from the engine's one formula
    (``inverse_mass_and_inertia``), so the tests of rolling and impacts see it."""

    def __init__(self, x, y, rad, rho, vx=None, vy=None, w=None):
        from pipeclog.engine.state import WARM_SLOTS

        self.x = np.array(x, float)
        self.y = np.array(y, float)
        n = len(self.x)
        self.n = n
        self.rad = np.broadcast_to(np.asarray(rad, float), (n,)).copy()
        self.rho = np.broadcast_to(np.asarray(rho, float), (n,)).copy()
        self.vx = np.zeros(n) if vx is None else np.array(vx, float)
        self.vy = np.zeros(n) if vy is None else np.array(vy, float)
        self.w = np.zeros(n) if w is None else np.array(w, float)
        self.im, self.iI = engine.inverse_mass_and_inertia(self.rad, self.rho)
        self.S = (self.x, self.y, self.vx, self.vy, self.w, self.rad, self.im, self.iI,
                  *(np.empty(n) for _ in range(4)))
        cap = engine.contact_capacity(n)
        self.W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
                  np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
                  np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
        self.order = np.argsort(self.y)
        self.rng = np.uint64(1)

    def step(self, p, has_base):
        """One step; returns the number of contacts and the step's sweeps."""
        from pipeclog.engine.step import step

        m, it, _, _, _, _, self.rng = step(self.S, self.W, self.order, self.n, has_base, p,
                                           self.rng)
        return m, it

    @property
    def contacts(self):
        """(candidate, antagonist, impulse r_n, r_t in N s) of the last step's contacts."""
        ci, cj, _, R = self.W[:4]
        return ci, cj, R

    def mass(self):
        # independent of the engine: a unit-thickness (1 m) cylinder
        return self.rho * np.pi * self.rad**2

    def energy(self, g):
        """Kinetic (translation and rotation) plus potential energy (J per metre)."""
        m = self.mass()
        inertia = 0.5 * m * self.rad**2
        return float(np.sum(0.5 * m * (self.vx**2 + self.vy**2) + 0.5 * inertia * self.w**2
                            + m * g * self.y))
