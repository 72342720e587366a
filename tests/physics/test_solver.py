"""The contact solve of one step against its exact solution: a warm start that opens a contact
which is in fact closing must not be taken for a converged, force-free state.

Scene (issue 15): the top disk of a 30-degree pyramid, the lines of centres to its two base
disks 30 degrees from the vertical, moving sideways at 1 m/s towards the left base disk.
Normals from a base disk to the top disk: n_L = (sin 30, cos 30), n_R = (-sin 30, cos 30).
The top disk's relative velocity (-1, 0) closes the left contact at u_n = -sin 30 = -0.5 m/s
and opens the right one at +0.5 m/s. The right (later visited) contact starts from a stale
warm impulse of 5 N s, which pushes the top disk along n_R and so opens the left contact too
(n_L . n_R = cos 60 > 0): a sweep that visits the left contact first sees it open, then
zeroes the right one, and ends with every impulse zero while the left contact still closes.

Exact solution: the left contact alone. For disks the normal passes through the centres, so
the normal impulse does not couple to the tangential one: r_n = -u_n / W_nn. The tangential
velocity u_t = v . t (t = (n_y, -n_x)) = -cos 30; sticking needs r_t = -u_t / W_tt, with
W_tt = W_nn + sum R^2 / I = 3 W_nn for one mobile disk and 3 W_nn as well for two equal
mobile disks (W_nn = 2 / m, W_tt = 2 / m + 2 * 2 / m): r_t / r_n = cos 30 / (3 sin 30) = 0.577,
above mu = 0.3, so the contact slides and r_t = mu r_n (opposing u_t < 0). The right contact
then opens further (checked below by its end velocity), so it carries nothing.
"""

import numpy as np
import pytest
from conftest import R_DISK, RHO, Bodies

from pipeclog import engine
from pipeclog.engine.local import ORDER_DETECTION, complementarity_residual
from pipeclog.engine.nlgs import STOP_QUAD, gauss_seidel
from pipeclog.engine.state import W_C, W_WS_CNT, W_WS_R, WALL_LEFT, WALL_RIGHT, WARM_SLOTS
from pipeclog.model.settings import EngineSettings

ANGLE = np.radians(30.0)
SPEED = 1.0  # m/s, the top disk's sideways velocity
STALE = 5.0  # N s, the warm impulse of the right contact
MU = 0.3
# Closing speed left at the end of a solve: the exact solution closes nothing (u_n >= 0); a
# converged Gauss-Seidel on this two-contact problem is exact to rounding (~1e-15 m/s).
APPROACH_TOL = 1e-12  # m/s


def _mass():
    return RHO * np.pi * R_DISK**2  # a unit-thickness (1 m) cylinder


def _normal_speeds(ci, cj, C, m, vx, vy, w, h):
    """u_n + max(0, gap) / h of each contact from the end velocities (an obstacle at rest)."""
    out = []
    for k in range(m):
        i, j = ci[k], cj[k]
        dvx = vx[i] - (vx[j] if j >= 0 else 0.0)
        dvy = vy[i] - (vy[j] if j >= 0 else 0.0)
        out.append(dvx * C[k, 0] + dvy * C[k, 1] + max(0.0, C[k, 2]) / h)
    return np.array(out)


def _solve_on_held_supports(warm, check_every, skip):
    """The top disk alone, its two base disks held (immovable obstacles), solved by
    gauss_seidel from the warm impulses ``warm`` (N s, rows left then right)."""
    mass = _mass()
    rad = np.array([R_DISK])
    im, iI = engine.inverse_mass_and_inertia(rad, np.array([RHO]))
    s, c = np.sin(ANGLE), np.cos(ANGLE)
    # rows (n_x, n_y, gap, W_nn, W_tt, mu): one mobile disk, W_tt = 1/m + R^2/I = 3/m
    C = np.array([[s, c, 0.0, 1 / mass, 3 / mass, MU],
                  [-s, c, 0.0, 1 / mass, 3 / mass, MU]])
    ci = np.array([0, 0])
    cj = np.array([WALL_LEFT, WALL_RIGHT])
    R = np.array(warm, float)
    vx, vy, w = np.array([-SPEED]), np.zeros(1), np.zeros(1)
    p = EngineSettings()
    it, _, _, _ = gauss_seidel(2, ci, cj, C, R, np.empty(2, np.int64), vx, vy, w, rad, im, iI,
                               np.array([0]), 1, p.dt, p.tol, p.max_iter, check_every,
                               ORDER_DETECTION, skip, np.uint64(1))
    return R, _normal_speeds(ci, cj, C, 2, vx, vy, w, p.dt), it


@pytest.mark.parametrize("skip", [0, 1])
@pytest.mark.parametrize("check_every", [1, 50])
def test_stale_warm_impulse_that_opens_a_closing_contact_is_not_converged(check_every, skip):
    # exact: r_n = sin 30 * 1 m/s / W_nn = 0.5 m, r_t = mu r_n on the left; nothing on the right
    mass = _mass()
    rn = SPEED * np.sin(ANGLE) * mass
    exact = np.array([[rn, MU * rn], [0.0, 0.0]])
    for warm in ([[0.0, 0.0], [STALE, 0.0]], [[0.0, 0.0], [0.0, 0.0]]):
        R, un, it = _solve_on_held_supports(warm, check_every, skip)
        assert un.min() >= -APPROACH_TOL, (warm, un, it)
        np.testing.assert_allclose(R, exact, rtol=1e-12, atol=1e-15 * rn)
    # the right contact opens: the end velocity leaves it at +(cos 60 + ...) > 0
    assert un[1] > 0.5


def test_pyramid_step_with_a_stale_warm_impulse_matches_the_cold_start():
    # The same scene through the engine's step (detection, warm start from the force memory):
    # three free disks, no gravity (g = 0: the only motion is the top disk's), base disks
    # touching (30 degrees from the vertical), far from the walls, no plate.
    D = 0.1
    base_y = 0.05
    xa = 0.5 * D - R_DISK
    top = (0.5 * D, base_y + 2 * R_DISK * np.cos(ANGLE))
    x = [top[0], xa, xa + 2 * R_DISK]  # 0 top, 1 left base, 2 right base
    y = [top[1], base_y, base_y]
    p = EngineSettings(g=0.0).kernel(D, 1.0, MU, MU)
    ends = {}
    normal = {}
    for warm in (STALE, 0.0):
        b = Bodies(x, y, R_DISK, RHO, vx=[-SPEED, 0.0, 0.0])
        ws_cnt, ws_j, ws_r = b.W[W_WS_CNT:W_WS_R + 1]
        assert ws_j.shape[1] == WARM_SLOTS
        ws_cnt[0] = 1  # the top disk (candidate, lower index) remembers its right contact
        ws_j[0, 0] = 2
        ws_r[0, 0] = (warm, 0.0)
        vx0 = b.vx.copy()
        m, it = b.step(p, has_base=False)
        ci, cj, R = b.contacts
        C = b.W[W_C]
        pairs = [(int(ci[k]), int(cj[k])) for k in range(m)]
        assert (0, 1) in pairs and (0, 2) in pairs
        assert pairs.index((0, 1)) < pairs.index((0, 2))  # the closing contact is visited first
        un = _normal_speeds(ci, cj, C, m, b.vx, b.vy, b.w, p.dt)
        assert un.min() >= -APPROACH_TOL, (warm, pairs, un, it)
        ends[warm] = {pr: R[k].copy() for k, pr in enumerate(pairs)}
        normal = {pr: C[k, :2].copy() for k, pr in enumerate(pairs)}
        assert vx0[0] == -SPEED
    # the stale warm start ends where the cold start does (to rounding: its first sweep adds
    # and removes 5 N s), and both are the exact solution: the left contact sliding between
    # two mobile disks (W_nn = 2/m), along the normal at the predicted configuration (the
    # top disk moved by theta h v = -2.5e-4 m sideways: n_x = 0.481 instead of sin 30), the
    # others open
    mass = _mass()
    dx, dy = top[0] - p.theta * p.dt * SPEED - xa, top[1] - base_y
    nx = dx / np.hypot(dx, dy)
    np.testing.assert_allclose(normal[(0, 1)], [nx, dy / np.hypot(dx, dy)], rtol=1e-12)
    rn = SPEED * nx * mass / 2
    for pr in ends[0.0]:
        np.testing.assert_allclose(ends[STALE][pr], ends[0.0][pr], rtol=1e-12, atol=1e-15 * rn)
    np.testing.assert_allclose(ends[0.0][(0, 1)], [rn, MU * rn], rtol=1e-12)
    np.testing.assert_allclose(ends[0.0][(0, 2)], [0.0, 0.0], atol=1e-15 * rn)


@pytest.mark.parametrize("check_every", [1, 50])
def test_whole_quad_test_solves_the_pyramid_from_the_stale_warm_start(check_every):
    # LMGC90's whole 'Quad' test (QuadDV, QuadDVR, |MeanDVoR|) on the same scene: the sweep
    # that zeroes the stale impulse has rloc = (5 + 0) / 2 != 0, so it is not converged
    # either, and the solve ends at the exact solution
    mass = _mass()
    rad = np.array([R_DISK])
    im, iI = engine.inverse_mass_and_inertia(rad, np.array([RHO]))
    s, c = np.sin(ANGLE), np.cos(ANGLE)
    C = np.array([[s, c, 0.0, 1 / mass, 3 / mass, MU], [-s, c, 0.0, 1 / mass, 3 / mass, MU]])
    ci, cj = np.array([0, 0]), np.array([WALL_LEFT, WALL_RIGHT])
    R = np.array([[0.0, 0.0], [STALE, 0.0]])
    vx, vy, w = np.array([-SPEED]), np.zeros(1), np.zeros(1)
    p = EngineSettings(stop_test="quad")
    gauss_seidel(2, ci, cj, C, R, np.empty(2, np.int64), vx, vy, w, rad, im, iI, np.array([0]),
                 1, p.dt, p.tol, p.max_iter, check_every, ORDER_DETECTION, 1, np.uint64(1),
                 STOP_QUAD)
    rn = SPEED * s * mass
    np.testing.assert_allclose(R, [[rn, MU * rn], [0.0, 0.0]], rtol=1e-12, atol=1e-15 * rn)
    assert _normal_speeds(ci, cj, C, 2, vx, vy, w, p.dt).min() >= -APPROACH_TOL


def test_complementarity_residual_is_zero_exactly_at_the_solution():
    # The held-supports scene, with the end velocities built here from the impulses
    # (v = v_free + r_n n / m + r_t t / m, w = R r_t / I): the exact solution has residual 0
    # (to rounding), the force-free state the old exit left has no impulse and a closing
    # contact (residual 1 by definition where, as here, g = 0 leaves no weight to scale by),
    # and a frictionless answer (r_t = 0: the contact
    # slides with no friction force) or one that overshoots (r_n 10% high: the contact opens
    # with a force) violates the law at a fraction of the impulse scale.
    mass = _mass()
    inertia = 0.5 * mass * R_DISK**2
    s, c = np.sin(ANGLE), np.cos(ANGLE)
    C = np.array([[s, c, 0.0, 1 / mass, 3 / mass, MU], [-s, c, 0.0, 1 / mass, 3 / mass, MU]])
    ci, cj = np.array([0, 0]), np.array([WALL_LEFT, WALL_RIGHT])
    rad = np.array([R_DISK])
    rn = SPEED * s * mass

    def residual(r_left):
        rn_, rt_ = r_left
        n, t = C[0, :2], np.array([C[0, 1], -C[0, 0]])
        v = np.array([-SPEED, 0.0]) + (rn_ * n + rt_ * t) / mass
        R = np.array([r_left, [0.0, 0.0]], float)
        return complementarity_residual(2, ci, cj, C, R, v[:1], v[1:], np.array(
            [R_DISK * rt_ / inertia]), rad, 5e-4, 0.0)

    assert residual((rn, MU * rn)) < 1e-14
    assert residual((0.0, 0.0)) == 1.0
    assert 0.1 < residual((rn, 0.0)) < 1.0
    assert 0.01 < residual((1.1 * rn, 1.1 * MU * rn)) < 1.0
