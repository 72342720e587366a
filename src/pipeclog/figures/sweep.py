"""The figure any sweep gets without code: J against D/d, one curve per (mu, N) point of the
sweep, with Wilson 95% intervals (``results/<name>/figures/sweep_<sweep>.png``).

J is the clogged share of the decided healthy trials (``pipeclog.stats.intervals``); a curve with no
decided trial is left out and named in the panel. The title is the coordinates the sweep
holds fixed (else the sweep's name); a line under the figure says what the error bars are and
how many trials a point holds.
"""

from __future__ import annotations

from pipeclog.figures import data, style
from pipeclog.figures.probability import WILSON, _errorbar, _J_axes


def plot_sweep(ds, out):
    """J vs D/d for every (mu, N) of the sweep."""
    fig, ax = style.figure()
    ax = ax[0, 0]
    mus, Ns = data.coord(ds, "mu"), data.coord(ds, "N")
    pairs = [(mu, N) for mu in mus for N in Ns]
    colors = style.colors(len(pairs), "viridis")
    empty, counts = [], []
    for k, ((mu, N), c) in enumerate(zip(pairs, colors, strict=True)):
        x, J, lo, hi = data.j_curve(ds, mu=mu, N=N)
        label = _label(N=N if len(Ns) > 1 else None, mu=mu if len(mus) > 1 else None, ds=ds)
        if len(x) == 0:
            empty.append(label or f"mu={mu:g}, N={N:g}")
            continue
        _errorbar(ax, x, J, lo, hi, color=c, marker=style.MARKERS[k % 10], ms=3,
                  label=label or None)
        counts.extend(data.j_counts(ds, mu=mu, N=N))
    if empty:
        style.note(ax, "no decided trials: " + "; ".join(empty))
    _J_axes(ax, drop=False)
    fixed = _label(N=Ns[0] if len(Ns) == 1 else None, mu=mus[0] if len(mus) == 1 else None,
                   ds=ds)
    if "mu_w" in ds.attrs:
        fixed = ", ".join(t for t in (fixed, rf"$\mu_w = {float(ds.attrs['mu_w']):g}$") if t)
    ax.set_title(fixed or f"sweep {ds.attrs.get('sweep', '')}".strip())
    if len(pairs) > 1:
        style.legend_outside(ax)
    style.caption(fig, WILSON, counts)
    return style.save(fig, out)


def _label(N, mu, ds) -> str:
    """'$N = 50$, $\\mu = 0.4$'; mu is the disk-disk mu_p when the sweep sets mu_w."""
    text = style.params(N=N)
    if mu is not None:
        sym = r"\mu_p" if "mu_w" in ds.attrs else r"\mu"
        text = ", ".join(t for t in (text, rf"${sym} = {mu:g}$") if t)
    return text
