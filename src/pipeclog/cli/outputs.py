"""``pipeclog probe | figure | check``: the commands that make the outputs a run shows (each
parses its options here and calls the package).

    pipeclog probe NAME --out P.nc             a probe run (pipeclog.model.probes)
    pipeclog figure ID --inputs ... --out ...  one figure (pipeclog.figures)
    pipeclog check --sweeps ... --out DIR      the checks' report (pipeclog.checks)
"""

from __future__ import annotations

import argparse
import json
import sys

from pipeclog import figures
from pipeclog.checks import claims, report
from pipeclog.model import probes
from pipeclog.model.protocol import DEFAULT_SEED


def probe_main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="pipeclog probe",
        description="Run one probe (single trials with snapshots at the times the paper's "
        "force-network figures show) into a netCDF file.")
    ap.add_argument("probe", choices=probes.PROBES,
                    help="which probe: " + ", ".join(probes.PROBES))
    ap.add_argument("--block", default="{}", help="the config's probes: block, as JSON")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED,
                    help=f"the config's seed (default {DEFAULT_SEED})")
    ap.add_argument("--out", required=True, help="the probe dataset to write (.nc)")
    args = ap.parse_args(argv)
    from pipeclog._numba import say_if_compiling

    say_if_compiling()  # a cold kernel cache: say that it compiles, once
    probes.write_probe(args.probe, args.out, json.loads(args.block), seed=args.seed)
    print(f"wrote {args.out}")
    return 0


def figure_main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="pipeclog figure",
                                 description="Draw one figure from its datasets.")
    ap.add_argument("figure", choices=sorted([*figures.FIGURES, figures.SWEEP_FIGURE.id]),
                    metavar="ID",
                    help="figure id (fig2a, ...; 'sweep': J(D/d) of any one sweep dataset)")
    ap.add_argument("--inputs", nargs="+", required=True, help="datasets, in the figure's order")
    ap.add_argument("--out", nargs="+", required=True, help="output files (.png, .pdf, .gif)")
    args = ap.parse_args(argv)
    for p in figures.render(args.figure, args.inputs, args.out):
        print(f"wrote {p}")
    return 0


def check_main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="pipeclog check", description=report.DESCRIPTION)
    ap.add_argument("--sweeps", nargs="+", default=["results/paper/sweeps"],
                    help="sweep datasets (.nc) or folders of them")
    ap.add_argument("--claims", default="paper_checks/published.yaml")
    ap.add_argument("--out", default="paper_checks", help="folder for report.md, report.json")
    ap.add_argument("--strict", action="store_true", help="exit 1 when any claim fails")
    ap.add_argument("--level", type=float, default=0.95,
                    help="confidence level of every interval (1), in (0, 1): 1 - alpha/looks "
                         "under the decide loop")
    ap.add_argument("--configs", nargs="*", default=None,
                    help="the config file(s) of the run, named in the report's header")
    ap.add_argument("--decided", default=None,
                    help="the decide loop's trials file, to count the trials it added per claim")
    a = ap.parse_args(argv)
    if not 0.0 < a.level < 1.0:
        ap.error(f"--level {a.level}: allowed 0 < level < 1")
    meta, results = claims.run_checks(a.claims, a.sweeps, level=a.level, decided=a.decided)
    if a.configs:
        meta["configs"] = a.configs
    report.write_report(meta, results, a.out)
    counts = {v: sum(r["verdict"] == v for r in results.values()) for v in report.VERDICTS}
    print(f"paper checks: {counts} -> {a.out}/report.md")
    fails = [k for k, r in results.items() if r["verdict"] == "fail"]
    for k in fails:
        r = results[k]
        print(f"FAIL {k}: measured {r['measured']:.4g} [{r['low']:.4g}, {r['high']:.4g}], "
              f"published {r['published']}", file=sys.stderr)
    return 1 if (a.strict and fails) else 0


COMMANDS = {"probe": probe_main, "figure": figure_main, "check": check_main}
