"""The archive verified, not trusted: archived trials simulated again and compared exactly.

A chunk restored from the campaign archive (``pipeclog.data.archive``) stands for trials
simulated at some commit; the same trials simulated now, from the settings, seed and point the
chunk's provenance records, must give the same numbers. ``sample`` picks the trials to check
by a fixed rule, so every run checks the same ones: in every archive (a campaign part), the
chunks are ordered by key and grouped by grid point, ``per_part`` points are taken evenly
spaced over that order (the first and the last among them), and of each the first chunk's
first trial. ``verify`` simulates each sampled trial afresh and compares every variable the
archive keeps of it, at the precision it keeps it (floats as float32, integers exactly, the
arch and bulk contacts of that trial sample by sample). A mismatch is reported with the
trial, its point, its part and its settings: an archive that no longer re-simulates at HEAD
means the engine changed without its settings hash changing, which is a bug to trace, never a
tolerance to widen.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from pipeclog.data import archive, cache, io
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import EngineSettings
from pipeclog.model.soft import SoftSettings
from pipeclog.pipeline.chunks import SCENE, simulate_chunk


def _point_of(entry: dict) -> tuple:
    c = entry["coords"]
    return (c["d"], c["D_over_d"], c["mu"], c["N"])


def _spaced(n: int, m: int) -> list[int]:
    """``m`` of the indices 0..n-1, evenly spaced, the first and the last among them."""
    if m >= n:
        return list(range(n))
    if m == 1:
        return [0]
    return sorted({round(k * (n - 1) / (m - 1)) for k in range(m)})


def sample(archive_dir, per_part: int = 3) -> list[dict]:
    """The trials to re-simulate, by the fixed rule of the module docstring: one dict per
    trial with the archive (``npz``), the part, the chunk's key and index entry, the trial."""
    out = []
    for jp in sorted(Path(archive_dir).glob("*.json")):
        index = archive.load_index(jp)
        by_point: dict[tuple, list[dict]] = {}
        for e in sorted(index["chunks"], key=lambda e: e["key"]):
            by_point.setdefault(_point_of(e), []).append(e)
        points = list(by_point)
        for k in _spaced(len(points), per_part):
            e = by_point[points[k]][0]
            first = int(Path(e["key"]).stem.rsplit("_t", 1)[1].split("-")[0])
            out.append({"npz": str(jp.with_name(index["archive"])), "part": index["part"],
                        "key": e["key"], "entry": e, "trial": first})
    return out


def _settings_of(attrs: dict):
    spec = json.loads(attrs["engine_settings"])
    if spec.pop("model", "rigid") == "soft":
        return SoftSettings(**spec)
    return EngineSettings(**spec)


def resimulate(item: dict):
    """The sampled trial simulated now, as a one-trial chunk dataset, from the provenance its
    archived chunk records (point, engine settings, seed, observable groups)."""
    a = item["entry"]["attrs"]
    d, D_over_d, mu, N = _point_of(item["entry"])
    scene = {k: int(a[k]) if k == "dimension" else a[k] for k in SCENE if k in a}
    point = PipePoint(float(d), float(D_over_d), float(mu), int(N),
                      mu_w=float(a["mu_w"]) if "mu_w" in a else None, **scene)
    return simulate_chunk(point, [item["trial"]], _settings_of(a), sweep=str(a.get("sweep", "")),
                          seed=int(a["seed"]), observables=str(a["observables"]).split(),
                          threads=1)


def _trial_values(ds, name: str, position: int) -> np.ndarray:
    """A variable's values for the trial at ``position`` of a chunk: its value over ``trial``,
    or its ragged samples whose instance is that trial."""
    da = ds[name]
    if da.dims == ("trial",):
        return np.atleast_1d(da.values[position])
    sample_dim = da.dims[0]
    return da.values[ds[f"{sample_dim}_instance"].values == position]


def _kept(values: np.ndarray) -> np.ndarray:
    """Values at the precision the archive keeps them, as the restored dataset holds them."""
    return cache.packed(values).astype(values.dtype)


def compare(item: dict, fresh) -> list[str]:
    """The variables whose archived values differ from the fresh simulation's (each with the
    first differing value)."""
    kept = archive.restore(item["npz"], "chunks/" + item["key"])
    position = int(np.flatnonzero(kept["trial"].values == item["trial"])[0])
    bad = []
    for name in item["entry"]["variables"]:
        old = _trial_values(kept, name, position)
        new = _kept(np.asarray(_trial_values(fresh, name, 0)))
        same = old.shape == new.shape and np.array_equal(old, new, equal_nan=True)
        if not same:
            where = next((i for i, (x, y) in enumerate(zip(old, new, strict=False))
                          if not (x == y or (x != x and y != y))), min(len(old), len(new)))
            shown = (f"archived {old[where] if where < len(old) else '(none)'}, now "
                     f"{new[where] if where < len(new) else '(none)'}")
            bad.append(f"{name} ({len(old)} vs {len(new)} values; first difference: {shown})")
    return bad


def verify(archive_dir, per_part: int = 3) -> dict:
    """Re-simulate the sample and compare. Returns {"checked": [...], "mismatches": [...],
    "cpu_seconds": ...}; each mismatch names the trial, point, part, settings and variables."""
    checked, mismatches = [], []
    cpu0 = time.process_time()
    for item in sample(archive_dir, per_part):
        bad = compare(item, resimulate(item))
        a = item["entry"]["attrs"]
        d, D_over_d, mu, N = _point_of(item["entry"])
        row = {"part": item["part"], "sweep": a.get("sweep", ""), "d": d, "D_over_d": D_over_d,
               "mu": mu, "N": N, "trial": item["trial"], "settings_hash": a["settings_hash"],
               "made_at": str(a.get("git_commit", ""))[:10],
               "variables": len(item["entry"]["variables"]), "match": not bad}
        checked.append(row)
        if bad:
            mismatches.append({**row, "engine_settings": a["engine_settings"],
                               "differences": bad})
    return {"checked": checked, "mismatches": mismatches,
            "cpu_seconds": time.process_time() - cpu0}


def report_text(result: dict, archive_dir) -> str:
    """The verification as markdown: one row per re-simulated trial, the mismatches spelled
    out."""
    rows = result["checked"]
    ok = sum(r["match"] for r in rows)
    lines = [
        "# The archive, re-simulated",
        "",
        f"{ok} of {len(rows)} archived trials of `{Path(archive_dir).as_posix()}` simulated again "
        f"give the archived numbers exactly (every variable kept, at its kept precision), "
        f"{result['cpu_seconds']:.0f} CPU s (pipeline.verify: the sample's rule).",
        "",
        "| part | sweep | d (m) | D/d | mu | N | trial | settings hash | made at | variables | "
        "match |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        lines.append(f"| {r['part']} | {r['sweep']} | {r['d']:g} | {r['D_over_d']:g} | "
                     f"{r['mu']:g} | {r['N']} | {r['trial']} | {r['settings_hash']} | "
                     f"{r['made_at']} | {r['variables']} | {'yes' if r['match'] else 'NO'} |")
    for m in result["mismatches"]:
        lines += ["", f"Mismatch: part {m['part']}, sweep {m['sweep']}, D/d = {m['D_over_d']:g}, "
                  f"mu = {m['mu']:g}, N = {m['N']}, trial {m['trial']}, settings hash "
                  f"{m['settings_hash']} ({m['engine_settings']}):",
                  *(f"- {d}" for d in m["differences"])]
    return "\n".join(lines) + "\n"


def write_report(result: dict, archive_dir, out) -> None:
    io.write_text(report_text(result, archive_dir), out)
