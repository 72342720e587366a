"""Per-phase engine settings (settings.py deposition_*): the deposition's own dt, tol,
check_every and solver; recorded only when set, so every settings hash recorded before them
stays; a deposition that shares the discharge's settings runs bitwise as before."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.model.protocol import PipePoint, run_trials
from pipeclog.model.settings import PRESETS, EngineSettings, preset

POINT = PipePoint(0.01, 2.6, 0.4, 20)
FAST_DEPOSITION = dict(deposition_dt=1e-3, deposition_tol=1e-3, deposition_check_every=10)


def test_unset_phase_settings_stay_out_of_as_dict():
    for p in PRESETS.values():
        assert not p.phased
        assert not any(k.startswith("deposition_") for k in p.as_dict())
    s = preset("paper", **FAST_DEPOSITION)
    assert s.phased and s.as_dict()["deposition_dt"] == 1e-3
    assert EngineSettings(**s.as_dict()) == s


def test_deposition_takes_its_own_values_and_the_discharge_keeps_its_own():
    s = preset("paper", solver="nncg", deposition_solver="nlgs", **FAST_DEPOSITION)
    d = s.deposition()
    assert (d.dt, d.tol, d.check_every, d.solver) == (1e-3, 1e-3, 10, "nlgs")
    assert not d.phased
    assert (s.dt, s.tol, s.check_every, s.solver) == (5e-4, 1e-4, 50, "nncg")


@pytest.mark.parametrize("name, value, text", [
    ("deposition_dt", 0.0, "deposition_dt=0.0 is out of range: allowed (1e-06, 0.01] s"),
    ("deposition_tol", 2.0, "deposition_tol=2.0 is out of range"),
    ("deposition_check_every", 0, "deposition_check_every=0 is out of range"),
    ("deposition_solver", "lemke", "deposition_solver='lemke': allowed"),
])
def test_bad_phase_setting_names_itself_and_its_range(name, value, text):
    with pytest.raises(ValueError, match=text.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[").replace("]", r"\]")):
        EngineSettings(**{name: value})


def test_deposition_with_the_discharges_values_is_bitwise_the_unphased_trial():
    s = preset("paper")
    same = s.replace(deposition_dt=s.dt, deposition_tol=s.tol,
                     deposition_check_every=s.check_every, deposition_solver=s.solver)
    a = run_trials(POINT, np.arange(3), s, keep_state=True)
    b = run_trials(POINT, np.arange(3), same, keep_state=True)
    np.testing.assert_array_equal(a.stats, b.stats)
    np.testing.assert_array_equal(a.disks, b.disks)


def test_each_phase_runs_with_its_own_settings():
    # the fast preset's deposition inside a paper discharge: the bed at the plate's removal
    # (heights, release positions, deposition steps) is bitwise the fast preset's, and the
    # discharge is not the fast preset's (its time step is the paper's)
    fast = preset("fast")
    mixed = preset("paper", max_settle_steps=fast.max_settle_steps, **FAST_DEPOSITION)
    a = run_trials(POINT, np.arange(3), fast, keep_state=True)
    b = run_trials(POINT, np.arange(3), mixed, keep_state=True)
    for name in ("settle_steps", "h_p_i", "release_speed"):
        np.testing.assert_array_equal(a.stat(name), b.stat(name))
    np.testing.assert_array_equal(a.disks[:, :, engine.trial.DYREL],
                                  b.disks[:, :, engine.trial.DYREL])
    # the discharge counts its steps at dt = 5e-4 s: a trial's t_end is a multiple of it
    t = b.stat("t_end")
    np.testing.assert_allclose(t / 5e-4, np.round(t / 5e-4), atol=1e-9)
    assert not np.array_equal(a.stat("discharge_steps"), b.stat("discharge_steps"))


def test_warm_start_rescale_keeps_the_forces():
    # impulse = force x dt: a deposition at dt_d hands over impulses r; at the discharge's dt
    # they must start as r dt / dt_d, the same forces
    ws_cnt = np.array([2, 0, 1])
    ws_r = np.arange(3 * 12 * 2, dtype=float).reshape(3, 12, 2) + 1.0
    out = ws_r.copy()
    engine.rescale_warm_start(ws_cnt, out, 0.5)
    np.testing.assert_array_equal(out[0, :2], 0.5 * ws_r[0, :2])
    np.testing.assert_array_equal(out[2, :1], 0.5 * ws_r[2, :1])
    np.testing.assert_array_equal(out[0, 2:], ws_r[0, 2:])  # unused slots untouched
    np.testing.assert_array_equal(out[1], ws_r[1])
