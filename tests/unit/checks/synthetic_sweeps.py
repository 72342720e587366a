"""Synthetic sweep datasets with the layout of results/<name>/sweeps/{sweep}.nc, for the
checks' tests.

``make_sweep(x, mus, Ns, trials, J)`` draws outcomes from a known clogging probability
``J(x, mu, N)`` and fills the arch variables from the paper's own relations (Eq. 1 angles,
f_t = tan(theta/2) f_n on disk-disk arch contacts), so each claim's answer is known.
Per-trial variables are over (D_over_d, mu, N, trial); arch contacts are a CF contiguous ragged
array over ``arch_contact`` with ``arch_contact_count`` over (D_over_d, mu, N, trial).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

D_GRID_10 = [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9,
             2.95, 3.0]


def eq8(mu):
    return max((3 - mu**2) / (1 + mu**2), 2.0)


def paper_like_J(x, mu, N):
    """A J(D/d) shaped like Fig. 2: 0 below Eq. 8, high up to 2.73, lower after, ~0 at 3."""
    if x < eq8(mu) - 1e-9:
        return 0.0
    if x < 2.73 + 1e-9:  # the drop lies between 2.73 and the next point, 2.75
        return 0.9
    if x < 2.9:
        return 0.55
    return 0.3 if x < 2.96 else 0.02


def make_sweep(x=D_GRID_10, mus=(0.4,), Ns=(50,), trials=100, J=paper_like_J, seed=0,
               theta_bias=0.0, healthy_share=1.0, d=0.01):
    rng = np.random.default_rng(seed)
    X, M, K, T = len(x), len(mus), len(Ns), trials
    shape = (X, M, K, T)
    p = np.array([[[J(xi, mu, N) for N in Ns] for mu in mus] for xi in x])
    outcome = (rng.random(shape) < p[..., None]).astype(float)
    healthy = (rng.random(shape) < healthy_share).astype(float)
    clog = outcome == 1
    xx = np.broadcast_to(np.asarray(x, float)[:, None, None, None], shape)
    mm = np.broadcast_to(np.asarray(mus, float)[None, :, None, None], shape)
    theta = np.arccos(0.5 * xx - 0.5) + theta_bias
    nan = np.full(shape, np.nan)
    data = {
        "outcome": outcome,
        "healthy": healthy,
        "arch_found": np.where(clog, 1.0, np.nan),
        "arch_size": np.where(clog, 3.0, np.nan),
        "theta_left": np.where(clog, theta + rng.normal(0, 0.02, shape), nan),
        "theta_right": np.where(clog, theta + rng.normal(0, 0.02, shape), nan),
        "N_f_pp": np.where(clog, 1.5 + 0.4 * (xx > 2.73) + rng.normal(0, 0.05, shape), nan),
        "N_f_pw": np.where(clog, 0.8 - 0.3 * (xx > 2.73) + rng.normal(0, 0.05, shape), nan),
        "phi_b": np.full(shape, 0.8),
        "cap_hits": np.zeros(shape),
    }
    # arch contacts: two disk-disk contacts obeying Eq. 7 at equality, two disk-wall contacts
    count = np.where(clog, 4, 0)
    fn, ft, kind, angle = [], [], [], []
    for idx in np.ndindex(shape):
        if not clog[idx]:
            continue
        th = 0.5 * (data["theta_left"][idx] + data["theta_right"][idx])
        f = rng.uniform(0.5, 2.0, 2)
        fn += [f[0], f[1], f[0], f[1]]
        ft += [np.tan(th / 2) * f[0], np.tan(th / 2) * f[1], 0.98 * mm[idx] * f[0],
               0.98 * mm[idx] * f[1]]
        kind += [0, 0, 1, 1]
        angle += [th, th, np.nan, np.nan]
    dims = ("D_over_d", "mu", "N", "trial")
    ds = xr.Dataset(
        {k: (dims, v) for k, v in data.items()},
        coords={"D_over_d": list(x), "mu": list(mus), "N": list(Ns), "trial": np.arange(T),
                "d": d},
    )
    ds["arch_contact_count"] = (dims, count.astype(np.int32))
    ds["arch_contact_instance"] = (("arch_contact",), np.repeat(np.arange(count.size),
                                                                  count.ravel()))
    for name, v in (("arch_fn", fn), ("arch_ft", ft), ("arch_kind", kind),
                    ("arch_angle", angle)):
        ds[name] = (("arch_contact",), np.asarray(v, dtype=float))
    # one engine setting for every synthetic sweep: a point in two sweeps is the same trials
    ds.attrs.update(title="synthetic sweep", config="tests", config_hash="synthetic",
                    engine_settings='{"synthetic": true}')
    return ds


def write_paper_like(folder, trials=100, seed=0, onset=True, **kw):
    """The sweeps of the default config (the onset_* refinement sweeps too, unless
    ``onset`` is false), written as folder/{sweep}.nc."""
    sweeps = {
        "n_scan": make_sweep(mus=(0.4,), Ns=(25, 40, 50, 75, 100, 200, 500), trials=trials,
                             seed=seed, **kw),
        "mu_scan": make_sweep(mus=(0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9), Ns=(50,),
                              trials=trials, seed=seed + 1, **kw),
        "n40_d10": make_sweep(Ns=(40,), trials=trials, seed=seed + 2, **kw),
        "n40_d12": make_sweep(Ns=(40,), trials=trials, seed=seed + 3, d=0.012, **kw),
    }
    if onset:
        # the refinement sweeps of config/config.yaml, 0.02 apart near each published edge
        def near(a, b):
            return list(np.round(np.arange(a, b + 1e-9, 0.02), 2))

        sweeps["onset_N"] = make_sweep(near(2.35, 2.55), mus=(0.4,),
                                       Ns=(25, 40, 50, 75, 100, 200), trials=2 * trials,
                                       seed=seed + 4, **kw)
        for i, (name, mu, a, b) in enumerate((("onset_mu01", 0.1, 2.86, 3.0),
                                              ("onset_mu025", 0.25, 2.67, 2.87),
                                              ("onset_mu03", 0.3, 2.57, 2.77),
                                              ("onset_mu05", 0.5, 2.10, 2.30))):
            sweeps[name] = make_sweep(near(a, b), mus=(mu,), Ns=(50,), trials=2 * trials,
                                      seed=seed + 5 + i, **kw)
    for name, ds in sweeps.items():
        ds.to_netcdf(f"{folder}/{name}.nc")
    return sweeps
