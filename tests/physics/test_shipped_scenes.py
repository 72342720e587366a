"""The scenes shipped with the package (src/pipeclog/model/scenes), run by name, against statics.

Each scene's outcome and end state must be what force and torque balance predict, and its
description must state the threshold that the balance gives:
  arch_holds / arch_collapses  the bare three-disk arch at D/d = 2.5 (theta of Eq. 1) above and
                               below mu_c = 3 sin th / (1 + 3 cos th) = 0.6106
  pair_d2                      two disks side by side at D/d = 2: no normal force, no hold at
                               any friction; free fall out of the pipe
  pair_d2_capped               the same pair capped by a third disk: the arch of Eq. 1 at
                               theta = 60 deg, mu_c = 3 sqrt(3) / 5; the pair's own contact
                               carries an indeterminate normal force P and no friction
"""

import json

import numpy as np
import pytest
from conftest import (
    D_DISK,
    R_DISK,
    WEIGHT,
    assert_exit_within_a_step,
    bare_arch_threshold,
    force_rtol,
    symmetric_arch,
)

from pipeclog.model.scene import load_scene, run_scene, shipped_scene_path, shipped_scenes

SHIPPED = ("arch_holds", "arch_collapses", "pair_d2", "pair_d2_capped")


def scene_file(name):
    return json.loads(shipped_scene_path(name).read_text())


def arch_forces(th):
    """(friction, disk-disk normal, wall normal) of the bare symmetric arch (conftest)."""
    return (1.5 * WEIGHT, WEIGHT * (1 + 3 * np.cos(th)) / (2 * np.sin(th)),
            WEIGHT * (3 + np.cos(th)) / (2 * np.sin(th)))


def by_kind(res):
    """The end contacts split into disk-wall and disk-disk (pairs of disk indices)."""
    walls = [c for c in res["contact_list"] if isinstance(c["j"], str)]
    pairs = {(c["i"], c["j"]): c for c in res["contact_list"] if not isinstance(c["j"], str)}
    return walls, pairs


def test_every_shipped_scene_is_listed_loads_and_is_described():
    assert set(SHIPPED) <= set(shipped_scenes())
    for name in SHIPPED:
        sc = load_scene(name)
        assert sc["description"] and sc["disks"].shape[1] == 4
        assert load_scene(name + ".json")["description"] == sc["description"]


@pytest.mark.parametrize("name", ["arch_holds", "arch_collapses"])
def test_arch_scenes_sit_where_eq1_puts_them_and_state_the_threshold(name):
    x, y, D, th = symmetric_arch(2.5)
    sc = load_scene(name)
    assert sc["D"] == pytest.approx(D)
    np.testing.assert_allclose(sc["disks"][:, 0], x, atol=1e-15)
    np.testing.assert_allclose(sc["disks"][:, 1], y, atol=1e-15)
    mu_c = bare_arch_threshold(th)
    assert f"{mu_c:.4f}" in sc["description"]
    # the two scenes differ in friction only, clearly on either side of the threshold
    other = load_scene("arch_collapses" if name == "arch_holds" else "arch_holds")
    np.testing.assert_array_equal(sc["disks"], other["disks"])
    hold, fall = sorted([sc["mu_p"], other["mu_p"]], reverse=True)
    assert hold > 1.25 * mu_c and fall < 0.8 * mu_c


def test_arch_holds_clogs_at_rest_with_the_static_forces():
    _, _, _, th = symmetric_arch(2.5)
    res = run_scene("arch_holds")
    sc = scene_file("arch_holds")
    assert res["outcome"] == "clogged" and res["remaining"] == 3 and res["disks"] == [0, 1, 2]
    # released from rest on a geometry that statics holds: nothing moves
    np.testing.assert_allclose(res["positions"], np.array(sc["disks"])[:, :2], atol=1e-9)
    assert np.abs(res["velocities"]).max() < 1e-6  # m/s and rad/s, below the stop speed scale
    f, F2, F1 = arch_forces(th)
    rtol = force_rtol(sc["tol"])
    walls, pairs = by_kind(res)
    assert sorted(c["j"] for c in walls) == ["left wall", "right wall"]
    assert sorted(pairs) == [(0, 1), (1, 2)]
    for c in walls:
        assert c["f_n"] == pytest.approx(F1, rel=rtol)
        assert abs(c["f_t"]) == pytest.approx(f, rel=rtol)
    for c in pairs.values():
        assert c["f_n"] == pytest.approx(F2, rel=rtol)
        assert abs(c["f_t"]) == pytest.approx(f, rel=rtol)
        # the disk-disk contact binds first: mobilized friction mu_c / mu
        assert abs(c["f_t"]) / (sc["mu"] * c["f_n"]) == pytest.approx(
            bare_arch_threshold(th) / sc["mu"], rel=rtol)
        assert abs(c["f_t"]) < sc["mu"] * c["f_n"]


def test_arch_collapses_flows_out():
    res = run_scene("arch_collapses")
    # below mu_c no static solution exists: every disk leaves, with nothing left in contact
    assert res["outcome"] == "flowed" and res["remaining"] == 0
    assert res["positions"] == res["velocities"] == res["contact_list"] == []


def test_pair_at_d_over_d_2_does_not_jam_and_falls_freely():
    sc = scene_file("pair_d2")
    assert sc["D"] == pytest.approx(2 * D_DISK) and sc["mu"] >= 0.9
    res = run_scene("pair_d2")
    # horizontal normals only: no normal force, so friction holds nothing; the pair leaves in
    # free fall, its top (y + R above the open end) reaching y = 0 after sqrt(2 (y + R) / g)
    assert res["outcome"] == "flowed" and res["remaining"] == 0
    y0 = sc["disks"][0][1]
    assert_exit_within_a_step(res["time"], y0 + R_DISK, load_scene("pair_d2")["settings"].dt)


def test_capped_pair_at_d_over_d_2_holds_with_the_arch_forces():
    sc = scene_file("pair_d2_capped")
    th = np.pi / 3  # Eq. 1 at D/d = 2
    mu_c = bare_arch_threshold(th)
    assert mu_c == pytest.approx(3 * np.sqrt(3) / 5)
    assert f"{mu_c:.3f}" in sc["description"] and sc["mu"] > 1.2 * mu_c
    res = run_scene("pair_d2_capped")
    assert res["outcome"] == "clogged" and res["remaining"] == 3
    assert np.abs(res["velocities"]).max() < 1e-6
    f, F2, F1 = arch_forces(th)
    rtol = force_rtol(sc["tol"])
    walls, pairs = by_kind(res)
    assert sorted(pairs) == [(0, 1), (0, 2), (1, 2)]
    P = pairs[(0, 2)]["f_n"]  # the pair's own contact: horizontal, indeterminate, >= 0
    assert P >= 0 and abs(pairs[(0, 2)]["f_t"]) <= rtol * WEIGHT  # no friction by symmetry
    for key in [(0, 1), (1, 2)]:
        assert pairs[key]["f_n"] == pytest.approx(F2, rel=rtol)
        assert abs(pairs[key]["f_t"]) == pytest.approx(f, rel=rtol)
    for c in walls:
        assert c["f_n"] - P == pytest.approx(F1, rel=rtol)
        assert abs(c["f_t"]) == pytest.approx(f, rel=rtol)


def test_capped_pair_below_its_threshold_collapses():
    sc = scene_file("pair_d2_capped")
    sc["mu"] = 0.8 * bare_arch_threshold(np.pi / 3)
    assert run_scene(sc)["outcome"] == "flowed"
