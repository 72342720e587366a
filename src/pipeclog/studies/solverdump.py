"""A step's local contact problem, taken out of a trial: to solve it with another solver
(Siconos, tests/siconos) and compare.

The problem of one step (engine/step.py): with the free velocities V_free of the bodies and
the contacts found at the predicted configuration, find the impulses r (N s, per contact
(r_n, r_t)) with

    u = W r + q,   W = G M^-1 G^T (2m x 2m),   q = G V_free + (max(0, g_k) / h, 0)_k,
    r_k in K_k = {|r_t| <= mu_k r_n},  u~_k = (u_n + mu_k |u_t|, u_t) in K_k*,  r_k . u~_k = 0

(IQS and Coulomb in De Saxce's form, the gap term folded into q). G maps the bodies'
velocities (v_x, v_y, w per disk; obstacles have none) to each contact's local velocity in
its frame (n from the antagonist to the candidate, t = (n_y, -n_x)):
u_n = (v_i - v_j) . n, u_t = (v_i - v_j) . t + R_i w_i + R_j w_j. Rows and columns are per
contact, normal first: index 2k is contact k's normal, 2k + 1 its tangent (Siconos' fc2d
layout). W is dense: a reference check, not a solver's data structure.

``hard_steps`` runs a trial of the protocol step by step with the engine's own kernels (the
same calls as engine.trial.run_trial, so the same numbers: tested against it) and keeps the
steps whose Gauss-Seidel took the most sweeps; ``save_problem``/``load_problem`` write and
read one step as an .npz file (W, q, mu, the warm start, our solution and its sweeps).
"""

from __future__ import annotations

import heapq
from pathlib import Path

import numpy as np

from pipeclog import engine
from pipeclog.engine import contacts, local, nlgs, state, step, trial
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint, phase_params, prepare
from pipeclog.model.settings import EngineSettings


def delassus(m, ci, cj, C, rad, im, iI):
    """(W[2m, 2m], G[2m, 3n]) of contacts ci, cj (an obstacle: cj < 0) with normals C[:, 0:2],
    between disks of radius rad[n], inverse mass im[n] and inverse inertia iI[n]."""
    n = len(rad)
    G = np.zeros((2 * m, 3 * n))
    for k in range(m):
        i, j = int(ci[k]), int(cj[k])
        nx, ny = C[k, 0], C[k, 1]
        G[2 * k, 3 * i: 3 * i + 2] = (nx, ny)
        G[2 * k + 1, 3 * i: 3 * i + 3] = (ny, -nx, rad[i])
        if j >= 0:
            G[2 * k, 3 * j: 3 * j + 2] = (-nx, -ny)
            G[2 * k + 1, 3 * j: 3 * j + 3] = (-ny, nx, rad[j])
    minv = np.empty(3 * n)
    minv[0::3] = im
    minv[1::3] = im
    minv[2::3] = iI
    return (G * minv) @ G.T, G


def local_problem(m, ci, cj, C, R_warm, vx, vy, w, rad, im, iI, h):
    """The step's problem as a dict: W, q, mu (per contact) and the warm start r_warm[2m],
    from the contacts of ``predict`` and the free velocities (vx, vy, w)."""
    W, G = delassus(m, ci, cj, C, rad, im, iI)
    v = np.empty(3 * len(rad))
    v[0::3], v[1::3], v[2::3] = vx, vy, w
    q = G @ v
    q[0::2] += np.maximum(0.0, C[:m, 2]) / h
    return dict(W=W, q=q, mu=C[:m, 5].copy(), r_warm=R_warm[:m].reshape(-1).copy())


def residual(W, q, mu, r, gh=0.0):
    """The relative natural-map residual of impulses r[2m] (the measure of
    engine.local.complementarity_residual, from W and q):
    sqrt(sum |e_k|^2 / sum (|r_k|^2 + (rho_k gh)^2)), e_k = r_k - P_K(r_k - rho_k u~_k),
    rho_k = 1 / W_nn,k, gh = g h (m/s: a problem's ``gh``); 0 or 1 where the scale is 0."""
    r = np.asarray(r, float).reshape(-1, 2)
    u = (W @ r.reshape(-1) + q).reshape(-1, 2)
    rho = 1.0 / np.diag(W)[0::2]
    zn = r[:, 0] - rho * (u[:, 0] + mu * np.abs(u[:, 1]))
    zt = r[:, 1] - rho * u[:, 1]
    inside = np.abs(zt) <= mu * zn
    apex = ~inside & (mu * np.abs(zt) <= -zn)
    pn = np.where(inside, zn, np.where(apex, 0.0, (zn + mu * np.abs(zt)) / (1 + mu * mu)))
    pt = np.where(inside, zt, np.where(apex, 0.0, np.sign(zt) * mu * pn))
    e = float(np.sum((r[:, 0] - pn) ** 2 + (r[:, 1] - pt) ** 2))
    s = float(np.sum(r * r) + np.sum((rho * gh) ** 2))
    if s > 0.0:
        return float(np.sqrt(e / s))
    return 1.0 if e > 0.0 else 0.0


class _Step:
    """What a step's solve starts from (contacts, warm start, free velocities, body order),
    enough to build its problem and to solve it again with our Gauss-Seidel."""

    def __init__(self, index, phase, m, W, S, order, nalive, rng):
        ci, cj, C, R = W[:4]
        vx, vy, w = S[2:5]
        self.index, self.phase, self.m = index, phase, m
        self.ci, self.cj, self.C, self.R = ci[:m].copy(), cj[:m].copy(), C[:m].copy(), R[:m].copy()
        self.vx, self.vy, self.w = vx.copy(), vy.copy(), w.copy()
        # the generator's state as numba's uint64 (a Python int above 2^63 would be dispatched
        # to a kernel compiled for int64 and overflow)
        self.order, self.nalive, self.rng = order.copy(), nalive, np.uint64(rng)


def _solve(st, rad, im, iI, p, tol=None, max_iter=None, check_every=None, stop_test=None,
           cold=False, solver=None):
    """Our Gauss-Seidel (or the ``solver`` of core.SOLVER_*; for SOLVER_NNCG and
    SOLVER_NEWTON ``tol`` is the residual tolerance) on a recorded step from its warm start
    (from zero if ``cold``): (R, sweeps, err, Newton steps)."""
    R = np.zeros_like(st.R) if cold else st.R.copy()
    vx, vy, w = st.vx.copy(), st.vy.copy(), st.w.copy()
    q = p._replace(solver=step.SOLVER_NLGS if solver is None else solver)
    if max_iter is not None:
        q = q._replace(max_iter=max_iter)
    if check_every is not None:
        q = q._replace(check_every=check_every)
    if stop_test is not None:
        q = q._replace(stop_test=stop_test)
    if tol is not None:
        q = q._replace(residual_tol=tol) if uses_residual(q) else q._replace(tol=tol)
    it, _, err, steps, _ = step.solve_contacts(
        st.m, st.ci, st.cj, st.C, R, np.empty(st.m, np.int64), vx, vy, w, rad, im, iI,
        st.order, st.nalive, q, st.rng)
    return R, it, err, steps


def uses_residual(p) -> bool:
    """Whether kernel parameters ``p`` stop the solve on the complementarity residual (at
    residual_tol) rather than on Gauss-Seidel's 'Quad' norm (at tol)."""
    return p.solver != step.SOLVER_NLGS or p.stop_test == nlgs.STOP_RESIDUAL


def hard_steps(point: PipePoint, trial_index: int, settings: EngineSettings | None = None,
               seed: int = DEFAULT_SEED, count: int = 3, phases=("deposition", "discharge"),
               tight_tol: float | None = None, tight_max_iter: int = 200000,
               discharge_after: int = 0, nncg_tol: float | None = None,
               nncg_max_iter: int = 200000, keep_states: bool = False):
    """Run one trial of the protocol and return its ``count`` hardest steps (most sweeps) of
    the given phases as problems, hardest first: dicts with W, q, mu, r_warm, r_ours, sweeps,
    err, gh (g h, m/s, the residual's floor), residual_engine (core.complementarity_residual
    of our solution), step, phase, m; and with ``tight_tol`` r_tight, sweeps_tight, err_tight:
    our Gauss-Seidel from the same warm start run to that tolerance, and r_tight_cold,
    sweeps_tight_cold, err_tight_cold: the same from zero impulses. Also the trial's counts
    (dict: outcome, total_iterations, settle_steps, discharge_steps), to check it against
    run_trial). With ``nncg_tol``, r_nncg, sweeps_nncg, err_nncg: the nncg solver
    (engine/nncg.py) from the same warm start to that residual, tested every 10 sweeps.
    ``discharge_after``: discharge steps before this one are not kept (the plate's
    removal is the hardest discharge step of a column that clogs at once; an arch that comes
    to rest after a flow is found later). ``keep_states``: each problem also holds
    ``state`` (what its solve starts from, for ``solve_again``) and ``bodies`` (rad, im, iI)."""
    settings = settings or EngineSettings()
    X0, Y0, seeds, DIAM = prepare(point, [trial_index], seed, diameters=True)
    n = point.N
    rad = 0.5 * DIAM[0]
    rho = np.full(n, point.density)
    _, pd, pdis = phase_params(point, settings)
    im, iI = engine.inverse_mass_and_inertia(rad, rho)
    x, y = X0[0].copy(), Y0[0].copy()
    vx, vy, w = np.zeros(n), np.zeros(n), np.zeros(n)
    S = (x, y, vx, vy, w, rad, im, iI, np.empty(n), np.empty(n), np.empty(n), np.empty(n))
    cap = engine.contact_capacity(n)
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
         np.empty((n, state.WARM_SLOTS), np.int64), np.empty((n, state.WARM_SLOTS, 2)))
    ws_cnt, ws_r = W[5], W[7]
    order = np.argsort(y)
    rng = np.uint64(seeds[0])
    kept: list = []  # heap of (sweeps, -step, serial, _Step, R after, err, residual)
    total_it = 0
    serial = 0

    def one_step(nalive, has_base, index, phase):
        nonlocal rng, total_it, serial, W
        p = pd if phase == "deposition" else pdis
        while True:  # as trial.advance: more room for a step that finds more contacts
            m, _, overflow = step.predict(S, W, order, nalive, has_base, p)
            if not overflow:
                break
            W = state.grow_contacts(W, m)
        ci, cj, C, R, perm, ws_cnt, ws_j, ws_r = W
        keep = phase in phases and (phase != "discharge" or index >= discharge_after)
        st = _Step(index, phase, m, W, S, order, nalive, rng) if keep else None
        it, _, err, _, rng = step.solve_contacts(m, ci, cj, C, R, perm, vx, vy, w, rad, im,
                                                 iI, order, nalive, p, rng)
        rng = np.uint64(rng)
        compl = local.complementarity_residual(m, ci, cj, C, R, vx, vy, w, rad, p.dt, p.g)
        contacts.remember(m, ci, cj, R, order, nalive, ws_cnt, ws_j, ws_r)
        th, h = p.theta, p.dt
        live = order[:nalive]
        x[live] += h * ((1.0 - th) * S[10][live] + th * vx[live])
        y[live] += h * ((1.0 - th) * S[11][live] + th * vy[live])
        total_it += it
        if st is not None and m > 0:
            item = (it, -index, serial, st, R[:m].copy(), err, compl, p)
            serial += 1
            if len(kept) < count:
                heapq.heappush(kept, item)
            elif item[:2] > kept[0][:2]:
                heapq.heapreplace(kept, item)

    nalive = n
    settle = 0
    while settle < pd.max_settle_steps:
        one_step(nalive, True, settle, "deposition")
        settle += 1
        if trial._max_speed(order, nalive, vx, vy, w, rad) < pd.settle_speed:
            break
    p = pdis
    if p.cold_start:
        ws_cnt[:] = 0
    elif pd.dt != p.dt:
        engine.rescale_warm_start(ws_cnt, ws_r, p.dt / pd.dt)
    alive = np.ones(n, bool)
    outcome = trial.UNDECIDED
    ds = 0
    while True:
        if nalive == 0:
            outcome = trial.FLOWED
            break
        if ds >= p.max_discharge_steps:
            break
        one_step(nalive, False, ds, "discharge")
        ds += 1
        live = order[:nalive]
        gone = y[live] + rad[live] < 0.0
        if gone.any():
            alive[live[gone]] = False
            order[: nalive - int(gone.sum())] = live[~gone]
            nalive -= int(gone.sum())
        live = order[:nalive]
        v = np.maximum(np.sqrt(vx[live] * vx[live] + vy[live] * vy[live]),
                       np.abs(w[live]) * rad[live])
        if nalive > 0 and v.max() < p.stop_speed:
            outcome = trial.CLOGGED
            break

    problems = []
    for it, _, _, st, r_ours, err, compl, p in sorted(kept, key=lambda t: (-t[0], -t[1])):
        prob = local_problem(st.m, st.ci, st.cj, st.C, st.R, st.vx, st.vy, st.w, rad, im, iI,
                             p.dt)
        prob.update(r_ours=r_ours.reshape(-1), sweeps=it, err=err, residual_engine=compl,
                    gh=p.g * p.dt, step=st.index,
                    phase=st.phase, m=st.m, tol=p.tol, stop_test=settings.stop_test)
        if tight_tol is not None:
            R2, it2, err2, _ = _solve(st, rad, im, iI, p, tol=tight_tol, max_iter=tight_max_iter)
            R3, it3, err3, _ = _solve(st, rad, im, iI, p, tol=tight_tol, max_iter=tight_max_iter,
                                   cold=True)
            prob.update(r_tight=R2.reshape(-1), sweeps_tight=it2, err_tight=err2,
                        r_tight_cold=R3.reshape(-1), sweeps_tight_cold=it3,
                        err_tight_cold=err3, tight_tol=tight_tol)
        if nncg_tol is not None:
            R4, it4, err4, _ = _solve(st, rad, im, iI, p, tol=nncg_tol, max_iter=nncg_max_iter,
                                   check_every=10, solver=step.SOLVER_NNCG)
            prob.update(r_nncg=R4.reshape(-1), sweeps_nncg=it4, err_nncg=err4,
                        nncg_tol=nncg_tol)
        if keep_states:
            prob.update(state=st, bodies=(rad, im, iI))
        problems.append(prob)
    counts = dict(outcome=outcome, total_iterations=total_it, settle_steps=settle,
                  discharge_steps=ds)
    return problems, counts


def solve_again(prob: dict, p):
    """Solve a problem kept with ``hard_steps(..., keep_states=True)`` from its warm start
    with the solver settings of kernel parameters ``p`` (its solver, tol or residual_tol,
    max_iter, check_every, order, stop_test; the step's own dt): (r[2m], sweeps)."""
    rad, im, iI = prob["bodies"]
    st = prob["state"]
    R, it, _, _ = _solve(st, rad, im, iI, p, solver=p.solver)
    return R.reshape(-1), it


def save_problem(path, prob: dict) -> Path:
    """Write one step's problem (a dict of ``hard_steps``) as an .npz file."""
    path = Path(path)
    np.savez(path, **{k: np.asarray(v) for k, v in prob.items()})
    return path


def load_problem(path) -> dict:
    with np.load(path, allow_pickle=False) as z:
        return {k: (z[k].item() if z[k].ndim == 0 else z[k]) for k in z.files}


def dump_hard_steps(folder, point: PipePoint, trial_index: int,
                    settings: EngineSettings | None = None, seed: int = DEFAULT_SEED,
                    count: int = 3, phases=("deposition", "discharge"),
                    tight_tol: float | None = 1e-10, discharge_after: int = 0) -> list[Path]:
    """Write the ``count`` hardest steps of a trial to folder/step-<phase>-<step>.npz."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    problems, _ = hard_steps(point, trial_index, settings, seed, count, phases, tight_tol,
                             discharge_after=discharge_after)
    return [save_problem(folder / f"step-{p['phase']}-{p['step']}.npz", p) for p in problems]


__all__ = ["delassus", "dump_hard_steps", "hard_steps", "load_problem", "local_problem",
           "residual", "save_problem"]
