"""Which clogging results belong to the physics: J(D/d) for the rigid model (warm and cold
start) beside the soft model at several stiffnesses (config/contact_model.yaml; issue
"A second contact model"). Reads the sweep datasets only; each curve is labelled from the
engine settings the dataset records."""

from __future__ import annotations

from pipeclog.data import io
from pipeclog.figures import data, style
from pipeclog.figures.probability import _errorbar, _J_axes
from pipeclog.model.soft import SoftSettings


def variant(ds, tex: bool = True) -> str:
    """A curve's label from its dataset's engine settings (TeX for the figure, or plain)."""
    s = io.engine_settings(ds)
    if s.get("model") != "soft":
        return "rigid, cold start" if s.get("cold_start") else "rigid, warm start"
    stop = float(s.get("stop_speed", SoftSettings().stop_speed))
    rest = "" if stop == SoftSettings().stop_speed else f", at rest below {stop:g} m/s"
    if not tex:
        return f"soft, k_n = {float(s['stiffness']):.0e} N/m^2, e = {s['restitution']:g}{rest}"
    m, e = f"{float(s['stiffness']):.0e}".split("e")
    k = rf"{m} \times 10^{{{int(e)}}}" if m != "1" else rf"10^{{{int(e)}}}"
    return rf"soft, $k_n = {k}$ N/m$^2$, $e = {s['restitution']:g}${rest}"


def plot_contact_model(*datasets_and_out):
    """J vs D/d, one panel per friction coefficient of the first dataset, one curve per
    dataset (the last argument is the output)."""
    *datasets, out = datasets_and_out
    mus = [float(m) for m in data.coord(datasets[0], "mu")]
    N = float(data.coord(datasets[0], "N")[0])
    fig, axes = style.figure(width=style.COLUMN * len(mus), height=2.8, ncols=len(mus))
    colors = ["k", "0.55", *style.colors(max(len(datasets) - 2, 1), "plasma")]
    for ax, mu in zip(axes[0], mus, strict=True):
        for k, ds in enumerate(datasets):
            x, J, lo, hi = data.j_curve(ds, mu=mu, N=N)
            if len(x):
                _errorbar(ax, x, J, lo, hi, color=colors[k], marker=style.MARKERS[k % 10],
                          ms=3, label=variant(ds))
        _J_axes(ax)
        ax.set_title(style.params(N=N, mu=mu))
    style.legend(axes[0, 0], fontsize=5.5)
    return style.save(fig, out)
