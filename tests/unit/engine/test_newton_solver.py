"""The proximal Newton hand-over (engine/newton.py, engine setting ``solver: newton``): its
banded pieces against dense linear algebra, and on the hardest recorded steps of an N = 50
trial it reaches the residual target from the step's warm start, with the motion (local
velocities) of the solution our Gauss-Seidel reaches from the same warm start when run tight."""

import numpy as np
import pytest

from pipeclog.engine import banded, newton
from pipeclog.engine.step import SOLVER_NEWTON
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import EngineSettings
from pipeclog.pipeline.grid import settings_hash
from pipeclog.studies import solverdump

POINT = PipePoint(d=0.01, D_over_d=2.6, mu=0.4, N=50)
TARGET = 1e-8  # residual of the contact law, relative to the impulse scale
TIGHT = 1e-10  # our Gauss-Seidel's tolerance for the reference solution
# both converged from the same warm start: the local velocities agree to 1e-7 m/s on these
# steps (measured: 2e-10 to 6e-8); the impulses may differ by a null vector of W (a
# hyperstatic bed), so they are not compared
VELOCITY_ATOL = 1e-6  # m/s


def _banded(A, bw):
    n = A.shape[0]
    B = np.zeros((n, 2 * bw + 1))
    for i in range(n):
        for j in range(max(0, i - bw), min(n, i + bw + 1)):
            B[i, j - i + bw] = A[i, j]
    return B


def test_band_solve_matches_a_dense_solve():
    rng = np.random.default_rng(3)
    n, bw = 40, 5
    A = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - bw), min(n, i + bw + 1)):
            A[i, j] = rng.standard_normal()
        A[i, i] *= 1e-3  # small pivots: row exchanges are needed
    b = rng.standard_normal(n)
    LU = np.zeros((n, 3 * bw + 1))
    LU[:, bw:] = _banded(A, bw)  # the solver's layout: col - row + 2 bw
    x = b.copy()
    assert banded.band_solve(n, LU, bw, x)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-9, atol=1e-9)
    singular = np.zeros((n, 3 * bw + 1))
    assert not banded.band_solve(n, singular, bw, np.ones(n))


def test_newton_is_recorded_and_reaches_the_kernel():
    s = EngineSettings(solver="newton", residual_tol=1e-8)
    k = s.kernel(0.026, 1.0, 0.4, 0.4)
    assert k.solver == SOLVER_NEWTON and k.residual_tol == 1e-8
    assert s.as_dict()["solver"] == "newton" and EngineSettings(**s.as_dict()) == s
    sweep = {"accuracy": "paper"}
    assert settings_hash({**sweep, "solver": "newton"}, 1) != \
        settings_hash({**sweep, "solver": "nncg"}, 1)


@pytest.fixture(scope="module")
def hard():
    problems = []
    for phase in ("deposition", "discharge"):
        problems += solverdump.hard_steps(POINT, 0, count=3, phases=(phase,), tight_tol=TIGHT,
                                          keep_states=True)[0]
    return problems


def test_banded_delassus_and_free_velocity_are_the_dense_ones(hard):
    for p in hard:
        st = p["state"]
        rad, im, iI = p["bodies"]
        m = st.m
        bw = banded.half_bandwidth(m, st.ci, st.cj, len(rad))
        Wb = np.empty((2 * m, 2 * bw + 1))
        q = np.empty(2 * m)
        diag = np.empty(2 * m)
        newton.build(m, st.ci, st.cj, st.C, rad, im, iI, st.vx, st.vy, st.w, p["gh"] / 9.81,
                     bw, Wb, q, diag)
        W = p["W"]
        rows, cols = np.nonzero(W)
        assert np.abs(rows - cols).max() <= bw  # every entry inside the band
        np.testing.assert_allclose(Wb, _banded(W, bw), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(q, p["q"], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(diag, np.diag(W), rtol=1e-12)


def test_proximal_newton_solves_the_hard_steps_from_the_warm_start(hard):
    assert len(hard) == 6
    for p in hard:
        W, q, mu, gh = p["W"], p["q"], p["mu"], p["gh"]
        where = (p["phase"], p["step"], p["m"])
        m = p["m"]
        bw = int(np.abs(np.subtract(*np.nonzero(W))).max())
        r = p["r_warm"].copy()
        res, steps = newton.proximal_newton(m, _banded(W, bw), bw, q, np.diag(W).copy(), mu, r,
                                            gh, TARGET)
        assert res < TARGET and solverdump.residual(W, q, mu, r, gh) < TARGET, where
        assert steps <= 100, where  # against thousands of sweeps (a count, not a timing)
        # the reference: Gauss-Seidel from the same warm start, run tight
        assert solverdump.residual(W, q, mu, p["r_tight"], gh) < TARGET, where
        assert np.abs(W @ (r - p["r_tight"])).max() < VELOCITY_ATOL, where


def test_the_sweep_kind_and_hand_over_are_settings():
    s = EngineSettings(solver="newton", newton_sweeps="nlgs", newton_handover=200)
    k = s.kernel(0.026, 1.0, 0.4, 0.4)
    assert (k.newton_sweeps, k.newton_handover) == (newton.SWEEPS_NLGS, 200)
    assert EngineSettings(**s.as_dict()) == s
    # at their defaults they stay out of the recorded settings (older hashes hold)
    assert "newton_sweeps" not in EngineSettings(solver="newton").as_dict()
    with pytest.raises(ValueError, match="newton_sweeps='gs'.*allowed"):
        EngineSettings(newton_sweeps="gs")
    with pytest.raises(ValueError, match=r"newton_handover=0 is out of range.*\[1, "):
        EngineSettings(newton_handover=0)


@pytest.mark.parametrize("sweeps", ["nncg", "nlgs"])
def test_the_hybrid_reaches_the_target_with_either_sweeps(hard, sweeps):
    """The whole hybrid (sweeps, hand-over, Newton) from each hard step's warm start, with a
    short hand-over so that Newton decides: the target residual and the tight solution's
    motion."""
    s = EngineSettings(solver="newton", residual_tol=TARGET, newton_sweeps=sweeps,
                       newton_handover=100)
    p = s.kernel(POINT.D, 1.0, POINT.mu, POINT.mu)
    handed_over = 0
    for pr in hard:
        where = (pr["phase"], pr["step"], pr["m"])
        rad, im, iI = pr["bodies"]
        R, it, err, steps = solverdump._solve(pr["state"], rad, im, iI,
                                              p._replace(dt=pr["gh"] / 9.81),
                                              solver=SOLVER_NEWTON)
        r = R[:pr["m"]].reshape(-1)
        assert err < TARGET, where
        assert solverdump.residual(pr["W"], pr["q"], pr["mu"], r, pr["gh"]) < 2 * TARGET, where
        assert np.abs(pr["W"] @ (r - pr["r_tight"])).max() < VELOCITY_ATOL, where
        handed_over += steps > 0
    assert handed_over >= 3  # Newton decided most of these steps
