"""The sphere engine against mechanics: free fall, a sliding sphere that ends rolling at 5/7 of
its speed, the tube's and the rim's distances, an inelastic frictional collision's balances,
the static friction threshold of an arch wedged in the cylinder (bisected), and the exact
solve of the local problem on the circular cone."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.engine import spheres
from pipeclog.engine.spheres.contacts import detect
from pipeclog.engine.spheres.local import natural_map_terms, solve_contact
from pipeclog.engine.spheres.state import BASE, TUBE, new_contacts
from pipeclog.engine.spheres.trial import new_state, run_steps
from pipeclog.model.settings import EngineSettings

D_SPHERE = 0.01  # m
R = 0.5 * D_SPHERE
RHO = 7800.0  # kg/m^3
G = 9.81  # m/s^2
MASS = RHO * 4.0 / 3.0 * np.pi * R**3  # kg, independent of the engine's formula
INERTIA = 0.4 * MASS * R**2  # kg m^2, a solid sphere
WEIGHT = MASS * G  # N


class Spheres:
    """Spheres stepped directly with the engine's step (no protocol around them)."""

    def __init__(self, X, vel=None, om=None, rad=R, rho=RHO, im=None, iI=None):
        X = np.atleast_2d(np.asarray(X, float))
        n = len(X)
        self.n = n
        self.rad = np.full(n, rad, float)
        if im is None:
            im, iI = spheres.sphere_inverse_mass_and_inertia(self.rad, np.full(n, rho, float))
        self.S = new_state(X, self.rad, np.asarray(im, float), np.asarray(iI, float))
        if vel is not None:
            self.S[1][:] = vel
        if om is not None:
            self.S[2][:] = om
        self.W = new_contacts(n, spheres.contact_capacity(n))
        self.order = np.argsort(X[:, 1])

    X = property(lambda self: self.S[0])
    V = property(lambda self: self.S[1])
    Om = property(lambda self: self.S[2])

    def run(self, p, steps, has_base=True, shape=spheres.CYLINDER, zc=0.0):
        counts = np.zeros(3)
        self.W = run_steps(self.S, self.W, self.order, self.n, has_base, p, shape, zc, steps,
                           counts)
        return counts

    def kinetic(self):
        return float(0.5 * MASS * np.sum(self.V**2) + 0.5 * INERTIA * np.sum(self.Om**2))


def kernel(D=2.5 * D_SPHERE, H=1.0, mu=0.4, **settings):
    return EngineSettings(**settings).kernel(D, H, mu, mu)


def test_inertia_is_a_solid_spheres():
    im, iI = spheres.sphere_inverse_mass_and_inertia(np.array([R]), np.array([RHO]))
    assert 1.0 / im[0] == pytest.approx(MASS, rel=1e-14)
    assert 1.0 / iI[0] == pytest.approx(INERTIA, rel=1e-14)


def test_free_fall_is_exact_at_the_step_times():
    p = kernel()
    b = Spheres([[1.25 * D_SPHERE, 0.5, 0.0]])
    b.run(p, 200, has_base=False)
    t = 200 * p.dt
    # theta = 1/2: the discrete free fall from rest is exact at the step times
    assert b.X[0, 1] == pytest.approx(0.5 - 0.5 * G * t * t, abs=1e-13)
    assert b.V[0, 1] == pytest.approx(-G * t, rel=1e-13)
    assert np.all(b.X[0, [0, 2]] == [1.25 * D_SPHERE, 0.0]) and np.all(b.Om == 0.0)


@pytest.mark.parametrize("v0", [(0.3, 0.0, 0.0), (0.2, 0.0, -0.25)])
@pytest.mark.parametrize("mu", [0.2, 0.6])
def test_sliding_sphere_ends_rolling_at_five_sevenths_of_its_speed(v0, mu):
    """A sphere launched sliding on the plate: friction mu m g decelerates it and spins it up
    until its contact point is at rest. Angular momentum about the contact point is conserved
    (friction acts there), so m R v0 = m R v + I v / R: v = 5/7 v0, reached at
    t* = 2 v0 / (7 mu g), having lost 1/7 m v0^2 of kinetic energy to friction."""
    p = kernel(D=100.0, mu=mu, tol=1e-10)
    v0 = np.array(v0)
    speed = np.linalg.norm(v0)
    b = Spheres([[50.0, R, 0.0]], vel=v0)
    e0 = b.kinetic()
    t_star = 2.0 * speed / (7.0 * mu * G)
    steps = int(np.ceil(t_star / p.dt))
    b.run(p, steps - 2)
    slip = b.V[0] + np.cross(b.Om[0], [0.0, -R, 0.0])
    assert np.linalg.norm(slip) > 0.0  # still sliding just before t*
    b.run(p, 4)
    np.testing.assert_allclose(b.V[0], 5.0 / 7.0 * v0, rtol=1e-9, atol=1e-12)
    slip = b.V[0] + np.cross(b.Om[0], [0.0, -R, 0.0])
    assert np.linalg.norm(slip) < 1e-12  # rolling: the contact point at rest
    assert e0 - b.kinetic() == pytest.approx(MASS * speed**2 / 7.0, rel=1e-9)
    assert abs(b.X[0, 1] - R) < 1e-12


def _detect_one(center, D, H=1.0, has_base=False, alert=0.5):
    p = kernel(D=D, H=H)
    X = np.array([center], float)
    W = new_contacts(1, 16)
    m, of = detect(np.zeros(1, np.int64), 1, X, np.full(1, R), R, np.ones(1), np.ones(1),
                   has_base, p, spheres.CYLINDER, 0.0, alert, W[0], W[1], W[2])
    return m, W[1][:m], W[2][:m]


@pytest.mark.parametrize("phi", [0.0, 1.1, 2.9, -2.0])
@pytest.mark.parametrize("rho", [0.0005, 0.004])
def test_tube_contact_is_at_the_nearest_wall_point(phi, rho):
    D = 2.2 * D_SPHERE
    e = np.array([np.cos(phi), 0.0, np.sin(phi)])
    center = np.array([0.5 * D, 0.3, 0.0]) + rho * e
    m, cj, C = _detect_one(center, D)
    assert m == 1 and cj[0] == TUBE
    assert C[0, 9] == pytest.approx(0.5 * D - rho - R, abs=1e-15)
    np.testing.assert_allclose(C[0, 0:3], -e, atol=1e-15)  # from the wall into the sphere
    frame = C[0, 0:9].reshape(3, 3)
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-15)
    assert np.dot(np.cross(frame[0], frame[1]), frame[2]) == pytest.approx(1.0)


@pytest.mark.parametrize("depth", [0.001, 0.003])
@pytest.mark.parametrize("phi", [0.4, 3.5])
def test_below_the_end_a_sphere_meets_the_rim(depth, phi):
    D = 2.2 * D_SPHERE
    rho = 0.006
    e = np.array([np.cos(phi), 0.0, np.sin(phi)])
    center = np.array([0.5 * D, -depth, 0.0]) + rho * e
    m, cj, C = _detect_one(center, D)
    rim = np.array([0.5 * D, 0.0, 0.0]) + 0.5 * D * e  # the rim point on its azimuth
    dist = np.linalg.norm(center - rim)
    assert m == 1 and cj[0] == TUBE
    assert C[0, 9] == pytest.approx(dist - R, abs=1e-15)
    np.testing.assert_allclose(C[0, 0:3], (center - rim) / dist, atol=1e-14)


def test_a_sphere_on_the_axis_or_far_from_the_wall_has_no_tube_contact():
    D = 2.2 * D_SPHERE
    assert _detect_one([0.5 * D, 0.3, 0.0], D, alert=0.1)[0] == 0  # on the axis
    assert _detect_one([0.5 * D + 0.001, 0.3, 0.0], D, alert=0.0)[0] == 0  # gap 5 mm
    m, cj, C = _detect_one([0.5 * D, R + 1e-4, 0.0], D, has_base=True, alert=1e-3)
    assert m == 1 and cj[0] == BASE and C[0, 9] == pytest.approx(1e-4)


def test_a_frictional_inelastic_collision_keeps_momentum_and_dissipates():
    """Two spheres in zero gravity, one hitting the other off-centre with spin: the impulse is
    internal, so linear momentum is conserved to rounding; the normal impact is perfectly
    inelastic (after it the normal relative velocity is zero); kinetic energy falls."""
    p = kernel(D=100.0, g=0.0, tol=1e-12)
    off = np.array([0.3, 0.9, 0.35])
    X = [[50.0, 0.3, 0.0], [50.0, 0.3, 0.0] + 2.4 * R * off / np.linalg.norm(off)]
    b = Spheres(X, vel=[[0.0, 0.0, 0.0], [-0.05, -1.0, -0.1]], om=[[0, 0, 0], [30.0, -5.0, 10.0]])
    p0 = MASS * b.V.sum(axis=0)
    e0 = b.kinetic()
    for _ in range(20):  # to the step of the impact
        b.run(p, 1, has_base=False)
        if np.any(b.W[3][:1, 0] > 0.0):
            break
    assert b.W[3][0, 0] > 0.0 and np.hypot(b.W[3][0, 1], b.W[3][0, 2]) > 0.0  # it rubs
    np.testing.assert_allclose(MASS * b.V.sum(axis=0), p0, atol=1e-15 * MASS)
    # inelastic: while the contact pushes, its normal velocity is the one that closes the
    # gap (at the predicted configuration) exactly, u_n = -max(0, gap) / h: no rebound
    # (and afterwards, each step, either that or no push and a gap that stays open)
    for _ in range(3):
        n, gap = b.W[2][0, 0:3], b.W[2][0, 9]
        u_n = np.dot(b.V[0] - b.V[1], n) + max(0.0, gap) / p.dt  # with the gap term
        if b.W[3][0, 0] > 0.0:
            assert abs(u_n) < 1e-12
        else:
            assert u_n >= -1e-12
        b.run(p, 1, has_base=False)
    np.testing.assert_allclose(MASS * b.V.sum(axis=0), p0, atol=1e-15 * MASS)
    assert b.kinetic() < 0.9 * e0


def symmetric_arch_in_tube(D_over_d, phi):
    """The three-sphere arch of Eq. 1 in the plane through the tube's axis at azimuth phi:
    wall spheres on opposite sides resting at y = R, the middle one on the axis."""
    D = D_over_d * D_SPHERE
    theta = np.arccos(0.5 * D_over_d - 0.5)
    e = np.array([np.cos(phi), 0.0, np.sin(phi)])
    axis = np.array([0.5 * D, 0.0, 0.0])
    side = (0.5 * D - R) * e
    X = np.array([axis - side + [0, R, 0], axis + [0, R + D_SPHERE * np.sin(theta), 0],
                  axis + side + [0, R, 0]])
    return X, D, theta


def bare_arch_threshold(theta):
    """The friction at which the bare symmetric arch of three equal weights holds: its forces
    lie in its plane, so the 2D balance holds (tests/physics/conftest.py derives it):
    mu_c = 3 sin th / (1 + 3 cos th), the sphere-sphere contact binding."""
    return 3 * np.sin(theta) / (1 + 3 * np.cos(theta))


def run_arch(X, D, mu):
    s = EngineSettings(tol=1e-6, max_discharge_steps=3000)
    p = s.kernel(D, 1.0, mu, mu)
    n = len(X)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, spheres.NSPHERE))
    cont = np.zeros((spheres.contact_capacity(n), spheres.NCONT))
    rad = np.full(n, R)
    im, iI = spheres.sphere_inverse_mass_and_inertia(rad, np.full(n, RHO))
    spheres.run_trial(X, rad, im, iI, p, p, spheres.CYLINDER, 0.0, stats, disk, cont,
                      np.zeros((1, spheres.NCONT)))
    st = dict(zip(engine.STAT_NAMES, stats, strict=True))
    return st, cont[: int(st["contacts_final"])]


@pytest.mark.parametrize("D_over_d,phi", [(2.3, 0.7), (2.6, 2.0)])
def test_arch_in_the_cylinder_holds_from_its_friction_threshold_bisected(D_over_d, phi):
    X, D, theta = symmetric_arch_in_tube(D_over_d, phi)
    mu_c = bare_arch_threshold(theta)
    lo, hi = 0.5 * mu_c, 1.5 * mu_c
    for _ in range(6):
        mid = 0.5 * (lo + hi)
        st, _ = run_arch(X, D, mid)
        assert st["outcome"] in (engine.CLOGGED, engine.FLOWED)
        if st["outcome"] == engine.CLOGGED:
            hi = mid
        else:
            lo = mid
    assert lo <= mu_c <= hi and hi - lo < 0.02 * mu_c
    # above it, the static forces of the balance: sphere-sphere F2, wall F1, wall friction 3G/2
    st, cont = run_arch(X, D, 1.05 * mu_c)
    assert st["outcome"] == engine.CLOGGED and st["remaining"] == 3
    pp = cont[cont[:, 1] >= 0]
    pw = cont[cont[:, 1] < 0]
    assert len(pp) == 2 and len(pw) == 2
    np.testing.assert_allclose(pp[:, 5], WEIGHT * (1 + 3 * np.cos(theta)) / (2 * np.sin(theta)),
                               rtol=1e-4)
    np.testing.assert_allclose(pw[:, 5], WEIGHT * (3 + np.cos(theta)) / (2 * np.sin(theta)),
                               rtol=1e-4)
    np.testing.assert_allclose(pw[:, 6], 1.5 * WEIGHT, rtol=1e-4)


def test_the_single_contact_solve_is_exact_on_the_circular_cone():
    """Random local problems (two spheres, random velocities and frames, every regime): the
    solve's impulse satisfies the law exactly, its natural-map residual zero to rounding,
    and a sliding contact's friction is on the cone, opposite to the sliding velocity."""
    rng = np.random.default_rng(5)
    regimes = set()
    for _ in range(400):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        t1 = np.cross(n, rng.normal(size=3))
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        mu = rng.uniform(0.0, 1.5)
        wn, wt = 2.0 / MASS, 2.0 / MASS + 2 * R * R / INERTIA
        Q = np.zeros((1, 16))
        Q[0, 0:3], Q[0, 3:6], Q[0, 6:9] = n, t1, t2
        Q[0, 9] = abs(rng.normal()) * 0.1 if rng.random() < 0.3 else 0.0
        Q[0, 10:13] = wn, wt, mu
        V = np.zeros((2, 12))
        V[:, 0:6] = rng.normal(size=(2, 6))
        V[:, 7] = 1.0 / MASS
        V[:, 8] = R / INERTIA
        V[:, 9] = R
        V[:, 10] = 1.0
        r = np.array(solve_contact(Q, V, 0, 0, 1))
        # the velocity the impulse leaves (from the free velocity: Q's impulse is zero)
        dv = V[0, :3] - V[1, :3]
        s = R * (V[0, 3:6] + V[1, 3:6])
        u = dv - np.cross(s, n)
        u_loc = np.array([u @ n, u @ t1, u @ t2]) + np.array([wn, wt, wt]) * r
        e2, _ = natural_map_terms(r[0], r[1], r[2], u_loc[0] + Q[0, 9], u_loc[1], u_loc[2],
                                  mu, 1.0 / wn, 0.0)
        assert np.sqrt(e2) <= 1e-12 * max(1.0, np.linalg.norm(r)) / 1e-3
        if r[0] == 0.0:
            regimes.add("open")
            assert u_loc[0] + Q[0, 9] >= 0.0
        elif np.hypot(r[1], r[2]) < mu * r[0] * (1 - 1e-12):
            regimes.add("stick")
            assert np.hypot(u_loc[1], u_loc[2]) < 1e-12
        else:
            regimes.add("slide")
            assert np.hypot(r[1], r[2]) == pytest.approx(mu * r[0], rel=1e-12)
            ut = u_loc[1:]
            np.testing.assert_allclose(r[1:] / np.linalg.norm(r[1:]), -ut / np.linalg.norm(ut),
                                       atol=1e-9)
    assert regimes == {"open", "stick", "slide"}
