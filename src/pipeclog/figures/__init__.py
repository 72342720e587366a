"""Every simulated figure of Zhou et al. (and a movie), one small plotting function each.

``FIGURES`` maps a figure id (its file name) to the plotting function (``module:function``,
imported only when the figure is drawn, so reading the registry needs no matplotlib), the
datasets it reads, in the order of the function's arguments (``sweeps/<sweep>`` for
``results/<name>/sweeps/<sweep>.nc``, ``probes/<probe>`` for
``results/<name>/probes/<probe>.nc``), and
its file formats. Every function has the form ``plot_<id>(dataset, ..., out)`` with ``out``
one path or several (one per format); it reads datasets only and never simulates.
Captions (for the Snakemake report) are the files ``captions/<id>.rst`` next to this module.

``SWEEP_FIGURE`` (id ``sweep``) is the J(D/d) figure every sweep of a config gets, whatever
its name (``results/<name>/figures/sweep_<sweep>.png``).

Draw one figure: ``pipeclog figure fig2a --inputs results/paper/sweeps/n_scan.nc
--out figures/fig2a.png figures/fig2a.pdf``, or from Python ``render("fig2a", [...], [...])``.
"""

from __future__ import annotations

import dataclasses
import importlib
from importlib import resources
from pathlib import Path


@dataclasses.dataclass(frozen=True)
class Figure:
    id: str
    function: str  # "module:function" within pipeclog.figures
    inputs: tuple[str, ...]
    formats: tuple[str, ...] = ("png", "pdf")
    study: str = ""  # a study beyond the paper: the config that makes it (not reported missing)

    @property
    def plot(self):
        module, name = self.function.split(":")
        return getattr(importlib.import_module(f"{__name__}.{module}"), name)


def _f(fid, module, *inputs, formats=("png", "pdf")):
    return Figure(fid, f"{module}:plot_{fid}", tuple(inputs), formats)


_D10, _D12 = "sweeps/n40_d10", "sweeps/n40_d12"
_N, _MU = "sweeps/n_scan", "sweeps/mu_scan"
FIGURES = {
    f.id: f
    for f in (
        _f("fig1e", "probability", _D10, _D12),
        _f("fig1f", "probability", _D10, _D12),
        _f("fig2a", "probability", _N),
        _f("fig2b", "probability", _MU),
        _f("fig2c", "probability", _MU),
        _f("fig3b", "networks", "probes/fig3b"),
        _f("fig3c", "networks", "probes/fig3b"),
        _f("fig4b", "arches", _D10),
        _f("fig4c", "arches", _D10),
        _f("fig5a", "arches", _MU),
        _f("fig5b", "arches", _D10),
        _f("figS1a", "probability", _MU),
        _f("figS1b", "probability", _MU),
        _f("figS1c", "probability", _MU),
        _f("figS2", "probability", _MU),
        _f("figS3", "networks", "probes/figS3"),
        _f("figS4a", "arches", _MU),
        _f("figS4b", "arches", _MU),
        _f("figS5a", "arches", _D10),
        _f("figS5b", "arches", _MU),
        _f("figS6a", "arches", _D10),
        _f("figS6b", "arches", _MU),
        _f("clog_movie", "networks", "probes/movie", formats=("gif",)),
        Figure("contact_model", "contact:plot_contact_model",
               tuple(f"sweeps/{s}" for s in ("rigid_warm", "rigid_cold", "soft_k1e7",
                                             "soft_k3e7", "soft_k1e8", "soft_k1e9")),
               study="config/contact_model.yaml"),
        Figure("polydisperse", "beyond:plot_polydisperse",
               ("sweeps/wide_mono", "sweeps/wide_poly10", "sweeps/wide_poly20"),
               study="config/polydisperse.yaml"),
    )
}

# the figure every sweep gets (J vs D/d per (mu, N), figures/sweep.py), not tied to a sweep name
SWEEP_FIGURE = Figure("sweep", "sweep:plot_sweep", ("sweeps/<sweep>",), ("png",))

# observable groups each sweep must record for its figures (the rest of J sweeps stay light)
NEEDS = {
    "n_scan": ("core",),
    "n40_d12": ("core",),
    "n40_d10": ("core", "arch", "bulk"),
    "mu_scan": ("core", "arch", "bulk"),
    "wide_mono": ("core", "arch"),
    "wide_poly10": ("core", "arch"),
    "wide_poly20": ("core", "arch"),
}


def sweeps_of(fid: str) -> list[str]:
    return [n.split("/", 1)[1] for n in FIGURES[fid].inputs if n.startswith("sweeps/")]


def configured(config: dict) -> list[str]:
    """Ids of the figures whose sweeps the config defines (all of them for the shipped
    configs); the snapshot figures, which read probes, for a config with one of the paper's
    sweeps or a ``probes`` block. A sweep a figure reads that lacks an observable group the
    figure needs is a config error, raised here before any job runs."""
    sweeps = config.get("sweeps", {})
    for name, groups in NEEDS.items():
        if name in sweeps:
            have = set(sweeps[name].get("observables", ["core"])) | {"core"}
            lack = [g for g in groups if g not in have]
            if lack:
                raise ValueError(
                    f"sweeps.{name}.observables={sorted(have)}: the figures need "
                    f"{list(groups)} (add {lack})"
                )
    return [fid for fid in FIGURES if _drawn(fid, config)]


# the paper's sweeps: a config with any of them draws the snapshot figures (Figs. 3, S3, the
# movie: their probes need no sweep) too; a config of other sweeps only, none of them
PAPER_SWEEPS = ("n_scan", "mu_scan", "n40_d10", "n40_d12")


def sweeps_read(config: dict) -> set[str]:
    """The sweeps of ``config`` that its configured figures read."""
    return {s for fid in configured(config) for s in sweeps_of(fid)} & set(config.get("sweeps", {}))


def _drawn(fid: str, config: dict) -> bool:
    sweeps = config.get("sweeps", {})
    needs = sweeps_of(fid)
    if needs:
        return all(s in sweeps for s in needs)
    return "probes" in config or any(s in sweeps for s in PAPER_SWEEPS)


def left_out(config: dict) -> dict[str, list[str]]:
    """The paper figures (not the studies beyond it) this config cannot draw, each with the
    sweeps it lacks (the workflow reports them: a figure is never dropped silently)."""
    sweeps = config.get("sweeps", {})
    return {
        fid: [s for s in sweeps_of(fid) if s not in sweeps]
        for fid in FIGURES
        if not FIGURES[fid].study and not all(s in sweeps for s in sweeps_of(fid))
    }


def input_paths(fid: str, results: str = "results") -> list[str]:
    return [f"{results}/{name}.nc" for name in FIGURES[fid].inputs]


def output_paths(fid: str, figures: str = "figures") -> list[str]:
    return [f"{figures}/{fid}.{ext}" for ext in FIGURES[fid].formats]


def all_outputs(figures: str = "figures", ids=None) -> list[str]:
    return [p for fid in (FIGURES if ids is None else ids) for p in output_paths(fid, figures)]


def caption_path(fid: str) -> Path:
    return Path(str(resources.files(__name__).joinpath("captions", f"{fid}.rst")))


def caption(fid: str) -> str:
    return caption_path(fid).read_text()


def render(fid: str, inputs, out):
    """Open the input datasets and draw figure ``fid`` to ``out`` (paths)."""
    from pipeclog.data import io

    known = {**FIGURES, SWEEP_FIGURE.id: SWEEP_FIGURE}
    if fid not in known:
        raise ValueError(f"figure {fid!r}: allowed {sorted(known)}")
    fig = known[fid]
    if len(inputs) != len(fig.inputs):
        raise ValueError(
            f"figure {fid}: {len(inputs)} inputs given, it reads "
            f"{len(fig.inputs)} ({', '.join(fig.inputs)})"
        )
    datasets = [io.open_dataset(p) for p in inputs]
    return fig.plot(*datasets, out)
