"""The observables of spheres in a cylinder (model/sphere_observables.py) on beds and states
built by hand: the order parameter of a crystal and of a random bed, Steinhardt's invariants of
known clusters, the arch of a blocking cluster and of one that does not block, phi_b."""

import numpy as np
import pytest

from pipeclog.model import sphere_observables as so
from pipeclog.model import spheres
from pipeclog.model.protocol import PipePoint

d = 0.01
G = so.sphere_weight(d, 7800.0, 9.81)


def helix(D_over_d, n, twist):
    """A column crystal: one sphere a step, each turned by ``twist`` (rad) about the axis and
    raised so it touches the one below, all against the tube."""
    D = D_over_d * d
    rc = 0.5 * D - 0.5 * d
    chord = 2 * rc * np.sin(0.5 * twist)
    dy = np.sqrt(d * d - chord * chord)
    k = np.arange(n)
    X = np.column_stack([0.5 * D + rc * np.cos(twist * k), 0.5 * d + dy * k,
                         rc * np.sin(twist * k)])
    return X, D


def random_bed(D_over_d, n, seed):
    """Spheres added at random points of the tube, none overlapping, at a helix's density."""
    rng = np.random.default_rng(seed)
    D = D_over_d * d
    height = n * 0.5 * d
    X = []
    while len(X) < n:
        r = (0.5 * D - 0.5 * d) * np.sqrt(rng.random())
        a = 2 * np.pi * rng.random()
        p = np.array([0.5 * D + r * np.cos(a), 0.5 * d + height * rng.random(), r * np.sin(a)])
        if all(np.linalg.norm(p - q) >= d for q in X):
            X.append(p)
    return np.array(X), D


def test_steinhardt_invariants_of_known_clusters():
    # a sphere with its two neighbours on a line: q_l = 1 for every even l
    np.testing.assert_allclose(so.bond_invariants(np.array([[0, 1.0, 0], [0, -1.0, 0]])), 1.0)
    # the six neighbours of a simple cubic site: q_4 = sqrt(7/12), q_6 = sqrt(1/8)
    cube = np.vstack([np.eye(3), -np.eye(3)])
    np.testing.assert_allclose(so.bond_invariants(cube), [np.sqrt(7 / 12), np.sqrt(1 / 8)],
                               rtol=1e-12)
    # invariant under a rotation
    c, s = np.cos(0.7), np.sin(0.7)
    rot = (np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
           @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]]))
    np.testing.assert_allclose(so.bond_invariants(cube @ rot.T), so.bond_invariants(cube),
                               rtol=1e-12)


@pytest.mark.parametrize("D_over_d,twist", [(2.0, np.pi / 2 + 0.3), (2.4, 1.3), (3.0, 0.9)])
def test_a_column_crystal_has_one_environment(D_over_d, twist):
    X, D = helix(D_over_d, 40, twist)
    S, q6 = so.order_parameter(X, d, D)
    assert S == 1.0
    assert 0.0 < q6 <= 1.0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_random_bed_has_many_environments(seed):
    X, D = random_bed(2.4, 40, seed)
    S, _ = so.order_parameter(X, d, D)
    assert S < 0.5


def test_the_planar_arch_across_the_tube_blocks_and_a_one_sided_cluster_does_not():
    D_over_d = 2.5
    D = D_over_d * d
    theta = np.arccos(0.5 * D_over_d - 0.5)
    X = np.array([[0.5 * d, 0.5 * d, 0.0], [0.5 * D, 0.5 * d + d * np.sin(theta), 0.0],
                  [D - 0.5 * d, 0.5 * d, 0.0], [0.5 * D, 2.0 * d, 0.0]])
    alive = np.ones(4, bool)
    f = 10 * G

    def row(i, j, fn):
        return [i, j, 0, 0, 0, fn, 0]

    cont = np.array([row(0, -1, f), row(2, -1, f), row(0, 1, f), row(1, 2, f), row(1, 3, f)],
                    float)
    arch, rows = so.find_arch(X, alive, cont, D, G)
    assert list(arch) == [0, 1, 2]  # the sphere above rests on it, not part of it
    assert sorted(rows) == [0, 1, 2, 3]
    # the same cluster touching the tube on one side only does not block
    one_side = cont[[0, 2, 3, 4]]
    assert so.find_arch(X, alive, one_side, D, G) == (None, None)
    # contacts below the force threshold carry nothing
    weak = cont.copy()
    weak[:, 5] = 0.5 * so.FORCE_EPS * G
    assert so.find_arch(X, alive, weak, D, G) == (None, None)


def test_three_wall_azimuths_surround_the_axis_when_no_gap_exceeds_a_half_turn():
    assert so._surrounds([0.0, 2.0, 4.0])
    assert not so._surrounds([0.0, 1.0, 2.0])
    assert so._surrounds([0.1, 0.1 + np.pi])  # a diameter
    assert not so._surrounds([0.3])


def test_phi_b_is_the_volume_fraction():
    p = PipePoint(d, 2.5, 0.4, 30, dimension=3)
    h = 0.2
    assert spheres.phi_b(p, h) == pytest.approx(30 * (np.pi * d**3 / 6) / (np.pi * p.D**2 / 4 * h))


def test_a_sphere_point_refuses_what_the_sphere_engine_lacks():
    with pytest.raises(ValueError, match="dispersity=0.1: spheres"):
        PipePoint(d, 2.5, 0.4, 30, dimension=3, dispersity=0.1)
    with pytest.raises(ValueError, match="filling='sequential'"):
        PipePoint(d, 2.5, 0.4, 30, dimension=3, filling="sequential")
    with pytest.raises(ValueError, match=r"dimension=4: allowed \[2, 3\]"):
        PipePoint(d, 2.5, 0.4, 30, dimension=4)
    from pipeclog.model.settings import EngineSettings

    with pytest.raises(ValueError, match="solver='nncg'"):
        spheres.check_settings(EngineSettings(solver="nncg"))
    with pytest.raises(ValueError, match="order='shuffled'"):
        spheres.check_settings(EngineSettings(order="shuffled"))


def test_the_initial_column_is_inside_the_tube_and_does_not_overlap():
    p = PipePoint(d, 1.6, 0.4, 200, dimension=3)
    X = spheres.initial_column(p, np.random.default_rng(3))
    rho = np.hypot(X[:, 0] - 0.5 * p.D, X[:, 2])
    assert rho.max() <= 0.5 * p.D - 0.5 * d
    assert np.diff(X[:, 1]).min() >= d
    assert X[0, 1] - 0.5 * d == pytest.approx(p.gap * d)
