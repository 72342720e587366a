"""The planar reduction: spheres confined to a plane by two frictionless walls, with a disk's
mass and inertia, are the 2D engine's disks. On the 2D engine's deterministic scenes the sphere
engine gives its numbers to the solver's tolerance: the first steps of a trial (its column
falling onto the plate, until chaos would separate any two codes), and the bare arch above and
below its friction threshold, with its forces."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.engine import spheres
from pipeclog.engine.spheres.state import new_contacts
from pipeclog.engine.spheres.trial import new_state
from pipeclog.engine.spheres.trial import run_steps as sphere_steps
from pipeclog.engine.state import WARM_SLOTS
from pipeclog.model.protocol import PipePoint, pipe_height, prepare
from pipeclog.model.settings import EngineSettings, preset

D_DISK = 0.01
R = 0.5 * D_DISK
RHO = 7800.0


def disks_and_spheres(x, y, p, steps):
    """The same scene stepped ``steps`` times by both engines, plate present: (2D state,
    sphere state, 2D sweeps, sphere sweeps)."""
    n = len(x)
    rad = np.full(n, R)
    im, iI = engine.inverse_mass_and_inertia(rad, np.full(n, RHO))
    x2 = np.array(x, float)
    y2 = np.array(y, float)
    S2 = (x2, y2, np.zeros(n), np.zeros(n), np.zeros(n), rad, im, iI,
          *(np.empty(n) for _ in range(4)))
    cap = engine.contact_capacity(n)
    W2 = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
          np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
          np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
    c2 = np.zeros(3)
    engine.run_steps(S2, W2, np.argsort(y2), n, True, p, np.uint64(1), steps, c2)
    X = np.stack([x, y, np.zeros(n)], axis=1)
    S3 = new_state(X, rad, im, iI)
    c3 = np.zeros(3)
    sphere_steps(S3, new_contacts(n, spheres.contact_capacity(n)), np.argsort(X[:, 1]), n,
                 True, p, spheres.SLAB, R, steps, c3)
    return S2, S3, c2, c3


@pytest.mark.parametrize("D_over_d,trial", [(2.5, 3), (2.8, 0)])
def test_the_first_steps_of_a_trial_are_the_2d_engines(D_over_d, trial):
    """The column of a trial falls onto the plate: the lowest disk lands after ~28 steps of
    5e-4 s, and by 140 the bottom of the column is in contact. Before the first contact the two
    engines agree bit for bit; after it, positions and velocities agree to the solver's
    tolerance (the sweeps' counts may not: a step whose stopping test lands next to the
    tolerance stops a sweep earlier in one code than in the other, from rounding)."""
    point = PipePoint(D_DISK, D_over_d, 0.4, 30)
    X0, Y0, _ = prepare(point, [trial])
    s = preset("paper")
    p = s.kernel(point.D, pipe_height(point), 0.4, 0.4)
    S2, S3, c2, c3 = disks_and_spheres(X0[0], Y0[0], p, 20)
    assert c2[0] == c3[0]  # the same sweeps (the visits count the planes too)
    np.testing.assert_array_equal(S3[0][:, 0], S2[0])  # free fall: bit for bit
    np.testing.assert_array_equal(S3[0][:, 1], S2[1])
    S2, S3, c2, c3 = disks_and_spheres(X0[0], Y0[0], p, 140)
    assert c2[2] > 30 * 140  # contacts were solved
    speed = np.abs(S2[3]).max()
    np.testing.assert_allclose(S3[1][:, 0], S2[2], atol=s.tol * speed)
    np.testing.assert_allclose(S3[1][:, 1], S2[3], atol=s.tol * speed)
    np.testing.assert_allclose(S3[2][:, 2], S2[4], atol=s.tol * speed / R)
    np.testing.assert_allclose(S3[0][:, 0], S2[0], atol=s.tol * D_DISK)
    np.testing.assert_allclose(S3[0][:, 1], S2[1], atol=s.tol * D_DISK)
    assert np.all(S3[0][:, 2] == 0.0) and np.all(S3[1][:, 2] == 0.0)  # it stays in the plane
    assert np.all(S3[2][:, :2] == 0.0)


def symmetric_arch(D_over_d):
    D = D_over_d * D_DISK
    theta = np.arccos(0.5 * D_over_d - 0.5)
    return [R, 0.5 * D, D - R], [R, R + D_DISK * np.sin(theta), R], D, theta


def both_trials(x, y, D, mu):
    s = EngineSettings(tol=1e-6, max_discharge_steps=4000)
    p = s.kernel(D, 1.0, mu, mu)
    n = len(x)
    rad = np.full(n, R)
    rho = np.full(n, RHO)
    st2 = np.zeros(engine.NSTATS)
    cap = engine.contact_capacity(n)
    cont2 = np.zeros((cap, 6))
    none = np.zeros(0, np.int64)
    engine.run_trial(np.array(x), np.array(y), rad, rho, True, p, p, np.uint64(7), st2,
                     np.zeros((n, 5)), cont2, none, np.zeros((0, n, 3)), np.zeros((0, cap, 6)),
                     none)
    im, iI = engine.inverse_mass_and_inertia(rad, rho)
    st3 = np.zeros(engine.NSTATS)
    cont3 = np.zeros((spheres.contact_capacity(n), spheres.NCONT))
    X = np.stack([x, y, np.zeros(n)], axis=1)
    spheres.run_trial(X, rad, im, iI, p, p, spheres.SLAB, R, st3, np.zeros((n, spheres.NSPHERE)),
                      cont3, np.zeros((1, spheres.NCONT)))
    named = lambda st: dict(zip(engine.STAT_NAMES, st, strict=True))  # noqa: E731
    st2, st3 = named(st2), named(st3)
    c2 = cont2[: int(st2["contacts_final"])]
    c3 = cont3[: int(st3["contacts_final"])]
    return st2, st3, c2, c3[np.abs(c3[:, 4]) < 0.5]  # the frictionless planes apart


@pytest.mark.parametrize("D_over_d", [2.2, 2.6])
@pytest.mark.parametrize("side", [0.95, 1.05])
def test_the_bare_arch_is_the_2d_engines(D_over_d, side):
    x, y, D, theta = symmetric_arch(D_over_d)
    mu = side * 3 * np.sin(theta) / (1 + 3 * np.cos(theta))
    st2, st3, c2, c3 = both_trials(x, y, D, mu)
    assert st3["outcome"] == st2["outcome"]
    assert st2["outcome"] == (engine.CLOGGED if side > 1 else engine.FLOWED)
    assert st3["discharge_steps"] == st2["discharge_steps"]
    if side > 1:
        np.testing.assert_array_equal(c3[:, :2], c2[:, :2])
        np.testing.assert_allclose(c3[:, [2, 3]], c2[:, [2, 3]], atol=1e-12)
        scale = np.abs(c2[:, 4]).max()
        np.testing.assert_allclose(c3[:, 5], c2[:, 4], atol=1e-6 * scale)
        np.testing.assert_allclose(c3[:, 6], np.abs(c2[:, 5]), atol=1e-6 * scale)
