"""Solve 3D frictional contact problems with Siconos' fc3d solvers; run by Debian's
/usr/bin/python3 (python3-siconos), not the project's venv.

    /usr/bin/python3 siconos_fc3d_driver.py OUT.npz PROBLEMS.npz

PROBLEMS.npz holds count and, per problem k, W_k (3m x 3m, dense), q_k (3m) and mu_k (m): find
u = W r + q with r in the circular cones and De Saxce's modified velocity in their duals,
complementary (siconos.numerics.FrictionContactProblem, dimension 3; impulses normal first
per contact). Each is solved from zero by NSGS (tolerance TOL, at most MAX_ITER sweeps) and by
the nonsmooth Newton method on Alart-Curnier's formulation (NSN_AC). Writes r_<s>_<k>,
info_<s>_<k> (0: Siconos reports success) and error_<s>_<k> for s in (nsgs, nsn_ac), and
version.
"""

import sys

import numpy as np
import siconos.numerics as sn

TOL = 1e-13
MAX_ITER = 100000
SOLVERS = {"nsgs": sn.SICONOS_FRICTION_3D_NSGS, "nsn_ac": sn.SICONOS_FRICTION_3D_NSN_AC}


def solve(W, q, mu, solver):
    problem = sn.FrictionContactProblem(3, np.ascontiguousarray(W), q.copy(), mu.copy())
    options = sn.SolverOptions(solver)
    options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = MAX_ITER
    options.dparam[sn.SICONOS_DPARAM_TOL] = TOL
    r = np.zeros_like(q)
    u = np.zeros_like(q)
    info = sn.fc3d_driver(problem, r, u, options)
    return r, int(info), float(options.dparam[sn.SICONOS_DPARAM_RESIDU])


def main(out, path):
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    res = {"version": np.array(getattr(sn, "__version__", "unknown"))}
    for k in range(int(data["count"])):
        for name, solver in SOLVERS.items():
            r, info, err = solve(data[f"W_{k}"], data[f"q_{k}"], data[f"mu_{k}"], solver)
            res[f"r_{name}_{k}"] = r
            res[f"info_{name}_{k}"] = np.array(info)
            res[f"error_{name}_{k}"] = np.array(err)
    np.savez(out, **res)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
