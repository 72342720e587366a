"""The bench's workloads: timed trials, solvers side by side, the solver on one step.

Each function runs its workload in this process on one core (unless said) and returns plain
numbers: seconds (core-seconds where one core: CPU time is steadier than wall time on a
shared machine), steps per second, contacts per step, sweeps per step, nanoseconds per
contact update or visit (module pipeclog.studies.bench), shares in [0, 1].
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from pipeclog import engine
from pipeclog.engine import local, nlgs, step
from pipeclog.engine.state import WARM_SLOTS
from pipeclog.model.protocol import PipePoint, pipe_height, prepare, run_trials
from pipeclog.model.settings import EngineSettings


def _rates(total, steps, sweeps, visits, solves) -> dict:
    """The throughput figures of ``total`` core-seconds spent on ``steps`` steps, ``sweeps``
    Gauss-Seidel sweeps, ``visits`` contact visits and ``solves`` single-contact solves."""
    return dict(
        steps_per_second=steps / total,
        contacts_per_step=visits / max(sweeps, 1),
        iterations_per_step=sweeps / steps,
        ns_per_contact_update=total / max(solves, 1) * 1e9,
        ns_per_contact_visit=total / max(visits, 1) * 1e9,
        solved_share=solves / max(visits, 1),
    )


def peak_memory_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def time_trials(point, trials, settings, threads=1):
    """Run trials one by one on `threads` cores; per-trial seconds and summed stats."""
    per = []
    stats = []
    for t in trials:
        c0 = time.process_time()
        res = run_trials(point, [int(t)], settings, threads=threads)
        # core-seconds: on a shared machine CPU time is steadier than wall time
        per.append(time.process_time() - c0 if threads == 1 else res.wall_seconds)
        stats.append(res.stats[0])
    stats = np.array(stats)
    col = {n: stats[:, k] for k, n in enumerate(engine.STAT_NAMES)}
    steps = col["total_steps"].sum()
    sweeps = col["total_iterations"].sum()
    visits = col["contact_updates"].sum()
    solves = col["contact_solves"].sum()
    total = float(np.sum(per))
    # the counted profile: shares of the steps and of the contact visits by phase and by the
    # sweeps a step took
    profile = {}
    for kind in ("steps", "visits"):
        whole = sum(col[f"{kind}_{ph}_sweeps_{b}"].sum() for ph in engine.PROFILE_PHASES
                    for b in engine.PROFILE_BINS)
        for ph in engine.PROFILE_PHASES:
            profile[f"{kind}_{ph}"] = {
                b: col[f"{kind}_{ph}_sweeps_{b}"].sum() / max(whole, 1)
                for b in engine.PROFILE_BINS}
    settle = sum(col[f"visits_deposition_sweeps_{b}"].sum() for b in engine.PROFILE_BINS)
    return dict(
        seconds_per_trial=statistics.median(per),
        seconds_per_trial_max=max(per),
        **_rates(total, steps, sweeps, visits, solves),
        deposition_share=settle / max(visits, 1),
        profile=profile,
        trials=len(per),
        clogged=int((col["outcome"] == 1).sum()),
        # the worst step's complementarity residual (relative to the impulse scale) and the
        # steps that hit the sweep cap, over the trials
        max_complementarity=float(col["max_complementarity"].max()),
        cap_hits=int((col["cap_hits"] + col["cap_hits_settle"]).sum()),
    )


# the contact solvers compared side by side: name -> engine settings over the preset's
SOLVER_VARIANTS = {
    "nlgs": {"solver": "nlgs"},
    # the same without the 'Quad' test's floor (quad_floor = 0: the paper preset before it;
    # BENCHMARKS.md, "The 'Quad' test's floor")
    "nlgs-bare": {"solver": "nlgs", "quad_floor": 0.0},
    "nncg": {"solver": "nncg"},
    # nncg with its stop for stalled steps (engine/nncg.py; BENCHMARKS.md, "A stop for
    # stalled steps")
    "nncg+stall": {"solver": "nncg", "stall_sweeps": 500},
    # nncg's sweeps handed over to the proximal Newton method (engine/newton.py; BENCHMARKS.md,
    # "A proximal Newton hand-over"), to the same residual_tol as nncg
    "newton": {"solver": "newton"},
}
SOFT_STIFFNESSES = (1.0e7, 1.0e8)  # N/m^2, the ends of the contact-model study's range


def time_soft(point, trials, stiffnesses=SOFT_STIFFNESSES, rigid=None):
    """The soft contact model (pipeclog.model.soft: spring-dashpot, explicit steps at a
    fraction of the contact time) on the same trials, one by one on one core, at each
    stiffness: median core-seconds per trial, steps per trial, and its ratio to the rigid
    model's (``rigid``: the rigid engine's seconds per trial on these trials, if given)."""
    from pipeclog.model.soft import SoftSettings, run_soft_trials

    run_soft_trials(PipePoint(0.01, 2.6, 0.4, 4), 1, SoftSettings(), threads=1)  # compile
    out = {}
    for k in stiffnesses:
        s = SoftSettings(stiffness=k)
        per, steps = [], []
        for t in trials:
            c0 = time.process_time()
            res = run_soft_trials(point, [int(t)], s, threads=1)
            per.append(time.process_time() - c0)
            steps.append(float(res.stat("settle_steps")[0] + res.stat("discharge_steps")[0]))
        sec = statistics.median(per)
        out[f"{k:.0e}"] = dict(stiffness=k, seconds_per_trial=sec,
                               dt=s.time_step(point.density * np.pi * (0.5 * point.d) ** 2),
                               steps_per_trial=statistics.median(steps), trials=len(per),
                               ratio_to_rigid=sec / rigid if rigid else None)
    return out


def compare_solvers(point, trials, settings, solvers=tuple(SOLVER_VARIANTS)):
    """The same trials (same seeds) with each contact solver of SOLVER_VARIANTS, side by
    side: {name: time_trials(...)} with the settings' other values."""
    return {name: time_trials(point, trials, settings.replace(**SOLVER_VARIANTS[name]))
            for name in solvers}


# the solvers on the recorded hard steps: name -> engine settings over the preset's (the
# converged ones to HARD_STEP_TOL)
HARD_STEP_TOL = 1e-8
HARD_STEP_SOLVERS = {
    "nlgs": {},
    "nncg": {"solver": "nncg", "residual_tol": HARD_STEP_TOL},
    "newton": {"solver": "newton", "residual_tol": HARD_STEP_TOL},
    # the hand-over after the exact-skipping Gauss-Seidel's sweeps, tested on the residual
    # (engine setting newton_sweeps: nlgs; whole trials: BENCHMARKS.md, "Gauss-Seidel's
    # sweeps before the hand-over")
    "newton-gs": {"solver": "newton", "newton_sweeps": "nlgs", "residual_tol": HARD_STEP_TOL},
}


def hard_step_solvers(point, trial, settings, count=3, repeats=3):
    """The ``count`` hardest steps (most sweeps of the preset's solver) of each phase of one
    trial, each solved again from its warm start by every solver of HARD_STEP_SOLVERS: per
    step and solver, its sweeps and Newton steps, the complementarity residual reached and
    the seconds of one solve (median of ``repeats``, one core)."""
    from pipeclog.model.protocol import phase_params
    from pipeclog.studies import solverdump

    out = []
    for phase in ("deposition", "discharge"):
        probs, _ = solverdump.hard_steps(point, trial, settings, count=count, phases=(phase,),
                                         keep_states=True)
        for pr in probs:
            row = dict(phase=phase, step=int(pr["step"]), contacts=int(pr["m"]), by={})
            rad, im, iI = pr["bodies"]
            for name, over in HARD_STEP_SOLVERS.items():
                _, pd, pdis = phase_params(point, settings.replace(**over))
                p = pd if phase == "deposition" else pdis
                times = []
                for _ in range(repeats):
                    t0 = time.process_time()
                    R, it, _, steps = solverdump._solve(pr["state"], rad, im, iI, p,
                                                        solver=p.solver)
                    times.append(time.process_time() - t0)
                res = solverdump.residual(pr["W"], pr["q"], pr["mu"], R.reshape(-1), pr["gh"])
                row["by"][name] = dict(sweeps=int(it), newton_steps=int(steps), residual=res,
                                       seconds=statistics.median(times))
            out.append(row)
    return out


def settled_column(N=200, D_over_d=2.6, settings=None):
    """A column of N disks settled on its plate: (S, W, order, kernel params, rng)."""
    s = settings or EngineSettings()
    point = PipePoint(0.01, D_over_d, 0.4, N)
    X0, Y0, seeds = prepare(point, [0])
    n = N
    x, y = X0[0].copy(), Y0[0].copy()
    vx, vy, w = np.zeros(n), np.zeros(n), np.zeros(n)
    rad = np.full(n, 0.005)
    m = 7800.0 * np.pi * rad**2
    im, iI = 1 / m, 2 / (m * rad**2)
    S = (x, y, vx, vy, w, rad, im, iI, *(np.empty(n) for _ in range(4)))
    cap = engine.contact_capacity(n)
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
         np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
    p = s.kernel(point.D, pipe_height(point), 0.4, 0.4)
    order = np.argsort(y)
    rng = np.uint64(seeds[0])
    for _ in range(s.max_settle_steps):
        W, _, _, _, _, _, rng = engine.advance(S, W, order, n, True, p, np.uint64(rng))
        if max(np.hypot(vx, vy).max(), (np.abs(w) * rad).max()) < s.settle_speed:
            break
    return S, W, order, p, np.uint64(rng)


def static_column(N=200, D_over_d=2.6, steps=200, settings=None):
    """Time `steps` more steps of a settled column, as the engine runs them."""
    S, W, order, p, rng = settled_column(N, D_over_d, settings)
    counts = np.zeros(3, np.int64)
    engine.run_steps(S, W, order, N, True, p, rng, 1, counts)  # compile outside the timing
    counts[:] = 0
    t0 = time.process_time()
    engine.run_steps(S, W, order, N, True, p, rng, steps, counts)
    total = time.process_time() - t0
    sweeps, visits, solves = (int(c) for c in counts)
    return dict(
        seconds_per_trial=float("nan"),
        **_rates(total, steps, sweeps, visits, solves),
        trials=0,
    )


def solver_floor(N=200, D_over_d=2.6, sweeps=50, repeats=40, samples=5, settings=None):
    """Nanoseconds per single-contact solve inside a sweep, on the contacts of one step of a
    settled column (median of `samples` timings of `repeats` solves of `sweeps` sweeps):
    ``solver`` (the Gauss-Seidel of the engine, every contact solved), ``solver_skipping``
    (unchanged contacts skipped: per visit, with the share solved) and ``floor`` (the same
    single-contact solves and velocity updates with none of the solver's bookkeeping).
    The same step solved again and again is a best case (its branch pattern repeats, its
    rows stay in cache): in a run, where every step differs, a visit costs more (see the
    workloads' ns per visit)."""
    S, W, order, p, rng = settled_column(N, D_over_d, settings)
    engine.run_steps(S, W, order, N, True, p, rng, 2000, np.zeros(3, np.int64))  # at rest
    x, y, vx, vy, w, rad, im, iI = S[:8]
    ci, cj, C, R, perm = W[:5]
    m, _, _ = step.predict(S, W, order, N, True, p)
    args = (m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, N, p.dt, sweeps)
    V, Q, IJ = local.pack(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, N, p.dt,
                          local.ORDER_DETECTION)

    def timed(f):
        f(1)  # compile or load outside the timing
        out = []
        for _ in range(samples):
            t0 = time.perf_counter()
            res = f(repeats)
            out.append((time.perf_counter() - t0, res))
        return statistics.median(t for t, _ in out), out[0][1]

    t_solver, (visits, _) = timed(lambda r: nlgs.solver_sweeps(*args, 0, r))
    t_skip, (visits_skip, solves_skip) = timed(lambda r: nlgs.solver_sweeps(*args, 1, r))
    t_floor, _ = timed(lambda r: nlgs.bare_sweeps(V, Q, IJ, sweeps, r))
    return dict(
        contacts=m,
        solver_ns=t_solver / visits * 1e9,
        solver_skipping_ns_per_visit=t_skip / visits_skip * 1e9,
        solver_skipping_solved_share=solves_skip / visits_skip,
        floor_ns=t_floor / (repeats * sweeps * m) * 1e9,
    )


def parallel_efficiency(point, settings, trials_per_core=6):
    cores = numba.config.NUMBA_NUM_THREADS
    trials = np.arange(1000, 1000 + trials_per_core * cores)
    one = run_trials(point, trials, settings, threads=1).wall_seconds
    allc = run_trials(point, trials, settings, threads=cores).wall_seconds
    speedup = one / allc
    return dict(cores=cores, speedup=speedup, efficiency=speedup / cores)


def job_overhead(samples=3):
    """Core-seconds of one simulation job of the workflow besides its trials: a
    ``simulate-chunk`` process of one trial of N = 10 (interpreter, imports, loading the
    compiled kernels, observables, writing the chunk file); median of `samples` after a
    warm-up."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "pipeclog.cli.workflow", "simulate-chunk", "--d", "0.01",
               "--D-over-d", "2.6", "--mu", "0.4", "--N", "10", "--trials", "0:1",
               "--accuracy", "fast", "--observables", "core", "arch", "bulk", "--threads", "1",
               "--output", str(Path(tmp) / "chunk.nc")]
        env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
        out = []
        for k in range(samples + 1):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(cmd, check=True, capture_output=True, env=env)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            if k:  # the first may compile
                out.append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    return statistics.median(out)


def per_N_costs(settings, quick, known=None):
    cost = dict(known or {})
    for N in (25, 40, 50, 100, 200, 500):
        if N not in cost:
            n = 1 if N >= 500 else (2 if quick else 4)
            cost[N] = time_trials(PipePoint(0.01, 2.6 if N < 500 else 2.3, 0.4, N), range(n),
                                  settings)["seconds_per_trial"]
    return cost


SPHERE_NS = (20, 40, 80)  # the 3D study's N (40) and either side


def spheres_against_disks(settings, quick, D_over_d=2.6, mu=0.4):
    """Spheres in a cylinder against disks in the 2D pipe at the same N, D/d and settings: per
    N, each engine's cost per trial (median core-seconds), per contact update (a
    single-contact solve) and per contact visit, its contacts per sweep and sweeps per step,
    and the ratios sphere / disk."""
    out = []
    for N in SPHERE_NS[:2] if quick else SPHERE_NS:
        n = 2 if quick else 4
        row = dict(N=N, D_over_d=D_over_d, mu=mu, trials=n)
        for dim, key in ((3, "spheres"), (2, "disks")):
            w = time_trials(PipePoint(0.01, D_over_d, mu, N, dimension=dim), range(n), settings)
            row[key] = {k: w[k] for k in ("seconds_per_trial", "ns_per_contact_update",
                                          "ns_per_contact_visit", "contacts_per_step",
                                          "iterations_per_step", "steps_per_second")}
        row["ratio_per_trial"] = (row["spheres"]["seconds_per_trial"]
                                  / row["disks"]["seconds_per_trial"])
        row["ratio_per_update"] = (row["spheres"]["ns_per_contact_update"]
                                   / row["disks"]["ns_per_contact_update"])
        out.append(row)
    return out
