"""One Moreau-Jean time step of rigid disks in a vertical pipe, with a nonlinear Gauss-Seidel
contact solve (the contact dynamics method of LMGC90, as used by Zhou et al.).

Bodies are disks: centre ``x[n], y[n]`` (m), velocity ``vx[n], vy[n]`` (m/s), angular velocity
``w[n]`` (rad/s, counter-clockwise), radius ``rad[n]`` (m), inverse mass ``im[n]`` (1/kg) and
inverse moment of inertia ``iI[n]`` (1/(kg m^2)). Only ``alive`` disks (``order[:nalive]``,
kept sorted by height) take part.

Obstacles: two wall segments x = 0 and x = D from y = 0 to y = H, treated as zero-thickness
capsules so a disk below a wall's lower end meets its rounded corner; and, while present, a
horizontal base plate at y = base_y.

The theta-method (Moreau-Jean), per step of length h:
    X_m    = X + theta h V                        contacts are detected and gaps measured here
    V_free = V + h g                              gravity is the only external force
    V      = V_free + M^-1 H r                    r: contact impulses (N s) from the solver
    X      = X + h ((1 - theta) V_begin + theta V)

Contact law (IQS_CLB in LMGC90): rigid, inelastic, Coulomb friction.
    u_n + max(0, g_m / h) >= 0,  r_n >= 0,  complementary      (an open gap may close, never
    |r_t| <= mu r_n, r_t opposes u_t when sliding                overshoot; no push-out of overlap)
For disks the normal passes through both centres, so the local Delassus matrix is diagonal
(W_nn = 1/m_i + 1/m_j, W_tt = W_nn + R_i^2/I_i + R_j^2/I_j) and the single-contact solve is
explicit. A contact stores its impulse, so the next step starts from it (warm start).

Contact frame: n points from the antagonist to the candidate, t = (n_y, -n_x). For a disk pair
the candidate is the lower index. With t so defined the relative tangential velocity is
u_t = (v_i - v_j).t + R_i w_i + R_j w_j and an impulse r_t t on i turns both disks by +R r_t / I.
"""

import numpy as np

from pipeclog._numba import jit, jit_inline

WALL_LEFT = -1
WALL_RIGHT = -2
BASE = -3

WARM_SLOTS = 12  # remembered contacts per candidate disk (a disk in 2D has at most ~8)

ORDER_DETECTION = 0
ORDER_REVERSED = 1
ORDER_SHUFFLED = 2
ORDER_SYMMETRIC = 3  # forward and backward sweeps in turn

STOP_QUAD_DV = 0  # LMGC90's QuadDV alone
STOP_QUAD = 1  # LMGC90's whole 'Quad' test: QuadDV, QuadDVR and |MeanDVoR|
STOP_RESIDUAL = 2  # the step's complementarity residual (complementarity_residual's measure)

SOLVER_NLGS = 0  # nonlinear Gauss-Seidel (gauss_seidel below)
SOLVER_NNCG = 1  # nonsmooth nonlinear conjugate gradient on its sweeps (nncg.py)
SOLVER_NEWTON = 2  # those sweeps, then a proximal Newton method where they stall (newton.py)


@jit
def inverse_mass_and_inertia(rad, rho):
    """Inverse mass ``im[n]`` (1/kg) and inverse moment of inertia ``iI[n]`` (1/(kg m^2)) of
    disks of radius ``rad[n]`` (m) and density ``rho[n]`` (kg/m^3). As in LMGC90's 2D models a
    disk is a cylinder of unit thickness (1 m): m = rho pi R^2 (1 m), and its moment about its
    axis is that of a uniform disk, I = m R^2 / 2."""
    mass = rho * np.pi * rad * rad
    return 1.0 / mass, 2.0 / (mass * rad * rad)


@jit_inline
def splitmix64(state):
    """Tiny counter-based generator: returns (new_state, uniform in [0, 1))."""
    state = (state + np.uint64(0x9E3779B97F4A7C15)) & np.uint64(0xFFFFFFFFFFFFFFFF)
    z = state
    z = ((z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)) & np.uint64(
        0xFFFFFFFFFFFFFFFF
    )
    z = ((z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)) & np.uint64(
        0xFFFFFFFFFFFFFFFF
    )
    z = z ^ (z >> np.uint64(31))
    return state, (z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@jit
def sort_by_height(order, nalive, key):
    """Insertion sort of ``order[:nalive]`` by ``key``: O(n) for a column that barely reorders."""
    for a in range(1, nalive):
        i = order[a]
        k = key[i]
        b = a - 1
        while b >= 0 and key[order[b]] > k:
            order[b + 1] = order[b]
            b -= 1
        order[b + 1] = i


@jit_inline
def _add(C, ci, cj, m, i, j, nx, ny, gap, wn, wt, mu):
    if m >= ci.shape[0]:
        return m + 1, True  # counted, not written: the list is full
    ci[m] = i
    cj[m] = j
    C[m, 0] = nx
    C[m, 1] = ny
    C[m, 2] = gap
    C[m, 3] = wn
    C[m, 4] = wt
    C[m, 5] = mu
    return m + 1, False


@jit
def detect(order, nalive, xm, ym, rad, rmax, im, iI, has_base, p, alert, ci, cj, C):
    """Contacts with gap <= alert at the predicted configuration (xm, ym).

    ``alert`` is the larger of the setting and twice the distance the fastest disk covers in a
    step: a pair closing faster than the alert distance per step would otherwise be found
    only once it overlaps (disks land at ~8 m/s at the bottom of a 500-disk column). It is one
    distance for every pair because an impact within the step can pass the fastest disk's
    speed on to a slow one; at dt = 1e-3 s and 10 m/s it is 2 d, and a disk then lists ~15
    neighbours.

    Broad phase: sort and sweep along the pipe axis. The channel holds fewer than three disks
    abreast, so a disk meets only the next few in height order. Fills ``ci, cj`` (candidate,
    antagonist or wall id) and ``C[m, :] = (nx, ny, gap, W_nn, W_tt, mu)``; returns
    (m, overflow). Contacts come out bottom-up, each disk's wall contacts first. When there
    are more contacts than rows, the first ones fill the rows, m counts them all and overflow
    is set: the caller makes room for m (``grow_contacts``) and detects again.
    """
    m = 0
    overflow = False
    for a in range(nalive):
        i = order[a]
        xi = xm[i]
        yi = ym[i]
        ri = rad[i]
        wn_wall = im[i]
        wt_wall = im[i] + ri * ri * iI[i]
        py = min(max(yi, 0.0), p.H)
        dy = yi - py
        for side in range(2):
            dx = xi if side == 0 else xi - p.D
            dist = np.sqrt(dx * dx + dy * dy)
            gap = dist - ri
            if gap <= alert and dist > 0.0:
                m, of = _add(C, ci, cj, m, i, WALL_LEFT - side, dx / dist, dy / dist, gap,
                             wn_wall, wt_wall, p.mu_w)
                overflow |= of
        if has_base:
            gap = yi - p.base_y - ri
            if gap <= alert:
                m, of = _add(C, ci, cj, m, i, BASE, 0.0, 1.0, gap, wn_wall, wt_wall, p.mu_b)
                overflow |= of
        reach = ri + rmax + alert
        for b in range(a + 1, nalive):
            j = order[b]
            if ym[j] - yi > reach:
                break
            dx = xi - xm[j]
            dyy = yi - ym[j]
            dist = np.sqrt(dx * dx + dyy * dyy)
            gap = dist - ri - rad[j]
            if gap <= alert and dist > 0.0:
                wn = im[i] + im[j]
                wt = wn + ri * ri * iI[i] + rad[j] * rad[j] * iI[j]
                if i < j:
                    m, of = _add(C, ci, cj, m, i, j, dx / dist, dyy / dist, gap, wn, wt, p.mu_p)
                else:
                    m, of = _add(C, ci, cj, m, j, i, -dx / dist, -dyy / dist, gap, wn, wt,
                                 p.mu_p)
                overflow |= of
    return m, overflow


@jit
def grow_contacts(W, m):
    """W = (ci, cj, C, R, perm, ws_cnt, ws_j, ws_r) with room for at least m contacts (and at
    least twice the rows it had); the per-disk warm-start memory is kept. The per-contact
    rows are filled afresh by every step's detection and warm start."""
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_r = W
    cap = max(2 * ci.shape[0], m + m // 4)
    return (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
            np.zeros((cap, 2)), np.empty(cap, np.int64), ws_cnt, ws_j, ws_r)


@jit
def warm_start(m, ci, cj, R, ws_cnt, ws_j, ws_r):
    """Impulses of contacts found again start from their last value (R[k] = (r_n, r_t))."""
    for k in range(m):
        i = ci[k]
        j = cj[k]
        R[k, 0] = 0.0
        R[k, 1] = 0.0
        for s in range(ws_cnt[i]):
            if ws_j[i, s] == j:
                R[k, 0] = ws_r[i, s, 0]
                R[k, 1] = ws_r[i, s, 1]
                break


@jit
def remember(m, ci, cj, R, order, nalive, ws_cnt, ws_j, ws_r):
    for a in range(nalive):
        ws_cnt[order[a]] = 0
    for k in range(m):
        i = ci[k]
        s = ws_cnt[i]
        if s < ws_j.shape[1]:
            ws_j[i, s] = cj[k]
            ws_r[i, s, 0] = R[k, 0]
            ws_r[i, s, 1] = R[k, 1]
            ws_cnt[i] = s + 1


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
def bare_sweeps(V, Q, IJ, sweeps, repeats):
    """``repeats`` times ``sweeps`` sweeps of the single-contact solves alone, each from a copy
    of the rows, without the solver's bookkeeping (no convergence test, no residual, no
    skipping): the floor of a Gauss-Seidel sweep on these rows, for the benchmark."""
    for _ in range(repeats):
        V1 = V.copy()
        Q1 = Q.copy()
        for _ in range(sweeps):
            for k in range(Q1.shape[0]):
                i = IJ[k, 0]
                j = IJ[k, 1]
                update_contact(Q1, V1, k, i, j)


@jit
def gauss_seidel(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, tol,
                 max_iter, check_every, mode, skip, rng, stop_test=STOP_QUAD_DV, floor=0.0,
                 gh=0.0):
    """Nonlinear Gauss-Seidel on the contact impulses R[:m] (N s), from the warm start R[:m]
    and the free velocities (vx, vy, w); body velocities are kept equal to
    V_free + M^-1 H R throughout, so each contact reads its local velocity directly. On
    return (vx, vy, w) hold the end-of-step velocities.

    Convergence (LMGC90's 'Quad' norm): the quadratic mean of the local velocity change made
    by one sweep, relative to the quadratic mean of the local velocity the impulses produce,
    is below tol, tested every ``check_every`` sweeps as LMGC90 does. The per-sweep change
    under-estimates the error when Gauss-Seidel converges slowly (long force chains), so a
    test after a single sweep can accept a creeping state: see the convergence study.
    Returns (sweeps, single-contact solves, residual, rng state).

    ``stop_test``: STOP_QUAD_DV tests that norm alone (err = sqrt(sum |W_kk dr_k|^2 /
    sum |W_kk r_k|^2), r the impulse after the visit). STOP_QUAD is LMGC90's whole 'Quad'
    test (its nlgs module, as read from its source): with r the impulse before a contact's
    solve and r' after it, rloc = (r + r') / 2, dv = W_kk (r - r'),
        QuadDV   = sqrt(sum |dv|^2 / sum (|W r|^2 + |W r'|^2) / 2)
        QuadDVR  = sqrt(n_act sum |dv|^2 |rloc|^2) / sum (W r.r + W r'.r') / 2
        MeanDVoR = sum rloc.dv / sum (W r.r + W r'.r') / 2
    (n_act: contacts with rloc != 0), each below tol; err is the largest of the three.
    LMGC90 measures them on a separate pass that solves every contact without writing the
    result back; here, as for QuadDV, they are measured on the test sweep itself (which
    updates), so no extra sweep is paid; both vanish at a fixed point. Where no contact
    carries an impulse (LMGC90 then reports converged), a sweep that changed nothing is
    converged and one that changed something is not (err = 1), as for QuadDV.

    STOP_RESIDUAL tests the step's complementarity residual instead (complementarity_residual's
    measure, relative to the impulse scale floored by ``gh`` = g h, in m/s), on one read-only
    pass over the contacts after the test sweep: the measure nncg and newton stop on, so the
    sweeps can be stopped where the step's problem is solved, not where a sweep changes little.
    A fixed point (below) is a solution: err = 0 there as for the other tests.

    ``floor`` (m^2/s^2; 0: off): the least scale the test divides by. Where the impulses'
    sum |W r|^2 (and, for STOP_QUAD, the energy sum W r.r in J/m) is below it, the step
    counts as force-free and err = sqrt(sum |W dr|^2 / floor): converged once the sweep's
    change is itself below tol times the floor. LMGC90 takes such sums as converged outright
    (below 1e-18); dividing by the floor instead keeps a sweep that zeroed a large warm
    impulse from stopping (the change is then large). Above the floor nothing changes, bit
    for bit. Without it a rounding-level closing contact in a falling column gains a
    rounding-level impulse every sweep, its relative change is 1/sweeps, and the step runs
    1/tol sweeps.

    Layout for the sweep: the contacts are packed, in the order the sweep visits them, into
    one row of 8 doubles each (a cache line: n, gap term, W_nn, W_tt, mu, r_n, r_t), and each
    body into one row of 8 (v_x, v_y, w, stamp, 1/m, R/I, R, 1 for a disk); the walls and the
    plate are three extra bodies of zero velocity and zero inverse mass, so the sweep has no
    branch on the contact kind. Body indices are unsigned (no negative-index wraparound
    test). The arithmetic is the same, operation for operation, as the plain formulation.

    Exact skipping (``skip``): a single-contact solve is a function of its two bodies'
    velocities and its own row only. A contact whose last solve changed nothing, and whose
    bodies have not changed since (the stamp: the visit at which a body's velocity last
    changed), would compute the very same numbers again, so it is not solved; and a sweep in
    which no contact changed is a fixed point (every later sweep would repeat it), so the
    solve ends there with residual 0. Falling disks inside each other's alert distance and
    parts of a bed the current step does not disturb cost a few loads instead of a solve.
    The results are bitwise those of solving every contact every sweep (tested); only the
    count of sweeps and solves differs. The shuffled order skips contacts too but sweeps on to
    the next test, as its random stream depends on the number of sweeps.
    """
    V, Q, IJ = pack(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, mode)
    last = np.full(m, -1.0)  # visit of the row's last solve that changed nothing, or -1
    # the sweep visits rows sweep[0..m-1]: in turn forward, or backward (symmetric), or in
    # a fresh random order (shuffled)
    sweep = np.arange(m, dtype=np.uint64)
    lazy = skip != 0
    # a fixed point ends the solve, except in shuffled order (its random stream would change)
    stop_at_fixed_point = lazy and mode != ORDER_SHUFFLED
    it = 0
    solves = 0
    visit = 0.0
    err = 0.0
    while it < max_iter and m > 0:
        if mode == ORDER_SYMMETRIC and it > 0:
            for k in range(m // 2):
                sweep[k], sweep[m - 1 - k] = sweep[m - 1 - k], sweep[k]
        elif mode == ORDER_SHUFFLED:
            for k in range(m - 1, 0, -1):
                rng, u = splitmix64(rng)
                s = int(u * (k + 1))
                sweep[k], sweep[s] = sweep[s], sweep[k]
        sum_dv = 0.0
        sum_v = 0.0
        # the whole 'Quad' test's sums (stop_test == STOP_QUAD)
        sum_wrwr = 0.0
        sum_dvdvrr = 0.0
        sum_dvor = 0.0
        sum_wrr = 0.0
        n_act = 0
        # the residual is needed only on test sweeps (and the last); other sweeps only ask
        # whether any impulse is left, which ends force-free steps after one sweep
        check = (it + 1) % check_every == 0 or it + 1 == max_iter
        loaded = False
        changed = False
        for kk in range(m):
            k = sweep[kk]
            i = IJ[k, 0]
            j = IJ[k, 1]
            visit += 1.0
            rn0 = Q[k, 6]
            rt0 = Q[k, 7]
            if lazy and last[k] > V[i, 3] and last[k] > V[j, 3]:
                rn = rn0  # the same inputs as at its last solve, which changed nothing
                rt = rt0
                drn = 0.0
                drt = 0.0
            else:
                solves += 1
                rn, rt = solve_contact(Q, V, k, i, j)
                drn = rn - rn0
                drt = rt - rt0
                if drn != 0.0 or drt != 0.0:
                    apply_impulse(Q, V, k, i, j, drn, drt)
                    V[i, 3] = visit
                    V[j, 3] = visit * V[j, 7]
                    Q[k, 6] = rn
                    Q[k, 7] = rt
                    last[k] = -1.0
                    changed = True
                else:
                    last[k] = visit
            if check:
                wn = Q[k, 3]
                wt = Q[k, 4]
                dvn = wn * drn
                dvt = wt * drt
                vn = wn * rn
                vt = wt * rt
                sum_dv += dvn * dvn + dvt * dvt
                sum_v += vn * vn + vt * vt
                if stop_test == STOP_QUAD:
                    vn0 = wn * rn0
                    vt0 = wt * rt0
                    sum_wrwr += 0.5 * (vn0 * vn0 + vt0 * vt0 + vn * vn + vt * vt)
                    sum_wrr += 0.5 * (vn0 * rn0 + vt0 * rt0 + vn * rn + vt * rt)
                    rln = 0.5 * (rn0 + rn)
                    rlt = 0.5 * (rt0 + rt)
                    rr = rln * rln + rlt * rlt
                    sum_dvdvrr += (dvn * dvn + dvt * dvt) * rr
                    sum_dvor -= rln * dvn + rlt * dvt  # dv = W (r - r') = -(dvn, dvt)
                    if rr != 0.0:
                        n_act += 1
            elif rn != 0.0 or rt != 0.0:
                loaded = True
        it += 1
        # a sweep that ends with every impulse zero is force-free only if it also changed
        # nothing: contacts visited before a warm-started one was zeroed saw its stale impulse
        # (one that opened them may have hidden a closing contact), so the next sweep, from
        # all-zero impulses, decides
        if check:
            if stop_test == STOP_RESIDUAL:
                sum_e, sum_r = packed_residual_sums(Q, V, IJ, m, gh)
                err = relative_residual(sum_e, sum_r)
            elif stop_test == STOP_QUAD:
                if n_act > 0 and sum_wrr > floor and sum_wrwr > floor:  # floor >= 0
                    err = max(np.sqrt(sum_dv / sum_wrwr),
                              np.sqrt(n_act * sum_dvdvrr) / sum_wrr, abs(sum_dvor) / sum_wrr)
                elif floor > 0.0:
                    err = np.sqrt(sum_dv / floor)  # no force: the change against the floor
                else:
                    err = 1.0 if changed else 0.0
            elif sum_v > floor:
                err = np.sqrt(sum_dv / sum_v)
            elif floor > 0.0:
                err = np.sqrt(sum_dv / floor)  # no force: the change against the floor
            else:
                err = 1.0 if changed else 0.0  # the change is all of the impulse scale
            if err < tol:
                break
        elif not loaded and not changed:
            err = 0.0
            break
        if stop_at_fixed_point and not changed:
            err = 0.0  # a fixed point: the next test would measure no change at all
            break
    for a in range(nalive):
        i = order[a]
        vx[i] = V[i, 0]
        vy[i] = V[i, 1]
        w[i] = V[i, 2]
    for kk in range(m):
        R[perm[kk], 0] = Q[kk, 6]
        R[perm[kk], 1] = Q[kk, 7]
    return it, solves, err, rng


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


@jit
def solver_sweeps(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, sweeps,
                  skip, repeats):
    """``repeats`` solves of ``sweeps`` sweeps each (tol = 0: no early test), each from a copy
    of the step's state, for the benchmark. Returns (contact visits, single-contact solves)."""
    visits = 0
    solves = 0
    for _ in range(repeats):
        it, sv, err, rng = gauss_seidel(m, ci, cj, C, R.copy(), perm, vx.copy(), vy.copy(),
                                        w.copy(), rad, im, iI, order, nalive, h, 0.0, sweeps,
                                        sweeps, ORDER_DETECTION, skip, np.uint64(1))
        visits += it * m
        solves += sv
    return visits, solves


@jit
def predict(S, W, order, nalive, has_base, p):
    """The first half of a step: the predicted configuration, the free velocities, the
    contacts found there and their warm start. Returns (contacts, largest overlap (m),
    overflow); on overflow (more contacts than W has rows) nothing has changed but the
    scratch arrays, and m is the number of contacts to make room for."""
    x, y, vx, vy, w, rad, im, iI, xm, ym, v0x, v0y = S
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_r = W
    h = p.dt
    th = p.theta
    rmax = 0.0
    vmax = 0.0
    for a in range(nalive):
        i = order[a]
        vmax = max(vmax, abs(vx[i]) + abs(vy[i]))
        v0x[i] = vx[i]
        v0y[i] = vy[i]
        xm[i] = x[i] + th * h * vx[i]
        ym[i] = y[i] + th * h * vy[i]
        vy[i] -= h * p.g
        rmax = max(rmax, rad[i])
    sort_by_height(order, nalive, ym)
    alert = max(p.alert, 2.0 * (vmax + h * p.g) * h)
    m, overflow = detect(order, nalive, xm, ym, rad, rmax, im, iI, has_base, p, alert, ci, cj, C)
    if overflow:
        # undo the free velocity (the rest is scratch, and sorting again is a no-op): the
        # state is as it was, for the step to be taken again with room for m contacts
        for a in range(nalive):
            i = order[a]
            vy[i] = v0y[i]
        return m, 0.0, True
    warm_start(m, ci, cj, R, ws_cnt, ws_j, ws_r)
    pen = 0.0
    for k in range(m):
        pen = max(pen, -C[k, 2])
    return m, pen, overflow


@jit
def solve_contacts(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, p, rng):
    """The step's contact problem by the solver of kernel parameters ``p``, from the warm
    start R[:m] and the free velocities; on return (vx, vy, w) hold the end velocities.
    Returns (sweeps, single-contact solves, residual or stopping norm, Newton steps, rng)."""
    h = p.dt
    if p.solver == SOLVER_NNCG:
        it, solves, err = _nncg.nncg(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order,
                                     nalive, h, p.g, p.residual_tol, p.max_iter, p.check_every,
                                     p.stall_sweeps)
        return it, solves, err, 0, rng
    if p.solver == SOLVER_NEWTON:
        it, solves, err, steps = _newton.solve(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI,
                                               order, nalive, h, p.g, p.residual_tol,
                                               p.max_iter, p.check_every, p.newton_sweeps,
                                               p.newton_handover)
        return it, solves, err, steps, rng
    tol = p.residual_tol if p.stop_test == STOP_RESIDUAL else p.tol
    it, solves, err, rng = gauss_seidel(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order,
                                        nalive, h, tol, p.max_iter, p.check_every, p.order,
                                        p.skip, rng, p.stop_test, p.quad_floor, p.g * h)
    return it, solves, err, 0, rng


@jit
def step(S, W, order, nalive, has_base, p, rng):
    """Advance the state one time step. S = (x, y, vx, vy, w, rad, im, iI, xm, ym, v0x, v0y),
    W = (ci, cj, C, R, perm, ws_cnt, ws_j, ws_r). Returns (contacts, sweeps, single-contact
    solves, residual, largest overlap (m), overflow, rng). On overflow the step is not taken
    (the state is as before it) and m is the number of contacts it found: the caller gives W
    room for them (``grow_contacts``) and steps again, as ``trial.advance`` does."""
    x, y, vx, vy, w, rad, im, iI, xm, ym, v0x, v0y = S
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_r = W
    h = p.dt
    th = p.theta
    m, pen, overflow = predict(S, W, order, nalive, has_base, p)
    if overflow:
        return m, 0, 0, 0.0, 0.0, True, rng
    it, solves, err, _, rng = solve_contacts(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI,
                                             order, nalive, p, rng)
    remember(m, ci, cj, R, order, nalive, ws_cnt, ws_j, ws_r)
    for a in range(nalive):
        i = order[a]
        x[i] += h * ((1.0 - th) * v0x[i] + th * vx[i])
        y[i] += h * ((1.0 - th) * v0y[i] + th * vy[i])
    return m, it, solves, err, pen, overflow, rng


from pipeclog.engine import newton as _newton  # noqa: E402  (they use this module's kernels)
from pipeclog.engine import nncg as _nncg  # noqa: E402
