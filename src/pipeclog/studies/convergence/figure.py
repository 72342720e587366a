"""The knob screening's panel of figures/speed_accuracy.png: cost (core-seconds per trial,
log axis) against the error in J (mean over scenes of |J - J_ref|, with its 95% bootstrap
interval), one labelled point per setting, the sampling noise floor shaded and the Pareto
front of (cost, error) dashed. Reads the study dataset (convergence.stats.summarize) only."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from pipeclog.studies.convergence.design import fmt


def knob_panel(ds: xr.Dataset, ax, heading: str = "speed against accuracy"):
    """Draw the panel on ``ax``; ``heading`` opens its title."""
    from pipeclog.figures import style

    cost = ds["cost"].values
    err = ds["error"].values
    lo = np.clip(err - ds["error_low"].values, 0, None)
    hi = np.clip(ds["error_high"].values - err, 0, None)
    knobs = list(dict.fromkeys(ds["knob"].values))
    palette = [style.plt.get_cmap("tab20")(i) for i in (0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 1, 5)]
    for k, kn in enumerate(knobs):
        sel = ds["knob"].values == kn
        ax.errorbar(cost[sel], err[sel], yerr=[lo[sel], hi[sel]], fmt=style.MARKERS[k % 10],
                    color=palette[k % len(palette)], label=kn, ms=4, elinewidth=0.5,
                    capsize=1.0)
    floor = np.nanmedian(ds["error_floor"].values)
    ax.axhspan(0, floor, color="0.9", zorder=0, label=f"sampling noise floor ({floor:.2f})")
    front = ds["pareto"].values.astype(bool)
    o = np.argsort(cost[front])
    ax.step(cost[front][o], err[front][o], where="post", color="k", lw=0.8, ls="--",
            label="Pareto front")
    ax.plot(cost[front], err[front], "o", mfc="none", mec="k", ms=9, mew=0.8)
    ax.set_xscale("log")
    ax.set_xlim(np.nanmin(cost) / 1.6, np.nanmax(cost) * 2.5)
    ax.set_ylim(0, max(np.nanmax(err + hi), floor, 0.05) * 1.6)
    ax.set_xlabel("cost (core-seconds per trial)")
    ax.set_ylabel(r"error in $J$: mean over scenes of $|J - J_{\rm ref}|$")
    ref = json.loads(ds.attrs["block"])["reference"]
    ax.set_title(heading + f": N = {ds.attrs.get('N', '')}, {ds.sizes['scene']} "
                 f"scenes x {ds.sizes['trial']} trials; reference "
                 + ", ".join(f"{k} = {fmt(v)}" for k, v in ref.items()))
    ax.legend(loc="upper right", ncol=3)
    style.place_labels(ax, cost, err, [str(v) for v in ds["label"].values],
                       bars=list(zip(cost, err - lo, err + hi, strict=True)))
