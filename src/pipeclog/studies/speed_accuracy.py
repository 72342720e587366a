"""The speed-accuracy page: figures/speed_accuracy.png and paper_checks/speed_accuracy.md.

Made from the knob screening's study dataset (convergence.stats.summarize) and, when the
config runs one, the power study's (power.stats.summarize), its errors without sampling
(pipeclog.studies.accuracy's rows) and its jobs paired against the paper preset
(``vs``): the power study then opens the page, (a) and (b) above the knob screening's
panel (c), its section above the knob screening's. Reads datasets only.
"""

from __future__ import annotations

import xarray as xr

from pipeclog.studies.convergence import figure as knob_figure
from pipeclog.studies.convergence import report as knob_report
from pipeclog.studies.power import figure as power_figure
from pipeclog.studies.power import report as power_report


def plot(ds: xr.Dataset, out, power_ds: xr.Dataset | None = None,
         accuracy: dict | None = None):
    """Cost against error in J, one labelled point per setting, Pareto front marked. With the
    power study and its errors without sampling: those two panels first, the knob screening
    below. Returns the files written (figures.style.save)."""
    from pipeclog.figures import style

    if power_ds is None:
        fig, axes = style.figure(style.PAGE, 4.6)
        knob_figure.knob_panel(ds, axes[0, 0])
        return style.save(fig, out)
    fig = style.plt.figure(figsize=(style.PAGE, 8.2))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 1.15], hspace=0.35, wspace=0.28)
    power_figure.plot_panels(power_ds, accuracy, [fig.add_subplot(grid[0, 0]),
                                                  fig.add_subplot(grid[0, 1])])
    knob_figure.knob_panel(ds, fig.add_subplot(grid[1, :]), "(c) knob screening")
    return style.save(fig, out)


def text(ds: xr.Dataset, power_ds: xr.Dataset | None = None, accuracy: dict | None = None,
         vs: xr.Dataset | None = None) -> str:
    """The page's markdown: the knob screening's report, opened by the power study's
    section (its headings one level down) when there is one."""
    out = knob_report.table(ds)
    if power_ds is None:
        return out
    head, _, rest = out.partition("\n\n")
    return (head + "\n\n" + power_report.section(power_ds, accuracy, vs)
            + "\n## Knob screening\n\n" + rest.replace("\n## ", "\n### "))
