"""Chunks and sweeps: run one grid point's trials into a dataset, combine chunks per sweep.

``simulate_chunk(point, trials, settings, ...)`` -> chunk dataset (one grid point):

* coordinates ``d`` (m), ``D_over_d``, ``mu``, ``N`` (scalars) and ``trial`` (T,);
* per-trial observables over ``trial`` (names, units, dims from variables.yaml);
* ragged groups: a count variable over ``trial`` with ``sample_dimension``, samples along
  that flat dimension, and ``<sample_dimension>_instance`` (the trial position);
* cost scalars ``wall_seconds``, ``core_seconds`` (wall x threads), ``cpu_seconds``.

``aggregate(paths)`` -> sweep dataset:

* per-trial variables over ``(D_over_d, mu, N, trial)``; the axes are the sorted union of
  the chunks' values, ``trial`` the union of their trial indices. A (point, trial) no chunk
  holds is missing: NaN in memory (integer variables too, so they are float64 there), and on
  disk the registry's integer dtype with ``_FillValue`` (see io.py);
* ragged samples stay flat along their sample dimension, in C order of
  ``(D_over_d, mu, N, trial)``; ``<sample_dimension>_instance`` is the flat C-order index of
  each sample's instance, the count variable is over ``(D_over_d, mu, N, trial)``;
* over ``(D_over_d, mu, N)``: ``n_trials``, ``n_clogged``, ``n_flowed``, ``n_undecided``,
  ``n_unhealthy``, ``J = n_clogged / (n_clogged + n_flowed)`` over the healthy trials
  (``stats.outcome_counts``, the one definition) with its Wilson 95% interval
  ``J_low``, ``J_high`` (NaN with no decided trial), the summed cost and
  ``core_seconds_per_trial``.

Chunks that disagree on engine settings, seed, observables or ``d``, or that hold the same
(point, trial) twice, are refused with an error naming the files.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import xarray as xr

from pipeclog.data import io
from pipeclog.model.observables import compute_observables
from pipeclog.model.protocol import DEFAULT_SEED, SEED_RULE, PipePoint, run_trials
from pipeclog.model.settings import EngineSettings
from pipeclog.model.soft import SoftSettings, run_soft_trials
from pipeclog.pipeline.grid import fmt
from pipeclog.stats.intervals import outcome_counts, wilson

# the scene's attributes beyond the point, present only where they differ from the paper's
# scene (``_scene``): equal disks, the column placed at once
SCENE = ("dispersity", "size_distribution", "filling", "dimension")
CONSISTENT = ("engine_settings", "seed", "seed_rule", "observables", "settings_hash", "mu_w",
              *SCENE)
# what a sweep whose preset depends on N (config ``accuracy: {N: preset}``, grid.accuracy_at)
# lets differ between its N, and only between them
PER_N = ("engine_settings", "settings_hash")
COST = ("wall_seconds", "core_seconds", "cpu_seconds")


def simulate_chunk(
    point: PipePoint,
    trials,
    settings: EngineSettings | None = None,
    *,
    sweep: str = "",
    seed: int = DEFAULT_SEED,
    observables=("core",),
    threads: int | None = None,
    accuracy: str = "",
    settings_hash: str = "",
    command=None,
) -> xr.Dataset:
    """Run ``trials`` (a count or a sequence of indices) at ``point``; the chunk dataset."""
    settings = settings or EngineSettings()
    groups = list(dict.fromkeys(["core", *observables]))
    cpu0 = time.process_time()
    run = run_soft_trials if isinstance(settings, SoftSettings) else run_trials
    res = run(
        point, trials, settings, seed=seed, keep_state=len(groups) > 1, threads=threads
    )
    cpu = time.process_time() - cpu0
    obs = compute_observables(res, groups)
    T = len(res.trials)
    ds = xr.Dataset(
        coords={
            "d": point.d,
            "D_over_d": point.D_over_d,
            "mu": point.mu,
            "N": np.int32(point.N),
            "trial": ("trial", res.trials.astype(np.int32)),
        }
    )
    for name, values in obs.items():
        dims = io.spec(name).dims
        values = np.asarray(values)
        if dims == ("trial",) and values.shape != (T,):
            raise ValueError(f"observable {name}: shape {values.shape}, expected ({T},)")
        ds[name] = (dims, values)
    for count, sample in io.ragged_pairs().items():
        if count in ds:
            ds[f"{sample}_instance"] = (sample, np.repeat(np.arange(T), ds[count].values))
    ds["wall_seconds"] = res.wall_seconds
    ds["core_seconds"] = res.wall_seconds * res.threads
    ds["cpu_seconds"] = cpu
    ds.attrs = io.provenance_attrs(
        f"pipeclog chunk: sweep {sweep or '-'}, d={point.d} m, D/d={point.D_over_d}, "
        f"mu={point.mu}, N={point.N}, trials {int(res.trials[0])}..{int(res.trials[-1])}",
        command=command,
        sweep=sweep,
        accuracy=accuracy,
        engine_settings=settings.as_dict(),
        seed=int(seed),
        seed_rule=SEED_RULE,
        observables=" ".join(groups),
        settings_hash=settings_hash,
        threads=int(res.threads),
        config_hash=io.config_hash(
            {
                "point": [point.d, point.D_over_d, point.mu, point.N],
                "trials": res.trials.tolist(),
                "engine": settings.as_dict(),
                "seed": int(seed),
                "observables": groups,
                **({"mu_w": point.mu_w} if point.mu_w is not None else {}),
                **_scene(point),
            }
        ),
        **_wall_friction(point),
        **_scene(point),
    )
    return io.annotate(ds)


def _wall_friction(point) -> dict:
    """The ``mu_w`` attribute of a chunk whose wall friction differs from ``mu`` (its ``mu``
    coordinate is then the disk-disk friction mu_p); none when mu_w = mu_p = mu."""
    return {} if point.mu_w is None else {"mu_w": float(point.mu_w)}


def _scene(point) -> dict:
    """The ``dispersity`` and ``size_distribution`` attributes of a polydisperse chunk,
    ``filling`` of a chunk not filled at once and ``dimension`` of a chunk of spheres; none
    for the paper's scene (equal disks, the column placed at once)."""
    out = {}
    if point.dispersity != 0:
        out = {"dispersity": float(point.dispersity),
               "size_distribution": point.size_distribution}
    if point.filling != "simultaneous":
        out["filling"] = point.filling
    if point.dimension != 2:
        out["dimension"] = int(point.dimension)  # spheres in a cylinder
    return out


def _check_consistent(chunks, paths, keys=(*CONSISTENT, "d")):
    for key in keys:
        values = {}
        for ds, path in zip(chunks, paths, strict=True):
            v = float(ds["d"]) if key == "d" else ds.attrs.get(key)
            values.setdefault(str(v), path)
        if len(values) > 1:
            (a, pa), (b, pb) = list(values.items())[:2]
            raise io.DatasetError(f"chunks disagree on {key}: {pa} has {a}, {pb} has {b}")


def aggregate(
    paths, sweep: str = "", sweep_config: str | dict | None = None, command=None,
    regenerate: str = "",
) -> xr.Dataset:
    """Combine chunk files into one sweep dataset (layout: module docstring)."""
    paths = [Path(p) for p in paths]
    if not paths:
        raise ValueError("aggregate: no chunk files given")
    chunks = [io.open_dataset(p, kind="chunk") for p in paths]
    cfg = (
        sweep_config
        if isinstance(sweep_config, str) or sweep_config is None
        else (io.canonical_json(sweep_config))
    )
    by_N = _settings_by_N(chunks, paths, json.loads(cfg) if cfg else {})
    axes = {k: np.unique([c[k].values for c in chunks]) for k in io.POINT_DIMS}
    axes["trial"] = np.unique(np.concatenate([c["trial"].values for c in chunks]))
    shape = tuple(len(v) for v in axes.values())
    owner = np.full(shape, -1)
    where = []
    for i, c in enumerate(chunks):
        pos = [int(np.searchsorted(axes[k], c[k].values)) for k in io.POINT_DIMS]
        t = np.searchsorted(axes["trial"], c["trial"].values)
        taken = owner[(*pos, t)]
        if (taken >= 0).any():
            j = int(taken[taken >= 0][0])
            raise io.DatasetError(
                f"{paths[i]} and {paths[j]} both hold trials of D/d="
                f"{float(c.D_over_d)}, mu={float(c.mu)}, N={int(c.N)}"
            )
        owner[(*pos, t)] = i
        where.append((*pos, t))
    # every per-trial variable of any chunk: a chunk restored from the campaign archive
    # (pipeclog.data.archive) lacks the solver diagnostics, and its bulk contacts where the archive
    # did not keep them; those trials stay at the fill value (not recorded)
    per_trial = list(dict.fromkeys(n for c in chunks for n in c.data_vars
                                   if c[n].dims == ("trial",)))
    samples = {s for n, s in io.ragged_pairs().items() if n in per_trial}
    out = xr.Dataset(coords={k: (k, v) for k, v in axes.items()})
    out.coords["d"] = float(chunks[0]["d"])
    for name in per_trial:
        arr = np.full(shape, np.nan)
        for c, w in zip(chunks, where, strict=True):
            if name in c:
                arr[w] = c[name].values
        out[name] = ((*io.POINT_DIMS, "trial"), arr)
    for sample in samples:
        _gather_samples(out, chunks, where, shape, sample)
    point_shape = shape[:3]
    for name in COST:
        arr = np.zeros(point_shape)
        for c, w in zip(chunks, where, strict=True):
            arr[w[:3]] += float(c[name]) if name in c else np.nan
        out[name] = (io.POINT_DIMS, arr)
    _add_counts(out)
    attrs = {k: chunks[0].attrs.get(k, "") for k in CONSISTENT}
    attrs.update(by_N)
    for key in ("mu_w", *SCENE):
        if attrs[key] == "":
            del attrs[key]  # mu_w = mu_p = mu; monodisperse disks; filled at once; 2D
    commits = sorted({c.attrs.get("git_commit", "unknown") for c in chunks})
    out.attrs = io.provenance_attrs(
        f"pipeclog sweep {sweep or '-'}: clogging of "
        + ("spheres in a vertical cylinder" if attrs.get("dimension") == 3
           else "disks in a 2D vertical pipe"),
        command=command,
        sweep=sweep,
        **attrs,
        chunks=len(paths),
        chunk_git_commits=" ".join(commits),
        sweep_config=cfg or "",
        config_hash=io.config_hash(json.loads(cfg)) if cfg else "",
        **({"regenerate": regenerate} if regenerate else {}),
    )
    return io.annotate(out)


def _settings_by_N(chunks, paths, sweep_config: dict) -> dict:
    """Check that the chunks agree on what decides their content, and return the sweep's
    per-N attributes: none when they agree on everything. A sweep whose config sets its preset
    per N (``accuracy`` a mapping) may differ in engine settings and settings hash between N,
    never within one; its ``engine_settings`` attribute is then {"by_N": {N: settings}} (JSON)
    and its ``settings_hash`` "N=<N>:<hash>" pairs, space-separated."""
    if not isinstance(sweep_config.get("accuracy"), dict):
        _check_consistent(chunks, paths)
        return {}
    _check_consistent(chunks, paths, keys=(*(k for k in CONSISTENT if k not in PER_N), "d"))
    groups = {}
    for c, path in zip(chunks, paths, strict=True):
        cs, ps = groups.setdefault(int(c["N"]), ([], []))
        cs.append(c)
        ps.append(path)
    for cs, ps in groups.values():
        _check_consistent(cs, ps, keys=PER_N)
    first = {N: groups[N][0][0].attrs for N in sorted(groups)}
    if len({a.get("engine_settings") for a in first.values()}) == 1:
        return {}
    return {
        "engine_settings": io.canonical_json(
            {"by_N": {str(N): json.loads(a["engine_settings"]) for N, a in first.items()}}),
        "settings_hash": " ".join(f"N={N}:{a['settings_hash']}" for N, a in first.items()),
    }


def _gather_samples(out, chunks, where, shape, sample):
    count = next(n for n, s in io.ragged_pairs().items() if s == sample)
    names = list(dict.fromkeys(
        n for c in chunks for n in c.data_vars
        if c[n].dims == (sample,) and n != f"{sample}_instance"
    ))
    inst, cols = [], {n: [] for n in names}
    for c, w in zip(chunks, where, strict=True):
        if count not in c:
            continue  # this chunk's samples were not kept (pipeclog.data.archive)
        flat = np.ravel_multi_index(
            tuple(np.broadcast_to(np.asarray(a), w[3].shape) for a in w), shape
        )
        inst.append(np.repeat(flat, c[count].values.astype(np.int64)))
        for n in names:
            cols[n].append(c[n].values)
    inst = np.concatenate(inst) if inst else np.zeros(0, np.int64)
    order = np.argsort(inst, kind="stable")
    out[f"{sample}_instance"] = (sample, inst[order])
    for n in names:
        out[n] = (sample, np.concatenate(cols[n])[order])


def _add_counts(out):
    counts = outcome_counts(out["outcome"].values, out["healthy"].values if "healthy" in out
                            else None)
    J = counts.pop("J")
    if "healthy" not in out:
        counts.pop("n_unhealthy")
    n = counts
    for key, v in n.items():
        out[key] = (io.POINT_DIMS, v.astype(np.int32))
    decided = n["n_clogged"] + n["n_flowed"]
    with np.errstate(invalid="ignore", divide="ignore"):
        per_trial = np.where(n["n_trials"] > 0, out["core_seconds"].values / n["n_trials"], np.nan)
    lo, hi = wilson(n["n_clogged"], decided)
    out["J"] = (io.POINT_DIMS, J)
    out["J_low"] = (io.POINT_DIMS, np.asarray(lo, float).reshape(J.shape))
    out["J_high"] = (io.POINT_DIMS, np.asarray(hi, float).reshape(J.shape))
    out["core_seconds_per_trial"] = (io.POINT_DIMS, per_trial)


def summary_table(ds: xr.Dataset) -> str:
    """J per point as tab-separated text (the report's sweep table)."""
    cols = [
        "n_trials",
        "n_clogged",
        "n_flowed",
        "n_undecided",
        "n_unhealthy",
        "J",
        "J_low",
        "J_high",
        "core_seconds_per_trial",
    ]
    cols = [c for c in cols if c in ds]
    lines = ["\t".join(["D_over_d", "mu", "N", *cols])]
    for D in ds.D_over_d.values:
        for mu in ds.mu.values:
            for N in ds.N.values:
                row = ds.sel(D_over_d=D, mu=mu, N=N)
                vals = [f"{float(row[c]):.6g}" for c in cols]
                lines.append("\t".join([fmt(D), fmt(mu), str(int(N)), *vals]))
    return "\n".join(lines) + "\n"
