"""One contact at a time: the single-contact solve of the contact law on the solvers' packed
rows, the impulse's effect on the two bodies, the rows themselves (``pack``, ``unpack``), and
the natural-map residual that measures how far a step's impulses are from solving its contact
problem (the layouts of S, W, V and Q: state.py).

Contact law (IQS_CLB in LMGC90): rigid, inelastic, Coulomb friction.
    u_n + max(0, g_m / h) >= 0,  r_n >= 0,  complementary      (an open gap may close, never
    |r_t| <= mu r_n, r_t opposes u_t when sliding                overshoot; no push-out of overlap)
g_m is the gap at the predicted configuration (m), h the step (s), u the local velocity at
the end of the step (m/s), r the impulse (N s). The local Delassus matrix of a disk contact is
diagonal (contacts.py), so the single-contact solve, the other contacts' impulses held, is
explicit.

With t = (n_y, -n_x) (contacts.py) the relative tangential velocity is
u_t = (v_i - v_j).t + R_i w_i + R_j w_j and an impulse r_t t on i turns both disks by
+R r_t / I.

The sweeps work on packed rows: bodies V[n + 3, 8] (the walls and the plate as three extra
bodies at rest with zero inverse mass) and contacts Q[m, 8] in the order the sweep visits
them, their bodies in IJ[m, 2]. The arithmetic is the same, operation for operation, as the
plain formulation on S and W.
"""

import numpy as np

from pipeclog._numba import jit, jit_inline

# the order the Gauss-Seidel sweeps visit the contacts (nlgs.gauss_seidel); pack lays the rows
# out in detection order or reversed
ORDER_DETECTION = 0
ORDER_REVERSED = 1
ORDER_SHUFFLED = 2
ORDER_SYMMETRIC = 3  # forward and backward sweeps in turn


@jit_inline
def packed_velocity(Q, V, k, i, j):
    """Packed row k's local velocity (u_n, u_t) between bodies i and j (m/s), from the body
    rows' current velocities, without the gap term."""
    nx = Q[k, 0]
    ny = Q[k, 1]
    dvx = V[i, 0] - V[j, 0]
    dvy = V[i, 1] - V[j, 1]
    spin = V[i, 6] * V[i, 2] + V[j, 6] * V[j, 2]
    return dvx * nx + dvy * ny, dvx * ny - dvy * nx + spin


@jit_inline
def solve_contact(Q, V, k, i, j):
    """The exact single-contact solve (IQS and Coulomb) of row k between bodies i and j, the
    other contacts' impulses held: its new (r_n, r_t) in N s."""
    wn = Q[k, 3]
    wt = Q[k, 4]
    un, ut = packed_velocity(Q, V, k, i, j)
    # local free velocity: everything but this contact's own impulse
    unf = un - wn * Q[k, 6]
    utf = ut - wt * Q[k, 7]
    target = unf + Q[k, 2]
    if target >= 0.0:
        return 0.0, 0.0
    rn = -target / wn
    rt = -utf / wt
    lim = Q[k, 5] * rn
    if rt > lim:
        rt = lim
    elif rt < -lim:
        rt = -lim
    return rn, rt


@jit_inline
def apply_impulse(Q, V, k, i, j, drn, drt):
    """Add the impulse change (drn, drt) of row k (normal in Q[k, 0:2]) to the velocities of
    bodies i and j."""
    nx = Q[k, 0]
    ny = Q[k, 1]
    px = drn * nx + drt * ny
    py = drn * ny - drt * nx
    V[i, 0] += V[i, 4] * px
    V[i, 1] += V[i, 4] * py
    V[i, 2] += V[i, 5] * drt
    V[j, 0] -= V[j, 4] * px
    V[j, 1] -= V[j, 4] * py
    V[j, 2] += V[j, 5] * drt


@jit_inline
def update_contact(Q, V, k, i, j):
    """Solve packed row k alone and apply the change of its impulse to its two bodies;
    returns the change (drn, drt) (N s). Plain sweeps (bare_sweeps, nncg) use it;
    gauss_seidel adds its exact-skipping bookkeeping around the same two calls."""
    rn, rt = solve_contact(Q, V, k, i, j)
    drn = rn - Q[k, 6]
    drt = rt - Q[k, 7]
    if drn != 0.0 or drt != 0.0:
        apply_impulse(Q, V, k, i, j, drn, drt)
        Q[k, 6] = rn
        Q[k, 7] = rt
    return drn, drt


@jit_inline
def relative_residual(sum_e, sum_r):
    """sqrt(sum_e / sum_r), the natural-map residual relative to the impulse scale; with no
    scale (no impulse, g = 0) 0 if nothing is off, else 1."""
    if sum_r > 0.0:
        return np.sqrt(sum_e / sum_r)
    return 1.0 if sum_e > 0.0 else 0.0


@jit
def pack(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, mode):
    """The solver's working rows: bodies V[n + 3, 8] (v_x, v_y, w, stamp, 1/m, R/I, R, 1 for a
    disk; the last three rows are the walls and the plate) with the warm start's impulses
    applied, and contacts Q[m, 8] (n, gap term, W_nn, W_tt, mu, r_n, r_t) with their bodies
    IJ[m, 2], in sweep order: row kk is contact perm[kk] of the detection order."""
    n = vx.shape[0]
    V = np.zeros((n + 3, 8))
    for a in range(nalive):
        i = order[a]
        V[i, 0] = vx[i]
        V[i, 1] = vy[i]
        V[i, 2] = w[i]
        V[i, 4] = im[i]
        V[i, 5] = iI[i] * rad[i]
        V[i, 6] = rad[i]
        V[i, 7] = 1.0  # a disk: its stamp moves (an obstacle's stays 0)
    # the warm start's impulses, in detection order: V = V_free + M^-1 H R (C's rows begin
    # with the normal as Q's do; an obstacle's row has zero inverse mass and stays at rest)
    for k in range(m):
        if R[k, 0] != 0.0 or R[k, 1] != 0.0:
            apply_impulse(C, V, k, ci[k], cj[k] if cj[k] >= 0 else n - 1 - cj[k], R[k, 0],
                          R[k, 1])
    for kk in range(m):
        perm[kk] = kk if mode != ORDER_REVERSED else m - 1 - kk
    Q = np.empty((m, 8))
    IJ = np.empty((m, 2), np.uint64)
    for kk in range(m):
        k = perm[kk]
        IJ[kk, 0] = ci[k]
        IJ[kk, 1] = cj[k] if cj[k] >= 0 else n - 1 - cj[k]
        Q[kk, 0] = C[k, 0]
        Q[kk, 1] = C[k, 1]
        Q[kk, 2] = max(0.0, C[k, 2]) / h
        Q[kk, 3] = C[k, 3]
        Q[kk, 4] = C[k, 4]
        Q[kk, 5] = C[k, 5]
        Q[kk, 6] = R[k, 0]
        Q[kk, 7] = R[k, 1]
    return V, Q, IJ


@jit
def unpack(V, Q, perm, m, order, nalive, vx, vy, w, R):
    """The solvers' rows back into the state: the alive disks' velocities from V into
    (vx, vy, w), and the impulses of Q's rows, in sweep order, into R[:m] in detection order
    (row kk is contact perm[kk])."""
    for a in range(nalive):
        i = order[a]
        vx[i] = V[i, 0]
        vy[i] = V[i, 1]
        w[i] = V[i, 2]
    for kk in range(m):
        R[perm[kk], 0] = Q[kk, 6]
        R[perm[kk], 1] = Q[kk, 7]


@jit_inline
def natural_map_terms(rn, rt, un, ut, mu, rho, gh):
    """One contact's share of ``complementarity_residual``: |e|^2 with e = r - P_K(r - rho u~)
    (u~ = (u_n + mu |u_t|, u_t), K the friction cone), and the scale |r|^2 + (rho g h)^2."""
    zn = rn - rho * (un + mu * abs(ut))
    zt = rt - rho * ut
    if abs(zt) <= mu * zn:  # in K
        pn = zn
        pt = zt
    elif mu * abs(zt) <= -zn:  # in the polar cone: projects to the apex
        pn = 0.0
        pt = 0.0
    else:  # onto the edge of K on z's side
        pn = (zn + mu * abs(zt)) / (1.0 + mu * mu)
        pt = mu * pn if zt > 0.0 else -mu * pn
    en = rn - pn
    et = rt - pt
    return en * en + et * et, rn * rn + rt * rt + (rho * gh) * (rho * gh)


@jit_inline
def local_velocity(k, ci, cj, C, vx, vy, w, rad, h):
    """Contact k's local velocity (u_n + max(0, g_k) / h, u_t) from the body velocities
    (vx, vy, w): the gap term folded in, as the contact law reads it (obstacles at rest)."""
    i = ci[k]
    j = cj[k]
    nx = C[k, 0]
    ny = C[k, 1]
    dvx = vx[i]
    dvy = vy[i]
    spin = rad[i] * w[i]
    if j >= 0:
        dvx -= vx[j]
        dvy -= vy[j]
        spin += rad[j] * w[j]
    return dvx * nx + dvy * ny + max(0.0, C[k, 2]) / h, dvx * ny - dvy * nx + spin


@jit
def complementarity_residual(m, ci, cj, C, R, vx, vy, w, rad, h, g):
    """How far the step's impulses R[:m] and end velocities (vx, vy, w) are from solving its
    contact problem, relative to the impulse scale:
        sqrt(sum |e_k|^2 / sum (|r_k|^2 + (rho_k g h)^2))
    over the contacts, with the natural-map residual of the contact law (De Saxce's form of IQS and
    Coulomb: r in K = {|r_t| <= mu r_n}, u~ = (u_n + max(0, g/h) + mu |u_t|, u_t) in K*,
    r . u~ = 0, which holds exactly when r = P_K(r - rho u~) for any rho > 0)
        e_k = r_k - P_K(r_k - rho_k u~_k),   rho_k = 1 / W_nn,k (kg: e_k is an impulse).
    It is 0 exactly at a solution, whatever solver found it (Gauss-Seidel's stopping norm
    measures the last sweep's change instead). rho_k g h, the impulse that holds a resting
    contact against one step of gravity, floors the scale: a force-free step (a column in
    free fall, impulses 0 or rounding noise) reads its rounding-level error against the
    weight's scale, not as 0/0. Where the scale is 0 (no impulse, g = 0) the measure is 0 if
    the law holds, else 1. Read-only; one pass over the contacts, in detection order
    (obstacles at rest)."""
    gh = g * h
    sum_e = 0.0
    sum_r = 0.0
    for k in range(m):
        un, ut = local_velocity(k, ci, cj, C, vx, vy, w, rad, h)
        mu = C[k, 5]
        rn = R[k, 0]
        rt = R[k, 1]
        rho = 1.0 / C[k, 3]
        e2, r2 = natural_map_terms(rn, rt, un, ut, mu, rho, gh)
        sum_e += e2
        sum_r += r2
    return relative_residual(sum_e, sum_r)


@jit
def packed_residual_sums(Q, V, IJ, m, gh):
    """(sum |e_k|^2, sum |r_k|^2 + (rho_k g h)^2) of complementarity_residual's measure on the
    solvers' packed rows (pack: the body rows hold the current velocities, an obstacle's row
    is at rest), for the sweeps' own residual tests (gauss_seidel's STOP_RESIDUAL, nncg)."""
    sum_e = 0.0
    sum_r = 0.0
    for k in range(m):
        un, ut = packed_velocity(Q, V, k, IJ[k, 0], IJ[k, 1])
        e2, r2 = natural_map_terms(Q[k, 6], Q[k, 7], un + Q[k, 2], ut, Q[k, 5], 1.0 / Q[k, 3],
                                   gh)
        sum_e += e2
        sum_r += r2
    return sum_e, sum_r
