"""`pipeclog bench`'s printout: the measurements (bench.measure.run's dict) as text, one
figure a line (seconds per trial, steps per second, contacts and sweeps per step,
nanoseconds per contact update, peak memory in MB, core-hours of the projections)."""

from __future__ import annotations

from pipeclog import engine
from pipeclog.studies.bench.workloads import HARD_STEP_SOLVERS, HARD_STEP_TOL


def report(out: dict) -> str:
    """The text `pipeclog bench` prints (without --json), line by line."""
    lines: list[str] = []
    add = lines.append
    m = out["machine"]
    add(f"machine: {m['processor']}, {m['cores']} cores; numba {m['numba']}; "
        f"compile/cache load {out['compile_seconds']:.1f} s (peak memory after it "
        f"{out['peak_memory_after_compile_mb']:.0f} MB; a cold cache compiles, which dominates "
        "the peak)")
    add(f"{'workload':<13}{'s/trial':>10}{'steps/s':>10}{'contacts':>10}{'sweeps':>9}"
        f"{'ns/update':>11}{'peak MB':>9}")
    for wl in out["workloads"]:
        add(f"{wl['name']:<13}{wl['seconds_per_trial']:>10.4f}{wl['steps_per_second']:>10.0f}"
            f"{wl['contacts_per_step']:>10.1f}{wl['iterations_per_step']:>9.1f}"
            f"{wl['ns_per_contact_update']:>11.1f}{wl['peak_memory_mb']:>9.0f}")
    for wl in out["workloads"]:
        if "deposition_share" in wl:
            add(f"{wl['name']}: {100 * wl['deposition_share']:.0f}% of the contact visits "
                f"in the deposition; {100 * wl['solved_share']:.0f}% of the visits solved, "
                f"the rest skipped as unchanged ({wl['ns_per_contact_visit']:.1f} ns per visit)")
        if "profile" in wl:
            pr = wl["profile"]
            for ph in engine.PROFILE_PHASES:
                add(f"  {ph}, by sweeps per step: " + "; ".join(
                  f"{b}: {100 * pr['steps_' + ph][b]:.0f}% of steps, "
                  f"{100 * pr['visits_' + ph][b]:.0f}% of visits" for b in engine.PROFILE_BINS))
        if "solver" in wl:
            f = wl["solver"]
            share = 100 * f["solver_skipping_solved_share"]
            add(f"{wl['name']} solver alone on one step's {f['contacts']} contacts, solved "
                f"again and again (a best case: the branch pattern repeats): "
                f"{f['solver_ns']:.1f} ns per solve; {f['solver_skipping_ns_per_visit']:.1f} "
                f"ns per visit skipping unchanged ones ({share:.0f}% solved); floor (the "
                f"solves alone, no bookkeeping) {f['floor_ns']:.1f} ns")
    add("contact solvers side by side (the same trials; residual: the worst step's "
        "complementarity residual, relative to the impulse scale):")
    add(f"  {'workload':<12}{'solver':<12}{'s/trial':>9}{'sweeps/step':>13}{'max resid':>11}"
        f"{'cap hits':>10}{'clogged':>9}")
    for wname, by in out["solvers"].items():
        for sname, r in by.items():
            add(f"  {wname:<12}{sname:<12}{r['seconds_per_trial']:>9.4f}"
                f"{r['iterations_per_step']:>13.1f}{r['max_complementarity']:>11.1e}"
                f"{r['cap_hits']:>10d}{r['clogged']:>6d}/{r['trials']}")
    add(f"the hardest steps of an N = 50 trial (D/d 2.6, mu 0.4, trial 0), each from its warm "
        f"start: nlgs at the preset's test, the others to a residual of {HARD_STEP_TOL:g}:")
    add(f"  {'step':<16}{'contacts':>9}  " + "".join(
      f"{name + ': sweeps/Newton, resid, ms':<38}" for name in HARD_STEP_SOLVERS))
    for h in out["hard_steps"]:
        add(f"  {h['phase'] + ' ' + str(h['step']):<16}{h['contacts']:>9}  " + "".join(
          f"{str(r['sweeps']) + '/' + str(r['newton_steps']):>12} {r['residual']:>8.1e} "
          f"{1e3 * r['seconds']:>8.2f}{'':9}" for r in h["by"].values()))
    so = out["soft_N25"]
    add(f"soft contact model, N = 25 at D/d = 2.6, mu = 0.4 (rigid, "
        f"{out['settings'].get('dt', '')} s steps: "
        f"{so['rigid_seconds_per_trial']:.3f} s per trial): " + "; ".join(
            f"k_n = {v['stiffness']:.0e} N/m^2: {v['seconds_per_trial']:.2f} s per trial "
            f"({v['ratio_to_rigid']:.0f}x), dt = {v['dt']:.1e} s, "
            f"{v['steps_per_trial']:.0f} steps"
            for v in so["by_stiffness"].values()))
    for r in out.get("spheres", []):
        sp, dk = r["spheres"], r["disks"]
        add(f"spheres in a cylinder, N = {r['N']} at D/d = {r['D_over_d']:g}, mu = {r['mu']:g} "
            f"({r['trials']} trials each): {sp['seconds_per_trial']:.3f} s per trial, "
            f"{sp['ns_per_contact_update']:.1f} ns per contact update, "
            f"{sp['contacts_per_step']:.0f} contacts and {sp['iterations_per_step']:.1f} sweeps "
            f"a step; disks {dk['seconds_per_trial']:.3f} s, {dk['ns_per_contact_update']:.1f} "
            f"ns, {dk['contacts_per_step']:.0f} contacts, {dk['iterations_per_step']:.1f} "
            f"sweeps; sphere / disk {r['ratio_per_trial']:.1f}x per trial, "
            f"{r['ratio_per_update']:.2f}x per update")
    add(f"speedup 1 -> {m['numba_threads']} cores: {out['parallel_speedup']:.2f} "
        f"(efficiency {100 * out['parallel_efficiency']:.0f}%)")
    for name, cost in sorted(out["cost_per_trial_by_N_and_preset"].items()):
        add(f"seconds per trial by N (one core, {name}): " + ", ".join(
          f"N={k}: {v:.3f}" for k, v in sorted(cost.items())))
    add(f"a simulation job costs {out['job_overhead_seconds']:.1f} core-s besides its trials "
        "(interpreter, imports, kernel cache, chunk file)")
    add(f"config/config.yaml: {out['paper_core_hours']:.1f} core-hours projected "
        f"({out['paper_trial_core_hours']:.1f} of trials, {out['paper_jobs']} jobs; " + ", ".join(
            f"{v:.1f} with {k} for every sweep"
            for k, v in sorted(out["paper_core_hours_by_preset"].items())) + ")")
    fr = out["from_run"]
    if fr:
        add(f"from the run in {fr['results']} ({fr['jobs']} simulate jobs of {fr['config']}, "
            f"{fr['points']} points, {fr['measured_core_minutes']:.1f} core-minutes measured): "
            f"config/config.yaml {fr['paper_core_hours']:.1f} core-hours (" + ", ".join(
                f"{v:.1f} with {k} for every sweep"
                for k, v in sorted(fr["paper_core_hours_by_preset"].items()))
            + f"), {100 * fr['paper_trials_priced_from_run']:.0f}% of its trials priced point "
            "by point")
    add(f"config/quick.yaml: {out['default_minutes']:.1f} min of simulation jobs on this "
        f"machine ({out['default_core_minutes']:.1f} core-minutes: "
        f"{out['default_trial_core_minutes']:.1f} of trials, {out['default_jobs']} jobs; "
        "aggregation and plotting come on top)")
    if out["convergence_warnings"]:
        add(f"{len(out['convergence_warnings'])} batches of timed trials had trials whose "
            "Gauss-Seidel hit the sweep cap (timed as they ran; the workflow flags such "
            "trials in cap_hits):")
        for msg in out["convergence_warnings"]:
            add(f"  {msg}")
    return "\n".join(lines)
