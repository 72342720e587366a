"""`pipeclog bench`'s measurements, as one dict: the workloads (bench.workloads), the
solvers side by side, per-N costs of every preset config/config.yaml (the paper's) and
config/quick.yaml use, and their projections (bench.projection). Seconds are core-seconds
(one core) unless named wall; memory in MB (peak resident set).
"""

from __future__ import annotations

import os
import platform
import time
import warnings
from pathlib import Path

import numba

from pipeclog.model.protocol import ConvergenceWarning, PipePoint, run_trials
from pipeclog.model.settings import preset
from pipeclog.studies.bench.projection import (
    REPO,
    presets_of,
    project,
    project_from_run,
    run_point_costs,
)
from pipeclog.studies.bench.workloads import (
    compare_solvers,
    hard_step_solvers,
    job_overhead,
    parallel_efficiency,
    peak_memory_mb,
    per_N_costs,
    solver_floor,
    spheres_against_disks,
    static_column,
    time_soft,
    time_trials,
)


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
    peak_compiled = peak_memory_mb()
    w50 = time_trials(PipePoint(0.01, 2.6, 0.4, 50), range(n50), s)
    w50["peak_memory_mb"] = peak_memory_mb()
    w500 = time_trials(PipePoint(0.01, 2.3, 0.4, 500), range(1 if quick else 2), s)
    w500["peak_memory_mb"] = peak_memory_mb()
    st = static_column(200, 2.6, 50 if quick else 200, s)
    st["solver"] = solver_floor(200, 2.6, settings=s, samples=3 if quick else 7)
    st["peak_memory_mb"] = peak_memory_mb()
    workloads = [dict(name="trial_N50", **w50), dict(name="trial_N500", **w500),
                 dict(name="static_N200", **st)]
    # the soft contact model on the contact-model study's scene size (N = 25)
    n25 = range(2 if quick else 4)
    rigid25 = time_trials(PipePoint(0.01, 2.6, 0.4, 25), n25, s)["seconds_per_trial"]
    soft = time_soft(PipePoint(0.01, 2.6, 0.4, 25), n25, rigid=rigid25)
    # spheres in a cylinder against disks, by N (the 3D study's engine)
    spheres = spheres_against_disks(s, quick)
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
    paper_cfg, default_cfg = REPO / "config" / "config.yaml", REPO / "config" / "quick.yaml"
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
        spheres=spheres,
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



def _cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"
