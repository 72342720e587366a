"""Arch geometry, arch forces, contact numbers and bulk force distributions of the clogs.

Figures 4(b, c), 5(a, b), S4(a, b), S5(a, b), S6(a, b) of Zhou et al., from the arch and bulk
observables of sweep datasets (observables.py defines them). Reference lines: Eq. 1 (theta of
a symmetric three-disk arch), y = mu x and f_t = (1 - cos theta) f_n / sin theta (Fig. 5(a)),
D/d = 2.73. A panel whose data holds no clog says so ("n = 0 clogs") instead of failing.
"""

from __future__ import annotations

import numpy as np

from pipeclog.figures import data, style, theory
from pipeclog.figures.probability import only
from pipeclog.figures.style import LABEL, REF

WANTED_D_OVER_D = (2.5, 2.6, 2.7, 2.8, 2.9)  # the clogging range the paper's PDFs show
D_OVER_D_MU_PANELS = 2.7  # Figs. S4-S6 (b): "when D/d = 2.7"
TRANSITION_MU = (0.3, 0.4, 0.5)  # Fig. 5(a): points next to Eq. 8 for these mu


def theta_samples(ds, **sel) -> np.ndarray:
    """theta (deg) on both sides of the arches of the clogged trials at a point."""
    found = lambda sub: np.asarray(sub["arch_found"].values) == 1  # noqa: E731
    left = data.trial_values(ds, "theta_left", where=found, **sel)
    right = data.trial_values(ds, "theta_right", where=found, **sel)
    return np.degrees(np.concatenate([left, right]))


def _clog_points(ds, dim, wanted, **sel):
    """Values along ``dim`` near ``wanted`` that hold at least one clog (else the ones with
    the most clogs), at most len(wanted)."""
    values = [v for v in data.coord(ds, dim) if data.n_clogs(ds, **{dim: v}, **sel) > 0]
    picked = data.pick(values, wanted)
    if not picked:
        values.sort(key=lambda v: -data.n_clogs(ds, **{dim: v}, **sel))
        picked = sorted(values[: len(wanted)])
    return picked


def _pdf(ax, groups, bins, log=False, xlabel="", ylabel=""):
    """Step histograms (density) of (label, samples, colour); a note if all are empty."""
    drawn = 0
    for label, v, c in groups:
        v = np.asarray(v, float)
        v = v[np.isfinite(v)]
        if len(v) == 0:
            ax.plot([], [], color=c, label=f"{label} (n=0)")
            continue
        h, e = np.histogram(v, bins=bins, density=True)
        if log:
            h = np.where(h > 0, h, np.nan)
        ax.step(0.5 * (e[1:] + e[:-1]), h, where="mid", color=c, label=f"{label} (n={len(v)})")
        drawn += 1
    if log:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return drawn


def _theta_pdf(ax, ds, dim, wanted, fixed, label, eq1_at):
    pts = _clog_points(ds, dim, wanted, **fixed)
    cs = style.colors(len(pts), "viridis" if dim == "D_over_d" else "plasma")
    groups = [
        (label(v), theta_samples(ds, **{dim: v}, **fixed), c) for v, c in zip(pts, cs, strict=True)
    ]
    drawn = _pdf(
        ax,
        groups,
        np.arange(0.0, 90.0 + 2.0, 2.0),
        xlabel=LABEL["theta"],
        ylabel=LABEL["pdf_theta"],
    )
    for v, c in zip(pts, cs, strict=True):
        ax.axvline(np.degrees(theory.theta_eq1(eq1_at(v))), color=c, ls="--", lw=0.8)
    if not drawn:
        style.note(ax, "n = 0 clogs with an arch")
    ax.plot([], [], **REF, label="Eq. 1")
    style.legend_outside(ax)


def plot_fig4b(ds, out):
    """PDF of theta for several D/d (N = 40, mu = 0.4), Eq. 1 dashed."""
    fig, ax = style.figure()
    fixed = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
    _theta_pdf(
        ax[0, 0], ds, "D_over_d", WANTED_D_OVER_D, fixed, lambda v: f"$D/d={v:g}$", lambda v: v
    )
    ax[0, 0].set_title(style.params(N=fixed["N"], mu=fixed["mu"]))
    return style.save(fig, out)


def plot_fig4c(ds, out):
    """Mean theta vs D/d (N = 40, mu = 0.4) with Eq. 1."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    fixed = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
    xs, m, e, n = [], [], [], []
    for x in data.coord(ds, "D_over_d"):
        th = theta_samples(ds, D_over_d=x, **fixed)
        if len(th):
            xs.append(x)
            m.append(th.mean())
            e.append(th.std(ddof=1) / np.sqrt(len(th)) if len(th) > 1 else 0.0)
            n.append(len(th))
    if xs:
        ax.errorbar(xs, m, yerr=e, color="C0", marker="o", label="simulation")
    else:
        style.note(ax, "n = 0 clogs with an arch")
    x = np.linspace(2.0, 3.0, 200)
    ax.plot(x, np.degrees(theory.theta_eq1(x)), **REF, label="Eq. 1")
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_ylabel(LABEL["theta_mean"])
    ax.set_title(style.params(N=fixed["N"], mu=fixed["mu"]))
    style.legend(ax)
    style.caption(fig, "standard error of the mean", n, "arch angles (two per arch)")
    return style.save(fig, out)


def transition_points(ds, N):
    """(mu, D/d) pairs next to the clogging-flowing transition: for mu near 0.3, 0.4, 0.5 the
    smallest D/d at or above Eq. 8 that holds an arch."""
    out = []
    for mu in data.pick(data.coord(ds, "mu"), TRANSITION_MU):
        thr = float(theory.D_over_d_eq8(mu))
        for x in data.coord(ds, "D_over_d"):
            if x >= thr - 1e-9:
                fn, _ = data.ragged(ds, "arch_fn", D_over_d=x, mu=mu, N=N)
                if len(fn):
                    out.append((mu, float(x)))
                    break
    return out


def plot_fig5a(ds, out):
    """Arch disk-disk contacts near the transition: f_t vs f_n (filled), the prediction
    f_t = (1 - cos theta) f_n / sin theta from each contact's angle (crosses), y = mu x."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    N = only(ds, "N", 50)
    pts = transition_points(ds, N) if N is not None else []
    fmax = 0.0
    for k, ((mu, x), c) in enumerate(zip(pts, ("C0", "C1", "C2"), strict=False)):
        sel = dict(D_over_d=x, mu=mu, N=N)
        fn, _ = data.ragged(ds, "arch_fn", **sel)
        ft, _ = data.ragged(ds, "arch_ft", **sel)
        kind, _ = data.ragged(ds, "arch_kind", **sel)
        ang, _ = data.ragged(ds, "arch_angle", **sel)
        dd = np.asarray(kind) == 0
        fn, ft, ang = fn[dd], ft[dd], ang[dd]
        if len(fn) == 0:
            continue
        ax.scatter(
            fn,
            ft,
            s=9,
            marker="sDo"[k],
            facecolor="none",
            edgecolor=c,
            lw=0.7,
            label=rf"$\mu={mu:g}$, $D/d={x:g}$ (n={len(fn)})",
        )
        ax.scatter(fn, theory.ft_from_angle(fn, ang), s=12, marker="+_x"[k], color=c, lw=0.7)
        fmax = max(fmax, float(np.nanmax(fn)))
    if not pts:
        style.note(ax, "n = 0 clogs with an arch near Eq. 8")
        fmax = 1.0
    xx = np.array([0.0, 1.05 * fmax])
    for (mu, _), c in zip(pts, ("C0", "C1", "C2"), strict=False):
        ax.plot(xx, mu * xx, color=c, ls="--", lw=0.8, label=rf"$y={mu:g}x$")
    ax.scatter([], [], marker="+", color="0.4", label=r"$(1-\cos\theta)f_n/\sin\theta$")
    ax.set_xlabel(LABEL["fn"])
    ax.set_ylabel(LABEL["ft"])
    ax.set_xlim(0, xx[1])
    ax.set_ylim(0, None)
    style.legend_outside(ax, fontsize=5.5)
    return style.save(fig, out)


def _nf(ax, ds, along, fixed):
    """N_f (disk-disk, disk-wall) at the clogs with an arch; captions the figure."""
    found = lambda sub: np.asarray(sub["arch_found"].values) >= 0  # noqa: E731
    counts = []
    for var, c, m, lab in (("N_f_pp", "C0", "o", "disk-disk"), ("N_f_pw", "C3", "s", "disk-wall")):
        x, mean, err, n = data.mean_curve(ds, var, along=along, where=found, **fixed)
        if len(x):
            ax.errorbar(x, mean, yerr=err, color=c, marker=m, label=lab)
            counts = counts or list(n)
    if not counts:
        style.note(ax, "n = 0 clogs")
    ax.set_ylabel(LABEL["N_f"])
    ax.set_xlabel(LABEL[along])
    style.caption(ax.figure, "standard error of the mean", counts, "clogs with an arch")


def plot_fig5b(ds, out):
    """N_f (disk-disk, disk-wall) in the bulk at the clog vs D/d (mu = 0.4)."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    fixed = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
    _nf(ax, ds, "D_over_d", fixed)
    ax.axvline(theory.D_OVER_D_DROP, **REF, label=r"$D/d=2.73$")
    ax.set_title(style.params(N=fixed["N"], mu=fixed["mu"]))
    style.legend(ax)
    return style.save(fig, out)


def _at_Dd(ds):
    return data.nearest(data.coord(ds, "D_over_d"), D_OVER_D_MU_PANELS)


def plot_figS4a(ds, out):
    """PDF of theta for several mu at D/d = 2.7 (N = 50), Eq. 1 dashed."""
    fig, ax = style.figure()
    x = _at_Dd(ds)
    fixed = dict(D_over_d=x, N=only(ds, "N", 50))
    mus = list(data.coord(ds, "mu"))
    _theta_pdf(ax[0, 0], ds, "mu", mus, fixed, lambda v: rf"$\mu={v:g}$", lambda v: x)
    ax[0, 0].set_title(style.params(D_over_d=x, N=fixed["N"]))
    return style.save(fig, out)


def plot_figS4b(ds, out):
    """N_f (disk-disk, disk-wall) vs mu at D/d = 2.7 (N = 50)."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    x = _at_Dd(ds)
    fixed = dict(D_over_d=x, N=only(ds, "N", 50))
    _nf(ax, ds, "mu", fixed)
    ax.set_title(style.params(D_over_d=x, N=fixed["N"]))
    style.legend(ax)
    return style.save(fig, out)


def mobilized(ds, **sel) -> np.ndarray:
    """f_t / (mu f_n) of every arch contact at a point."""
    fn, _ = data.ragged(ds, "arch_fn", **sel)
    ft, _ = data.ragged(ds, "arch_ft", **sel)
    mu = sel.get("mu")
    if mu is None or mu <= 0 or len(fn) == 0:
        return np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return ft / (mu * fn)


def normalized_bulk(ds, **sel) -> np.ndarray:
    """f_n / <f_n> of the bulk disk-disk contacts, <f_n> the mean of each clog's contacts."""
    fn, inst = data.ragged(ds, "bulk_fn", **sel)
    if len(fn) == 0:
        return np.zeros(0)
    _, inv = np.unique(inst, return_inverse=True)
    mean = np.bincount(inv, fn) / np.bincount(inv)
    return fn / mean[inv]


MOB_BINS = np.linspace(0.0, 1.0, 26)
FORCE_BINS = np.linspace(0.0, 6.0, 31)
# quantity: (its values at a point, bins, log y axis); axis labels LABEL[q], LABEL["pdf_" + q]
PDFS = {"mobilized": (mobilized, MOB_BINS, False), "fn_norm": (normalized_bulk, FORCE_BINS, True)}


def _family(ds, out, dim, quantity):
    """PDF of ``quantity`` (a key of PDFS) for several D/d at mu = 0.4, N = 40 (``dim``
    "D_over_d", panels (a)) or for several mu at D/d = 2.7, N = 50 (``dim`` "mu", panels (b))."""
    fig, ax = style.figure()
    if dim == "D_over_d":
        fixed = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
        wanted, label = WANTED_D_OVER_D, lambda v: f"$D/d={v:g}$"
        title = style.params(N=fixed["N"], mu=fixed["mu"])
    else:
        fixed = dict(D_over_d=_at_Dd(ds), N=only(ds, "N", 50))
        wanted, label = list(data.coord(ds, "mu")), lambda v: rf"$\mu={v:g}$"
        title = style.params(D_over_d=fixed["D_over_d"], N=fixed["N"])
    fn, bins, log = PDFS[quantity]
    pts = _clog_points(ds, dim, wanted, **fixed)
    cs = style.colors(len(pts), "viridis" if dim == "D_over_d" else "plasma")
    groups = [(label(v), fn(ds, **{dim: v}, **fixed), c) for v, c in zip(pts, cs, strict=True)]
    xlabel, ylabel = LABEL[quantity], LABEL[f"pdf_{quantity}"]
    if not _pdf(ax[0, 0], groups, bins, log=log, xlabel=xlabel, ylabel=ylabel):
        style.note(ax[0, 0], "n = 0 clogs")
    if quantity == "mobilized":
        ax[0, 0].axvline(1.0, **REF, label=r"$f_t=\mu f_n$")
    style.legend_outside(ax[0, 0])
    ax[0, 0].set_title(title)
    return style.save(fig, out)


def plot_figS5a(ds, out):
    """PDF of mobilized friction of arch contacts for several D/d (mu = 0.4)."""
    return _family(ds, out, "D_over_d", "mobilized")


def plot_figS5b(ds, out):
    """PDF of mobilized friction of arch contacts for several mu (D/d = 2.7)."""
    return _family(ds, out, "mu", "mobilized")


def plot_figS6a(ds, out):
    """Distribution of f_n / <f_n> of bulk disk-disk contacts for several D/d (mu = 0.4)."""
    return _family(ds, out, "D_over_d", "fn_norm")


def plot_figS6b(ds, out):
    """Distribution of f_n / <f_n> of bulk disk-disk contacts for several mu (D/d = 2.7)."""
    return _family(ds, out, "mu", "fn_norm")
