"""Which clogging results belong to the physics: J(D/d) for the rigid model (warm and cold
start) beside the soft model at several stiffnesses (config/contact_model.yaml; issue
"A second contact model"). Reads the sweep datasets only; each curve is labelled from the
engine settings the dataset records."""

from __future__ import annotations

import json

from . import data, style
from .probability import _errorbar, _J_axes


def variant(ds, tex: bool = True) -> str:
    """A curve's label from its dataset's engine settings (TeX for the figure, or plain)."""
    s = json.loads(ds.attrs.get("engine_settings", "{}"))
    if s.get("model") != "soft":
        return "rigid, cold start" if s.get("cold_start") else "rigid, warm start"
    if not tex:
        return f"soft, k_n = {float(s['stiffness']):.0e} N/m^2, e = {s['restitution']:g}"
    m, e = f"{float(s['stiffness']):.0e}".split("e")
    k = rf"{m} \times 10^{{{int(e)}}}" if m != "1" else rf"10^{{{int(e)}}}"
    return rf"soft, $k_n = {k}$ N/m$^2$, $e = {s['restitution']:g}$"


def plot_contact_model(*datasets_and_out):
    """J vs D/d, one curve per dataset (the last argument is the output)."""
    *datasets, out = datasets_and_out
    fig, ax = style.figure(height=2.8)
    ax = ax[0, 0]
    colors = ["k", "0.55", *style.colors(max(len(datasets) - 2, 1), "plasma")]
    for k, ds in enumerate(datasets):
        mu, N = float(data.coord(ds, "mu")[0]), float(data.coord(ds, "N")[0])
        x, J, lo, hi = data.j_curve(ds, mu=mu, N=N)
        if len(x):
            _errorbar(ax, x, J, lo, hi, color=colors[k], marker=style.MARKERS[k % 10], ms=3,
                      label=variant(ds))
    _J_axes(ax)
    ds0 = datasets[0]
    ax.set_title(style.params(N=float(data.coord(ds0, "N")[0]),
                              mu=float(data.coord(ds0, "mu")[0])))
    style.legend(ax, fontsize=5.5)
    return style.save(fig, out)
