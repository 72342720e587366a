"""Physics of the engine against analytic answers: free fall, rest, arch force balance,
wall sliding, and invariants (determinism, chunk invariance, no NaN)."""

import numpy as np
import pytest
from conftest import (
    D_DISK,
    R_DISK,
    RHO,
    WEIGHT,
    G,
    assert_exit_within_a_step,
    bare_arch_threshold,
    force_rtol,
    loaded_arch_threshold,
    run_disks,
    symmetric_arch,
)

from pipeclog import engine
from pipeclog.engine.state import BASE, WARM_SLOTS
from pipeclog.engine.step import step
from pipeclog.model.protocol import PipePoint, pipe_height, prepare, run_trials
from pipeclog.model.settings import EngineSettings

DT = 5e-4


@pytest.mark.parametrize("y0", [0.02, 0.1, 0.37])
def test_free_fall_exit_time(y0, solver):
    st, _, _ = run_disks([0.013], [y0], D=0.026, mu=0.4, base=False, solver=solver)
    assert st["outcome"] == engine.FLOWED
    assert_exit_within_a_step(st["t_end"], y0 + R_DISK, DT)


@pytest.mark.parametrize("mu", [0.0, 0.4, 2.0])
def test_disk_against_one_wall_slides_down(mu, solver):
    # touching the left wall: gravity is parallel to the wall, no normal force, no friction
    y0 = 0.05
    st, _, _ = run_disks([R_DISK], [y0], D=0.026, mu=mu, base=False, solver=solver)
    assert st["outcome"] == engine.FLOWED
    assert_exit_within_a_step(st["t_end"], y0 + R_DISK, DT)


def test_disk_at_rest_on_plate_carries_its_weight(solver):
    n = 1
    x = np.array([0.013])
    y = np.array([R_DISK])
    vx, vy, w = np.zeros(n), np.zeros(n), np.zeros(n)
    rad = np.full(n, R_DISK)
    m = RHO * np.pi * R_DISK**2
    im, iI = np.full(n, 1 / m), np.full(n, 2 / (m * R_DISK**2))
    S = (x, y, vx, vy, w, rad, im, iI, *(np.empty(n) for _ in range(4)))
    cap = engine.contact_capacity(n)
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
         np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
    p = EngineSettings(tol=1e-10, check_every=1, solver=solver).kernel(0.026, 1.0, 0.4, 0.4)
    order = np.arange(n)
    rng = np.uint64(1)
    for _ in range(200):
        nc, it, solves, err, pen, of, rng = step(S, W, order, n, True, p, rng)
    assert nc == 1 and W[1][0] == BASE
    assert W[3][0, 0] == pytest.approx(m * G * DT, rel=1e-12)
    assert abs(W[3][0, 1]) < 1e-15
    assert abs(y[0] - R_DISK) < 1e-12 and abs(vy[0]) < 1e-12 and abs(vx[0]) < 1e-15


@pytest.mark.parametrize("D_over_d", [2.2, 2.5, 2.8])
@pytest.mark.parametrize("side", [0.95, 1.05])
def test_bare_arch_holds_exactly_above_its_friction_threshold(D_over_d, side, solver):
    x, y, D, theta = symmetric_arch(D_over_d)
    mu = side * bare_arch_threshold(theta)
    st, disk, cont = run_disks(x, y, D, mu, max_discharge_steps=4000, tol=1e-6, solver=solver)
    if side > 1:
        assert st["outcome"] == engine.CLOGGED and st["remaining"] == 3
        # forces of the static balance: disk-disk F2 and wall F1 normals, f = 3G/2
        F2 = WEIGHT * (1 + 3 * np.cos(theta)) / (2 * np.sin(theta))
        F1 = WEIGHT * (3 + np.cos(theta)) / (2 * np.sin(theta))
        pp = cont[cont[:, 1] >= 0]
        pw = cont[cont[:, 1] < 0]
        assert len(pp) == 2 and len(pw) == 2
        rtol = force_rtol(1e-6)
        np.testing.assert_allclose(pp[:, 4], F2, rtol=rtol)
        np.testing.assert_allclose(pw[:, 4], F1, rtol=rtol)
        np.testing.assert_allclose(np.abs(pw[:, 5]), 1.5 * WEIGHT, rtol=rtol)
    else:
        assert st["outcome"] == engine.FLOWED


@pytest.mark.parametrize("D_over_d", [2.5, 2.6])
@pytest.mark.parametrize("k", [5.0, 50.0])
def test_loaded_arch_threshold_tends_to_eq7(D_over_d, k, solver):
    x, y, D, theta = symmetric_arch(D_over_d)
    mu_c = loaded_arch_threshold(theta, k)
    assert mu_c > np.tan(theta / 2)  # Eq. 7 is the limit of a heavy load
    rho = [RHO, k * RHO, RHO]
    held = run_disks(x, y, D, 1.03 * mu_c, rho=rho, tol=1e-6, max_discharge_steps=4000,
                     solver=solver)[0]
    fell = run_disks(x, y, D, 0.97 * mu_c, rho=rho, tol=1e-6, max_discharge_steps=4000,
                     solver=solver)[0]
    assert held["outcome"] == engine.CLOGGED
    assert fell["outcome"] == engine.FLOWED


@pytest.mark.parametrize("D_over_d", [2.5, 2.8])
def test_frictionless_column_never_clogs(D_over_d, solver):
    res = run_trials(PipePoint(D_DISK, D_over_d, 0.0, 25), 4, EngineSettings(solver=solver))
    assert (res.outcome == engine.FLOWED).all()


def test_same_seed_same_numbers_and_chunk_invariance(solver):
    point = PipePoint(D_DISK, 2.7, 0.4, 20)
    s = EngineSettings(solver=solver)
    a = run_trials(point, np.arange(6), s)
    b = run_trials(point, np.arange(6), s)
    c1 = run_trials(point, np.arange(0, 2), s, threads=1)
    c2 = run_trials(point, np.arange(2, 6), s)
    np.testing.assert_array_equal(a.stats, b.stats)
    np.testing.assert_array_equal(a.stats, np.vstack([c1.stats, c2.stats]))
    d = run_trials(point, np.arange(6), s, seed=1)
    assert not np.array_equal(a.stats, d.stats)


def _column_state(point, cap):
    X0, Y0, seeds = prepare(point, [0])
    n = point.N
    rad = np.full(n, R_DISK)
    im, iI = engine.inverse_mass_and_inertia(rad, np.full(n, RHO))
    S = (X0[0].copy(), Y0[0].copy(), np.zeros(n), np.zeros(n), np.zeros(n), rad, im, iI,
         *(np.empty(n) for _ in range(4)))
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
         np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
    return S, W, np.argsort(S[1], kind="stable"), np.uint64(seeds[0])


def test_a_contact_list_that_grows_changes_no_number():
    # A step that finds more contacts than the list has rows is undone and taken again with
    # more rows (trial.advance): a column falling onto the plate with room for one contact
    # must follow, bit for bit, the one that had room for all from the start.
    point = PipePoint(D_DISK, 2.6, 0.4, 30)
    p = EngineSettings().kernel(point.D, pipe_height(point), 0.4, 0.4)
    small = _column_state(point, 1)
    ample = _column_state(point, engine.contact_capacity(point.N))
    W_s, W_a = small[1], ample[1]
    rng_s = rng_a = small[3]
    most = 0
    for _ in range(600):
        W_s, m_s, it_s, _, err_s, pen_s, rng_s = engine.advance(small[0], W_s, small[2],
                                                                point.N, True, p, rng_s)
        W_a, m_a, it_a, _, err_a, pen_a, rng_a = engine.advance(ample[0], W_a, ample[2],
                                                                point.N, True, p, rng_a)
        assert (m_s, it_s, err_s, pen_s) == (m_a, it_a, err_a, pen_a)
        most = max(most, m_s)
    assert most > 30 and len(W_a[0]) == engine.contact_capacity(point.N)  # never grew
    assert most <= len(W_s[0]) < 4 * most  # grew, to the room it needed
    for a, b in zip(small[0][:5], ample[0][:5], strict=True):  # x, y, vx, vy, w
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(W_s[3][:m_s], W_a[3][:m_a])  # the impulses


@pytest.mark.parametrize("order", ["detection", "reversed", "symmetric", "shuffled"])
def test_skipping_unchanged_contacts_changes_no_number(order):
    # the skip is exact: bitwise the same trials, only fewer single-contact solves (and, at an
    # exact fixed point, fewer sweeps); shuffled keeps its sweeps (its random stream)
    point = PipePoint(D_DISK, 2.6, 0.4, 30)
    on = run_trials(point, np.arange(3), EngineSettings(order=order), keep_state=True)
    off = run_trials(point, np.arange(3), EngineSettings(order=order, skip_unchanged=False),
                     keep_state=True)
    counts = [k for k, name in enumerate(engine.STAT_NAMES) if name in (
        "total_iterations", "contact_updates", "contact_solves", "iterations_mean",
        "iterations_max") or name.startswith(("steps_", "visits_"))]
    np.testing.assert_array_equal(np.delete(on.stats, counts, 1), np.delete(off.stats, counts, 1))
    np.testing.assert_array_equal(on.disks, off.disks)
    np.testing.assert_array_equal(on.contacts, off.contacts)
    assert (off.stat("contact_solves") == off.stat("contact_updates")).all()
    assert on.stat("contact_solves").sum() < 0.9 * off.stat("contact_solves").sum()


def test_large_column_ends_sanely():
    N = 500
    res = run_trials(PipePoint(D_DISK, 2.3, 0.4, N), 1, keep_state=True)
    st = res.stats[0]
    finite = np.delete(res.stats, engine.STAT_NAMES.index("t_clog"), axis=1)  # NaN: no clog
    assert np.isfinite(finite).all() and np.isfinite(res.disks).all()
    assert res.outcome[0] in (engine.FLOWED, engine.CLOGGED)
    assert res.stat("settled")[0] == 1
    # overlap is the stopped solve's error (test_extremes.pen_bound): at most about 100 steps
    # of tol times the landing speed from the column's top
    s = res.settings
    assert res.stat("max_penetration")[0] < 100 * s.tol * np.sqrt(2 * s.g * res.H) * s.dt
    # the bed lies below the top of the initial column, N d (1 + gap): nothing rises above
    # where it started without energy from outside, so phi_b >= pi / (4 (1 + gap) D/d); and no
    # packing of equal disks is denser than the hexagonal one, pi / (2 sqrt 3) (walls only
    # lower it)
    h = res.stat("h_p_i")[0]
    phi = N * np.pi * D_DISK**2 / (4 * h * 2.3 * D_DISK)
    assert h <= N * D_DISK * (1 + res.point.gap)
    assert np.pi / (4 * (1 + res.point.gap) * 2.3) <= phi < np.pi / (2 * np.sqrt(3)), phi
    # flowed: nobody is left; clogged: an arch across D = 2.3 d takes at least three disks
    # (two span at most 2 d), and the disks above it stay
    remaining = st[engine.STAT_NAMES.index("remaining")]
    assert remaining == 0 if res.outcome[0] == engine.FLOWED else remaining >= 3
