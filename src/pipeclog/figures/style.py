"""The shared headless style of every figure: backend, sizes, colours, saving.

Importing this module selects matplotlib's Agg backend (no display needed). Figures are sized
for a journal column (3.4 in wide, one panel) or a page (7 in); fonts are 8 pt. Saving strips
the timestamps from PNG and PDF metadata so regenerating a figure from the same data gives
the same bytes.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMN = 3.4  # in, one journal column
PAGE = 7.0  # in, full page width
DPI = 200

RC = {
    "font.size": 8,
    "axes.labelsize": 8,
    "axes.titlesize": 8,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "errorbar.capsize": 1.5,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "savefig.dpi": DPI,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.03,
    "pdf.fonttype": 42,
    "svg.hashsalt": "pipeclog",
}
plt.rcParams.update(RC)

REF = dict(color="k", ls="--", lw=0.8)  # paper reference lines (Eq. 1, Eq. 8, D/d = 2.73)
MARKERS = "osD^v<>ph*"

# Axis labels: quantity (units)
LABEL = {
    "D_over_d": r"$D/d$",
    "mu": r"friction coefficient $\mu$",
    "J": r"clogging probability $J$",
    "phi_b": r"bulk packing fraction $\phi_b$",
    "h_p_i": r"initial bed height $h_{p,i}$ (mm)",
    "h_p_f": r"final bed height $h_{p,f}$ (mm)",
    "P_free": r"free-flowing fraction $P_{t_f>2\sqrt{2d/g}}$",
    "theta": r"arch angle $\theta$ (deg)",
    "theta_mean": r"mean arch angle $\bar\theta$ (deg)",
    "pdf_theta": r"PDF of $\theta$ (deg$^{-1}$)",
    "N_f": r"contacts per disk in the bulk $N_f$",
    "fn": r"normal force $f_n$ (N m$^{-1}$)",
    "ft": r"tangential force $f_t$ (N m$^{-1}$)",
    "mobilized": r"mobilized friction $f_t/(\mu f_n)$",
    "pdf_mobilized": r"PDF of $f_t/(\mu f_n)$",
    "fn_norm": r"$f_n/\langle f_n\rangle$",
    "pdf_fn_norm": r"PDF of $f_n/\langle f_n\rangle$",
    "x_mm": r"$x$ (mm)",
    "y_mm": r"$y$ (mm)",
}


def colors(n: int, cmap: str = "viridis"):
    """n distinguishable colours: along a perceptual colour map (end trimmed for contrast)
    for up to four curves; for more, matplotlib's ten-colour qualitative cycle, whose
    neighbours differ in hue (eight samples of one colour map are hard to tell apart)."""
    if n > 4:
        cycle = plt.get_cmap("tab10").colors
        return [cycle[k % len(cycle)] for k in range(n)]
    cm = plt.get_cmap(cmap)
    return [cm(v) for v in np.linspace(0.0, 0.85, n)]


def figure(width: float = COLUMN, height: float = 2.5, ncols: int = 1, nrows: int = 1, **kw):
    fig, ax = plt.subplots(nrows, ncols, figsize=(width, height), squeeze=False, **kw)
    return fig, ax


def note(ax, text: str, loc: str = "center"):
    """Write a message in a panel (e.g. 'n = 0 clogs' when the data cannot fill it)."""
    pos = {
        "center": (0.5, 0.5, "center", "center"),
        "upper": (0.5, 0.93, "center", "top"),
        "lower right": (0.97, 0.04, "right", "bottom"),
        "upper left": (0.03, 0.95, "left", "top"),
    }[loc]
    ax.text(
        pos[0], pos[1], text, transform=ax.transAxes, ha=pos[2], va=pos[3], fontsize=7, color="0.3"
    )


def outputs(out) -> list[Path]:
    """``out``: one path or a sequence of paths (e.g. the .png and the .pdf)."""
    if isinstance(out, str | Path):
        return [Path(out)]
    return [Path(p) for p in out]


def save(fig, out) -> list[Path]:
    """Save to every path of ``out`` (format from the suffix) without timestamps; close."""
    paths = outputs(out)
    _place_footnotes(fig)
    for p in paths:
        p.parent.mkdir(parents=True, exist_ok=True)
        fmt = p.suffix.lstrip(".").lower()
        meta = {
            "pdf": {"CreationDate": None, "ModDate": None, "Producer": None},
            "png": {"Software": None},
            "svg": {"Date": None},
        }.get(fmt)
        fig.savefig(p, format=fmt, metadata=meta)
    plt.close(fig)
    return paths


def params(**values) -> str:
    """A panel title from point parameters, skipping the absent ones: '$N = 40$, $\\mu = 0.4$'."""
    sym = {"N": "N", "mu": r"\mu", "D_over_d": "D/d", "d": "d"}
    return ", ".join(rf"${sym.get(k, k)} = {v:g}$" for k, v in values.items() if v is not None)


def legend(ax, **kw):
    """A legend if the panel has labelled artists (an empty panel gets none)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kw)


def legend_outside(ax, **kw):
    """The legend to the right of the panel, off the data (the saved figure widens)."""
    legend(ax, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)


def legend_below(ax, **kw):
    """The legend under the panel's x label, off the data (for a panel the data fill)."""
    legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.2), borderaxespad=0.0, **kw)


def count_range(counts) -> str:
    """'500' when every point holds 500, '256 to 1,000' otherwise; '0' for none."""
    counts = [int(c) for c in counts]
    if not counts:
        return "0"
    lo, hi = min(counts), max(counts)
    return f"{lo:,}" if lo == hi else f"{lo:,} to {hi:,}"


def caption(fig, bars: str, counts, what: str = "decided trials", extra: str = ""):
    """A line under the figure saying what its error bars are and how many samples a point
    holds (``counts``: one number a plotted point), so that the image carries it."""
    text = f"Error bars: {bars}; {count_range(counts)} {what} a point."
    footnote(fig, text + (" " + extra if extra else ""))


def footnote(fig, text: str):
    """A line of small grey text under everything the figure holds (placed when saved)."""
    fig._pipeclog_footnotes = [*getattr(fig, "_pipeclog_footnotes", []), text]


def _place_footnotes(fig):
    notes = getattr(fig, "_pipeclog_footnotes", [])
    if not notes:
        return
    box = fig.get_tightbbox(fig.canvas.get_renderer())  # inches
    w, h = fig.get_size_inches()
    fig.text(box.x0 / w, (box.y0 - 0.04) / h, "\n".join(notes), ha="left", va="top",
             fontsize=5.5, color="0.3")


def plain_log_ticks(ax):
    """A log x axis over a narrow range: major labels only (the minor ones overprint)."""
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())


# offsets (points) tried around a marker, nearest first
_LABEL_OFFSETS = [(dx * r, dy * r) for r in (1.0, 1.8, 2.8, 4.0)
                  for dx, dy in ((5, 3), (5, -9), (-5, 3), (-5, -9), (0, 8), (0, -14))]
# then farther, with a leader line: rings of growing radius (points), upward first (the free
# space of a cost-error plot is above its points), flattened because labels are wide
_FAR_OFFSETS = [(round(r * np.cos(np.radians(a)), 1), round(0.7 * r * np.sin(np.radians(a)), 1))
                for r in (30, 42, 56, 72, 90, 110, 135, 165)
                for a in (90, 70, 110, 50, 130, 30, 150, 10, 170, -10, -170, -30, -150, -90)]


def _text_box(t, renderer):
    """The box of an annotation's text alone (an Annotation's own extent covers its leader
    line, which ends on the point it labels)."""
    from matplotlib.text import Text

    t.update_positions(renderer)  # what Annotation.get_window_extent does first
    return Text.get_window_extent(t, renderer)


def place_labels(ax, xs, ys, texts, fontsize=5.5, bars=None, marker=3.0):
    """Label the points (xs[i], ys[i]) so no two labels overlap, nor a label the markers
    (squares of half-side ``marker`` points around every point), the error bars ``bars``
    (x, low, high) or the legend (draw it first): each takes the nearest offset (of a fixed
    list, in order) whose box meets none of those and stays inside the axes; the points are
    labelled from left to right. A point with no free place near it takes the nearest free
    place farther off (rings of growing radius, upward first) with a leader line; one with
    none at all, the offset meeting the fewest. Deterministic (no randomness)."""
    from matplotlib.transforms import Bbox

    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    px = fig.dpi / 72.0  # display pixels per point
    placed = []
    for x, y in zip(xs, ys, strict=True):
        if np.isfinite(x) and np.isfinite(y):
            cx, cy = ax.transData.transform((x, y))
            h = marker * px
            placed.append(Bbox([[cx - h, cy - h], [cx + h, cy + h]]))
    for x, lo, hi in (bars or []):
        if np.isfinite(x) and np.isfinite(lo) and np.isfinite(hi):
            (cx, y0), (_, y1) = ax.transData.transform([(x, lo), (x, hi)])
            placed.append(Bbox([[cx - 0.8 * px, min(y0, y1)], [cx + 0.8 * px, max(y0, y1)]]))
    if ax.get_legend() is not None:
        placed.append(ax.get_legend().get_window_extent(renderer))
    leader = dict(arrowstyle="-", lw=0.3, color="0.5", shrinkA=1, shrinkB=2)
    for i in np.argsort(np.asarray(xs, float), kind="stable"):
        best = None
        for far, offsets in ((False, _LABEL_OFFSETS), (True, _FAR_OFFSETS)):
            for dx, dy in offsets:
                t = ax.annotate(texts[i], (xs[i], ys[i]), xytext=(dx, dy),
                                textcoords="offset points", fontsize=fontsize,
                                ha="left" if dx > 0 else ("right" if dx < 0 else "center"),
                                va="center" if far else "baseline",
                                arrowprops=leader if far else None)
                box = _text_box(t, renderer).expanded(1.05, 1.15)
                free = not any(box.overlaps(b) for b in placed) and (
                    inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0
                    and box.y1 <= inside.y1)
                if free:
                    best = (t, box)
                    break
                t.remove()
            if best is not None:
                break
        if best is None:  # no free place: the one inside the axes meeting the fewest labels
            scored = []
            for dx, dy in _LABEL_OFFSETS:
                t = ax.annotate(texts[i], (xs[i], ys[i]), xytext=(dx, dy),
                                textcoords="offset points", fontsize=fontsize,
                                ha="left" if dx >= 0 else "right")
                box = t.get_window_extent(renderer)
                out = not (inside.x0 <= box.x0 and box.x1 <= inside.x1
                           and inside.y0 <= box.y0 and box.y1 <= inside.y1)
                scored.append((100 * out + sum(box.overlaps(b) for b in placed), dx, dy))
                t.remove()
            _, dx, dy = min(scored)
            t = ax.annotate(texts[i], (xs[i], ys[i]), xytext=(dx, dy),
                            textcoords="offset points", fontsize=fontsize,
                            ha="left" if dx >= 0 else "right",
                            arrowprops=dict(arrowstyle="-", lw=0.3, color="0.5"))
            best = (t, _text_box(t, renderer))
        placed.append(best[1])
