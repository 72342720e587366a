"""The step's contact problem by nonlinear Gauss-Seidel (engine setting ``solver: nlgs``, the
default; the contact dynamics method of LMGC90, as used by Zhou et al.), and the benchmark's
bare sweeps.

A sweep visits the contacts one at a time and solves each exactly (local.solve_contact), the
others' impulses held, on the packed rows (V[n + 3, 8], Q[m, 8]: state.py); the body rows are
kept equal to V_free + M^-1 H r throughout, so each contact reads its local velocity directly.
Sweeps repeat until a stopping test (STOP_*) is met or ``max_iter``; contacts are visited in
the order of the setting ``order`` (local.ORDER_*). Impulses in N s, velocities in m/s.
"""

import numpy as np

from pipeclog._numba import jit, jit_inline
from pipeclog.engine.local import (
    ORDER_DETECTION,
    ORDER_SHUFFLED,
    ORDER_SYMMETRIC,
    apply_impulse,
    pack,
    packed_residual_sums,
    relative_residual,
    solve_contact,
    unpack,
    update_contact,
)

STOP_QUAD_DV = 0  # LMGC90's QuadDV alone
STOP_QUAD = 1  # LMGC90's whole 'Quad' test: QuadDV, QuadDVR and |MeanDVoR|
STOP_RESIDUAL = 2  # the step's complementarity residual (complementarity_residual's measure)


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
    unpack(V, Q, perm, m, order, nalive, vx, vy, w, R)
    return it, solves, err, rng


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
