"""``pipeclog docs | timing``: the docs' generated numbers, and the timings they quote.

    pipeclog docs [--check]          rewrite (or check) every generated block of the docs
    pipeclog timing record NAME --time-v FILE --command CMD --what TEXT
                                     keep a GNU time -v report as paper_checks/timings/NAME.json
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pipeclog.pipeline import docblocks, timings


def docs_main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="pipeclog docs", description="Rewrite every generated block of README.md, "
        "docs/*.md and BENCHMARKS.md (between '<!-- generated: NAME -->' and "
        "'<!-- end generated -->') from the committed outputs that hold its numbers.")
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 naming each block that differs")
    ap.add_argument("--root", default=".", help="the project's root (default: here)")
    a = ap.parse_args(argv)
    try:
        stale = docblocks.update(Path(a.root), check=a.check)
    except (docblocks.DocError, OSError, KeyError) as err:
        print(f"pipeclog docs: {err}", file=sys.stderr)
        return 2
    verb = "stale" if a.check else "rewrote"
    for block in stale:
        print(f"{verb}: {block}", file=sys.stderr if a.check else sys.stdout)
    if not stale:
        print("pipeclog docs: every generated block is up to date")
    return 1 if (a.check and stale) else 0


def timing_main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="pipeclog timing", description="Keep the measured time of a whole command (a "
        "GNU time -v report) as paper_checks/timings/NAME.json, with the command, the "
        "commit and the machine, for the docs to quote.")
    ap.add_argument("action", choices=["record"], help="what to do")
    ap.add_argument("name", help="the record's name (lower-case letters, digits, _)")
    ap.add_argument("--time-v", required=True, metavar="FILE",
                    help="the report of /usr/bin/time -v (its stderr)")
    ap.add_argument("--command", required=True, help="the command that was timed, as typed")
    ap.add_argument("--what", required=True, help="what it is, for the docs' table")
    ap.add_argument("--commit", default=None,
                    help="the commit it ran at (default: this checkout's HEAD)")
    a = ap.parse_args(argv)
    from pipeclog.data.io import git_commit

    try:
        path = timings.record(a.name, a.time_v, a.command, a.what, a.commit or git_commit())
    except (ValueError, OSError) as err:
        print(f"pipeclog timing: {err}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


COMMANDS = {"docs": docs_main, "timing": timing_main}
