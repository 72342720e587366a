"""The soft contact model (engine/soft.py) against analytic answers: a head-on collision's
restitution and contact time (linear spring-dashpot), a disk resting on the plate (static
overlap m g / k_n), a sliding disk that starts to roll (v = 2 v0 / 3 after t = v0 / (3 mu g)),
and the three-disk arch either side of its friction threshold mu_c = 0.6106 (D/d = 2.5,
src/pipeclog/model/scenes/arch_holds.json)."""

import math

import numpy as np
import pytest
from conftest import R_DISK, RHO, G

from pipeclog.engine import soft

MASS = RHO * math.pi * R_DISK**2  # kg, a 10 mm steel disk of unit thickness
INERTIA = 0.5 * MASS * R_DISK**2
K_N = 1.0e7  # N/m^2: a contact time of ~0.2 ms for two such disks


def bodies(xy, v=None, w=None):
    n = len(xy)
    x, y = (np.array([p[i] for p in xy], float) for i in (0, 1))
    vx = np.zeros(n) if v is None else np.array([p[0] for p in v], float)
    vy = np.zeros(n) if v is None else np.array([p[1] for p in v], float)
    w = np.zeros(n) if w is None else np.asarray(w, float)
    rad = np.full(n, R_DISK)
    return x, y, vx, vy, w, rad, np.full(n, MASS), np.full(n, INERTIA)


def run(state, steps, D=1.0, H=1.0, base=False, base_y=0.0, mu=0.5, e=0.5, g=G, dt=None,
        k_n=K_N, kt_ratio=2.0 / 7.0):
    x, y, vx, vy, w, rad, mass, inertia = state
    n = len(x)
    dt = dt or soft.soft_time_step(k_n, MASS, e)
    hist_j, hist_xi = soft.new_history(n)
    order = np.argsort(y, kind="stable").astype(np.int64)
    pen, of = soft.run_steps(x, y, vx, vy, w, rad, mass, inertia, np.ones(n, np.bool_), order,
                             n, D, H, base, base_y, k_n, kt_ratio * k_n,
                             soft.damping_ratio(e), mu, mu, mu, dt, g, hist_j, hist_xi, steps)
    assert not of
    return pen


def collide(e, fraction):
    """Two disks meeting head-on at 1 m/s each, no gravity, far from the walls: (measured
    restitution, contact time in s)."""
    dt = fraction * soft.contact_time(K_N, 0.5 * MASS, e)
    state = bodies([(0.5 - R_DISK - 1e-4, 0.5), (0.5 + R_DISK + 1e-4, 0.5)],
                   v=[(1.0, 0.0), (-1.0, 0.0)])
    x, vx = state[0], state[2]
    steps_in, t = 0, 0
    while t < 100000:
        run(state, 1, dt=dt, e=e, g=0.0)
        t += 1
        touching = x[1] - x[0] < 2 * R_DISK
        steps_in += touching
        if steps_in and not touching:
            break
    return (vx[1] - vx[0]) / 2.0, steps_in * dt


@pytest.mark.parametrize("e", [0.9, 0.5, 0.1])
def test_collision_restitution_and_contact_time(e):
    t_c = soft.contact_time(K_N, 0.5 * MASS, e)
    e1, tc1 = collide(e, 1 / 50)
    e2, tc2 = collide(e, 1 / 200)
    assert e2 == pytest.approx(e, rel=0.01) and tc2 == pytest.approx(t_c, rel=0.01)
    # first-order time stepping: the error shrinks as dt does
    assert abs(e2 - e) < abs(e1 - e) + 1e-6 and abs(e1 - e) < 0.05 * e
    assert abs(tc2 - t_c) <= abs(tc1 - t_c) + 1e-12


def test_rest_on_plate_static_overlap():
    state = bodies([(0.5, R_DISK)])
    run(state, 40000, base=True, e=0.3)  # 0.2 s: the bounce decays
    overlap = R_DISK - state[1][0]
    assert overlap == pytest.approx(MASS * G / K_N, rel=1e-3)
    assert abs(state[3][0]) < 1e-6 and abs(state[4][0]) < 1e-6


def test_sliding_disk_starts_rolling():
    """On the plate, sliding at v0 without spin: friction mu m g slows it and spins it up
    until v = -w R (rolling), which a disk (I = m R^2 / 2) reaches at v = 2 v0 / 3 after
    t = v0 / (3 mu g)."""
    mu, v0 = 0.3, 0.2
    y0 = R_DISK - MASS * G / K_N  # at its static overlap: no bounce
    state = bodies([(0.5, y0)], v=[(v0, 0.0)])
    dt = soft.soft_time_step(K_N, MASS, 0.3)
    t_roll = v0 / (3 * mu * G)
    run(state, int(1.5 * t_roll / dt), base=True, mu=mu, e=0.3, dt=dt)
    vx, w = state[2][0], state[4][0]
    assert vx == pytest.approx(2 * v0 / 3, rel=0.01)
    assert -w * R_DISK == pytest.approx(vx, rel=0.01)
    # halfway through the slip, the sliding law: v = v0 - mu g t
    state = bodies([(0.5, y0)], v=[(v0, 0.0)])
    run(state, int(0.5 * t_roll / dt), base=True, mu=mu, e=0.3, dt=dt)
    assert state[2][0] == pytest.approx(v0 - mu * G * 0.5 * t_roll, rel=0.01)


class Arch:
    """The shipped three-disk arch at D/d = 2.5 (src/pipeclog/model/scenes/arch_holds.json) on
    the plate, in the soft model; ``run(mu, base, seconds)`` advances it."""

    D = 0.025
    K_N, E = 1.0e8, 0.3

    def __init__(self, k_n=None):
        self.K_N = k_n or self.K_N
        theta = math.acos(0.5 * self.D / (2 * R_DISK) - 0.5)
        self.s = bodies([(R_DISK, R_DISK), (self.D / 2, R_DISK + 2 * R_DISK * math.sin(theta)),
                         (self.D - R_DISK, R_DISK)])
        self.dt = soft.soft_time_step(self.K_N, MASS, self.E)
        self.hist = soft.new_history(3)
        self.order = np.argsort(self.s[1], kind="stable").astype(np.int64)

    def run(self, mu, base, seconds):
        soft.run_steps(*self.s, np.ones(3, np.bool_), self.order, 3, self.D, 0.1, base, 0.0,
                       self.K_N, 2 / 7 * self.K_N, soft.damping_ratio(self.E), mu, mu, mu,
                       self.dt, G, *self.hist, int(seconds / self.dt))
        return self.s[1], np.hypot(self.s[2], self.s[3])


MU_C = 3 * math.sin(math.acos(0.75)) / (1 + 3 * 0.75)  # 0.6106: the arch's static threshold


def test_static_arch_fails_at_the_rigid_threshold():
    """An arch held (at mu = 1.5, plate removed), then its friction lowered slowly: it gives
    way at the threshold that force and torque balance give, mu_c = 3 sin(theta) / (1 + 3
    cos(theta)) = 0.6106, as the rigid model's does: the soft statics are the rigid ones."""
    a = Arch()
    a.run(1.5, True, 0.02)
    y0 = a.run(1.5, False, 0.05)[0][1]
    mu = 1.0
    while mu > 0.4:
        y, _ = a.run(mu, False, 0.02)
        if y0 - y[1] > 1e-5:
            break
        mu -= 0.005
    assert MU_C - 0.03 < mu < MU_C + 0.005, mu


def _threshold(k_n, steps=18):
    """The friction below which the held arch (mu = 1.5, plate removed) gives way, by
    bisection: each trial starts from the same held state, sets mu and runs 0.05 s; it gave
    way when its top disk dropped more than 1e-5 m (the elastic settling under the new
    friction is ~m g / k_n, below that from k_n = 1e7 N/m^2)."""
    def holds(mu):
        a = Arch(k_n)
        a.run(1.5, True, 0.02)
        y0 = a.run(1.5, False, 0.03)[0][1]
        return y0 - a.run(mu, False, 0.05)[0][1] < 1e-5

    lo, hi = 0.3, 1.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if holds(mid) else (mid, hi)
    return hi


def test_arch_threshold_approaches_the_rigid_one_as_the_contacts_stiffen():
    """Bisected in mu, the soft arch's threshold nears the rigid (static balance) mu_c as k_n
    grows over two decades (measured: relative errors -6.9e-4, -1.5e-4, -8.9e-5 at k_n =
    1e7, 1e8, 1e9 N/m^2; the bisection resolves 4e-6): the soft statics converge to the rigid
    ones, from below (a compliant arch creeps before it fails)."""
    err = [(_threshold(k) - MU_C) / MU_C for k in (1.0e7, 1.0e8, 1.0e9)]
    assert all(-2e-3 < e < 1e-5 for e in err), err
    assert abs(err[0]) > abs(err[1]) > abs(err[2]), err
    assert abs(err[2]) < 2e-4, err


def test_arch_released_from_the_plate_holds_or_falls():
    """Released from the plate (the paper's protocol), the arch holds at mu = 1.2 and falls
    out at mu = 0.45 (below mu_c). Between them the release is decided by the dynamics: the
    contacts must deform to carry the arch, and the disks slide meanwhile (measured: it holds
    from mu ~ 0.97 up, whatever k_n from 1e7 to 1e10 N/m^2, as a linear law predicts)."""
    a = Arch()
    a.run(1.2, True, 0.02)
    y, speed = a.run(1.2, False, 0.1)
    assert (y > 0).all() and speed.max() < 1e-3
    a = Arch()
    a.run(0.45, True, 0.02)
    y, _ = a.run(0.45, False, 0.3)
    assert (y + R_DISK < 0).all()  # slid out: 0.3 s of fall is 0.44 m


def test_protocol_trial_of_an_arch_clogs_and_is_healthy():
    """engine.soft.run_soft_trial on the arch (mu = 1.2): deposited, released, clogged with
    its three disks, healthy (no overflow), whether or not the contacts are kept."""
    from pipeclog.engine import state

    D = Arch.D
    theta = math.acos(0.5 * D / (2 * R_DISK) - 0.5)
    for cap in (1, 32):
        x = np.array([R_DISK, D / 2, D - R_DISK])
        y = np.array([R_DISK, R_DISK + 2 * R_DISK * math.sin(theta), R_DISK])
        stats = np.zeros(state.NSTATS)
        disk = np.zeros((3, state.NDISK))
        cont = np.zeros((cap, 6))
        k_n, e = 1.0e7, 0.3
        dt = soft.soft_time_step(k_n, MASS, e)
        soft.run_soft_trial(x, y, np.full(3, R_DISK), np.full(3, RHO), True, D, 0.1, k_n,
                            2 / 7 * k_n, soft.damping_ratio(e), 1.2, 1.2, dt, G, 1e-5,
                            int(1.0 / dt), 1e-6, int(1.0 / dt), 1e-3, 20, stats, disk, cont)
        assert stats[state.OUTCOME] == state.CLOGGED and stats[state.REMAINING] == 3
        assert stats[state.OVERFLOW] == 0
    assert int(stats[state.N_CONTACTS]) == 4  # two wall contacts, two disk-disk
