"""Arch finding, contact counts and the ragged layout on hand-made contact lists."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.model.observables import (
    FORCE_EPS,
    compute_observables,
    disk_weight,
    find_arch,
    trial_arch_bulk,
)
from pipeclog.model.protocol import PipePoint, TrialResults
from pipeclog.model.settings import EngineSettings

d = 0.01
R = d / 2
G = disk_weight(d, 7800.0, 9.81)
L, Rw = -1, -2


def contact(i, j, fn, ft=0.0, nx=0.0, ny=1.0):
    return [i, j, nx, ny, fn, ft]


def two_arches():
    """Two three-disk arches, one above the other, joined by a contact 1-4; a dead disk 6."""
    x = np.array([R, 0.0125, 0.025 - R, R, 0.0125, 0.025 - R, 0.0125])
    y = np.array([0.005, 0.0116, 0.005, 0.030, 0.0366, 0.030, -0.02])
    alive = np.array([1, 1, 1, 1, 1, 1, 0], bool)
    c = [
        contact(0, L, 2 * G, nx=1, ny=0),
        contact(0, 1, G),
        contact(1, 2, G),
        contact(2, Rw, 2 * G, nx=-1, ny=0),
        contact(3, L, 2 * G, nx=1, ny=0),
        contact(3, 4, G),
        contact(4, 5, G),
        contact(5, Rw, 2 * G, nx=-1, ny=0),
        contact(1, 4, 0.5 * G),
    ]
    return x, y, alive, np.array(c, float)


def test_lowest_arch_is_found():
    x, y, alive, c = two_arches()
    arch = find_arch(x, y, alive, c, G)
    assert arch["disks"] == [0, 1, 2]
    assert arch["contacts"] == [0, 1, 2, 3]
    assert arch["kind"] == [1, 0, 0, 1]


def test_arch_through_a_forceless_contact_is_not_an_arch():
    x, y, alive, c = two_arches()
    c[2, 4] = 0.1 * FORCE_EPS * G  # the lower arch's 1-2 contact carries nothing
    arch = find_arch(x, y, alive, c, G)
    assert arch["disks"] == [3, 4, 5]


def test_no_arch_without_both_walls():
    x, y, alive, c = two_arches()
    c = c[c[:, 1] != Rw]
    assert find_arch(x, y, alive, c, G) is None
    assert find_arch(x, y, alive, np.zeros((0, 6)), G) is None


def test_fewest_disks_among_chains_below_the_cut():
    # a direct chain 0-1-2 and a detour 0-3-1 (3 lower than 1): the cut is y[1] for both
    x = np.array([R, 0.0125, 0.025 - R, 0.009])
    y = np.array([0.005, 0.0116, 0.005, 0.008])
    alive = np.ones(4, bool)
    c = np.array(
        [
            contact(0, L, G),
            contact(2, Rw, G),
            contact(0, 1, G),
            contact(1, 2, G),
            contact(0, 3, G),
            contact(3, 1, G),
        ],
        float,
    )
    assert find_arch(x, y, alive, c, G)["disks"] == [0, 1, 2]


def test_known_contact_count_and_theta():
    # five disks in the pipe, one gone; only contacts with f_n > 0 between bulk disks count
    x = np.array([R, 0.0125, 0.025 - R, R, 0.015, 0.0125])
    y = np.array([0.005, 0.005 + d * np.sin(0.6), 0.005, 0.016, 0.021, -0.05])
    disk = np.zeros((6, 5))
    disk[:, 0], disk[:, 1] = x, y
    disk[:, 2] = [1, 1, 1, 1, 1, 0]
    disk[:, 3] = [0.07, 0.0, 0.0, 0.0, 0.0, 0.0]
    c = np.array(
        [
            contact(0, L, 3 * G, ft=-G, nx=1, ny=0),
            contact(0, 1, 2 * G, ft=G, nx=-0.8, ny=-0.6),
            contact(1, 2, 2 * G, ft=-G, nx=-0.8, ny=0.6),
            contact(2, Rw, 3 * G, ft=G, nx=-1, ny=0),
            contact(0, 3, G),  # counts
            contact(3, 4, 0.5 * G),  # counts
            contact(3, L, 0.2 * G, nx=1, ny=0),  # counts
            contact(1, 4, 0.0),  # no force: not counted
            contact(4, Rw, 0.0, nx=-1, ny=0),  # no force: not counted
            contact(4, 5, G),  # with a disk that left: not counted
        ],
        float,
    )
    s, rows, fn = trial_arch_bulk(disk, c, G)
    assert s["N_f_pp"] == pytest.approx(2 * 4 / 5)
    assert s["N_f_pw"] == pytest.approx(3 / 5)
    np.testing.assert_allclose(np.sort(fn), np.sort([2 * G, 2 * G, G, 0.5 * G]))
    assert s["arch_size"] == 3
    th = np.arctan2(y[1] - y[0], x[1] - x[0])
    assert s["theta_left"] == pytest.approx(th)
    assert s["theta_right"] == pytest.approx(np.arctan2(y[1] - y[2], x[2] - x[1]))
    assert s["t_f"] == pytest.approx(0.07)  # of the leftmost arch disk, disk 0
    np.testing.assert_allclose(rows[:, 1], G * np.array([1, 1, 1, 1]))  # |f_t|
    np.testing.assert_allclose(rows[1:3, 3], np.arcsin(0.6))


def fake_results(outcomes, disks, contacts):
    T = len(outcomes)
    n = disks.shape[1]
    cap = engine.contact_capacity(n)
    stats = np.zeros((T, engine.NSTATS))
    stats[:, engine.STAT_NAMES.index("outcome")] = outcomes
    conts = np.zeros((T, cap, 6))
    for t, c in enumerate(contacts):
        conts[t, : len(c)] = c
        stats[t, engine.STAT_NAMES.index("contacts_final")] = len(c)
    point = PipePoint(d=d, D_over_d=2.5, mu=0.4, N=n)
    return TrialResults(
        point, EngineSettings(), np.arange(T), 0, stats, disks, conts, point.D, 0.1, 0.0, 1
    )


def test_ragged_layout_and_non_clogged_trials():
    x, y, alive, c = two_arches()
    disk = np.zeros((7, 5))
    disk[:, 0], disk[:, 1], disk[:, 2] = x, y, alive
    gone = disk.copy()
    gone[:, 2] = 0
    disks = np.stack([disk, gone, disk])
    res = fake_results([1, 0, 1], disks, [c, np.zeros((0, 6)), c[:4]])
    obs = compute_observables(res, ["arch", "bulk"])
    np.testing.assert_array_equal(obs["arch_found"], [1, 0, 1])
    np.testing.assert_array_equal(obs["arch_size"], [3, -1, 3])
    np.testing.assert_array_equal(obs["arch_contact_count"], [4, 0, 4])
    assert len(obs["arch_fn"]) == obs["arch_contact_count"].sum()
    np.testing.assert_array_equal(obs["bulk_contact_count"], [5, 0, 2])
    assert len(obs["bulk_fn"]) == obs["bulk_contact_count"].sum()
    assert np.isnan(obs["theta_left"][1]) and np.isnan(obs["t_f"][1])
    assert obs["N_f_pw"][0] == pytest.approx(4 / 6)
    # the arch group alone leaves the bulk variables out
    only = compute_observables(res, ["arch"])
    assert "bulk_fn" not in only and "arch_fn" in only


def test_unknown_group_is_refused():
    with pytest.raises(ValueError, match="allowed"):
        compute_observables(fake_results([0], np.zeros((1, 3, 5)), [np.zeros((0, 6))]), ["forces"])
