"""Gauss-Seidel stopped on the step's complementarity residual (engine setting
``stop_test: residual``): the norm it stops on is the residual of the impulses and velocities
it returns (local.complementarity_residual, the measure nncg and newton stop on), it stops at
the first test sweep below the tolerance, and it runs the same sweeps as without the test."""

import numpy as np
import pytest

from pipeclog.engine import local, nlgs
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import EngineSettings
from pipeclog.studies import solverdump

POINT = PipePoint(d=0.01, D_over_d=2.6, mu=0.4, N=50)
TOL = 1e-6
EVERY = 10


@pytest.fixture(scope="module")
def hard():
    return [pr for phase in ("deposition", "discharge")
            for pr in solverdump.hard_steps(POINT, 0, count=2, phases=(phase,),
                                            keep_states=True)[0]]


def _gs(pr, tol, max_iter, stop_test):
    st = pr["state"]
    rad, im, iI = pr["bodies"]
    R, vx, vy, w = st.R.copy(), st.vx.copy(), st.vy.copy(), st.w.copy()
    h = pr["gh"] / 9.81
    it, _, err, _ = nlgs.gauss_seidel(st.m, st.ci, st.cj, st.C, R, np.empty(st.m, np.int64),
                                      vx, vy, w, rad, im, iI, st.order, st.nalive, h, tol,
                                      max_iter, EVERY, local.ORDER_DETECTION, 1, np.uint64(1),
                                      stop_test, 0.0, pr["gh"])
    res = local.complementarity_residual(st.m, st.ci, st.cj, st.C, R, vx, vy, w, rad, h, 9.81)
    return it, err, res, R


def test_the_residual_stop_measures_the_returned_solution(hard):
    assert len(hard) == 4
    for pr in hard:
        where = (pr["phase"], pr["step"], pr["m"])
        it, err, res, R = _gs(pr, TOL, 200000, nlgs.STOP_RESIDUAL)
        assert err < TOL and res == pytest.approx(err, rel=1e-9, abs=1e-15), where
        assert it % EVERY == 0, where
        if it > EVERY:
            # one test earlier the residual was still above the tolerance
            it0, err0, res0, _ = _gs(pr, TOL, it - EVERY, nlgs.STOP_RESIDUAL)
            assert it0 == it - EVERY and err0 >= TOL and res0 == pytest.approx(err0, rel=1e-9)
        # the test only reads: the same sweeps without it give the same impulses bit for bit
        _, _, _, R2 = _gs(pr, 0.0, it, nlgs.STOP_QUAD_DV)
        assert np.array_equal(R, R2), where


def test_the_residual_stop_is_a_setting():
    s = EngineSettings(stop_test="residual", residual_tol=1e-7)
    k = s.kernel(0.026, 1.0, 0.4, 0.4)
    assert k.stop_test == nlgs.STOP_RESIDUAL and k.residual_tol == 1e-7
    with pytest.raises(ValueError, match="stop_test='resid'.*allowed"):
        EngineSettings(stop_test="resid")
