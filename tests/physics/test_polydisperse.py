"""Disks of unequal sizes and pipes outside 2 < D/d < 3 (beyond the paper): an arch of unequal
disks against its static balance, two wedged disks that no friction can hold, the protocol's
size distributions and their refusals.

The collision of unequal masses (momentum and angular momentum about the contact point) is
tests/physics/test_dynamics.py::test_impact_of_two_disks_matches_rigid_body_mechanics."""

import numpy as np
import pytest
from conftest import RHO, G, force_rtol, run_disks

from pipeclog import engine
from pipeclog.model.protocol import PipePoint, initial_column, pipe_height, prepare, run_trials
from pipeclog.model.settings import preset


def unequal_arch(D, r_wall, r_mid):
    """Centres of a symmetric three-disk arch: wall disks of radius r_wall on the plate, a
    middle disk of radius r_mid touching both; theta, the angle of the disk-disk contact line
    above the horizontal, from cos(theta) = (D/2 - r_wall) / (r_wall + r_mid)."""
    theta = np.arccos((0.5 * D - r_wall) / (r_wall + r_mid))
    x = [r_wall, 0.5 * D, D - r_wall]
    y = [r_wall, r_wall + (r_wall + r_mid) * np.sin(theta), r_wall]
    return x, y, theta


def unequal_arch_balance(theta, G_wall, G_mid):
    """The static balance of that arch without the plate (per metre of thickness). Each wall
    disk's torque gives equal tangential forces f at its two contacts; the middle disk's
    vertical balance 2 (F2 sin th - f cos th) = G_mid and the wall disk's f (1 + cos th) =
    F2 sin th + G_wall give f = G_wall + G_mid / 2, F2 = (G_mid / 2 + f cos th) / sin th, and
    the wall's normal F1 = F2 cos th + f sin th. The arch holds iff mu >= f / min(F1, F2)."""
    f = G_wall + 0.5 * G_mid
    F2 = (0.5 * G_mid + f * np.cos(theta)) / np.sin(theta)
    F1 = F2 * np.cos(theta) + f * np.sin(theta)
    return f, F1, F2


def weight(r):
    return RHO * np.pi * r**2 * G


@pytest.mark.parametrize("r_wall, r_mid, D", [(0.004, 0.006, 0.025), (0.006, 0.0035, 0.026)])
@pytest.mark.parametrize("side", [0.95, 1.05])
def test_arch_of_unequal_disks_holds_exactly_above_its_friction_threshold(r_wall, r_mid, D,
                                                                           side, solver):
    x, y, theta = unequal_arch(D, r_wall, r_mid)
    f, F1, F2 = unequal_arch_balance(theta, weight(r_wall), weight(r_mid))
    mu_c = f / min(F1, F2)
    rad = [r_wall, r_mid, r_wall]
    st, _, cont = run_disks(x, y, D, side * mu_c, rad=rad, max_discharge_steps=4000, tol=1e-6,
                            solver=solver)
    if side < 1:
        assert st["outcome"] == engine.FLOWED
        return
    assert st["outcome"] == engine.CLOGGED and st["remaining"] == 3
    pp, pw = cont[cont[:, 1] >= 0], cont[cont[:, 1] < 0]
    assert len(pp) == 2 and len(pw) == 2
    rtol = force_rtol(1e-6)
    np.testing.assert_allclose(pp[:, 4], F2, rtol=rtol)
    np.testing.assert_allclose(pw[:, 4], F1, rtol=rtol)
    np.testing.assert_allclose(np.abs(pw[:, 5]), f, rtol=rtol)
    np.testing.assert_allclose(np.abs(pp[:, 5]), f, rtol=rtol)


@pytest.mark.parametrize("D_over_d", [1.3, 1.7])
@pytest.mark.parametrize("mu", [0.5, 5.0])
def test_two_wedged_disks_fall_whatever_the_friction(D_over_d, mu, solver):
    # Physics (1 < D/d < 2): two disks, each against one wall and both against each other,
    # cannot be at rest. Each disk's torque balance makes its wall friction equal (in size and
    # sense about its centre) to the disk-disk tangential force, which acts on the two disks
    # in opposite senses; so the two wall frictions are opposite and carry no net weight, while
    # the normals are horizontal (walls) or internal (disk-disk): nothing holds 2 G up.
    d = 0.01
    D = D_over_d * d
    theta = np.arccos(D_over_d - 1.0)
    x = [0.5 * d, D - 0.5 * d]
    y = [0.05, 0.05 + d * np.sin(theta)]
    st, _, _ = run_disks(x, y, D, mu, base=False, max_discharge_steps=4000, tol=1e-6,
                         solver=solver)
    assert st["outcome"] == engine.FLOWED and st["remaining"] == 0


@pytest.mark.parametrize("D_over_d", [1.5, 4.0])
def test_frictionless_columns_never_clog_outside_the_paper_range(D_over_d):
    # Physics: without friction every contact force is normal; a static arch would need each
    # wall disk's weight carried by disk-disk normals alone, which push it against the wall
    # and up only if a disk below holds it: the lowest disks fall. Every trial flows out.
    res = run_trials(PipePoint(0.01, D_over_d, 0.0, 20, dispersity=0.1), 3, preset("fast"),
                     threads=1)
    assert (res.outcome == engine.FLOWED).all(), res.outcome


@pytest.mark.parametrize("dist, bound, sd", [("uniform", np.sqrt(3.0), 1.0),
                                             ("gaussian", 2.0, 0.880)])
def test_size_distributions_have_the_stated_moments_and_fit_the_pipe(dist, bound, sd):
    w, d = 0.15, 0.01
    point = PipePoint(d, 2.0, 0.4, 4000, dispersity=w, size_distribution=dist)
    X0, Y0, _, DIAM = prepare(point, [0, 1], diameters=True)
    rel = DIAM / d - 1.0
    assert np.abs(rel).max() <= bound * w
    n = rel.size
    assert abs(rel.mean()) < 4 * w / np.sqrt(n)  # mean d
    # the standard deviation: w for the uniform law, 0.880 w for the normal law truncated at
    # two standard deviations (1 - 4 phi(2) / (2 Phi(2) - 1), square-rooted)
    assert rel.std() == pytest.approx(sd * w, rel=0.03)
    # the column: each disk between the walls, consecutive rows apart by the gap, below H
    r = 0.5 * DIAM
    assert (X0 - r >= 0).all() and (X0 + r <= point.D).all()
    gaps = Y0[:, 1:] - r[:, 1:] - (Y0[:, :-1] + r[:, :-1])
    np.testing.assert_allclose(gaps, point.gap * d, rtol=1e-9)
    assert (Y0 + r).max() < pipe_height(point)


def test_monodisperse_columns_draw_no_diameter():
    # dispersity 0 is the paper's column, bit for bit: no random number goes to the sizes
    point = PipePoint(0.01, 2.6, 0.4, 30)
    X0, Y0, _, DIAM = prepare(point, [5], diameters=True)
    rng = np.random.default_rng(__import__("pipeclog.model.protocol", fromlist=["x"]).seed_sequence(
        point, 5))
    x, y = initial_column(point, rng)
    np.testing.assert_array_equal(X0[0], x)
    np.testing.assert_array_equal(Y0[0], y)
    assert (DIAM == 0.01).all()


def test_polydisperse_trials_are_deterministic_and_store_their_sizes():
    point = PipePoint(0.01, 2.6, 0.4, 25, dispersity=0.1, size_distribution="gaussian")
    a = run_trials(point, [3, 4], preset("fast"), threads=1)
    b = run_trials(point, [4], preset("fast"), threads=1)
    np.testing.assert_array_equal(a.stats[1], b.stats[0])
    np.testing.assert_array_equal(a.diameters[1], b.diameters[0])
    assert a.diameters.shape == (2, 25) and not np.allclose(a.diameters[0], a.diameters[1])


@pytest.mark.parametrize("kw, match", [
    (dict(D_over_d=1.3, dispersity=0.2), "does not fit the pipe: allowed D_over_d > 1.35"),
    (dict(D_over_d=2.6, dispersity=0.3), "dispersity=0.3 is out of range"),
    (dict(D_over_d=2.6, dispersity=0.1, size_distribution="lognormal"), "size_distribution"),
])
def test_bad_sizes_are_refused_with_the_allowed_range(kw, match):
    with pytest.raises(ValueError, match=match):
        PipePoint(0.01, mu=0.4, N=10, **kw)
