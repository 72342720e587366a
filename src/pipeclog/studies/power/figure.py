"""The power study's panels of figures/speed_accuracy.png: (a) cost (core-seconds per trial,
log axis) against the worst |J - J_ref| over the scenes with the range its 95% paired
interval allows, (b) cost against the velocity error on recorded hard steps (no sampling,
pipeclog.studies.accuracy); presets filled, candidates open, Pareto fronts dashed. Reads the
study dataset (power.stats.summarize) only."""

from __future__ import annotations

import numpy as np

from pipeclog.studies.power.stats import compared, cost_at, is_preset, order, worst_scene


def plot_panels(ds, acc, axes):
    """Two panels: cost against the worst |dJ| (interval), and against the step velocity
    error; presets filled, candidates open, Pareto fronts dashed."""
    from pipeclog.figures import style

    idx = [a for a in order(ds) if compared(ds, a).any()]
    cost = np.array([cost_at(ds, a) for a in idx])
    names = [str(ds.setting.values[a]) for a in idx]
    pre = np.array([is_preset(ds, n) for n in names])
    ax = axes[0]
    worst = [worst_scene(ds, a) for a in idx]
    dj = np.array([abs(ds["dJ"].values[a][k]) for a, k in zip(idx, worst, strict=True)])
    lo = np.array([ds["dJ_low"].values[a][k] for a, k in zip(idx, worst, strict=True)])
    hi = np.array([ds["dJ_high"].values[a][k] for a, k in zip(idx, worst, strict=True)])
    # |dJ| with the range of |J - J_ref| its 95% interval allows: from 0 (if it holds 0) or
    # its nearer limit, to its farther one (the worst-case error, on which the front is drawn)
    far = np.maximum(np.abs(lo), np.abs(hi))
    near = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    margin = float(ds.attrs["equivalence_margin"])
    ax.axhspan(0, margin, color="0.92", zorder=0, label=f"equivalence margin ({margin:g})")
    for m, face in ((pre, "k"), (~pre, "none")):
        ax.errorbar(cost[m], dj[m], yerr=[dj[m] - near[m], far[m] - dj[m]], fmt="o",
                    mfc=face, mec="k", color="k", ms=4, elinewidth=0.6, capsize=1.5,
                    label="preset" if face == "k" else "candidate")
    _front(ax, cost, far)
    ax.set_xscale("log")
    ax.set_xlim(cost.min() / 2, cost.max() * 3)
    ax.set_ylim(0, max(margin, np.max(far)) * 1.3)
    ax.set_xlabel(f"cost (core-s per N = {ds.attrs['N']} trial)")
    ax.set_ylabel(r"$|J - J_{\rm ref}|$ at the scene where it is largest (95% paired)")
    ax.set_title("(a) error in J, paired against the reference")
    style.plain_log_ticks(ax)
    ax.legend(loc="upper right", fontsize=5.5)
    style.place_labels(ax, cost, dj, names, bars=list(zip(cost, near, far, strict=True)))
    ax = axes[1]
    if acc:
        err = np.array([max(acc[n]["step_velocity"], 1e-16) for n in names])
        ax.plot(cost[pre], err[pre], "o", color="k", ms=4, label="preset")
        ax.plot(cost[~pre], err[~pre], "o", mfc="none", mec="k", ms=4, label="candidate")
        _front(ax, cost, err)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(cost.min() / 2, cost.max() * 3)
        ax.set_ylim(err.min() / 5, err.max() * 8)
        ax.set_xlabel(f"cost (core-s per N = {ds.attrs['N']} trial)")
        ax.set_ylabel("velocity error on recorded hard steps")
        ax.set_title("(b) error without sampling")
        style.plain_log_ticks(ax)
        ax.legend(loc="lower left", fontsize=5.5)
        style.place_labels(ax, cost, err, names)


def _front(ax, cost, err):
    """Dashed Pareto front of (cost, err): the points no other is both cheaper and better."""
    keep = [i for i in range(len(cost)) if not any(
        (cost[j] <= cost[i] and err[j] < err[i]) or (cost[j] < cost[i] and err[j] <= err[i])
        for j in range(len(cost)))]
    o = sorted(keep, key=lambda i: cost[i])
    ax.step(cost[o], err[o], where="post", color="0.4", lw=0.7, ls="--", label="Pareto front")
