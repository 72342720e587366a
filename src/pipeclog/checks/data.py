"""Reading the sweep datasets for the checks: one sweep with fixed coordinates as arrays
[D_over_d, trial], J per point (clogged k of n decided healthy trials), the paper's Eq. 1 and
Eq. 8, and the diagnostics a failing claim reports. The layout read is described in
``pipeclog.checks`` (the package docstring) and variables.yaml.
"""

from __future__ import annotations

import numpy as np

from pipeclog.data import points
from pipeclog.stats import intervals as stats
from pipeclog.stats.intervals import outcome_counts

CANONICAL = ("D_over_d", "mu", "N", "trial")
VERDICTS = ("pass", "fail", "not enough data")
NED = "not enough data"
J_VARS = ("outcome", "healthy")
ARCH_VARS = J_VARS + ("arch_found", "arch_size")
CONTACT_VARS = ARCH_VARS + ("arch_contact_count", "arch_fn", "arch_ft", "arch_kind",
                            "arch_angle")


class NotEnoughData(Exception):
    """The data cannot resolve a claim; the message says why. ``points``: the grid points
    whose lack of trials is the reason, where known (the decide loop adds trials there)."""

    def __init__(self, message, points=None):
        super().__init__(message)
        self.points = points


def in_range(x, bounds):
    """Mask of the D/d values within [lo, hi] (1e-9 slack for values read from files)."""
    return (x >= bounds[0] - 1e-9) & (x <= bounds[1] + 1e-9)


def eq1_theta(D_over_d):
    """Eq. 1: angle (rad) of a symmetric three-disk arch, arccos(D/(2d) - 1/2)."""
    return np.arccos(0.5 * np.asarray(D_over_d, dtype=float) - 0.5)


def eq8_boundary(mu):
    """Eq. 8: the D/d where the flowing region ends, max((3 - mu^2) / (1 + mu^2), 2)."""
    mu = np.asarray(mu, dtype=float)
    return np.maximum((3 - mu**2) / (1 + mu**2), 2.0)


# ------------------------------------------------------------------------------ data access
class Source:
    """One sweep dataset with some coordinates fixed; arrays come out as [D_over_d, trial]."""

    def __init__(self, name, ds, select):
        self.name, self.ds, self.select = name, ds, dict(select or {})
        self.fixed = {c: index_of(ds, c, v) for c, v in self.select.items()}
        self.x = np.asarray(ds["D_over_d"].values, dtype=float)
        self._starts = None

    def __repr__(self):
        sel = ", ".join(f"{c}={v}" for c, v in self.select.items())
        return f"{self.name}({sel})" if sel else self.name

    def coord(self, name):
        return np.asarray(self.ds[name].values, dtype=float)

    def arr(self, name, **extra):
        if name not in self.ds.variables:
            raise NotEnoughData(f"{self.name}: variable {name!r} absent")
        a = canonical(self.ds, self.ds[name])
        idx = {**self.fixed, **extra}
        return a[tuple(idx.get(c, slice(None)) for c in CANONICAL)]

    def contacts(self, i_x, trials, **extra):
        """Per trial (list over ``trials``) a dict of that trial's arch contact arrays.

        Samples are found through ``arch_contact_instance`` (each sample's flat C-order index
        into ``arch_contact_count``) when present, else through the cumulated counts.
        """
        cnt = self.ds["arch_contact_count"]
        sample_dim = self.ds["arch_fn"].dims[0]
        if self._starts is None:
            c = np.nan_to_num(np.asarray(cnt.values, dtype=float), nan=0.0).clip(min=0)
            total = int(c.sum())
            if total != self.ds.sizes[sample_dim]:
                raise NotEnoughData(f"{self.name}: arch_contact_count sums to {total}, "
                                    f"{sample_dim} has {self.ds.sizes[sample_dim]}")
            inst = f"{sample_dim}_instance"
            if inst in self.ds.variables:
                idx = np.asarray(self.ds[inst].values, dtype=np.int64)
                if np.any(np.diff(idx) < 0):
                    raise NotEnoughData(f"{self.name}: {inst} is not in C order")
                flat = np.arange(c.size).reshape(c.shape)
                starts = np.searchsorted(idx, flat, "left")
                c = np.searchsorted(idx, flat, "right") - starts
            else:
                starts = (np.cumsum(c.ravel()) - c.ravel()).reshape(c.shape)
            self._starts = (canonical(self.ds, cnt.copy(data=starts)),
                            canonical(self.ds, cnt.copy(data=c)))
        idx = {**self.fixed, **extra}
        pick = tuple(idx.get(c, slice(None)) for c in CANONICAL[:-1]) + (slice(None),)
        s0 = self._starts[0][pick][i_x]
        c0 = self._starts[1][pick][i_x]
        flat = {v: np.asarray(self.ds[v].values) for v in CONTACT_VARS[-4:]}
        out = []
        for t in trials:
            a, m = int(s0[t]), int(c0[t])
            out.append({v[5:]: flat[v][a:a + m] for v in flat})
        return out


def canonical(ds, da):
    """``da`` as a numpy array over (D_over_d, mu, N, trial); scalar coordinates expanded."""
    for c in CANONICAL:
        if c not in da.dims:
            if c in ds.coords and ds[c].ndim == 0:
                da = da.expand_dims(c)
            elif c == "trial":
                da = da.expand_dims(c)
            else:
                raise NotEnoughData(f"variable {da.name!r} lacks dimension {c!r}")
    extra = set(da.dims) - set(CANONICAL)
    if extra:
        raise NotEnoughData(f"variable {da.name!r} has unexpected dimensions {sorted(extra)}")
    return np.asarray(da.transpose(*CANONICAL).values, dtype=float)


def index_of(ds, coord, value):
    if coord not in ds.coords:
        raise NotEnoughData(f"coordinate {coord!r} absent")
    vals = np.atleast_1d(np.asarray(ds[coord].values, dtype=float))
    hit = points.matches(vals, value)
    if hit.size == 0:
        raise NotEnoughData(f"{coord} = {value} not in the grid {vals.tolist()}")
    return int(hit[0])


def resolve(candidates, sweeps, needs):
    """The first candidate (sweep, select) whose sweep, coordinates and variables exist."""
    reasons = []
    for cand in candidates:
        name = cand["sweep"]
        if name not in sweeps:
            reasons.append(f"{name}: sweep missing")
            continue
        try:
            src = Source(name, sweeps[name], cand.get("select"))
        except NotEnoughData as e:
            reasons.append(f"{name}: {e}")
            continue
        missing = [v for v in needs if v not in src.ds.variables]
        if missing:
            reasons.append(f"{name}: variables {missing} absent")
            continue
        return src
    raise NotEnoughData("; ".join(reasons) or "no data source listed")


def j_points(src, opts, **extra):
    """Per D/d point: clogged k, decided healthy n, totals, usability and its reason."""
    out = src.arr("outcome", **extra)
    healthy = src.arr("healthy", **extra)
    c = outcome_counts(out, healthy, axis=1)  # the one definition of J (pipeclog.stats.intervals)
    n_total, unhealthy, undecided = c["n_trials"], c["n_unhealthy"], c["n_undecided"]
    k, n = c["n_clogged"], c["n_clogged"] + c["n_flowed"]
    decided = np.isin(out, (0, 1)) & (healthy == 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        s_unh = np.where(n_total > 0, unhealthy / np.maximum(n_total, 1), 1.0)
        s_und = np.where(n_total > 0, undecided / np.maximum(n_total, 1), 1.0)
    reason = np.full(len(n), "", dtype=object)
    reason[n < opts["min_trials"]] = f"< {opts['min_trials']} decided healthy trials"
    reason[s_und > opts["max_undecided_share"]] = "too many undecided trials"
    reason[s_unh > opts["max_unhealthy_share"]] = "too many unhealthy trials"
    reason[n_total == 0] = "no trials"
    return {"x": src.x, "k": k, "n": n, "n_total": n_total, "unhealthy": unhealthy,
            "undecided": undecided, "usable": reason == "", "reason": reason,
            "clogged": decided & (out == 1), "src": src, "extra": extra}


def point_index(P, x, need_usable=True):
    hit = points.matches(P["x"], x)
    if hit.size == 0:
        raise NotEnoughData(f"D/d = {x} not in the grid")
    i = int(hit[0])
    if need_usable and not P["usable"][i]:
        raise NotEnoughData(f"D/d = {x}: {P['reason'][i]} (n = {P['n'][i]})",
                            points=point_rows(P["src"], [P["x"][i]], P, **P["extra"]))
    return i


def curve_table(P, mask=None):
    """Per-point numbers for the report: D/d, J, Wilson interval, n, k, why unusable."""
    lo, hi = stats.wilson(P["k"], P["n"])
    rows = []
    for i, x in enumerate(P["x"]):
        if (mask is not None and not mask[i]) or P["n_total"][i] == 0:
            continue
        J = P["k"][i] / P["n"][i] if P["n"][i] else float("nan")
        rows.append({"D_over_d": float(x), "J": J, "low": float(lo[i]), "high": float(hi[i]),
                     "k": int(P["k"][i]), "n": int(P["n"][i]), "note": P["reason"][i]})
    return rows



def diagnose(src, points=None):
    """Measured candidates for a difference at the points a claim used (None: all)."""
    out = {"source": repr(src)}
    try:
        o = src.arr("outcome").reshape(len(src.x), -1)
        h = src.arr("healthy").reshape(len(src.x), -1) == 1
    except NotEnoughData:
        return out
    rows = np.ones(len(src.x), bool) if points is None else np.isin(
        np.round(src.x, 6), np.round(np.asarray(points, float), 6))
    o, h = o[rows], h[rows]
    valid = np.isin(o, (0, 1, 2))
    tot = int(valid.sum())
    if tot == 0:
        return out
    out.update(trials=tot, unhealthy_share=float((valid & ~h).sum() / tot),
               undecided_share=float((valid & (o == 2)).sum() / tot))
    for name, fn in (("phi_b", np.nanmean), ("max_residual", np.nanmedian),
                     ("iterations_mean", np.nanmean), ("t_end", np.nanmean)):
        if name in src.ds.variables:
            v = src.arr(name).reshape(len(src.x), -1)[rows][valid]
            out[f"{name}_{fn.__name__[3:]}"] = float(fn(v)) if np.isfinite(v).any() else None
    if "cap_hits" in src.ds.variables:
        v = src.arr("cap_hits").reshape(len(src.x), -1)[rows][valid]
        out["cap_hit_share"] = float(np.mean(v > 0)) if v.size else None
    for key in ("config", "config_hash", "source", "engine_settings"):
        if key in src.ds.attrs:
            out[key] = str(src.ds.attrs[key])
    return out


def point_rows(src, xs, P=None, **extra):
    """The grid points a statistic used, as rows {sweep, D_over_d, mu, N, n} (n: decided
    healthy trials): what the report counts and where the decide loop adds trials."""
    idx = {**src.fixed, **extra}
    coord = {c: float(np.atleast_1d(src.ds[c].values)[idx.get(c, 0)]) for c in ("mu", "N")}
    rows = []
    for x in np.atleast_1d(np.asarray(xs, dtype=float)):
        n = None
        if P is not None:
            hit = points.matches(P["x"], x)
            n = int(P["n"][hit[0]]) if hit.size else None
        cost = None
        if "core_seconds_per_trial" in src.ds.variables:
            hit = points.matches(src.x, x)
            if hit.size:
                c = canonical(src.ds, src.ds["core_seconds_per_trial"].expand_dims("trial"))
                v = c[(hit[0], idx.get("mu", 0), idx.get("N", 0), 0)]
                cost = float(v) if np.isfinite(v) else None
        rows.append({"sweep": src.name, "D_over_d": round(float(x), 6), "mu": coord["mu"],
                     "N": int(coord["N"]), "n": n, "core_seconds_per_trial": cost})
    return rows
