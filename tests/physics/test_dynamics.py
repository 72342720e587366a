"""Dynamics against exact discrete and analytic solutions: the theta scheme, rolling, an impact
of two disks, the gap term of the contact law, the friction of each contact kind, the force
memory across the plate's removal (warm and cold start), and the energy balance.

Statics (the arch tests) cannot see inertia, theta or the contact law's gap term; these can.
Every expectation below is derived here from mechanics (the step of the Moreau-Jean scheme as
stated in engine/step.py's docstring, conservation laws, force balances), never read from the
engine. Sizes: one to a dozen disks, a few hundred steps.
"""

import numpy as np
import pytest
from conftest import (
    R_DISK,
    RHO,
    Bodies,
    bare_arch_threshold,
    bare_arch_wall_threshold,
    force_rtol,
    run_disks,
    symmetric_arch,
)

from pipeclog import engine
from pipeclog.model.settings import EngineSettings

WIDE = 0.1  # m, a pipe wide enough that a lone disk in its middle never meets a wall
# Machine precision of a position near 1 m after a few hundred steps: each step rounds a
# handful of times at ulp(1 m) = 2.2e-16 m, so the accumulated error stays below 1e-12 m.
ATOL_Y = 1e-12  # m
ATOL_X = 1e-12  # m, the same for a position near 0.05 m
# A lone contact is solved exactly by one single-contact solve (its Delassus matrix is
# diagonal); the second sweep confirms the fixed point. A cap of 20 sweeps is ample, and keeps
# a broken solve that never converges from running 20000 sweeps a step.
LONE_SWEEPS = 20


# ---------------------------------------------------------------- the theta scheme
@pytest.mark.parametrize("theta", [0.5, 0.75, 1.0])
def test_free_fall_is_the_exact_discrete_theta_solution(theta):
    # The step (engine/step.py): V_{k+1} = V_k - g h (no contact), and
    # X_{k+1} = X_k + h ((1 - theta) V_k + theta V_{k+1}). From rest, V_k = -k g h, so
    # y_{k+1} = y_k - g h^2 (k + theta) and y_n = y_0 - g h^2 (n (n - 1) / 2 + n theta).
    # theta and 1 - theta differ here by g h^2 n (2 theta - 1) (3.7e-4 m at theta = 0.75
    # after 300 steps), an update with the end velocity only by g h^2 n (1 - theta).
    y0 = 1.0
    b = Bodies([0.5 * WIDE], [y0], R_DISK, RHO)
    p = EngineSettings(theta=theta).kernel(WIDE, 2.0, 0.4, 0.4)
    h, g = p.dt, p.g
    for n in range(1, 301):
        m, _ = b.step(p, has_base=False)
        assert m == 0
        assert b.vy[0] == pytest.approx(-n * g * h, rel=1e-13, abs=0)
        assert abs(b.y[0] - (y0 - g * h * h * (n * (n - 1) / 2 + n * theta))) <= ATOL_Y
    assert b.x[0] == 0.5 * WIDE and b.vx[0] == 0.0 and b.w[0] == 0.0


# ---------------------------------------------------------------- the contact law's gap term
def test_disk_above_the_plate_falls_freely_until_the_gap_closes_and_never_rebounds():
    # Contact law: u_n(end) + max(0, g_m / h) >= 0, complementary with r_n >= 0, g_m the gap
    # at the predicted configuration y + theta h v. While g_m + h (v - g h) >= 0 (free fall to
    # the end of the step would not close the predicted gap) no impulse acts: the fall is the
    # exact theta solution. Once the contact acts, v(end) = -g_m / h <= 0 and, at theta = 1/2,
    # the new gap is g + h (v + v(end)) / 2 = g_m / 2 >= 0: the disk never overlaps the plate
    # and never moves up (no push-out of an open gap). The step after, g_m = 0 exactly and the
    # disk stops on the plate.
    gap0 = 1e-4  # m, inside the alert distance (1e-3 m) from the start
    y0 = R_DISK + gap0
    b = Bodies([0.5 * WIDE], [y0], R_DISK, RHO)
    p = EngineSettings(max_iter=LONE_SWEEPS).kernel(WIDE, 1.0, 0.4, 0.4, base_y=0.0)
    h, g, th = p.dt, p.g, p.theta
    free = True
    ys = [y0]
    for n in range(1, 60):
        k = n - 1  # the step from y_k, v_k = -k g h
        y_k = y0 - g * h * h * (k * (k - 1) / 2 + k * th)
        v_k = -k * g * h
        g_m = y_k - R_DISK + th * h * v_k
        free = free and g_m + h * (v_k - g * h) >= 0
        m, _ = b.step(p, has_base=True)
        assert m == 1  # the plate is within the alert distance throughout
        if free:
            assert abs(b.y[0] - (y0 - g * h * h * (n * (n - 1) / 2 + n * th))) <= ATOL_Y
        assert b.y[0] >= R_DISK - ATOL_Y  # no overlap
        assert b.y[0] <= ys[-1] + ATOL_Y  # never rises
        ys.append(b.y[0])
    assert not free  # the gap did close (at about sqrt(2 gap0 / g) = 4.5 ms)
    assert abs(b.y[0] - R_DISK) <= ATOL_Y and abs(b.vy[0]) <= 1e-12


# ---------------------------------------------------------------- rolling on the plate
MU_B, MU_W, MU_P = 0.3, 0.45, 0.6  # plate, wall, disk-disk: all different on purpose


@pytest.mark.parametrize("v0", [0.5, -0.3])
def test_sliding_disk_ends_rolling_at_two_thirds_of_its_speed(v0):
    # A disk of I = m R^2 / 2 launched sliding on the plate (v0, no spin). The plate's
    # friction mu_b m g slows the centre at mu_b g and spins the disk up at
    # R (mu_b m g) / I = 2 mu_b g / R, against the slip: the slip speed u = v + w R falls at
    # 3 mu_b g and vanishes at t = v0 / (3 mu_b g). Friction acts at the contact point and
    # the weight and normal force pass through it, so the angular momentum about that point,
    # I w - m R v, is conserved (per step too: every impulse acts there): the disk ends
    # rolling, w R = -v, at v = v0 / (1 + I / (m R^2)) = 2/3 v0 (1/2 v0 if I were m R^2).
    # Discretely, each sliding step takes mu_b g h off v and 2 mu_b g h / R off w (the normal
    # impulse of a resting disk is exactly m g h); the step where the slip would change sign
    # sticks. The wall and disk-disk frictions are set apart from the plate's: using either
    # at the plate changes the time by a third or more.
    b = Bodies([0.5 * WIDE - np.sign(v0) * 0.02], [R_DISK], R_DISK, RHO, vx=[v0])
    p = EngineSettings(max_iter=LONE_SWEEPS).kernel(WIDE, 1.0, MU_P, MU_W, mu_b=MU_B,
                                                    base_y=0.0)
    h, g = p.dt, p.g
    t_roll = abs(v0) / (3 * MU_B * g)
    n_roll = None
    for n in range(1, 301):
        b.step(p, has_base=True)
        slip = b.vx[0] + b.w[0] * R_DISK
        if n_roll is None and abs(slip) <= 1e-12 * abs(v0):
            n_roll = n
        if n_roll is None:  # still sliding: the exact per-step decrements
            assert b.vx[0] == pytest.approx(v0 - np.sign(v0) * MU_B * g * h * n, rel=1e-12)
            assert b.w[0] * R_DISK == pytest.approx(-np.sign(v0) * 2 * MU_B * g * h * n,
                                                    rel=1e-12)
            assert np.sign(slip) == np.sign(v0)
        assert abs(b.y[0] - R_DISK) <= ATOL_Y and abs(b.vy[0]) <= 1e-12
    assert n_roll is not None
    # the slip ends within the step that contains t = v0 / (3 mu_b g)
    assert (n_roll - 1) * h <= t_roll <= n_roll * h
    assert b.vx[0] == pytest.approx(2 / 3 * v0, rel=1e-12)
    assert b.w[0] * R_DISK == pytest.approx(-b.vx[0], rel=1e-12)


@pytest.mark.parametrize("v0", [0.5, -0.3])
@pytest.mark.parametrize("theta", [0.75, 1.0])
def test_sliding_disk_moves_by_the_exact_discrete_theta_solution(theta, v0):
    # Free fall sees theta only in y; here the horizontal velocity changes within each step,
    # so x sees it too. A disk resting on the plate (gap 0, so the normal impulse is m g h
    # each step and y, v_y stay put) launched sideways at v0 without spin slides: the plate's
    # friction impulse mu_b m g h takes a h off v each step (a = mu_b g, s = sign v0), and
    # spins it up against the slip (test_sliding_disk_ends_rolling...): v_k = v0 - s k a h while it
    # slides. The slip v + w R = v0 - 3 s k a h reaches 0 within step n_roll = ceil(|v0| /
    # (3 a h)), which ends rolling at v_r = 2/3 v0 (the angular momentum about the contact
    # point), a speed it keeps. The update X_{k+1} = X_k + h ((1 - theta) V_k + theta V_{k+1})
    # then gives, while sliding (n < n_roll),
    #     x_n = x_0 + n h v0 - s a h^2 (n (n - 1) / 2 + n theta),
    # at n_roll x_{n_roll - 1} + h ((1 - theta) v_{n_roll - 1} + theta v_r), and h v_r a step
    # after. theta and 1 - theta swapped differ by s a h^2 n (2 theta - 1) (3.7e-5 m at
    # theta = 0.75 after 100 steps), the end velocity alone by s a h^2 n (1 - theta).
    b = Bodies([0.5 * WIDE - np.sign(v0) * 0.02], [R_DISK], R_DISK, RHO, vx=[v0])
    p = EngineSettings(theta=theta, max_iter=LONE_SWEEPS).kernel(WIDE, 1.0, MU_P, MU_W,
                                                                 mu_b=MU_B, base_y=0.0)
    h, a, s = p.dt, MU_B * p.g, np.sign(v0)
    x0 = b.x[0]
    n_roll = int(np.ceil(abs(v0) / (3 * a * h)))
    v_r = 2 / 3 * v0
    assert 20 < n_roll < 200  # the slide lasts many steps, and the run sees its end

    def x_sliding(n):
        return x0 + n * h * v0 - s * a * h * h * (n * (n - 1) / 2 + n * theta)

    x_roll = x_sliding(n_roll - 1) + h * ((1 - theta) * (v0 - s * (n_roll - 1) * a * h)
                                          + theta * v_r)
    for n in range(1, 201):
        b.step(p, has_base=True)
        if n < n_roll:
            expected = x_sliding(n)
        else:
            expected = x_roll + (n - n_roll) * h * v_r
        assert abs(b.x[0] - expected) <= ATOL_X, (n, b.x[0] - expected)
        assert abs(b.y[0] - R_DISK) <= ATOL_Y and abs(b.vy[0]) <= 1e-12
    assert b.vx[0] == pytest.approx(v_r, rel=1e-12)


# ---------------------------------------------------------------- impact of two disks
def impact_expectation(mA, mB, IA, IB, RA, RB, vA, vB, wA, wB, mu):
    """Velocities after a perfectly inelastic frictional impact of disk A (left) on disk B
    (right), touching along x (contact point c = A + (RA, 0) = B - (RB, 0)), from rigid-body
    mechanics: the normal impulse P_x stops the normal approach, P_x = -mA mB / (mA + mB)
    (vA_x - vB_x) on A; the tangential impulse P_y either makes the material points at c move
    together (stick: momentum, and each disk's angular momentum about c, conserved, and equal
    contact velocities) or, when that needs |P_y| > mu |P_x|, is mu |P_x| against the slip.
    Returns (vA', vB', wA', wB', stick)."""
    Px = -mA * mB / (mA + mB) * (vA[0] - vB[0])
    # contact velocities: A's point c moves at vA + wA z x (RA, 0) = (vA_x, vA_y + wA RA),
    # B's at (vB_x, vB_y - wB RB); a tangential impulse P_y on A (-P_y on B) changes
    # vA_y by P_y / mA, wA by RA P_y / IA, vB_y by -P_y / mB, wB by RB P_y / IB
    slip = (vA[1] + wA * RA) - (vB[1] - wB * RB)
    per_impulse = 1 / mA + RA**2 / IA + 1 / mB + RB**2 / IB  # d(slip) / d(P_y)
    Py = -slip / per_impulse
    stick = abs(Py) <= mu * abs(Px)
    if not stick:
        Py = -np.sign(slip) * mu * abs(Px)
    vA2 = np.array([vA[0] + Px / mA, vA[1] + Py / mA])
    vB2 = np.array([vB[0] - Px / mB, vB[1] - Py / mB])
    return vA2, vB2, wA + RA * Py / IA, wB + RB * Py / IB, stick


@pytest.mark.parametrize("a_first", [True, False])
@pytest.mark.parametrize("regime", ["stick", "slip"])
def test_impact_of_two_disks_matches_rigid_body_mechanics(regime, a_first):
    # No gravity, no wall near: only the two disks' contact acts. Unequal sizes, densities,
    # velocities and spins, so no term cancels by symmetry. The friction is set from the
    # analytic stick impulse: twice what sticking needs, or half (slip); the walls' and
    # plate's friction are set far from it, so a contact taking the wrong coefficient
    # changes the regime. a_first swaps the disks' indices (the engine orients a pair by
    # index: both orientations must give the same physics).
    RA, RB = 0.005, 0.007  # m
    rhoA, rhoB = 7800.0, 2500.0  # kg/m^3
    mA, mB = rhoA * np.pi * RA**2, rhoB * np.pi * RB**2  # kg (unit thickness)
    IA, IB = 0.5 * mA * RA**2, 0.5 * mB * RB**2  # kg m^2
    # m/s: approaching along x; the same vertical speed, so that the predicted configuration
    # (X + theta h V, where the engine finds the contact) keeps the normal along x
    vA, vB = np.array([0.8, 0.1]), np.array([-0.5, 0.1])
    wA, wB = 40.0, -15.0  # rad/s
    Px = mA * mB / (mA + mB) * (vA[0] - vB[0])
    slip = (vA[1] + wA * RA) - (vB[1] - wB * RB)
    mu_stick = abs(slip / (1 / mA + RA**2 / IA + 1 / mB + RB**2 / IB)) / Px
    mu = 2 * mu_stick if regime == "stick" else 0.5 * mu_stick
    vA2, vB2, wA2, wB2, stick = impact_expectation(mA, mB, IA, IB, RA, RB, vA, vB, wA, wB, mu)
    assert stick == (regime == "stick")

    xA, y = 0.08, 0.5
    xB = xA + RA + RB
    A, B = (0, 1) if a_first else (1, 0)
    x = np.empty(2)
    x[A], x[B] = xA, xB
    b = Bodies(x, [y, y], [RA, RB] if a_first else [RB, RA],
               [rhoA, rhoB] if a_first else [rhoB, rhoA])
    for i, (v, w) in ((A, (vA, wA)), (B, (vB, wB))):
        b.vx[i], b.vy[i], b.w[i] = v[0], v[1], w
    other = 4 * mu + 1.0  # wall and plate friction, far from mu
    p = EngineSettings(g=0.0, max_iter=LONE_SWEEPS).kernel(0.2, 1.0, mu, other, mu_b=other)
    m, _ = b.step(p, has_base=False)
    assert m == 1
    np.testing.assert_allclose([b.vx[A], b.vy[A]], vA2, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose([b.vx[B], b.vy[B]], vB2, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose([b.w[A], b.w[B]], [wA2, wB2], rtol=1e-12)


# ---------------------------------------------------------------- friction of each contact kind
@pytest.mark.parametrize("D_over_d", [2.3, 2.6])
@pytest.mark.parametrize("binding", ["wall", "disk"])
@pytest.mark.parametrize("side", [0.9, 1.1])
def test_bare_arch_threshold_of_the_contact_that_binds(D_over_d, binding, side, solver):
    # The bare arch's statics (conftest) give f = 3G/2 at both the wall and the disk-disk
    # contacts, with normals F1 (wall) and F2 (disk-disk): it holds iff mu_w >= f / F1 =
    # 3 sin th / (3 + cos th) and mu_p >= f / F2 = 3 sin th / (1 + 3 cos th). Give the other
    # kind twice its threshold and put the binding one 10% above or below its own: the arch
    # holds or falls on that one contact kind's coefficient alone. The plate's friction
    # (during deposition only) is set apart from both.
    x, y, D, theta = symmetric_arch(D_over_d)
    wall_c, disk_c = bare_arch_wall_threshold(theta), bare_arch_threshold(theta)
    if binding == "wall":
        mu_w, mu_p = side * wall_c, 2 * disk_c
    else:
        mu_w, mu_p = 2 * wall_c, side * disk_c
    st, _, cont = run_disks(x, y, D, mu_p, mu_w=mu_w, mu_b=0.05, tol=1e-6,
                            max_discharge_steps=4000, solver=solver)
    if side < 1:
        assert st["outcome"] == engine.FLOWED
        return
    assert st["outcome"] == engine.CLOGGED and st["remaining"] == 3
    # the mobilised friction at each kind is that of the statics, whatever mu
    wall = cont[cont[:, 1] < 0]
    pair = cont[cont[:, 1] >= 0]
    assert len(wall) == 2 and len(pair) == 2
    np.testing.assert_allclose(np.abs(wall[:, 5]) / wall[:, 4], wall_c, rtol=force_rtol(1e-6))
    np.testing.assert_allclose(np.abs(pair[:, 5]) / pair[:, 4], disk_c, rtol=force_rtol(1e-6))


# ---------------------------------------------------------------- force memory: warm, cold
@pytest.mark.parametrize("cold_start", [False, True])
def test_arch_survives_the_plate_removal_only_through_its_force_memory(cold_start, solver):
    # Protocol: the plate is removed and the contacts keep their impulses (warm start). From
    # zero impulses (cold start) the force-free fall of the whole arch is a rigid solution:
    # all three disks get the same -g h, so no contact velocity closes (the wall normals are
    # horizontal) and Gauss-Seidel from zero finds no impulse. Warm, the arch at 1.2 times its
    # threshold holds; cold, it falls as one body, and the last disk (the middle one, its top
    # at y_top = R + d sin th + R) leaves at the exact discrete free-fall step: the first n
    # with y_top - g h^2 (n (n - 1) / 2 + n theta) < 0.
    x, y, D, theta = symmetric_arch(2.5)
    st, _, _ = run_disks(x, y, D, 1.2 * bare_arch_threshold(theta), tol=1e-6,
                         cold_start=cold_start, max_discharge_steps=4000, solver=solver)
    if not cold_start:
        assert st["outcome"] == engine.CLOGGED and st["remaining"] == 3
        return
    assert st["outcome"] == engine.FLOWED
    s = EngineSettings()
    h, g = s.dt, s.g
    y_top = y[1] + R_DISK
    n = np.arange(1, 1000)
    first = n[y_top - g * h * h * (n * (n - 1) / 2 + n * s.theta) < 0][0]
    assert st["discharge_steps"] == first


# ---------------------------------------------------------------- energy
def loose_disks(rng, n, D, y_lo, y_hi, r_lo, r_hi):
    """Non-overlapping disks at random in [0, D] x [y_lo, y_hi] (rejection sampling)."""
    xs, ys, rs = [], [], []
    while len(xs) < n:
        r = rng.uniform(r_lo, r_hi)
        x = rng.uniform(r, D - r)
        y = rng.uniform(y_lo + r, y_hi - r)
        if all(np.hypot(x - a, y - c) > r + q for a, c, q in zip(xs, ys, rs, strict=True)):
            xs.append(x)
            ys.append(y)
            rs.append(r)
    return np.array(xs), np.array(ys), np.array(rs)


def test_kinetic_energy_never_increases_in_collisions_without_gravity():
    # Without gravity nothing outside the disks does work. In a step the contact impulses r
    # (local velocities u_free before, u = u_free + W r after, W = H^T M^-1 H positive
    # semi-definite) change the kinetic energy by r . (u_free + u) / 2
    # = r . u - r . W r / 2 <= r . u, and r . u <= 0 contact by contact: r_n > 0 only where
    # u_n = -max(0, g_m) / h <= 0, and friction opposes the slip or sticks. So with the
    # contact problem solved (tight tolerance) the energy can only fall, by inelastic
    # impacts and friction; it falls over the run since the disks do collide.
    rng = np.random.default_rng(3)
    D = 0.03
    x, y, r = loose_disks(rng, 10, D, 0.0, 0.08, 0.003, 0.006)
    b = Bodies(x, y, r, RHO, vx=rng.normal(0, 0.5, 10), vy=rng.normal(0, 0.5, 10),
               w=rng.normal(0, 50, 10))
    p = EngineSettings(g=0.0, tol=1e-12, check_every=1).kernel(D, 0.08, 0.5, 0.3,
                                                               mu_b=0.4, base_y=0.0)
    e0 = e = b.energy(0.0)
    contacts = 0
    for _ in range(300):
        m, _ = b.step(p, has_base=True)
        contacts += m
        e1 = b.energy(0.0)
        # roundoff of the velocities (1e-16 relative) and a tolerance of 1e-12 in the solve
        assert e1 <= e * (1 + 1e-10), (e, e1)
        e = e1
    assert contacts > 100 and e < 0.9 * e0


def test_energy_rises_at_most_by_the_midpoint_work_of_the_obstacles():
    # With gravity at theta = 1/2 the step changes E = KE + m g y by (engine/step.py's step;
    # u_b the local velocities at the step's start): sum_k r_k . (u_b,k + u_k) / 2. Between
    # two disks gravity does not change the relative velocity (u_b = u_free), so those terms
    # and the rest are <= 0 as in the gravity-free case; at a wall or the plate
    # u_b - u_free = g h (vertical part of n and t), which adds g h P_y / 2, P_y the vertical
    # impulse of the walls and the plate over the step, = sum m dv_y + M g h. So
    # dE <= g h (sum m dv_y + M g h) / 2: a settling column may not gain energy beyond that
    # discretisation term (of order M g^2 h^2), and loses it overall.
    rng = np.random.default_rng(5)
    D = 0.026
    x, y, r = loose_disks(rng, 12, D, 0.0, 0.2, 0.004, 0.006)
    b = Bodies(x, y, r, RHO)
    # the engine's own solver settings: each single-contact solve is exact and the bound
    # holds for the state Gauss-Seidel stops at (measured: to 2e-15 J/m at tol = 1e-4, as at
    # 1e-12)
    p = EngineSettings().kernel(D, 0.3, 0.5, 0.3, mu_b=0.4, base_y=0.0)
    h, g = p.dt, p.g
    mass = b.mass()
    e0 = e = b.energy(g)
    for _ in range(600):
        vy = b.vy.copy()
        b.step(p, has_base=True)
        e1 = b.energy(g)
        Py = float(np.sum(mass * (b.vy - vy)) + mass.sum() * g * h)
        # roundoff: 1e-12 of the energy (E ~ 0.1 J/m, its increments ~ 1e-6 J/m)
        assert e1 - e <= 0.5 * g * h * Py + 1e-12 * abs(e0), (e1 - e, 0.5 * g * h * Py)
        e = e1
    assert e < e0
