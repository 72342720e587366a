"""Measured wall times of whole commands, kept as outputs (``paper_checks/timings/*.json``) so
that the docs quote them from a file instead of from typing.

A record is made from the report of GNU time (``/usr/bin/time -v CMD 2> time.txt``), the
command it timed, the commit and the machine it ran on:

    pipeclog timing record main_command --time-v time.txt --command "..." \\
        --what "the README's main command, install included, on a fresh clone"

``docblocks`` renders every record into the docs' timing tables.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import re
from pathlib import Path

FOLDER = Path("paper_checks") / "timings"
NAME = re.compile(r"[a-z0-9_]+")  # a record's name (its file's stem)

# GNU time -v line label -> (record key, parser)
_FIELDS = {
    "User time (seconds)": ("user_s", float),
    "System time (seconds)": ("system_s", float),
    "Elapsed (wall clock) time (h:mm:ss or m:ss)": ("wall_s", None),
    "Maximum resident set size (kbytes)": ("max_rss_kb", int),
    "Exit status": ("exit_status", int),
}


def _clock(text: str) -> float:
    """'1:02:03.5' or '4:53.31' -> seconds."""
    parts = [float(p) for p in text.strip().split(":")]
    seconds = 0.0
    for p in parts:
        seconds = 60.0 * seconds + p
    return seconds


def parse_time_v(text: str) -> dict:
    """The fields of a GNU ``time -v`` report (wall, user and system seconds, peak resident
    memory, exit status). Raises ``ValueError`` naming what is missing."""
    out = {}
    for line in text.splitlines():
        label, _, value = line.strip().rpartition(": ")
        if label in _FIELDS:
            key, conv = _FIELDS[label]
            out[key] = _clock(value) if conv is None else conv(value)
    missing = [k for k, _ in _FIELDS.values() if k not in out]
    if missing:
        raise ValueError(f"not a GNU time -v report: no {', '.join(missing)} line "
                         "(run the command as /usr/bin/time -v CMD 2> FILE)")
    return out


def machine() -> str:
    """'AMD EPYC ..., 2 cores, 24 GiB' from /proc (the platform's name where it has none)."""
    model, mem = platform.processor() or platform.machine(), ""
    try:
        cpu = Path("/proc/cpuinfo").read_text()
        m = re.search(r"^model name\s*:\s*(.+)$", cpu, re.M)
        model = m.group(1).strip() if m else model
        kb = re.search(r"^MemTotal:\s*(\d+) kB", Path("/proc/meminfo").read_text(), re.M)
        mem = f", {int(kb.group(1)) / 2**20:.0f} GiB" if kb else ""
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores{mem}"


def record(name: str, time_v: str, command: str, what: str, commit: str,
           folder: Path = FOLDER) -> Path:
    """Write ``folder/name.json`` from a ``time -v`` report; returns its path. A failed
    command (non-zero exit status) is refused: its time measures nothing."""
    if not NAME.fullmatch(name):
        raise ValueError(f"timing name {name!r}: allowed lower-case letters, digits and _")
    fields = parse_time_v(Path(time_v).read_text())
    if fields["exit_status"] != 0:
        raise ValueError(f"{time_v}: the command exited with status {fields['exit_status']}; "
                         "a failed run's time is not recorded")
    rec = dict(name=name, what=what, command=command, commit=commit, machine=machine(),
               date=datetime.date.today().isoformat(), **fields)
    from pipeclog.data import io

    return io.write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n",
                         Path(folder) / f"{name}.json")


def load(folder: Path = FOLDER) -> dict[str, dict]:
    """{name: record} of every timing record in ``folder``."""
    return {p.stem: json.loads(p.read_text()) for p in sorted(Path(folder).glob("*.json"))}


def minutes(seconds: float) -> str:
    """'4 min 53 s', '52 s', '1 h 02 min'."""
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"
