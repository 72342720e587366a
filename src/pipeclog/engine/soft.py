"""A second contact model: soft disks (discrete element method, spring-dashpot contacts with
Cundall-Strack friction), in the same pipe as the rigid engine (step.py).

Bodies as in state.py: centre ``x[n], y[n]`` (m), velocity ``vx[n], vy[n]`` (m/s), angular
velocity ``w[n]`` (rad/s, counter-clockwise), radius ``rad[n]`` (m), mass ``mass[n]`` (kg) and
moment of inertia ``inertia[n]`` (kg m^2) of a disk of unit thickness (1 m, as LMGC90's 2D
disks), so forces are per metre of thickness (N/m) and stiffnesses N/m per metre (N/m^2).
Obstacles as in state.py: the walls x = 0 and x = D from y = 0 to y = H as zero-thickness
segments (a disk below a wall's lower end meets its corner), and, while present, the base
plate y = base_y.

Contact law, for a contact with overlap delta > 0 and unit normal n from the other body to
the disk (relative velocity of the disk's contact point: normal v_n, > 0 separating, and
tangential v_t along t = (-n_y, n_x)):

    F_n = k_n delta - c_n v_n,     c_n = 2 zeta sqrt(m_eff k_n),
    zeta = -ln e / sqrt(pi^2 + ln^2 e)   (a linear spring-dashpot: restitution e exactly,
                                          contact time t_c = pi / (omega_0 sqrt(1 - zeta^2)),
                                          omega_0 = sqrt(k_n / m_eff))
    xi  += v_t dt,   F_t = -k_t xi - c_t v_t,   |F_t| <= mu F_n  (Cundall-Strack: at the
          Coulomb limit the spring is reset to xi = -(F_t) / k_t so it holds exactly mu F_n),
    c_t = 2 zeta sqrt(m_eff k_t).

F_n is not clipped at zero: near the end of a collision the dashpot may pull (a small
tensile force), which keeps e exact; the contact ends when the overlap does. The linear law is
chosen over a 2D Hertz law (whose force-overlap relation has no closed form for disks) so
that the stiffness is one number with a known contact time.

Time stepping: symplectic Euler (v += a dt, then x += v dt), with dt a fraction of t_c
(``soft_time_step``). Contact history (the tangential spring xi) is kept per contact in
``hist_j[n, SLOTS]`` (partner: a disk index, or WALL_LEFT, WALL_RIGHT, BASE) and
``hist_xi[n, SLOTS]`` (m), stored on the lower-index disk of a pair.
"""

import math

import numpy as np

from pipeclog._numba import jit, pjit, prange
from pipeclog.engine.contacts import sort_by_height
from pipeclog.engine.state import (
    BASE,
    CLOGGED,
    DISCHARGE_STEPS,
    DYREL,
    FINAL_CONVERGED,
    FLOWED,
    H_P_F,
    H_P_I,
    MAX_PEN,
    MAX_SPEED_END,
    N_CONTACTS,
    NDISK,
    OUTCOME,
    OVERFLOW,
    RELEASE_SPEED,
    REMAINING,
    SETTLE_STEPS,
    SETTLED,
    T_CLOG,
    T_END,
    TOTAL_STEPS,
    UNDECIDED,
    WALL_LEFT,
    WALL_RIGHT,
)
from pipeclog.engine.trial import _keep_in_pipe, _max_speed, _top, export_disks

SLOTS = 12  # remembered contacts per disk (a disk in 2D touches at most ~8 bodies)
EMPTY = -99


def damping_ratio(e: float) -> float:
    """zeta of a linear spring-dashpot with restitution e (0 < e <= 1)."""
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution e={e!r}: allowed (0, 1]")
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le * le)


def contact_time(k_n: float, m_eff: float, e: float) -> float:
    """Duration (s) of a linear spring-dashpot collision of reduced mass m_eff (kg)."""
    z = damping_ratio(e)
    return math.pi / (math.sqrt(k_n / m_eff) * math.sqrt(1.0 - z * z))


def soft_time_step(k_n: float, m_min: float, e: float, fraction: float = 1.0 / 50) -> float:
    """dt (s): ``fraction`` of the shortest contact time (two of the lightest disks)."""
    return fraction * contact_time(k_n, 0.5 * m_min, e)


@jit
def _slot(hist_j, i, j):
    """Index of i's history slot for partner j, or -1."""
    for s in range(hist_j.shape[1]):
        if hist_j[i, s] == j:
            return s
    return -1


@jit
def _contact_force(i, j, nx, ny, delta, vxr, vyr, m_eff, Ri, Rj, wi, wj, k_n, k_t, zeta, mu,
                   dt, hist_j, hist_xi, seen):
    """Normal and tangential force (N/m) on disk i of its contact with j; updates the
    tangential spring of that contact."""
    tx, ty = -ny, nx
    vn = vxr * nx + vyr * ny
    vt = vxr * tx + vyr * ty - wi * Ri - wj * Rj
    c_n = 2.0 * zeta * math.sqrt(m_eff * k_n)
    c_t = 2.0 * zeta * math.sqrt(m_eff * k_t)
    fn = k_n * delta - c_n * vn
    s = _slot(hist_j, i, j)
    if s < 0:  # a new contact: a free slot, its spring at rest
        s = _slot(hist_j, i, EMPTY)
        if s < 0:
            return fn, 0.0, True  # no slot left: reported as an overflow
        hist_j[i, s] = j
        hist_xi[i, s] = 0.0
    seen[i, s] = True
    xi = hist_xi[i, s] + vt * dt
    ft = -k_t * xi - c_t * vt
    limit = mu * max(fn, 0.0)
    if abs(ft) > limit:
        ft = math.copysign(limit, ft)
        xi = -ft / k_t  # the spring stretched just to the Coulomb limit
    hist_xi[i, s] = xi
    return fn, ft, False


@jit
def _record(cont, k, i, j, nx, ny, fn, ft):
    cont[k, 0] = i
    cont[k, 1] = j
    cont[k, 2] = nx
    cont[k, 3] = ny
    cont[k, 4] = fn
    cont[k, 5] = -ft  # the rigid engine's tangent is -t


@jit
def _wall_point(px, y, H):
    """Closest point of the wall segment x = px, 0 <= y <= H to height y."""
    return px, min(max(y, 0.0), H)


@jit
def forces(x, y, vx, vy, w, rad, mass, alive, order, nalive, D, H, has_base, base_y, k_n,
           k_t, e_zeta, mu_p, mu_w, mu_b, dt, hist_j, hist_xi, fx, fy, tq, g, cont):
    """Contact and gravity forces fx, fy (N/m) and torques tq (N m/m) at the current state;
    returns (contacts, largest overlap in m, overflow). With ``cont`` of at least one row,
    the contacts are also written there as rows (candidate, antagonist, n_x, n_y, f_n, f_t)
    in the rigid engine's convention (candidate the lower index, n from the antagonist to
    it, f_t along t = (n_y, -n_x))."""
    n = x.shape[0]
    seen = np.zeros(hist_j.shape, np.bool_)
    for a in range(nalive):
        i = order[a]
        fx[i] = 0.0
        fy[i] = -mass[i] * g
        tq[i] = 0.0
    contacts = 0
    pen = 0.0
    overflow = False
    rmax = 0.0
    for a in range(nalive):
        rmax = max(rmax, rad[order[a]])
    for a in range(nalive):
        i = order[a]
        # disk-disk: order is sorted by height, so partners lie within 2 rmax above
        for b in range(a + 1, nalive):
            j = order[b]
            if y[j] - y[i] > 2.0 * rmax:
                break
            dx, dy = x[i] - x[j], y[i] - y[j]
            dist = math.sqrt(dx * dx + dy * dy)
            delta = rad[i] + rad[j] - dist
            if delta <= 0.0 or dist == 0.0:
                continue
            lo, hi = (i, j) if i < j else (j, i)
            nx, ny = dx / dist, dy / dist  # from j to i
            if lo != i:
                nx, ny = -nx, -ny  # from hi to lo: the force acts on lo
            vxr = vx[lo] - vx[hi]
            vyr = vy[lo] - vy[hi]
            m_eff = mass[lo] * mass[hi] / (mass[lo] + mass[hi])
            fn, ft, of = _contact_force(lo, hi, nx, ny, delta, vxr, vyr, m_eff, rad[lo],
                                        rad[hi], w[lo], w[hi], k_n, k_t, e_zeta, mu_p, dt,
                                        hist_j, hist_xi, seen)
            overflow |= of
            Fx, Fy = fn * nx - ft * ny, fn * ny + ft * nx
            fx[lo] += Fx
            fy[lo] += Fy
            fx[hi] -= Fx
            fy[hi] -= Fy
            tq[lo] -= rad[lo] * ft
            tq[hi] -= rad[hi] * ft
            if contacts < cont.shape[0]:
                _record(cont, contacts, lo, hi, nx, ny, fn, ft)
            contacts += 1
            pen = max(pen, delta)
        # obstacles: the two walls (segments) and the plate
        for kind in range(3):
            if kind == 0:
                px, py = _wall_point(0.0, y[i], H)
                mu, j = mu_w, WALL_LEFT
            elif kind == 1:
                px, py = _wall_point(D, y[i], H)
                mu, j = mu_w, WALL_RIGHT
            else:
                if not has_base or x[i] < 0.0 or x[i] > D:
                    continue
                px, py = x[i], base_y
                mu, j = mu_b, BASE
            dx, dy = x[i] - px, y[i] - py
            dist = math.sqrt(dx * dx + dy * dy)
            delta = rad[i] - dist
            if delta <= 0.0 or dist == 0.0:
                continue
            nx, ny = dx / dist, dy / dist
            fn, ft, of = _contact_force(i, j, nx, ny, delta, vx[i], vy[i], mass[i], rad[i],
                                        0.0, w[i], 0.0, k_n, k_t, e_zeta, mu, dt, hist_j,
                                        hist_xi, seen)
            overflow |= of
            fx[i] += fn * nx - ft * ny
            fy[i] += fn * ny + ft * nx
            tq[i] -= rad[i] * ft
            if contacts < cont.shape[0]:
                _record(cont, contacts, i, j, nx, ny, fn, ft)
            contacts += 1
            pen = max(pen, delta)
    # contacts that ended forget their spring
    for i in range(n):
        for s in range(hist_j.shape[1]):
            if hist_j[i, s] != EMPTY and not seen[i, s]:
                hist_j[i, s] = EMPTY
                hist_xi[i, s] = 0.0
    return contacts, pen, overflow


@jit
def advance(x, y, vx, vy, w, mass, inertia, order, nalive, fx, fy, tq, dt):
    """Symplectic Euler: velocities from the forces, then positions from the new velocities."""
    for a in range(nalive):
        i = order[a]
        vx[i] += dt * fx[i] / mass[i]
        vy[i] += dt * fy[i] / mass[i]
        w[i] += dt * tq[i] / inertia[i]
        x[i] += dt * vx[i]
        y[i] += dt * vy[i]


@jit
def run_steps(x, y, vx, vy, w, rad, mass, inertia, alive, order, nalive, D, H, has_base,
              base_y, k_n, k_t, zeta, mu_p, mu_w, mu_b, dt, g, hist_j, hist_xi, steps):
    """``steps`` steps of the soft model; returns (largest overlap, overflow)."""
    n = x.shape[0]
    fx, fy, tq = np.zeros(n), np.zeros(n), np.zeros(n)
    none = np.zeros((0, 6))
    pen = 0.0
    overflow = False
    for _ in range(steps):
        sort_by_height(order, nalive, y)
        c, p, of = forces(x, y, vx, vy, w, rad, mass, alive, order, nalive, D, H, has_base,
                          base_y, k_n, k_t, zeta, mu_p, mu_w, mu_b, dt, hist_j, hist_xi, fx,
                          fy, tq, g, none)
        pen = max(pen, p)
        overflow |= of
        advance(x, y, vx, vy, w, mass, inertia, order, nalive, fx, fy, tq, dt)
    return pen, overflow


def new_history(n: int):
    """Empty contact history arrays (hist_j, hist_xi) for n disks."""
    return np.full((n, SLOTS), EMPTY, np.int64), np.zeros((n, SLOTS))


@jit
def _step(x, y, vx, vy, w, rad, mass, inertia, alive, order, nalive, D, H, has_base, k_n, k_t,
          zeta, mu_p, mu_w, dt, g, hist_j, hist_xi, fx, fy, tq, none):
    """One step: forces at the current state, then symplectic Euler; (overlap, overflow)."""
    sort_by_height(order, nalive, y)
    _, pen, of = forces(x, y, vx, vy, w, rad, mass, alive, order, nalive, D, H, has_base, 0.0,
                        k_n, k_t, zeta, mu_p, mu_w, mu_w, dt, hist_j, hist_xi, fx, fy, tq, g,
                        none)
    advance(x, y, vx, vy, w, mass, inertia, order, nalive, fx, fy, tq, dt)
    return pen, of


@jit
def run_soft_trial(x, y, rad, rho, has_base, D, H, k_n, k_t, zeta, mu_p, mu_w, dt, g,
                   settle_speed, settle_steps_max, stop_speed, discharge_steps_max, flow_speed,
                   check_every, stats, disk, cont):
    """The paper's protocol (engine/trial.py) with soft contacts: deposit on the plate until
    the largest speed is below settle_speed (tested every ``check_every`` steps), remove the
    plate, discharge until every disk has left (flowed), the largest speed is below
    stop_speed (clogged) or the step cap (undecided). Fills the rigid engine's ``stats``
    entries that apply (the rest stay 0), ``disk[n, NDISK]`` and ``cont[cap, 6]`` (final
    contacts and forces, N/m), in place. x and y are overwritten."""
    n = x.shape[0]
    vx, vy, w = np.zeros(n), np.zeros(n), np.zeros(n)
    mass = rho * math.pi * rad * rad
    inertia = 0.5 * mass * rad * rad
    alive = np.ones(n, np.bool_)
    order = np.argsort(y)
    nalive = n
    hist_j = np.full((n, SLOTS), EMPTY, np.int64)
    hist_xi = np.zeros((n, SLOTS))
    fx, fy, tq = np.zeros(n), np.zeros(n), np.zeros(n)
    none = np.zeros((0, 6))
    last_fast = np.zeros(n)
    stats[:] = 0.0
    pen = 0.0
    overflow = False
    # ---- deposition on the plate
    settle = 0
    settled = not has_base
    while has_base and settle < settle_steps_max:
        pk, of = _step(x, y, vx, vy, w, rad, mass, inertia, alive, order, nalive, D, H, True,
                       k_n, k_t, zeta, mu_p, mu_w, dt, g, hist_j, hist_xi, fx, fy, tq, none)
        pen = max(pen, pk)
        overflow |= of
        settle += 1
        if settle % check_every == 0 and _max_speed(order, nalive, vx, vy, w, rad) < settle_speed:
            settled = True
            break
    stats[SETTLE_STEPS] = settle
    stats[SETTLED] = 1.0 if settled else 0.0
    stats[RELEASE_SPEED] = _max_speed(order, nalive, vx, vy, w, rad)
    stats[H_P_I] = _top(order, nalive, y, rad)
    for i in range(n):
        disk[i, DYREL] = y[i]
    # ---- discharge: the plate is gone
    outcome = UNDECIDED
    t_clog = np.nan
    ds = 0
    while ds < discharge_steps_max:
        if nalive == 0:
            outcome = FLOWED
            break
        pk, of = _step(x, y, vx, vy, w, rad, mass, inertia, alive, order, nalive, D, H, False,
                       k_n, k_t, zeta, mu_p, mu_w, dt, g, hist_j, hist_xi, fx, fy, tq, none)
        pen = max(pen, pk)
        overflow |= of
        ds += 1
        nalive = _keep_in_pipe(order, nalive, y, rad, alive)
        vmax = 0.0
        for a in range(nalive):
            i = order[a]
            v = max(math.sqrt(vx[i] * vx[i] + vy[i] * vy[i]), abs(w[i]) * rad[i])
            if v > flow_speed:
                last_fast[i] = ds * dt
            vmax = max(vmax, v)
        if nalive > 0 and ds % check_every == 0 and vmax < stop_speed:
            outcome = CLOGGED
            t_clog = ds * dt
            break
    if outcome == UNDECIDED and nalive == 0:
        outcome = FLOWED
    # the final contacts and their forces
    sort_by_height(order, nalive, y)
    m, _, _ = forces(x, y, vx, vy, w, rad, mass, alive, order, nalive, D, H, False, 0.0, k_n,
                     k_t, zeta, mu_p, mu_w, mu_w, dt, hist_j, hist_xi, fx, fy, tq, g, cont)
    stats[OUTCOME] = outcome
    stats[DISCHARGE_STEPS] = ds
    stats[T_END] = ds * dt
    stats[T_CLOG] = t_clog
    stats[REMAINING] = nalive
    stats[H_P_F] = _top(order, nalive, y, rad)
    stats[MAX_PEN] = pen
    # a contact list too long for ``cont`` is an overflow only when the caller keeps the
    # contacts (a one-row ``cont`` is the batch's placeholder when it does not)
    stats[OVERFLOW] = 1.0 if overflow or (cont.shape[0] > 1 and m > cont.shape[0]) else 0.0
    stats[N_CONTACTS] = min(m, cont.shape[0])
    stats[MAX_SPEED_END] = _max_speed(order, nalive, vx, vy, w, rad)
    stats[TOTAL_STEPS] = settle + ds
    stats[FINAL_CONVERGED] = 1.0  # explicit time stepping: nothing to converge
    export_disks(x, y, alive, last_fast, disk)


@pjit
def run_soft_batch(X0, Y0, RAD, RHO, D, H, k_n, k_t, zeta, mu_p, mu_w, dt, g, settle_speed,
                   settle_max, stop_speed, discharge_max, flow_speed, check_every, stats,
                   disks, conts, keep):
    """Independent soft trials in parallel (as trial.run_batch): trial t from X0[t], Y0[t];
    ``keep``: its final disks and contacts into disks[t], conts[t]."""
    for t in prange(X0.shape[0]):
        d = disks[t] if keep else np.empty((X0.shape[1], NDISK))
        c = conts[t] if keep else np.empty((1, 6))
        run_soft_trial(X0[t].copy(), Y0[t].copy(), RAD[t], RHO[t], True, D, H, k_n, k_t,
                       zeta, mu_p, mu_w, dt, g, settle_speed, settle_max, stop_speed,
                       discharge_max, flow_speed, check_every, stats[t], d, c)
