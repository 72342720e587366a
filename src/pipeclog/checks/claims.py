"""The claims of published.yaml checked one by one: load and validate the claims, open the
sweeps, measure each claim with its statistic kind and decide the verdict from its rule.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import yaml

from pipeclog.checks.data import NED, NotEnoughData
from pipeclog.checks.statistics import STATISTICS
from pipeclog.stats import intervals as stats

# the timestamp a netCDF history line starts with (CF: "<time>: <command>")
_STAMP = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ: ", re.M)


# --------------------------------------------------------------------------------- verdicts
def verdict(rule, published, measured, low, high):
    """(verdict, signed difference, reason) from the rule (see published.yaml's header)."""
    kind = rule["rule"]
    if measured is None or not np.isfinite(measured) or math.isnan(low) or math.isnan(high):
        return NED, None, "no finite estimate or interval"
    if kind == "within":
        # equivalence: the whole interval inside the band shows the claim; the whole interval
        # outside it refutes it; an interval across an edge of the band decides nothing
        tol = float(rule["tolerance"])
        p = float(published)
        if high < p - tol or low > p + tol:
            return "fail", measured - p, ""
        if low >= p - tol and high <= p + tol:
            return "pass", measured - p, ""
        return NED, measured - p, (f"the interval [{low:.4g}, {high:.4g}] crosses an edge of "
                                   f"the band [{p - tol:.4g}, {p + tol:.4g}]")
    if kind == "sign":
        m = float(rule.get("min_effect", 0.0))
        s = 1.0 if rule["direction"] == "positive" else -1.0
        a, b = sorted((s * low, s * high))
        if a > m:
            return "pass", s * measured - m, ""
        if b < m:
            return "fail", s * measured - m, ""
        return NED, s * measured - m, f"the interval contains {s * m:g}: the sign is unresolved"
    if kind in ("at_most", "at_least"):
        L = float(rule["limit"])
        shown, refuted = ((high <= L, low > L) if kind == "at_most" else (low >= L, high < L))
        if shown:
            return "pass", measured - L, ""
        if refuted:
            return "fail", measured - L, ""
        return NED, measured - L, f"the interval contains the limit {L:g}"
    raise ValueError(f"verdict rule {kind!r}: allowed within, sign, at_most, at_least")


# ----------------------------------------------------------------------------------- running
def load_claims(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    ids = [c["id"] for c in doc["claims"]]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ValueError(f"{path}: duplicate claim ids {sorted(dup)}")
    for c in doc["claims"]:
        kind = c["statistic"]["kind"]
        if kind not in STATISTICS:
            raise ValueError(f"{path}: claim {c['id']}: statistic kind {kind!r}; "
                             f"allowed {sorted(STATISTICS)}")
    return doc.get("defaults", {}), doc["claims"]


def sweep_files(paths):
    """{sweep name: path} from .nc files and folders of them."""
    out = {}
    for p in map(Path, paths):
        for f in sorted(p.glob("*.nc")) if p.is_dir() else [p]:
            if f.exists():
                out[f.stem] = f
    return out


def open_sweeps(files):
    import xarray as xr

    return {name: xr.load_dataset(f) for name, f in files.items()}


def check_claim(claim, sweeps, defaults):
    opts = {**{"min_trials": 10, "min_events": 10, "max_unhealthy_share": 0.05,
               "max_undecided_share": 0.05, "n_boot": stats.N_BOOT, "level": 0.95,
               "seed": stats.DEFAULT_SEED}, **defaults, **claim.get("options", {})}
    st = claim["statistic"]
    fn, needs = STATISTICS[st["kind"]]
    rng = stats.rng_for(opts["seed"], claim["id"])
    entry = {k: claim.get(k) for k in ("claim", "source", "figure", "published")}
    entry.update(statistic=st, rule=claim["verdict"])
    try:
        res = fn(claim, st, sweeps, opts, rng, needs)
    except NotEnoughData as e:
        entry.update(measured=None, low=None, high=None, verdict=NED, reason=str(e),
                     points=e.points)
        return entry
    v, diff, why = verdict(claim["verdict"], claim.get("published"), res["measured"],
                           res["low"], res["high"])
    entry.update(measured=res["measured"], low=res["low"], high=res["high"], verdict=v,
                 difference=diff, reason=why, data=res.get("data"), detail=res.get("detail"),
                 points=res.get("points"), focus=res.get("focus"))
    if res.get("points"):
        entry["trials_used"] = int(sum(p["n"] or 0 for p in res["points"]))
    if v == "fail":
        entry["explain"] = claim.get("explain", "")
        entry["disagreement"] = claim.get("disagreement", "")
        entry["diagnostics"] = res.get("diagnostics")
    return entry


def added_trials(doc):
    """{(sweep, D/d, mu, N): trials the decide loop added} from its trials file's content."""
    return {(name, round(float(r["D_over_d"]), 6), round(float(r["mu"]), 6), int(r["N"])):
            int(r["trials"]) - int(r.get("base", r["trials"]))
            for name, rows in (doc.get("trials") or {}).items() for r in rows}


def _relative(path):
    """A path relative to the working directory when it lies below it (no machine's absolute
    path in a committed report)."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def run_checks(claims_path, sweep_paths, level=0.95, decided=None):
    defaults, claims = load_claims(claims_path)
    defaults = {**defaults, "level": level}
    files = sweep_files(sweep_paths)
    sweeps = open_sweeps(files)
    meta = {"claims": _relative(claims_path), "sweeps": {}, "level": level}
    doc = {}
    if decided and Path(decided).exists():
        doc = yaml.safe_load(Path(decided).read_text()) or {}
        meta["decided"] = {"file": _relative(decided),
                           **{k: v for k, v in doc.items() if k != "trials"}}
    added = added_trials(doc)
    keys = ("title", "source", "config", "config_hash", "settings_hash", "engine_settings")
    for name, ds in sweeps.items():
        meta["sweeps"][name] = {"path": _relative(files[name]),
                                **{k: str(ds.attrs[k]) for k in keys if k in ds.attrs}}
        if "history" in ds.attrs:
            # the command that made the dataset, without the time it ran: the report of the
            # same datasets is then the same file, whenever it is made
            meta["sweeps"][name]["command"] = _STAMP.sub("", str(ds.attrs["history"]))
    results = {c["id"]: check_claim(c, sweeps, defaults) for c in claims}
    for r in results.values():
        keys = {(p["sweep"], p["D_over_d"], round(p["mu"], 6), p["N"])
                for p in r.get("points") or []}
        r["trials_added"] = int(sum(added.get(k, 0) for k in keys))
    return meta, results
