"""Clogging probability, bed heights and free-flowing fraction against D/d and mu.

Figures 1(e), 1(f), 2(a-c), S1(a-c), S2 of Zhou et al., each from sweep datasets only.
J carries its Wilson 95% interval (error bars); reference lines: D/d = 2.73 (Figs. 2, S1),
Eq. 8 (Figs. 2(c), S2), y = 2.73 and y = 3 (Fig. S2).
"""

from __future__ import annotations

import numpy as np

from pipeclog.figures import data, style, theory
from pipeclog.figures.style import LABEL, REF


def only(ds, dim, preferred):
    """``preferred`` if the dataset has it along ``dim``, else its first value."""
    v = data.coord(ds, dim)
    if len(v) == 0:
        return None
    i = data.loc(ds, dim, preferred)
    return float(v[i if i is not None else 0])


def _point_title(ds, N=40, mu=0.4):
    return style.params(N=only(ds, "N", N), mu=only(ds, "mu", mu))


def _errorbar(ax, x, y, lo, hi, **kw):
    yerr = np.vstack([np.maximum(y - lo, 0), np.maximum(hi - y, 0)])
    return ax.errorbar(x, y, yerr=yerr, **kw)


def _J_axes(ax, drop=True):
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_ylabel(LABEL["J"])
    ax.set_ylim(-0.03, 1.03)
    if drop:
        ax.axvline(theory.D_OVER_D_DROP, **REF, label=r"$D/d=2.73$")


WILSON = "Wilson 95% intervals"


def _J_family(ax, ds, family, fixed, label, cmap) -> list[int]:
    """One J(D/d) curve per value of ``family``; returns the decided trials of every point."""
    values = data.coord(ds, family)
    counts = []
    for k, (v, c) in enumerate(zip(values, style.colors(len(values), cmap), strict=True)):
        x, J, lo, hi = data.j_curve(ds, **{family: v}, **fixed)
        if len(x) == 0:
            continue
        _errorbar(ax, x, J, lo, hi, color=c, marker=style.MARKERS[k % 10], ms=3, label=label(v))
        counts.extend(data.j_counts(ds, **{family: v}, **fixed))
    if not counts:
        style.note(ax, "no decided trials")
    return counts


def _by_disk_size(ds_d10, ds_d12):
    """A one-panel figure for Fig. 1's two disk sizes: (figure, axes, [(dataset, colour,
    marker, d in mm)] for d = 10 and 12 mm)."""
    fig, ax = style.figure()
    sizes = [(ds, c, m, data.disk_diameter(ds) * 1e3)
             for ds, c, m in ((ds_d10, "C0", "o"), (ds_d12, "C3", "s"))]
    return fig, ax[0, 0], sizes


def plot_fig1e(ds_d10, ds_d12, out):
    """J vs D/d at N = 40, mu = 0.4 for d = 10 and 12 mm (Wilson 95% intervals)."""
    fig, ax, sizes = _by_disk_size(ds_d10, ds_d12)
    counts = []
    for ds, c, m, d_mm in sizes:
        sel = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
        x, J, lo, hi = data.j_curve(ds, **sel)
        if len(x):
            _errorbar(ax, x, J, lo, hi, color=c, marker=m, label=f"$d = {d_mm:g}$ mm")
            counts.extend(data.j_counts(ds, **sel))
    if not counts:
        style.note(ax, "no decided trials")
    mu = only(ds_d10, "mu", 0.4)
    if mu is not None:
        ax.axvline(
            float(theory.D_over_d_eq8(mu)),
            color="0.6",
            ls=":",
            lw=0.8,
            label=rf"Eq. 8, $\mu = {mu:g}$",
        )
    _J_axes(ax, drop=False)
    ax.set_title(_point_title(ds_d10))
    style.legend(ax)
    style.caption(fig, WILSON, counts)
    return style.save(fig, out)


def plot_fig1f(ds_d10, ds_d12, out):
    """Bulk packing fraction phi_b vs D/d (mean and standard deviation over trials)."""
    fig, ax, sizes = _by_disk_size(ds_d10, ds_d12)
    counts = []
    for ds, c, m, d_mm in sizes:
        sel = dict(mu=only(ds, "mu", 0.4), N=only(ds, "N", 40))
        xs, mean, sd = [], [], []
        for x in data.coord(ds, "D_over_d"):
            v = data.trial_values(ds, "phi_b", D_over_d=x, **sel)
            if len(v):
                xs.append(x)
                mean.append(v.mean())
                sd.append(v.std(ddof=1) if len(v) > 1 else 0.0)
                counts.append(len(v))
        if xs:
            ax.errorbar(xs, mean, yerr=sd, color=c, marker=m, label=f"$d = {d_mm:g}$ mm")
    if not counts:
        style.note(ax, "no trials")
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_ylabel(LABEL["phi_b"])
    ax.set_title(_point_title(ds_d10))
    style.legend(ax)
    style.caption(fig, "standard deviation over the trials (mean plotted)", counts, "trials")
    return style.save(fig, out)


def _J_figure(ds, out, family, fixed, label, cmap):
    """One J(D/d) curve per value of ``family`` at the ``fixed`` coordinates, with D/d = 2.73."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    counts = _J_family(ax, ds, family, fixed, label, cmap)
    _J_axes(ax)
    ax.set_title(style.params(**fixed))
    style.legend_outside(ax)
    style.caption(fig, WILSON, counts)
    return style.save(fig, out)


def plot_fig2a(ds_n, out):
    """J vs D/d for each N at mu = 0.4, with the line D/d = 2.73."""
    fixed = {"mu": only(ds_n, "mu", 0.4)}
    return _J_figure(ds_n, out, "N", fixed, lambda v: f"$N = {v:g}$", "viridis")


def plot_fig2b(ds_mu, out):
    """J vs D/d for each mu at N = 50, with the line D/d = 2.73."""
    fixed = {"N": only(ds_mu, "N", 50)}
    return _J_figure(ds_mu, out, "mu", fixed, lambda v: rf"$\mu = {v:g}$", "plasma")


def _phase(ax, fig, Dd, mu, Z, label):
    if Z.size == 0 or not np.isfinite(Z).any():
        style.note(ax, "no data")
    else:
        mesh = ax.pcolormesh(
            data.cell_edges(mu),
            data.cell_edges(Dd),
            np.ma.masked_invalid(Z),
            cmap="viridis",
            vmin=0,
            vmax=1,
            shading="flat",
        )
        fig.colorbar(mesh, ax=ax, label=label)
    m = np.linspace(0.0, 1.0 / np.sqrt(3.0), 200)  # Eq. 8 between D/d = 3 and D/d = 2
    ax.plot(m, theory.D_over_d_eq8(m), **REF, label="Eq. 8")
    ax.set_xlabel(LABEL["mu"])
    ax.set_ylabel(LABEL["D_over_d"])
    if len(mu):
        e = data.cell_edges(mu)
        ax.set_xlim(min(e[0], 0.0), e[-1])
    if len(Dd):
        e = data.cell_edges(Dd)
        ax.set_ylim(e[0], e[-1])


def plot_fig2c(ds_mu, out):
    """Phase diagram D/d vs mu coloured by J (N = 50), with Eq. 8 for 2 < D/d < 3."""
    fig, ax = style.figure(height=2.7)
    ax = ax[0, 0]
    N = only(ds_mu, "N", 50)
    sub = data.at(ds_mu, N=N) if N is not None else None
    if sub is None or "J" not in ds_mu:
        Dd, mu, Z = np.zeros(0), np.zeros(0), np.zeros((0, 0))
    else:
        Dd, mu = data.coord(sub, "D_over_d"), data.coord(sub, "mu")
        Z = np.asarray(sub["J"].transpose("D_over_d", "mu").values, float)
    _phase(ax, fig, Dd, mu, Z, LABEL["J"])
    ax.set_title(style.params(N=N))
    style.legend_below(ax)
    return style.save(fig, out)


def _mu_curve(k, m, c) -> dict:
    """How the curve of the k-th friction coefficient ``m`` is drawn, in colour ``c``."""
    return dict(color=c, marker=style.MARKERS[k % 10], ms=3, label=rf"$\mu = {m:g}$")


def _mean_family(ax, ds, var, scale, where=None, drop=False):
    N = only(ds, "N", 50)
    mus = data.coord(ds, "mu")
    counts = []
    for k, (m, c) in enumerate(zip(mus, style.colors(len(mus), "plasma"), strict=True)):
        x, mean, err, n = data.mean_curve(ds, var, where=where, scale=scale, mu=m, N=N)
        if len(x):
            ax.errorbar(x, mean, yerr=err, **_mu_curve(k, m, c))
            counts.extend(n)
    if not counts:
        style.note(ax, "no trials")
    if drop:
        ax.axvline(theory.D_OVER_D_DROP, **REF, label=r"$D/d=2.73$")
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_title(style.params(N=N))
    style.legend_outside(ax)
    style.caption(ax.figure, "standard error of the mean", counts, "trials")


def plot_figS1a(ds_mu, out):
    """Initial bed height h_p_i vs D/d for each mu (N = 50)."""
    fig, ax = style.figure()
    _mean_family(ax[0, 0], ds_mu, "h_p_i", 1e3)
    ax[0, 0].set_ylabel(LABEL["h_p_i"])
    return style.save(fig, out)


def plot_figS1b(ds_mu, out):
    """Final bed height h_p_f (0 for an emptied pipe) vs D/d for each mu, line D/d = 2.73."""
    fig, ax = style.figure()
    _mean_family(ax[0, 0], ds_mu, "h_p_f", 1e3, drop=True)
    ax[0, 0].set_ylabel(LABEL["h_p_f"])
    return style.save(fig, out)


def _free(ds):
    tau = data.free_flow_threshold(ds)
    return lambda t_f: t_f > tau


def plot_figS1c(ds_mu, out):
    """Fraction of clogs whose arch's leftmost disk flowed longer than 2 sqrt(2d/g)."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    N = only(ds_mu, "N", 50)
    mus = data.coord(ds_mu, "mu")
    counts = []
    for k, (m, c) in enumerate(zip(mus, style.colors(len(mus), "plasma"), strict=True)):
        x, P, lo, hi, n = data.fraction_curve(ds_mu, "t_f", _free(ds_mu), mu=m, N=N)
        if len(x):
            _errorbar(ax, x, P, lo, hi, **_mu_curve(k, m, c))
            counts.extend(n)
    if not counts:
        style.note(ax, "n = 0 clogs with an arch")
    ax.axvline(theory.D_OVER_D_DROP, **REF, label=r"$D/d=2.73$")
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_ylabel(LABEL["P_free"])
    ax.set_ylim(-0.03, 1.03)
    tau = data.free_flow_threshold(ds_mu)
    ax.set_title(style.params(N=N) + rf", $2\sqrt{{2d/g}} = {tau * 1e3:.0f}$ ms")
    style.legend_outside(ax)
    style.caption(fig, WILSON, counts, "clogs with an arch")
    return style.save(fig, out)


def plot_figS2(ds_mu, out):
    """Phase diagram D/d vs mu coloured by the free-flowing fraction of clogs, with Eq. 8,
    y = 2.73 (blue) and y = 3 (red)."""
    fig, ax = style.figure(height=2.7)
    ax = ax[0, 0]
    N = only(ds_mu, "N", 50)
    if N is None or "t_f" not in ds_mu:
        Dd, mu, Z = np.zeros(0), np.zeros(0), np.zeros((0, 0))
    else:
        Dd, mu, Z = data.fraction_grid(ds_mu, "t_f", _free(ds_mu), N=N)
    _phase(ax, fig, Dd, mu, Z, LABEL["P_free"])
    lo, hi = ax.get_ylim()
    ax.set_ylim(min(lo, 2.0), max(hi, theory.D_OVER_D_TOP + 0.03))
    ax.axhline(theory.D_OVER_D_DROP, color="C0", ls="--", lw=0.8, label=r"$y = 2.73$")
    ax.axhline(theory.D_OVER_D_TOP, color="C3", ls="--", lw=0.8, label=r"$y = 3$")
    ax.set_title(style.params(N=N))
    style.legend_below(ax, ncol=3)
    style.footnote(fig, "Blank cells: no clog with an arch.")
    return style.save(fig, out)
