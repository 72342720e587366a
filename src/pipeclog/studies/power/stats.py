"""The power study's statistics: its jobs' runs -> the study dataset, and the verdicts.

Measured per (setting, scene), against the scene's reference on the pairs of trials both
decided: J with its Wilson 95% interval; dJ = J - J_ref with Newcombe's paired interval
(stats.newcombe_paired_difference); the discordant share (pairs whose outcomes differ) with
its Wilson interval and the exact McNemar p-value of "no change in J"; two-sample
Kolmogorov-Smirnov statistics and p-values of the packing fraction phi_b, the bed height
h_p_i (m) and the arch angle theta (deg; clogged trials with an arch) against the
reference's; the cost in core-seconds per trial. A setting meets the precision target at a
scene when the half-width of its dJ interval is at most ``target_half_width``; the trials
it would need there follow from its discordant share (n ~ s (z / w)^2, s the discordant
share: the variance of a paired difference of outcomes is s - dJ^2).

``summarize(datasets, block)`` gives the study dataset (registry table ``power``,
src/pipeclog/data/variables.yaml; dims (setting, scene)). The verdicts (rules fixed before
the run): ``verdict`` (equivalent, differs, not resolved), ``passes_deterministic`` (the
errors that need no sampling, pipeclog.studies.accuracy, and the overlaps).
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr
from scipy import stats as sps

from pipeclog.data import io
from pipeclog.stats.intervals import Z95, newcombe_paired_difference, paired_counts, wilson
from pipeclog.studies.accuracy import arch_error
from pipeclog.studies.power.design import (
    block_with_defaults,
    engine_of,
    reference_of,
    scene_N,
    scene_settings,
    trials_of,
)

DEG = 180.0 / np.pi
DISTRIBUTIONS = ("phi_b", "h_p_i", "theta")
TABLE = "power"  # the registry table of the study dataset
ARCH_TOLERANCE = 1e-3  # largest |mu_sim - mu_c| / mu_c a recommended setting may have
OVERLAP_LIMIT = 0.01  # largest interpenetration over d a recommended setting may have


def _per_trial(datasets, block, partial=False):
    """{setting: {scene: {variable: values by trial index}}}, cost per (setting, scene).
    Every (setting, scene) must hold the trials the block asks for, unless ``partial``."""
    data: dict = {}
    cpu: dict = {}
    for ds in datasets:
        sid = ds.attrs["setting"]
        for k in ds.scene.values:
            k = int(k)
            row = data.setdefault(sid, {}).setdefault(k, {})
            sel = ds.sel(scene=k)
            trials = sel.trial.values.astype(int)
            for name in ("outcome", "phi_b", "h_p_i", "theta_left", "theta_right",
                         "arch_found", "max_penetration", "max_residual_discharge"):
                vals = sel[name].values if name in sel else np.full(len(trials), np.nan)
                row.setdefault(name, {}).update(zip(trials.tolist(), vals.tolist(),
                                                    strict=True))
            c = cpu.setdefault(sid, {}).setdefault(k, [0.0, 0])
            c[0] += float(sel["cpu_seconds"].values)
            c[1] += len(trials)
    for k in range(len(block["scenes"])):
        for sid in scene_settings(block, k):
            have = len(data.get(sid, {}).get(k, {}).get("outcome", {}))
            want = trials_of(block, sid, k)
            if have != want and not partial:
                raise ValueError(f"power: setting {sid}, scene {k}: {have} trials of {want}")
    return data, cpu


def _theta(row, idx):
    th = 0.5 * (np.array([row["theta_left"][i] for i in idx])
                + np.array([row["theta_right"][i] for i in idx])) * DEG
    ok = (np.array([row["outcome"][i] for i in idx]) == 1) & (
        np.array([row["arch_found"][i] for i in idx]) == 1) & np.isfinite(th)
    return th[ok]


def _ks(a, b):
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    r = sps.ks_2samp(a, b)
    return float(r.statistic), float(r.pvalue)


def summarize(datasets, block: dict | None = None, partial: bool = False) -> xr.Dataset:
    """The study dataset: per (setting, scene) J, dJ against the reference with its paired
    interval, the discordant share, McNemar's p, KS statistics, cost (module docstring).
    ``partial``: an interim summary of the jobs there are (a setting or scene without trials
    gives NaN; attribute ``trials_of_asked`` says how many of the asked trials it holds)."""
    block = block_with_defaults(block)
    data, cpu = _per_trial(datasets, block, partial)
    sids = list(block["settings"])
    S = len(block["scenes"])
    z = Z95
    w = float(block["target_half_width"])
    names = ("n_pairs", "J", "J_low", "J_high", "J_ref", "dJ", "dJ_low", "dJ_high",
             "half_width", "discordant", "discordant_low", "discordant_high", "mcnemar_p",
             "trials_needed", "cost", "max_penetration", "undecided", "theta_shift",
             "phi_b_shift")
    out = {n: np.full((len(sids), S), np.nan) for n in names}
    ks = {(n, m): np.full((len(sids), S), np.nan) for n in DISTRIBUTIONS for m in ("D", "p")}
    for a, sid in enumerate(sids):
        for k in range(S):
            if sid not in scene_settings(block, k):
                continue  # not run at this scene: NaN
            row = data.get(sid, {}).get(k)
            rrow = data.get(reference_of(block, k), {}).get(k)
            if row is None or rrow is None:
                continue  # partial: no trials yet (NaN)
            idx = sorted(set(row["outcome"]) & set(rrow["outcome"]))
            if not idx:
                continue  # partial: no trial in both yet (NaN)
            oa = np.array([row["outcome"][i] for i in idx])
            ob = np.array([rrow["outcome"][i] for i in idx])
            e, f, g, h = paired_counts(oa, ob)
            n = e + f + g + h
            allo = np.array(list(row["outcome"].values()))
            dec = np.isin(allo, (0, 1))
            kk, nn = int(np.sum(allo == 1)), int(dec.sum())
            out["J"][a, k] = kk / nn if nn else np.nan
            out["J_low"][a, k], out["J_high"][a, k] = wilson(kk, nn)
            out["J_ref"][a, k] = (e + g) / n if n else np.nan
            d, lo, hi = newcombe_paired_difference(e, f, g, h)
            out["n_pairs"][a, k] = n
            out["dJ"][a, k], out["dJ_low"][a, k], out["dJ_high"][a, k] = d, lo, hi
            out["half_width"][a, k] = 0.5 * (hi - lo)
            s = (f + g) / n if n else np.nan
            out["discordant"][a, k] = s
            out["discordant_low"][a, k], out["discordant_high"][a, k] = wilson(f + g, n)
            out["mcnemar_p"][a, k] = (float(sps.binomtest(f, f + g, 0.5).pvalue)
                                      if f + g > 0 else 1.0)
            out["trials_needed"][a, k] = math.ceil(max(s - d * d, 0.0) * (z / w) ** 2)
            c, t = cpu[sid][k]
            out["cost"][a, k] = c / t
            out["max_penetration"][a, k] = np.nanmax(list(row["max_penetration"].values()))
            out["undecided"][a, k] = float(np.mean(allo == 2))
            for name in ("phi_b", "h_p_i"):
                va = [row[name][i] for i in row[name]]
                vb = [rrow[name][i] for i in rrow[name]]
                ks[(name, "D")][a, k], ks[(name, "p")][a, k] = _ks(va, vb)
            ta, tb = _theta(row, sorted(row["outcome"])), _theta(rrow, sorted(rrow["outcome"]))
            ks[("theta", "D")][a, k], ks[("theta", "p")][a, k] = _ks(ta, tb)
            if len(ta) and len(tb):
                out["theta_shift"][a, k] = float(np.mean(ta) - np.mean(tb))
            pa = np.array([row["phi_b"][i] for i in idx], float)
            pb = np.array([rrow["phi_b"][i] for i in idx], float)
            out["phi_b_shift"][a, k] = float(np.nanmean(pa) - np.nanmean(pb))
    sc = block["scenes"]
    res = xr.Dataset(coords={
        "setting": ("setting", np.array(sids, dtype=object)),
        "scene": ("scene", np.arange(S)),
        "D_over_d": ("scene", np.array([float(s["D_over_d"]) for s in sc])),
        "mu": ("scene", np.array([float(s["mu"]) for s in sc])),
        "N": ("scene", np.array([scene_N(block, k) for k in range(S)])),
        "reference": ("scene", np.array([reference_of(block, k) for k in range(S)],
                                        dtype=object)),
    })
    for name, arr in out.items():
        res[name] = (("setting", "scene"), arr)
    for (name, m), arr in ks.items():
        res[f"ks_{name}_{m}"] = (("setting", "scene"), arr)
    res["engine_settings"] = ("setting", np.array(
        [json.dumps(engine_of(block, s).as_dict(), sort_keys=True) for s in sids], dtype=object))
    io.annotate(res, TABLE)
    res.attrs = io.provenance_attrs(
        "pipeclog power study: candidate settings against a reference, paired trials",
        reference=block["reference"], N=int(block["N"]), d=float(block["d"]),
        target_half_width=w, equivalence_margin=float(block["equivalence_margin"]),
        block=block,
        job_commits=sorted({ds.attrs.get("git_commit", "") for ds in datasets}),
    )
    if partial:
        have = sum(len(r["outcome"]) for rows in data.values() for r in rows.values())
        asked = sum(trials_of(block, sid, k) for k in range(S) for sid in scene_settings(
            block, k))
        res.attrs["trials_of_asked"] = f"{have} of {asked}"
    return res



def is_preset(ds, sid) -> bool:
    """A shipped preset as it is (no override)."""
    spec = json.loads(ds.attrs["block"])["settings"][sid] or {}
    return set(spec) <= {"preset", "trials"}


def verdict(ds, a, scenes=None) -> str:
    """'equivalent': at every scene the 95% interval of dJ lies inside +-margin; 'differs': at
    some scene McNemar's p is below 0.05 / scenes (Bonferroni over the scenes); otherwise
    'not resolved' (the intervals are too wide to say either). ``scenes``: a mask, to judge
    on those scenes only (e.g. one N)."""
    margin = float(ds.attrs["equivalence_margin"])
    if str(ds.setting.values[a]) == ds.attrs["reference"]:
        return "reference"
    m = compared(ds, a)
    if scenes is not None:
        m = m & np.asarray(scenes, bool)
    if not m.any():
        return "not compared"
    if np.any(ds["mcnemar_p"].values[a][m] < 0.05 / m.sum()):
        return "differs"
    if np.all((ds["dJ_low"].values[a][m] >= -margin) & (ds["dJ_high"].values[a][m] <= margin)):
        return "equivalent"
    return "not resolved"


def compared(ds, a) -> np.ndarray:
    """The scenes where setting a ran against a reference other than itself."""
    sid = str(ds.setting.values[a])
    refs = (ds.reference.values if "reference" in ds.coords
            else np.full(ds.sizes["scene"], ds.attrs["reference"]))
    return np.isfinite(ds["dJ"].values[a]) & (np.array([str(r) for r in refs]) != sid)


def order(ds) -> list[int]:
    """Presets first (in the config's order), then the candidates, the reference last."""
    sids = [str(s) for s in ds.setting.values]
    ref = ds.attrs["reference"]
    return ([i for i, s in enumerate(sids) if is_preset(ds, s) and s != ref]
            + [i for i, s in enumerate(sids) if not is_preset(ds, s) and s != ref]
            + [sids.index(ref)])




def worst_scene(ds, a):
    """Index of the compared scene with the largest |dJ|."""
    return int(np.argmax(np.where(compared(ds, a), np.abs(ds["dJ"].values[a]), -1.0)))


def cost_at(ds, a, N=None) -> float:
    """Mean cost (core-s per trial) of setting a over its scenes at N (default the block's)."""
    N = int(ds.attrs["N"]) if N is None else N
    Ns = ds.N.values if "N" in ds.coords else np.full(ds.sizes["scene"], int(ds.attrs["N"]))
    c = ds["cost"].values[a][Ns == N]
    c = c[np.isfinite(c)]
    return float(c.mean()) if len(c) else float("nan")




def passes_deterministic(ds, acc, a) -> tuple[bool, str]:
    """(passes, why not): every arch threshold within ARCH_TOLERANCE of its static balance,
    overlaps below OVERLAP_LIMIT d, no undecided trial."""
    sid = str(ds.setting.values[a])
    why = []
    if acc and sid in acc and not arch_error(acc[sid]) <= ARCH_TOLERANCE:
        why.append("an arch threshold off its static balance")
    if np.nanmax(ds["max_penetration"].values[a]) / float(ds.attrs["d"]) >= OVERLAP_LIMIT:
        why.append(f"overlaps of {OVERLAP_LIMIT:.0%} of d or more")
    if np.nanmax(ds["undecided"].values[a]) > 0:
        why.append("undecided trials")
    return not why, ", ".join(why)
