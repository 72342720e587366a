"""One sphere contact at a time: the single-contact solve of the contact law on the packed rows,
the impulse's effect on both bodies, the rows themselves, and the natural-map residual of a
step (layouts: spheres/state.py).

Contact law (LMGC90's IQS_CLB in 3D): rigid, inelastic, Coulomb friction on the circular cone
    u_n + max(0, g_m / h) >= 0,  r_n >= 0, complementary;
    |r_t| <= mu r_n, and r_t = -mu r_n u_t / |u_t| when sliding,
with r_t = (r_t1, r_t2) and u_t the tangential velocity, a vector of the tangent plane (the
cone is exact, not a pyramid of facets).

The local problem and its solve. With the other contacts' impulses held, a contact's velocity
is u = u_free + W r with W = diag(W_nn, W_tt, W_tt) (contacts.py: the normal passes through the
centres, so W is diagonal and isotropic in the tangent plane). Its solution is explicit, which
is why no iterative local solver (Alart-Curnier's Newton, or De Saxce's projection iterated) is
used: the normal part decouples, r_n = max(0, -(u_free_n + gap term) / W_nn); the tangential
trial r_t* = -u_free_t / W_tt sticks if |r_t*| <= mu r_n, and otherwise the solution is
r_t = mu r_n r_t* / |r_t*|: then u_t = u_free_t + W_tt r_t is parallel to u_free_t, so r_t
opposes the sliding velocity as the law asks. It is the exact solution (its natural-map
residual is zero; tests check it, and Siconos' fc3d solvers on the same problems).

Velocity at the contact: with s = R_i w_i + R_j w_j, u = (v_i - v_j) - s x n, so
    u_n = (v_i - v_j).n,  u_t1 = (v_i - v_j).t1 - s.t2,  u_t2 = (v_i - v_j).t2 + s.t1
(t2 = n x t1). An impulse P on i (and -P on j) turns both by -R iI (n x P), where
n x P = r_t1 t2 - r_t2 t1. For n, t1 in the xy-plane (t2 = -z) these are the 2D engine's
formulas (engine/local.py) term for term.

Rows: bodies V[n + 5, 12] (v (3), w (3), stamp, 1/m, R/I, R, 1 for a sphere and 0 for an
obstacle, unused; obstacle id b is row n - 1 - b, at rest with zero inverse mass) and contacts
Q[m, 16] (n, t1, t2, gap term (m/s), W_nn, W_tt, mu, r_n, r_t1, r_t2) in sweep order, their
bodies in IJ[m, 2].
"""

import numpy as np

from pipeclog._numba import jit, jit_inline
from pipeclog.engine.local import ORDER_REVERSED, relative_residual
from pipeclog.engine.spheres.state import N_OBSTACLES


@jit_inline
def packed_velocity(Q, V, k, i, j):
    """Row k's local velocity (u_n, u_t1, u_t2) (m/s), without the gap term."""
    dvx = V[i, 0] - V[j, 0]
    dvy = V[i, 1] - V[j, 1]
    dvz = V[i, 2] - V[j, 2]
    sx = V[i, 9] * V[i, 3] + V[j, 9] * V[j, 3]
    sy = V[i, 9] * V[i, 4] + V[j, 9] * V[j, 4]
    sz = V[i, 9] * V[i, 5] + V[j, 9] * V[j, 5]
    un = dvx * Q[k, 0] + dvy * Q[k, 1] + dvz * Q[k, 2]
    ut1 = dvx * Q[k, 3] + dvy * Q[k, 4] + dvz * Q[k, 5] - (sx * Q[k, 6] + sy * Q[k, 7]
                                                           + sz * Q[k, 8])
    ut2 = dvx * Q[k, 6] + dvy * Q[k, 7] + dvz * Q[k, 8] + (sx * Q[k, 3] + sy * Q[k, 4]
                                                           + sz * Q[k, 5])
    return un, ut1, ut2


@jit_inline
def solve_contact(Q, V, k, i, j):
    """The exact single-contact solve of row k, the other impulses held: (r_n, r_t1, r_t2)."""
    wn = Q[k, 10]
    wt = Q[k, 11]
    un, ut1, ut2 = packed_velocity(Q, V, k, i, j)
    target = un - wn * Q[k, 13] + Q[k, 9]
    if target >= 0.0:
        return 0.0, 0.0, 0.0
    rn = -target / wn
    rt1 = -(ut1 - wt * Q[k, 14]) / wt
    rt2 = -(ut2 - wt * Q[k, 15]) / wt
    norm = np.sqrt(rt1 * rt1 + rt2 * rt2)
    lim = Q[k, 12] * rn
    if norm > lim:
        # onto the cone's edge along the trial's direction: (r_t / |r_t|) lim, so a trial
        # along t1 alone lands on +-lim exactly, as the 2D clamp does
        rt1 = rt1 / norm * lim
        rt2 = rt2 / norm * lim
    return rn, rt1, rt2


@jit_inline
def apply_impulse(Q, V, k, i, j, drn, drt1, drt2):
    """Add the impulse change (drn, drt1, drt2) of row k to bodies i and j."""
    px = drn * Q[k, 0] + drt1 * Q[k, 3] + drt2 * Q[k, 6]
    py = drn * Q[k, 1] + drt1 * Q[k, 4] + drt2 * Q[k, 7]
    pz = drn * Q[k, 2] + drt1 * Q[k, 5] + drt2 * Q[k, 8]
    # n x P = drt1 t2 - drt2 t1; each body turns by -(R/I) (n x P)
    cx = drt1 * Q[k, 6] - drt2 * Q[k, 3]
    cy = drt1 * Q[k, 7] - drt2 * Q[k, 4]
    cz = drt1 * Q[k, 8] - drt2 * Q[k, 5]
    V[i, 0] += V[i, 7] * px
    V[i, 1] += V[i, 7] * py
    V[i, 2] += V[i, 7] * pz
    V[i, 3] -= V[i, 8] * cx
    V[i, 4] -= V[i, 8] * cy
    V[i, 5] -= V[i, 8] * cz
    V[j, 0] -= V[j, 7] * px
    V[j, 1] -= V[j, 7] * py
    V[j, 2] -= V[j, 7] * pz
    V[j, 3] -= V[j, 8] * cx
    V[j, 4] -= V[j, 8] * cy
    V[j, 5] -= V[j, 8] * cz


@jit_inline
def row_of(n, j):
    """The body row of antagonist j (a sphere, or obstacle id j < 0)."""
    return j if j >= 0 else n - 1 - j


@jit
def pack(m, ci, cj, C, R, perm, Vel, Om, rad, im, iI, order, nalive, h, mode):
    """The solver's rows: bodies V (the warm start's impulses applied, in detection order),
    contacts Q and IJ in sweep order (row kk is contact perm[kk])."""
    n = Vel.shape[0]
    V = np.zeros((n + N_OBSTACLES, 12))
    for a in range(nalive):
        i = order[a]
        for c in range(3):
            V[i, c] = Vel[i, c]
            V[i, 3 + c] = Om[i, c]
        V[i, 7] = im[i]
        V[i, 8] = iI[i] * rad[i]
        V[i, 9] = rad[i]
        V[i, 10] = 1.0
    Q = np.empty((m, 16))
    IJ = np.empty((m, 2), np.int64)
    for kk in range(m):
        perm[kk] = kk if mode != ORDER_REVERSED else m - 1 - kk
    for kk in range(m):
        k = perm[kk]
        IJ[kk, 0] = ci[k]
        IJ[kk, 1] = row_of(n, cj[k])
        for c in range(9):
            Q[kk, c] = C[k, c]
        Q[kk, 9] = max(0.0, C[k, 9]) / h
        Q[kk, 10] = C[k, 10]
        Q[kk, 11] = C[k, 11]
        Q[kk, 12] = C[k, 12]
        Q[kk, 13] = R[k, 0]
        Q[kk, 14] = R[k, 1]
        Q[kk, 15] = R[k, 2]
    # the warm start's impulses, in detection order: V = V_free + M^-1 H R
    for k in range(m):
        kk = k if mode != ORDER_REVERSED else m - 1 - k
        if R[k, 0] != 0.0 or R[k, 1] != 0.0 or R[k, 2] != 0.0:
            apply_impulse(Q, V, kk, IJ[kk, 0], IJ[kk, 1], R[k, 0], R[k, 1], R[k, 2])
    return V, Q, IJ


@jit
def unpack(V, Q, perm, m, order, nalive, Vel, Om, R):
    """The rows back into the state: the alive spheres' velocities, and the impulses into R in
    detection order."""
    for a in range(nalive):
        i = order[a]
        for c in range(3):
            Vel[i, c] = V[i, c]
            Om[i, c] = V[i, 3 + c]
    for kk in range(m):
        for c in range(3):
            R[perm[kk], c] = Q[kk, 13 + c]


@jit_inline
def natural_map_terms(rn, rt1, rt2, un, ut1, ut2, mu, rho, gh):
    """One contact's |e|^2, e = r - P_K(r - rho u~) with u~ = (u_n + mu |u_t|, u_t) and K the
    circular cone |r_t| <= mu r_n (De Saxce's form of the law), and its scale
    |r|^2 + (rho g h)^2 (engine/local.py's measure, on the cone)."""
    ut = np.sqrt(ut1 * ut1 + ut2 * ut2)
    zn = rn - rho * (un + mu * ut)
    z1 = rt1 - rho * ut1
    z2 = rt2 - rho * ut2
    zt = np.sqrt(z1 * z1 + z2 * z2)
    if zt <= mu * zn:
        pn, p1, p2 = zn, z1, z2
    elif mu * zt <= -zn:
        pn, p1, p2 = 0.0, 0.0, 0.0
    else:
        pn = (zn + mu * zt) / (1.0 + mu * mu)
        p1 = mu * pn * z1 / zt
        p2 = mu * pn * z2 / zt
    e2 = (rn - pn) ** 2 + (rt1 - p1) ** 2 + (rt2 - p2) ** 2
    return e2, rn * rn + rt1 * rt1 + rt2 * rt2 + (rho * gh) * (rho * gh)


@jit
def packed_residual_sums(Q, V, IJ, m, gh):
    """(sum |e_k|^2, sum of the scales) over the packed rows."""
    sum_e = 0.0
    sum_r = 0.0
    for k in range(m):
        un, ut1, ut2 = packed_velocity(Q, V, k, IJ[k, 0], IJ[k, 1])
        e2, r2 = natural_map_terms(Q[k, 13], Q[k, 14], Q[k, 15], un + Q[k, 9], ut1, ut2,
                                   Q[k, 12], 1.0 / Q[k, 10], gh)
        sum_e += e2
        sum_r += r2
    return sum_e, sum_r


@jit_inline
def local_velocity(k, ci, cj, C, Vel, Om, rad, h):
    """Contact k's local velocity (u_n + max(0, g_k) / h, u_t1, u_t2) from the body velocities,
    the gap term folded in (obstacles at rest): packed_velocity's arithmetic, operation for
    operation, read from the state instead of the packed rows."""
    i = ci[k]
    j = cj[k]
    dvx = Vel[i, 0]
    dvy = Vel[i, 1]
    dvz = Vel[i, 2]
    sx = rad[i] * Om[i, 0]
    sy = rad[i] * Om[i, 1]
    sz = rad[i] * Om[i, 2]
    if j >= 0:
        dvx -= Vel[j, 0]
        dvy -= Vel[j, 1]
        dvz -= Vel[j, 2]
        sx += rad[j] * Om[j, 0]
        sy += rad[j] * Om[j, 1]
        sz += rad[j] * Om[j, 2]
    un = dvx * C[k, 0] + dvy * C[k, 1] + dvz * C[k, 2]
    ut1 = dvx * C[k, 3] + dvy * C[k, 4] + dvz * C[k, 5] - (sx * C[k, 6] + sy * C[k, 7]
                                                           + sz * C[k, 8])
    ut2 = dvx * C[k, 6] + dvy * C[k, 7] + dvz * C[k, 8] + (sx * C[k, 3] + sy * C[k, 4]
                                                           + sz * C[k, 5])
    return un + max(0.0, C[k, 9]) / h, ut1, ut2


@jit
def complementarity_residual(m, ci, cj, C, R, Vel, Om, rad, h, g):
    """How far the step's impulses R[:m] and end velocities (Vel, Om) are from solving its
    contact problem, relative to the impulse scale (engine/local.complementarity_residual's
    measure on the circular cone); 0 exactly at a solution. Read-only; one pass over the
    contacts, in detection order, with no allocation (it runs every step)."""
    gh = g * h
    sum_e = 0.0
    sum_r = 0.0
    for k in range(m):
        un, ut1, ut2 = local_velocity(k, ci, cj, C, Vel, Om, rad, h)
        e2, r2 = natural_map_terms(R[k, 0], R[k, 1], R[k, 2], un, ut1, ut2, C[k, 12],
                                   1.0 / C[k, 10], gh)
        sum_e += e2
        sum_r += r2
    return relative_residual(sum_e, sum_r)
