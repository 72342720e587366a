"""Contacts of spheres: detection at the predicted configuration and the warm start (layouts:
spheres/state.py).

Detection (``detect``) lists every contact with a gap at most the alert distance at Xm[n, 3]:
pairs of spheres, each sphere against the scene's walls and, while present, the plate. The
broad phase is the 2D engine's: the bodies sorted by height (engine.contacts.sort_by_height),
each meets only the next ones up to a reach of two radii and the alert distance. Each
sphere's obstacle contacts come first, then its pairs, bottom-up, as in 2D.

The tube (CYLINDER): the wall point nearest a centre at radius rho from the axis is at radius
D/2 on the same azimuth and at the height clamped to [0, H]; the centre's offset from it,
((rho - D/2) along the radial unit vector, y - clamp(y)), gives the distance and the normal. In
the pipe that is the wall; below its end, the rim. A centre on the axis is at least D/2 > R from
the tube, so it has no contact. The slab's walls are the 2D engine's capsules, extruded along z
(the normal has no z part); its planes z = +-zc are frictionless.

Normals pass through the sphere's centre (and both centres for a pair), so the local Delassus
matrix is diagonal in the frame (n, t1, t2):
    W_nn = 1/m_i + 1/m_j,  W_tt = W_nn + R_i^2/I_i + R_j^2/I_j   (an obstacle's terms zero)
since an impulse P at the contact point changes the relative velocity there by
(1/m_i + 1/m_j) P + (R_i^2/I_i + R_j^2/I_j) (P - (P.n) n).

Frame: t1 = (n_y, -n_x, 0) / |(n_x, n_y)| (the 2D engine's t where n lies in the xy-plane),
(1, 0, 0) where n is along z, and t2 = n x t1. Its choice does not matter to the law (isotropic
in the tangent plane); the warm start keeps each impulse as a lab-frame vector and projects it
onto the new frame, so a frame that turns between steps loses nothing.
"""

import numpy as np

from pipeclog._numba import jit, jit_inline
from pipeclog.engine.spheres.state import BACK, BASE, CYLINDER, FRONT, NC, TUBE


@jit_inline
def _add(C, ci, cj, m, i, j, nx, ny, nz, gap, wn, wt, mu):
    if m >= ci.shape[0]:
        return m + 1, True  # counted, not written: the list is full
    ci[m] = i
    cj[m] = j
    s = np.sqrt(nx * nx + ny * ny)
    if s > 1e-12:
        t1x = ny / s
        t1y = -nx / s
        t1z = 0.0
    else:
        t1x = 1.0
        t1y = 0.0
        t1z = 0.0
    C[m, 0] = nx
    C[m, 1] = ny
    C[m, 2] = nz
    C[m, 3] = t1x
    C[m, 4] = t1y
    C[m, 5] = t1z
    C[m, 6] = ny * t1z - nz * t1y  # t2 = n x t1
    C[m, 7] = nz * t1x - nx * t1z
    C[m, 8] = nx * t1y - ny * t1x
    C[m, 9] = gap
    C[m, 10] = wn
    C[m, 11] = wt
    C[m, 12] = mu
    return m + 1, False


@jit
def detect(order, nalive, Xm, rad, rmax, im, iI, has_base, p, shape, zc, alert, ci, cj, C):
    """Contacts with gap <= alert at the predicted configuration Xm (``p``: the kernel
    parameters, whose D, H, mu_p, mu_w, mu_b, base_y apply; ``shape``: CYLINDER or SLAB;
    ``zc`` (m): the slab's half-width). Fills ci, cj, C[:m]; returns (m, overflow) as the 2D
    detection does (on overflow, m counts every contact and only the first rows are written)."""
    m = 0
    overflow = False
    half = 0.5 * p.D
    for a in range(nalive):
        i = order[a]
        xi = Xm[i, 0]
        yi = Xm[i, 1]
        zi = Xm[i, 2]
        ri = rad[i]
        wn_wall = im[i]
        wt_wall = im[i] + ri * ri * iI[i]
        py = min(max(yi, 0.0), p.H)
        dy = yi - py
        if shape == CYLINDER:
            ex = xi - half
            ez = zi
            rho = np.sqrt(ex * ex + ez * ez)
            if rho > 0.0:
                dr = rho - half  # < 0 inside the tube
                dist = np.sqrt(dr * dr + dy * dy)
                gap = dist - ri
                if gap <= alert and dist > 0.0:
                    m, of = _add(C, ci, cj, m, i, TUBE, dr * ex / (rho * dist), dy / dist,
                                 dr * ez / (rho * dist), gap, wn_wall, wt_wall, p.mu_w)
                    overflow |= of
        else:
            for side in range(2):
                dx = xi if side == 0 else xi - p.D
                dist = np.sqrt(dx * dx + dy * dy)
                gap = dist - ri
                if gap <= alert and dist > 0.0:
                    m, of = _add(C, ci, cj, m, i, -1 - side, dx / dist, dy / dist, 0.0, gap,
                                 wn_wall, wt_wall, p.mu_w)
                    overflow |= of
            gap = zi + zc - ri
            if gap <= alert:
                m, of = _add(C, ci, cj, m, i, FRONT, 0.0, 0.0, 1.0, gap, wn_wall, wt_wall, 0.0)
                overflow |= of
            gap = zc - zi - ri
            if gap <= alert:
                m, of = _add(C, ci, cj, m, i, BACK, 0.0, 0.0, -1.0, gap, wn_wall, wt_wall, 0.0)
                overflow |= of
        if has_base:
            gap = yi - p.base_y - ri
            if gap <= alert:
                m, of = _add(C, ci, cj, m, i, BASE, 0.0, 1.0, 0.0, gap, wn_wall, wt_wall,
                             p.mu_b)
                overflow |= of
        reach = ri + rmax + alert
        for b in range(a + 1, nalive):
            j = order[b]
            if Xm[j, 1] - yi > reach:
                break
            dx = xi - Xm[j, 0]
            dyy = yi - Xm[j, 1]
            dz = zi - Xm[j, 2]
            dist = np.sqrt(dx * dx + dyy * dyy + dz * dz)
            gap = dist - ri - rad[j]
            if gap <= alert and dist > 0.0:
                wn = im[i] + im[j]
                wt = wn + ri * ri * iI[i] + rad[j] * rad[j] * iI[j]
                if i < j:
                    m, of = _add(C, ci, cj, m, i, j, dx / dist, dyy / dist, dz / dist, gap,
                                 wn, wt, p.mu_p)
                else:
                    m, of = _add(C, ci, cj, m, j, i, -dx / dist, -dyy / dist, -dz / dist, gap,
                                 wn, wt, p.mu_p)
                overflow |= of
    return m, overflow


@jit
def warm_start(m, ci, cj, C, R, ws_cnt, ws_j, ws_p):
    """A contact found again starts from its last impulse vector, projected onto this step's
    frame: R[k] = (P.n, P.t1, P.t2)."""
    for k in range(m):
        i = ci[k]
        j = cj[k]
        R[k, 0] = 0.0
        R[k, 1] = 0.0
        R[k, 2] = 0.0
        for s in range(ws_cnt[i]):
            if ws_j[i, s] == j:
                px = ws_p[i, s, 0]
                py = ws_p[i, s, 1]
                pz = ws_p[i, s, 2]
                for c in range(3):
                    R[k, c] = px * C[k, 3 * c] + py * C[k, 3 * c + 1] + pz * C[k, 3 * c + 2]
                break


@jit
def remember(m, ci, cj, C, R, order, nalive, ws_cnt, ws_j, ws_p):
    """Each contact's impulse, as the lab-frame vector r_n n + r_t1 t1 + r_t2 t2, kept with its
    candidate (the first WARM_SLOTS of its contacts) for the next step's ``warm_start``."""
    for a in range(nalive):
        ws_cnt[order[a]] = 0
    for k in range(m):
        i = ci[k]
        s = ws_cnt[i]
        if s < ws_j.shape[1]:
            ws_j[i, s] = cj[k]
            for c in range(3):
                ws_p[i, s, c] = R[k, 0] * C[k, c] + R[k, 1] * C[k, 3 + c] + R[k, 2] * C[k, 6 + c]
            ws_cnt[i] = s + 1


__all__ = ["detect", "warm_start", "remember", "NC", "CYLINDER"]
