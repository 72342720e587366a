"""The step's contact problem solved by nonsmooth nonlinear conjugate gradient (NNCG) on the
Gauss-Seidel iterates, to a residual of the contact law (engine setting ``solver: nncg``).

Same model and same step as nlgs.gauss_seidel (Moreau-Jean, IQS and Coulomb, exact
single-contact solves on the packed rows): only the iteration differs. NNCG (Silcowitz,
Niebe and Erleben, "A nonsmooth nonlinear conjugate gradient method for interactive contact
force problems", The Visual Computer 26, 2010) reads one Gauss-Seidel sweep as a gradient
step, r' = GS(r), -grad = r' - r, and adds to it Fletcher-Reeves conjugate directions:

    r_1 = GS(r_0), g_1 = r_0 - r_1, p_1 = -g_1
    r_k+1 = GS(r_k), g_k+1 = r_k - r_k+1, beta = |g_k+1|^2 / |g_k|^2
    beta > 1: restart (p = 0);  else r_k+1 += beta p_k, p_k+1 = beta p_k - g_k+1

so the slow, smooth modes of a wedged column (Gauss-Seidel's error there decays like
1 - O(1/n^2) a sweep) are crossed like conjugate gradients cross them. Each iteration costs
one sweep with every contact solved (the exact skip of nlgs.gauss_seidel does not apply: the
momentum step moves every impulse) and one pass that applies beta p to the bodies. It starts
from the warm start and each iterate is a Gauss-Seidel sweep's, so where the problem has many
solutions (a hyperstatic packing) it ends near the one Gauss-Seidel reaches from there.

Convergence: every ``check_every`` iterations, after the sweep and before the momentum step,
the natural-map residual of the contact law relative to the impulse scale (the measure of
local.complementarity_residual, floored by rho g h) is below ``tol`` (such as 1e-8); the
returned iterate is then that sweep's, inside every friction cone. The momentum step is not
taken on a test iteration, so the iterate tested is the one returned. With ``stall`` > 0 a
step also stops when its residual, below STALL_FACTOR tol, has not halved in ``stall``
sweeps: on a hyperstatic bed the residual can sit on a floor for tens of thousands of sweeps
while the velocities have converged and only the impulses drift along the null space of the
Delassus matrix (BENCHMARKS.md, "A stop for stalled steps"); such a step returns its residual,
above tol, as any unconverged step does. All sums run in
contact order on one thread: bitwise the same whatever the chunking and the thread count.
"""

import numpy as np

from pipeclog._numba import jit
from pipeclog.engine.local import (
    ORDER_DETECTION,
    apply_impulse,
    pack,
    packed_residual_sums,
    relative_residual,
    unpack,
    update_contact,
)

STALL_FACTOR = 10.0  # a stalled step stops only with its residual below this times tol


@jit
def nncg(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, g, tol, max_iter,
         check_every, stall=0):
    """NNCG on the contact impulses R[:m] (N s) from the warm start R[:m] and the free
    velocities (vx, vy, w), in detection order; on return (vx, vy, w) hold the end-of-step
    velocities and R the impulses. Returns (sweeps, single-contact solves, residual)."""
    V, Q, IJ = pack(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h,
                    ORDER_DETECTION)
    gh = g * h
    P = np.zeros((m, 2))  # the conjugate direction p
    D = np.empty((m, 2))  # the last sweep's step, -g
    gg_old = 0.0
    it = 0
    err = 0.0
    best = np.inf  # the residual at the last halving, and the sweep it was reached at
    best_it = 0
    while it < max_iter and m > 0:
        gg = 0.0
        for k in range(m):
            i = IJ[k, 0]
            j = IJ[k, 1]
            drn, drt = update_contact(Q, V, k, i, j)
            D[k, 0] = drn
            D[k, 1] = drt
            gg += drn * drn + drt * drt
        it += 1
        if gg == 0.0:
            err = 0.0  # a fixed point of the sweep: an exact solution
            break
        if it % check_every == 0 or it == max_iter:
            # the test reads the sweep's iterate, before any momentum step
            sum_e, sum_r = packed_residual_sums(Q, V, IJ, m, gh)
            err = relative_residual(sum_e, sum_r)
            if err < tol or it == max_iter:
                break
            if err <= 0.5 * best:
                best = err
                best_it = it
            elif stall > 0 and it - best_it >= stall and err < STALL_FACTOR * tol:
                break
        if gg_old == 0.0 or gg > gg_old:
            # first iteration, or beta > 1: restart, the direction is dropped
            for k in range(m):
                P[k, 0] = 0.0
                P[k, 1] = 0.0
        else:
            beta = gg / gg_old
            for k in range(m):
                pn = beta * P[k, 0]
                pt = beta * P[k, 1]
                if pn != 0.0 or pt != 0.0:
                    apply_impulse(Q, V, k, IJ[k, 0], IJ[k, 1], pn, pt)
                    Q[k, 6] += pn
                    Q[k, 7] += pt
                P[k, 0] = pn + D[k, 0]
                P[k, 1] = pt + D[k, 1]
        gg_old = gg
    unpack(V, Q, perm, m, order, nalive, vx, vy, w, R)
    return it, it * m, err
