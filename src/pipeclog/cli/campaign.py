"""``pipeclog archive | decide | publish``: the campaign's commands (arguments in SI units;
each parses its options here and calls the pipeline).

    pipeclog archive pack|status|restore ...   the campaign archive (pipeclog.data.archive)
    pipeclog decide --configfile F ...         the decide loop (pipeclog.pipeline.decide)
    pipeclog publish --name N --pairs ...      the showcase (pipeclog.pipeline.publish)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from pipeclog.data import archive, io
from pipeclog.data.cache import CacheError
from pipeclog.pipeline import campaign, configs, decide, publish, verify


def archive_main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="pipeclog archive", description=archive.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("pack", help="archive finished chunk files")
    p.add_argument("--part", required=True, help="the part's name (config campaign.parts)")
    p.add_argument("--output", required=True, help="the archive, DIR/NAME.npz")
    p.add_argument("--bulk-at", default="{}",
                   help='points whose bulk contacts are kept, as JSON {sweep: {coordinate: '
                   'values}}, e.g. {"mu_scan": {"D_over_d": [2.7]}}')
    p.add_argument("--allow-dirty", action="store_true",
                   help="archive chunks made from a checkout with uncommitted changes")
    p.add_argument("chunks", nargs="+", help="chunk netCDF files")
    s = sub.add_parser("status", help="which parts of a campaign are archived")
    s.add_argument("--archive", required=True, help="the archive folder")
    s.add_argument("--parts", nargs="*", default=[],
                   help="the config's parts, each NAME, NAME=HOURS (projected core-hours) or "
                   "NAME=HOURS@HASH+HASH... (with the settings hashes the config asks for: an "
                   "archive of other hashes is reported stale)")
    r = sub.add_parser("restore", help="restore every archived chunk at once (before a run "
                       "that assembles a campaign: far faster than one job a chunk)")
    r.add_argument("--archive", required=True, help="the archive folder")
    r.add_argument("--chunks", required=True,
                   help="the run's chunk folder, results/<name>/chunks; chunks already "
                   "there are left as they are")
    v = sub.add_parser("verify", help="simulate a fixed sample of the archived trials again "
                       "and compare them with the archive exactly (pipeclog.pipeline.verify)")
    v.add_argument("--archive", required=True, help="the archive folder")
    v.add_argument("--per-part", type=int, default=3,
                   help="grid points re-simulated per archive (part), one trial each (>= 1)")
    v.add_argument("--out", help="write the verification's table here (markdown)")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "verify":
            if a.per_part < 1:
                ap.error(f"--per-part {a.per_part}: allowed >= 1")
            if not Path(a.archive).is_dir():
                raise CacheError(f"--archive {a.archive}: no such folder")
            result = verify.verify(a.archive, a.per_part)
            text = verify.report_text(result, a.archive)
            if a.out:
                verify.write_report(result, a.archive, a.out)
            print(text.splitlines()[2])
            if result["mismatches"]:
                print(text[text.index("\nMismatch") + 1:], end="", file=sys.stderr)
                return 1
            return 0
        if a.cmd == "restore":
            if not Path(a.archive).is_dir():
                raise CacheError(f"--archive {a.archive}: no such folder")
            done, there = archive.restore_all(a.archive, a.chunks)
            print(f"{a.chunks}: {done} chunks restored from {a.archive}, {there} already there")
        elif a.cmd == "pack":
            index = archive.pack(a.chunks, a.output, part=a.part, bulk_at=json.loads(a.bulk_at),
                         allow_dirty=a.allow_dirty)
            print(f"wrote {a.output}: {len(index['chunks'])} chunks")
        else:
            names, projected, hashes = [], {}, {}
            for p in a.parts:
                name, _, rest = p.partition("=")
                names.append(name)
                hours, _, hs = rest.partition("@")
                if hours:
                    projected[name] = float(hours)
                if hs:
                    hashes[name] = hs.split("+")
            print(campaign.status(a.archive, names, projected, hashes))
    except (CacheError, io.DatasetError, json.JSONDecodeError) as err:
        print(f"archive: {err}", file=sys.stderr)
        return 1
    return 0


def decide_main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="pipeclog decide",
        description="Add trials where a paper claim is undecided, look again, and stop when "
        "every claim is decided, after decide.looks looks, or at decide.budget_core_seconds "
        "(core-seconds, estimated from each point's measured cost per trial).")
    ap.add_argument("--configfile", nargs="*", default=None,
                    help="config file(s), as for snakemake (default: config/config.yaml)")
    ap.add_argument("--cores", type=int, default=2, help="cores for snakemake (default 2)")
    ap.add_argument("--report", default=None,
                    help="the report the checks rule writes (default: "
                    "results/<name>/paper_checks/report.json of the config's run name)")
    ap.add_argument("--restart", action="store_true",
                    help="forget the trials file and start again from the first look")
    ap.add_argument("--looks-now", type=int, default=None, metavar="K",
                    help="take at most K looks in this run, then pause: the trials planned "
                    "after the last are written to the trials file, not simulated, and the "
                    "next run (without --restart) goes on with them; for a campaign whose "
                    "added trials are archived between looks (config/README.md)")
    ap.add_argument("snakemake_args", nargs=argparse.REMAINDER,
                    help="after --: more snakemake arguments")
    a = ap.parse_args(argv)
    if a.looks_now is not None and a.looks_now < 1:
        ap.error(f"--looks-now {a.looks_now}: need at least 1 look")
    try:
        return decide.run(a.configfile, a.cores, a.report, a.restart, a.looks_now,
                          a.snakemake_args)
    except configs.ConfigError as err:
        ap.error(str(err))


def publish_main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="pipeclog publish", description=publish.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--name", required=True, help="the run name (results/<name>/)")
    ap.add_argument("--configs", nargs="+", default=[], help="the config files of the run")
    ap.add_argument("--datasets", nargs="+", default=[],
                    help="sweep datasets whose recorded commits the manifest names")
    ap.add_argument("--pairs", nargs="+", required=True, metavar="PATH",
                    help="source and destination, alternating")
    ap.add_argument("--allow-dirty", action="store_true",
                    help="publish datasets made from a tree with uncommitted changes")
    ap.add_argument("--compare", metavar="REPORT", default=None,
                    help="copy nothing: compare each source with its destination (the "
                    "committed showcase; pipeclog.pipeline.showcase), write the comparison to "
                    "REPORT (Markdown) and print its summary")
    args = ap.parse_args(argv)
    if len(args.pairs) % 2:
        ap.error("--pairs: an even number of paths (source destination ...)")
    pairs = list(zip(args.pairs[::2], args.pairs[1::2], strict=True))
    if args.compare:
        from pipeclog.pipeline import showcase

        result = showcase.compare(pairs)
        Path(args.compare).write_text(showcase.report_text(result, args.name))
        print(f"pipeclog: this run against the committed showcase: {showcase.summary(result)}")
        return 0
    try:
        for m in publish.publish(pairs, args.name, args.configs, args.datasets, args.allow_dirty):
            print(f"wrote {m}")
    except ValueError as err:
        print(err, file=sys.stderr)
        return 2
    from pipeclog.pipeline import docblocks

    try:  # the docs' numbers, from what was published
        for block in docblocks.update(Path(".")):
            print(f"rewrote {block}")
    except docblocks.DocError as err:
        # the files are published (a failed job would have them deleted); the test suite
        # fails on the stale docs until `pipeclog docs` can write them
        print(f"pipeclog publish: published, but the docs' generated numbers were not "
              f"rewritten: {err}", file=sys.stderr)
    return 0


COMMANDS = {"archive": archive_main, "decide": decide_main, "publish": publish_main}
