"""`pipeclog bench`: what the engine costs, on fixed reference workloads.

Workloads (each timed in one process after a warm-up, so compile time is reported apart):
  trial_N50      full trials of the protocol, N = 50, mu = 0.4, D/d = 2.6, one core
  trial_N500     full trial, N = 500, mu = 0.4, D/d = 2.3, one core
  static_N200    a settled column of N = 200 on its plate (D/d = 2.6): pure solver throughput
Figures: seconds per trial (median over trials run one by one), steps per second, contacts
per step, Gauss-Seidel sweeps per step, nanoseconds per contact update (one single-contact
solve inside a sweep: core time / solves; the solver skips contacts whose inputs did not
change, so ns per visit = core time / (sweeps x contacts) is given too), the deposition's
share of the work, the solver alone on one step of the static column against its floor (the
same solves with none of the solver's bookkeeping), the speedup of a batch from one core to
all, peak memory, and the projected cost of config/paper.yaml and config/config.yaml from
measured per-N costs of the preset each of their sweeps uses, plus the measured start-up of
each simulation job (imports, loading the compiled kernels, writing the chunk file).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numba
import numpy as np

from pipeclog import engine
from pipeclog.engine import core
from pipeclog.engine.core import WARM_SLOTS
from pipeclog.model.protocol import ConvergenceWarning, PipePoint, pipe_height, prepare, run_trials
from pipeclog.model.settings import EngineSettings, preset
from pipeclog.pipeline import grid

REPO = Path(__file__).resolve().parents[3]


def _peak_mb():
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
        steps_per_second=steps / total,
        contacts_per_step=visits / max(sweeps, 1),
        iterations_per_step=sweeps / steps,
        ns_per_contact_update=total / max(solves, 1) * 1e9,
        ns_per_contact_visit=total / max(visits, 1) * 1e9,
        solved_share=solves / max(visits, 1),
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
        steps_per_second=steps / total,
        contacts_per_step=visits / max(sweeps, 1),
        iterations_per_step=sweeps / steps,
        ns_per_contact_update=total / max(solves, 1) * 1e9,
        ns_per_contact_visit=total / max(visits, 1) * 1e9,
        solved_share=solves / max(visits, 1),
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
    m, _, _ = core.predict(S, W, order, N, True, p)
    args = (m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, N, p.dt, sweeps)
    V, Q, IJ = core.pack(m, ci, cj, C, R, perm, vx, vy, w, rad, im, iI, order, N, p.dt,
                         core.ORDER_DETECTION)

    def timed(f):
        f(1)  # compile or load outside the timing
        out = []
        for _ in range(samples):
            t0 = time.perf_counter()
            res = f(repeats)
            out.append((time.perf_counter() - t0, res))
        return statistics.median(t for t, _ in out), out[0][1]

    t_solver, (visits, _) = timed(lambda r: core.solver_sweeps(*args, 0, r))
    t_skip, (visits_skip, solves_skip) = timed(lambda r: core.solver_sweeps(*args, 1, r))
    t_floor, _ = timed(lambda r: core.bare_sweeps(V, Q, IJ, sweeps, r))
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


def sweep_points(cfg):
    """(N, D_over_d, mu, trials, jobs) of every grid point of a config's sweeps (a config as
    `grid.load_config` gives it, defaults filled in)."""
    out = []
    for sweep in (cfg.get("sweeps") or {}).values():
        for N in sweep["N"]:
            for Dd in sweep["D_over_d"]:
                for mu in sweep["mu"]:
                    t = grid.trials_at(sweep, Dd, mu, N)  # with any trials the decide loop added
                    jobs = len(grid.chunk_ranges(sweep, N, Dd, mu))
                    out.append((int(N), float(Dd), float(mu), t, jobs))
    return out


def load_config(path):
    """A config as the workflow runs it: validated, defaults filled, and the decide loop's
    trials file (``decide.trials_file``, relative to the working directory) merged."""
    cfg = grid.load_config(path)
    trials_file = (cfg.get("decide") or {}).get("trials_file")
    return grid.apply_decided(cfg, trials_file) if trials_file else cfg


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


def _cost(cost_per_N, N):
    """Seconds per trial at N from measured sizes (log-log interpolation, and extrapolation
    with the slope of the last two sizes): the SLURM runtimes' rule,
    ``grid.trial_cost_seconds``."""
    return grid.trial_cost_seconds(N, "measured", {"seconds_per_trial": {"measured": cost_per_N},
                                                   "ratio_to_paper": {}})


def presets_of(cfg_path):
    cfg = load_config(cfg_path)
    return {grid.accuracy_at(sw, N) for sw in (cfg.get("sweeps") or {}).values()
            for N in sw.get("N", [])}


def project(cfg_path, costs, accuracy=None):
    """(core-seconds of a config's trials, number of simulation jobs) from per-N costs of
    each sweep's preset at that N (``costs[preset][N]``, ``grid.accuracy_at``) times its
    ``cost_ratio``
    (``grid.cost_ratio``), or of the preset ``accuracy`` for every sweep. Job start-up
    (`job_overhead`) comes on top per job; plotting is not included."""
    cfg = load_config(cfg_path)
    total = 0.0
    jobs = 0
    for sweep in (cfg.get("sweeps") or {}).values():
        ratio = 1.0 if accuracy else grid.cost_ratio(sweep)
        for N, _Dd, _mu, t, nj in sweep_points({"sweeps": {"s": sweep}}):
            cost = costs[accuracy or grid.accuracy_at(sweep, N)]
            total += _cost(cost, N) * t * ratio
            jobs += nj
    return total, jobs


_CHUNK_NAME = re.compile(
    r"d(?P<d>[0-9.e+-]+)_Dd(?P<Dd>[0-9.e+-]+)_mu(?P<mu>[0-9.e+-]+)_N(?P<N>\d+)"
    r"_t(?P<a>\d+)-(?P<b>\d+)\.tsv$")


def run_point_costs(results, run_cfg_path, job_s):
    """Measured core-seconds per trial of every grid point of a finished workflow run: the
    cpu_time of each simulate job's Snakemake benchmark file
    (``results/<name>/benchmarks/simulate/<sweep>/<hash>/d.._t<a>-<b>.tsv``), less the
    job start-up `job_s`, over its trials. Returns ({(d, D/d, mu, N): (seconds per trial,
    preset)}, total core-seconds of the jobs, jobs)."""
    root = Path(results) / "benchmarks" / "simulate"
    if not root.is_dir():
        raise FileNotFoundError(f"--from-run {results}: no {root} (run the workflow first)")
    sweeps = grid.load_config(run_cfg_path)["sweeps"]
    sums = {}
    total = 0.0
    jobs = 0
    for f in sorted(root.glob("*/*/*.tsv")):
        m = _CHUNK_NAME.search(f.name)
        sweep = f.parent.parent.name
        if not m or sweep not in sweeps:
            continue
        pre = grid.accuracy_at(sweeps[sweep], int(m["N"]))
        lines = f.read_text().splitlines()
        header, values = lines[0].split("\t"), lines[-1].split("\t")
        cpu = float(values[header.index("cpu_time")])
        trials = int(m["b"]) - int(m["a"])
        # a point simulated by sweeps of different presets keeps the first preset read
        key = (float(m["d"]), float(m["Dd"]), float(m["mu"]), int(m["N"]))
        c, t, first = sums.get(key, (0.0, 0, pre))
        if first == pre:
            sums[key] = (c + max(cpu - job_s, 0.0), t + trials, pre)
        total += cpu
        jobs += 1
    if not jobs:
        raise ValueError(f"--from-run {results}: no simulate benchmark files of the sweeps of "
                         f"{run_cfg_path} under {root}")
    per_point = {k: (c / t, pre) for k, (c, t, pre) in sums.items() if t}
    return per_point, total, jobs


def project_from_run(cfg_path, costs, per_point, accuracy=None):
    """Core-seconds of a config's trials priced point by point from a run's measured costs
    (`run_point_costs`), converted to each sweep's preset by the per-N ratio of the presets'
    costs (``costs``), or to the preset ``accuracy`` for every sweep; points the run did not
    simulate are priced per N. Returns (core-seconds, share of the trials priced from the
    run)."""
    cfg = load_config(cfg_path)
    total = 0.0
    measured = 0
    trials = 0
    for sweep in (cfg.get("sweeps") or {}).values():
        d = float(sweep["d"])
        for N, Dd, mu, t, _ in sweep_points({"sweeps": {"s": sweep}}):
            target = accuracy or grid.accuracy_at(sweep, N)
            hit = per_point.get((d, Dd, mu, N))
            if hit and hit[1] in costs and target in costs:
                total += t * hit[0] * _cost(costs[target], N) / _cost(costs[hit[1]], N)
                measured += t
            else:
                total += t * _cost(costs[target], N)
            trials += t
    return total, measured / max(trials, 1)


def per_N_costs(settings, quick, known=None):
    cost = dict(known or {})
    for N in (25, 40, 50, 100, 200, 500):
        if N not in cost:
            n = 1 if N >= 500 else (2 if quick else 4)
            cost[N] = time_trials(PipePoint(0.01, 2.6 if N < 500 else 2.3, 0.4, N), range(n),
                                  settings)["seconds_per_trial"]
    return cost


def run(quick=False, accuracy="paper", from_run=None, run_config=None):
    """Every measurement, as one dict. The engine's convergence warnings about timed trials
    (a step that hit the sweep cap, as some do in production too) are collected into
    ``convergence_warnings`` instead of interleaving with the report; other warnings pass."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ConvergenceWarning)
        out = _measure(quick, accuracy, from_run, run_config)
    for w in caught:
        if not issubclass(w.category, ConvergenceWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    out["convergence_warnings"] = list(dict.fromkeys(
        str(w.message) for w in caught if issubclass(w.category, ConvergenceWarning)))
    return out


def _measure(quick, accuracy, from_run, run_config):
    s = preset(accuracy)
    t0 = time.perf_counter()
    run_trials(PipePoint(0.01, 2.6, 0.4, 10), 1, s, threads=1)  # compile (or load the cache)
    compile_s = time.perf_counter() - t0
    n50 = 6 if quick else 16
    peak_compiled = _peak_mb()
    w50 = time_trials(PipePoint(0.01, 2.6, 0.4, 50), range(n50), s)
    w50["peak_memory_mb"] = _peak_mb()
    w500 = time_trials(PipePoint(0.01, 2.3, 0.4, 500), range(1 if quick else 2), s)
    w500["peak_memory_mb"] = _peak_mb()
    st = static_column(200, 2.6, 50 if quick else 200, s)
    st["solver"] = solver_floor(200, 2.6, settings=s, samples=3 if quick else 7)
    st["peak_memory_mb"] = _peak_mb()
    workloads = [dict(name="trial_N50", **w50), dict(name="trial_N500", **w500),
                 dict(name="static_N200", **st)]
    # the soft contact model on the contact-model study's scene size (N = 25)
    n25 = range(2 if quick else 4)
    rigid25 = time_trials(PipePoint(0.01, 2.6, 0.4, 25), n25, s)["seconds_per_trial"]
    soft = time_soft(PipePoint(0.01, 2.6, 0.4, 25), n25, rigid=rigid25)
    # the contact solvers side by side on the trial workloads (the same trials)
    solvers = {
        "trial_N50": compare_solvers(PipePoint(0.01, 2.6, 0.4, 50), range(n50), s),
        "trial_N500": compare_solvers(PipePoint(0.01, 2.3, 0.4, 500), range(1), s),
    }
    # and on the hardest steps of an N = 50 trial (landings on the bed, the plate's removal)
    hard = hard_step_solvers(PipePoint(0.01, 2.6, 0.4, 50), 0, s, count=2 if quick else 3)
    # per-N cost for the projections, for every preset the two configs use: the N = 50 and
    # N = 500 workloads plus short samples
    costs = {accuracy: per_N_costs(s, quick, {50: w50["seconds_per_trial"],
                                              500: w500["seconds_per_trial"]})}
    paper_cfg, default_cfg = REPO / "config" / "paper.yaml", REPO / "config" / "config.yaml"
    for name in presets_of(paper_cfg) | presets_of(default_cfg):
        if name not in costs:
            costs[name] = per_N_costs(preset(name), quick)
    par = parallel_efficiency(PipePoint(0.01, 2.6, 0.4, 50), s, 6 if quick else 20)
    job_s = job_overhead(2 if quick else 5)
    paper, paper_jobs = project(paper_cfg, costs)
    default, default_jobs = project(default_cfg, costs)
    cost = costs[accuracy]
    cores = par["cores"]
    from_run_out = None
    if from_run is not None:
        run_cfg = run_config or default_cfg
        per_point, run_total, run_jobs = run_point_costs(from_run, run_cfg, job_s)
        paper_run, share = project_from_run(paper_cfg, costs, per_point)
        from_run_out = dict(
            results=str(from_run), config=str(run_cfg), jobs=run_jobs,
            measured_core_minutes=run_total / 60.0, points=len(per_point),
            paper_core_hours=(paper_run + paper_jobs * job_s) / 3600.0,
            paper_core_hours_by_preset={
                k: (project_from_run(paper_cfg, costs, per_point, k)[0] + paper_jobs * job_s)
                / 3600.0 for k in costs},
            paper_trials_priced_from_run=share)
    return dict(
        from_run=from_run_out,
        workloads=workloads,
        solvers=solvers,
        hard_steps=hard,
        soft_N25=dict(rigid_seconds_per_trial=rigid25, by_stiffness=soft),
        compile_seconds=compile_s,
        cost_per_trial_by_N=cost,
        cost_per_trial_by_N_and_preset=costs,
        parallel_efficiency=par["efficiency"],
        parallel_speedup=par["speedup"],
        job_overhead_seconds=job_s,
        paper_core_hours=(paper + paper_jobs * job_s) / 3600.0,
        paper_trial_core_hours=paper / 3600.0,
        paper_jobs=paper_jobs,
        paper_core_hours_by_preset={
            k: (project(paper_cfg, costs, k)[0] + paper_jobs * job_s) / 3600.0 for k in costs},
        peak_memory_after_compile_mb=peak_compiled,
        default_minutes=(default + default_jobs * job_s) / 60.0 / (cores * par["efficiency"]),
        default_core_minutes=(default + default_jobs * job_s) / 60.0,
        default_trial_core_minutes=default / 60.0,
        default_jobs=default_jobs,
        machine=dict(cores=os.cpu_count(), numba_threads=cores, processor=_cpu_model(),
                     python=platform.python_version(), numba=numba.__version__),
        settings=s.as_dict(),
    )


def cost_model(out, ratio_to_paper=None) -> dict:
    """The measured per-trial costs of a bench run (``run``'s dict) as a cost model for the
    SLURM runtimes (the format of src/pipeclog/pipeline/costs.yaml, read by
    ``pipeclog.pipeline.grid.load_cost_model``; a config uses it through ``jobs.cost_file``). Presets
    the run did not measure keep the shipped model's ratio to the paper preset."""
    from datetime import date

    from pipeclog.data.io import git_commit

    per = {name: {int(N): float(c) for N, c in sorted(cost.items())}
           for name, cost in sorted(out["cost_per_trial_by_N_and_preset"].items())}
    ratios = ratio_to_paper if ratio_to_paper is not None else grid.load_cost_model().get(
        "ratio_to_paper", {})
    m = out["machine"]
    return dict(
        source=f"pipeclog bench, {date.today().isoformat()}, commit {git_commit()}, "
               f"{m['processor']}, {m['cores']} cores",
        job_overhead_seconds=float(out["job_overhead_seconds"]),
        seconds_per_trial=per,
        ratio_to_paper={k: float(v) for k, v in ratios.items() if k not in per},
    )


def _cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="pipeclog bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (noisier)")
    ap.add_argument("--accuracy", default="paper", help="engine preset: fast, paper, fine")
    ap.add_argument("--from-run", metavar="RESULTS",
                    help="also price config/paper.yaml point by point from a finished workflow "
                         "run: the Snakemake benchmark files of its simulate jobs under "
                         "RESULTS/benchmarks/simulate (e.g. results/default)")
    ap.add_argument("--run-config", metavar="FILE",
                    help="the config of that run (default config/config.yaml): gives each "
                         "sweep's preset")
    ap.add_argument("--save-costs", metavar="FILE",
                    help="also write the measured seconds per trial by preset and N and the "
                         "job start-up to FILE (YAML), the cost model of the SLURM runtimes: "
                         "set jobs.cost_file: FILE in the config (run it on a compute node; "
                         "--accuracy fast measures the fast preset too when a config uses it)")
    a = ap.parse_args(argv)
    if a.from_run is not None and not (Path(a.from_run) / "benchmarks" / "simulate").is_dir():
        ap.error(f"--from-run {a.from_run}: no {Path(a.from_run) / 'benchmarks' / 'simulate'} "
                 "(run the workflow first)")
    out = run(a.quick, a.accuracy, a.from_run, a.run_config)
    if a.save_costs:
        import yaml

        Path(a.save_costs).write_text(
            "# pipeclog bench --save-costs: the cost model of the SLURM runtimes "
            "(pipeclog.pipeline.grid.runtime_minutes)\n" + yaml.safe_dump(cost_model(out), sort_keys=False))
    if a.json:
        print(json.dumps(out))
        return 0
    m = out["machine"]
    print(f"machine: {m['processor']}, {m['cores']} cores; numba {m['numba']}; "
          f"compile/cache load {out['compile_seconds']:.1f} s (peak memory after it "
          f"{out['peak_memory_after_compile_mb']:.0f} MB; a cold cache compiles, which dominates "
          "the peak)")
    print(f"{'workload':<13}{'s/trial':>10}{'steps/s':>10}{'contacts':>10}{'sweeps':>9}"
          f"{'ns/update':>11}{'peak MB':>9}")
    for wl in out["workloads"]:
        print(f"{wl['name']:<13}{wl['seconds_per_trial']:>10.4f}{wl['steps_per_second']:>10.0f}"
              f"{wl['contacts_per_step']:>10.1f}{wl['iterations_per_step']:>9.1f}"
              f"{wl['ns_per_contact_update']:>11.1f}{wl['peak_memory_mb']:>9.0f}")
    for wl in out["workloads"]:
        if "deposition_share" in wl:
            print(f"{wl['name']}: {100 * wl['deposition_share']:.0f}% of the contact visits "
                  f"in the deposition; {100 * wl['solved_share']:.0f}% of the visits solved, "
                  f"the rest skipped as unchanged ({wl['ns_per_contact_visit']:.1f} ns per visit)")
        if "profile" in wl:
            pr = wl["profile"]
            for ph in engine.PROFILE_PHASES:
                print(f"  {ph}, by sweeps per step: " + "; ".join(
                    f"{b}: {100 * pr['steps_' + ph][b]:.0f}% of steps, "
                    f"{100 * pr['visits_' + ph][b]:.0f}% of visits" for b in engine.PROFILE_BINS))
        if "solver" in wl:
            f = wl["solver"]
            share = 100 * f["solver_skipping_solved_share"]
            print(f"{wl['name']} solver alone on one step's {f['contacts']} contacts, solved "
                  f"again and again (a best case: the branch pattern repeats): "
                  f"{f['solver_ns']:.1f} ns per solve; {f['solver_skipping_ns_per_visit']:.1f} "
                  f"ns per visit skipping unchanged ones ({share:.0f}% solved); floor (the "
                  f"solves alone, no bookkeeping) {f['floor_ns']:.1f} ns")
    print("contact solvers side by side (the same trials; residual: the worst step's "
          "complementarity residual, relative to the impulse scale):")
    print(f"  {'workload':<12}{'solver':<12}{'s/trial':>9}{'sweeps/step':>13}{'max resid':>11}"
          f"{'cap hits':>10}{'clogged':>9}")
    for wname, by in out["solvers"].items():
        for sname, r in by.items():
            print(f"  {wname:<12}{sname:<12}{r['seconds_per_trial']:>9.4f}"
                  f"{r['iterations_per_step']:>13.1f}{r['max_complementarity']:>11.1e}"
                  f"{r['cap_hits']:>10d}{r['clogged']:>6d}/{r['trials']}")
    print(f"the hardest steps of an N = 50 trial (D/d 2.6, mu 0.4, trial 0), each from its warm "
          f"start: nlgs at the preset's test, the others to a residual of {HARD_STEP_TOL:g}:")
    print(f"  {'step':<16}{'contacts':>9}  " + "".join(
        f"{name + ': sweeps/Newton, resid, ms':<38}" for name in HARD_STEP_SOLVERS))
    for h in out["hard_steps"]:
        print(f"  {h['phase'] + ' ' + str(h['step']):<16}{h['contacts']:>9}  " + "".join(
            f"{str(r['sweeps']) + '/' + str(r['newton_steps']):>12} {r['residual']:>8.1e} "
            f"{1e3 * r['seconds']:>8.2f}{'':9}" for r in h["by"].values()))
    so = out["soft_N25"]
    print(f"soft contact model, N = 25 at D/d = 2.6, mu = 0.4 (rigid, "
          f"{out['settings'].get('dt', '')} s steps: "
          f"{so['rigid_seconds_per_trial']:.3f} s per trial): " + "; ".join(
              f"k_n = {v['stiffness']:.0e} N/m^2: {v['seconds_per_trial']:.2f} s per trial "
              f"({v['ratio_to_rigid']:.0f}x), dt = {v['dt']:.1e} s, "
              f"{v['steps_per_trial']:.0f} steps"
              for v in so["by_stiffness"].values()))
    print(f"speedup 1 -> {m['numba_threads']} cores: {out['parallel_speedup']:.2f} "
          f"(efficiency {100 * out['parallel_efficiency']:.0f}%)")
    for name, cost in sorted(out["cost_per_trial_by_N_and_preset"].items()):
        print(f"seconds per trial by N (one core, {name}): " + ", ".join(
            f"N={k}: {v:.3f}" for k, v in sorted(cost.items())))
    print(f"a simulation job costs {out['job_overhead_seconds']:.1f} core-s besides its trials "
          "(interpreter, imports, kernel cache, chunk file)")
    print(f"config/paper.yaml: {out['paper_core_hours']:.1f} core-hours projected "
          f"({out['paper_trial_core_hours']:.1f} of trials, {out['paper_jobs']} jobs; " + ", ".join(
              f"{v:.1f} with {k} for every sweep"
              for k, v in sorted(out["paper_core_hours_by_preset"].items())) + ")")
    fr = out["from_run"]
    if fr:
        print(f"from the run in {fr['results']} ({fr['jobs']} simulate jobs of {fr['config']}, "
              f"{fr['points']} points, {fr['measured_core_minutes']:.1f} core-minutes measured): "
              f"config/paper.yaml {fr['paper_core_hours']:.1f} core-hours (" + ", ".join(
                  f"{v:.1f} with {k} for every sweep"
                  for k, v in sorted(fr["paper_core_hours_by_preset"].items()))
              + f"), {100 * fr['paper_trials_priced_from_run']:.0f}% of its trials priced point "
              "by point")
    print(f"config/config.yaml: {out['default_minutes']:.1f} min of simulation jobs on this "
          f"machine ({out['default_core_minutes']:.1f} core-minutes: "
          f"{out['default_trial_core_minutes']:.1f} of trials, {out['default_jobs']} jobs; "
          "aggregation and plotting come on top)")
    if out["convergence_warnings"]:
        print(f"{len(out['convergence_warnings'])} batches of timed trials had trials whose "
              "Gauss-Seidel hit the sweep cap (timed as they ran; the workflow flags such "
              "trials in cap_hits):")
        for msg in out["convergence_warnings"]:
            print(f"  {msg}")
    return 0
