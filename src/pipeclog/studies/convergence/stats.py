"""The knob screening's statistics: every setting's runs -> the study dataset.

Measured per (setting, scene), over T trials of S scenes: J (clogged / decided) with its
Wilson 95% interval; the mean arch angle of the clogged trials, theta = (theta_left +
theta_right)/2 (deg, observables group "arch"); the largest interpenetration (m, and over
d); the solver residual (per-trial ``max_residual``: LMGC90 'Quad' norm of the last
convergence test, deposition included); the iteration-cap hits; the share of undecided
trials; and the cost, core-seconds per trial = CPU time of the batch (one thread) / trials.

Error in J of a setting: E = mean over scenes of |J - J_ref| (J_ref: the reference setting).
Its uncertainty, with the pairing of trials by seed kept:

* 95% bootstrap interval: trials resampled by index within each scene, the same indices for
  the setting and the reference;
* noise floor and p-value (paired permutation test): under "the setting does not change the
  distribution of outcomes" the two outcomes of a pair are exchangeable; swapping each pair
  with probability 1/2 gives the null distribution of E. Its median is the noise floor (E
  expected from sampling alone: |J - J_ref| is biased upward), p = P(E_null >= E). A setting
  whose p < 0.05 changes J beyond its intervals;
* per scene, Newcombe's interval of J - J_ref (unpaired, conservative).

The same measures against the baseline (``*_base``) say whether a knob changes J at fixed
dt and tol. ``flip``: the share of paired trials (both decided) whose outcome differs; two
settings whose trajectories have decorrelated completely flip at the rate ``flip_indep`` =
mean over scenes of J1 (1 - J2) + J2 (1 - J1); a knob that changes only precision keeps flip
well below that as it is refined, and granular chaos makes any change of the trajectory
reach it quickly.

``summarize(datasets, block)`` gives the study dataset (registry table ``convergence``,
src/pipeclog/data/variables.yaml): dims (setting, scene, trial).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from pipeclog.data import io
from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.stats.intervals import newcombe_difference, percentile_interval, rng_for, wilson
from pipeclog.studies.convergence.design import block_with_defaults, label_of, settings_of
from pipeclog.studies.runner import PER_TRIAL

DEG = 180.0 / np.pi
TABLE = "convergence"  # the registry table of the study dataset
PAIRED = ("", "_low", "_high", "_floor", "_p")  # paired_error's five numbers, as suffixes


def _J(outcome):
    """J over the last axis (NaN outcomes are absent; 2 = undecided is not decided)."""
    k = (outcome == 1).sum(-1)
    n = ((outcome == 0) | (outcome == 1)).sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, k / np.maximum(n, 1), np.nan), k, n


def _error(a, b):
    """mean over scenes of |J(a) - J(b)|; a, b[..., S, T] outcome arrays."""
    ja, _, _ = _J(a)
    jb, _, _ = _J(b)
    return np.nanmean(np.abs(ja - jb), axis=-1)


def paired_error(a, b, n_boot, rng):
    """(E, boot low, boot high, noise floor, p) of E = mean_s |J_a,s - J_b,s| over paired
    trials ``a, b[S, T]`` (module docstring)."""
    E = float(_error(a, b))
    S, T = a.shape
    idx = rng.integers(0, T, size=(n_boot, S, T))
    ab = np.take_along_axis(a[None], idx, -1)
    bb = np.take_along_axis(b[None], idx, -1)
    boot = _error(ab, bb)
    lo, hi = percentile_interval(boot)
    swap = rng.random((n_boot, S, T)) < 0.5
    na = np.where(swap, b[None], a[None])
    nb = np.where(swap, a[None], b[None])
    null = _error(na, nb)
    floor = float(np.median(null))
    p = float((1 + np.sum(null >= E - 1e-12)) / (n_boot + 1))
    return E, float(lo), float(hi), floor, p


def flips(a, b):
    """(share of decided pairs whose outcome differs, share expected if independent)."""
    both = np.isin(a, (0, 1)) & np.isin(b, (0, 1))
    share = float(((a != b) & both).sum() / max(both.sum(), 1))
    ja, _, _ = _J(a)
    jb, _, _ = _J(b)
    indep = float(np.nanmean(ja * (1 - jb) + jb * (1 - ja)))
    return share, indep


def pareto(cost, error):
    """True where no other setting is at most as costly and as wrong, and better in one."""
    cost = np.asarray(cost, float)
    error = np.asarray(error, float)
    out = np.ones(len(cost), bool)
    for i in range(len(cost)):
        dom = (cost <= cost[i]) & (error <= error[i]) & ((cost < cost[i]) | (error < error[i]))
        out[i] = not dom.any()
    return out


def _ordered(datasets, block):
    """The settings' datasets in the study's order, checked to share scenes and trials."""
    order = [s.id for s in settings_of(block)]
    by_id = {ds.attrs["setting"]: ds for ds in datasets}
    missing = [i for i in order if i not in by_id]
    if missing:
        raise ValueError(f"convergence: no dataset for settings {missing}")
    sets = [by_id[i] for i in order]
    first = sets[0]
    for ds in sets:
        if not (ds.sizes["scene"] == first.sizes["scene"]
                and ds.sizes["trial"] == first.sizes["trial"]
                and np.allclose(ds.D_over_d.values, first.D_over_d.values)
                and np.allclose(ds.mu.values, first.mu.values)):
            raise ValueError(f"convergence: setting {ds.attrs['setting']} has other scenes/trials")
    return order, sets


def _label(ds) -> str:
    return label_of(ds.attrs["knob"], ds.attrs["value"], json.loads(ds.attrs["overrides"]))


def summarize(datasets, block: dict | None = None) -> xr.Dataset:
    """The study dataset: one entry per (setting, scene), setting-level summaries."""
    block = block_with_defaults(block)
    order, sets = _ordered(datasets, block)
    first = sets[0]
    S, T = first.sizes["scene"], first.sizes["trial"]
    K = len(sets)
    d = float(first.attrs["d"])
    # a variable added to PER_TRIAL after a setting's dataset was written is NaN there
    out = {name: np.stack([ds[name].values if name in ds else np.full((S, T), np.nan)
                           for ds in sets]) for name in PER_TRIAL}
    outcome = out["outcome"]
    J, k, n = _J(outcome)
    lo, hi = wilson(k, n)
    ref = order.index("reference")
    theta = 0.5 * (out["theta_left"] + out["theta_right"]) * DEG
    good = (outcome == 1) & (out["arch_found"] == 1) & np.isfinite(theta)
    with np.errstate(invalid="ignore"):
        theta_scene = np.where(good.sum(-1) > 0, np.nansum(np.where(good, theta, 0), -1)
                               / np.maximum(good.sum(-1), 1), np.nan)
    cpu = np.stack([ds["cpu_seconds"].values for ds in sets])
    res = xr.Dataset(
        coords={
            "setting": ("setting", np.array(order, dtype=object)),
            "scene": ("scene", np.arange(S)),
            "trial": ("trial", first.trial.values),
            "D_over_d": ("scene", first.D_over_d.values),
            "mu": ("scene", first.mu.values),
            "knob": ("setting", np.array([ds.attrs["knob"] for ds in sets], dtype=object)),
            "value": ("setting", np.array([ds.attrs["value"] for ds in sets], dtype=object)),
            "label": ("setting", np.array([_label(ds) for ds in sets], dtype=object)),
        }
    )
    for name in PER_TRIAL:
        res[name] = (("setting", "scene", "trial"), out[name])
    res["cpu_seconds"] = (("setting", "scene"), cpu)
    res["wall_seconds"] = (("setting", "scene"),
                           np.stack([ds["wall_seconds"].values for ds in sets]))
    dJ = np.full((K, S, 3), np.nan)
    for a in range(K):
        for s in range(S):
            dJ[a, s] = newcombe_difference(k[a, s], n[a, s], k[ref, s], n[ref, s])
    per_scene = {
        "J": J, "J_low": lo, "J_high": hi, "n_clogged": k, "n_decided": n,
        "undecided_share": (outcome == 2).mean(-1), "theta_mean": theta_scene,
        "penetration_max": np.nanmax(out["max_penetration"], -1),
        "residual_max": np.nanmax(out["max_residual"], -1), "core_seconds_per_trial": cpu / T,
        "dJ_ref": dJ[..., 0], "dJ_ref_low": dJ[..., 1], "dJ_ref_high": dJ[..., 2],
    }
    for name, arr in per_scene.items():
        res[name] = (("setting", "scene"), arr)
    seed = int(first.attrs.get("seed", DEFAULT_SEED))
    cols = _setting_columns(order, out, dJ, theta, good, theta_scene, cpu, block, seed, d)
    for key, v in cols.items():
        res[key] = ("setting", v)
    res["pareto"] = ("setting", pareto(cols["cost"], cols["error"]).astype(np.int8))
    res["engine_settings"] = ("setting", np.array(
        [json.dumps(json.loads(ds.attrs["engine_settings"]), sort_keys=True) for ds in sets],
        dtype=object))
    io.annotate(res, TABLE)
    res.attrs = io.provenance_attrs(
        "pipeclog convergence study: engine accuracy knobs against J on reference scenes",
        block=block, N=int(first.attrs["N"]), d=d, trials=int(T), seed=seed,
        reference="reference", baseline="baseline",
        error_definition="mean over scenes of |J - J_ref|; bootstrap over paired trials; "
                         "noise floor and p from a paired permutation test",
    )
    return res


def _setting_columns(order, out, dJ, theta, good, theta_scene, cpu, block, seed, d) -> dict:
    """The per-setting summaries of ``summarize`` (module docstring), {name: [K] array}."""
    outcome = out["outcome"]
    K, S, T = outcome.shape
    ref = order.index("reference")
    base = order.index("baseline")
    cols = {c: np.full(K, np.nan) for c in (
        *(f"error{s}" for s in PAIRED), *(f"error_base{s}" for s in PAIRED), "flip_ref",
        "flip_ref_indep", "flip_base", "flip_base_indep", "scenes_beyond", "theta_all",
        "theta_all_se", "theta_dev_ref", "penetration_over_d", "residual_median",
        "residual_all_max", "cap_hit_share", "cap_hits_mean", "undecided_all",
        "cost", "iterations_mean_all")}
    for a, sid in enumerate(order):
        rng = rng_for(seed, f"convergence/{sid}")
        # against the reference, then the baseline, drawing from one generator in that order
        for name, other in (("error", ref), ("error_base", base)):
            e = paired_error(outcome[a], outcome[other], int(block["n_boot"]), rng)
            for suffix, v in zip(PAIRED, e, strict=True):
                cols[name + suffix][a] = v
        cols["flip_ref"][a], cols["flip_ref_indep"][a] = flips(outcome[a], outcome[ref])
        cols["flip_base"][a], cols["flip_base_indep"][a] = flips(outcome[a], outcome[base])
        cols["scenes_beyond"][a] = int(np.sum((dJ[a, :, 1] > 0) | (dJ[a, :, 2] < 0)))
        th = theta[a][good[a]]
        cols["theta_all"][a] = th.mean() if th.size else np.nan
        cols["theta_all_se"][a] = th.std(ddof=1) / np.sqrt(th.size) if th.size > 1 else np.nan
        both = np.isfinite(theta_scene[a]) & np.isfinite(theta_scene[ref])
        cols["theta_dev_ref"][a] = (np.mean(np.abs(theta_scene[a] - theta_scene[ref])[both])
                                    if both.any() else np.nan)
        cols["penetration_over_d"][a] = np.nanmax(out["max_penetration"][a]) / d
        cols["residual_median"][a] = np.nanmedian(out["max_residual"][a])
        cols["residual_all_max"][a] = np.nanmax(out["max_residual"][a])
        cols["cap_hit_share"][a] = np.mean(out["cap_hits"][a] > 0)
        cols["cap_hits_mean"][a] = np.nanmean(out["cap_hits"][a])
        cols["undecided_all"][a] = np.mean(outcome[a] == 2)
        cols["cost"][a] = cpu[a].sum() / (S * T)
        cols["iterations_mean_all"][a] = np.nanmean(out["iterations_mean"][a])
    return cols
