"""The decide loop: more trials exactly where a paper claim is undecided, until every claim is
decided, the looks are used up or the budget is spent.

    pipeclog decide [--configfile config/config.yaml] [--cores 2] [--restart]

One look is one run of ``snakemake paper_checks`` (simulations that are missing, then the
report). After a look, each claim whose verdict is "not enough data" names the grid points
its statistic used (``points`` in report.json; for an onset, ``focus``: the points within
0.05 of its interval) and asks for their trials doubled (in whole chunks, at most
``decide.max_trials_per_point``); the cost of an ask is ``core_seconds_per_trial`` measured at
each point times the trials added. Claims are served cheapest first, whole or not at all, and
a look spends at most an equal share of what is left of ``decide.budget_core_seconds`` over
the looks left, so that one costly claim cannot take the budget of all the others. The
added trials are written to ``decide.trials_file`` ({sweep: [{D_over_d, mu, N, trials,
base}]}); every run of the config reads that file
(``pipeclog.pipeline.configs.apply_decided``), so a fresh clone reproduces the report.
Added trials have the indices after the existing ones and seeds from their index, so a point
refined later equals one run with all its trials at once.

A long campaign takes its looks one run at a time (``--looks-now 1``): the run stops after
its look with the next look's trials written to the file and not simulated, so that they can
be simulated and archived as parts of their own (``pipeclog.data.archive``) before the next run,
which goes on from the file as if never stopped.

Sequential rule: at most ``decide.looks`` looks, every interval of every look at level
1 - alpha / looks (Bonferroni over the looks), so the chance that any look's interval misses
its true value is at most alpha however the loop stops. The level is fixed by the config, not
by how many looks the loop ends up taking.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from pipeclog.pipeline import configs, grid


def _read(path):
    p = Path(path)
    return (yaml.safe_load(p.read_text()) or {}) if p.exists() else {}


def _write(path, doc):
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + ".tmp")
    header = ("# Trials added by the decide loop (pipeclog decide; pipeclog.pipeline.decide "
              "explains it).\n"
              "# Read by every run of the config that names this file (decide.trials_file).\n")
    tmp.write_text(header + yaml.safe_dump(doc, sort_keys=False))
    os.replace(tmp, p)


def plan(report, config, spent, budget, looks_left=1):
    """The trials to add after a look: (rows {sweep: [row]}, cost, per-claim notes).

    ``report``: report.json's claims; ``config``: the prepared config (trials file merged).
    Each undecided claim asks for its points' trials doubled; claims are served cheapest
    first, whole or not at all, so that one costly claim cannot starve the others, and one
    look spends at most an equal share of what is left of the budget over the looks left.
    A point shared by two claims is paid once.
    """
    cap = int(config["decide"]["max_trials_per_point"])
    share = (budget - spent) / max(1, looks_left)
    asks, notes = {}, {}
    for cid, r in report.items():
        if r["verdict"] != "not enough data":
            continue
        pts = r.get("focus") or r.get("points") or []
        if not pts:
            notes[cid] = f"cannot be decided by more trials: {r.get('reason')}"
            continue
        asks[cid] = {}
        for p in pts:
            key = (p["sweep"], round(float(p["D_over_d"]), 6), round(float(p["mu"]), 6),
                   int(p["N"]))
            asks[cid][key] = p.get("core_seconds_per_trial")
    known = [c for a in asks.values() for c in a.values() if c]
    fallback = sum(known) / len(known) if known else None

    def addition(key, c):
        name, x, mu, N = key
        sweep = config["sweeps"].get(name)
        if sweep is None:
            return None
        now = grid.trials_at(sweep, x, mu, N)
        chunk = int(sweep["chunk"])
        new = min(cap, max(now + chunk, int(math.ceil(2 * now / chunk)) * chunk))
        c = c or fallback
        if new <= now or c is None:
            return None
        return {"D_over_d": x, "mu": mu, "N": N, "trials": new,
                "base": grid.trials_for(sweep, N)}, (new - now) * c

    wanted = {}
    for cid, pts in asks.items():
        adds = {k: addition(k, c) for k, c in pts.items()}
        adds = {k: v for k, v in adds.items() if v is not None}
        if not adds:
            notes[cid] = f"its points are at the cap of {cap} trials or have no measured cost"
            continue
        wanted[cid] = adds
    rows, cost, paid = {}, 0.0, set()
    for cid in sorted(wanted, key=lambda c: sum(v[1] for v in wanted[c].values())):
        extra = sum(v[1] for k, v in wanted[cid].items() if k not in paid)
        if cost + extra > share:
            notes[cid] = "budget"
            continue
        cost += extra
        for k, (row, _) in wanted[cid].items():
            if k not in paid:
                paid.add(k)
                rows.setdefault(k[0], []).append(row)
    return rows, cost, notes


def merge(old, new):
    """Trials file rows: ``new`` totals replace those of the same point in ``old``."""
    out = {k: list(v) for k, v in (old or {}).items()}
    for name, rows in new.items():
        keep = {(r["D_over_d"], r["mu"], r["N"]): r for r in out.get(name, [])}
        for r in rows:
            keep[(r["D_over_d"], r["mu"], r["N"])] = r
        out[name] = sorted(keep.values(), key=lambda r: (r["mu"], r["N"], r["D_over_d"]))
    return out


def _config(files):
    """The config as snakemake sees it: the files merged in order, validated, defaults."""
    return configs.validate_files(files, decided=False)


def run_snakemake(configfiles, cores, extra):
    exe = shutil.which("snakemake", path=str(Path(sys.executable).parent)) or "snakemake"
    cmd = [exe, "paper_checks", "--cores", str(cores), *extra]
    if configfiles:
        cmd += ["--configfile", *configfiles]
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def run(configfiles=None, cores: int = 2, report=None, restart: bool = False,
        looks_now: int | None = None, snakemake_args=()) -> int:
    """The loop: a look (the workflow with its checks' report) after another, each adding
    trials where claims are undecided, until every claim is decided, after ``decide.looks``
    looks, when the budget is spent, or, with ``looks_now``, after that many looks of this
    run (paused: the next run goes on). Returns an exit status."""
    files = configfiles or ["config/config.yaml"]
    config = _config(files)
    dec = config["decide"]
    if not dec.get("trials_file"):
        raise configs.ConfigError(
            "config key decide.trials_file: not set (the loop needs a file of its own to "
            "write the trials it adds to, e.g. paper_checks/decided.yaml)")
    path = Path(dec["trials_file"])
    results = Path(grid.results_dir(config))
    report_path = Path(report) if report else results / "paper_checks" / "report.json"
    state = {} if restart else _read(path)
    looks, budget = int(dec["looks"]), float(dec["budget_core_seconds"])
    extra = [x for x in snakemake_args if x != "--"]
    look = first = int(state.get("looks_taken", 0))
    spent = float(state.get("core_seconds_estimated", 0.0))
    doc = {"looks": looks, "alpha": dec["alpha"], "budget_core_seconds": budget,
           "looks_taken": look, "trials_added": state.get("trials_added", 0),
           "core_seconds_estimated": spent, "stopped": None, "notes": {},
           "history": state.get("history", []),
           "trials": state.get("trials", {})}
    _write(path, doc)
    while True:
        run_snakemake(configfiles, cores, extra)
        look += 1
        doc["looks_taken"] = look
        text = report_path.read_text()
        # each look's report kept apart (results/<name>/decide/look<k>.json): what it saw
        keep = results / "decide" / f"look{look}.json"
        keep.parent.mkdir(parents=True, exist_ok=True)
        keep.write_text(text)
        report = json.loads(text)["claims"]
        undecided = [c for c, r in report.items() if r["verdict"] == "not enough data"]
        print(f"look {look} of {looks}: {len(undecided)} undecided {undecided}", flush=True)
        if not undecided:
            doc["stopped"] = "every claim decided"
            break
        if look >= looks:
            doc["stopped"] = f"after the last of {looks} looks"
            break
        cfg = configs.apply_decided(_config(files), path)
        rows, cost, notes = plan(report, cfg, spent, budget, looks_left=looks - look)
        doc["notes"] = notes
        if not rows:
            doc["stopped"] = "budget spent" if "budget" in notes.values() else "nothing to add"
            break
        spent += cost
        doc["history"] = [*doc.get("history", []),
                          {"look": look, "undecided": undecided, "core_seconds": round(cost, 1),
                           "points": sum(map(len, rows.values()))}]
        doc["trials"] = merge(doc["trials"], rows)
        doc["trials_added"] = sum(r["trials"] - r["base"] for rs in doc["trials"].values()
                                  for r in rs)
        doc["core_seconds_estimated"] = round(spent, 1)
        paused = looks_now is not None and look - first >= looks_now
        if paused:
            doc["stopped"] = (f"paused after look {look} (--looks-now): the trials it added "
                              "are not simulated yet")
        _write(path, doc)
        print(f"  adding trials at {sum(map(len, rows.values()))} points, ~{cost:.0f} core-s "
              f"(total {spent:.0f} of {budget:.0f})", flush=True)
        if paused:
            print(f"decide: {doc['stopped']}; run again to go on", flush=True)
            return 0
    _write(path, doc)
    run_snakemake(configfiles, cores, extra)  # the report again, with the final state
    print(f"decide: stopped ({doc['stopped']}) after {look} looks; {doc['trials_added']} "
          f"trials added, ~{spent:.0f} core-s", flush=True)
    return 0

