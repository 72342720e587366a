"""Reading sweep and probe datasets for plotting: points, per-trial values, ragged samples.

A sweep dataset (``results/<name>/sweeps/<sweep>.nc``, see io.py and pipeline.py) holds per-trial
variables over (D_over_d, mu, N, trial) (missing points NaN, integers decoded as float),
J, J_low, J_high over (D_over_d, mu, N), and ragged samples along flat sample dimensions
with a ``<sample_dimension>_instance`` variable: the flat C-order index into the count
variable's dims of each sample's trial. Nothing here simulates.
"""

from __future__ import annotations

import numpy as np

from pipeclog.data import io, points
from pipeclog.figures.theory import G_DEFAULT, free_flow_time
from pipeclog.stats.intervals import wilson


def coord(ds, dim) -> np.ndarray:
    return np.asarray(ds[dim].values, float) if dim in ds.coords else np.zeros(0)


def loc(ds, dim, value) -> int | None:
    """Index of ``value`` along ``dim`` (None if the dataset lacks it)."""
    v = coord(ds, dim)
    hit = points.matches(v, value)
    return int(hit[0]) if len(hit) else None


def at(ds, **sel):
    """``ds`` at exact coordinate values (None for an absent point); unnamed dims stay."""
    idx = {}
    for dim, value in sel.items():
        if value is None:
            continue
        i = loc(ds, dim, value)
        if i is None:
            return None
        idx[dim] = i
    return ds.isel(idx)


def pick(available, wanted, tol=0.051) -> list[float]:
    """For each wanted value the nearest available one within ``tol`` (no repeats)."""
    available = np.asarray(sorted(set(np.round(np.asarray(available, float), 9))))
    out = []
    for w in wanted:
        if len(available) == 0:
            break
        k = int(np.argmin(np.abs(available - w)))
        if abs(available[k] - w) <= tol and available[k] not in out:
            out.append(float(available[k]))
    return out


def nearest(available, wanted) -> float | None:
    available = np.asarray(available, float)
    return float(available[np.argmin(np.abs(available - wanted))]) if len(available) else None


def disk_diameter(ds) -> float:
    return float(ds["d"].values) if "d" in ds.variables else 0.01


def gravity(ds) -> float:
    try:
        return float(io.engine_settings(ds).get("g", G_DEFAULT))
    except (ValueError, KeyError, TypeError):
        return G_DEFAULT


def free_flow_threshold(ds) -> float:
    return free_flow_time(disk_diameter(ds), gravity(ds))


# ---------------------------------------------------------------- curves over D/d or mu
def j_curve(ds, along="D_over_d", **sel):
    """(x, J, J_low, J_high) along ``along`` at fixed other coordinates; NaN points dropped."""
    sub = at(ds, **sel)
    if sub is None or "J" not in ds:
        return (np.zeros(0),) * 4
    x = coord(sub, along)
    J, lo, hi = (np.asarray(sub[v].values, float).reshape(-1) for v in ("J", "J_low", "J_high"))
    ok = np.isfinite(J)
    return x[ok], J[ok], lo[ok], hi[ok]


def j_counts(ds, along="D_over_d", **sel) -> np.ndarray:
    """The decided healthy trials (clogged + flowed) behind each point of ``j_curve``."""
    sub = at(ds, **sel)
    if sub is None or "J" not in ds:
        return np.zeros(0, int)
    J = np.asarray(sub["J"].values, float).reshape(-1)
    n = (np.asarray(sub["n_clogged"].values) + np.asarray(sub["n_flowed"].values)).reshape(-1)
    return n[np.isfinite(J)].astype(int)


def trial_values(ds, var, where=None, **sel) -> np.ndarray:
    """Finite per-trial values of ``var`` at one point; ``where(sub)`` a boolean trial mask."""
    sub = at(ds, **sel)
    if sub is None or var not in ds:
        return np.zeros(0)
    v = np.asarray(sub[var].values, float).reshape(-1)
    mask = np.isfinite(v)
    if where is not None:
        mask &= np.asarray(where(sub), bool).reshape(-1)
    return v[mask]


def clogged(sub):
    return np.asarray(sub["outcome"].values) == 1


def mean_curve(ds, var, along="D_over_d", where=None, scale=1.0, **sel):
    """(x, mean, standard error, n) of a per-trial variable along ``along``."""
    xs, m, e, n = [], [], [], []
    for x in coord(ds, along):
        v = trial_values(ds, var, where=where, **{along: x}, **sel) * scale
        if len(v) == 0:
            continue
        xs.append(x)
        m.append(v.mean())
        e.append(v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0)
        n.append(len(v))
    return np.array(xs), np.array(m), np.array(e), np.array(n, int)


def fraction_curve(ds, var, predicate, along="D_over_d", where=clogged, **sel):
    """(x, P, low, high, n): fraction of trials (those ``where`` selects) whose ``var``
    satisfies ``predicate``, with its Wilson 95% interval; points with n = 0 dropped."""
    xs, P, lo, hi, n = [], [], [], [], []
    for x in coord(ds, along):
        sub = at(ds, **{along: x}, **sel)
        if sub is None or var not in ds:
            continue
        mask = np.asarray(where(sub), bool).reshape(-1)
        v = np.asarray(sub[var].values, float).reshape(-1)[mask]
        v = v[np.isfinite(v)]
        if len(v) == 0:
            continue
        k = int(np.count_nonzero(predicate(v)))
        a, b = wilson(k, len(v))
        xs.append(x)
        P.append(k / len(v))
        lo.append(a)
        hi.append(b)
        n.append(len(v))
    return tuple(np.array(a) for a in (xs, P, lo, hi)) + (np.array(n, int),)


def fraction_grid(ds, var, predicate, where=clogged, **sel):
    """Fraction over the (D_over_d, mu) grid (NaN where no trial qualifies)."""
    Dd, mu = coord(ds, "D_over_d"), coord(ds, "mu")
    out = np.full((len(Dd), len(mu)), np.nan)
    for a, x in enumerate(Dd):
        for b, m in enumerate(mu):
            sub = at(ds, D_over_d=x, mu=m, **sel)
            if sub is None or var not in ds:
                continue
            v = np.asarray(sub[var].values, float).reshape(-1)
            v = v[np.asarray(where(sub), bool).reshape(-1) & np.isfinite(v)]
            if len(v):
                out[a, b] = np.count_nonzero(predicate(v)) / len(v)
    return Dd, mu, out


# ---------------------------------------------------------------- ragged samples
def count_variable(ds, sample_dim) -> str | None:
    for name in ds.variables:
        attrs = ds[name].attrs  # files written before the attribute's rename carry CF's name
        if attrs.get("ragged_sample_dimension", attrs.get("sample_dimension")) == sample_dim:
            return str(name)
    guess = {"arch_contact": "arch_contact_count", "bulk_contact": "bulk_contact_count"}
    return guess.get(sample_dim) if guess.get(sample_dim) in ds else None


def instances(ds, sample_dim) -> np.ndarray:
    """Flat C-order instance index of every sample along ``sample_dim``."""
    name = f"{sample_dim}_instance"
    if name in ds:
        return np.asarray(ds[name].values, np.int64)
    count = np.nan_to_num(np.asarray(ds[count_variable(ds, sample_dim)].values, float))
    return np.repeat(np.arange(count.size), count.reshape(-1).astype(np.int64))


def ragged(ds, var, **sel):
    """(samples, instance) of a ragged variable at one point: the samples of the trials
    there and each one's flat instance index (to group them by trial)."""
    if var not in ds:
        return np.zeros(0), np.zeros(0, np.int64)
    sdim = ds[var].dims[0]
    inst = instances(ds, sdim)
    cname = count_variable(ds, sdim)
    dims = ds[cname].dims
    shape = ds[cname].shape
    where = np.unravel_index(inst, shape)
    mask = np.ones(len(inst), bool)
    for dim, value in sel.items():
        if value is None:
            continue
        i = loc(ds, dim, value)
        if i is None:
            return np.zeros(0), np.zeros(0, np.int64)
        mask &= where[dims.index(dim)] == i
    return np.asarray(ds[var].values)[mask], inst[mask]


def n_clogs(ds, **sel) -> int:
    sub = at(ds, **sel)
    if sub is None or "outcome" not in ds:
        return 0
    return int(np.count_nonzero(np.asarray(sub["outcome"].values) == 1))


def cell_edges(v) -> np.ndarray:
    """The edges of the cells centred on the values ``v`` (a colour map's cells)."""
    v = np.asarray(v, float)
    if len(v) == 1:
        return np.array([v[0] - 0.05, v[0] + 0.05])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
