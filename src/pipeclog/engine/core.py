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

from .._numba import jit

WALL_LEFT = -1
WALL_RIGHT = -2
BASE = -3

WARM_SLOTS = 12  # remembered contacts per candidate disk (a disk in 2D has at most ~8)

ORDER_DETECTION = 0
ORDER_REVERSED = 1
ORDER_SHUFFLED = 2
ORDER_SYMMETRIC = 3  # forward and backward sweeps in turn


@jit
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


@jit
def _add(C, ci, cj, m, i, j, nx, ny, gap, wn, wt, mu):
    if m >= ci.shape[0]:
        return m, True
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
    only once it overlaps (disks land at ~8 m/s at the bottom of a 500-disk column).

    Broad phase: sort and sweep along the pipe axis. The channel holds fewer than three disks
    abreast, so a disk meets only the next few in height order. Fills ``ci, cj`` (candidate,
    antagonist or wall id) and ``C[m, :] = (nx, ny, gap, W_nn, W_tt, mu)``; returns
    (m, overflow). Contacts come out bottom-up, each disk's wall contacts first.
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


@jit
def _impulse(i, j, nx, ny, drn, drt, vx, vy, w, rad, im, iI):
    px = drn * nx + drt * ny
    py = drn * ny - drt * nx
    vx[i] += im[i] * px
    vy[i] += im[i] * py
    w[i] += iI[i] * rad[i] * drt
    if j >= 0:
        vx[j] -= im[j] * px
        vy[j] -= im[j] * py
        w[j] += iI[j] * rad[j] * drt


@jit
def gauss_seidel(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive, h, tol,
                 max_iter, check_every, mode, rng):
    """Nonlinear Gauss-Seidel on the contact impulses R[:m] (N s); body velocities are kept
    equal to V_free + M^-1 H R throughout, so each contact reads its local velocity directly.

    Convergence (LMGC90's 'Quad' norm): the quadratic mean of the local velocity change made
    by one sweep, relative to the quadratic mean of the local velocity the impulses produce,
    is below tol, tested every ``check_every`` sweeps as LMGC90 does. The per-sweep change
    under-estimates the error when Gauss-Seidel converges slowly (long force chains), so a
    test after a single sweep can accept a creeping state: see the convergence study.
    Returns (sweeps, residual, rng state).

    Layout for the sweep: the contacts are packed into one row of 8 doubles each (a cache
    line: n, gap term, W_nn, W_tt, mu, r_n, r_t) and the bodies into rows of 3 (v_x, v_y, w)
    with their constants (1/m, R/I, R) beside; the walls and the plate are three extra bodies
    of zero velocity and zero inverse mass, so the sweep has no branch on the contact kind.
    The arithmetic is the same, operation for operation, as the plain formulation.
    """
    n = vx.shape[0]
    V = np.zeros((n + 3, 3))
    K = np.zeros((n + 3, 3))
    for a in range(nalive):
        i = order[a]
        V[i, 0] = vx[i]
        V[i, 1] = vy[i]
        V[i, 2] = w[i]
        K[i, 0] = im[i]
        K[i, 1] = iI[i] * rad[i]
        K[i, 2] = rad[i]
    Q = np.empty((m, 8))
    IJ = np.empty((m, 2), np.int64)
    for k in range(m):
        IJ[k, 0] = ci[k]
        IJ[k, 1] = cj[k] if cj[k] >= 0 else n - 1 - cj[k]
        Q[k, 0] = C[k, 0]
        Q[k, 1] = C[k, 1]
        Q[k, 2] = max(0.0, C[k, 2]) / h
        Q[k, 3] = C[k, 3]
        Q[k, 4] = C[k, 4]
        Q[k, 5] = C[k, 5]
        Q[k, 6] = R[k, 0]
        Q[k, 7] = R[k, 1]
        perm[k] = k if mode != ORDER_REVERSED else m - 1 - k
    it = 0
    err = 0.0
    while it < max_iter and m > 0:
        if mode == ORDER_SYMMETRIC and it > 0:
            for k in range(m // 2):
                perm[k], perm[m - 1 - k] = perm[m - 1 - k], perm[k]
        elif mode == ORDER_SHUFFLED:
            for k in range(m - 1, 0, -1):
                rng, u = splitmix64(rng)
                s = int(u * (k + 1))
                perm[k], perm[s] = perm[s], perm[k]
        sum_dv = 0.0
        sum_v = 0.0
        # the residual is needed only on test sweeps (and the last); other sweeps only ask
        # whether any impulse is left, which ends force-free steps after one sweep
        check = (it + 1) % check_every == 0 or it + 1 == max_iter
        loaded = False
        for kk in range(m):
            k = perm[kk]
            i = IJ[k, 0]
            j = IJ[k, 1]
            nx = Q[k, 0]
            ny = Q[k, 1]
            wn = Q[k, 3]
            wt = Q[k, 4]
            rn0 = Q[k, 6]
            rt0 = Q[k, 7]
            dvx = V[i, 0] - V[j, 0]
            dvy = V[i, 1] - V[j, 1]
            spin = K[i, 2] * V[i, 2] + K[j, 2] * V[j, 2]
            # local free velocity: everything but this contact's own impulse
            unf = dvx * nx + dvy * ny - wn * rn0
            utf = dvx * ny - dvy * nx + spin - wt * rt0
            target = unf + Q[k, 2]
            if target >= 0.0:
                rn = 0.0
                rt = 0.0
            else:
                rn = -target / wn
                rt = -utf / wt
                lim = Q[k, 5] * rn
                if rt > lim:
                    rt = lim
                elif rt < -lim:
                    rt = -lim
            drn = rn - rn0
            drt = rt - rt0
            if drn != 0.0 or drt != 0.0:
                px = drn * nx + drt * ny
                py = drn * ny - drt * nx
                V[i, 0] += K[i, 0] * px
                V[i, 1] += K[i, 0] * py
                V[i, 2] += K[i, 1] * drt
                V[j, 0] -= K[j, 0] * px
                V[j, 1] -= K[j, 0] * py
                V[j, 2] += K[j, 1] * drt
                Q[k, 6] = rn
                Q[k, 7] = rt
            if check:
                dvn = wn * drn
                dvt = wt * drt
                vn = wn * rn
                vt = wt * rt
                sum_dv += dvn * dvn + dvt * dvt
                sum_v += vn * vn + vt * vt
            elif rn != 0.0 or rt != 0.0:
                loaded = True
        it += 1
        if check:
            err = np.sqrt(sum_dv / sum_v) if sum_v > 0.0 else 0.0
            if err < tol:
                break
        elif not loaded:
            err = 0.0
            break
    for a in range(nalive):
        i = order[a]
        vx[i] = V[i, 0]
        vy[i] = V[i, 1]
        w[i] = V[i, 2]
    for k in range(m):
        R[k, 0] = Q[k, 6]
        R[k, 1] = Q[k, 7]
    return it, err, rng


@jit
def step(S, W, order, nalive, has_base, p, rng):
    """Advance the state one time step. S = (x, y, vx, vy, w, rad, im, iI, xm, ym, v0x, v0y),
    W = (ci, cj, C, R, perm, ws_cnt, ws_j, ws_r). Returns (contacts, sweeps, residual,
    largest overlap (m), overflow, rng)."""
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
    warm_start(m, ci, cj, R, ws_cnt, ws_j, ws_r)
    pen = 0.0
    for k in range(m):
        pen = max(pen, -C[k, 2])
        if R[k, 0] != 0.0 or R[k, 1] != 0.0:
            _impulse(ci[k], cj[k], C[k, 0], C[k, 1], R[k, 0], R[k, 1], vx, vy, w, rad, im, iI)
    it, err, rng = gauss_seidel(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, nalive,
                                h, p.tol, p.max_iter, p.check_every, p.order, rng)
    remember(m, ci, cj, R, order, nalive, ws_cnt, ws_j, ws_r)
    for a in range(nalive):
        i = order[a]
        x[i] += h * ((1.0 - th) * v0x[i] + th * vx[i])
        y[i] += h * ((1.0 - th) * v0y[i] + th * vy[i])
    return m, it, err, pen, overflow, rng
