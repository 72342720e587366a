"""The floor of the 'Quad' stopping test (engine setting ``quad_floor``, LMGC90's 1e-18).

Scene: two equal disks falling together, the upper one faster by one unit in the last place
(u_n = -2.2e-16 m/s), touching to a gap of 0.7 of that per step. The contact's solve asks for
an impulse whose velocity change (0.15 ulp on each disk) is lost to rounding when added to a
1 m/s velocity, so the velocities never change, the next sweep sees the same approach and adds
the same impulse again: the impulse grows by the same amount every sweep, QuadDV (the sweep's
change over the impulse's own scale) is 1/sweeps, and without a floor the step runs 1/tol
sweeps. This is what a discharging column does on its force-free steps (BENCHMARKS.md,
"The 'Quad' test's floor": 184 steps of 10050 sweeps in one N = 50 trial). With the floor the
step is force-free (sum |W r|^2 ~ 1e-30 m^2/s^2) and stops at its first test, the velocities
(the only thing a step hands on besides the warm start) being bitwise the same.
"""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.engine.local import ORDER_DETECTION
from pipeclog.engine.nlgs import STOP_QUAD, STOP_QUAD_DV, gauss_seidel
from pipeclog.model.settings import LMGC90_QUAD_FLOOR, PRESETS, EngineSettings
from pipeclog.pipeline.grid import settings_hash

R_DISK = 0.005  # m
RHO = 7800.0  # kg/m^3
H = 5e-4  # s
TOL = 1e-4
CHECK = 50


def _creeping_pair(floor, stop_test=STOP_QUAD_DV):
    rad = np.full(2, R_DISK)
    im, iI = engine.inverse_mass_and_inertia(rad, np.full(2, RHO))
    ulp = np.spacing(1.0)
    vx, w = np.zeros(2), np.zeros(2)
    vy = np.array([-1.0, -1.0 - ulp])  # m/s: the upper disk (1) closes on the lower (0)
    wn = im[0] + im[1]
    wt = wn + R_DISK**2 * (iI[0] + iI[1])
    # candidate 0 (the lower index), n from the antagonist (above) to it: (0, -1)
    C = np.array([[0.0, -1.0, 0.7 * ulp * H, wn, wt, 0.4]])
    R = np.zeros((1, 2))
    it, _, err, _ = gauss_seidel(1, np.array([0]), np.array([1]), C, R, np.empty(1, np.int64),
                                 vx, vy, w, rad, im, iI, np.array([0, 1]), 2, H, TOL, 20000,
                                 CHECK, ORDER_DETECTION, 1, np.uint64(1), stop_test, floor)
    return it, err, R, vy


@pytest.mark.parametrize("stop_test", [STOP_QUAD_DV, STOP_QUAD])
def test_rounding_creep_runs_one_over_tol_sweeps_without_the_floor(stop_test):
    it, err, R, _ = _creeping_pair(0.0, stop_test)
    assert it >= 0.9 / TOL  # the relative change falls as 1/sweeps
    assert err < TOL
    assert 0.0 < R[0, 0] < 1e-12  # N s: a rounding-level impulse, grown sweep by sweep


@pytest.mark.parametrize("stop_test", [STOP_QUAD_DV, STOP_QUAD])
def test_with_the_floor_the_force_free_step_stops_at_its_first_test(stop_test):
    it0, _, _, vy0 = _creeping_pair(0.0, stop_test)
    it, err, R, vy = _creeping_pair(LMGC90_QUAD_FLOOR, stop_test)
    assert it == CHECK and err < TOL
    np.testing.assert_array_equal(vy, vy0)  # the same end velocities, bit for bit
    assert R[0, 0] < 1e-14


@pytest.mark.parametrize("floor", [0.0, LMGC90_QUAD_FLOOR])
def test_a_loaded_contact_is_solved_the_same_with_the_floor(floor):
    # a disk landing on a held disk at 1 m/s: r_n = m_eff * 1 m/s, far above any floor; the
    # solve (and so every number it hands on) is the same with and without the floor
    rad = np.full(2, R_DISK)
    im, iI = engine.inverse_mass_and_inertia(rad, np.full(2, RHO))
    vx, w = np.zeros(2), np.zeros(2)
    vy = np.array([0.0, -1.0])
    wn = im[0] + im[1]
    C = np.array([[0.0, -1.0, 0.0, wn, wn + R_DISK**2 * (iI[0] + iI[1]), 0.4]])
    R = np.zeros((1, 2))
    gauss_seidel(1, np.array([0]), np.array([1]), C, R, np.empty(1, np.int64), vx, vy, w, rad,
                 im, iI, np.array([0, 1]), 2, H, TOL, 20000, CHECK, ORDER_DETECTION, 1,
                 np.uint64(1), STOP_QUAD_DV, floor)
    np.testing.assert_allclose(R[0, 0], 1.0 / wn, rtol=1e-14)  # plastic: both at -0.5 m/s
    np.testing.assert_allclose(vy, [-0.5, -0.5], rtol=1e-14)


def test_setting_default_off_kept_out_of_hashes_and_paper_fine_floor_as_lmgc90():
    assert EngineSettings().quad_floor == 0.0
    assert "quad_floor" not in EngineSettings().as_dict()
    assert EngineSettings().kernel(0.026, 1.0, 0.4, 0.4).quad_floor == 0.0
    assert PRESETS["paper"].quad_floor == PRESETS["fine"].quad_floor == 1e-18
    assert PRESETS["fast"].quad_floor == 0.0
    assert PRESETS["paper"].kernel(0.026, 1.0, 0.4, 0.4).quad_floor == 1e-18
    fast = {"accuracy": "fast"}
    assert settings_hash({**fast, "quad_floor": 0.0}, 1) == settings_hash(fast, 1)
    assert settings_hash({**fast, "quad_floor": 1e-18}, 1) != settings_hash(fast, 1)
    with pytest.raises(ValueError, match=r"quad_floor=-1.0 is out of range: allowed \[0.0, 1.0\] "
                                         r"m\^2/s\^2"):
        EngineSettings(quad_floor=-1.0)
