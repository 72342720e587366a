"""J with power: candidate settings against a reference, paired, hundreds of trials a scene.

The knob study (pipeclog.studies.convergence) screens every knob on 24 trials a scene, where sampling
alone moves J by ~0.07. This study (config block ``power:``, schema in
config/config.schema.yaml; the study config config/speed_accuracy.yaml) measures the few
settings a user would choose between (the presets, and candidates built from per-phase
settings) with enough trials to tell them apart:

* scenes: pipe points at one N; every setting runs the same trial indices (the same initial
  columns: a trial's seed depends only on its point and index), ``trials`` of them, or its
  own ``trials`` (a costly setting may run fewer: it is paired on the indices it has);
* settings: a ``preset`` (default ``paper``) with engine overrides, the per-phase ones
  (``deposition_dt``, ``deposition_tol``, ``deposition_check_every``,
  ``deposition_solver``) included; unless overridden, the discharge's step cap is scaled
  with dt and the deposition's with the deposition's dt, so every setting simulates the
  preset's durations; ``reference``: the id of the finest setting;
* jobs: one per (setting, scene, chunk of ``chunk`` trials), so a campaign can stop and go
  on, and its cost (CPU time of the batch, one thread) is measured per chunk.

Measured per (setting, scene), against the reference on the pairs of trials both decided:
J with its Wilson 95% interval; dJ = J - J_ref with Newcombe's paired interval
(stats.newcombe_paired_difference); the discordant share (pairs whose outcomes differ) with
its Wilson interval and the exact McNemar p-value of "no change in J"; two-sample
Kolmogorov-Smirnov statistics and p-values of the packing fraction phi_b, the bed height
h_p_i and the arch angle theta (clogged trials with an arch) against the reference's; the
cost in core-seconds per trial. A setting meets the precision target at a scene when the
half-width of its dJ interval is at most ``target_half_width``; the trials it would need
there follow from its discordant share (n ~ s (z / w)^2, s the discordant share: the
variance of a paired difference of outcomes is s - dJ^2).

Entry points: ``jobs(block)``, ``spec_of(block, setting, scene, chunk, seed)`` (the rule
``power_chunk``), ``run(spec)``, ``summarize(datasets, block)`` (results/<name>/power/
power.nc), ``table(summary)``; ``python -m pipeclog.studies.power {run,report}``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings

import numpy as np
import xarray as xr
from scipy import stats as sps

from pipeclog.data import io
from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.model.settings import PHASE_SETTINGS, EngineSettings, preset
from pipeclog.stats.intervals import (
    Z95,
    newcombe_paired_difference,
    paired_counts,
    wilson,
)
from pipeclog.studies import convergence

DEFAULTS = {
    "d": 0.01,
    "N": 50,
    # the knob study's scenes but D/d = 2.4, where J = 0 in every setting
    "scenes": convergence.DEFAULTS["scenes"][1:],
    "trials": 512,
    "chunk": 256,
    "reference": "reference",
    "settings": {
        "reference": {"solver": "nncg", "dt": 2.5e-4},
        "paper": {},
        "fast": {"preset": "fast"},
    },
    "target_half_width": 0.03,
    "equivalence_margin": 0.05,
    "archive": "",  # pipeclog.studies.power_archive: finished jobs kept in the repository
}
DEG = 180.0 / np.pi
DISTRIBUTIONS = ("phi_b", "h_p_i", "theta")


def block_with_defaults(block: dict | None) -> dict:
    out = json.loads(json.dumps(DEFAULTS))
    out.update(block or {})
    if out["reference"] not in out["settings"]:
        raise ValueError(f"power.reference={out['reference']!r}: not one of power.settings "
                         f"{sorted(out['settings'])}")
    for k, sc in enumerate(out["scenes"]):
        for sid in [sc.get("reference", out["reference"])] + list(sc.get("settings") or []):
            if sid not in out["settings"]:
                raise ValueError(f"power.scenes[{k}]: setting {sid!r} is not one of "
                                 f"power.settings {sorted(out['settings'])}")
    for sid in out["settings"]:
        if not sid.replace("_", "").replace("-", "").isalnum():
            raise ValueError(f"power.settings.{sid}: a setting id is letters, digits, _ and -")
        engine_of(out, sid)  # every setting builds (an unknown key or a bad value says so)
    return out


def engine_of(block: dict, sid: str) -> EngineSettings:
    """A setting's engine settings: its preset, its overrides, step caps scaled with dt."""
    spec = dict(block["settings"][sid] or {})
    spec.pop("trials", None)
    base = preset(spec.pop("preset", "paper"))
    fields = EngineSettings.__dataclass_fields__
    unknown = sorted(k for k in spec if k not in fields)
    if unknown:
        raise ValueError(f"power.settings.{sid}: unknown engine settings {unknown}")
    s = base.replace(**spec)
    if "max_discharge_steps" not in spec:
        s = s.replace(max_discharge_steps=max(1, round(base.max_discharge_steps * base.dt / s.dt)))
    if "max_settle_steps" not in spec:
        dep = s.deposition().dt
        s = s.replace(max_settle_steps=round(base.max_settle_steps
                                             * base.deposition().dt / dep))
    return s


def trials_of(block: dict, sid: str, scene: int | None = None) -> int:
    """A setting's trials at a scene: the scene's count (else the block's), capped by the
    setting's own count if it has one (a costly setting may run fewer)."""
    T = int(block["trials"])
    if scene is not None and "trials" in block["scenes"][scene]:
        T = int(block["scenes"][scene]["trials"])
    own = (block["settings"][sid] or {}).get("trials")
    return T if own is None else min(T, int(own))


def scene_settings(block: dict, scene: int) -> list[str]:
    """The settings run at a scene (its ``settings`` list, else every one), reference first."""
    sc = block["scenes"][scene]
    ids = list(sc.get("settings") or block["settings"])
    ref = reference_of(block, scene)
    return [ref] + [i for i in ids if i != ref]


def reference_of(block: dict, scene: int) -> str:
    return block["scenes"][scene].get("reference", block["reference"])


def scene_N(block: dict, scene: int) -> int:
    return int(block["scenes"][scene].get("N", block["N"]))


def chunk_of(block: dict, scene: int) -> int:
    """Trials per job at a scene (its own ``chunk``, else the block's): an N = 500 scene's jobs
    are kept short, so a session can stop and go on between them."""
    return int(block["scenes"][scene].get("chunk", block["chunk"]))


def jobs(block: dict) -> list[tuple[str, int, int]]:
    """(setting, scene index, chunk index) of every job, chunk by chunk."""
    block = block_with_defaults(block)
    out = []
    for sid in block["settings"]:
        for c in range(max(math.ceil(trials_of(block, sid, k) / chunk_of(block, k))
                           for k in range(len(block["scenes"])))):
            for k in range(len(block["scenes"])):
                if (sid in scene_settings(block, k)
                        and c * chunk_of(block, k) < trials_of(block, sid, k)):
                    out.append((sid, k, c))
    return out


def against(block: dict, reference: str) -> dict:
    """The block with every scene paired against ``reference`` (a setting of the block) in
    place of its own reference: the same jobs read from another side (a candidate against
    the ``paper`` preset rather than against the converged reference). A scene the
    reference did not run at gives no pairs."""
    block = block_with_defaults(block)
    if reference not in block["settings"]:
        raise ValueError(f"reference {reference!r}: not one of power.settings "
                         f"{sorted(block['settings'])}")
    out = json.loads(json.dumps(block))
    out["reference"] = reference
    for sc in out["scenes"]:
        sc.pop("reference", None)
    return out


def second_view(block: dict) -> str | None:
    """The setting the report also pairs every other against: ``paper`` (what a campaign
    would swap for a cheaper preset) when the block runs it and it is not the reference."""
    block = block_with_defaults(block)
    return ("paper" if "paper" in block["settings"] and block["reference"] != "paper"
            else None)


def job_id(sid: str, scene: int, chunk: int) -> str:
    return f"{sid}/scene{scene}-chunk{chunk}"


def spec_of(block: dict, sid: str, scene: int, chunk: int, seed: int = DEFAULT_SEED) -> dict:
    """What decides one job's dataset (the rule's params: a change reruns only it)."""
    block = block_with_defaults(block)
    size = chunk_of(block, scene)
    T = trials_of(block, sid, scene)
    start = chunk * size
    if not (0 <= start < T):
        raise ValueError(f"power: setting {sid} has no chunk {chunk} ({T} trials)")
    sc = block["scenes"][scene]
    overrides = dict(block["settings"][sid] or {})
    overrides.pop("trials", None)
    return {
        "setting": {"id": sid, "knob": "power", "value": sid, "overrides": overrides},
        "engine": engine_of(block, sid).as_dict(),
        "d": float(block["d"]),
        "N": scene_N(block, scene),
        "scenes": [[float(sc["D_over_d"]), float(sc["mu"])]],
        "scene_index": int(scene),
        "trial_start": int(start),
        "trials": int(min(size, T - start)),
        "seed": int(seed),
    }


def run(spec: dict, threads: int = 1) -> xr.Dataset:
    """One job: one setting, one scene, one chunk of trials (pipeclog.studies.convergence.run_setting
    with the trial indices from ``trial_start``)."""
    ds = convergence.run_setting(spec, threads=threads)
    ds = ds.assign_coords(scene=("scene", [int(spec["scene_index"])]))
    ds.attrs["title"] = f"pipeclog power study: setting {spec['setting']['id']}"
    return ds


# ------------------------------------------------------------------ statistics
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
    _units(res)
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


UNITS = {
    "n_pairs": ("1", "pairs of trials decided in both the setting and the reference"),
    "J": ("1", "clogging probability (clogged / decided)"),
    "J_low": ("1", "Wilson 95% lower limit of J"),
    "J_high": ("1", "Wilson 95% upper limit of J"),
    "J_ref": ("1", "the reference's J on the same pairs"),
    "dJ": ("1", "J - J_ref on the paired trials"),
    "dJ_low": ("1", "Newcombe paired 95% lower limit of dJ"),
    "dJ_high": ("1", "Newcombe paired 95% upper limit of dJ"),
    "half_width": ("1", "half the width of the dJ interval"),
    "discordant": ("1", "share of pairs whose outcomes differ"),
    "discordant_low": ("1", "Wilson 95% lower limit of the discordant share"),
    "discordant_high": ("1", "Wilson 95% upper limit of the discordant share"),
    "mcnemar_p": ("1", "exact McNemar p-value of dJ = 0"),
    "trials_needed": ("1", "pairs needed for the target half-width at this discordance"),
    "cost": ("s", "CPU time per trial, one thread (core-seconds per trial)"),
    "max_penetration": ("m", "largest interpenetration over the trials"),
    "undecided": ("1", "share of the setting's trials left undecided"),
    "theta_shift": ("degree", "mean arch angle minus the reference's (clogged trials with an "
                    "arch)"),
    "phi_b_shift": ("1", "mean packing fraction minus the reference's (paired trials)"),
}


def _units(ds):
    for name, (u, ln) in UNITS.items():
        ds[name].attrs.update(units=u, long_name=ln)
    for name in DISTRIBUTIONS:
        ds[f"ks_{name}_D"].attrs.update(units="1", long_name=f"two-sample KS statistic of "
                                        f"{name} against the reference")
        ds[f"ks_{name}_p"].attrs.update(units="1", long_name=f"KS p-value of {name}")
    ds["D_over_d"].attrs.update(units="1", long_name="pipe width over disk diameter")
    ds["mu"].attrs.update(units="1", long_name="friction coefficient")


# ------------------------------------------------------------------ the table
def _scene_label(ds, k):
    N = int(ds.N.values[k]) if "N" in ds.coords else int(ds.attrs["N"])
    own = "" if N == int(ds.attrs["N"]) else f", N={N}"
    ref = str(ds.reference.values[k]) if "reference" in ds.coords else ds.attrs["reference"]
    vs = "" if ref == ds.attrs["reference"] else f" (against {ref})"
    return f"D/d={ds.D_over_d.values[k]:g}, mu={ds.mu.values[k]:g}{own}{vs}"


def table(ds: xr.Dataset) -> str:
    """Markdown: one row per setting and scene, the reference's J beside each."""
    ref = ds.attrs["reference"]
    w = float(ds.attrs["target_half_width"])
    lines = [
        f"Reference: `{ref}`. N = {ds.attrs['N']}, d = {ds.attrs['d']} m. Paired on the "
        "trials decided in both. Columns: **J** [Wilson 95%]; **dJ** = J - J_ref "
        "[Newcombe paired 95%]; **disc.**: discordant share [Wilson 95%]; **p**: exact "
        "McNemar; **n**: pairs; **need**: pairs for a half-width of "
        f"{w:g} at this discordance; **KS p** of phi_b / theta against the reference; "
        "**cost**: core-s per trial.",
        "",
        "| setting | scene | J | dJ | disc. | p | n | need | KS p phi_b / theta | cost |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for a, sid in enumerate(ds.setting.values):
        for k in range(ds.sizes["scene"]):
            if not np.isfinite(ds["J"].values[a, k]):
                continue  # not run at this scene
            v = {n: float(ds[n].values[a, k]) for n in ds.data_vars
                 if ds[n].dims == ("setting", "scene") and ds[n].dtype.kind == "f"}
            ok = v["half_width"] <= w + 1e-12
            lines.append(
                f"| {sid} | {_scene_label(ds, k)} | {v['J']:.3f} [{v['J_low']:.3f}, "
                f"{v['J_high']:.3f}] | {v['dJ']:+.3f} [{v['dJ_low']:+.3f}, "
                f"{v['dJ_high']:+.3f}]{'' if ok else ' (wide)'} | {v['discordant']:.3f} "
                f"[{v['discordant_low']:.3f}, {v['discordant_high']:.3f}] | "
                f"{v['mcnemar_p']:.3g} | {int(v['n_pairs'])} | {int(v['trials_needed'])} | "
                f"{v['ks_phi_b_p']:.2g} / {v['ks_theta_p']:.2g} | {v['cost']:.3f} |")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ verdicts and report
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


def _min(x) -> float:
    x = np.asarray(x, float)
    return float(np.min(x[np.isfinite(x)])) if np.isfinite(x).any() else float("nan")


def _maxabs(x) -> float:
    """The entry of largest magnitude (sign kept); NaN if none is finite."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    return float(x[np.argmax(np.abs(x))]) if len(x) else float("nan")


def _worst(ds, a):
    """Index of the compared scene with the largest |dJ|."""
    return int(np.argmax(np.where(compared(ds, a), np.abs(ds["dJ"].values[a]), -1.0)))


def _cost(ds, a, N=None) -> float:
    """Mean cost (core-s per trial) of setting a over its scenes at N (default the block's)."""
    N = int(ds.attrs["N"]) if N is None else N
    Ns = ds.N.values if "N" in ds.coords else np.full(ds.sizes["scene"], int(ds.attrs["N"]))
    c = ds["cost"].values[a][Ns == N]
    c = c[np.isfinite(c)]
    return float(c.mean()) if len(c) else float("nan")


def _other_Ns(ds) -> list[int]:
    Ns = ds.N.values if "N" in ds.coords else [int(ds.attrs["N"])]
    return sorted({int(n) for n in Ns} - {int(ds.attrs["N"])})


def summary_table(ds, acc: dict | None) -> str:
    """Markdown: one row per setting, presets first: cost, dJ at its worst scene, the widest
    half-width, discordance, KS, overlap, the deterministic errors and the verdict."""
    from pipeclog.studies.accuracy import _arch_text

    d = float(ds.attrs["d"])
    others = _other_Ns(ds)
    cost_cols = "".join(f" cost (N = {n}) |" for n in others)
    lines = [f"| setting | cost (core-s, N = {ds.attrs['N']}) |{cost_cols} worst dJ [95%] "
             "(scene) | widest half-width | discordant | phi_b shift (KS p) | "
             "theta shift, deg (KS p) | overlap / d | undecided | arch threshold error | "
             "step velocity error | verdict |",
             "|---|---|" + "---|" * len(others) + "---|---|---|---|---|---|---|---|---|---|"]
    for a in order(ds):
        sid = str(ds.setting.values[a])
        m = compared(ds, a)
        r = (acc or {}).get(sid)
        det = (f"{_arch_text(r)} | {r['step_velocity']:.1e}" if r else "– | –")
        costs = "".join(f" {_cost(ds, a, n):.2f} |" if np.isfinite(_cost(ds, a, n))
                        else " – |" for n in others)
        if m.any():
            k = _worst(ds, a)
            hw, disc = ds["half_width"].values[a][m], ds["discordant"].values[a][m]
            errs = (f"{ds['dJ'].values[a][k]:+.3f} [{ds['dJ_low'].values[a][k]:+.3f}, "
                    f"{ds['dJ_high'].values[a][k]:+.3f}] ({_scene_label(ds, k)}) | "
                    f"{np.max(hw):.3f} | {np.min(disc):.2f}-{np.max(disc):.2f} | "
                    f"{_maxabs(ds['phi_b_shift'].values[a][m]):+.4f} "
                    f"({_min(ds['ks_phi_b_p'].values[a][m]):.2g}) | "
                    f"{_maxabs(ds['theta_shift'].values[a][m]):+.2f} "
                    f"({_min(ds['ks_theta_p'].values[a][m]):.2g})")
        else:
            errs = "– | – | – | – | –"
        pen = np.nanmax(ds["max_penetration"].values[a]) / d
        und = np.nanmax(ds["undecided"].values[a])
        lines.append(
            f"| {'**' + sid + '**' if is_preset(ds, sid) else sid} | {_cost(ds, a):.3f} |"
            f"{costs} {errs} | {pen:.1e} | {und:.3f} | {det} | {verdict(ds, a)} |")
    return "\n".join(lines) + "\n"


def section(ds, acc: dict | None, vs: xr.Dataset | None = None) -> str:
    """The power study's part of paper_checks/speed_accuracy.md; ``vs``: the same jobs
    summarized against ``second_view`` (against_section)."""
    block = json.loads(ds.attrs["block"])
    w = float(ds.attrs["target_half_width"])
    margin = float(ds.attrs["equivalence_margin"])
    S = ds.sizes["scene"]
    met = [str(ds.setting.values[a]) for a in order(ds) if compared(ds, a).any()
           and np.all(ds["half_width"].values[a][compared(ds, a)] <= w + 1e-12)]
    settings_text = "; ".join(
        f"`{sid}`: " + (", ".join(f"{k} = {v}" for k, v in (spec or {}).items()) or
                        "preset paper") for sid, spec in block["settings"].items())
    out = [
        "## Presets and candidates, with power",
        "",
        f"Generated by `snakemake -c2 power` (`pipeclog.studies.power`, `pipeclog.studies.accuracy`, git "
        f"{ds.attrs.get('git_commit', '?')[:10]}; jobs from git "
        f"{', '.join(c[:10] for c in json.loads(ds.attrs['job_commits']))}). "
        f"N = {ds.attrs['N']}, d = {ds.attrs['d']} m; scenes "
        + ", ".join(_scene_label(ds, k) for k in range(S))
        + f"; trials per scene: {block['trials']} (or the setting's or the scene's own "
        "count), the same "
        "trial indices (the same initial columns) in every setting. Settings: "
        + settings_text + ". Step caps scale with dt so every setting simulates the same "
        "durations.",
        "",
        f"Verdicts (fixed before the run): **equivalent**: at every scene the 95% interval of "
        f"dJ = J - J_ref lies inside +-{margin:g}; **differs**: at some scene the exact "
        "McNemar p < 0.05/m (m: the scenes where the setting was compared; Bonferroni); "
        "otherwise **not resolved**. A scene may have its own N, trials, settings and "
        "reference (named in its label). "
        f"Precision target: half-width <= {w:g} at every scene, met by: "
        + (", ".join(f"`{m}`" for m in met) if met else "none") + ".",
        "",
        summary_table(ds, acc),
        "Columns: cost is the mean over the scenes at that N of the CPU time per trial (one "
        "thread); "
        "worst dJ is at the scene where |dJ| is largest, with Newcombe's paired interval; "
        "discordant: the range over the scenes of the share of paired trials whose outcomes "
        "differ; phi_b and theta shifts: the mean minus the reference's at the scene where "
        "it is largest in magnitude (phi_b over the paired trials, theta over the clogged "
        "trials with an arch), with the smallest two-sample Kolmogorov-Smirnov p-value over "
        "the scenes (uncorrected; at D/d = 2.7 the arch angle spreads over 0.01 deg, so a "
        "shift of 0.1 deg is a tiny p); overlap: the largest "
        "interpenetration over every trial; undecided: the largest share of undecided trials "
        "over the scenes; arch threshold error and step velocity error: below (no sampling).",
        "",
        "### What follows (rules fixed before the run)",
        "",
        f"A setting may be used for J when its verdict is **equivalent** and it passes the "
        f"deterministic checks: every arch threshold within {ARCH_TOLERANCE:g} (relative) of "
        f"its static balance, overlaps below {OVERLAP_LIMIT:.0%} of d, no undecided trial.",
        "",
        *recommend(ds, acc),
        "",
        *([against_section(vs, acc)] if vs is not None else []),
        "### Per scene",
        "",
        table(ds),
    ]
    if acc:
        from pipeclog.studies.accuracy import COLUMNS
        from pipeclog.studies.accuracy import table as acc_table

        out += [
            "### Errors that need no sampling",
            "",
            "`pipeclog.studies.accuracy`: " + "; ".join(f"**{k}**: {v}" for k, v in COLUMNS.items())
            + ". Recorded steps: the paper preset's hardest steps (most sweeps) of an N = 50 "
            "trial (deposition and discharge) and an N = 200 deposition at D/d = 2.6, "
            "mu = 0.4, each solved again from its warm start with the setting's solver "
            "settings at the recording's dt, against our Gauss-Seidel to tol = 1e-10. The "
            "impulses of a hyperstatic bed are not unique (several force networks give the "
            "same motion): their error can be large where the velocities agree.",
            "",
            acc_table(acc),
        ]
    return "\n".join(out) + "\n"


ARCH_TOLERANCE = 1e-3  # largest |mu_sim - mu_c| / mu_c a recommended setting may have
OVERLAP_LIMIT = 0.01  # largest interpenetration over d a recommended setting may have


def passes_deterministic(ds, acc, a) -> tuple[bool, str]:
    """(passes, why not): every arch threshold within ARCH_TOLERANCE of its static balance,
    overlaps below OVERLAP_LIMIT d, no undecided trial."""
    from pipeclog.studies.accuracy import arch_error

    sid = str(ds.setting.values[a])
    why = []
    if acc and sid in acc and not arch_error(acc[sid]) <= ARCH_TOLERANCE:
        why.append("an arch threshold off its static balance")
    if np.nanmax(ds["max_penetration"].values[a]) / float(ds.attrs["d"]) >= OVERLAP_LIMIT:
        why.append(f"overlaps of {OVERLAP_LIMIT:.0%} of d or more")
    if np.nanmax(ds["undecided"].values[a]) > 0:
        why.append("undecided trials")
    return not why, ", ".join(why)


def recommend(ds, acc) -> list[str]:
    """The rules (fixed before the run) applied: per setting, whether it may be used for J,
    and the cheapest candidate to ship as a preset: a setting that is not a preset, whose
    verdict is 'equivalent', that passes the deterministic checks (passes_deterministic) and
    costs less than the paper preset."""
    lines = []
    paper_cost = next((_cost(ds, a) for a in range(ds.sizes["setting"])
                       if str(ds.setting.values[a]) == "paper"), np.inf)
    ship = []
    for a in order(ds):
        sid = str(ds.setting.values[a])
        if sid == ds.attrs["reference"]:
            continue
        v = verdict(ds, a)
        ok, why = passes_deterministic(ds, acc, a)
        lines.append(f"- `{sid}` ({_cost(ds, a):.3f} core-s per trial): J {v}"
                     + ("" if ok else f"; fails the deterministic checks: {why}") + ".")
        if not is_preset(ds, sid) and v == "equivalent" and ok and _cost(ds, a) < paper_cost:
            ship.append((_cost(ds, a), sid))
    if ship:
        lines.append(f"- Shipped as a preset: `{min(ship)[1]}` (the cheapest candidate that is "
                     "equivalent to the reference, passes the deterministic checks and costs "
                     "less than `paper`).")
    else:
        lines.append("- No candidate is equivalent to the reference, passes the deterministic "
                     "checks and costs less than `paper`: no new preset.")
    return lines


def against_section(vs: xr.Dataset, acc: dict | None) -> str:
    """The same jobs paired against another setting (``second_view``: the paper preset):
    dJ per scene, and per N whether a setting may stand in for it, by the same rules."""
    ref = vs.attrs["reference"]
    S = vs.sizes["scene"]
    Ns = vs.N.values if "N" in vs.coords else np.full(S, int(vs.attrs["N"]))
    margin = float(vs.attrs["equivalence_margin"])
    w = float(vs.attrs["target_half_width"])
    rows = [a for a in order(vs) if str(vs.setting.values[a]) != ref and compared(vs, a).any()]
    head = " | ".join(_scene_label(vs, k) for k in range(S))
    lines = [
        f"### Against the `{ref}` preset",
        "",
        f"The same jobs paired against `{ref}` (what a campaign would swap for a cheaper "
        f"setting): dJ = J - J_{ref} [Newcombe paired 95%] at each scene (*wide*: half-width "
        f"above {w:g}), and the verdict at each N by the rules above with `{ref}` in place "
        "of the reference.",
        "",
        f"| setting | {head} | verdict |",
        "|---|" + "---|" * S + "---|",
    ]
    texts = []
    for a in rows:
        sid = str(vs.setting.values[a])
        cells = []
        for k in range(S):
            if not compared(vs, a)[k]:
                cells.append("–")
                continue
            hw = float(vs["half_width"].values[a, k])
            cells.append(f"{vs['dJ'].values[a, k]:+.3f} [{vs['dJ_low'].values[a, k]:+.3f}, "
                         f"{vs['dJ_high'].values[a, k]:+.3f}]"
                         + ("" if hw <= w + 1e-12 else " *wide*"))
        per_n = [(n, verdict(vs, a, Ns == n)) for n in sorted({int(x) for x in Ns})
                 if (compared(vs, a) & (Ns == n)).any()]
        lines.append(f"| {'**' + sid + '**' if is_preset(vs, sid) else sid} | "
                     + " | ".join(cells) + " | "
                     + "; ".join(f"N = {n}: {v}" for n, v in per_n) + " |")
        ok, why = passes_deterministic(vs, acc, a)
        at = ", ".join(f"N = {n}" for n, v in per_n if v == "equivalent")
        if at:
            texts.append(f"- `{sid}` ({_cost(vs, a):.3f} core-s per trial at N = "
                         f"{vs.attrs['N']}) may stand in for `{ref}` for J at {at} (every "
                         f"interval inside +-{margin:g})"
                         + (f"; it fails the deterministic checks: {why}" if not ok else "")
                         + ".")
    if not texts:
        texts.append(f"- No setting is equivalent to `{ref}` at any N.")
    return "\n".join(lines) + "\n\n" + "\n".join(texts) + "\n"


def plot_panels(ds, acc, axes):
    """Two panels: cost against the worst |dJ| (interval), and against the step velocity
    error; presets filled, candidates open, Pareto fronts dashed."""
    from pipeclog.figures import style

    idx = [a for a in order(ds) if compared(ds, a).any()]
    cost = np.array([_cost(ds, a) for a in idx])
    names = [str(ds.setting.values[a]) for a in idx]
    pre = np.array([is_preset(ds, n) for n in names])
    ax = axes[0]
    worst = [_worst(ds, a) for a in idx]
    dj = np.array([abs(ds["dJ"].values[a][k]) for a, k in zip(idx, worst, strict=True)])
    lo = np.array([ds["dJ_low"].values[a][k] for a, k in zip(idx, worst, strict=True)])
    hi = np.array([ds["dJ_high"].values[a][k] for a, k in zip(idx, worst, strict=True)])
    # |dJ| with the range of |J - J_ref| its 95% interval allows: from 0 (if it holds 0) or
    # its nearer limit, to its farther one (the worst-case error, on which the front is drawn)
    far = np.maximum(np.abs(lo), np.abs(hi))
    near = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    margin = float(ds.attrs["equivalence_margin"])
    ax.axhspan(0, margin, color="0.92", zorder=0, label=f"equivalence margin ({margin:g})")
    for m, face in ((pre, "k"), (~pre, "none")):
        ax.errorbar(cost[m], dj[m], yerr=[dj[m] - near[m], far[m] - dj[m]], fmt="o",
                    mfc=face, mec="k", color="k", ms=4, elinewidth=0.6, capsize=1.5,
                    label="preset" if face == "k" else "candidate")
    _front(ax, cost, far)
    ax.set_xscale("log")
    ax.set_xlim(cost.min() / 2, cost.max() * 3)
    ax.set_ylim(0, max(margin, np.max(far)) * 1.3)
    ax.set_xlabel(f"cost (core-s per N = {ds.attrs['N']} trial)")
    ax.set_ylabel(r"$|J - J_{\rm ref}|$ at the scene where it is largest (95% paired)")
    ax.set_title("(a) error in J, paired against the reference")
    style.plain_log_ticks(ax)
    ax.legend(loc="upper right", fontsize=5.5)
    style.place_labels(ax, cost, dj, names, bars=list(zip(cost, near, far, strict=True)))
    ax = axes[1]
    if acc:
        err = np.array([max(acc[n]["step_velocity"], 1e-16) for n in names])
        ax.plot(cost[pre], err[pre], "o", color="k", ms=4, label="preset")
        ax.plot(cost[~pre], err[~pre], "o", mfc="none", mec="k", ms=4, label="candidate")
        _front(ax, cost, err)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(cost.min() / 2, cost.max() * 3)
        ax.set_ylim(err.min() / 5, err.max() * 8)
        ax.set_xlabel(f"cost (core-s per N = {ds.attrs['N']} trial)")
        ax.set_ylabel("velocity error on recorded hard steps")
        ax.set_title("(b) error without sampling")
        style.plain_log_ticks(ax)
        ax.legend(loc="lower left", fontsize=5.5)
        style.place_labels(ax, cost, err, names)


def _front(ax, cost, err):
    """Dashed Pareto front of (cost, err): the points no other is both cheaper and better."""
    keep = [i for i in range(len(cost)) if not any(
        (cost[j] <= cost[i] and err[j] < err[i]) or (cost[j] < cost[i] and err[j] <= err[i])
        for j in range(len(cost)))]
    o = sorted(keep, key=lambda i: cost[i])
    ax.step(cost[o], err[o], where="post", color="0.4", lw=0.7, ls="--", label="Pareto front")


# ------------------------------------------------------------------ command line
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeclog.studies.power", description=__doc__.split(
        "\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="one job (setting, scene, chunk) -> per-trial dataset")
    r.add_argument("--spec", required=True, help="JSON spec (pipeclog.studies.power.spec_of)")
    r.add_argument("--threads", type=int, default=1, help="numba threads (1: cost = CPU time)")
    r.add_argument("--out", required=True, help="netCDF file to write")
    r.add_argument("--from-archive", metavar="NPZ",
                   help="restore the job from this archive (pipeclog.studies.power_archive) instead "
                        "of simulating it; refused unless it holds the job with this spec")
    r.add_argument("--job", help="the job's id (<setting>/scene<k>-chunk<c>), with "
                                 "--from-archive")
    p = sub.add_parser("report", help="job datasets -> study dataset and table")
    p.add_argument("--block", required=True, help="JSON of the config's power block")
    p.add_argument("--inputs", nargs="+", required=True, help="job datasets (.nc)")
    p.add_argument("--nc", required=True, help="study dataset to write (.nc)")
    p.add_argument("--table", required=True, help="markdown table to write")
    p.add_argument("--against-nc", help="also write the summary paired against the paper "
                                        "preset (second_view) to this .nc")
    a = ap.parse_args(argv)
    if a.cmd == "run" and a.from_archive:
        from pipeclog.studies import power_archive

        if not a.job:
            ap.error("--from-archive needs --job")
        try:
            ds = power_archive.restore(a.from_archive, a.job, json.loads(a.spec))
        except power_archive.PowerArchiveError as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        convergence.write_netcdf(ds, a.out)
        return 0
    if a.cmd == "run":
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # cap hits and loud beds are in the data
            ds = run(json.loads(a.spec), threads=a.threads)
        convergence.write_netcdf(ds, a.out)
        return 0
    block = json.loads(a.block)
    sets = [xr.load_dataset(f) for f in a.inputs]
    res = summarize(sets, block)
    text = table(res)
    if a.against_nc:
        other = second_view(block)
        if other is None:
            ap.error("--against-nc: the block runs no paper setting besides its reference")
        vs = summarize(sets, against(block, other))
        convergence.write_netcdf(vs, a.against_nc)
        text += f"\n## Paired against `{other}`\n\n" + table(vs)
    convergence.write_netcdf(res, a.nc)
    io.write_text(text, a.table)
    return 0


if __name__ == "__main__":
    sys.exit(main())


__all__ = ["DEFAULTS", "PHASE_SETTINGS", "against", "jobs", "spec_of", "run", "summarize",
           "table"]
