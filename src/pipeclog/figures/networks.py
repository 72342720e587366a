"""Disk arrangements and normal-force networks from probe datasets (probes.py).

Figures 3(b), 3(c) and S3 of Zhou et al., and clog_movie.gif. A frame draws the pipe walls
(x = 0 and x = D), the disks still in the pipe and a line per force-carrying contact whose
width is proportional to its normal force (one scale per figure, given in the panel): between
the centres for a disk pair, from the centre to the contact point for a wall or the plate.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle

from pipeclog.figures import style
from pipeclog.figures.style import LABEL
from pipeclog.model.observables import FORCE_EPS, disk_weight, find_arch
from pipeclog.model.probes import frame_contacts
from pipeclog.model.settings import G_STANDARD, STEEL_DENSITY

LW_MAX = 2.5  # pt, line width of the largest normal force of a figure
LW_MIN = 0.2  # pt, the thinnest line drawn (so weak contacts stay visible)
DISK_FACE = "0.88"
ARCH_WALL = "tab:red"  # the arch's wall disks (red particles of Fig. 3(c))
ARCH_MID = "tab:orange"


def _radius(ds):
    return 0.5 * float(ds["d"].values)


def _G(ds):
    return disk_weight(float(ds["d"].values), STEEL_DENSITY, G_STANDARD)


def frame_state(ds, f):
    x = np.asarray(ds["frame_x"].values[f], float)
    y = np.asarray(ds["frame_y"].values[f], float)
    alive = np.asarray(ds["frame_alive"].values[f]) > 0
    return x, y, alive, frame_contacts(ds, f)


def force_segments(x, y, alive, c, R, G):
    """Segments (m) and normal forces of the force-carrying contacts among alive disks."""
    segs, fns = [], []
    for i, j, nx, ny, fn, _ in c:
        i, j = int(i), int(j)
        if fn <= FORCE_EPS * G or not alive[i] or (j >= 0 and not alive[j]):
            continue
        if j >= 0:
            segs.append([(x[i], y[i]), (x[j], y[j])])
        else:  # to the contact point on the wall or plate: centre - R n
            segs.append([(x[i], y[i]), (x[i] - R * nx, y[i] - R * ny)])
        fns.append(fn)
    return segs, np.array(fns)


def draw_frame(ax, ds, f, fn_ref, colors_of=None, mm=True):
    """Walls, disks and force lines of frame f; ``fn_ref`` the force drawn LW_MAX wide."""
    s = 1e3 if mm else 1.0
    p = int(ds["frame_panel"].values[f])
    D = float(ds["probe_D"].values[p])
    H = float(ds["probe_H"].values[p])
    R = _radius(ds)
    x, y, alive, c = frame_state(ds, f)
    ax.plot([0, 0], [0, H * s], color="k", lw=0.8)
    ax.plot([D * s, D * s], [0, H * s], color="k", lw=0.8)
    faces = [colors_of.get(i, DISK_FACE) if colors_of else DISK_FACE for i in range(len(x))]
    patches = [Circle((x[i] * s, y[i] * s), R * s) for i in np.flatnonzero(alive)]
    pc = PatchCollection(
        patches, facecolor=[faces[i] for i in np.flatnonzero(alive)], edgecolor="0.45", lw=0.25
    )
    ax.add_collection(pc)
    segs, fns = force_segments(x, y, alive, c, R, _G(ds))
    if len(segs):
        lc = LineCollection(
            np.asarray(segs) * s,
            linewidths=np.maximum(LW_MAX * fns / fn_ref, LW_MIN),
            colors="k",
            capstyle="round",
        )
        ax.add_collection(lc)
    ax.set_aspect("equal")
    return D, H


def _fn_ref(ds):
    fn = np.asarray(ds["frame_contact_fn"].values, float)
    return float(fn.max()) if len(fn) and fn.max() > 0 else 1.0


def _time_label(ds, f):
    """Short column title: the time in s, or 'end' and the end time for the final state."""
    t = float(ds["frame_time"].values[f])
    if int(ds["frame_final"].values[f]):
        return f"end\n{t:.3g}"
    return f"{t:.4g}"


def _panel_label(ds, p):
    x = float(ds["probe_D_over_d"].values[p])
    out = ("flowed", "clogged", "undecided")[int(ds["probe_outcome"].values[p])]
    match = int(ds["probe_match"].values[p])
    note = "" if match == 2 else (" *" if match == 1 else " (no match)")
    return f"$D/d={x:g}$\ntrial {int(ds['probe_trial'].values[p])}, {out}{note}"


def column_top(ds):
    """Height (m) one diameter above the highest disk any frame shows in the pipe."""
    y = np.asarray(ds["frame_y"].values, float)
    alive = np.asarray(ds["frame_alive"].values) > 0
    top = y[alive].max() if alive.any() else float(np.max(ds["probe_H"].values))
    return float(top + 3 * _radius(ds))


def plot_networks(ds, out):
    """Every frame of a probe side by side, grouped by panel (Figs. 3(b), S3): one length
    scale for all, the figure as tall as the highest column needs."""
    F = ds.sizes.get("frame", 0)
    if F == 0:
        fig, ax = style.figure()
        style.note(ax[0, 0], "empty probe: no frames")
        ax[0, 0].axis("off")
        return style.save(fig, out)
    panels = np.asarray(ds["frame_panel"].values)
    R = _radius(ds)
    D = np.asarray(ds["probe_D"].values)[panels]
    ratios = D + 0.6 * R
    bottom, top = -4 * R, column_top(ds)
    left, right = 0.07, 0.995  # fractions of the figure width
    pad_top, pad_bottom = 0.5, 0.3  # in, for the titles and the panel labels
    scale = style.PAGE * (right - left) / ratios.sum()  # in per m of data
    height = float(np.clip(scale * (top - bottom), 1.0, 9.0)) + pad_top + pad_bottom
    low, high = pad_bottom / height, 1.0 - pad_top / height
    fig, axs = style.figure(
        style.PAGE,
        height,
        ncols=F,
        sharey=True,
        gridspec_kw={"width_ratios": list(ratios), "wspace": 0.0},
    )
    fig.subplots_adjust(left=left, right=right, bottom=low, top=high)
    ref = _fn_ref(ds)
    for f in range(F):
        ax = axs[0, f]
        draw_frame(ax, ds, f, ref)
        ax.set_xlim(-0.3 * R * 1e3, (D[f] + 0.3 * R) * 1e3)
        ax.set_ylim(bottom * 1e3, top * 1e3)
        ax.set_title(_time_label(ds, f), fontsize=5)
        ax.set_xticks([])
        for side in ("top", "right", "bottom"):
            ax.spines[side].set_visible(False)
        first = f == 0 or panels[f] != panels[f - 1]
        if not first:
            ax.spines["left"].set_visible(False)
            ax.tick_params(left=False)
        else:
            ax.text(
                0.0,
                -0.01,
                _panel_label(ds, int(panels[f])),
                transform=ax.transAxes,
                ha="left",
                va="top",
                fontsize=5.5,
            )
    axs[0, 0].set_ylabel(LABEL["y_mm"])
    mu = float(ds["probe_mu"].values[0])
    fig.suptitle(
        rf"$\mu = {mu:g}$, $N = {int(ds['N'].values)}$; column titles: $t$ (s) "
        rf"after the plate's removal; line width $\propto f_n$ ({LW_MAX:g} pt = "
        rf"{ref:.3g} N m$^{{-1}}$)",
        fontsize=6.5,
        y=1.0 - 0.05 / height,
        va="top",
    )
    if (np.asarray(ds["probe_match"].values) == 1).any():
        fig.text(
            0.5,
            -0.02,
            "* no trial in the search window clogged as late as the paper's "
            "last time; the first clog is shown",
            ha="center",
            fontsize=5,
        )
    return style.save(fig, out)


def plot_fig3b(ds_probe, out):
    """Normal forces and arrangements at D/d = 2.0, 2.4, 2.6, 2.8 (mu = 0.4)."""
    return plot_networks(ds_probe, out)


def plot_figS3(ds_probe, out):
    """Normal forces during clog formation at mu = 0.75 for D/d = 2.0, 2.4, 2.6, 2.8."""
    return plot_networks(ds_probe, out)


def final_arches(ds):
    """(frame, arch) of every clogged panel's final frame whose contacts span the pipe."""
    out = []
    for f in range(ds.sizes.get("frame", 0)):
        p = int(ds["frame_panel"].values[f])
        if not int(ds["frame_final"].values[f]) or int(ds["probe_outcome"].values[p]) != 1:
            continue
        x, y, alive, c = frame_state(ds, f)
        arch = find_arch(x, y, alive, c, _G(ds))
        if arch is not None:
            out.append((f, arch))
    return out


def plot_fig3c(ds_probe, out):
    """The lowest arch of each clogged final state of the Fig. 3(b) probe, close up: wall
    disks red, inner arch disks orange, the lines that define theta dashed."""
    found = final_arches(ds_probe)
    n = max(len(found), 1)
    fig, axs = style.figure(min(style.PAGE, 1.7 * n + 0.3), 2.4, ncols=n)
    if not found:
        style.note(axs[0, 0], "no clogged final state with a spanning arch")
        axs[0, 0].axis("off")
        return style.save(fig, out)
    d_mm = float(ds_probe["d"].values) * 1e3
    for ax, (f, arch) in zip(axs[0], found, strict=True):
        x, y, *_ = frame_state(ds_probe, f)
        disks = arch["disks"]
        colors_of = {i: ARCH_MID for i in disks}
        colors_of[disks[0]] = colors_of[disks[-1]] = ARCH_WALL
        D, _ = draw_frame(ax, ds_probe, f, _fn_ref(ds_probe), colors_of)
        xs, ys = x[disks] * 1e3, y[disks] * 1e3
        for a, b in ((0, 1), (-1, -2)):
            ax.plot([xs[a], xs[b]], [ys[a], ys[b]], color="C0", ls="--", lw=0.7)
            ax.plot(
                [xs[a], xs[a] + (d_mm if a == 0 else -d_mm)],
                [ys[a], ys[a]],
                color="C0",
                ls=":",
                lw=0.7,
            )
        thl = np.degrees(np.arctan2(ys[1] - ys[0], abs(xs[1] - xs[0])))
        thr = np.degrees(np.arctan2(ys[-2] - ys[-1], abs(xs[-2] - xs[-1])))
        y0 = ys.min()
        ax.set_xlim(-0.5, D * 1e3 + 0.5)
        ax.set_ylim(y0 - 1.2 * d_mm, y0 + 2.8 * d_mm)
        p = int(ds_probe["frame_panel"].values[f])
        ax.set_title(
            rf"$D/d={float(ds_probe['probe_D_over_d'].values[p]):g}$: "
            f"{len(disks)}-disk arch\n"
            rf"$\theta_L={thl:.1f}^\circ$, $\theta_R={thr:.1f}^\circ$",
            fontsize=6.5,
        )
        ax.set_xlabel(LABEL["x_mm"])
    axs[0, 0].set_ylabel(LABEL["y_mm"])
    return style.save(fig, out)


def plot_clog_movie(ds_probe, out, fps=12):
    """Animated GIF of the movie probe: every frame until the clog, then the final state."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    F = ds_probe.sizes.get("frame", 0)
    paths = style.outputs(out)
    D = float(ds_probe["probe_D"].values[0]) if F else 0.025
    H = column_top(ds_probe) if F else 0.1
    R = _radius(ds_probe)
    width = 1.8
    height = float(np.clip(0.75 * width * (H + 4 * R) / (D + 2 * R), 2.5, 6.0))
    fig, axs = style.figure(width, height)
    ax = axs[0, 0]
    ref = _fn_ref(ds_probe) if F else 1.0

    def draw(f):
        ax.clear()
        if F == 0:
            style.note(ax, "empty probe")
            return
        draw_frame(ax, ds_probe, f, ref)
        ax.set_xlim(-R * 1e3, (D + R) * 1e3)
        ax.set_ylim(-4 * R * 1e3, H * 1e3)
        ax.set_xlabel(LABEL["x_mm"])
        ax.set_ylabel(LABEL["y_mm"])
        t = float(ds_probe["frame_time"].values[f])
        fin = " (final)" if int(ds_probe["frame_final"].values[f]) else ""
        ax.set_title(f"t = {t:.3f} s{fin}", fontsize=7)

    n = max(F, 1)
    frames = list(range(n)) + ([n - 1] * fps if F else [])  # hold the final state 1 s
    anim = FuncAnimation(fig, draw, frames=frames, interval=1000 / fps)
    for p in paths:
        p.parent.mkdir(parents=True, exist_ok=True)
        anim.save(p, writer=PillowWriter(fps=fps), dpi=110)
    style.plt.close(fig)
    return paths
