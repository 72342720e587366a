"""The 3D study's numbers: per point of each sweep of spheres, J with its Wilson interval, phi_b,
the order parameter, the bed's force width and the arch sizes; and López et al.'s statements
(Phys. Rev. E 102, 010902(R), 2020, as Zhou et al. report them) as claims with verdicts.

Definitions (model/sphere_observables.py for the per-trial ones):
* J: clogged over decided among the healthy trials (stats.outcome_counts, as in 2D); J_all
  the same over every decided trial, quiet bed or not (a sphere rolling at the bed's top, a
  free mode of rigid spheres, keeps some beds from quiet: release speed >= 1e-3 m/s).
* an ordered bed: order_S >= ORDERED (half of the bed's inner spheres or more share one
  environment).
* the force width of a point: the median over its trials of bed_fn_cv, the coefficient of
  variation of the bed's sphere-sphere normal forces at the plate's removal.
"""

from __future__ import annotations

import numpy as np

from pipeclog.stats.intervals import outcome_counts, wilson

ORDERED = 0.5  # order_S at which a bed counts as ordered
LOPEZ_ORDERED = (2.0, 2.43, 3.0)  # D/d where López et al.'s DEM found no clogging (ordered)
LOPEZ_DISORDERED = 2.21  # where their DEM clogged often, disordered, and the experiment rarely
PEAK = 2.0  # where their experiment's J peaks (Zhou et al., Supplement)
NO_CLOG = 0.1  # "no clogging": the Wilson upper bound of J below this
MIN_DECIDED = 10  # points with fewer decided trials are left out of the correlation
MIN_ORDERED = 10  # fewer ordered beds than this in all leave "ordered beds do not clog" untested
PERMUTATIONS = 20000
SOURCE = "López et al., Phys. Rev. E 102, 010902(R) (2020), as Zhou et al. report it"
DEM = SOURCE + " (introduction: their DEM simulations)"


def _vals(sub, name):
    return np.asarray(sub[name].values, float) if name in sub else None


def points(ds) -> list[dict]:
    """Per D/d of a sweep (one mu, one N): the point's numbers."""
    mu = float(np.atleast_1d(ds["mu"].values)[0])
    N = int(np.atleast_1d(ds["N"].values)[0])
    out = []
    for x in ds["D_over_d"].values:
        sub = ds.sel(D_over_d=x, mu=mu, N=N)
        o = _vals(sub, "outcome")
        keep = np.isfinite(o)
        o = o[keep]
        h = _vals(sub, "healthy")[keep]
        c = {k: int(v) for k, v in outcome_counts(o, h).items() if k != "J"}
        k, n = c["n_clogged"], c["n_clogged"] + c["n_flowed"]
        lo, hi = (float(v) for v in wilson(k, n))
        k_all = int((o == 1).sum())
        n_all = int(((o == 0) | (o == 1)).sum())
        lo_all, hi_all = (float(v) for v in wilson(k_all, n_all))
        phi = _vals(sub, "phi_b")[keep]
        S = _vals(sub, "order_S")[keep]
        cv = _vals(sub, "bed_fn_cv")[keep]
        tail = _vals(sub, "bed_fn_tail")[keep]
        arch = _vals(sub, "arch_spheres")[keep]
        sizes = arch[(o == 1) & (arch > 0)].astype(int)
        cpu = float(sub["cpu_seconds"].values) if "cpu_seconds" in sub else np.nan
        trials = int(keep.sum())
        ordered = S >= ORDERED
        out.append(dict(
            D_over_d=float(x), mu=mu, N=N, trials=trials, clogged=k, decided=n,
            undecided=c["n_undecided"], unhealthy=c["n_unhealthy"],
            J=k / n if n else np.nan, J_low=lo, J_high=hi,
            J_all=k_all / n_all if n_all else np.nan, J_all_low=lo_all, J_all_high=hi_all,
            decided_all=n_all, clogged_all=k_all,
            phi_b=float(np.mean(phi)),
            phi_b_se=float(np.std(phi, ddof=1) / np.sqrt(len(phi))) if len(phi) > 1 else np.nan,
            order_S=float(np.nanmedian(S)), ordered_share=float(np.mean(ordered)),
            ordered_beds=int(ordered.sum()),
            clogs_in_ordered=int(((o == 1) & ordered).sum()),
            force_width=float(np.nanmedian(cv)), force_tail=float(np.nanmean(tail)),
            arch_sizes={int(s): int((sizes == s).sum()) for s in np.unique(sizes)},
            cpu_per_trial=cpu / trials if trials else np.nan))
    return out


def at(pts, x):
    return next((p for p in pts if abs(p["D_over_d"] - x) < 1e-9), None)


def _J(p, quiet):
    return (p["J"], p["J_low"], p["J_high"]) if quiet else (p["J_all"], p["J_all_low"],
                                                            p["J_all_high"])


def non_monotonic(pts, quiet=True) -> dict:
    """A significant fall and a significant rise of J along D/d (Wilson intervals apart):
    D/d a < b with J(a)'s interval wholly above J(b)'s, and c < e with J(c)'s wholly below
    J(e)'s. Returns the first such of each."""
    pts = [p for p in pts if np.isfinite(_J(p, quiet)[0])]
    fall = rise = None
    for i, p in enumerate(pts):
        for q in pts[i + 1:]:
            if fall is None and _J(p, quiet)[1] > _J(q, quiet)[2]:
                fall = (p["D_over_d"], q["D_over_d"])
            if rise is None and _J(p, quiet)[2] < _J(q, quiet)[1]:
                rise = (p["D_over_d"], q["D_over_d"])
    return dict(holds=bool(fall and rise), fall=fall, rise=rise)


def peak_at(pts, x, quiet=True) -> dict:
    """J at D/d = x above both its neighbours on the grid, beyond their Wilson intervals."""
    grid = [p for p in pts if np.isfinite(_J(p, quiet)[0])]
    xs = [p["D_over_d"] for p in grid]
    if x not in xs:
        return dict(holds=False, reason=f"D/d = {x:g} not decided")
    j = xs.index(x)
    if j == 0 or j == len(xs) - 1:
        return dict(holds=False, reason="no neighbour on both sides")
    left, mid, right = grid[j - 1], grid[j], grid[j + 1]
    holds = _J(mid, quiet)[1] > _J(left, quiet)[2] and _J(mid, quiet)[1] > _J(right, quiet)[2]
    return dict(holds=bool(holds), left=left["D_over_d"], right=right["D_over_d"],
                J_left=_J(left, quiet)[0], J=_J(mid, quiet)[0], J_right=_J(right, quiet)[0])


def spearman(a, b, permutations=PERMUTATIONS, seed=0) -> tuple[float, float]:
    """Spearman's rank correlation of a and b, and its two-sided permutation p-value."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)

    def ranks(v):
        order = np.argsort(v, kind="stable")
        r = np.empty(len(v))
        r[order] = np.arange(len(v))
        for u in np.unique(v):  # ties share their mean rank
            r[v == u] = r[v == u].mean()
        return r

    ra, rb = ranks(a), ranks(b)
    rho = float(np.corrcoef(ra, rb)[0, 1])
    rng = np.random.default_rng(seed)
    perm = np.array([np.corrcoef(ra, rng.permutation(rb))[0, 1] for _ in range(permutations)])
    return rho, float((np.sum(np.abs(perm) >= abs(rho) - 1e-12) + 1) / (permutations + 1))


def claims(groups: dict) -> list[dict]:
    """López et al.'s statements, with verdicts. ``groups``: {mu: points}."""
    mus = sorted(groups)
    out = []
    nm = {mu: non_monotonic(groups[mu]) for mu in mus}
    where = [mu for mu in mus if nm[mu]["holds"]]
    out.append(dict(
        id="spheres_non_monotonic", source=SOURCE + " (introduction)",
        statement="J is not monotonic in D/d in a cylindrical pipe",
        rule="at some mu, both a fall and a rise of J along D/d with the two points' Wilson "
        "95% intervals apart",
        verdict="pass" if where else "fail",
        measured={f"mu = {mu:g}": (f"falls {nm[mu]['fall'][0]:g} -> {nm[mu]['fall'][1]:g}, "
                                   f"rises {nm[mu]['rise'][0]:g} -> {nm[mu]['rise'][1]:g}"
                                   if nm[mu]["holds"] else "no")
                  for mu in mus}))
    none, ordered = {}, {}
    for mu in mus:
        for x in LOPEZ_ORDERED:
            p = at(groups[mu], x)
            if p is None:
                continue
            none[(mu, x)] = p["decided"] > 0 and p["J_high"] < NO_CLOG
            ordered[(mu, x)] = p["ordered_share"] >= 0.5
    mus_none = [mu for mu in mus if all(none.get((mu, x), False) for x in LOPEZ_ORDERED)]
    out.append(dict(
        id="spheres_no_clog_at_2_2.43_3", source=DEM,
        statement="no clogging at D/d = 2, 2.43 and 3",
        rule=f"at some mu, J's Wilson upper bound below {NO_CLOG:g} at all three",
        verdict="pass" if mus_none else "fail",
        measured={f"mu = {mu:g}, D/d = {x:g}": _jtext(at(groups[mu], x))
                  for mu in mus for x in LOPEZ_ORDERED if at(groups[mu], x)}))
    out.append(dict(
        id="spheres_order_at_2_2.43_3", source=DEM,
        statement="the packing orders (crystallizes) at D/d = 2, 2.43 and 3",
        rule=f"at some mu, at least half the beds ordered (order_S >= {ORDERED:g}) at all "
        "three",
        verdict="pass" if any(all(ordered.get((mu, x), False) for x in LOPEZ_ORDERED)
                              for mu in mus) else "fail",
        measured={f"mu = {mu:g}, D/d = {x:g}":
                  f"{at(groups[mu], x)['ordered_beds']} of {at(groups[mu], x)['trials']} "
                  f"beds ordered, median order_S {at(groups[mu], x)['order_S']:.3f}"
                  for mu in mus for x in LOPEZ_ORDERED if at(groups[mu], x)}))
    ordered_beds = sum(p["ordered_beds"] for mu in mus for p in groups[mu])
    clogs_ordered = sum(p["clogs_in_ordered"] for mu in mus for p in groups[mu])
    out.append(dict(
        id="spheres_ordered_beds_do_not_clog", source=DEM,
        statement="where the packing orders, the pipe does not clog",
        rule=f"over every point, no clog among the ordered beds (fewer than {MIN_ORDERED} "
        "ordered beds in all: untested)",
        verdict="untested" if ordered_beds < MIN_ORDERED else ("pass" if clogs_ordered == 0
                                                               else "fail"),
        measured={"ordered beds": ordered_beds, "clogs among them": clogs_ordered,
                  "where": ", ".join(f"mu = {mu:g}, D/d = {p['D_over_d']:g}: "
                                     f"{p['ordered_beds']}" for mu in mus for p in groups[mu]
                                     if p["ordered_beds"]) or "none"}))
    peaks = {mu: peak_at(groups[mu], PEAK) for mu in mus}
    at_peak = [mu for mu in mus if peaks[mu]["holds"]]
    out.append(dict(
        id="spheres_peak_at_2", source=SOURCE + " (Supplement: their experiment)",
        statement="J has a peak at D/d = 2",
        rule="at some mu, J(2)'s Wilson interval lies above those of both grid neighbours",
        verdict="pass" if at_peak else "fail",
        measured={f"mu = {mu:g}": (f"J {peaks[mu]['J_left']:.3f} at {peaks[mu]['left']:g}, "
                                   f"{peaks[mu]['J']:.3f} at 2, {peaks[mu]['J_right']:.3f} at "
                                   f"{peaks[mu]['right']:g}" + (" (peak)" if peaks[mu]["holds"]
                                                                 else ""))
                  if "J" in peaks[mu] else peaks[mu]["reason"] for mu in mus}))
    clogs_at_2 = [mu for mu in mus if at(groups[mu], PEAK) and at(groups[mu], PEAK)["J_low"] > 0]
    out.append(dict(
        id="spheres_which_at_2", source=SOURCE + " (introduction and Supplement)",
        statement="at D/d = 2 the DEM's 'no clogging' and the experiment's peak cannot both "
        "hold at one friction: which does the engine reproduce, and at which mu",
        rule="the DEM's where J(2)'s upper bound is below 0.1; the experiment's where J(2) "
        "peaks; neither otherwise",
        verdict="reported",
        measured={f"mu = {mu:g}": ("the DEM's (no clogging)" if none.get((mu, PEAK))
                                   else "the experiment's (a peak)" if peaks[mu]["holds"]
                                   else "clogs at 2, no peak" if mu in clogs_at_2
                                   else "neither")
                  for mu in mus}))
    p221 = {mu: at(groups[mu], LOPEZ_DISORDERED) for mu in mus}
    ok221 = [mu for mu in mus if p221[mu] and p221[mu]["J_low"] > 0
             and p221[mu]["ordered_share"] < 0.5]
    out.append(dict(
        id="spheres_dem_clogs_at_2.21", source=DEM,
        statement="at D/d = 2.21 the simulations clog, with a disordered packing",
        rule="at some mu, J(2.21)'s Wilson lower bound above 0 and fewer than half the beds "
        "ordered",
        verdict="pass" if ok221 else "fail",
        measured={f"mu = {mu:g}": f"{_jtext(p221[mu])}, {p221[mu]['ordered_beds']} of "
                  f"{p221[mu]['trials']} beds ordered" for mu in mus if p221[mu]}))
    rows = [p for mu in mus for p in groups[mu]
            if p["decided"] >= MIN_DECIDED and np.isfinite(p["force_width"])]
    if len(rows) >= 4:
        rho, pval = spearman([p["J"] for p in rows], [p["force_width"] for p in rows])
    else:
        rho, pval = np.nan, np.nan
    per_mu = {}
    for mu in mus:
        r = [p for p in rows if p["mu"] == mu]
        if len(r) >= 4:
            per_mu[f"mu = {mu:g}"] = "rho = {:+.2f}, p = {:.3f}".format(
                *spearman([p["J"] for p in r], [p["force_width"] for p in r]))
    out.append(dict(
        id="spheres_forces_broader_where_J_higher", source=SOURCE + " (Supplement)",
        statement="the distribution of interparticle normal forces is broader where the "
        "clogging probability is higher",
        rule=f"Spearman's rank correlation of J and the force width (median coefficient of "
        f"variation of the bed's normal forces) over the points with >= {MIN_DECIDED} "
        f"decided trials, every mu: positive, permutation p < 0.05",
        verdict="pass" if rho > 0 and pval < 0.05 else "fail",
        measured={"points": len(rows), "rho": rho, "p": pval, **per_mu}))
    return out


def _jtext(p) -> str:
    return (f"J = {p['J']:.3f} [{p['J_low']:.3f}, {p['J_high']:.3f}] of {p['decided']} "
            f"decided")
