"""The contact solver ``nncg`` (engine/nncg.py, engine setting ``solver``): off by default and
kept out of as_dict (settings hashes stay), and on the hardest recorded steps of an N = 50
trial it reaches the residual target from the step's warm start and ends at the solution our
Gauss-Seidel reaches from the same warm start when run tight."""

import numpy as np
import pytest

from pipeclog import solverdump
from pipeclog.engine.core import SOLVER_NLGS, SOLVER_NNCG
from pipeclog.grid import settings_hash
from pipeclog.protocol import PipePoint
from pipeclog.settings import PRESETS, EngineSettings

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
