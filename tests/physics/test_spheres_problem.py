"""A step of spheres as an explicit contact problem (tests/physics/spheres_problems.py): the
engine's local Delassus blocks are the assembled H M^-1 H^T's, and its Gauss-Seidel run tight
solves the assembled problem."""

import warnings

import numpy as np
import pytest
from spheres_problems import residual, step_problem

from pipeclog.engine.nlgs import STOP_QUAD_DV
from pipeclog.engine.spheres.local import complementarity_residual
from pipeclog.engine.spheres.nlgs import gauss_seidel
from pipeclog.engine.spheres.state import DXREL, DZREL
from pipeclog.engine.state import DYREL
from pipeclog.model.protocol import PipePoint, phase_params, run_trials
from pipeclog.model.settings import preset


def bed(D_over_d=2.4, N=12, trial=0):
    """A bed of spheres at rest on the plate (a trial's, at the plate's removal)."""
    point = PipePoint(0.01, D_over_d, 0.5, N, dimension=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = run_trials(point, [trial], preset("paper"), keep_state=True)
    disk = res.disks[0]
    X = np.column_stack([disk[:, DXREL], disk[:, DYREL], disk[:, DZREL]])
    _, pd, _ = phase_params(point, preset("paper"))
    rad = np.full(N, 0.005)
    mass = 7800.0 * 4 / 3 * np.pi * 0.005**3
    return X, rad, np.full(N, 1 / mass), np.full(N, 2.5 / (mass * 0.005**2)), pd


def solve(prob, p, sweeps, tol=0.0):
    """Our Gauss-Seidel on the step from zero impulses: (r [3m], end velocities, sweeps)."""
    W, q, mu, rows, S, Wc, order, m = prob
    R = np.zeros((m, 3))
    Vel, Om = S[1].copy(), S[2].copy()
    it, _, _ = gauss_seidel(m, Wc[0], Wc[1], Wc[2], R, np.empty(m, np.int64), Vel, Om, S[3],
                            S[4], S[5], order, len(S[3]), p.dt, tol, sweeps, 1, 0, 1,
                            STOP_QUAD_DV, 0.0, p.g * p.dt)
    return R.ravel(), Vel, Om, it


@pytest.mark.parametrize("D_over_d", [1.8, 2.4, 3.2])
def test_the_local_delassus_blocks_are_the_assembled_ones(D_over_d):
    X, rad, im, iI, p = bed(D_over_d)
    W, q, mu, (V, Q, IJ), *_ = step_problem(X, np.zeros_like(X), rad, im, iI, p)
    m = len(mu)
    assert m >= 12
    np.testing.assert_allclose(W, W.T, atol=1e-12 * np.abs(W).max())
    assert np.linalg.eigvalsh(W).min() > -1e-9 * np.abs(W).max()
    for k in range(m):
        block = W[3 * k:3 * k + 3, 3 * k:3 * k + 3]
        np.testing.assert_allclose(block, np.diag([Q[k, 10], Q[k, 11], Q[k, 11]]),
                                   atol=1e-12 * Q[k, 11])


def test_gauss_seidel_solves_the_assembled_step():
    """The sweeps' problem is the assembled one: the engine's own residual (from the end
    velocities it keeps) and the assembled problem's (from u = W r + q) are one number, and it
    falls as the sweeps go on. (Gauss-Seidel converges slowly on a static packing with more
    contacts than degrees of freedom: ~1e-4 after 1,000 sweeps, ~1e-6 after 10,000.)"""
    X, rad, im, iI, p = bed()
    prob = step_problem(X, np.zeros_like(X), rad, im, iI, p)
    W, q, mu, rows, S, Wc, order, m = prob
    gh = p.g * p.dt
    out = []
    for sweeps in (100, 3000):
        r, Vel, Om, it = solve(prob, p, sweeps)
        assert it == sweeps
        ours = complementarity_residual(m, Wc[0], Wc[1], Wc[2], r.reshape(m, 3), Vel, Om, S[3],
                                        p.dt, p.g)
        assembled = residual(W, q, mu, r, gh)
        assert assembled == pytest.approx(ours, rel=1e-6)
        out.append(assembled)
    assert out[1] < 0.1 * out[0] and out[1] < 1e-4
    assert r[0::3].sum() > 0  # the bed's weight is carried
