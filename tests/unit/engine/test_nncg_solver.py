"""The contact solver ``nncg`` (engine/nncg.py, engine setting ``solver``): off by default and
kept out of as_dict (settings hashes stay), and on the hardest recorded steps of an N = 50
trial it reaches the residual target from the step's warm start and ends at the solution our
Gauss-Seidel reaches from the same warm start when run tight."""

import numpy as np
import pytest

from pipeclog.engine.step import SOLVER_NLGS, SOLVER_NNCG
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import PRESETS, EngineSettings
from pipeclog.pipeline.grid import settings_hash
from pipeclog.studies import solverdump

POINT = PipePoint(d=0.01, D_over_d=2.6, mu=0.4, N=50)
TARGET = 1e-8  # residual of the contact law, relative to the impulse scale
TIGHT = 1e-10  # our Gauss-Seidel's tolerance for the reference solution
# same start, both converged: measured 4e-6 to 1e-3 of the largest impulse on these steps (the
# bed is hyperstatic: solutions that differ in the impulses by a null vector of W have the
# same velocities), and the local velocities they give agree to 3e-7 m/s
IMPULSE_RTOL = 5e-3
VELOCITY_ATOL = 2e-6  # m/s


def test_default_is_nlgs_and_kept_out_of_as_dict():
    s = EngineSettings()
    assert s.solver == "nlgs" and s.residual_tol == 1e-6
    assert s.kernel(0.026, 1.0, 0.4, 0.4).solver == SOLVER_NLGS
    for p in (s, *PRESETS.values()):
        assert "solver" not in p.as_dict() and "residual_tol" not in p.as_dict()
        assert p.solver == "nlgs"
    sweep = {"accuracy": "paper"}
    assert settings_hash({**sweep, "solver": "nlgs"}, 1) == settings_hash(sweep, 1)
    assert settings_hash({**sweep, "solver": "nncg"}, 1) != settings_hash(sweep, 1)
    assert settings_hash({**sweep, "solver": "nncg", "residual_tol": 1e-8}, 1) != \
        settings_hash({**sweep, "solver": "nncg"}, 1)


def test_nncg_is_recorded_and_reaches_the_kernel():
    s = EngineSettings(solver="nncg", residual_tol=1e-8)
    k = s.kernel(0.026, 1.0, 0.4, 0.4)
    assert k.solver == SOLVER_NNCG and k.residual_tol == 1e-8
    assert s.as_dict()["solver"] == "nncg"
    assert EngineSettings(**s.as_dict()) == s


def test_unknown_solver_and_bad_tolerance_are_refused():
    with pytest.raises(ValueError, match="solver"):
        EngineSettings(solver="lemke")
    with pytest.raises(ValueError, match="residual_tol"):
        EngineSettings(residual_tol=0.0)


@pytest.fixture(scope="module")
def hard():
    problems = []
    for phase in ("deposition", "discharge"):
        problems += solverdump.hard_steps(POINT, 0, count=3, phases=(phase,), tight_tol=TIGHT,
                                          nncg_tol=TARGET)[0]
    return problems


def test_nncg_solves_the_hard_steps_from_the_warm_start(hard):
    assert len(hard) == 6
    for p in hard:
        W, q, mu, gh = p["W"], p["q"], p["mu"], p["gh"]
        where = (p["phase"], p["step"], p["m"])
        assert p["err_nncg"] < TARGET, where
        assert solverdump.residual(W, q, mu, p["r_nncg"], gh) < TARGET, where
        # the reference: Gauss-Seidel from the same warm start, run tight
        assert solverdump.residual(W, q, mu, p["r_tight"], gh) < TARGET, where
        scale = np.abs(p["r_tight"]).max()
        assert np.abs(p["r_nncg"] - p["r_tight"]).max() < IMPULSE_RTOL * scale, where
        assert np.abs(W @ (p["r_nncg"] - p["r_tight"])).max() < VELOCITY_ATOL, where
        # and in fewer sweeps than the tight Gauss-Seidel (a measure, not a timing)
        assert p["sweeps_nncg"] < p["sweeps_tight"], where


def test_stall_stop_is_off_by_default_and_kept_out_of_as_dict():
    s = EngineSettings()
    assert s.stall_sweeps == 0 and "stall_sweeps" not in s.as_dict()
    assert s.kernel(0.026, 1.0, 0.4, 0.4).stall_sweeps == 0
    on = EngineSettings(solver="nncg", stall_sweeps=500)
    assert on.kernel(0.026, 1.0, 0.4, 0.4).stall_sweeps == 500
    assert EngineSettings(**on.as_dict()) == on
    sweep = {"accuracy": "paper", "solver": "nncg"}
    assert settings_hash({**sweep, "stall_sweeps": 0}, 1) == settings_hash(sweep, 1)
    assert settings_hash({**sweep, "stall_sweeps": 500}, 1) != settings_hash(sweep, 1)
    with pytest.raises(ValueError, match=r"stall_sweeps=-1 is out of range: allowed \[0, "):
        EngineSettings(stall_sweeps=-1)


@pytest.fixture(scope="module")
def stalled():
    """The hardest deposition step of trial 0 solved with nncg itself (paper preset): a landing
    on a hyperstatic bed whose residual sits near 7e-6 from ~300 to 20000 sweeps (measured)."""
    s = PRESETS["paper"].replace(solver="nncg")
    (prob,), _ = solverdump.hard_steps(POINT, 0, s, count=1, phases=("deposition",),
                                       keep_states=True)
    return prob, s


def _solve_with_velocities(prob, s, max_iter, stall, tol=None):
    from pipeclog.engine import nncg as nncg_mod
    st = prob["state"]
    rad, im, iI = prob["bodies"]
    R = st.R.copy()
    vx, vy, w = st.vx.copy(), st.vy.copy(), st.w.copy()
    it, _, err = nncg_mod.nncg(st.m, st.ci, st.cj, st.C, R, np.empty(st.m, np.int64), vx, vy,
                               w, rad, im, iI, st.order, st.nalive, s.dt, s.g,
                               s.residual_tol if tol is None else tol, max_iter,
                               s.check_every, stall)
    live = st.order[: st.nalive]
    return it, err, R[: st.m].copy(), np.concatenate([vx[live], vy[live], w[live] * rad[live]])


def test_stall_stop_ends_a_stalled_step_early_with_its_velocities_converged(stalled):
    from pipeclog.engine.nncg import STALL_FACTOR
    prob, s = stalled
    assert prob["sweeps"] == s.max_iter  # without the stop it runs to the cap
    assert s.residual_tol < prob["err"] < STALL_FACTOR * s.residual_tol
    it, err, R, v = _solve_with_velocities(prob, s, s.max_iter, stall=500)
    assert it < 0.1 * s.max_iter and err < STALL_FACTOR * s.residual_tol
    # the converged reference (100000 sweeps to a residual of 1e-9 or the cap): the impulses
    # differ along the null space (measured ~25%), the velocities do not (measured 1e-4 m/s,
    # 5e-5 of the largest speed)
    _, err_ref, R_ref, v_ref = _solve_with_velocities(prob, s, 100000, stall=0, tol=1e-9)
    assert err_ref < 1e-7
    assert np.abs(v - v_ref).max() < 5e-4 * np.abs(v_ref).max()
    # a residual test alone would not tell these apart: the velocities are what the step
    # hands on, and they agree while the impulses do not
    assert np.abs(R - R_ref).max() > 10 * np.abs(v - v_ref).max() / np.abs(v_ref).max() * \
        np.abs(R_ref).max()


def test_stall_stop_leaves_a_converging_step_bitwise_unchanged():
    """A step that reaches its tolerance halves its residual often enough: the stop never
    fires and the iterate is the same to the last bit (the hardest discharge steps of a
    trial, solved with nncg: they converge)."""
    s = PRESETS["paper"].replace(solver="nncg")
    probs, _ = solverdump.hard_steps(POINT, 1, s, count=2, phases=("discharge",),
                                     keep_states=True)
    for prob in probs:
        a = _solve_with_velocities(prob, s, s.max_iter, stall=0)
        b = _solve_with_velocities(prob, s, s.max_iter, stall=50)
        assert a[1] < s.residual_tol
        assert a[0] == b[0] and a[1] == b[1]
        assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3])
