"""Statistic kinds measured on whole curves J(D/d): the onset of clogging (``onset``), its
trend over N or mu (``onset_slope``), a drop between two D/d pooled over many curves
(``J_drop``) and the trend of the mean arch angle over mu (``theta_trend``). See
paper_checks/README.md for what each measures and why.

A curve may pool several sweeps (``pool: true`` on the claim's data): the refinement sweeps
of the config hold the points near an edge, the figure sweeps the coarse grid around it. A
D/d present in two of them is the same trials twice when the two sweeps share the disk size
and engine settings (the seed depends on d, D/d, mu, N and the trial index only), so each D/d
is taken from the source with the most decided trials, never summed; where two sources hold
other simulations of a point (or cannot show they are the same), the first listed keeps it.
"""

from __future__ import annotations

import json

import numpy as np

from pipeclog.checks import data as sweep_data
from pipeclog.checks.data import NotEnoughData
from pipeclog.stats import intervals as stats
from pipeclog.stats import onset


def _sources(candidates, sweeps, needs, pool):
    """The sources of one curve: all present candidates if pooled, else the first present."""
    if not pool:
        return [sweep_data.resolve(candidates, sweeps, needs)]
    out, why = [], []
    for cand in candidates:
        try:
            out.append(sweep_data.resolve([cand], sweeps, needs))
        except NotEnoughData as e:
            why.append(str(e))
    if not out:
        raise NotEnoughData("; ".join(why))
    return out


def _same_trials(a, b):
    """Whether two sources' trials at a shared point are the same simulations."""
    keys = ("d",)
    for k in keys:
        va = a.ds[k].values if k in a.ds else a.ds.attrs.get(k)
        vb = b.ds[k].values if k in b.ds else b.ds.attrs.get(k)
        if va is None or vb is None or not np.allclose(va, vb):
            return False
    ea, eb = a.ds.attrs.get("engine_settings"), b.ds.attrs.get("engine_settings")
    return ea is not None and eb is not None and json.loads(ea) == json.loads(eb)


def pooled_points(sources, opts, bounds, **extra):
    """(x, k, n, table, used sources, skipped) over the usable points in ``bounds``."""
    best, skipped, lacking = {}, {}, []
    for src in sources:
        P = sweep_data.j_points(src, opts, **extra)
        for i in np.flatnonzero(sweep_data.in_range(P["x"], bounds)):
            key = round(float(P["x"][i]), 6)
            if not P["usable"][i]:
                if P["n_total"][i] > 0:
                    skipped[f"{src}@{key:g}"] = P["reason"][i]
                    lacking += sweep_data.point_rows(src, [P["x"][i]], P, **extra)
                continue
            row = (src, int(P["k"][i]), int(P["n"][i]),
                   sweep_data.curve_table(P, np.arange(len(P["x"])) == i),
                   sweep_data.point_rows(src, [P["x"][i]], P, **extra)[0])
            if key in best and not _same_trials(best[key][0], src):
                # other simulations of the point (disk size or engine settings differ, or
                # unknown): the source listed first keeps it
                skipped[f"{src}@{key:g}"] = f"not the same trials as {best[key][0]}; not used"
                continue
            if key not in best or row[2] > best[key][2]:
                best[key] = row
    if len(best) < 2:
        raise NotEnoughData(f"fewer than 2 usable points in {bounds}; skipped: {skipped}",
                            points=lacking)
    xs = sorted(best)
    k = np.array([best[x][1] for x in xs], dtype=float)
    n = np.array([best[x][2] for x in xs], dtype=float)
    table = [dict(best[x][3][0], source=repr(best[x][0])) for x in xs]
    used = sorted({repr(best[x][0]) for x in xs})
    points = [best[x][4] for x in xs]
    return np.array(xs), k, n, table, used, skipped, points


def _curve(claim, st, sweeps, opts, needs, **extra):
    sources = _sources(claim["data"], sweeps, needs, claim.get("pool", False))
    return (sources, *pooled_points(sources, opts, st.get("range", [2.0, 3.0]), **extra))


def stat_onset(claim, st, sweeps, opts, rng, needs):
    sources, x, k, n, table, used, skipped, points = _curve(claim, st, sweeps, opts, needs)
    r = onset.onset(x, k, n, level=opts["level"], clip=st.get("clip"))
    first = x[k > 0].min() if (k > 0).any() else None
    detail = {"status": r["status"], "w": r["w"], "s": r["s"], "model": r["model"],
              "first_clog_at": first, "curve": table, "skipped": skipped, "sources": used}
    near = x[np.argsort(np.abs(x - r["value"]))[:4]]
    # where more trials narrow the interval: the points within 0.05 of it
    lo_f, hi_f = r["low"] - 0.05, (r["high"] if np.isfinite(r["high"]) else x.max()) + 0.05
    focus = [p for p in points if lo_f <= p["D_over_d"] <= hi_f]
    return {"measured": r["value"], "low": r["low"], "high": r["high"],
            "data": " + ".join(used), "detail": detail, "points": points, "focus": focus,
            "diagnostics": sweep_data.diagnose(sources[0], near)}


def stat_onset_slope(claim, st, sweeps, opts, rng, needs):
    """Onsets of several curves and the slope of a line through them (``onset.onset_slope``).

    The curves: one per value of ``over`` in ``values``, taken from the claim's data, or
    ``curves``: a list of {value, data} with data sources of their own (one sweep per mu).
    """
    over = st["over"]
    if "curves" in st:
        specs = [(c["value"], c["data"], None, c.get("range")) for c in st["curves"]]
    else:
        specs = [(v, claim["data"], over, None) for v in st["values"]]
    curves, t, per, skipped, points, focus, lacking = [], [], {}, {}, [], [], []
    for v, cands, sel, bounds in specs:
        try:
            sources = _sources(cands, sweeps, needs, claim.get("pool", False))
            extra = {}
            if sel is not None:
                extra = {sel: sweep_data.index_of(sources[0].ds, sel, v)}
                if any(sweep_data.index_of(s.ds, sel, v) != extra[sel] for s in sources[1:]):
                    raise NotEnoughData(f"{sel} = {v} at different indices in {sources}")
            x, k, n, _, used, _, pts = pooled_points(sources, opts,
                                                bounds or st.get("range", [2.0, 3.0]), **extra)
        except NotEnoughData as e:
            skipped[str(v)] = str(e)
            lacking += e.points or []
            continue
        r = onset.onset(x, k, n, level=opts["level"])
        per[str(v)] = {"onset": r["value"], "low": r["low"], "high": r["high"],
                       "status": r["status"], "trials": int(n.sum()), "sources": used}
        curves.append((x, k, n))
        points += pts
        lo_f = r["low"] - 0.05
        hi_f = (r["high"] if np.isfinite(r["high"]) else x.max()) + 0.05
        focus += [p for p in pts if lo_f <= p["D_over_d"] <= hi_f]
        t.append(np.log10(v) if st.get("transform") == "log10" else float(v))
    if len(curves) < 3:
        raise NotEnoughData(f"onsets at fewer than 3 {over} values; {skipped}", points=lacking)
    r = onset.onset_slope(curves, t, level=opts["level"], b_max=st.get("b_max", 1.0))
    return {"measured": r["value"], "low": r["low"], "high": r["high"],
            "data": f"onsets over {over}",
            "detail": {"per_value": per, "skipped": skipped, "intercept": r["intercept"],
                       "transform": st.get("transform")},
            "points": points, "focus": focus}


def stat_J_drop(claim, st, sweeps, opts, rng, needs):
    """Mean over curves of J(a) - J(b); a curve whose J at ``saturated_at`` is at least
    ``saturation`` (J stuck at 1) or at most ``floor`` (not clogging there) is left out.

    Curves are chosen on J at ``saturated_at`` (other trials than those at a and b), so the
    choice does not bias the difference; a (d, mu, N) curve in two sweeps counts once.
    """
    a, b = st["a"], st["b"]
    sat_x, sat_J = st.get("saturated_at", a), st.get("saturation", 0.95)
    floor = st.get("floor", 0.0)
    ks, ns, rows, seen, left_out, points, lacking = [], [], [], set(), {}, [], []
    for group in st["curves"]:
        try:
            src = sweep_data.resolve([group], sweeps, needs)
        except NotEnoughData as e:
            left_out[group["sweep"]] = str(e)
            continue
        over = group["over"]
        for j, v in enumerate(np.atleast_1d(src.ds[over].values)):
            P = sweep_data.j_points(src, opts, **{over: j})
            key = tuple(round(float(np.atleast_1d(src.ds[c].values)[src.fixed.get(c, j)]), 6)
                        for c in ("mu", "N"))
            name = f"{src}[{over}={v:g}]"
            if key in seen:
                continue
            try:
                i = [sweep_data.point_index(P, x) for x in (sat_x, a, b)]
            except NotEnoughData as e:
                left_out[name] = str(e)
                lacking += e.points or []
                continue
            seen.add(key)
            Js = P["k"][i[0]] / P["n"][i[0]]
            if Js >= sat_J or Js <= floor:
                left_out[name] = (f"J({sat_x:g}) = {Js:.3f}: " + ("saturated" if Js >= sat_J
                                                               else "not clogging"))
                continue
            points += sweep_data.point_rows(src, [a, b], P, **{over: j})
            ks.append(P["k"][i[1:]])
            ns.append(P["n"][i[1:]])
            rows.append({"curve": name, f"J({a:g})": P["k"][i[1]] / P["n"][i[1]],
                         f"J({b:g})": P["k"][i[2]] / P["n"][i[2]], "n_a": int(P["n"][i[1]]),
                         "n_b": int(P["n"][i[2]])})
    if not ks:
        raise NotEnoughData(f"no unsaturated curve with data at {a:g} and {b:g}: {left_out}",
                            points=lacking)
    k, n = np.array(ks, dtype=float), np.array(ns, dtype=float)  # [C, 2]
    d = float(np.mean(k[:, 0] / n[:, 0] - k[:, 1] / n[:, 1]))
    reps = stats.bootstrap_counts(k.ravel(), n.ravel(), opts["n_boot"], rng).reshape(-1, *k.shape)
    J = reps / n
    lo, hi = stats.percentile_interval((J[..., 0] - J[..., 1]).mean(-1), opts["level"])
    return {"measured": d, "low": lo, "high": hi, "data": f"{len(ks)} curves",
            "detail": {"curves": rows, "left_out": left_out,
                       "interval": "bootstrap over trials"}, "points": points}
