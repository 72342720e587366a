"""`pipeclog ...`: the command line. The same functions the Snakemake rules call.

A point, a scene, the engine:
    pipeclog simulate   trials at one point: J with its Wilson 95% interval
    pipeclog scene      one hand-built scene (JSON)
    pipeclog warm       compile the engine's kernels once (the workflow does it first)
    pipeclog bench      reference workloads: cost per trial, per step, per contact update
Configs and datasets:
    pipeclog config validate FILE... [--target T]   check config files (layered in order) as
                        snakemake would, and price the target's jobs
    pipeclog variables  the data dictionary: every dataset variable with its units
    pipeclog provenance FILE   how a dataset was made, and the command that remakes it
The workflow's steps (what the Snakemake rules run):
    pipeclog simulate-chunk / aggregate   trials of a sweep into a chunk; chunks into a sweep
    pipeclog probe / figure / check       a probe run; one figure; the checks' report
    pipeclog decide     more trials where a paper claim is undecided, then the report again
    pipeclog archive    the campaign archive: pack, status, restore, verify
    pipeclog publish    copy a finished run's figures and report to the showcase
    pipeclog docs       rewrite the docs' generated numbers from the committed outputs
    pipeclog timing     keep a command's measured time (GNU time -v) for the docs
The studies beyond the paper's figures:
    pipeclog convergence / accuracy / power / power-archive   speed against accuracy
    pipeclog contact-table   the soft contact model's table
    pipeclog memory     is clogging memoryless? the avalanches' survival, from the sweeps
    pipeclog filling-beds / filling   the experiment's filling: the beds; the study's report
    pipeclog spheres                  spheres in a cylinder: the 3D study's figure and report
    pipeclog --version
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time

import numpy as np

from pipeclog.model.observables import healthy_trials
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint, run_trials
from pipeclog.model.settings import PRESETS, preset
from pipeclog.stats.intervals import outcome_counts, wilson

# the commands of the other cli modules: name -> module (imported when used, so that
# `pipeclog --help` and each workflow job load only what they run); each module's COMMANDS
# maps the name to its function of argv
ELSEWHERE = {
    "simulate-chunk": "workflow", "aggregate": "workflow", "provenance": "workflow",
    "archive": "campaign", "decide": "campaign", "publish": "campaign",
    "probe": "outputs", "figure": "outputs", "check": "outputs",
    "bench": "studies", "convergence": "studies", "power": "studies", "accuracy": "studies",
    "power-archive": "studies", "contact-table": "studies", "memory": "studies",
    "filling-beds": "studies", "filling": "studies", "spheres": "studies",
    "docs": "docs", "timing": "docs",
}


# internal names in error messages -> the options a user typed
OPTION_NAMES = {
    "D_over_d": "--D-over-d", "mu_w": "--mu-w", "mu": "--mu", "N": "--N", "d": "--d",
    "dispersity": "--dispersity", "size_distribution": "--size-distribution",
    "engine setting dt": "--dt", "engine setting tol": "--tol",
    "engine setting max_iter": "--max-iter",
    "engine setting max_discharge_steps": "--max-discharge-steps",
}


def as_option(message: str) -> str:
    """An error message with the internal parameter name (``D_over_d=0.5``) replaced by the
    option the user typed (``--D-over-d=0.5``)."""
    for name in sorted(OPTION_NAMES, key=len, reverse=True):
        if message.startswith(f"{name}="):
            return OPTION_NAMES[name] + message[len(name):]
    return message


def _add_engine_options(ap):
    ap.add_argument("--accuracy", choices=sorted(PRESETS), default="paper",
                    help="preset of engine settings (default: paper: dt 5e-4 s, tol 1e-4)")
    ap.add_argument("--dt", type=float, help="time step in s (default: the preset's)")
    ap.add_argument("--tol", type=float,
                    help="Gauss-Seidel relative tolerance, dimensionless (default: the preset's)")
    ap.add_argument("--max-iter", type=int,
                    help="Gauss-Seidel sweeps per step at most, a count (default: the preset's)")
    ap.add_argument("--max-discharge-steps", type=int,
                    help="discharge time steps before a moving trial is 'undecided', a count "
                    "(default 2000)")
    ap.add_argument("--order", choices=["detection", "reversed", "shuffled", "symmetric"],
                    help="contact order of the Gauss-Seidel sweeps (default: the preset's)")
    ap.add_argument("--cold-start", action="store_true",
                    help="forget the contact forces when the base plate is removed")
    ap.add_argument("--stop-test", choices=["quad_dv", "quad"],
                    help="Gauss-Seidel stopping test: LMGC90's QuadDV alone (default) or its "
                    "whole 'Quad' test (QuadDV, QuadDVR and |MeanDVoR| below --tol)")
    ap.add_argument("--quad-floor", type=float,
                    help="floor of the 'Quad' test's velocity scale in m^2/s^2: a step whose "
                    "impulses produce less is force-free and stops once its sweep's change is "
                    "below tol times it (LMGC90: 1e-18; 0: off; default: the preset's)")


def settings_from_args(a):
    return preset(a.accuracy, dt=a.dt, tol=a.tol, max_iter=a.max_iter,
                  max_discharge_steps=a.max_discharge_steps, order=a.order,
                  cold_start=True if a.cold_start else None,
                  stop_test=getattr(a, "stop_test", None),
                  quad_floor=getattr(a, "quad_floor", None))


def cmd_simulate(argv):
    ap = argparse.ArgumentParser(
        prog="pipeclog simulate",
        description="Run trials of the paper's protocol at one point and print the clogging "
        "probability J = clogged / (clogged + flowed) over the healthy trials, with its "
        "Wilson 95% interval; undecided and unhealthy trials are counted and left out.")
    ap.add_argument("--d", type=float, default=0.01, help="disk diameter in m (default 0.01)")
    ap.add_argument("--D-over-d", type=float, required=True,
                    help="pipe width over disk diameter D/d, dimensionless, > 1")
    ap.add_argument("--mu", type=float, required=True,
                    help="friction coefficient, dimensionless, >= 0 (disk-disk and disk-wall "
                    "unless --mu-w)")
    ap.add_argument("--mu-w", type=float,
                    help="disk-wall friction, dimensionless, >= 0 (default: --mu)")
    ap.add_argument("--N", type=int, required=True,
                    help="number of disks, an integer from 1 to 1,000,000")
    ap.add_argument("--dispersity", type=float, default=0.0,
                    help="relative standard deviation of the disk diameters, their mean being "
                    "--d (dimensionless, 0 to 0.25; default 0: equal disks, the paper's)")
    ap.add_argument("--size-distribution", dest="size_distribution", default="uniform",
                    choices=["uniform", "gaussian"],
                    help="the diameters' law when --dispersity > 0 (default uniform)")
    ap.add_argument("--filling", default="simultaneous", choices=["simultaneous", "sequential"],
                    help="how the bed is made: the column placed at once (default, the "
                    "paper's) or the disks dropped one by one from the walls' top")
    ap.add_argument("--dimension", type=int, default=2, choices=[2, 3],
                    help="2: disks between two walls (default, the paper's); 3: solid spheres "
                    "in a cylinder of diameter D (--d their diameter, --N their number)")
    ap.add_argument("--trials", type=int, default=100, help="number of trials (default 100)")
    ap.add_argument("--first-trial", type=int, default=0,
                    help="index of the first trial (default 0; seeds derive from the index)")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED,
                    help=f"base seed, an integer (default {DEFAULT_SEED})")
    ap.add_argument("--threads", type=int, help="cores to use (default: all)")
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    _add_engine_options(ap)
    a = ap.parse_args(argv)
    from pipeclog._numba import say_if_compiling

    say_if_compiling()  # a cold kernel cache: say that it compiles, once
    try:
        point = PipePoint(a.d, a.D_over_d, a.mu, a.N, mu_w=a.mu_w, dispersity=a.dispersity,
                          size_distribution=a.size_distribution, filling=a.filling,
                          dimension=a.dimension)
        if a.trials < 1:
            raise ValueError(f"--trials={a.trials}: must be >= 1")
        if a.first_trial < 0:
            raise ValueError(f"--first-trial={a.first_trial}: must be >= 0")
        if a.threads is not None and a.threads < 1:
            raise ValueError(f"--threads={a.threads}: must be >= 1")
        settings = settings_from_args(a)
    except ValueError as e:
        ap.error(as_option(str(e)))
    trials = np.arange(a.first_trial, a.first_trial + a.trials)
    # chunks only pace the progress bar: a trial's seed depends on its index alone
    import numba

    threads = a.threads or numba.config.NUMBA_NUM_THREADS
    step = max(8 * threads, 8)
    outcomes, healthy = [], []
    t0 = time.perf_counter()
    core_seconds = 0.0
    for k in range(0, len(trials), step):
        res = run_trials(point, trials[k: k + step], settings, seed=a.seed, threads=threads)
        outcomes.append(res.outcome)
        healthy.append(healthy_trials(res))
        core_seconds += res.wall_seconds * min(threads, len(trials[k: k + step]))
        progress(min(k + step, len(trials)), len(trials), t0)
    progress(None, len(trials), t0)
    wall = time.perf_counter() - t0
    o = np.concatenate(outcomes)
    c = {k: v.item() for k, v in outcome_counts(o, np.concatenate(healthy)).items()}
    clogged, flowed, undecided, unhealthy = (
        int(c[k]) for k in ("n_clogged", "n_flowed", "n_undecided", "n_unhealthy"))
    lo, hi = (float(v) for v in wilson(clogged, clogged + flowed))
    J = float(c["J"])
    out = dict(J=J, ci_low=lo, ci_high=hi, trials=len(o), clogged=clogged, flowed=flowed,
               undecided=undecided, unhealthy=unhealthy, seconds_per_trial=wall / len(o),
               core_seconds_per_trial=core_seconds / len(o), threads=threads,
               point=dict(d=a.d, D_over_d=a.D_over_d, mu=a.mu, mu_w=a.mu_w, N=a.N,
                          dispersity=a.dispersity, size_distribution=a.size_distribution,
                          filling=a.filling, dimension=a.dimension),
               seed=a.seed, settings=settings.as_dict())
    return _emit(out, a.json, [
        f"D/d = {a.D_over_d}, mu = {a.mu}, N = {a.N}, d = {a.d} m: "
        f"J = {J:.3f}  (95% Wilson [{lo:.3f}, {hi:.3f}])",
        f"clogged {clogged}, flowed {flowed}, undecided {undecided}, unhealthy "
        f"{unhealthy} of {len(o)} trials (J leaves the last two out); "
        f"{wall / len(o):.3f} s per trial ({threads} {'core' if threads == 1 else 'cores'})"])


def progress(done, total: int, t0: float, stream=None, what: str = "trials") -> None:
    """One progress line, rewritten in place (trials done, rate, time left) on a terminal;
    nothing when the stream is piped or redirected. ``done`` None ends the line."""
    stream = stream or sys.stderr
    if not stream.isatty():
        return
    if done is None:
        print(file=stream, flush=True)
        return
    elapsed = time.perf_counter() - t0
    rate = done / elapsed if elapsed > 0 else 0.0
    left = (total - done) / rate if rate > 0 else float("nan")
    print(f"\r{done}/{total} {what}, {rate:.2f} a second, {left:.0f} s left   ", end="",
          file=stream, flush=True)


def _emit(out: dict, as_json: bool, lines) -> int:
    """A command's result: one JSON object on stdout (``--json``), else lines for a reader."""
    print(json.dumps(out) if as_json else "\n".join(lines))
    return 0


def cmd_scene(argv):
    from pipeclog.model.scene import SceneError, run_scene, shipped_scenes

    ap = argparse.ArgumentParser(
        prog="pipeclog scene",
        description="Run one hand-built scene (JSON, SI units) through the trial protocol: "
                    "settle on the plate if it has one, remove it, discharge.",
        epilog="--json prints: outcome, remaining, steps, time (s), max_speed (m/s), "
               "max_penetration (m); disks (indices of the disks left in the pipe), positions "
               "[x, y] (m) and velocities [vx, vy, omega] (m/s, m/s, rad/s counter-clockwise) of "
               "those disks; contacts at the end: i, j (a disk index, 'left wall', 'right wall' "
               "or 'base'), normal [n_x, n_y] (from j to i), f_n and f_t (N per metre of "
               "thickness, the mean over the last step).")
    ap.add_argument("scene", nargs="?",
                    help="SCENE.json (D, H (m), mu, base, disks [[x, y, diameter]]; see "
                         "pipeclog.model.scene) or the name of a shipped scene (see --list)")
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    ap.add_argument("--list", action="store_true",
                    help="list the shipped scenes with what each shows, and exit")
    a = ap.parse_args(argv)
    from pipeclog._numba import say_if_compiling

    say_if_compiling()  # a cold kernel cache: say that it compiles, once
    if a.list:
        import textwrap

        for name, text in shipped_scenes().items():
            print(name)
            print(textwrap.fill(text, 88, initial_indent="    ", subsequent_indent="    "))
        return 0
    if a.scene is None:
        ap.error("give a scene file or the name of a shipped scene (see --list)")
    try:
        res = run_scene(a.scene)
    except SceneError as e:
        print(f"pipeclog scene: error: {e}", file=sys.stderr)
        return 2
    out = {k: res[k] for k in ("outcome", "remaining", "steps", "time", "max_speed",
                               "max_penetration", "disks", "positions", "velocities")}
    out["contacts"] = res["contact_list"]
    return _emit(out, a.json, [
        f"{out['outcome']}: {out['remaining']} disks left after {out['steps']} steps, "
        f"t = {out['time']:.4f} s, max speed {out['max_speed']:.3g} m/s, "
        f"max penetration {out['max_penetration']:.3g} m",
        *(f"  contact {c['i']}-{c['j']}: f_n = {c['f_n']:.6g} N/m, f_t = {c['f_t']:.6g} N/m"
          for c in out["contacts"] if c["f_n"] > 0)])


def cmd_config(argv):
    from pipeclog.pipeline.configs import validate_files
    from pipeclog.pipeline.grid import ConfigError

    ap = argparse.ArgumentParser(
        prog="pipeclog config",
        description="Check config files as the workflow reads them: several files are "
        "layered in order (later keys win, as snakemake --configfile A B does), then "
        "validated against config/config.schema.yaml and the grid's checks.")
    ap.add_argument("action", choices=["validate"], help="what to do")
    ap.add_argument("files", nargs="+", metavar="FILE", help="config files (YAML), in order")
    ap.add_argument("--target", default="figures",
                    help="the workflow target to price (figures, paper_checks, simulations, "
                    "all; default figures): its chunk files on disk, restored from the "
                    "campaign's archive, and to simulate, with their projected core-time")
    ap.add_argument("--cores", type=int, default=2,
                    help="cores the wall-time projection assumes (default 2)")
    ap.add_argument("--from-scratch", action="store_true",
                    help="price the run with --config from_scratch=true: every chunk "
                    "simulated, none restored from the archive")
    a = ap.parse_args(argv)
    try:
        config = validate_files(a.files)
    except (ConfigError, OSError) as err:
        print(f"pipeclog config validate: {err}", file=sys.stderr)
        return 1
    from pipeclog.data.archive import chunk_sources
    from pipeclog.pipeline import plan
    from pipeclog.pipeline.grid import results_dir

    pub = config.get("publish") or {}
    where = ", ".join(f"{pub[k]}/" for k in ("figures", "checks") if k in pub)
    print(f"{' + '.join(a.files)}: valid; run name {config['name']!r} (outputs under "
          f"{results_dir(config)}/), {len(config['sweeps'])} "
          f"{'sweep' if len(config['sweeps']) == 1 else 'sweeps'}; "
          + (f"publishes to {where}" + (f" (only {', '.join(pub['files'])})"
                                        if pub.get("files") else "")
             if where else "publishes nothing"))
    scratch = a.from_scratch or str(config.get("from_scratch", False)).lower() in (
        "true", "1", "yes")
    archived = (chunk_sources(config["campaign"]["archive"])
                if config.get("campaign") and not scratch else {})
    claims = plan.claim_sweeps(config.get("claims", "paper_checks/published.yaml"))
    from pipeclog import figures
    from pipeclog.studies import filling, spheres

    read = (figures.sweeps_read(config) | set(filling.sweeps_read(config))
            | set(spheres.sweeps_read(config)))
    sweeps = plan.target_sweeps(config, a.target, read, claims)
    measured = plan.measured_costs((config.get("campaign") or {}).get("archive"))
    for line in plan.describe(plan.plan(config, sweeps, archived, measured=measured),
                              a.cores, a.target):
        print(line)
    return 0


def cmd_warm(argv):
    import json

    from pipeclog import _numba
    from pipeclog.pipeline import warm

    ap = argparse.ArgumentParser(
        prog="pipeclog warm",
        description="Compile the engine's kernels into the on-disk cache (or load them when "
        "they are there): one 10-disk trial of each kind of simulation given. The workflow "
        "runs it once before its simulate jobs fan out, so that they never compile at once.")
    ap.add_argument("--kinds", default=None, metavar="JSON",
                    help="a JSON list of kinds, each {model: rigid|soft, sizes: {dispersity, "
                    "size_distribution} or {}, observables: [core, arch, bulk]} (default: "
                    "rigid contacts, equal disks, every observable)")
    ap.add_argument("--out", default=None, help="write the timings here too (a text file)")
    a = ap.parse_args(argv)
    try:
        kinds = json.loads(a.kinds) if a.kinds else [
            {"model": "rigid", "sizes": {}, "observables": ["core", "arch", "bulk"]}]
    except json.JSONDecodeError as err:
        print(f"pipeclog warm: --kinds is not JSON ({err})", file=sys.stderr)
        return 2
    cold = _numba.say_if_compiling()
    lines = []
    seconds = warm.warm_kinds(kinds, log=lambda s: (lines.append(s), print(s)))
    summary = (f"{'compiled' if cold else 'loaded'} the kernels of {len(kinds)} "
               f"{'kind' if len(kinds) == 1 else 'kinds'} in {seconds:.1f} s "
               f"(cache {_numba.numba.config.CACHE_DIR})")
    print(summary)
    if a.out:
        from pathlib import Path

        Path(a.out).write_text("\n".join([*lines, summary, ""]))
    return 0


def cmd_variables(argv):
    from pathlib import Path

    from pipeclog.data.io import data_dictionary

    ap = argparse.ArgumentParser(
        prog="pipeclog variables",
        description="Print the data dictionary (every dataset variable: dims, units, dtype, "
        "meaning) generated from variables.yaml.")
    ap.add_argument("--write", action="store_true",
                    help="write it to src/pipeclog/data/variables.md instead of printing it")
    a = ap.parse_args(argv)
    text = data_dictionary()
    if a.write:
        out = Path(__file__).parents[1] / "data" / "variables.md"
        out.write_text(text)
        print(f"wrote {out}")
    else:
        print(text, end="")
    return 0


COMMANDS = {"simulate": cmd_simulate, "scene": cmd_scene, "config": cmd_config,
            "variables": cmd_variables, "warm": cmd_warm}


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    names = sorted(set(COMMANDS) | set(ELSEWHERE))
    if argv[:1] in (["--version"], ["-V"]):
        from pipeclog._version import __version__
        from pipeclog.data.io import git_commit

        print(f"pipeclog {__version__} (git {git_commit()})")
        return 0
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        print("commands: " + ", ".join(names))
        return 0
    cmd, rest = argv[0], argv[1:]
    if cmd in COMMANDS:
        return COMMANDS[cmd](rest)
    if cmd in ELSEWHERE:
        module = importlib.import_module(f"pipeclog.cli.{ELSEWHERE[cmd]}")
        return module.COMMANDS[cmd](rest) or 0
    print(f"pipeclog: unknown command {cmd!r}; commands: {', '.join(names)}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
