"""The studies' command lines: what the rules of workflow/rules/convergence.smk, power.smk and
studies.smk call, and `pipeclog bench`.

    pipeclog convergence run --block BLOCK.json --setting ID --out SETTING.nc [--seed S]
    pipeclog convergence report --block BLOCK.json --inputs SETTING.nc ... --nc OUT.nc
        --figure OUT.png --table OUT.md [--power P.nc --accuracy A.json [--power-against V.nc]]
    pipeclog power run --block BLOCK.json --job ID --out JOB.nc [--seed S] [--from-archive NPZ]
    pipeclog power report --block BLOCK.json --inputs JOB.nc ... --nc OUT.nc --table OUT.md
        [--against-nc V.nc]
    pipeclog accuracy --block BLOCK.json --out OUT.json
    pipeclog power-archive pack --archive DIR [--allow-dirty] JOB.nc ...
    pipeclog power-archive status --archive DIR --block BLOCK.json [--seed S]
    pipeclog power-archive interim --archive DIR --block BLOCK.json --table OUT.md
        [--seed S] [--reference SETTING]
    pipeclog contact-table --sweeps SWEEP.nc ... --out OUT.md
    pipeclog memory --n-scan NC --mu-scan NC --report MD --json JSON --figure PNG [PDF]
    pipeclog filling-beds --d D --D-over-d X ... --trials T --out NC
    pipeclog filling --sweeps NC ... [--beds NC] [--reference TSV] --report MD --json JSON
    pipeclog spheres --sweeps NC ... --figure PNG PDF --report MD --json JSON
        --figure PNG [PDF]
    pipeclog bench [--json] [--quick] [--accuracy PRESET] [--from-run RESULTS] ...

A BLOCK is a config's ``convergence:`` or ``power:`` block as a JSON file (``spec_text``;
rule study_block writes it) or inline (text starting with '{'); ``run`` computes its job's
spec from it (convergence.design.spec_of, power.design.spec_of), which is what the rule's
``spec`` param holds, so a job reruns exactly when its spec changes. ``COMMANDS`` maps each
command's name to a function of its argument list that returns the exit status; ``python -m
pipeclog.cli.studies <command> ...`` runs one.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path

from pipeclog.data import io
from pipeclog.model.protocol import DEFAULT_SEED


def spec_text(obj) -> str:
    """A spec or block as JSON text, its keys in their order (a block's order of knobs,
    settings and scenes is the study's): the rules' params and block files."""
    return json.dumps(obj, indent=1) + "\n"


def write_block(text: str, path, log=None) -> None:
    """Write a study's block file (rule study_block), saying so in ``log``."""
    io.write_text(text, path)
    if log is not None:
        io.write_text(f"wrote {path}\n", log)


def _json(arg: str):
    """A JSON file's content, or inline JSON (text starting with '{')."""
    return json.loads(arg if arg.lstrip().startswith("{") else Path(arg).read_text())


def _parser(prog: str, doc: str | None) -> argparse.ArgumentParser:
    return argparse.ArgumentParser(prog=prog, description=(doc or "").split("\n\n")[0])


def _runs(ap, what: str, key: str, example: str):
    """The subcommands ``run`` (one ``what`` of a block, named by ``--<key>``) and ``report``
    of ``ap``."""
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help=f"one {what} -> its runs dataset (pipeclog.studies.runner)")
    r.add_argument("--block", required=True, help="the config's block (JSON file)")
    r.add_argument(f"--{key}", required=True, help=f"the {what}'s id, e.g. {example}")
    r.add_argument("--seed", type=int, default=DEFAULT_SEED, help="the config's seed")
    r.add_argument("--threads", type=int, default=1, help="numba threads (1: cost = CPU time)")
    r.add_argument("--out", required=True, help="netCDF file to write")
    return r, sub.add_parser("report", help="the runs datasets -> the study dataset and report")


# ------------------------------------------------------------------ convergence
def cmd_convergence(argv) -> int:
    from pipeclog.studies import convergence

    ap = _parser("pipeclog convergence", convergence.__doc__)
    _, p = _runs(ap, "setting (every scene)", "setting", "dt-0.001")
    p.add_argument("--block", required=True, help="the config's convergence block (JSON file)")
    p.add_argument("--inputs", nargs="+", required=True)
    p.add_argument("--nc", required=True)
    p.add_argument("--figure", required=True)
    p.add_argument("--table", required=True)
    p.add_argument("--power", help="the power study's dataset (optional)")
    p.add_argument("--accuracy", help="its errors without sampling (pipeclog accuracy JSON)")
    p.add_argument("--power-against", help="the power study paired against the paper preset "
                                           "(pipeclog power report --against-nc; optional)")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        from pipeclog.studies import runner
        from pipeclog.studies.convergence import design

        spec = design.spec_of(_json(a.block), a.setting, a.seed)
        ds = runner.run_setting(spec, threads=a.threads)
        runner.write(ds, a.out)
        print(f"wrote {a.out}: setting {spec['setting']['id']}, "
              f"{float(ds.cpu_seconds.sum()):.1f} core-s")
        return 0
    import xarray as xr

    from pipeclog.studies import runner, speed_accuracy
    from pipeclog.studies.convergence import stats

    ds = stats.summarize([xr.load_dataset(path) for path in a.inputs], _json(a.block))
    runner.write(ds, a.nc, stats.TABLE)
    power_ds = xr.load_dataset(a.power) if a.power else None
    accuracy = json.loads(Path(a.accuracy).read_text())["settings"] if a.accuracy else None
    speed_accuracy.plot(ds, a.figure, power_ds, accuracy)
    vs = xr.load_dataset(a.power_against) if power_ds is not None and a.power_against else None
    io.write_text(speed_accuracy.text(ds, power_ds, accuracy, vs), a.table)
    print(f"wrote {a.nc}, {a.figure}, {a.table}")
    return 0


# ------------------------------------------------------------------ power
def cmd_power(argv) -> int:
    from pipeclog.studies import power

    ap = _parser("pipeclog power", power.__doc__)
    r, p = _runs(ap, "job (setting, scene, chunk)", "job", "paper/scene0-chunk1")
    r.add_argument("--from-archive", metavar="NPZ",
                   help="restore the job from this archive (power.store) instead of "
                        "simulating it; refused unless it holds the job with this spec")
    p.add_argument("--block", required=True, help="the config's power block (JSON file)")
    p.add_argument("--inputs", nargs="+", required=True, help="job datasets (.nc)")
    p.add_argument("--nc", required=True, help="study dataset to write (.nc)")
    p.add_argument("--table", required=True, help="markdown table to write")
    p.add_argument("--against-nc", help="also write the summary paired against the paper "
                                        "preset (design.second_view) to this .nc")
    a = ap.parse_args(argv)
    from pipeclog.studies import runner
    from pipeclog.studies.power import design

    if a.cmd == "run":
        block = design.block_with_defaults(_json(a.block))
        jobs = {design.job_id(*j): j for j in design.jobs(block)}
        if a.job not in jobs:
            ap.error(f"--job {a.job}: not a job of the block (e.g. {next(iter(jobs), '-')})")
        spec = design.spec_of(block, *jobs[a.job], a.seed)
    if a.cmd == "run" and a.from_archive:
        from pipeclog.studies.power import store

        try:
            ds = store.restore(a.from_archive, a.job, spec)
        except store.PowerArchiveError as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        runner.write(ds, a.out)
        return 0
    if a.cmd == "run":
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # cap hits and loud beds are in the data
            ds = runner.run_setting(spec, threads=a.threads, study="power")
        runner.write(ds, a.out)
        return 0
    import xarray as xr

    from pipeclog.studies.power import report, stats

    block = _json(a.block)
    sets = [xr.load_dataset(f) for f in a.inputs]
    res = stats.summarize(sets, block)
    text = report.table(res)
    if a.against_nc:
        other = design.second_view(block)
        if other is None:
            ap.error("--against-nc: the block runs no paper setting besides its reference")
        vs = stats.summarize(sets, design.against(block, other))
        runner.write(vs, a.against_nc, stats.TABLE)
        text += f"\n## Paired against `{other}`\n\n" + report.table(vs)
    runner.write(res, a.nc, stats.TABLE)
    io.write_text(text, a.table)
    return 0


def cmd_accuracy(argv) -> int:
    from pipeclog.studies import accuracy
    from pipeclog.studies.power import design

    ap = _parser("pipeclog accuracy", accuracy.__doc__)
    ap.add_argument("--block", required=True, help="the config's power block (JSON file)")
    ap.add_argument("--out", required=True, help="JSON file to write (numbers per setting)")
    a = ap.parse_args(argv)
    block = design.block_with_defaults(_json(a.block))
    doc = accuracy.document({sid: design.engine_of(block, sid) for sid in block["settings"]},
                            block=block)
    text = json.dumps(doc, indent=1, sort_keys=True, default=float, allow_nan=True)
    io.write_text(text + "\n", a.out)
    return 0


def cmd_power_archive(argv) -> int:
    from pipeclog.studies.power import interim, store

    ap = _parser("pipeclog power-archive", store.__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("pack", help="add job datasets to the setting archives")
    p.add_argument("--archive", required=True, help="archive directory (config power.archive)")
    p.add_argument("--allow-dirty", action="store_true",
                   help="accept jobs made from a checkout with uncommitted changes")
    p.add_argument("jobs", nargs="+", help="job datasets (.nc) of rule power_chunk")
    for name, text in (("status", "which jobs of a power block are archived"),
                       ("interim", "per-scene table over the archived jobs (a study not yet "
                                   "finished)")):
        s = sub.add_parser(name, help=text)
        s.add_argument("--archive", required=True,
                       help="archive directory (config power.archive)")
        s.add_argument("--block", required=True, help="the config's power block (JSON file)")
        s.add_argument("--seed", type=int, default=DEFAULT_SEED, help="the config's seed")
    t = sub.choices["interim"]
    t.add_argument("--table", required=True, help="markdown file to write")
    t.add_argument("--reference", help="pair every scene against this setting instead of the "
                                       "study's reference (e.g. paper)")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "pack":
            skipped: list = []
            for npz in store.pack(a.jobs, a.archive, allow_dirty=a.allow_dirty,
                                  skipped=skipped):
                print(npz)
            if skipped:
                print(f"left out {len(skipped)} job(s) restored from the archive",
                      file=sys.stderr)
        elif a.cmd == "interim":
            text, _ = interim.interim(a.archive, _json(a.block), a.seed, a.reference)
            io.write_text(text, a.table)
        else:
            print(store.status(a.archive, _json(a.block), a.seed))
    except store.PowerArchiveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


# ------------------------------------------------------------------ contact model, bench
def cmd_contact_table(argv) -> int:
    from pipeclog.studies import contact

    ap = argparse.ArgumentParser(prog="pipeclog contact-table", description=contact.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweeps", nargs="+", required=True,
                    help="sweep datasets: a rigid warm start, optionally a rigid cold start, "
                    "soft variants (any order)")
    ap.add_argument("--out", required=True, help="Markdown file to write")
    a = ap.parse_args(argv)
    try:
        datasets = [io.open_dataset(p, kind="sweep") for p in a.sweeps]
        names = [str(ds.attrs.get("sweep", "?")) for ds in datasets]
        text = contact.table(datasets, names)
    except (io.DatasetError, ValueError) as err:
        print(f"contact_study: {err}", file=sys.stderr)
        return 1
    io.write_text(text, a.out)
    print(f"wrote {a.out}")
    return 0


def cmd_memory(argv) -> int:
    from pipeclog.studies.memory import figure, report

    ap = argparse.ArgumentParser(prog="pipeclog memory", description=report.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-scan", required=True, help="the n_scan sweep dataset (.nc)")
    ap.add_argument("--mu-scan", required=True, help="the mu_scan sweep dataset (.nc)")
    ap.add_argument("--report", required=True, help="Markdown report to write")
    ap.add_argument("--json", required=True, help="JSON of every number, to write")
    ap.add_argument("--figure", nargs="+", required=True, help="figure files (.png, .pdf)")
    a = ap.parse_args(argv)
    try:
        n_scan = io.open_dataset(a.n_scan, kind="sweep")
        mu_scan = io.open_dataset(a.mu_scan, kind="sweep")
        result = report.analyse(n_scan, mu_scan)
    except (io.DatasetError, ValueError, KeyError) as err:
        print(f"pipeclog memory: {err}", file=sys.stderr)
        return 1
    report.write(result, a.report, a.json)
    for p in figure.plot(n_scan, mu_scan, result, a.figure):
        print(f"wrote {p}")
    print(f"wrote {a.report}, {a.json}")
    return 0


def cmd_filling_beds(argv) -> int:
    from pipeclog.studies.filling import packing

    ap = argparse.ArgumentParser(prog="pipeclog filling-beds", description=packing.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--d", type=float, default=0.01, help="disk diameter in m (default 0.01)")
    ap.add_argument("--D-over-d", dest="D_over_d", type=float, nargs="+", required=True,
                    help="pipe widths over disk diameter (dimensionless, > 1)")
    ap.add_argument("--trials", type=int, default=32,
                    help="beds per filling and D/d, the sweeps' trials 0 ... T-1 (default 32)")
    ap.add_argument("--out", required=True, help="netCDF file to write")
    a = ap.parse_args(argv)
    if a.trials < 1:
        ap.error(f"--trials={a.trials}: must be >= 1")
    from pipeclog._numba import say_if_compiling

    say_if_compiling()
    try:
        ds = packing.beds(a.d, a.D_over_d, a.trials)
    except ValueError as err:
        from pipeclog.cli.commands import as_option

        ap.error(as_option(str(err)))
    io.write_dataset(ds, a.out, study="packing")
    print(f"wrote {a.out}")
    return 0


def cmd_filling(argv) -> int:
    from pipeclog.studies.filling import figure, report

    ap = argparse.ArgumentParser(prog="pipeclog filling", description=report.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweeps", nargs="+", required=True,
                    help="the study's sweep datasets (.nc): each filling, d and wall friction")
    ap.add_argument("--beds", help="the beds (pipeclog filling-beds), for the pair correlation")
    ap.add_argument("--reference", help="an archive part's points table with the campaign's "
                    "mu_scan at two mu (paper_checks/campaign/mu_b.tsv): the size of a change "
                    "of mu itself")
    ap.add_argument("--report", required=True, help="Markdown report to write")
    ap.add_argument("--json", required=True, help="JSON of every number, to write")
    ap.add_argument("--figure", nargs="+", required=True, help="figure files (.png, .pdf)")
    a = ap.parse_args(argv)
    try:
        sweeps = {Path(p).stem: io.open_dataset(p, kind="sweep") for p in a.sweeps}
        beds = io.open_dataset(a.beds) if a.beds else None
        ref = report.read_reference(a.reference) if a.reference else None
        result = report.analyse(sweeps, beds, ref)
    except (io.DatasetError, ValueError, KeyError, OSError) as err:
        print(f"pipeclog filling: {err}", file=sys.stderr)
        return 1
    report.write(result, a.report, a.json)
    for p in figure.plot(result, beds, a.figure):
        print(f"wrote {p}")
    print(f"wrote {a.report}, {a.json}")
    return 0


def cmd_spheres(argv) -> int:
    from pipeclog.studies.spheres import figure, report

    ap = argparse.ArgumentParser(prog="pipeclog spheres", description=report.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweeps", nargs="+", required=True,
                    help="the study's sweep datasets of spheres (.nc), one friction each")
    ap.add_argument("--report", required=True, help="Markdown report to write")
    ap.add_argument("--json", required=True, help="JSON of every number, to write")
    ap.add_argument("--figure", nargs="+", required=True, help="figure files (.png, .pdf)")
    a = ap.parse_args(argv)
    try:
        sweeps = {Path(p).stem: io.open_dataset(p, kind="sweep") for p in a.sweeps}
        result = report.analyse(sweeps)
    except (io.DatasetError, ValueError, KeyError, OSError) as err:
        print(f"pipeclog spheres: {err}", file=sys.stderr)
        return 1
    report.write(result, a.report, a.json)
    for p in figure.plot(result, sweeps, a.figure):
        print(f"wrote {p}")
    print(f"wrote {a.report}, {a.json}")
    return 0


def cmd_bench(argv) -> int:
    from pipeclog.studies import bench

    ap = argparse.ArgumentParser(prog="pipeclog bench", description=bench.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (noisier)")
    ap.add_argument("--accuracy", default="paper", help="engine preset: fast, paper, fine")
    ap.add_argument("--from-run", metavar="RESULTS",
                    help="also price config/config.yaml point by point from a finished workflow "
                         "run: the Snakemake benchmark files of its simulate jobs under "
                         "RESULTS/benchmarks/simulate (e.g. results/paper)")
    ap.add_argument("--run-config", metavar="FILE",
                    help="the config of that run (default config/config.yaml): gives each "
                         "sweep's preset")
    ap.add_argument("--save-costs", metavar="FILE",
                    help="also write the measured seconds per trial by preset and N and the "
                         "job start-up to FILE (YAML), the cost model of the SLURM runtimes: "
                         "set jobs.cost_file: FILE in the config (run it on a compute node; "
                         "--accuracy fast measures the fast preset too when a config uses it)")
    a = ap.parse_args(argv)
    from pipeclog._numba import say_if_compiling

    say_if_compiling()  # a cold kernel cache: say that it compiles, once
    if a.from_run is not None and not (Path(a.from_run) / "benchmarks" / "simulate").is_dir():
        ap.error(f"--from-run {a.from_run}: no {Path(a.from_run) / 'benchmarks' / 'simulate'} "
                 "(run the workflow first)")
    from pipeclog.studies.bench import measure, printout, projection

    out = measure.run(a.quick, a.accuracy, a.from_run, a.run_config)
    if a.save_costs:
        import yaml

        Path(a.save_costs).write_text(
            "# pipeclog bench --save-costs: the cost model of the SLURM runtimes "
            "(pipeclog.pipeline.costs.runtime_minutes)\n"
            + yaml.safe_dump(projection.cost_model(out), sort_keys=False))
    print(json.dumps(out) if a.json else printout.report(out))
    return 0


COMMANDS = {
    "bench": cmd_bench,
    "convergence": cmd_convergence,
    "power": cmd_power,
    "accuracy": cmd_accuracy,
    "power-archive": cmd_power_archive,
    "contact-table": cmd_contact_table,
    "memory": cmd_memory,
    "filling-beds": cmd_filling_beds,
    "spheres": cmd_spheres,
    "filling": cmd_filling,
}


def main(argv=None) -> int:
    """``python -m pipeclog.cli.studies <command> ...``: one of COMMANDS."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        print(f"usage: python -m pipeclog.cli.studies {{{','.join(COMMANDS)}}} ...",
              file=sys.stderr)
        return 0 if argv[:1] in (["-h"], ["--help"]) else 2
    return COMMANDS[argv[0]](argv[1:]) or 0


if __name__ == "__main__":
    sys.exit(main())
