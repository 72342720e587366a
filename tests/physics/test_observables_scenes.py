"""Observables on hand-built scenes run through the engine, checked against statics.

A bare symmetric three-disk arch (Fig. 1(d) of Zhou et al.): wall disks at x = R and
x = D - R resting on the base plate, the middle disk at x = D/2, height d sin(theta) above
them, theta = arccos(0.5 D/d - 0.5) (Eq. 1). The plate is then removed. Force and torque
balance of the bare arch (weight G = rho pi R^2 g per metre of thickness, the wall disk
touched only by the wall and the middle disk):
    wall friction f_1 = disk-disk friction f_2 = 3 G / 2
    disk-disk normal F_2 = G (1 + 3 cos theta) / (2 sin theta)
    wall normal      F_1 = G (3 + cos theta) / (2 sin theta)
so the arch holds iff mu >= mu_c = 3 sin theta / (1 + 3 cos theta) (f_2 <= mu F_2 binds
first). Above mu_c it must clog with exactly these forces; below, it must fall out.
"""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.model.observables import compute_observables, disk_weight
from pipeclog.model.protocol import PipePoint, TrialResults
from pipeclog.model.settings import EngineSettings

D_DISK = 0.01  # m
RHO = 7800.0  # kg/m^3
TOL_SOLVER = 1e-7  # Gauss-Seidel tolerance of these scenes
# relative, forces against the static balance: 100 tol (a linearly converging Gauss-Seidel
# at a rate below 0.99 a sweep is within its last change / (1 - rate) of the solution)
RTOL_FORCE = 100 * TOL_SOLVER
ATOL_ANGLE = 1e-5  # rad, theta against Eq. 1 (the arch does not move once released)
RATIOS = (2.2, 2.5, 2.8)


def eq1_theta(D_over_d):
    return np.arccos(0.5 * D_over_d - 0.5)


def mu_hold(theta):
    return 3 * np.sin(theta) / (1 + 3 * np.cos(theta))


def run_arch(D_over_d, mu):
    """The bare arch on a plate, then the plate removed: a one-trial TrialResults."""
    R = D_DISK / 2
    D = D_over_d * D_DISK
    th = eq1_theta(D_over_d)
    x = np.array([R, D / 2, D - R])
    y = np.array([R, R + D_DISK * np.sin(th), R])
    settings = EngineSettings(tol=TOL_SOLVER, max_discharge_steps=2000)
    p = settings.kernel(D, 0.1, mu, mu, base_y=0.0)
    cap = engine.contact_capacity(3)
    st = np.zeros(engine.NSTATS)
    disk = np.zeros((3, 5))
    cont = np.zeros((cap, 6))
    e = np.zeros(0, np.int64)
    engine.run_trial(
        x,
        y,
        np.full(3, R),
        np.full(3, RHO),
        True,
        p,
        p,
        np.uint64(1),
        st,
        disk,
        cont,
        e,
        np.zeros((0, 3, 3)),
        np.zeros((0, cap, 6)),
        e,
    )
    point = PipePoint(d=D_DISK, D_over_d=D_over_d, mu=mu, N=3, density=RHO)
    return TrialResults(
        point, settings, np.array([0]), 0, st[None], disk[None], cont[None], D, 0.1, 0.0, 1
    )


@pytest.mark.parametrize("D_over_d", RATIOS)
def test_symmetric_arch_geometry_and_forces(D_over_d):
    th = eq1_theta(D_over_d)
    mu = 1.2 * mu_hold(th)
    res = run_arch(D_over_d, mu)
    assert res.outcome[0] == engine.CLOGGED
    obs = compute_observables(res, ["arch", "bulk"])
    G = disk_weight(D_DISK, RHO, res.settings.g)

    assert obs["arch_found"][0] == 1
    assert obs["arch_size"][0] == 3
    assert obs["theta_left"][0] == pytest.approx(th, abs=ATOL_ANGLE)
    assert obs["theta_right"][0] == pytest.approx(th, abs=ATOL_ANGLE)
    assert obs["arch_y"][0] == pytest.approx(D_DISK / 2, abs=1e-6)
    assert obs["t_f"][0] == 0.0  # the arch never moved

    assert obs["arch_contact_count"][0] == 4
    kind = obs["arch_kind"]
    np.testing.assert_array_equal(kind, [1, 0, 0, 1])  # wall, disk-disk, disk-disk, wall
    fn, ft = obs["arch_fn"], obs["arch_ft"]
    F1 = G * (3 + np.cos(th)) / (2 * np.sin(th))
    F2 = G * (1 + 3 * np.cos(th)) / (2 * np.sin(th))
    np.testing.assert_allclose(fn[kind == 1], F1, rtol=RTOL_FORCE)
    np.testing.assert_allclose(fn[kind == 0], F2, rtol=RTOL_FORCE)
    np.testing.assert_allclose(ft, 1.5 * G, rtol=RTOL_FORCE)
    np.testing.assert_allclose(obs["arch_angle"][kind == 0], th, atol=ATOL_ANGLE)
    assert np.all(np.isnan(obs["arch_angle"][kind == 1]))
    # the mobilized friction of the disk-disk contacts: f_2 / (mu F_2) = mu_c / mu
    np.testing.assert_allclose(ft[kind == 0] / (mu * fn[kind == 0]), 1 / 1.2, rtol=RTOL_FORCE)

    # bulk: 3 disks, 2 disk-disk and 2 disk-wall contacts
    assert obs["N_f_pp"][0] == pytest.approx(2 * 2 / 3)
    assert obs["N_f_pw"][0] == pytest.approx(2 / 3)
    assert obs["bulk_contact_count"][0] == 2
    np.testing.assert_allclose(obs["bulk_fn"], F2, rtol=RTOL_FORCE)


@pytest.mark.parametrize("D_over_d", RATIOS)
def test_arch_below_threshold_falls_and_has_no_arch(D_over_d):
    res = run_arch(D_over_d, 0.8 * mu_hold(eq1_theta(D_over_d)))
    assert res.outcome[0] == engine.FLOWED
    obs = compute_observables(res, ["arch", "bulk"])
    assert obs["arch_found"][0] == 0
    assert obs["arch_size"][0] == -1
    assert np.isnan(obs["theta_left"][0]) and np.isnan(obs["N_f_pp"][0])
    assert obs["arch_contact_count"][0] == 0 and len(obs["arch_fn"]) == 0
    assert obs["bulk_contact_count"][0] == 0 and len(obs["bulk_fn"]) == 0


def test_t_f_on_a_real_run_is_the_last_time_a_disk_moved_faster_than_flow_speed():
    # t_f of a disk: the last time after the plate's removal at which it moved faster than
    # flow_speed. flow_speed only reads the motion, so runs at two values of it are the same
    # run (bitwise). With flow_speed = stop_speed, t_f and the clog criterion (the largest
    # speed below stop_speed) read the same speeds: the step before the clog was declared some
    # disk still in the pipe was faster than stop_speed, so the latest t_f of all disks is
    # t_clog - dt (that disk may leave the pipe with the last step: the disks that stay may
    # have stopped long before). A disk faster than a larger flow_speed is faster
    # than a smaller one: each disk's t_f can only be earlier at the larger flow_speed.
    from pipeclog.engine.state import DALIVE, DTF
    from pipeclog.model.protocol import run_trials

    point = PipePoint(D_DISK, 2.6, 0.9, 20)  # deep in the clogging regime (Fig. 2(b))
    base = EngineSettings()
    low = run_trials(point, 3, base.replace(flow_speed=base.stop_speed), keep_state=True,
                     threads=1)
    high = run_trials(point, 3, base.replace(flow_speed=1e-2), keep_state=True, threads=1)
    np.testing.assert_array_equal(low.stats, high.stats)
    same = [k for k in range(low.disks.shape[2]) if k != DTF]
    np.testing.assert_array_equal(low.disks[:, :, same], high.disks[:, :, same])
    clogged = low.outcome == engine.CLOGGED
    assert clogged.any()
    dt = base.dt
    for t in np.flatnonzero(clogged):
        alive = low.disks[t, :, DALIVE] > 0
        t_clog = low.stat("t_clog")[t]
        assert low.disks[t, :, DTF].max() == pytest.approx(t_clog - dt, abs=1e-12)
        assert (high.disks[t, :, DTF] <= low.disks[t, :, DTF]).all()
        # the released column falls at g: three steps give 3 g dt = 1.5e-2 m/s > 1e-2, so a
        # disk that fell with it for three steps has t_f >= 3 dt at the larger flow_speed too
        assert (high.disks[t, ~alive, DTF] >= 3 * dt - 1e-12).all()
        # the observable t_f is that of one of the remaining disks (the arch's leftmost)
        obs = compute_observables(low, ["arch"])
        if obs["arch_found"][t] == 1:
            assert obs["t_f"][t] in set(low.disks[t, alive, DTF].tolist())
