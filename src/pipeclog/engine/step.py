"""One Moreau-Jean time step of rigid disks in a vertical pipe: the prediction, the contact
problem by the solver of the settings, and the position update (the layouts of S and W:
state.py). The contact dynamics method of LMGC90, as used by Zhou et al.

The theta-method (Moreau-Jean), per step of length h (s):
    X_m    = X + theta h V                        contacts are detected and gaps measured here
    V_free = V + h g                              gravity is the only external force
    V      = V_free + M^-1 H r                    r: contact impulses (N s) from the solver
    X      = X + h ((1 - theta) V_begin + theta V)

The contact law and its single-contact solve: local.py; detection and the warm start (a
contact stores its impulse, so the next step starts from it): contacts.py. The solvers of the
step's contact problem, one module each: nlgs.py (nonlinear Gauss-Seidel, the default),
nncg.py (nonsmooth nonlinear conjugate gradient), newton.py (sweeps, then a proximal Newton
method); ``solve_contacts`` dispatches to them, and nothing below this module imports it.
"""

from pipeclog._numba import jit
from pipeclog.engine import newton, nncg
from pipeclog.engine.contacts import detect, remember, sort_by_height, warm_start
from pipeclog.engine.nlgs import STOP_RESIDUAL, gauss_seidel

SOLVER_NLGS = 0  # nonlinear Gauss-Seidel (gauss_seidel below)
SOLVER_NNCG = 1  # nonsmooth nonlinear conjugate gradient on its sweeps (nncg.py)
SOLVER_NEWTON = 2  # those sweeps, then a proximal Newton method where they stall (newton.py)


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
        it, solves, err = nncg.nncg(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order,
                                    nalive, h, p.g, p.residual_tol, p.max_iter, p.check_every,
                                    p.stall_sweeps)
        return it, solves, err, 0, rng
    if p.solver == SOLVER_NEWTON:
        it, solves, err, steps = newton.solve(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI,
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
