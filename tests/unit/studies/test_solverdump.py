"""solverdump: a step's local contact problem taken out of a trial (W, q, mu, warm start, our
solution), checked against the engine itself: the step-by-step replay reproduces run_trial's
counts, and the problem's W and q give back the engine's own residual of our solution."""

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.model.protocol import PipePoint, run_single
from pipeclog.model.settings import EngineSettings
from pipeclog.studies import solverdump

POINT = PipePoint(d=0.01, D_over_d=2.6, mu=0.4, N=20)
SETTINGS = EngineSettings(max_settle_steps=1500, max_discharge_steps=600)


@pytest.fixture(scope="module")
def replay():
    return solverdump.hard_steps(POINT, 0, SETTINGS, count=4, tight_tol=1e-9)


def test_replay_is_the_trial(replay):
    _, counts = replay
    st = dict(zip(engine.STAT_NAMES, run_single(POINT, 0, SETTINGS)["stats"], strict=True))
    assert counts["outcome"] == st["outcome"]
    assert counts["total_iterations"] == st["total_iterations"]
    assert counts["settle_steps"] == st["settle_steps"]
    assert counts["discharge_steps"] == st["discharge_steps"]


def test_problem_gives_back_the_engine_residual(replay, tmp_path):
    problems, _ = replay
    assert len(problems) == 4
    assert [p["sweeps"] for p in problems] == sorted((p["sweeps"] for p in problems),
                                                     reverse=True)
    for prob in problems:
        W, q, mu, m = prob["W"], prob["q"], prob["mu"], prob["m"]
        assert W.shape == (2 * m, 2 * m) and q.shape == (2 * m,) and mu.shape == (m,)
        np.testing.assert_allclose(W, W.T, rtol=0, atol=1e-12 * np.abs(W).max())
        assert np.linalg.eigvalsh(W).min() >= -1e-9 * np.abs(W).max()  # G M^-1 G^T
        # the diagonal blocks: W_nn, W_tt, no n-t coupling for disks
        assert np.all(np.diag(W)[1::2] > np.diag(W)[0::2])
        np.testing.assert_allclose(np.diag(W, 1)[0::2], 0.0, atol=1e-12 * np.abs(W).max())
        # u = W r + q reproduces the engine's end velocities: the same residual
        res = solverdump.residual(W, q, mu, prob["r_ours"], prob["gh"])
        assert res == pytest.approx(prob["residual_engine"], rel=1e-6, abs=1e-12)
        # tightly solved from the same warm start: a solution of the problem
        assert solverdump.residual(W, q, mu, prob["r_tight"], prob["gh"]) < 1e-6
        back = solverdump.load_problem(solverdump.save_problem(tmp_path / "p.npz", prob))
        assert back["phase"] == prob["phase"] and back["sweeps"] == prob["sweeps"]
        np.testing.assert_array_equal(back["W"], W)
