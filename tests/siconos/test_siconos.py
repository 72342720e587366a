"""An independent check of our contact solves: Siconos (Debian's python3-siconos) solves the
hardest steps of a trial, dumped by pipeclog.studies.solverdump, and its solutions are compared with
ours (opt-in: PIPECLOG_SICONOS_TEST=1; .ci/run installs the packages and runs it).

Siconos runs in Debian's /usr/bin/python3 (tests/siconos/siconos_driver.py), never in the
project's environment: it is no dependency of the engine. Each step is solved by Siconos'
fc2d NSGS from our warm start and from zero, and by its Lemke (pivoting, exact); ours is our
Gauss-Seidel from the same warm start, as the trial ran it (the 'Quad' stop at tol) and run on
to a tight tolerance. The comparison follows what the problem allows: a static frictional
packing has many admissible impulse sets, so
  * residuals always: every solver's answer, ours run tight included, solves the step
    (solverdump.residual, relative to the impulse scale, below RESIDUAL);
  * impulses where both start from the same impulses: Siconos' NSGS from our warm start and
    ours run tight from it visit the contacts in the same order with the same exact
    single-contact solve, so they end at the same solution (to IMPULSE_RTOL of the largest
    impulse); and likewise Siconos' NSGS from zero and ours run tight from zero.
Agreement of two solvers from zero says nothing of uniqueness: at the plate's removal Lemke
and NSGS from zero both find the column's force-free fall (summed normal impulse ~6e-6 N s)
where ours, from the force memory, keeps its weight (12.65 N s); both solve the step. So the
solutions from different starts are only printed (residuals and summed normal impulses).
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pipeclog.model.protocol import PipePoint
from pipeclog.studies import solverdump

pytestmark = pytest.mark.skipif(
    os.environ.get("PIPECLOG_SICONOS_TEST") != "1",
    reason="the Siconos check runs with PIPECLOG_SICONOS_TEST=1 (Debian: python3-siconos, "
    "python3-scipy for /usr/bin/python3)")

SYSTEM_PYTHON = "/usr/bin/python3"
DRIVER = Path(__file__).with_name("siconos_driver.py")
POINT = PipePoint(d=0.01, D_over_d=2.6, mu=0.4, N=50)
TIGHT = 1e-10  # our Gauss-Seidel's 'Quad' tolerance for the tight solve
RESIDUAL = 1e-8  # a solution: relative natural-map residual below this
# same start, same order, both converged (Siconos to 1e-12, ours to 1e-10 'Quad', residual
# ~1e-10): measured 1e-9 to 2e-7 of the largest impulse on these steps
IMPULSE_RTOL = 1e-5
SOLVERS = ("nsgs_warm", "nsgs_cold", "lemke")


def _rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    folder = tmp_path_factory.mktemp("steps")
    paths = []
    for phase, count in (("deposition", 3), ("discharge", 2)):
        paths += solverdump.dump_hard_steps(folder, POINT, 0, count=count, phases=(phase,),
                                            tight_tol=TIGHT)
    out = folder / "siconos.npz"
    done = subprocess.run([SYSTEM_PYTHON, str(DRIVER), str(out), *map(str, paths)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    with np.load(out) as z:
        sic = {k: z[k] for k in z.files}
    return [solverdump.load_problem(p) for p in paths], sic


def test_siconos_and_ours_solve_the_hard_steps(solved):
    problems, sic = solved
    assert len(problems) == 5
    for k, prob in enumerate(problems):
        W, q, mu = prob["W"], prob["q"], prob["mu"]
        gh = prob["gh"]
        res = {s: solverdump.residual(W, q, mu, sic[f"r_{s}_{k}"], gh) for s in SOLVERS}
        res["ours"] = solverdump.residual(W, q, mu, prob["r_ours"], gh)
        res["ours_tight"] = solverdump.residual(W, q, mu, prob["r_tight"], gh)
        sum_n = {s: float(sic[f"r_{s}_{k}"][0::2].sum()) for s in SOLVERS}
        sum_n["ours"] = float(prob["r_ours"][0::2].sum())
        sum_n["ours_tight"] = float(prob["r_tight"][0::2].sum())
        sum_n["ours_tight_cold"] = float(prob["r_tight_cold"][0::2].sum())
        print(f"{prob['phase']} step {prob['step']}: {prob['m']} contacts, ours "
              f"{prob['sweeps']} sweeps (tol {prob['tol']:g}), tight {prob['sweeps_tight']}; "
              f"Siconos NSGS warm {int(sic[f'iter_nsgs_warm_{k}'])}, cold "
              f"{int(sic[f'iter_nsgs_cold_{k}'])} iterations")
        print("    residual " + ", ".join(f"{s} {r:.1e}" for s, r in res.items()))
        print("    sum r_n  " + ", ".join(f"{s} {v:.4g}" for s, v in sum_n.items()))
        for s in (*SOLVERS, "ours_tight"):
            assert res[s] < RESIDUAL, (prob["phase"], prob["step"], s, res[s])
        assert int(sic[f"info_lemke_{k}"]) == 0
        assert int(sic[f"info_nsgs_warm_{k}"]) == 0


def test_same_warm_start_same_solution(solved):
    problems, sic = solved
    for k, prob in enumerate(problems):
        d = _rel(prob["r_tight"], sic[f"r_nsgs_warm_{k}"])
        assert d < IMPULSE_RTOL, (prob["phase"], prob["step"], d)


def test_same_cold_start_same_solution(solved):
    problems, sic = solved
    compared = 0
    for k, prob in enumerate(problems):
        assert solverdump.residual(prob["W"], prob["q"], prob["mu"], prob["r_tight_cold"],
                                   prob["gh"]) < RESIDUAL
        if int(sic[f"info_nsgs_cold_{k}"]) != 0:
            continue  # Siconos stopped at its cap short of 1e-12 (its residual is checked)
        d = _rel(prob["r_tight_cold"], sic[f"r_nsgs_cold_{k}"])
        assert d < IMPULSE_RTOL, (prob["phase"], prob["step"], d)
        compared += 1
    assert compared >= 3
