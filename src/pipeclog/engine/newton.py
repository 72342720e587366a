"""The step's contact problem by a proximal semismooth Newton method on banded matrices, handed
over from the sweeps when they stall (engine setting ``solver: newton``).

Same model and same step as nlgs.gauss_seidel and nncg.nncg (Moreau-Jean, IQS and Coulomb);
only how the step's problem is solved differs. In local coordinates (solverdump's notation)

    u = W r + q,  W = G M^-1 G^T,  q = G V_free + (max(0, g_k) / h, 0)_k,

and the contact law is F(r) = 0 with Alart and Curnier's function, per contact (rho_k > 0)

    F_n = r_n - max(0, z_n),                 z_n = r_n - rho_k u_n,
    F_t = r_t - clip(z_t, -mu xi, mu xi),    z_t = r_t - rho_k u_t,   xi = max(0, z_n).

A hyperstatic bed makes W singular: the problem has a continuum of solutions, and a Newton
method from the warm start may wander among them or fall into a far one (the force-free fall of
a whole column at the plate's removal). So each Newton solve is of a *proximal* problem,

    W_c = W + c D,   q_c = q - c D r_prev   (D = diag W),

whose solution is unique, and the proximal point iteration r_prev <- solution repeats it; each
outer iteration moves the impulses only as far as the problem asks, so the iteration ends at a
solution near the warm start (for a monotone problem and small c, the warm start's projection
on the solution set; Coulomb's law is not monotone, so this is measured, not proven): on the
recorded hard steps, the motion of the solution the sweeps creep towards, and mostly its
impulses too, in a few Newton steps (BENCHMARKS.md, "A proximal Newton hand-over"). c
starts at C_MIN; an inner solve that fails raises c a hundredfold (a better conditioned,
shorter step) and one that succeeds lowers it tenfold again.

Contacts come in height order (contacts.detect), and in a pipe narrower than 3 d each contact
shares a disk only with contacts a few places away in that order: W, and the Newton matrix
built from its rows, are banded, of half-bandwidth ``bw`` rows (measured per step). Each Newton
step is a banded LU solve with threshold partial pivoting (banded.py), O(m bw^2), and a
backtracking line search on |F|^2.

The hybrid (``solve``): sweeps first, up to ``handover`` of them (engine setting
``newton_handover``, default HANDOVER), tested on the natural-map residual: nncg's, or with
``newton_sweeps: nlgs`` the exact-skipping Gauss-Seidel's (nlgs.gauss_seidel with
STOP_RESIDUAL); a step still above ``tol`` is handed to the proximal Newton method, from the
warm start and, if that fails, from the sweeps' iterate; if neither reaches ``tol`` within
NEWTON_MAX iterations, the sweeps go on from where they were, up to ``max_iter``. Everything
runs in contact order on one thread: bitwise the same whatever the chunking and the thread
count.
"""

import numpy as np

from pipeclog._numba import jit
from pipeclog.engine.banded import band_matvec, band_solve, half_bandwidth
from pipeclog.engine.local import (
    ORDER_DETECTION,
    local_velocity,
    natural_map_terms,
    relative_residual,
)
from pipeclog.engine.nlgs import STOP_RESIDUAL, gauss_seidel
from pipeclog.engine.nncg import nncg

SWEEPS_NNCG = 0  # the sweeps around the Newton method: nncg's
SWEEPS_NLGS = 1  # or the exact-skipping Gauss-Seidel's, tested on the residual
HANDOVER = 1000  # sweeps before the hand-over to Newton, by default
C_MIN = 1e-6  # the proximal weight c (relative to diag W) the outer iteration starts at
C_MAX = 1.0
OUTER_MAX = 60  # proximal (outer) iterations
INNER_MAX = 30  # Newton steps of one proximal problem
NEWTON_MAX = 150  # Newton steps of one attempt in all
INNER_TOL = 1e-3  # an inner solve converges at |F| <= INNER_TOL tol |r|


@jit
def _g_rows(k, b, ci, C, rad):
    """Contact k's two rows of G restricted to disk b: (normal row, tangent row), each
    (d/dv_x, d/dv_y, d/dw)."""
    nx = C[k, 0]
    ny = C[k, 1]
    s = 1.0 if ci[k] == b else -1.0
    return s * nx, s * ny, 0.0, s * ny, -s * nx, rad[b]


@jit
def build(m, ci, cj, C, rad, im, iI, vx, vy, w, h, bw, Wb, q, diag):
    """W in band storage (Wb[row, col - row + bw], 2m rows), q and diag W, from the contacts
    and the free velocities (vx, vy, w)."""
    Wb[:2 * m, :] = 0.0
    for k in range(m):
        q[2 * k], q[2 * k + 1] = local_velocity(k, ci, cj, C, vx, vy, w, rad, h)
    # block (k, l) = sum over the disks b they share of G_k,b M_b^-1 G_l,b^T
    kmax = (bw - 2) // 2
    for k in range(m):
        for l in range(max(0, k - kmax), min(m, k + kmax + 1)):
            for b in (ci[k], cj[k]):
                if b < 0 or not (b == ci[l] or b == cj[l]):
                    continue
                a0, a1, a2, t0, t1, t2 = _g_rows(k, b, ci, C, rad)
                c0, c1, c2, s0, s1, s2 = _g_rows(l, b, ci, C, rad)
                mi = im[b]
                ii = iI[b]
                Wb[2 * k, 2 * l - 2 * k + bw] += mi * (a0 * c0 + a1 * c1) + ii * a2 * c2
                Wb[2 * k, 2 * l + 1 - 2 * k + bw] += mi * (a0 * s0 + a1 * s1) + ii * a2 * s2
                Wb[2 * k + 1, 2 * l - 2 * k - 1 + bw] += mi * (t0 * c0 + t1 * c1) + ii * t2 * c2
                Wb[2 * k + 1, 2 * l - 2 * k + bw] += mi * (t0 * s0 + t1 * s1) + ii * t2 * s2
    for r in range(2 * m):
        diag[r] = Wb[r, bw]


@jit
def _ac(m, Wb, bw, q, qc, c, diag, mu, r, u, F):
    """u = W_c r + q_c and Alart-Curnier's F(r) for the proximal problem; returns |F|^2."""
    n2 = 2 * m
    band_matvec(n2, Wb, bw, r, u)
    f = 0.0
    for row in range(n2):
        u[row] += c * diag[row] * r[row] + qc[row]
    for k in range(m):
        rho = 1.0 / ((1.0 + c) * diag[2 * k])
        zn = r[2 * k] - rho * u[2 * k]
        zt = r[2 * k + 1] - rho * u[2 * k + 1]
        pn = max(zn, 0.0)
        xi = mu[k] * pn
        pt = min(max(zt, -xi), xi)
        F[2 * k] = r[2 * k] - pn
        F[2 * k + 1] = r[2 * k + 1] - pt
        f += F[2 * k] * F[2 * k] + F[2 * k + 1] * F[2 * k + 1]
    return f


@jit
def _jacobian(m, Wb, bw, c, diag, mu, r, u, A):
    """The Newton matrix of F at r (a generalised Jacobian) in LU band storage:
    A[row, col - row + 2 bw] for col - row in [-bw, 2 bw] (room for the pivoting's fill)."""
    A[:2 * m, :] = 0.0
    for k in range(m):
        a = 2 * k
        b = a + 1
        rho = 1.0 / ((1.0 + c) * diag[a])
        zn = r[a] - rho * u[a]
        zt = r[b] - rho * u[b]
        xi = mu[k] * max(zn, 0.0)
        if zn > 0.0:  # F_n = rho u_n: the row of rho W_c
            for off in range(-bw, bw + 1):
                A[a, off + 2 * bw] = rho * Wb[a, off + bw]
            A[a, 2 * bw] += rho * c * diag[a]
        else:  # F_n = r_n
            A[a, 2 * bw] = 1.0
        if abs(zt) < xi:  # sticking: F_t = rho u_t
            for off in range(-bw, bw + 1):
                A[b, off + 2 * bw] = rho * Wb[b, off + bw]
            A[b, 2 * bw] += rho * c * diag[b]
        else:
            A[b, 2 * bw] = 1.0
            if zn > 0.0:  # sliding: F_t = r_t - s mu (r_n - rho u_n)
                s = 1.0 if zt > 0.0 else -1.0
                A[b, 2 * bw - 1] -= s * mu[k]
                # the normal row a = b - 1 at offset off from a is at off - 1 from b
                for off in range(-bw + 1, bw + 1):
                    A[b, off - 1 + 2 * bw] += s * mu[k] * rho * Wb[a, off + bw]
                A[b, 2 * bw - 1] += s * mu[k] * rho * c * diag[a]


@jit
def residual(m, Wb, bw, q, diag, mu, r, gh, u):
    """local.complementarity_residual's measure of impulses r[2m] from W and q."""
    band_matvec(2 * m, Wb, bw, r, u)
    sum_e = 0.0
    sum_r = 0.0
    for k in range(m):
        e2, r2 = natural_map_terms(r[2 * k], r[2 * k + 1], u[2 * k] + q[2 * k],
                                   u[2 * k + 1] + q[2 * k + 1], mu[k], 1.0 / diag[2 * k], gh)
        sum_e += e2
        sum_r += r2
    return relative_residual(sum_e, sum_r)


@jit
def proximal_newton(m, Wb, bw, q, diag, mu, r, gh, tol):
    """The proximal Newton iteration from impulses r[2m] (overwritten with the result).
    Returns (residual reached, Newton steps)."""
    n2 = 2 * m
    u = np.empty(n2)
    F = np.empty(n2)
    d = np.empty(n2)
    trial_r = np.empty(n2)
    qc = np.empty(n2)
    A = np.empty((n2, 3 * bw + 1))
    best = r.copy()
    best_res = residual(m, Wb, bw, q, diag, mu, r, gh, u)
    if best_res < tol:
        return best_res, 0
    c = C_MIN
    steps = 0
    for _outer in range(OUTER_MAX):
        for row in range(n2):
            qc[row] = q[row] - c * diag[row] * r[row]
        start = r.copy()
        res_start = residual(m, Wb, bw, q, diag, mu, r, gh, u)
        f = _ac(m, Wb, bw, q, qc, c, diag, mu, r, u, F)
        ok = False
        for _inner in range(INNER_MAX):
            scale = 0.0
            for row in range(n2):
                scale += r[row] * r[row]
            if f <= (INNER_TOL * tol) ** 2 * max(scale, 1e-300):
                ok = True
                break
            if steps >= NEWTON_MAX:
                break
            steps += 1
            _jacobian(m, Wb, bw, c, diag, mu, r, u, A)
            for row in range(n2):
                d[row] = -F[row]
            if not band_solve(n2, A, bw, d):
                break
            t = 1.0
            while True:
                for row in range(n2):
                    trial_r[row] = r[row] + t * d[row]
                f2 = _ac(m, Wb, bw, q, qc, c, diag, mu, trial_r, u, F)
                if f2 <= (1.0 - 1e-4 * t) * f or t < 1e-4:
                    break
                t *= 0.5
            r[:] = trial_r
            f = f2
        res = residual(m, Wb, bw, q, diag, mu, r, gh, u)
        if res < best_res:
            best_res = res
            best[:] = r
        if res < tol or steps >= NEWTON_MAX:
            break
        if ok:
            c = max(C_MIN, 0.1 * c)
        else:  # a failed solve: keep the better iterate, and a better conditioned problem
            if res >= res_start:
                r[:] = start
            c = min(C_MAX, 100.0 * c)
    r[:] = best
    return best_res, steps


@jit
def _reset(order, nalive, fx, fy, fw, vx, vy, w):
    """The free velocities (fx, fy, fw) back into (vx, vy, w)."""
    for a in range(nalive):
        i = order[a]
        vx[i] = fx[i]
        vy[i] = fy[i]
        w[i] = fw[i]


@jit
def _apply(m, ci, cj, C, r, fx, fy, fw, vx, vy, w, rad, im, iI, order, nalive):
    """End velocities V_free + M^-1 G^T r into (vx, vy, w)."""
    _reset(order, nalive, fx, fy, fw, vx, vy, w)
    for k in range(m):
        rn = r[2 * k]
        rt = r[2 * k + 1]
        nx = C[k, 0]
        ny = C[k, 1]
        px = rn * nx + rt * ny
        py = rn * ny - rt * nx
        i = ci[k]
        j = cj[k]
        vx[i] += im[i] * px
        vy[i] += im[i] * py
        w[i] += iI[i] * rad[i] * rt
        if j >= 0:
            vx[j] -= im[j] * px
            vy[j] -= im[j] * py
            w[j] += iI[j] * rad[j] * rt


@jit
def _sweeps(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, g, tol, max_iter,
            check_every, kind):
    """Up to max_iter sweeps towards a residual below tol: nncg's (kind SWEEPS_NNCG) or the
    exact-skipping Gauss-Seidel's tested on the same residual (SWEEPS_NLGS). Returns (sweeps,
    single-contact solves, residual)."""
    if kind == SWEEPS_NLGS:
        it, solves, err, _ = gauss_seidel(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order,
                                          nalive, h, tol, max_iter, check_every,
                                          ORDER_DETECTION, 1, np.uint64(0), STOP_RESIDUAL,
                                          0.0, g * h)
        return it, solves, err
    return nncg(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, g, tol,
                max_iter, check_every, 0)


@jit
def solve(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, g, tol, max_iter,
          check_every, kind=SWEEPS_NNCG, handover=HANDOVER):
    """The hybrid on the contact impulses R[:m] from the warm start and the free velocities
    (vx, vy, w); on return (vx, vy, w) hold the end velocities and R the impulses. ``kind``:
    the sweeps before and after the hand-over (SWEEPS_NNCG or SWEEPS_NLGS), ``handover``: the
    sweeps before it. Returns (sweeps, single-contact solves, residual, Newton steps)."""
    n = vx.shape[0]
    fx = vx.copy()
    fy = vy.copy()
    fw = w.copy()
    warm = np.empty(2 * m)
    for k in range(m):
        warm[2 * k] = R[k, 0]
        warm[2 * k + 1] = R[k, 1]
    it, solves, err = _sweeps(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h,
                              g, tol, min(max_iter, handover), check_every, kind)
    if err < tol or it >= max_iter or m == 0:
        return it, solves, err, 0
    bw = half_bandwidth(m, ci, cj, n)
    Wb = np.empty((2 * m, 2 * bw + 1))
    q = np.empty(2 * m)
    diag = np.empty(2 * m)
    build(m, ci, cj, C, rad, im, iI, fx, fy, fw, h, bw, Wb, q, diag)
    mu = np.empty(m)
    for k in range(m):
        mu[k] = C[k, 5]
    # from the warm start first (the proximal iteration then stays near the last step's
    # force network), else from the sweeps' iterate
    steps = 0
    for attempt in range(2):
        r = warm.copy()
        if attempt == 1:
            for k in range(m):
                r[2 * k] = R[k, 0]
                r[2 * k + 1] = R[k, 1]
        res, st = proximal_newton(m, Wb, bw, q, diag, mu, r, g * h, tol)
        steps += st
        if res < tol:
            for k in range(m):
                R[k, 0] = r[2 * k]
                R[k, 1] = r[2 * k + 1]
            _apply(m, ci, cj, C, r, fx, fy, fw, vx, vy, w, rad, im, iI, order, nalive)
            return it, solves, res, steps
    # Newton did not get there: the sweeps go on from their own iterate (R, from the free
    # velocities again)
    _reset(order, nalive, fx, fy, fw, vx, vy, w)
    it2, solves2, err = _sweeps(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive,
                                h, g, tol, max_iter - it, check_every, kind)
    return it + it2, solves + solves2, err, steps
