"""Beyond the paper: J over a wider range of D/d for monodisperse and polydisperse disks, and
the arches' sizes (the paper's future work: "polydisperse systems over a wider D/d range").

Reads three sweeps of one (mu, N), equal but for the disks' dispersity (the relative standard
deviation of their diameters; the mean diameter d sets D/d). Panel (a): J(D/d) with Wilson
95% intervals, the paper's range 2 < D/d < 3 shaded, Eq. 8's threshold of the three-disk
arches of equal disks at that mu and D/d = 3, beyond which no three-disk arch fits. Panels
(b-d): per dispersity, the clogged trials' lowest arches by their number of disks.
"""

from __future__ import annotations

import numpy as np

from pipeclog.figures import data, style, theory
from pipeclog.figures.probability import _errorbar
from pipeclog.figures.style import LABEL, REF

SIZES = (2, 3, 4, 5)  # arches of 2, 3, 4 disks, and 5 or more


def _dispersity(ds) -> float:
    return float(ds.attrs.get("dispersity", 0.0) or 0.0)


def _name(ds) -> str:
    w = _dispersity(ds)
    if w == 0:
        return "monodisperse"
    return f"dispersity {w:g} ({ds.attrs.get('size_distribution', 'uniform')})"


def arch_size_shares(ds, **sel):
    """(D/d values, shares[len(x), len(SIZES)], clogs with an arch per D/d): the clogged
    trials' lowest arches by number of disks (the last column: SIZES[-1] disks or more)."""
    xs, rows, ns = [], [], []
    for x in data.coord(ds, "D_over_d"):
        size = data.trial_values(ds, "arch_size", where=lambda s: (
            data.clogged(s) & (np.asarray(s["arch_found"].values) == 1)), D_over_d=x, **sel)
        xs.append(float(x))
        ns.append(len(size))
        counts = [np.sum(size == k) for k in SIZES[:-1]] + [np.sum(size >= SIZES[-1])]
        rows.append(np.array(counts, float) / max(len(size), 1))
    return np.array(xs), np.array(rows).reshape(len(xs), len(SIZES)), np.array(ns)


def plot_polydisperse(mono, poly_a, poly_b, out):
    """J(D/d) for three dispersities, and the share of clogs by arch size."""
    sets = [mono, poly_a, poly_b]
    mu = float(data.coord(mono, "mu")[0])
    N = float(data.coord(mono, "N")[0])
    fig = style.plt.figure(figsize=(style.PAGE, 4.6))
    grid = fig.add_gridspec(2, 3, height_ratios=[1.25, 1.0], hspace=0.45, wspace=0.12)
    ax = fig.add_subplot(grid[0, :])
    ax.axvspan(2.0, 3.0, color="0.93", zorder=0, label="the paper's range")
    counts = []
    for k, (ds, c) in enumerate(zip(sets, style.colors(3, "viridis"), strict=True)):
        x, J, lo, hi = data.j_curve(ds, mu=mu, N=N)
        _errorbar(ax, x, J, lo, hi, color=c, marker=style.MARKERS[k], ms=3, label=_name(ds))
        counts.extend(data.j_counts(ds, mu=mu, N=N))
    ax.axvline(float(theory.D_over_d_eq8(mu)), **REF, label=f"Eq. 8 at $\\mu = {mu:g}$")
    ax.axvline(theory.D_OVER_D_TOP, color="k", ls=":", lw=0.8,
               label="no three-disk arch beyond")
    ax.set_xlabel(LABEL["D_over_d"])
    ax.set_ylabel(LABEL["J"])
    ax.set_ylim(-0.03, 1.03)
    ax.set_title("(a) " + style.params(N=N, mu=mu), fontsize=7)
    style.legend_outside(ax)
    style.caption(fig, "(a) Wilson 95% intervals", counts, "decided trials")
    shades = style.colors(len(SIZES), "cividis")
    for k, ds in enumerate(sets):
        bx = fig.add_subplot(grid[1, k])
        x, share, n = arch_size_shares(ds, mu=mu, N=N)
        width = 0.8 * np.min(np.diff(x)) if len(x) > 1 else 0.2
        bottom = np.zeros(len(x))
        for j, (size, c) in enumerate(zip(SIZES, shades, strict=True)):
            label = f"{size} disks" if j < len(SIZES) - 1 else f"{size}+ disks"
            bx.bar(x, share[:, j], width, bottom=bottom, color=c, label=label)
            bottom += share[:, j]
        for xi, ni in zip(x, n, strict=True):
            if ni == 0:
                bx.text(xi, 0.02, "no clog", rotation=90, fontsize=4.5, ha="center",
                        va="bottom")
        bx.set_ylim(0, 1.0)
        bx.set_xlabel(LABEL["D_over_d"])
        if k == 0:
            bx.set_ylabel("share of clogs")
            style.legend(bx, loc="upper left", fontsize=4.5)
        else:
            bx.tick_params(labelleft=False)
        bx.set_title(f"({'bcd'[k]}) {_name(ds)}: {int(n.sum())} arches", fontsize=6)
    return style.save(fig, out)
