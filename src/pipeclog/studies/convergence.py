"""Speed against accuracy: the engine's accuracy knobs measured on reference scenes.

The study (config block ``convergence:``, schema in config/config.schema.yaml):

* scenes: pipe points at one N (default: D/d in {2.4, 2.5, 2.6, 2.8} at mu = 0.4 and
  mu = 0.3 at D/d = 2.7, just above its Eq. 8 boundary (3 - mu^2)/(1 + mu^2) = 2.67), N = 50,
  ``trials`` trials each, with the same trial indices (so the same initial columns: a
  trial's seed depends only on its point and index) for every setting;
* settings: the ``base`` preset (the baseline), each knob of ``knobs`` changed alone to each
  of its values, the ``reference`` (the finest: dt = 1.25e-4 s with tol = 1e-6) and the
  ``extras`` (several knobs at once, e.g. a sweep order at tol = 1e-6). A knob value equal to
  the baseline's is the baseline. Whatever dt a setting has, its step caps are scaled so the
  simulated durations stay the base preset's (1 s of discharge, 3 s of deposition at most).

Measured per (setting, scene): J (clogged / decided) with its Wilson 95% interval; the mean
arch angle of the clogged trials, theta = (theta_left + theta_right)/2 (deg, observables
group "arch"); the largest interpenetration (m, and over d); the solver residual (per-trial
``max_residual``: LMGC90 'Quad' norm of the last convergence test, deposition included); the
iteration-cap hits; the share of undecided trials; and the cost, core-seconds per trial = CPU
time of the batch (one thread) / trials.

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

Entry points: ``run_setting(spec)`` (one setting, every scene: the rule
``convergence_setting``), ``summarize(datasets, block)`` (the study dataset
results/convergence/convergence.nc), ``plot`` (figures/speed_accuracy.png) and ``table``
(paper_checks/speed_accuracy.md); ``python -m pipeclog.studies.convergence {run,report}``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from pipeclog.data import io
from pipeclog.model.observables import compute_observables
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint, run_trials
from pipeclog.model.settings import EngineSettings, preset
from pipeclog.stats.intervals import (
    newcombe_difference,
    percentile_interval,
    rng_for,
    wilson,
)

KNOBS = ("dt", "tol", "max_iter", "check_every", "order", "theta", "cold_start")
# direction of refinement: values sorted from the coarsest to the finest
FINER = {
    "dt": lambda v: -v,
    "tol": lambda v: -v,
    "max_iter": lambda v: v,
    "check_every": lambda v: -v,
    "theta": lambda v: v,
}
DEFAULTS = {
    "d": 0.01,
    "N": 50,
    "scenes": [
        {"D_over_d": 2.4, "mu": 0.4},
        {"D_over_d": 2.5, "mu": 0.4},
        {"D_over_d": 2.6, "mu": 0.4},
        {"D_over_d": 2.8, "mu": 0.4},
        {"D_over_d": 2.7, "mu": 0.3},
    ],
    "trials": 24,
    "base": "paper",
    "reference": {"dt": 1.25e-4, "tol": 1e-6},
    "knobs": {
        "dt": [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4],
        "tol": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6],
        "max_iter": [200, 2000, 20000],
        "check_every": [1, 10, 50, 200],
        "order": ["detection", "reversed", "shuffled", "symmetric"],
        "theta": [0.5, 0.75, 1.0],
        "cold_start": [False, True],
    },
    "extras": [],
    "presets": [],
    "n_boot": 2000,
}
DEG = 180.0 / np.pi
PER_TRIAL = (
    "outcome", "arch_found", "theta_left", "theta_right", "max_penetration", "max_residual",
    "max_residual_discharge", "cap_hits", "cap_hits_settle", "settled", "iterations_mean",
    "t_end", "h_p_i", "phi_b",
)
UNITS = {
    "outcome": ("1", "0 flowed, 1 clogged, 2 undecided"),
    "arch_found": ("1", "a spanning arch was found (clogged trials)"),
    "theta_left": ("rad", "arch angle on the left wall side"),
    "theta_right": ("rad", "arch angle on the right wall side"),
    "max_penetration": ("m", "largest interpenetration of the trial"),
    "max_residual": ("1", "largest Gauss-Seidel residual at a convergence test (Quad norm)"),
    "max_residual_discharge": ("1", "same, discharge only"),
    "cap_hits": ("1", "discharge steps that hit the sweep cap max_iter"),
    "cap_hits_settle": ("1", "deposition steps that hit the sweep cap max_iter"),
    "settled": ("1", "the bed came to rest before the deposition cap"),
    "iterations_mean": ("1", "Gauss-Seidel sweeps per step, mean over the trial"),
    "t_end": ("s", "discharge time at the end of the trial"),
    "h_p_i": ("m", "bed height at the plate's removal"),
    "phi_b": ("1", "packing fraction of the bed at the plate's removal"),
    "cpu_seconds": ("s", "CPU time of the scene's batch (one thread: core-seconds)"),
    "wall_seconds": ("s", "wall time of the scene's batch"),
}


# ------------------------------------------------------------------ the settings of a study
@dataclasses.dataclass(frozen=True)
class Setting:
    id: str  # file-name safe: "baseline", "reference", "dt-0.002", "order-shuffled", "extra-0"
    knob: str  # "baseline", "reference", "extra" or one of KNOBS
    value: str  # printable value of the knob ("" for baseline and reference)
    overrides: dict  # engine overrides on top of the base preset (before step scaling)

    @property
    def label(self) -> str:
        if self.knob in ("baseline", "reference"):
            return self.knob
        if self.knob == "extra":
            return "+".join(f"{k}={_fmt(v)}" for k, v in self.overrides.items())
        return f"{self.knob}={self.value}"


def block_with_defaults(block: dict | None) -> dict:
    out = json.loads(json.dumps(DEFAULTS))
    for key, value in (block or {}).items():
        if key == "knobs" and isinstance(value, dict):
            out["knobs"] = dict(value)  # the config's knobs replace the defaults' knob list
        else:
            out[key] = value
    return out


def _fmt(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _same(a, b) -> bool:
    if isinstance(a, float | int) and not isinstance(a, bool):
        return isinstance(b, float | int) and not isinstance(b, bool) and math.isclose(
            float(a), float(b), rel_tol=1e-12
        )
    return a == b


def settings_of(block: dict) -> list[Setting]:
    """Every setting of the study, baseline first, reference last but the extras."""
    block = block_with_defaults(block)
    base = preset(block["base"])
    out = [Setting("baseline", "baseline", "", {})]
    for knob, values in block["knobs"].items():
        if knob not in KNOBS:
            raise ValueError(f"convergence.knobs.{knob}: not a knob (allowed {list(KNOBS)})")
        for v in values:
            if _same(v, getattr(base, knob)):
                continue  # the baseline itself
            out.append(Setting(f"{knob}-{_fmt(v)}", knob, _fmt(v), {knob: v}))
    out.append(Setting("reference", "reference", "", dict(block["reference"])))
    for k, extra in enumerate(block.get("extras") or []):
        out.append(Setting(f"extra-{k}", "extra", "", dict(extra)))
    for name in block.get("presets") or []:
        preset(name)  # a known preset
        if name != block["base"]:  # the base preset is the baseline
            out.append(Setting(f"preset-{name}", "preset", name, {}))
    ids = [s.id for s in out]
    if len(set(ids)) != len(ids):
        raise ValueError(f"convergence: duplicated settings {ids}")
    return out


def engine_of(block: dict, setting: Setting) -> EngineSettings:
    """The base preset with the setting's overrides; step caps scaled to keep durations."""
    block = block_with_defaults(block)
    if setting.knob == "preset":
        return preset(setting.value)  # as shipped, its own step caps included
    base = preset(block["base"])
    s = base.replace(**setting.overrides)
    if "max_discharge_steps" not in setting.overrides:
        s = s.replace(max_discharge_steps=max(1, round(base.max_discharge_steps * base.dt / s.dt)))
    if "max_settle_steps" not in setting.overrides:
        s = s.replace(max_settle_steps=round(base.max_settle_steps * base.dt / s.dt))
    return s


def spec_of(block: dict, setting_id: str, seed: int = DEFAULT_SEED) -> dict:
    """What decides one setting's dataset (the rule's params: a change reruns only it)."""
    block = block_with_defaults(block)
    setting = {s.id: s for s in settings_of(block)}[setting_id]
    return {
        "setting": dataclasses.asdict(setting),
        "engine": engine_of(block, setting).as_dict(),
        "d": float(block["d"]),
        "N": int(block["N"]),
        "scenes": [[float(s["D_over_d"]), float(s["mu"])] for s in block["scenes"]],
        "trials": int(block["trials"]),
        "seed": int(seed),
    }


# ------------------------------------------------------------------ one setting, every scene
def run_setting(spec: dict, threads: int = 1) -> xr.Dataset:
    """Run every scene of ``spec`` (see :func:`spec_of`) with one setting; per-trial data."""
    eng = spec["engine"]
    settings = EngineSettings(**eng)
    scenes = spec["scenes"]
    T = int(spec["trials"])
    first = int(spec.get("trial_start", 0))  # trial indices first .. first + T - 1
    S = len(scenes)
    data = {name: np.full((S, T), np.nan) for name in PER_TRIAL}
    cpu = np.zeros(S)
    wall = np.zeros(S)
    # compile or load the kernels' cache before anything is timed (its warnings are moot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run_trials(PipePoint(float(spec["d"]), 2.5, 0.4, 2), 1, settings.replace(
            max_settle_steps=10, max_discharge_steps=10), threads=threads)
    for k, (D_over_d, mu) in enumerate(scenes):
        point = PipePoint(float(spec["d"]), float(D_over_d), float(mu), int(spec["N"]))
        c0 = time.process_time()
        res = run_trials(point, np.arange(first, first + T), settings, seed=int(spec["seed"]),
                         keep_state=True, threads=threads)
        obs = compute_observables(res, ["core", "arch"])
        cpu[k] = time.process_time() - c0
        wall[k] = res.wall_seconds
        for name in PER_TRIAL:
            data[name][k] = obs[name] if name in obs else res.stat(name)
    ds = xr.Dataset(
        coords={
            "scene": ("scene", np.arange(S)),
            "trial": ("trial", np.arange(first, first + T)),
            "D_over_d": ("scene", np.array([s[0] for s in scenes])),
            "mu": ("scene", np.array([s[1] for s in scenes])),
        }
    )
    for name, arr in data.items():
        ds[name] = (("scene", "trial"), arr)
    ds["cpu_seconds"] = ("scene", cpu)
    ds["wall_seconds"] = ("scene", wall)
    _units(ds)
    st = spec["setting"]
    ds.attrs = io.provenance_attrs(
        f"pipeclog convergence: setting {st['id']}",
        setting=st["id"], knob=st["knob"], value=st["value"],
        overrides=st["overrides"], engine_settings=eng, spec=spec,
        N=int(spec["N"]), d=float(spec["d"]), seed=int(spec["seed"]), threads=int(threads),
    )
    return ds


def _units(ds):
    for name, var in ds.variables.items():
        if name in UNITS:
            var.attrs.update(units=UNITS[name][0], long_name=UNITS[name][1])
    for name, (u, ln) in {"D_over_d": ("1", "pipe width over disk diameter"),
                          "mu": ("1", "friction coefficient"), "scene": ("1", "scene index"),
                          "trial": ("1", "trial index (same seeds in every setting)")}.items():
        if name in ds.variables:
            ds[name].attrs.update(units=u, long_name=ln)


def write_netcdf(ds: xr.Dataset, path) -> Path:
    """Atomic write (temporary file in the target's directory, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = io._temporary(path)  # mode as a plain open() would give
    try:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


# ------------------------------------------------------------------ the study's statistics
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


def summarize(datasets, block: dict | None = None) -> xr.Dataset:
    """The study dataset: one entry per (setting, scene), setting-level summaries."""
    block = block_with_defaults(block)
    order = [s.id for s in settings_of(block)]
    by_id = {ds.attrs["setting"]: ds for ds in datasets}
    missing = [i for i in order if i not in by_id]
    if missing:
        raise ValueError(f"convergence: no dataset for settings {missing}")
    sets = [by_id[i] for i in order]
    first = sets[0]
    S, T = first.sizes["scene"], first.sizes["trial"]
    for ds in sets:
        if ds.sizes["scene"] != S or ds.sizes["trial"] != T or not np.allclose(
            ds.D_over_d.values, first.D_over_d.values
        ) or not np.allclose(ds.mu.values, first.mu.values):
            raise ValueError(f"convergence: setting {ds.attrs['setting']} has other scenes/trials")
    K = len(sets)
    d = float(first.attrs["d"])
    # a variable added to PER_TRIAL after a setting's dataset was written is NaN there
    out = {name: np.stack([ds[name].values if name in ds else np.full((S, T), np.nan)
                           for ds in sets]) for name in PER_TRIAL}
    outcome = out["outcome"]
    J, k, n = _J(outcome)
    lo, hi = wilson(k, n)
    ref = order.index("reference")
    base = order.index("baseline")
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
    res["J"] = (("setting", "scene"), J)
    res["J_low"] = (("setting", "scene"), lo)
    res["J_high"] = (("setting", "scene"), hi)
    res["n_clogged"] = (("setting", "scene"), k)
    res["n_decided"] = (("setting", "scene"), n)
    res["undecided_share"] = (("setting", "scene"), (outcome == 2).mean(-1))
    res["theta_mean"] = (("setting", "scene"), theta_scene)
    res["penetration_max"] = (("setting", "scene"), np.nanmax(out["max_penetration"], -1))
    res["residual_max"] = (("setting", "scene"), np.nanmax(out["max_residual"], -1))
    res["core_seconds_per_trial"] = (("setting", "scene"), cpu / T)
    dJ = np.full((K, S, 3), np.nan)
    for a in range(K):
        for s in range(S):
            dJ[a, s] = newcombe_difference(k[a, s], n[a, s], k[ref, s], n[ref, s])
    res["dJ_ref"] = (("setting", "scene"), dJ[..., 0])
    res["dJ_ref_low"] = (("setting", "scene"), dJ[..., 1])
    res["dJ_ref_high"] = (("setting", "scene"), dJ[..., 2])
    seed = int(first.attrs.get("seed", DEFAULT_SEED))
    cols = {c: np.full(K, np.nan) for c in (
        "error", "error_low", "error_high", "error_floor", "error_p", "error_base",
        "error_base_low", "error_base_high", "error_base_floor", "error_base_p", "flip_ref",
        "flip_ref_indep", "flip_base", "flip_base_indep", "scenes_beyond", "theta_all",
        "theta_all_se", "theta_dev_ref", "penetration_over_d", "residual_median",
        "residual_all_max", "cap_hit_share", "cap_hits_mean", "undecided_all",
        "cost", "iterations_mean_all")}
    for a, sid in enumerate(order):
        rng = rng_for(seed, f"convergence/{sid}")
        e = paired_error(outcome[a], outcome[ref], int(block["n_boot"]), rng)
        eb = paired_error(outcome[a], outcome[base], int(block["n_boot"]), rng)
        for key, v in zip(("error", "error_low", "error_high", "error_floor", "error_p"), e,
                          strict=True):
            cols[key][a] = v
        for key, v in zip(("error_base", "error_base_low", "error_base_high",
                           "error_base_floor", "error_base_p"), eb, strict=True):
            cols[key][a] = v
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
    for key, v in cols.items():
        res[key] = ("setting", v)
    res["pareto"] = ("setting", pareto(cols["cost"], cols["error"]).astype(np.int8))
    res["engine_settings"] = ("setting", np.array(
        [json.dumps(json.loads(ds.attrs["engine_settings"]), sort_keys=True) for ds in sets],
        dtype=object))
    _summary_units(res)
    res.attrs = io.provenance_attrs(
        "pipeclog convergence study: engine accuracy knobs against J on reference scenes",
        block=block, N=int(first.attrs["N"]), d=d, trials=int(T), seed=seed,
        reference="reference", baseline="baseline",
        error_definition="mean over scenes of |J - J_ref|; bootstrap over paired trials; "
                         "noise floor and p from a paired permutation test",
    )
    return res


def _label(ds) -> str:
    knob, value = ds.attrs["knob"], ds.attrs["value"]
    if knob in ("baseline", "reference"):
        return knob
    if knob == "extra":
        ov = json.loads(ds.attrs["overrides"])
        return "+".join(f"{k}={_fmt(v)}" for k, v in ov.items())
    return f"{knob}={value}"


SUMMARY_UNITS = {
    "J": ("1", "clogging probability (clogged / decided)"),
    "J_low": ("1", "Wilson 95% lower limit of J"), "J_high": ("1", "Wilson 95% upper limit"),
    "n_clogged": ("1", "clogged trials"), "n_decided": ("1", "decided trials"),
    "undecided_share": ("1", "share of undecided trials"),
    "theta_mean": ("deg", "mean arch angle (theta_left + theta_right)/2, clogged trials"),
    "penetration_max": ("m", "largest interpenetration"),
    "residual_max": ("1", "largest solver residual (Quad norm)"),
    "core_seconds_per_trial": ("s", "core-seconds per trial"),
    "dJ_ref": ("1", "J - J_ref"), "dJ_ref_low": ("1", "Newcombe 95% lower limit of J - J_ref"),
    "dJ_ref_high": ("1", "Newcombe 95% upper limit of J - J_ref"),
    "error": ("1", "mean over scenes of |J - J_ref|"),
    "error_low": ("1", "bootstrap 95% lower limit of error"),
    "error_high": ("1", "bootstrap 95% upper limit of error"),
    "error_floor": ("1", "error expected from sampling alone (permutation median)"),
    "error_p": ("1", "paired permutation p-value of error"),
    "error_base": ("1", "mean over scenes of |J - J_baseline|"),
    "error_base_p": ("1", "paired permutation p-value of error_base"),
    "flip_ref": ("1", "share of paired trials whose outcome differs from the reference's"),
    "flip_ref_indep": ("1", "flip_ref expected if the two were independent"),
    "flip_base": ("1", "share of paired trials whose outcome differs from the baseline's"),
    "flip_base_indep": ("1", "flip_base expected if the two were independent"),
    "scenes_beyond": ("1", "scenes whose Newcombe interval of J - J_ref excludes 0"),
    "theta_all": ("deg", "mean arch angle over every clogged trial"),
    "theta_all_se": ("deg", "standard error of theta_all"),
    "theta_dev_ref": ("deg", "mean over scenes of |theta_mean - theta_mean_ref|"),
    "penetration_over_d": ("1", "largest interpenetration over d"),
    "residual_median": ("1", "median over trials of max_residual"),
    "residual_all_max": ("1", "largest max_residual"),
    "cap_hit_share": ("1", "share of trials with a discharge step at the sweep cap"),
    "cap_hits_mean": ("1", "discharge steps at the sweep cap per trial"),
    "undecided_all": ("1", "share of undecided trials, all scenes"),
    "cost": ("s", "core-seconds per trial, all scenes"),
    "iterations_mean_all": ("1", "Gauss-Seidel sweeps per step"),
    "pareto": ("1", "on the Pareto front of (cost, error)"),
}


def _summary_units(ds):
    _units(ds)
    for name, (u, ln) in SUMMARY_UNITS.items():
        if name in ds.variables:
            ds[name].attrs.update(units=u, long_name=ln)


# ------------------------------------------------------------------ figure and table
def plot(ds: xr.Dataset, out, power_ds: xr.Dataset | None = None, accuracy: dict | None = None):
    """Cost against error in J, one labelled point per setting, Pareto front marked. With the
    power study (pipeclog.studies.power) and its errors without sampling (pipeclog.studies.accuracy): those
    two panels first, the knob screening below."""
    from pipeclog.figures import style

    if power_ds is None:
        fig, axes = style.figure(style.PAGE, 4.6)
        ax = axes[0, 0]
    else:
        from pipeclog.studies import power

        fig = style.plt.figure(figsize=(style.PAGE, 8.2))
        grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 1.15], hspace=0.35, wspace=0.28)
        power.plot_panels(power_ds, accuracy, [fig.add_subplot(grid[0, 0]),
                                               fig.add_subplot(grid[0, 1])])
        ax = fig.add_subplot(grid[1, :])
    cost = ds["cost"].values
    err = ds["error"].values
    lo = np.clip(err - ds["error_low"].values, 0, None)
    hi = np.clip(ds["error_high"].values - err, 0, None)
    knobs = list(dict.fromkeys(ds["knob"].values))
    palette = [style.plt.get_cmap("tab20")(i) for i in (0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 1, 5)]
    for k, kn in enumerate(knobs):
        sel = ds["knob"].values == kn
        ax.errorbar(cost[sel], err[sel], yerr=[lo[sel], hi[sel]], fmt=style.MARKERS[k % 10],
                    color=palette[k % len(palette)], label=kn, ms=4, elinewidth=0.5,
                    capsize=1.0)
    floor = np.nanmedian(ds["error_floor"].values)
    ax.axhspan(0, floor, color="0.9", zorder=0, label=f"sampling noise floor ({floor:.2f})")
    front = ds["pareto"].values.astype(bool)
    o = np.argsort(cost[front])
    ax.step(cost[front][o], err[front][o], where="post", color="k", lw=0.8, ls="--",
            label="Pareto front")
    ax.plot(cost[front], err[front], "o", mfc="none", mec="k", ms=9, mew=0.8)
    ax.set_xscale("log")
    ax.set_xlim(np.nanmin(cost) / 1.6, np.nanmax(cost) * 2.5)
    ax.set_ylim(0, max(np.nanmax(err + hi), floor, 0.05) * 1.6)
    ax.set_xlabel("cost (core-seconds per trial)")
    ax.set_ylabel(r"error in $J$: mean over scenes of $|J - J_{\rm ref}|$")
    ref = json.loads(ds.attrs["block"])["reference"]
    ax.set_title(("(c) knob screening" if power_ds is not None else "speed against accuracy")
                 + f": N = {ds.attrs.get('N', '')}, {ds.sizes['scene']} "
                 f"scenes x {ds.sizes['trial']} trials; reference "
                 + ", ".join(f"{k} = {_fmt(v)}" for k, v in ref.items()))
    ax.legend(loc="upper right", ncol=3)
    style.place_labels(ax, cost, err, [str(v) for v in ds["label"].values],
                       bars=list(zip(cost, err - lo, err + hi, strict=True)))
    return style.save(fig, out)


def _f(x, p=2):
    return "–" if x is None or not np.isfinite(x) else f"{x:.{p}f}"


def _e(x):
    return "–" if x is None or not np.isfinite(x) else f"{x:.1e}"


def table(ds: xr.Dataset) -> str:
    """The markdown report: the settings table, J per scene, the knobs' verdicts."""
    block = json.loads(ds.attrs["block"])
    lines = ["# Speed against accuracy", ""]
    lines += [
        f"Generated by `snakemake -c2 convergence` (`pipeclog.studies.convergence`, git "
        f"{ds.attrs.get('git_commit', '?')[:10]}). Scenes: N = {ds.attrs['N']}, "
        f"d = {ds.attrs['d']} m, {ds.sizes['trial']} trials each (the same seeds, so the same "
        "initial columns, in every setting): "
        + ", ".join(f"D/d = {D:g} at mu = {m:g}" for D, m in zip(ds.D_over_d.values,
                                                                 ds.mu.values, strict=True))
        + f". Baseline: preset `{block['base']}`; each knob changed alone; step caps scaled "
        "with dt so every setting simulates the same durations. Reference: "
        + ", ".join(f"{k} = {_fmt(v)}" for k, v in block["reference"].items()) + ".",
        "",
        "Columns: **E** = mean over scenes of |J - J_ref| with its 95% bootstrap interval "
        "(paired trials); **floor** = E expected from sampling alone (paired permutation "
        "median); **p** = permutation p-value (p < 0.05: J differs from the reference beyond "
        "its intervals); **E_base**, p_base: the same against the baseline; **flip**: share of "
        "paired trials whose outcome differs from the baseline's (indep.: the share if the "
        "two were independent); **theta**: mean arch angle of the clogged trials (deg, ± SE); "
        "**pen/d**: largest interpenetration over d; **res**: median (max) over trials of the "
        "largest solver residual; **cap**: share of trials with a discharge step at the sweep "
        "cap; **und.**: share undecided; **cost**: core-seconds per trial (CPU time of the "
        "batch, one thread, / trials); **P**: on the Pareto front of (cost, E).",
        "",
        "| setting | E [95%] | floor | p | E_base | p_base | flip (indep.) | theta (deg) "
        "| pen/d | res | cap | und. | cost (core-s) | P |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for a in range(ds.sizes["setting"]):
        r = ds.isel(setting=a)
        lines.append(
            f"| {r.label.item()} | {_f(float(r.error))} [{_f(float(r.error_low))}, "
            f"{_f(float(r.error_high))}] | {_f(float(r.error_floor))} | "
            f"{_f(float(r.error_p), 3)} | {_f(float(r.error_base))} | "
            f"{_f(float(r.error_base_p), 3)} | {_f(float(r.flip_base))} "
            f"({_f(float(r.flip_base_indep))}) | {_f(float(r.theta_all), 1)} ± "
            f"{_f(float(r.theta_all_se), 1)} | {_e(float(r.penetration_over_d))} | "
            f"{_e(float(r.residual_median))} ({_e(float(r.residual_all_max))}) | "
            f"{_f(float(r.cap_hit_share))} | {_f(float(r.undecided_all))} | "
            f"{_f(float(r.cost), 3)} | {'*' if int(r.pareto) else ''} |"
        )
    lines += ["", "## J per scene (Wilson 95% interval)", ""]
    head = " | ".join(f"D/d={D:g}, mu={m:g}" for D, m in zip(ds.D_over_d.values, ds.mu.values,
                                                             strict=True))
    lines += [f"| setting | {head} |", "|---" * (ds.sizes["scene"] + 1) + "|"]
    for a in range(ds.sizes["setting"]):
        r = ds.isel(setting=a)
        cells = [f"{_f(float(r.J[s]))} [{_f(float(r.J_low[s]))}, {_f(float(r.J_high[s]))}]"
                 for s in range(ds.sizes["scene"])]
        lines.append(f"| {r.label.item()} | " + " | ".join(cells) + " |")
    lines += ["", "## The knobs", ""]
    lines += verdicts(ds)
    lines += ["", "## Recommended settings (rules applied to this run)", ""]
    lines += recommend(ds)
    return "\n".join(lines) + "\n"


def _eligible(ds, a):
    """J indistinguishable from the reference (p >= 0.05), interpenetration below 1% of d,
    no undecided trial."""
    return (float(ds["error_p"].values[a]) >= 0.05
            and float(ds["penetration_over_d"].values[a]) < 0.01
            and float(ds["undecided_all"].values[a]) == 0)


def _as_code(ds, a) -> str:
    """The setting as EngineSettings(...) with its non-default fields (step caps included)."""
    eng = json.loads(ds["engine_settings"].values[a])
    default = EngineSettings().as_dict()
    diff = ", ".join(f"{k}={v!r}" for k, v in eng.items() if default.get(k) != v)
    return f"`EngineSettings({diff})`"


def _describe(ds, a, base):
    r = ds.isel(setting=a)
    return (f"`{r.label.item()}` = {_as_code(ds, a)}: cost {float(r.cost):.3f} core-s per trial "
            f"({float(r.cost) / float(ds['cost'].values[base]):.2f}x the baseline's), "
            f"E = {float(r.error):.2f} [{float(r.error_low):.2f}, {float(r.error_high):.2f}] "
            f"(noise floor {float(r.error_floor):.2f}, p = {float(r.error_p):.2f}), "
            f"pen/d = {float(r.penetration_over_d):.1e}, trials with a cap hit "
            f"{float(r.cap_hit_share):.2f}")


def recommend(ds: xr.Dataset) -> list[str]:
    """Presets picked from the measured settings by fixed rules (stated in the output)."""
    knob = ds["knob"].values
    K = ds.sizes["setting"]
    base = int(np.flatnonzero(knob == "baseline")[0])
    ref = int(np.flatnonzero(knob == "reference")[0])
    cost = ds["cost"].values
    caps = ds["cap_hit_share"].values
    ok = [a for a in range(K) if a != ref and _eligible(ds, a)]
    out = [
        "Eligible: J indistinguishable from the reference's (paired permutation p >= 0.05), "
        "largest interpenetration below 1% of d, no undecided trial. The resolution of this "
        f"run is the noise floor, E ~ {float(np.nanmedian(ds['error_floor'].values)):.2f}: "
        "smaller systematic errors in J are not detected.",
        "",
    ]
    if ok:
        cheap = min(cost[a] for a in ok)
        near = [a for a in ok if cost[a] <= 1.1 * cheap]
        fast = min(near, key=lambda a: ds["penetration_over_d"].values[a])
        out.append("- **fast** (of the eligible settings within +10% of the cheapest one's "
                   f"cost, the one with the smallest interpenetration): "
                   f"{_describe(ds, fast, base)}.")
    else:
        out.append("- **fast**: no measured setting is eligible.")
    eng = [json.loads(e) for e in ds["engine_settings"].values]
    same = [a for a in ok if eng[a]["dt"] == eng[base]["dt"] and eng[a]["tol"] == eng[base]["tol"]]
    healthy = [a for a in same if cost[a] <= 1.1 * cost[base] and caps[a] <= 0.5 * caps[base]]
    if _eligible(ds, base) and not healthy:
        out.append(f"- **paper** (the baseline, eligible): {_describe(ds, base, base)}.")
    elif healthy:
        pick = min(healthy, key=lambda a: (caps[a], cost[a]))
        out.append(
            "- **paper** (the paper's dt and tol; the eligible setting within +10% of the "
            "baseline's cost that at least halves the share of trials hitting the sweep cap, "
            f"which the workflow counts unhealthy): {_describe(ds, pick, base)}; the baseline: "
            f"{_describe(ds, base, base)}.")
    else:
        out.append(f"- **paper**: the baseline is not eligible: {_describe(ds, base, base)}.")
    fine = [a for a in ok if eng[a]["dt"] <= 0.5 * eng[base]["dt"]
            and eng[a]["tol"] <= 0.1 * eng[base]["tol"]]
    if fine:
        pick = min(fine, key=lambda a: cost[a])
        out.append("- **fine** (the cheapest eligible setting refining both dt (at most half "
                   "the baseline's) and tol (at most a tenth)): "
                   f"{_describe(ds, pick, base)}.")
    else:
        out.append("- **fine**: no eligible setting refining both dt and tol was measured; the "
                   "reference itself: " + _describe(ds, ref, base) + ".")
    return out


def verdicts(ds: xr.Dataset) -> list[str]:
    """Per knob, from the coarsest to the finest value: E (p) and E_base (p_base), and
    whether the knob changes J beyond its intervals at all."""
    out = []
    knob = ds["knob"].values
    labels = ds["label"].values
    base = int(np.flatnonzero(knob == "baseline")[0])
    for kn in KNOBS:
        rows = [int(i) for i in np.flatnonzero(knob == kn)]
        if not rows:
            continue
        vals = [ds["value"].values[i] for i in rows]
        if kn in FINER:
            base_v = getattr(preset(json.loads(ds.attrs["block"])["base"]), kn)
            rows = [*rows, base]
            vals = [*vals, _fmt(base_v)]
            key = [FINER[kn](float(v)) for v in vals]
            o = np.argsort(key)
            rows = [rows[i] for i in o]
            vals = [vals[i] for i in o]
        else:
            rows = [base, *rows]
            vals = ["(baseline)", *vals]
        sig_base = [i for i in rows if i != base and ds["error_base_p"].values[i] < 0.05]
        parts = [
            f"{kn}={v}: E = {_f(float(ds['error'].values[i]))} (p = "
            f"{_f(float(ds['error_p'].values[i]), 3)}), E_base = "
            f"{_f(float(ds['error_base'].values[i]))} (p = "
            f"{_f(float(ds['error_base_p'].values[i]), 3)}), cost "
            f"{_f(float(ds['cost'].values[i]), 3)}"
            for i, v in zip(rows, vals, strict=True)
        ]
        kind = "refinable" if kn in FINER else "categorical (nothing to refine)"
        verdict = (
            "changes J beyond its intervals against the baseline at "
            + ", ".join(str(labels[i]) for i in sig_base)
            if sig_base else "no value changes J beyond its intervals against the baseline"
        )
        out += [f"- **{kn}** ({kind}; {verdict}): " + "; ".join(parts) + "."]
    return out


# ------------------------------------------------------------------ command line
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeclog.studies.convergence", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="one setting over every scene -> per-trial dataset")
    r.add_argument("--spec", required=True, help="JSON from pipeclog.studies.convergence.spec_of")
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--out", required=True)
    p = sub.add_parser("report", help="setting datasets -> study dataset, figure, table")
    p.add_argument("--block", required=True, help="the config's convergence block (JSON)")
    p.add_argument("--inputs", nargs="+", required=True)
    p.add_argument("--nc", required=True)
    p.add_argument("--figure", required=True)
    p.add_argument("--table", required=True)
    p.add_argument("--power", help="the power study's dataset (pipeclog.studies.power; optional)")
    p.add_argument("--accuracy", help="its errors without sampling (pipeclog.studies.accuracy JSON)")
    p.add_argument("--power-against", help="the power study paired against the paper preset "
                                           "(pipeclog.studies.power report --against-nc; optional)")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        spec = json.loads(a.spec)
        ds = run_setting(spec, threads=a.threads)
        write_netcdf(ds, a.out)
        print(f"wrote {a.out}: setting {spec['setting']['id']}, "
              f"{float(ds.cpu_seconds.sum()):.1f} core-s")
        return 0
    block = json.loads(a.block)
    datasets = [xr.load_dataset(path) for path in a.inputs]
    ds = summarize(datasets, block)
    write_netcdf(ds, a.nc)
    power_ds = xr.load_dataset(a.power) if a.power else None
    accuracy = json.loads(Path(a.accuracy).read_text())["settings"] if a.accuracy else None
    plot(ds, a.figure, power_ds, accuracy)
    text = table(ds)
    if power_ds is not None:
        from pipeclog.studies import power

        head, _, rest = text.partition("\n\n")
        vs = xr.load_dataset(a.power_against) if a.power_against else None
        text = (head + "\n\n" + power.section(power_ds, accuracy, vs)
                + "\n## Knob screening\n\n"
                + rest.replace("\n## ", "\n### "))
    io.write_text(text, a.table)
    print(f"wrote {a.nc}, {a.figure}, {a.table}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
