"""The paper's protocol for one trial of spheres, and a batch of trials in parallel: the 2D
engine's protocol (engine/trial.py) with its phases, stopping rules and record, on the sphere
state. What does not depend on the dimension is the 2D engine's own code, imported: the
solver's accounting per step, the bed's top, the removal of bodies that left the pipe, the
contacts they leave and the disk record's first columns.

Protocol: the spheres settle on the plate until the largest speed is below settle_speed (or
max_settle_steps); h_p is the bed's top; the plate is removed, every other contact keeping
its impulse; the discharge runs until none is left ("flowed"), the largest speed in the pipe
falls below stop_speed ("clogged") or max_discharge_steps ("undecided").

A body's speed here is its centre's, |v|, where the 2D engine takes max(|v|, R |w|). A sphere
has free rotations that a disk lacks: it may spin about the normal of a point contact
(Coulomb friction resists no drilling) or about the line through two of its contacts without
any contact point moving, so no friction ever stops it (measured: the top sphere of a
settled 40-sphere column at D/d = 1.5 still spun at R |w| = 2e-3 m/s after 6 s). Counted,
such a spin keeps a bed from coming to rest and a clog from being seen; it moves nothing
else, and any rotation that does slides a contact, is braked, or moves the centre.
"""

import numpy as np

from pipeclog._numba import jit, pjit, prange
from pipeclog.engine.spheres.local import complementarity_residual
from pipeclog.engine.spheres.state import (
    DXREL,
    DZ,
    DZREL,
    NCONT,
    NSPHERE,
    new_contacts,
    sphere_inverse_mass_and_inertia,
)
from pipeclog.engine.spheres.step import advance
from pipeclog.engine.state import (
    CAP_HITS,
    CAP_HITS_SETTLE,
    CLOGGED,
    DISCHARGE_STEPS,
    DYREL,
    FINAL_CONVERGED,
    FLOWED,
    H_P_F,
    H_P_I,
    ITER_MEAN,
    MAX_COMPL,
    MAX_COMPL_DISCHARGE,
    MAX_RES_DISCHARGE,
    MAX_SPEED_END,
    N_CONTACTS,
    OUTCOME,
    OVERFLOW,
    RELEASE_SPEED,
    REMAINING,
    SETTLE_STEPS,
    SETTLED,
    T_CLOG,
    T_END,
    TOTAL_ITER,
    TOTAL_STEPS,
    UNDECIDED,
)
from pipeclog.engine.trial import _account, _drop_departed, _keep_in_pipe, _top, export_disks


@jit
def contact_capacity(n):
    """Room for contacts a trial starts with: ~6 neighbours and 2 obstacles a sphere at rest."""
    return 12 * n + 16


@jit
def speed(Vel, i):
    """Body i's speed (m/s): its centre's (the module's docstring says why not R |w| too)."""
    return np.sqrt(Vel[i, 0] ** 2 + Vel[i, 1] ** 2 + Vel[i, 2] ** 2)


@jit
def max_speed(order, nalive, Vel, Om, rad):
    """The largest speed (m/s) of the bodies in the pipe."""
    vmax = 0.0
    for a in range(nalive):
        vmax = max(vmax, speed(Vel, order[a]))
    return vmax


@jit
def new_state(X0, rad, im, iI):
    """S for bodies at X0[n, 3] (m) at rest."""
    n = X0.shape[0]
    return (X0.copy(), np.zeros((n, 3)), np.zeros((n, 3)), rad, im, iI, np.empty((n, 3)),
            np.empty((n, 3)))


@jit
def run_steps(S, W, order, nalive, has_base, p, shape, zc, steps, counts):
    """``steps`` steps of a scene as it stands (no protocol): for the tests and the bench.
    Adds sweeps, contact visits and single-contact solves to counts[0:3]; returns W."""
    for _ in range(steps):
        W, m, it, solves, err, pen = advance(S, W, order, nalive, has_base, p, shape, zc)
        counts[0] += it
        counts[1] += it * m
        counts[2] += solves
    return W


@jit
def _residual(m, W, S, p):
    return complementarity_residual(m, W[0], W[1], W[2], W[3], S[1], S[2], S[3], p.dt, p.g)


@jit
def _settle(S, W, order, nalive, pd, shape, zc, stats):
    """Deposition steps on the plate until at rest or pd.max_settle_steps. Returns
    (W, contacts, steps, at rest)."""
    m = 0
    steps = 0
    while steps < pd.max_settle_steps:
        W, m, it, solves, err, pen = advance(S, W, order, nalive, True, pd, shape, zc)
        steps += 1
        _account(stats, CAP_HITS_SETTLE, m, it, solves, err, pen, pd.max_iter)
        stats[MAX_COMPL] = max(stats[MAX_COMPL], _residual(m, W, S, pd))
        if max_speed(order, nalive, S[1], S[2], S[3]) < pd.settle_speed:
            return W, m, steps, True
    return W, m, steps, False


@jit
def _export(m, W, h, out):
    ci, cj, C, R = W[0], W[1], W[2], W[3]
    k_out = 0
    for k in range(m):
        if k_out >= out.shape[0]:
            break
        out[k_out, 0] = ci[k]
        out[k_out, 1] = cj[k]
        out[k_out, 2] = C[k, 0]
        out[k_out, 3] = C[k, 1]
        out[k_out, 4] = C[k, 2]
        out[k_out, 5] = R[k, 0] / h
        out[k_out, 6] = np.sqrt(R[k, 1] ** 2 + R[k, 2] ** 2) / h
        k_out += 1
    return k_out


@jit
def run_trial(X0, rad, im, iI, pd, p, shape, zc, stats, disk, cont, cont_rel):
    """One trial of the protocol from centres X0[n, 3] (m), radii rad[n] (m) and the inverse
    masses and inertias im[n], iI[n] (spheres: state.sphere_inverse_mass_and_inertia; the
    planar reduction passes a disk's). ``pd``, ``p``: the deposition's and the discharge's
    kernel parameters; ``shape``, ``zc``: the scene. Fills stats[NSTATS], disk[n, NSPHERE],
    cont[rows, NCONT] and cont_rel (the bed's contacts at the plate's removal; one-row
    arrays: contacts not kept)."""
    n = X0.shape[0]
    S = new_state(X0, rad, im, iI)
    X, Vel, Om = S[0], S[1], S[2]
    W = new_contacts(n, contact_capacity(n))
    alive = np.ones(n, np.bool_)
    order = np.argsort(X[:, 1])
    nalive = n
    last_fast = np.zeros(n)
    stats[:] = 0.0
    W, m, settle, settled = _settle(S, W, order, nalive, pd, shape, zc, stats)
    stats[SETTLE_STEPS] = settle
    stats[RELEASE_SPEED] = max_speed(order, nalive, Vel, Om, rad)
    stats[SETTLED] = 1.0 if settled else 0.0
    stats[H_P_I] = _top(order, nalive, X[:, 1], rad)
    for i in range(n):
        disk[i, DXREL] = X[i, 0]
        disk[i, DYREL] = X[i, 1]
        disk[i, DZREL] = X[i, 2]
    if cont_rel.shape[0] > 1:
        if _export(m, W, pd.dt, cont_rel) < m:
            stats[OVERFLOW] = 1.0
        for k in range(m, cont_rel.shape[0]):
            cont_rel[k, 0] = -9.0  # no row: past the bed's contacts
    ws_cnt, ws_p = W[5], W[7]
    if p.cold_start:
        ws_cnt[:] = 0
    elif pd.dt != p.dt:
        ws_p *= p.dt / pd.dt  # the same forces at the discharge's step (impulse = force x dt)

    outcome = UNDECIDED
    ds = 0
    it = 0
    t_clog = np.nan
    while True:
        if nalive == 0:
            outcome = FLOWED
            break
        if ds >= p.max_discharge_steps:
            break
        W, m, it, solves, err, pen = advance(S, W, order, nalive, False, p, shape, zc)
        ds += 1
        _account(stats, CAP_HITS, m, it, solves, err, pen, p.max_iter)
        stats[MAX_RES_DISCHARGE] = max(stats[MAX_RES_DISCHARGE], err)
        compl = _residual(m, W, S, p)
        stats[MAX_COMPL] = max(stats[MAX_COMPL], compl)
        stats[MAX_COMPL_DISCHARGE] = max(stats[MAX_COMPL_DISCHARGE], compl)
        k = _keep_in_pipe(order, nalive, X[:, 1], rad, alive)
        if k < nalive:
            nalive = k
            m = _drop_departed(m, W[0], W[1], W[2], W[3], alive)
        vmax = 0.0
        for a in range(nalive):
            i = order[a]
            v = speed(Vel, i)
            if v > p.flow_speed:
                last_fast[i] = ds * p.dt
            vmax = max(vmax, v)
        if nalive > 0 and vmax < p.stop_speed:
            outcome = CLOGGED
            t_clog = ds * p.dt
            break
    stats[FINAL_CONVERGED] = 1.0 if it < p.max_iter else 0.0
    stats[OUTCOME] = outcome
    stats[DISCHARGE_STEPS] = ds
    stats[T_END] = ds * p.dt
    stats[T_CLOG] = t_clog
    stats[REMAINING] = nalive
    stats[H_P_F] = _top(order, nalive, X[:, 1], rad)
    stats[MAX_SPEED_END] = max_speed(order, nalive, Vel, Om, rad)
    stats[ITER_MEAN] = stats[TOTAL_ITER] / max(stats[TOTAL_STEPS], 1.0)
    stats[N_CONTACTS] = _export(m, W, p.dt, cont)
    if cont.shape[0] > 1 and stats[N_CONTACTS] < m:
        stats[OVERFLOW] = 1.0
    export_disks(X[:, 0], X[:, 1], alive, last_fast, disk)
    for i in range(n):
        disk[i, DZ] = X[i, 2]


@pjit
def run_batch(X0, RAD, RHO, pd, p, shape, zc, stats, disks, conts, conts_rel, keep):
    """Independent trials of spheres in parallel (X0[T, n, 3] (m), RAD[T, n] (m), RHO[T, n]
    (kg/m^3)); ``keep``: write trial t's record into disks[t], conts[t], conts_rel[t] (rows
    past the bed's contacts have candidate -9), else they may have length 1."""
    T, n = RAD.shape
    for t in prange(T):
        if keep:
            d_out = disks[t]
            c_out = conts[t]
            r_out = conts_rel[t]
        else:
            d_out = np.empty((n, NSPHERE))
            c_out = np.empty((1, NCONT))
            r_out = np.empty((1, NCONT))
        im, iI = sphere_inverse_mass_and_inertia(RAD[t], RHO[t])
        run_trial(X0[t], RAD[t], im, iI, pd, p, shape, zc, stats[t], d_out, c_out, r_out)
