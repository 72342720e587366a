"""The sphere engine's contact solves against Siconos' fc3d solvers (opt-in, as the 2D check:
PIPECLOG_SICONOS_TEST=1; Debian's python3-siconos runs tests/siconos/siconos_fc3d_driver.py in
/usr/bin/python3, never in the project's environment).

Problems extracted from the engine: a bed of spheres at rest in the tube, one step of it as
u = W r + q (tests/physics/spheres_problems.py: W assembled from the contact Jacobian and the
masses). Checked:
  * every local problem of that step (contact k alone, the others' impulses held at our
    solution: W_kk, q_k + sum_l W_kl r_l): our explicit single-contact solve against Siconos'
    NSGS and its Alart-Curnier Newton on the one-contact problem, which have one solution
    (W_kk is diagonal, positive) - to 1e-9 of the impulse;
  * the whole step: Siconos' solutions and ours (3,000 sweeps) each solve it, residual
    below 1e-4 (Gauss-Seidel converges slowly on a packing with more contacts than degrees
    of freedom); ours keeps the bed at rest (the tube and the plate hold its weight over the
    step). The step has other solutions: measured, Siconos' NSGS from zero stops at its
    iteration cap with residual 3.5e-7 and the weight held, its Alart-Curnier Newton reaches
    3e-12 with 95% of the weight held (the rest sets spheres moving); only the residuals are
    compared, and the others are printed.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(
    os.environ.get("PIPECLOG_SICONOS_TEST") != "1",
    reason="the Siconos check runs with PIPECLOG_SICONOS_TEST=1 (Debian: python3-siconos)")

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "physics"))

SYSTEM_PYTHON = "/usr/bin/python3"
DRIVER = Path(__file__).with_name("siconos_fc3d_driver.py")


def run_siconos(tmp_path, problems):
    data = {"count": np.array(len(problems))}
    for k, (W, q, mu) in enumerate(problems):
        data[f"W_{k}"], data[f"q_{k}"], data[f"mu_{k}"] = W, q, mu
    src, out = tmp_path / "problems.npz", tmp_path / "siconos.npz"
    np.savez(src, **data)
    done = subprocess.run([SYSTEM_PYTHON, str(DRIVER), str(out), str(src)], capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    with np.load(out) as z:
        return {k: z[k] for k in z.files}


def test_local_and_step_problems_against_siconos_fc3d(tmp_path):
    from spheres_problems import residual, step_problem
    from test_spheres_problem import bed, solve

    from pipeclog.engine.spheres.local import solve_contact

    X, rad, im, iI, p = bed(2.4, 12)
    prob = step_problem(X, np.zeros_like(X), rad, im, iI, p)
    W, q, mu, (V, Q, IJ), S, Wc, order, m = prob
    r, *_ = solve(prob, p, 3000)
    local, ours_local = [], []
    for k in range(m):
        s = slice(3 * k, 3 * k + 3)
        qk = q[s] + W[s] @ r - W[s, s] @ r[s]
        local.append((W[s, s].copy(), qk, mu[k:k + 1].copy()))
        # our solve on the same local problem: a body table whose velocities give q_k
        Qk = Q[k:k + 1].copy()
        Qk[0, 9] = 0.0
        Qk[0, 13:16] = 0.0
        Vk = np.zeros((2, 12))
        Vk[0, 7] = Vk[1, 7] = 0.0
        frame = Q[k, 0:9].reshape(3, 3)  # rows n, t1, t2
        Vk[0, 0:3] = frame.T @ qk  # a unit-mass-free body moving at the local velocity q_k
        Qk[0, 10:12] = W[3 * k, 3 * k], W[3 * k + 1, 3 * k + 1]
        ours_local.append(np.array(solve_contact(Qk, Vk, 0, 0, 1)))
    sic = run_siconos(tmp_path, [(W, q, mu)] + local)
    scale = np.abs(np.array(ours_local)).max()
    for k in range(m):
        for name in ("nsgs", "nsn_ac"):
            assert int(sic[f"info_{name}_{k + 1}"]) == 0, (name, k)
            np.testing.assert_allclose(sic[f"r_{name}_{k + 1}"], ours_local[k],
                                       atol=1e-9 * scale, err_msg=f"{name}, contact {k}")
    gh = p.g * p.dt
    n = len(X)
    walls = IJ[:, 1] >= n  # contacts with the tube or the plate

    def held(rr):
        """The vertical impulse the tube and the plate give the bed (N s)."""
        frames = Q[:, 0:9].reshape(m, 3, 3)  # rows n, t1, t2 in the lab frame
        lab = np.einsum("kc,kcx->kx", rr.reshape(m, 3), frames)
        return lab[walls, 1].sum()

    weight = n * 7800.0 * 4 / 3 * np.pi * 0.005**3 * p.g * p.dt
    assert residual(W, q, mu, r, gh) < 1e-4
    assert held(r) == pytest.approx(weight, rel=1e-3)
    for name in ("nsgs", "nsn_ac"):
        rs = sic[f"r_{name}_0"]
        print(f"{name}: info {int(sic[f'info_{name}_0'])}, step residual "
              f"{residual(W, q, mu, rs, gh):.2e}, walls hold {held(rs) / weight:.6f} of the "
              f"weight (ours: residual {residual(W, q, mu, r, gh):.2e}, "
              f"{held(r) / weight:.6f}); summed normal impulse {rs[0::3].sum():.6f} N s "
              f"(ours {r[0::3].sum():.6f}: the static packing's forces are not unique)")
        if int(sic[f"info_{name}_0"]) == 0:
            assert residual(W, q, mu, rs, gh) < 1e-4
