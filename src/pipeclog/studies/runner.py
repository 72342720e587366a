"""The one runner every study uses: one setting's trials at every scene of a spec.

A spec is plain JSON, made by a study's design (``convergence.design.spec_of``: one setting,
every scene; ``power.design.spec_of``: one job, one scene and one chunk of trials):

* ``setting``: {id, knob, value, overrides}; ``engine``: the EngineSettings fields (step
  caps included); ``seed``;
* ``d`` (m), ``N`` (disks), ``scenes`` ([[D/d, mu], ...]), ``trials``;
* optionally ``trial_start`` (the trials are indices trial_start .. trial_start + trials - 1;
  default 0: a trial's seed depends only on its point and index, so every setting runs the
  same initial columns) and ``scene_index`` (a one-scene job's index in its study).

Its dataset (registry table ``runs``, src/pipeclog/data/variables.yaml; S scenes, T trials):
per (scene, trial) the variables of PER_TRIAL as float64 (outcome 0 flowed, 1 clogged,
2 undecided; theta in rad, h_p_i and max_penetration in m, t_end in s); per scene the CPU time
of its batch (one thread: core-seconds, the setting's cost) and its wall time (s).
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import xarray as xr

from pipeclog.data import io
from pipeclog.model.observables import compute_observables
from pipeclog.model.protocol import PipePoint, run_trials
from pipeclog.model.settings import EngineSettings

PER_TRIAL = (
    "outcome", "arch_found", "theta_left", "theta_right", "max_penetration", "max_residual",
    "max_residual_discharge", "cap_hits", "cap_hits_settle", "settled", "iterations_mean",
    "t_end", "h_p_i", "phi_b",
)
TABLE = "runs"  # the registry table of a run's dataset
TITLES = {
    "convergence": "pipeclog convergence: setting {id}",
    "power": "pipeclog power study: setting {id}",
}


def run_setting(spec: dict, threads: int = 1, study: str = "convergence") -> xr.Dataset:
    """Run every scene of ``spec`` (module docstring) with its setting: the runs dataset,
    titled for ``study`` (a key of TITLES)."""
    eng = spec["engine"]
    settings = EngineSettings(**eng)
    scenes = spec["scenes"]
    T = int(spec["trials"])
    first = int(spec.get("trial_start", 0))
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
    index = [int(spec["scene_index"])] if "scene_index" in spec else np.arange(S)
    ds = dataset(index, np.arange(first, first + T), [s[0] for s in scenes],
                 [s[1] for s in scenes], data, cpu, wall)
    st = spec["setting"]
    ds.attrs = io.provenance_attrs(
        TITLES[study].format(id=st["id"]),
        setting=st["id"], knob=st["knob"], value=st["value"],
        overrides=st["overrides"], engine_settings=eng, spec=spec,
        N=int(spec["N"]), d=float(spec["d"]), seed=int(spec["seed"]), threads=int(threads),
    )
    return ds


def dataset(scene, trial, D_over_d, mu, per_trial: dict, cpu_seconds, wall_seconds
            ) -> xr.Dataset:
    """A runs dataset from its arrays (``per_trial``: {name: [S, T] array}), its attributes
    from the registry; no global attributes."""
    ds = xr.Dataset(coords={
        "scene": ("scene", np.asarray(scene, dtype=np.int64)),
        "trial": ("trial", np.asarray(trial, dtype=np.int64)),
        "D_over_d": ("scene", np.asarray(D_over_d, dtype=float)),
        "mu": ("scene", np.asarray(mu, dtype=float)),
    })
    for name, arr in per_trial.items():
        ds[name] = (("scene", "trial"), arr)
    ds["cpu_seconds"] = ("scene", np.asarray(cpu_seconds, dtype=float))
    ds["wall_seconds"] = ("scene", np.asarray(wall_seconds, dtype=float))
    return io.annotate(ds, TABLE)


def write(ds: xr.Dataset, path, table: str = TABLE):
    """Write a study's dataset atomically, its attributes from the registry table ``table``
    (``runs``, ``convergence``, ``power``)."""
    return io.write_dataset(ds, path, study=table)
