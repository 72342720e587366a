"""Contacts: which pairs of bodies touch at the predicted configuration, and the force memory
that carries their impulses from one step to the next (the layouts of S and W: state.py).

Detection (``detect``) lists the contacts with a gap at most the alert distance at the
predicted configuration (xm[n], ym[n]) (m): disk-disk pairs, each disk against the two walls
(zero-thickness capsules) and, while present, against the base plate. It fills
ci[m], cj[m] and C[m, 6] = (n_x, n_y, gap (m), W_nn (1/kg), W_tt (1/kg), mu). For disks the
normal passes through both centres, so the local Delassus matrix is diagonal:
W_nn = 1/m_i + 1/m_j, W_tt = W_nn + R_i^2/I_i + R_j^2/I_j (an obstacle's terms are zero).

Contact frame: n points from the antagonist to the candidate, t = (n_y, -n_x). For a disk pair
the candidate is the lower index.

Warm start: a contact stores its impulse R[k] = (r_n, r_t) (N s) with its candidate disk
(``remember``: ws_cnt[n], ws_j[n, WARM_SLOTS], ws_r[n, WARM_SLOTS, 2]), and a contact found
again the next step starts from it (``warm_start``): the force memory that lets an arch hold
when the plate is removed.
"""

import numpy as np

from pipeclog._numba import jit, jit_inline
from pipeclog.engine.state import BASE, WALL_LEFT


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
    """Each contact's impulse R[k] kept with its candidate disk (the first WARM_SLOTS of a
    disk's contacts), for the next step's ``warm_start``; the alive disks' memory is replaced."""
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
