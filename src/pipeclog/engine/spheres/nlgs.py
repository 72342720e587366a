"""Nonlinear Gauss-Seidel on a step's sphere contacts: the 2D engine's solver (engine/nlgs.py,
whose docstring gives the tests in full) on the three-component rows of spheres/local.py.

A sweep visits the contacts in turn and solves each exactly, the others' impulses held; the
body rows stay equal to V_free + M^-1 H r throughout. The stopping tests are the 2D engine's,
with the tangential impulse a vector: LMGC90's QuadDV (STOP_QUAD_DV), its whole 'Quad' test
(STOP_QUAD: QuadDV, QuadDVR and |MeanDVoR|, as LMGC90's nlgs module measures them) and the
step's natural-map residual (STOP_RESIDUAL); the floor of the test's scale, the test every
``check_every`` sweeps and the exact skipping (a contact whose inputs did not change since a
solve that changed nothing is not solved again; a sweep that changed nothing is a fixed point)
are the 2D engine's. Visits in detection order or its reverse (pack's ``mode``).
"""

import numpy as np

from pipeclog._numba import jit
from pipeclog.engine.local import relative_residual
from pipeclog.engine.nlgs import STOP_QUAD, STOP_RESIDUAL
from pipeclog.engine.spheres.local import (
    apply_impulse,
    pack,
    packed_residual_sums,
    solve_contact,
    unpack,
)


@jit
def gauss_seidel(m, ci, cj, C, R, perm, Vel, Om, rad, im, iI, order, nalive, h, tol, max_iter,
                 check_every, mode, skip, stop_test, floor, gh):
    """Nonlinear Gauss-Seidel on R[:m] (N s) from the warm start and the free velocities; on
    return Vel, Om hold the end-of-step velocities. Returns (sweeps, single-contact solves,
    the stopping test's value)."""
    V, Q, IJ = pack(m, ci, cj, C, R, perm, Vel, Om, rad, im, iI, order, nalive, h, mode)
    last = np.full(m, -1.0)
    lazy = skip != 0
    it = 0
    solves = 0
    visit = 0.0
    err = 0.0
    while it < max_iter and m > 0:
        sum_dv = 0.0
        sum_v = 0.0
        sum_wrwr = 0.0
        sum_dvdvrr = 0.0
        sum_dvor = 0.0
        sum_wrr = 0.0
        n_act = 0
        check = (it + 1) % check_every == 0 or it + 1 == max_iter
        loaded = False
        changed = False
        for k in range(m):
            i = IJ[k, 0]
            j = IJ[k, 1]
            visit += 1.0
            rn0 = Q[k, 13]
            r10 = Q[k, 14]
            r20 = Q[k, 15]
            if lazy and last[k] > V[i, 6] and last[k] > V[j, 6]:
                rn, r1, r2 = rn0, r10, r20
                drn = 0.0
                dr1 = 0.0
                dr2 = 0.0
            else:
                solves += 1
                rn, r1, r2 = solve_contact(Q, V, k, i, j)
                drn = rn - rn0
                dr1 = r1 - r10
                dr2 = r2 - r20
                if drn != 0.0 or dr1 != 0.0 or dr2 != 0.0:
                    apply_impulse(Q, V, k, i, j, drn, dr1, dr2)
                    V[i, 6] = visit
                    V[j, 6] = visit * V[j, 10]
                    Q[k, 13] = rn
                    Q[k, 14] = r1
                    Q[k, 15] = r2
                    last[k] = -1.0
                    changed = True
                else:
                    last[k] = visit
            if check:
                wn = Q[k, 10]
                wt = Q[k, 11]
                dvn = wn * drn
                dv1 = wt * dr1
                dv2 = wt * dr2
                vn = wn * rn
                v1 = wt * r1
                v2 = wt * r2
                ddv = dvn * dvn + dv1 * dv1 + dv2 * dv2
                sum_dv += ddv
                sum_v += vn * vn + v1 * v1 + v2 * v2
                if stop_test == STOP_QUAD:
                    vn0 = wn * rn0
                    v10 = wt * r10
                    v20 = wt * r20
                    sum_wrwr += 0.5 * (vn0 * vn0 + v10 * v10 + v20 * v20
                                       + vn * vn + v1 * v1 + v2 * v2)
                    sum_wrr += 0.5 * (vn0 * rn0 + v10 * r10 + v20 * r20
                                      + vn * rn + v1 * r1 + v2 * r2)
                    rln = 0.5 * (rn0 + rn)
                    rl1 = 0.5 * (r10 + r1)
                    rl2 = 0.5 * (r20 + r2)
                    rr = rln * rln + rl1 * rl1 + rl2 * rl2
                    sum_dvdvrr += ddv * rr
                    sum_dvor -= rln * dvn + rl1 * dv1 + rl2 * dv2
                    if rr != 0.0:
                        n_act += 1
            elif rn != 0.0 or r1 != 0.0 or r2 != 0.0:
                loaded = True
        it += 1
        if check:
            if stop_test == STOP_RESIDUAL:
                sum_e, sum_r = packed_residual_sums(Q, V, IJ, m, gh)
                err = relative_residual(sum_e, sum_r)
            elif stop_test == STOP_QUAD:
                if n_act > 0 and sum_wrr > floor and sum_wrwr > floor:
                    err = max(np.sqrt(sum_dv / sum_wrwr),
                              np.sqrt(n_act * sum_dvdvrr) / sum_wrr, abs(sum_dvor) / sum_wrr)
                elif floor > 0.0:
                    err = np.sqrt(sum_dv / floor)
                else:
                    err = 1.0 if changed else 0.0
            elif sum_v > floor:
                err = np.sqrt(sum_dv / sum_v)
            elif floor > 0.0:
                err = np.sqrt(sum_dv / floor)
            else:
                err = 1.0 if changed else 0.0
            if err < tol:
                break
        elif not loaded and not changed:
            err = 0.0
            break
        if lazy and not changed:
            err = 0.0
            break
    unpack(V, Q, perm, m, order, nalive, Vel, Om, R)
    return it, solves, err
