"""The 3D study's figure (figures/spheres.png): (a) J(D/d) at each friction, (b) phi_b, (c) the
share of ordered beds, (d) the arch size distribution of the clogs, (e) the bed's force width
against J, (f) a clogging arch of spheres in the tube. Reads the analysis, and the sweeps for
the arch's spheres."""

from __future__ import annotations

import numpy as np

from pipeclog.studies.spheres import analysis

LOPEZ = analysis.LOPEZ_ORDERED + (analysis.LOPEZ_DISORDERED,)


def _arch(sweeps: dict, result: dict):
    """(the arch's centres [k, 3] (m), D (m), its point) of the first clog with an arch at
    the point of highest J of the highest friction; None if no clog has one."""
    for g in sorted(result["groups"], key=lambda g: -g["mu"]):
        ds = sweeps[g["sweep"]]
        pts = [p for p in g["points"] if p["clogged"] > 0 and np.isfinite(p["J"])]
        for p in sorted(pts, key=lambda p: -p["J"]):
            ix = int(np.flatnonzero(np.isclose(ds["D_over_d"].values, p["D_over_d"]))[0])
            shape = ds["outcome"].shape  # (D_over_d, mu, N, trial)
            inst = ds["arch_sphere_instance"].values
            first = ix * shape[1] * shape[2] * shape[3]
            mine = (inst >= first) & (inst < first + shape[1] * shape[2] * shape[3])
            if mine.any():
                which = inst == inst[mine][0]
                X = np.column_stack([ds[f"arch_sphere_{c}"].values[which] for c in "xyz"])
                d = float(np.atleast_1d(ds["d"].values)[0])
                return X, p["D_over_d"] * d, d, p
    return None


def _draw_arch(ax, arch):
    if arch is None:
        ax.text2D(0.5, 0.5, "no clog", transform=ax.transAxes, ha="center")
        return
    X, D, d, p = arch
    y0 = X[:, 1].min() - d
    u, v = np.mgrid[0:2 * np.pi:18j, 0:np.pi:10j]
    for c in X:
        ax.plot_surface((c[0] - 0.5 * D + 0.5 * d * np.cos(u) * np.sin(v)) / d,
                        (c[2] + 0.5 * d * np.sin(u) * np.sin(v)) / d,
                        (c[1] - y0 + 0.5 * d * np.cos(v)) / d, color="tab:orange",
                        linewidth=0, shade=True)
    t = np.linspace(0, 2 * np.pi, 60)
    for h in (0.0, (X[:, 1].max() - y0 + d) / d):
        ax.plot(0.5 * D / d * np.cos(t), 0.5 * D / d * np.sin(t), h, color="0.5", lw=0.6)
    for a in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        ax.plot([0.5 * D / d * np.cos(a)] * 2, [0.5 * D / d * np.sin(a)] * 2,
                [0.0, (X[:, 1].max() - y0 + d) / d], color="0.8", lw=0.4)
    lim = 0.5 * D / d
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(0, 2 * lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])
    ax.set_title(f"(f) an arch of {len(X)} spheres, $D/d = {p['D_over_d']:g}$, "
                 f"$\\mu = {p['mu']:g}$", fontsize=6)


def plot(result: dict, sweeps: dict, out):
    """``result``: report.analyse; ``sweeps``: the sweep datasets by name. The files written."""
    from pipeclog.figures import style

    fig, ax = style.figure(style.PAGE, 5.4, ncols=3, nrows=2)
    fig.subplots_adjust(wspace=0.45, hspace=0.5)
    groups = result["groups"]
    color = dict(zip([g["mu"] for g in groups], style.colors(len(groups), "viridis"),
                     strict=True))
    counts = []
    for k, g in enumerate(groups):
        pts = g["points"]
        x = np.array([p["D_over_d"] for p in pts])
        c = color[g["mu"]]
        mk = style.MARKERS[k]
        J = np.array([p["J"] for p in pts])
        lo = np.array([p["J_low"] for p in pts])
        hi = np.array([p["J_high"] for p in pts])
        ok = np.isfinite(J)
        ax[0, 0].errorbar(x[ok], J[ok], yerr=[np.maximum(J - lo, 0)[ok],
                                              np.maximum(hi - J, 0)[ok]],
                          color=c, marker=mk, ms=3, lw=0.8, label=f"$\\mu = {g['mu']:g}$")
        Ja = np.array([p["J_all"] for p in pts])
        differ = ~ok | (np.abs(np.nan_to_num(J) - Ja) > 1e-12)
        ax[0, 0].plot(x[differ], Ja[differ], ls="none", marker=mk, ms=4, mfc="white", color=c)
        counts += [p["decided"] for p in pts if p["decided"]]
        ax[0, 1].errorbar(x, [p["phi_b"] for p in pts], yerr=[1.96 * p["phi_b_se"] for p in pts],
                          color=c, marker=mk, ms=3, lw=0.8, label=f"$\\mu = {g['mu']:g}$")
        ax[0, 2].plot(x, [p["ordered_share"] for p in pts], color=c, marker=mk, ms=3, lw=0.8,
                      label=f"$\\mu = {g['mu']:g}$")
        sizes = {}
        for p in pts:
            for s, n in p["arch_sizes"].items():
                sizes[int(s)] = sizes.get(int(s), 0) + n
        total = sum(sizes.values())
        if total:
            ks = np.array(sorted(sizes))
            w = 0.8 / len(groups)
            ax[1, 0].bar(ks + (k - 0.5 * (len(groups) - 1)) * w,
                         [sizes[s] / total for s in ks], width=w, color=c,
                         label=f"$\\mu = {g['mu']:g}$ ({total} clogs)")
        sel = [p for p in pts if p["decided"] >= analysis.MIN_DECIDED]
        ax[1, 1].plot([p["J"] for p in sel], [p["force_width"] for p in sel], ls="none",
                      marker=mk, ms=3, color=c, label=f"$\\mu = {g['mu']:g}$")
    for a in ax[0]:
        for x0 in LOPEZ:
            a.axvline(x0, color="0.8", lw=0.5, ls=":")
        a.set_xlabel("$D/d$")
    N = groups[0]["points"][0]["N"]
    ax[0, 0].set_ylabel(style.LABEL["J"])
    ax[0, 0].set_ylim(-0.03, 1.03)
    ax[0, 0].set_title(f"(a) spheres, $N = {N}$")
    ax[0, 1].set_ylabel(r"packing fraction $\phi_b$ (volume)")
    ax[0, 1].set_title("(b) the bed")
    ax[0, 2].set_ylabel(f"share of ordered beds (order$_S \\geq {analysis.ORDERED:g}$)")
    ax[0, 2].set_ylim(-0.03, 1.03)
    ax[0, 2].set_title("(c) order of the packing")
    style.legend(ax[0, 2], fontsize=5, loc="upper right")  # one legend: the frictions
    ax[1, 0].set_xlabel("spheres in the clogging arch")
    ax[1, 0].set_ylabel("share of the clogs")
    ax[1, 0].set_title("(d) arch sizes")
    ax[1, 0].set_ylim(0, 1.0)  # room for the legend above the bars
    style.legend(ax[1, 0], fontsize=5)
    claim = next(c for c in result["claims"]
                 if c["id"] == "spheres_forces_broader_where_J_higher")
    rho, pval = claim["measured"]["rho"], claim["measured"]["p"]
    ax[1, 1].set_xlabel(style.LABEL["J"])
    ax[1, 1].set_ylabel("force width (CV of $f_n$ in the bed)")
    ax[1, 1].set_title(f"(e) Spearman $\\rho = {rho:+.2f}$, $p = {pval:.2g}$"
                       if np.isfinite(rho) else "(e)")
    ax[1, 2].remove()
    a3 = fig.add_subplot(2, 3, 6, projection="3d")
    _draw_arch(a3, _arch(sweeps, result))
    style.caption(fig, "(a) Wilson 95% intervals over the healthy trials (open: every decided "
                  "trial, where it differs), (b) 95% intervals of the mean", counts,
                  extra="Dotted: D/d = 2, 2.21, 2.43, 3 (López et al.).")
    return style.save(fig, out)
