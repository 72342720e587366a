"""One Moreau-Jean step of spheres: the 2D engine's theta-method (engine/step.py) on the state of
spheres/state.py, with the contacts of spheres/contacts.py and the solver of spheres/nlgs.py.

    X_m    = X + theta h V          contacts are detected and gaps measured here
    V_free = V + h g                gravity, -g along y, the only external force
    V, w   = V_free, w + M^-1 H r   r: the contact impulses (N s) from the solver
    X      = X + h ((1 - theta) V_begin + theta V)
Rotations are not integrated: a sphere's contacts depend only on its centre, so its
orientation is never needed (its angular velocity is).

``p`` is the 2D engine's kernel parameter tuple (model/settings.KernelParams); the sphere
engine reads its time step, theta, g, alert distance, solver tolerances, stop test, quad
floor, skipping and order (detection or reversed), and frictions and geometry. ``shape`` and
``zc`` are the scene's (spheres/state.py).
"""

from pipeclog._numba import jit
from pipeclog.engine.contacts import sort_by_height
from pipeclog.engine.nlgs import STOP_RESIDUAL
from pipeclog.engine.spheres.contacts import detect, remember, warm_start
from pipeclog.engine.spheres.nlgs import gauss_seidel
from pipeclog.engine.spheres.state import grow_contacts


@jit
def predict(S, W, order, nalive, has_base, p, shape, zc):
    """The first half of a step: the predicted configuration, the free velocities, the
    contacts there and their warm start. Returns (m, largest overlap (m), overflow); on
    overflow the state is as it was (the caller makes room for m contacts)."""
    X, Vel, Om, rad, im, iI, Xm, V0 = S
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_p = W
    h = p.dt
    th = p.theta
    rmax = 0.0
    vmax = 0.0
    for a in range(nalive):
        i = order[a]
        vmax = max(vmax, abs(Vel[i, 0]) + abs(Vel[i, 1]) + abs(Vel[i, 2]))
        for c in range(3):
            V0[i, c] = Vel[i, c]
            Xm[i, c] = X[i, c] + th * h * Vel[i, c]
        Vel[i, 1] -= h * p.g
        rmax = max(rmax, rad[i])
    sort_by_height(order, nalive, Xm[:, 1])
    alert = max(p.alert, 2.0 * (vmax + h * p.g) * h)
    m, overflow = detect(order, nalive, Xm, rad, rmax, im, iI, has_base, p, shape, zc, alert,
                         ci, cj, C)
    if overflow:
        for a in range(nalive):
            i = order[a]
            Vel[i, 1] = V0[i, 1]
        return m, 0.0, True
    warm_start(m, ci, cj, C, R, ws_cnt, ws_j, ws_p)
    pen = 0.0
    for k in range(m):
        pen = max(pen, -C[k, 9])
    return m, pen, False


@jit
def step(S, W, order, nalive, has_base, p, shape, zc):
    """Advance the spheres one step. Returns (contacts, sweeps, single-contact solves,
    stopping norm, largest overlap (m), overflow); on overflow the step is not taken."""
    X, Vel, Om, rad, im, iI, Xm, V0 = S
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_p = W
    h = p.dt
    th = p.theta
    m, pen, overflow = predict(S, W, order, nalive, has_base, p, shape, zc)
    if overflow:
        return m, 0, 0, 0.0, 0.0, True
    tol = p.residual_tol if p.stop_test == STOP_RESIDUAL else p.tol
    it, solves, err = gauss_seidel(m, ci, cj, C, R, perm, Vel, Om, rad, im, iI, order, nalive,
                                   h, tol, p.max_iter, p.check_every, p.order, p.skip,
                                   p.stop_test, p.quad_floor, p.g * h)
    remember(m, ci, cj, C, R, order, nalive, ws_cnt, ws_j, ws_p)
    for a in range(nalive):
        i = order[a]
        for c in range(3):
            X[i, c] += h * ((1.0 - th) * V0[i, c] + th * Vel[i, c])
    return m, it, solves, err, pen, False


@jit
def advance(S, W, order, nalive, has_base, p, shape, zc):
    """One step with room for every contact it finds (engine/trial.advance's rule). Returns
    (W, contacts, sweeps, solves, stopping norm, largest overlap (m))."""
    while True:
        m, it, solves, err, pen, of = step(S, W, order, nalive, has_base, p, shape, zc)
        if not of:
            return W, m, it, solves, err, pen
        W = grow_contacts(W, m)
