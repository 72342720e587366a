"""Solve dumped step problems (pipeclog.studies.solverdump .npz files) with Siconos' 2D frictional
contact solvers; run by Debian's /usr/bin/python3 (python3-siconos), not the project's venv.

    /usr/bin/python3 siconos_driver.py OUT.npz PROBLEM.npz [PROBLEM.npz ...]

For each problem k, with u = W r + q (siconos.numerics.FrictionContactProblem, dimension 2):
NSGS from the problem's warm start r_warm and from zero (tolerance TOL on Siconos' own error,
at most MAX_ITER sweeps), and Lemke (pivoting, from zero). NSGS is given W as a sparse-block
matrix (2x2 blocks, built through scipy.sparse, Debian's python3-scipy): Siconos 4.4's
fc2d_driver sends a dense W to fc2d_nsgs_dense, which starts from zero whatever it is given,
and a sparse-block one to fc2d_nsgs, which starts from the given impulses. Writes, per problem
k and solver s in (nsgs_warm, nsgs_cold, lemke): r_<s>_<k> (impulses, normal first per contact),
info_<s>_<k> (0: Siconos reports success), iter_<s>_<k>, error_<s>_<k> (Siconos' error),
seconds_<s>_<k>; and version (siconos' version string).
"""

import sys
import time
import warnings

import numpy as np
import scipy.sparse
import siconos.numerics as sn

TOL = 1e-12
MAX_ITER = 200000


def sparse_block(W):
    """W as a Siconos sparse-block NumericsMatrix of 2x2 blocks."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # int32 indices converted to Siconos' int64
        info, sbm = sn.SBM_from_csparse(2, scipy.sparse.csc_matrix(W))
    assert info == 0, info
    M = sn.NM_create(sn.NM_SPARSE_BLOCK, W.shape[0], W.shape[1])
    M.matrix1 = sbm
    return M, sbm


def solve(W, q, mu, r0, solver):
    if solver == sn.SICONOS_FRICTION_2D_NSGS:
        M, keep = sparse_block(W)  # keep: the blocks live as long as the problem
    else:
        M, keep = np.ascontiguousarray(W), None
    problem = sn.FrictionContactProblem(2, M, q.copy(), mu.copy())
    options = sn.SolverOptions(solver)
    if solver == sn.SICONOS_FRICTION_2D_NSGS:
        options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = MAX_ITER
        options.dparam[sn.SICONOS_DPARAM_TOL] = TOL
    r = r0.copy()
    u = np.zeros_like(q)
    t0 = time.perf_counter()
    info = sn.fc2d_driver(problem, r, u, options)
    seconds = time.perf_counter() - t0
    del problem, keep
    return (r, int(info), int(options.iparam[sn.SICONOS_IPARAM_ITER_DONE]),
            float(options.dparam[sn.SICONOS_DPARAM_RESIDU]), seconds)


def main(out, paths):
    res = {}
    for k, path in enumerate(paths):
        with np.load(path) as z:
            W, q, mu, warm = z["W"], z["q"], z["mu"], z["r_warm"]
        runs = {
            "nsgs_warm": (warm, sn.SICONOS_FRICTION_2D_NSGS),
            "nsgs_cold": (np.zeros_like(q), sn.SICONOS_FRICTION_2D_NSGS),
            "lemke": (np.zeros_like(q), sn.SICONOS_FRICTION_2D_LEMKE),
        }
        for name, (r0, solver) in runs.items():
            r, info, it, err, sec = solve(W, q, mu, r0, solver)
            res[f"r_{name}_{k}"] = r
            res[f"info_{name}_{k}"] = info
            res[f"iter_{name}_{k}"] = it
            res[f"error_{name}_{k}"] = err
            res[f"seconds_{name}_{k}"] = sec
    res["version"] = getattr(sn, "__version__", "") or "unknown"
    np.savez(out, **res)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
