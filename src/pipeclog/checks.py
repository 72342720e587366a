"""Published claims -> measured statistics -> verdicts (paper_checks/published.yaml -> report).

``run_checks(claims_path, sweep_paths)`` measures every claim of ``published.yaml`` from the
aggregated sweep datasets ``results/sweeps/{sweep}.nc`` and returns one entry per claim id:
published, measured, low, high (95% interval), verdict in {"pass", "fail", "not enough data"},
the reason, and the per-point numbers behind it. ``write_report`` writes report.md and
report.json. Command line: ``python -m pipeclog.checks --sweeps results/sweeps --out
paper_checks [--strict]`` (--strict: exit status 1 when any claim fails).

Dataset layout read (see variables.yaml): per-trial variables over (D_over_d, mu, N, trial),
NaN (or any value outside {0, 1, 2} for ``outcome``) where a sweep lacks a point; the ragged
arch contacts ``arch_fn``/``arch_ft``/``arch_kind``/``arch_angle`` over a flat
``arch_contact`` dimension with ``arch_contact_count`` over (D_over_d, mu, N, trial), stored in
the C order of the count's dimensions (CF contiguous ragged array). J is recomputed from
``outcome`` and ``healthy``, so a dataset without J (or with J over all trials) reads the same.

Honesty rules (documented in paper_checks/README.md): a missing sweep, coordinate or variable
gives "not enough data", never "pass"; so does a J point with fewer than ``min_trials``
decided healthy trials or more than ``max_unhealthy_share`` unhealthy / ``max_undecided_share``
undecided trials, a threshold the grid does not bracket, and an interval too wide to decide.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import yaml

from . import stats

CANONICAL = ("D_over_d", "mu", "N", "trial")
VERDICTS = ("pass", "fail", "not enough data")
NED = "not enough data"
MAX_BOOT_FAILED = 0.05  # share of bootstrap replicates without an estimate that we accept
J_VARS = ("outcome", "healthy")
ARCH_VARS = J_VARS + ("arch_found", "arch_size")
CONTACT_VARS = ARCH_VARS + ("arch_contact_count", "arch_fn", "arch_ft", "arch_kind",
                            "arch_angle")


class NotEnoughData(Exception):
    """The data cannot resolve a claim; the message says why."""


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
    hit = np.flatnonzero(np.isclose(vals, float(value), rtol=0, atol=1e-6))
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
    healthy = src.arr("healthy", **extra) == 1
    valid = np.isin(out, (0, 1, 2))
    n_total = valid.sum(1)
    decided = valid & healthy & (out != 2)
    unhealthy = (valid & ~healthy).sum(1)
    undecided = (valid & healthy & (out == 2)).sum(1)
    n = decided.sum(1)
    k = (decided & (out == 1)).sum(1)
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
            "clogged": decided & (out == 1)}


def point_index(P, x, need_usable=True):
    hit = np.flatnonzero(np.isclose(P["x"], x, rtol=0, atol=1e-6))
    if hit.size == 0:
        raise NotEnoughData(f"D/d = {x} not in the grid")
    i = int(hit[0])
    if need_usable and not P["usable"][i]:
        raise NotEnoughData(f"D/d = {x}: {P['reason'][i]} (n = {P['n'][i]})")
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


# -------------------------------------------------------------------------- statistic kinds
# Each kind: fn(claim, statistic, sweeps, opts, rng, needs) -> {measured, low, high, data,
# detail, diagnostics}; it raises NotEnoughData when the data cannot resolve the claim.
def _in(x, bounds):
    return (x >= bounds[0] - 1e-9) & (x <= bounds[1] + 1e-9)


def _unusable(P, mask):
    return ", ".join(f"{x:g} ({r})" for x, r in zip(P["x"][mask], P["reason"][mask],
                                                     strict=True))


def _threshold_at(src, st, opts, rng, **extra):
    """Threshold of one curve J(D/d) over the usable points of ``range``."""
    P = j_points(src, opts, **extra)
    bounds = st.get("range", [2.0, 3.0])
    inr = _in(P["x"], bounds)
    use = inr & P["usable"]
    if use.sum() < 2:
        raise NotEnoughData(f"{src}: fewer than 2 usable points in {bounds}: "
                            f"{_unusable(P, inr & ~P['usable'])}")
    method, level = st.get("method", "interpolation"), st.get("level", 0.5)
    x, k, n = P["x"][use], P["k"][use], P["n"][use]
    r = stats.threshold(x, k, n, method, level, st.get("clip"), opts["n_boot"], rng)
    if r["status"] == "not_bracketed":
        what = (f"J does not rise to {level}" if method == "interpolation"
                else "the rise of J spans fewer than 3 points")
        raise NotEnoughData(f"{src}: {what} within {bounds}: the grid does not bracket the "
                            f"threshold (J = {np.round(k / n, 2).tolist()} at {x.tolist()})")
    limit = r["bracket"][1] if r["bracket"] else x[0]
    bad = inr & ~P["usable"] & (P["x"] <= limit + 1e-9)
    if bad.any():
        raise NotEnoughData(f"{src}: points up to the threshold lack data: {_unusable(P, bad)}")
    other = "sigmoid" if method != "sigmoid" else "interpolation"
    try:
        r[f"{other}_estimate"] = stats.threshold(x, k, n, other, level, st.get("clip"))["value"]
    except (ValueError, RuntimeError):
        r[f"{other}_estimate"] = None
    r["curve"] = curve_table(P, inr)
    r["points"] = [b for b in (r["bracket"] or (x[0],))]
    return r


def stat_threshold(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    r = _threshold_at(src, st, opts, rng)
    keep = ("status", "bracket", "boot_failed", "curve", "sigmoid_estimate",
            "interpolation_estimate")
    return {"measured": r["value"], "low": r["low"], "high": r["high"], "data": repr(src),
            "detail": {k: r[k] for k in keep if k in r},
            "diagnostics": diagnose(src, r["points"])}


def _transform(st, values):
    v = np.asarray(values, dtype=float)
    return np.log10(v) if st.get("transform") == "log10" else v


def _slope_interval(tx, est, reps):
    """OLS slope of est on tx and its percentile interval from replicate rows reps[B, V]."""
    slope = stats.ols_slope(tx, est)
    ok = np.isfinite(reps).all(axis=1)
    xc = tx - tx.mean()
    r = reps[ok]
    s = (r - r.mean(axis=1, keepdims=True)) @ xc / (xc @ xc)
    lo, hi = stats.percentile_interval(s)
    return slope, lo, hi, float(1 - ok.mean())


def stat_threshold_slope(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    over = st["over"]
    values = st.get("values") or src.coord(over).tolist()
    used, est, reps, skipped, per = [], [], [], {}, {}
    for v in values:
        try:
            r = _threshold_at(src, st, opts, rng, **{over: index_of(src.ds, over, v)})
        except NotEnoughData as e:
            skipped[str(v)] = str(e)
            continue
        if r["boot_failed"] > MAX_BOOT_FAILED:  # the threshold is unresolved at this value
            skipped[str(v)] = f"{r['boot_failed']:.0%} of replicates beyond the grid"
            continue
        used.append(v)
        est.append(r["value"])
        reps.append(r["replicates"])
        per[str(v)] = {"value": r["value"], "low": r["low"], "high": r["high"]}
    detail = {"per_value": per, "skipped": skipped}
    if len(used) < 3:
        raise NotEnoughData(f"{src}: thresholds at fewer than 3 {over} values; "
                            + "; ".join(skipped.values()))
    tx = _transform(st, used)
    slope, lo, hi, failed = _slope_interval(tx, np.array(est), np.column_stack(reps))
    if failed > MAX_BOOT_FAILED:
        raise NotEnoughData(f"{src}: {failed:.0%} of bootstrap replicates lose a threshold")
    detail["boot_failed"] = failed
    return {"measured": slope, "low": lo, "high": hi, "data": repr(src), "detail": detail,
            "diagnostics": diagnose(src)}


def stat_J_window_slope(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    over = st["over"]
    curves = {}
    for v in st.get("values") or src.coord(over).tolist():
        try:
            curves[v] = j_points(src, opts, **{over: index_of(src.ds, over, v)})
        except NotEnoughData:
            continue
    if len(curves) < 3:
        raise NotEnoughData(f"{src}: fewer than 3 {over} values present")
    x = next(iter(curves.values()))["x"]
    common = _in(x, st["window"])
    for P in curves.values():
        common &= P["usable"]
    if not common.any():
        raise NotEnoughData(f"{src}: no D/d in {st['window']} usable at every {over}")
    est, reps = [], []
    for P in curves.values():
        k, n = P["k"][common], P["n"][common]
        est.append(np.mean(k / n))
        reps.append((stats.bootstrap_counts(k, n, opts["n_boot"], rng) / n).mean(axis=1))
    tx = _transform(st, list(curves))
    slope, lo, hi, _ = _slope_interval(tx, np.array(est), np.column_stack(reps))
    detail = {"window_points": x[common].tolist(),
              "mean_J": {str(v): e for v, e in zip(curves, est, strict=True)}}
    return {"measured": slope, "low": lo, "high": hi, "data": repr(src), "detail": detail,
            "diagnostics": diagnose(src, x[common])}


def stat_J_difference(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    ia = [point_index(P, x) for x in st["a"]]
    if "b" in st:
        ib = [point_index(P, x) for x in st["b"]]
        d, lo, hi = stats.newcombe_difference(P["k"][ia].sum(), P["n"][ia].sum(),
                                              P["k"][ib].sum(), P["n"][ib].sum())
        method = "Newcombe hybrid score interval"
    else:
        inr = _in(P["x"], st["b_min_over"])
        if (inr & ~P["usable"]).any():
            raise NotEnoughData(f"{src}: {_unusable(P, inr & ~P['usable'])}")
        ib = np.flatnonzero(inr).tolist()
        if not ib:
            raise NotEnoughData(f"{src}: no grid point in {st['b_min_over']}")
        idx = ia + ib
        k, n = P["k"][idx], P["n"][idx]
        na = len(ia)

        def diff(kk):
            return kk[..., :na].sum(-1) / n[:na].sum() - (kk[..., na:] / n[na:]).min(-1)

        d = float(diff(k))
        lo, hi = stats.percentile_interval(diff(stats.bootstrap_counts(k, n, opts["n_boot"],
                                                                       rng)))
        method = "bootstrap over trials (minimum recomputed per replicate)"
    used = sorted(set(ia) | set(ib))
    return {"measured": d, "low": lo, "high": hi, "data": repr(src),
            "detail": {"interval": method, "curve": curve_table(P, np.isin(range(len(P["x"])),
                                                                          used))},
            "diagnostics": diagnose(src, P["x"][used])}


def stat_J_chain(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    idx = [point_index(P, x) for x in st["points"]]
    k, n = P["k"][idx], P["n"][idx]

    def chain(kk):
        J = kk / n
        return np.diff(-J, axis=-1).min(axis=-1)

    lo, hi = stats.percentile_interval(chain(stats.bootstrap_counts(k, n, opts["n_boot"], rng)))
    return {"measured": float(chain(k)), "low": lo, "high": hi, "data": repr(src),
            "detail": {"curve": curve_table(P, np.isin(range(len(P["x"])), idx))},
            "diagnostics": diagnose(src, st["points"])}


def stat_J_value(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    i = point_index(P, st["at"])
    lo, hi = stats.wilson(P["k"][i], P["n"][i])
    return {"measured": float(P["k"][i] / P["n"][i]), "low": lo, "high": hi, "data": repr(src),
            "detail": {"k": int(P["k"][i]), "n": int(P["n"][i]), "interval": "Wilson"},
            "diagnostics": diagnose(src, [st["at"]])}


def _events(src, P, **extra):
    """[D_over_d, trial] mask: healthy clogged trials whose lowest arch has three disks."""
    return (P["clogged"] & (src.arr("arch_found", **extra) == 1)
            & (src.arr("arch_size", **extra) == 3))


def _theta_group(src, P, i, opts, **extra):
    """Trials' (theta_left, theta_right)[n_events, 2] at point i, or None if too few."""
    if not P["usable"][i]:
        return None, P["reason"][i]
    ev = _events(src, P, **extra)[i]
    if ev.sum() < opts["min_events"]:
        return None, f"{int(ev.sum())} three-disk clogs < {opts['min_events']}"
    tl, tr = src.arr("theta_left", **extra)[i], src.arr("theta_right", **extra)[i]
    return np.column_stack([tl[ev], tr[ev]]), ""


def _means(groups):
    return np.array([np.nanmean(g) for g in groups])


def stat_theta_deviation(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs + ("theta_left", "theta_right"))
    P = j_points(src, opts)
    pts, groups, skipped = [], [], {}
    for i in np.flatnonzero(_in(P["x"], st.get("range", [2.0, 3.0]))):
        g, why = _theta_group(src, P, i, opts)
        if g is None:
            skipped[f"{P['x'][i]:g}"] = why
        else:
            pts.append(P["x"][i])
            groups.append(g)
    if len(groups) < st.get("min_points", 3):
        raise NotEnoughData(f"{src}: mean theta at fewer than {st.get('min_points', 3)} D/d; "
                            f"{skipped}")
    eq = eq1_theta(pts)

    def dev(gs):
        return float(np.max(np.abs(_means(gs) - eq)))

    lo, hi = stats.percentile_interval(stats.bootstrap_groups(groups, dev, opts["n_boot"], rng))
    per = [{"D_over_d": float(x), "mean_theta": float(m), "eq1": float(e), "events": len(g)}
           for x, m, e, g in zip(pts, _means(groups), eq, groups, strict=True)]
    return {"measured": dev(groups), "low": lo, "high": hi, "data": repr(src),
            "detail": {"per_point": per, "skipped": skipped}, "diagnostics": diagnose(src, pts)}


def stat_theta_range(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs + ("theta_left", "theta_right"))
    over = st.get("over", "mu")
    used, groups, skipped = [], [], {}
    for v in st.get("values") or src.coord(over).tolist():
        try:
            extra = {over: index_of(src.ds, over, v)}
            P = j_points(src, opts, **extra)
            g, why = _theta_group(src, P, point_index(P, st["at"], False), opts, **extra)
        except NotEnoughData as e:
            g, why = None, str(e)
        if g is None:
            skipped[str(v)] = why
        else:
            used.append(v)
            groups.append(g)
    if len(groups) < 3:
        raise NotEnoughData(f"{src}: mean theta at fewer than 3 {over} values; {skipped}")

    def spread(gs):
        return float(np.ptp(_means(gs)))

    lo, hi = stats.percentile_interval(stats.bootstrap_groups(groups, spread, opts["n_boot"],
                                                              rng))
    per = {str(v): float(m) for v, m in zip(used, _means(groups), strict=True)}
    return {"measured": spread(groups), "low": lo, "high": hi, "data": repr(src),
            "detail": {"mean_theta": per, "skipped": skipped}, "diagnostics": diagnose(src)}


def stat_contact_ratio(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    i = point_index(P, st["at"])
    trials = np.flatnonzero(_events(src, P)[i])
    if trials.size < opts["min_events"]:
        raise NotEnoughData(f"{src}: {trials.size} three-disk clogs at D/d = {st['at']} "
                            f"< {opts['min_events']}")
    mu = float(np.atleast_1d(src.ds["mu"].values)[src.fixed.get("mu", 0)])
    kinds = st.get("kinds", [0])
    per_trial = []
    for c in src.contacts(i, trials):
        ok = np.isin(c["kind"], kinds) & (c["fn"] > 0)
        if st["mode"] == "eq7":
            ok &= np.isfinite(c["angle"]) & (c["angle"] > 0)
            r = c["ft"][ok] / (np.tan(c["angle"][ok] / 2) * c["fn"][ok])
        else:
            r = c["ft"][ok] / (mu * c["fn"][ok])
        per_trial.append(r)
    groups = [np.array(per_trial + [None], dtype=object)[:-1]]  # 1-D object array of arrays
    if sum(len(r) for r in per_trial) == 0:
        raise NotEnoughData(f"{src}: no arch contacts of kinds {kinds} at D/d = {st['at']}")

    def median(gs):
        return float(np.median(np.concatenate(list(gs[0]))))

    lo, hi = stats.percentile_interval(stats.bootstrap_groups(groups, median, opts["n_boot"],
                                                              rng))
    allr = np.concatenate(per_trial)
    detail = {"events": int(trials.size), "contacts": int(allr.size), "mu": mu,
              "quartiles": np.percentile(allr, [25, 50, 75]).tolist(),
              "share_above_1": float(np.mean(allr > 1 + 1e-6))}
    return {"measured": median(groups), "low": lo, "high": hi, "data": repr(src),
            "detail": detail, "diagnostics": diagnose(src, [st["at"]])}


def stat_mean_difference(claim, st, sweeps, opts, rng, needs):
    var = st["variable"]
    src = resolve(claim["data"], sweeps, needs + (var,))
    P = j_points(src, opts)
    values = src.arr(var)
    sides, detail = {}, {}
    for side in ("before", "after"):
        groups = []
        for x in st[side]:
            try:
                i = point_index(P, x)
            except NotEnoughData as e:
                detail[f"{x:g}"] = str(e)
                continue
            v = values[i][P["clogged"][i] & np.isfinite(values[i])]
            groups.append(v)
            detail[f"{x:g}"] = {"mean": float(np.mean(v)) if v.size else None, "clogs": v.size}
        if sum(len(g) for g in groups) < opts["min_events"]:
            raise NotEnoughData(f"{src}: fewer than {opts['min_events']} clogs with {var} at "
                                f"D/d in {st[side]}: {detail}")
        sides[side] = groups
    nb = len(sides["before"])

    def diff(gs):
        return float(np.mean(np.concatenate(gs[nb:])) - np.mean(np.concatenate(gs[:nb])))

    groups = sides["before"] + sides["after"]
    lo, hi = stats.percentile_interval(stats.bootstrap_groups(groups, diff, opts["n_boot"], rng))
    return {"measured": diff(groups), "low": lo, "high": hi, "data": repr(src),
            "detail": {"per_point": detail},
            "diagnostics": diagnose(src, st["before"] + st["after"])}


def stat_arch_share(claim, st, sweeps, opts, rng, needs):
    seen, k, n, no_arch, sizes, used, notes = set(), 0, 0, 0, {}, {}, {}
    for cand in claim["data"]:
        try:
            src = resolve([cand], sweeps, needs)
        except NotEnoughData as e:
            notes[cand["sweep"]] = str(e)
            continue
        ds = src.ds
        d = float(ds["d"].values) if "d" in ds and ds["d"].ndim == 0 else ds.attrs.get("d")
        shape = canonical(ds, ds["outcome"]).shape
        mus, Ns = np.atleast_1d(ds["mu"].values), np.atleast_1d(ds["N"].values)
        for a in [src.fixed["mu"]] if "mu" in src.fixed else range(shape[1]):
            for b in [src.fixed["N"]] if "N" in src.fixed else range(shape[2]):
                P = j_points(src, opts, mu=a, N=b)
                size = src.arr("arch_size", mu=a, N=b)
                found = src.arr("arch_found", mu=a, N=b) == 1
                lo, hi = st["open_range"]
                for i in np.flatnonzero((P["x"] > lo + 1e-9) & (P["x"] < hi - 1e-9)):
                    key = (d if d is not None else src.name, round(P["x"][i], 6),
                           round(float(mus[a]), 6), int(Ns[b]))
                    if not P["usable"][i] or key in seen:
                        continue
                    seen.add(key)
                    clog = P["clogged"][i]
                    n += int((clog & found[i]).sum())
                    k += int((clog & found[i] & (size[i] == st["size"])).sum())
                    no_arch += int((clog & ~found[i]).sum())
                    for s in size[i][clog & found[i]]:
                        sizes[str(int(s))] = sizes.get(str(int(s)), 0) + 1
                    used[src.name] = used.get(src.name, 0) + 1
    if n == 0:
        raise NotEnoughData(f"no clogged trial with an identified arch; {notes}")
    lo, hi = stats.wilson(k, n)
    detail = {"clogs_with_arch": n, "arch_sizes": sizes, "clogs_without_arch": no_arch,
              "points_per_sweep": used, "skipped": notes}
    return {"measured": k / n, "low": lo, "high": hi, "data": ", ".join(used),
            "detail": detail}


STATISTICS = {
    "threshold": (stat_threshold, J_VARS),
    "threshold_slope": (stat_threshold_slope, J_VARS),
    "J_window_slope": (stat_J_window_slope, J_VARS),
    "J_difference": (stat_J_difference, J_VARS),
    "J_chain": (stat_J_chain, J_VARS),
    "J_value": (stat_J_value, J_VARS),
    "theta_deviation": (stat_theta_deviation, ARCH_VARS),
    "theta_range": (stat_theta_range, ARCH_VARS),
    "contact_ratio": (stat_contact_ratio, CONTACT_VARS),
    "mean_difference": (stat_mean_difference, J_VARS),
    "arch_share": (stat_arch_share, ARCH_VARS),
}


# --------------------------------------------------------------------------------- verdicts
def verdict(rule, published, measured, low, high):
    """(verdict, signed difference, reason) from the rule (see published.yaml's header)."""
    kind = rule["rule"]
    if measured is None or not np.isfinite(measured) or math.isnan(low) or math.isnan(high):
        return NED, None, "no finite estimate or interval"
    if kind == "within":
        tol = float(rule["tolerance"])
        p = float(published)
        width = float(rule.get("max_width", 2 * tol))
        if high < p - tol or low > p + tol:
            return "fail", measured - p, ""
        if high - low > width:
            return NED, measured - p, (f"the interval is {high - low:.3g} wide, more than the "
                                       f"{width:.3g} the tolerance can decide")
        return "pass", measured - p, ""
    if kind == "sign":
        m = float(rule.get("min_effect", 0.0))
        s = 1.0 if rule["direction"] == "positive" else -1.0
        a, b = sorted((s * low, s * high))
        if a > m:
            return "pass", s * measured - m, ""
        if b < m:
            return "fail", s * measured - m, ""
        return NED, s * measured - m, f"the interval contains {s * m:g}: the sign is unresolved"
    if kind == "at_most":
        L = float(rule["limit"])
        if high <= L:
            return "pass", measured - L, ""
        if low > L:
            return "fail", measured - L, ""
        return NED, measured - L, f"the interval contains the limit {L:g}"
    raise ValueError(f"verdict rule {kind!r}: allowed within, sign, at_most")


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


# ----------------------------------------------------------------------------------- running
def load_claims(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    ids = [c["id"] for c in doc["claims"]]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ValueError(f"{path}: duplicate claim ids {sorted(dup)}")
    for c in doc["claims"]:
        kind = c["statistic"]["kind"]
        if kind not in STATISTICS:
            raise ValueError(f"{path}: claim {c['id']}: statistic kind {kind!r}; "
                             f"allowed {sorted(STATISTICS)}")
    return doc.get("defaults", {}), doc["claims"]


def sweep_files(paths):
    """{sweep name: path} from .nc files and folders of them."""
    out = {}
    for p in map(Path, paths):
        for f in sorted(p.glob("*.nc")) if p.is_dir() else [p]:
            if f.exists():
                out[f.stem] = f
    return out


def open_sweeps(files):
    import xarray as xr

    return {name: xr.load_dataset(f) for name, f in files.items()}


def check_claim(claim, sweeps, defaults):
    opts = {**{"min_trials": 10, "min_events": 10, "max_unhealthy_share": 0.05,
               "max_undecided_share": 0.05, "n_boot": stats.N_BOOT,
               "seed": stats.DEFAULT_SEED}, **defaults, **claim.get("options", {})}
    st = claim["statistic"]
    fn, needs = STATISTICS[st["kind"]]
    rng = stats.rng_for(opts["seed"], claim["id"])
    entry = {k: claim.get(k) for k in ("claim", "source", "figure", "published")}
    entry.update(statistic=st, rule=claim["verdict"])
    try:
        res = fn(claim, st, sweeps, opts, rng, needs)
    except NotEnoughData as e:
        entry.update(measured=None, low=None, high=None, verdict=NED, reason=str(e))
        return entry
    v, diff, why = verdict(claim["verdict"], claim.get("published"), res["measured"],
                           res["low"], res["high"])
    entry.update(measured=res["measured"], low=res["low"], high=res["high"], verdict=v,
                 difference=diff, reason=why, data=res.get("data"), detail=res.get("detail"))
    if v == "fail":
        entry["explain"] = claim.get("explain", "")
        entry["diagnostics"] = res.get("diagnostics")
    return entry


def run_checks(claims_path, sweep_paths):
    defaults, claims = load_claims(claims_path)
    files = sweep_files(sweep_paths)
    sweeps = open_sweeps(files)
    meta = {"claims": str(claims_path), "sweeps": {}}
    keys = ("title", "source", "config", "config_hash", "settings_hash", "engine_settings",
            "history")
    for name, ds in sweeps.items():
        meta["sweeps"][name] = {"path": str(files[name]),
                                **{k: str(ds.attrs[k]) for k in keys if k in ds.attrs}}
    return meta, {c["id"]: check_claim(c, sweeps, defaults) for c in claims}


# ----------------------------------------------------------------------------------- report
def _fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if isinstance(v, float) and math.isinf(v):
        return "∞" if v > 0 else "-∞"
    return f"{v:.4g}" if isinstance(v, float | int | np.floating) else str(v)


def _rule_text(rule):
    if rule["rule"] == "within":
        return f"within ± {rule['tolerance']}"
    if rule["rule"] == "sign":
        return f"{rule['direction']}, beyond {rule.get('min_effect', 0.0)}"
    return f"at most {rule['limit']}"


def write_report(meta, results, out):
    """Write ``out``/report.md (a table and the fails explained) and ``out``/report.json."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    counts = {v: sum(r["verdict"] == v for r in results.values()) for v in VERDICTS}
    L = ["# Paper checks", "",
         "Generated by `python -m pipeclog.checks` from the claims in "
         f"`{meta['claims']}` (rules: `paper_checks/README.md`) and these sweep datasets:", ""]
    if not meta["sweeps"]:
        L.append("- none found: every claim is \"not enough data\".")
    for name, m in meta["sweeps"].items():
        extra = ", ".join(f"{k}: `{m[k]}`" for k in ("config", "config_hash", "source") if k in m)
        L.append(f"- `{name}`: `{m['path']}`" + (f" ({extra})" if extra else ""))
    L += ["", "Summary: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + ".", "",
          "| claim | published | measured [95% interval] | rule | verdict | figure | data |",
          "|---|---|---|---|---|---|---|"]
    for cid, r in results.items():
        meas = (f"{_fmt(r['measured'])} [{_fmt(r['low'])}, {_fmt(r['high'])}]"
                if r["measured"] is not None else "—")
        L.append(f"| `{cid}`: {r['claim']} ({r['source']}) | {_fmt(r['published'])} | {meas} "
                 f"| {_rule_text(r['rule'])} | **{r['verdict']}** | {r['figure']} "
                 f"| {r.get('data') or '—'} |")
    fails = {k: r for k, r in results.items() if r["verdict"] == "fail"}
    if fails:
        L += ["", "## Fails", ""]
    for cid, r in fails.items():
        L += [f"### `{cid}`", "",
              f"- difference (measured minus published or limit): {_fmt(r['difference'])}",
              f"- the paper's own hint: {r.get('explain') or 'none'}"]
        diag = r.get("diagnostics") or {}
        if diag:
            L.append("- measured at the points used, as candidate explanations: "
                     + "; ".join(f"{k} = {_fmt(v)}" for k, v in diag.items()))
            L.append("  (undecided share: the step cap; cap_hit_share and max_residual: the "
                     "solver tolerance; phi_b: the preparation)")
        curve = (r.get("detail") or {}).get("curve")
        if curve:
            L.append("- J per point: " + "; ".join(
                f"{c['D_over_d']:g}: {c['k']}/{c['n']} = {_fmt(c['J'])}" for c in curve))
        L.append("")
    ned = {k: r for k, r in results.items() if r["verdict"] == NED}
    if ned:
        L += ["", "## Not enough data", ""]
        L += [f"- `{cid}`: {r['reason']}" for cid, r in ned.items()]
    (out / "report.md").write_text("\n".join(L) + "\n")
    (out / "report.json").write_text(to_json({"meta": meta, "claims": results}) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m pipeclog.checks", description=__doc__.split(
        "\n")[0])
    ap.add_argument("--sweeps", nargs="+", default=["results/sweeps"],
                    help="sweep datasets (.nc) or folders of them")
    ap.add_argument("--claims", default="paper_checks/published.yaml")
    ap.add_argument("--out", default="paper_checks", help="folder for report.md, report.json")
    ap.add_argument("--strict", action="store_true", help="exit 1 when any claim fails")
    a = ap.parse_args(argv)
    meta, results = run_checks(a.claims, a.sweeps)
    write_report(meta, results, a.out)
    counts = {v: sum(r["verdict"] == v for r in results.values()) for v in VERDICTS}
    print(f"paper checks: {counts} -> {a.out}/report.md")
    fails = [k for k, r in results.items() if r["verdict"] == "fail"]
    for k in fails:
        r = results[k]
        print(f"FAIL {k}: measured {r['measured']:.4g} [{r['low']:.4g}, {r['high']:.4g}], "
              f"published {r['published']}", file=sys.stderr)
    return 1 if (a.strict and fails) else 0


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def to_json(obj):
    """JSON text with nan/inf as null."""
    def clean(o):
        if isinstance(o, float) and not math.isfinite(o):
            return None
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, list | tuple):
            return [clean(v) for v in o]
        if isinstance(o, np.generic):
            return clean(o.item())
        if isinstance(o, np.ndarray):
            return clean(o.tolist())
        return o
    return json.dumps(clean(obj), indent=1, default=_json_default)


if __name__ == "__main__":
    sys.exit(main())
