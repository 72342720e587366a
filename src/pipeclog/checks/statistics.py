"""The statistic kinds of published.yaml: each measures one claim from the sweeps and gives
the estimate, its 95% interval and the numbers behind it (``STATISTICS``: kind -> (function,
variables it needs)).
"""

from __future__ import annotations

import numpy as np

from pipeclog.checks.curves import stat_J_drop, stat_onset, stat_onset_slope  # noqa: E402
from pipeclog.checks.data import (
    ARCH_VARS,
    CONTACT_VARS,
    J_VARS,
    NotEnoughData,
    canonical,
    curve_table,
    diagnose,
    eq1_theta,
    in_range,
    index_of,
    j_points,
    point_index,
    point_rows,
    resolve,
)
from pipeclog.stats import intervals as stats

MAX_BOOT_FAILED = 0.05  # share of bootstrap replicates without an estimate that we accept


# -------------------------------------------------------------------------- statistic kinds
# Each kind: fn(claim, statistic, sweeps, opts, rng, needs) -> {measured, low, high, data,
# detail, diagnostics}; it raises NotEnoughData when the data cannot resolve the claim.
def _unusable(P, mask):
    return ", ".join(f"{x:g} ({r})" for x, r in zip(P["x"][mask], P["reason"][mask],
                                                     strict=True))


def _threshold_at(src, st, opts, rng, **extra):
    """Threshold of one curve J(D/d) over the usable points of ``range``."""
    P = j_points(src, opts, **extra)
    bounds = st.get("range", [2.0, 3.0])
    inr = in_range(P["x"], bounds)
    use = inr & P["usable"]
    if use.sum() < 2:
        raise NotEnoughData(f"{src}: fewer than 2 usable points in {bounds}: "
                            f"{_unusable(P, inr & ~P['usable'])}")
    method, level = st.get("method", "interpolation"), st.get("level", 0.5)
    x, k, n = P["x"][use], P["k"][use], P["n"][use]
    r = stats.threshold(x, k, n, method, level, st.get("clip"), opts["n_boot"], rng,
                        conf=opts["level"])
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


def _slope_interval(tx, est, reps, level):
    """OLS slope of est on tx and its percentile interval from replicate rows reps[B, V]."""
    slope = stats.ols_slope(tx, est)
    ok = np.isfinite(reps).all(axis=1)
    xc = tx - tx.mean()
    r = reps[ok]
    s = (r - r.mean(axis=1, keepdims=True)) @ xc / (xc @ xc)
    lo, hi = stats.percentile_interval(s, level)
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
    slope, lo, hi, failed = _slope_interval(tx, np.array(est), np.column_stack(reps),
                                             opts["level"])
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
    common = in_range(x, st["window"])
    for P in curves.values():
        common &= P["usable"]
    if not common.any():
        window = in_range(x, st["window"])
        lack = [r for v, P in curves.items() for r in point_rows(
            src, x[window & ~P["usable"]], P, **{over: index_of(src.ds, over, v)})]
        raise NotEnoughData(f"{src}: no D/d in {st['window']} usable at every {over}",
                            points=lack)
    est, reps = [], []
    for P in curves.values():
        k, n = P["k"][common], P["n"][common]
        est.append(np.mean(k / n))
        reps.append((stats.bootstrap_counts(k, n, opts["n_boot"], rng) / n).mean(axis=1))
    tx = _transform(st, list(curves))
    slope, lo, hi, _ = _slope_interval(tx, np.array(est), np.column_stack(reps),
                                             opts["level"])
    detail = {"window_points": x[common].tolist(),
              "mean_J": {str(v): e for v, e in zip(curves, est, strict=True)}}
    pts = [r for v, P in curves.items()
           for r in point_rows(src, x[common], P, **{over: index_of(src.ds, over, v)})]
    return {"measured": slope, "low": lo, "high": hi, "data": repr(src), "detail": detail,
            "diagnostics": diagnose(src, x[common]), "points": pts}


def stat_J_difference(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    ia = [point_index(P, x) for x in st["a"]]
    if "b" in st:
        ib = [point_index(P, x) for x in st["b"]]
        d, lo, hi = stats.newcombe_difference(P["k"][ia].sum(), P["n"][ia].sum(),
                                              P["k"][ib].sum(), P["n"][ib].sum(),
                                              z=stats.z_of(opts["level"]))
        method = "Newcombe hybrid score interval"
    else:
        inr = in_range(P["x"], st["b_min_over"])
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
                                                                       rng)), opts["level"])
        method = "bootstrap over trials (minimum recomputed per replicate)"
    used = sorted(set(ia) | set(ib))
    return {"measured": d, "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, P["x"][used], P),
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

    reps = chain(stats.bootstrap_counts(k, n, opts["n_boot"], rng))
    lo, hi = stats.percentile_interval(reps, opts["level"])
    return {"measured": float(chain(k)), "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, st["points"], P),
            "detail": {"curve": curve_table(P, np.isin(range(len(P["x"])), idx))},
            "diagnostics": diagnose(src, st["points"])}


def stat_J_value(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    i = point_index(P, st["at"])
    lo, hi = stats.wilson(P["k"][i], P["n"][i], z=stats.z_of(opts["level"]))
    return {"measured": float(P["k"][i] / P["n"][i]), "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, [st["at"]], P),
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
    for i in np.flatnonzero(in_range(P["x"], st.get("range", [2.0, 3.0]))):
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

    reps = stats.bootstrap_groups(groups, dev, opts["n_boot"], rng)
    lo, hi = stats.percentile_interval(reps, opts["level"])
    per = [{"D_over_d": float(x), "mean_theta": float(m), "eq1": float(e), "events": len(g)}
           for x, m, e, g in zip(pts, _means(groups), eq, groups, strict=True)]
    return {"measured": dev(groups), "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, pts, P),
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

    if st.get("measure", "range") == "change":
        # the change of the mean angle across the mu values by a least-squares line: unlike
        # the range (max - min), it is not pulled above zero by the scatter of the means
        span = float(np.ptp(used))

        def spread(gs):
            return stats.ols_slope(np.asarray(used, float), _means(gs)) * span
    else:

        def spread(gs):
            return float(np.ptp(_means(gs)))

    lo, hi = stats.percentile_interval(stats.bootstrap_groups(groups, spread, opts["n_boot"],
                                                              rng), opts["level"])
    per = {str(v): float(m) for v, m in zip(used, _means(groups), strict=True)}
    pts = []
    for v in used:
        extra = {over: index_of(src.ds, over, v)}
        pts += point_rows(src, [st["at"]], j_points(src, opts, **extra), **extra)
    return {"measured": spread(groups), "low": lo, "high": hi, "data": repr(src), "points": pts,
            "detail": {"mean_theta": per, "skipped": skipped}, "diagnostics": diagnose(src)}


def stat_contact_ratio(claim, st, sweeps, opts, rng, needs):
    src = resolve(claim["data"], sweeps, needs)
    P = j_points(src, opts)
    i = point_index(P, st["at"])
    trials = np.flatnonzero(_events(src, P)[i])
    if trials.size < opts["min_events"]:
        raise NotEnoughData(points=point_rows(src, [st["at"]], P), message=
                            f"{src}: {trials.size} three-disk clogs at D/d = {st['at']} "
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
                                                              rng), opts["level"])
    allr = np.concatenate(per_trial)
    detail = {"events": int(trials.size), "contacts": int(allr.size), "mu": mu,
              "quartiles": np.percentile(allr, [25, 50, 75]).tolist(),
              "share_above_1": float(np.mean(allr > 1 + 1e-6))}
    return {"measured": median(groups), "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, [st["at"]], P),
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
            raise NotEnoughData(points=point_rows(src, st[side], P), message=
                                f"{src}: fewer than {opts['min_events']} clogs with {var} at "
                                f"D/d in {st[side]}: {detail}")
        sides[side] = groups
    nb = len(sides["before"])

    def diff(gs):
        return float(np.mean(np.concatenate(gs[nb:])) - np.mean(np.concatenate(gs[:nb])))

    groups = sides["before"] + sides["after"]
    reps = stats.bootstrap_groups(groups, diff, opts["n_boot"], rng)
    lo, hi = stats.percentile_interval(reps, opts["level"])
    return {"measured": diff(groups), "low": lo, "high": hi, "data": repr(src),
            "points": point_rows(src, st["before"] + st["after"], P),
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
    lo, hi = stats.wilson(k, n, z=stats.z_of(opts["level"]))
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
    "onset": (stat_onset, J_VARS),
    "onset_slope": (stat_onset_slope, J_VARS),
    "J_drop": (stat_J_drop, J_VARS),
}

