"""Every figure renders from small synthetic datasets with the layout of the real ones.

Sweep datasets are built here with the aggregate's layout (pipeline.py, io.py): per-trial
variables over (D_over_d, mu, N, trial), J with its Wilson interval over (D_over_d, mu, N),
ragged arch and bulk contacts with count and ``<sample>_instance`` variables; written and read
back through io so integer variables arrive as the real files deliver them. Probe datasets
come from probes.assemble. Nothing may simulate while plotting.
"""

import json
import re

import numpy as np
import pytest
import xarray as xr

from pipeclog import figures
from pipeclog.data import io
from pipeclog.figures import data, theory
from pipeclog.model import probes
from pipeclog.stats.intervals import wilson

X = [2.0, 2.5, 2.6, 2.7, 2.8, 2.9]
MUS = {"n_scan": [0.4], "mu_scan": [0.25, 0.4, 0.75], "n40_d10": [0.4], "n40_d12": [0.4]}
NS = {"n_scan": [25, 40], "mu_scan": [50], "n40_d10": [40], "n40_d12": [40]}
# the contact-model study's sweeps (config/contact_model.yaml): the model in engine_settings
CONTACT = {"rigid_warm": {}, "rigid_cold": {"cold_start": True},
           "soft_k1e7": {"model": "soft", "stiffness": 1e7, "restitution": 0.1},
           "soft_k3e7": {"model": "soft", "stiffness": 3e7, "restitution": 0.1},
           "soft_k1e8": {"model": "soft", "stiffness": 1e8, "restitution": 0.1},
           "soft_k1e9": {"model": "soft", "stiffness": 1e9, "restitution": 0.1}}
for _name in CONTACT:
    MUS[_name], NS[_name] = [0.4, 0.6], [25]
# the wider-range study (beyond the paper): D/d outside 2 ... 3, arches of 2 to 6 disks
WIDE = {"wide_mono": 0.0, "wide_poly10": 0.1, "wide_poly20": 0.2}
for _name in WIDE:
    MUS[_name], NS[_name] = [0.4], [50]
XS = {name: [1.5, 2.0, 2.5, 3.0, 4.0, 5.0] for name in WIDE}
DS = {"n40_d12": 0.012}
T = 12
G = 6.0  # N/m, about the weight of a 10 mm steel disk


def make_sweep(name, clogs=True, seed=0):
    rng = np.random.default_rng(seed)
    x, mus, Ns = np.array(XS.get(name, X)), np.array(MUS[name]), np.array(NS[name])
    shape = (len(x), len(mus), len(Ns), T)
    xx = np.broadcast_to(x[:, None, None, None], shape)
    p = np.where(xx > 2.45, 0.7, 0.05) if clogs else np.zeros(shape)
    outcome = (rng.random(shape) < p).astype(np.int8)
    clog = outcome == 1
    nan = np.full(shape, np.nan)
    theta = np.arccos(np.clip(0.5 * xx - 0.5, -1, 1))  # Eq. 1 where it exists
    per = {
        "outcome": outcome,
        "healthy": np.ones(shape, np.int8),
        "h_p_i": 0.1 + 0.01 * rng.random(shape),
        "h_p_f": np.where(clog, 0.05, 0.0),
        "phi_b": 0.8 + 0.01 * rng.random(shape),
        "t_clog": np.where(clog, 0.1, np.nan),
        "arch_found": clog.astype(np.int8),
        "arch_size": np.where(clog, rng.integers(2, 7, shape) if name in WIDE else 3,
                              -1).astype(np.int32),
        "arch_y": np.where(clog, 0.03, nan),
        "theta_left": np.where(clog, theta + rng.normal(0, 0.03, shape), nan),
        "theta_right": np.where(clog, theta + rng.normal(0, 0.03, shape), nan),
        "t_f": np.where(clog, 0.2 * rng.random(shape), nan),
        "N_f_pp": np.where(clog, 2.0 + 0.1 * rng.random(shape), nan),
        "N_f_pw": np.where(clog, 0.6 + 0.1 * rng.random(shape), nan),
    }
    acount = np.where(clog, 4, 0).astype(np.int32)
    bcount = np.where(clog, 5, 0).astype(np.int32)
    ainst = np.repeat(np.arange(clog.size), acount.ravel())
    binst = np.repeat(np.arange(clog.size), bcount.ravel())
    n_a = len(ainst)
    kind = np.tile([1, 0, 0, 1], n_a // 4).astype(np.int8)
    th = np.arccos(np.clip(0.5 * xx.ravel()[ainst] - 0.5, -1, 1))
    fn = G * (2 + rng.random(n_a))
    mu_s = np.broadcast_to(mus[None, :, None, None], shape).ravel()[ainst]
    ft = np.minimum(theory.ft_from_angle(fn, th), 0.99 * mu_s * fn)
    ds = xr.Dataset(
        {k: (("D_over_d", "mu", "N", "trial"), v) for k, v in per.items()},
        coords={
            "d": DS.get(name, 0.01),
            "D_over_d": x,
            "mu": mus,
            "N": Ns.astype(np.int32),
            "trial": np.arange(T, dtype=np.int32),
        },
    )
    dims4 = ("D_over_d", "mu", "N", "trial")
    ds["arch_contact_count"] = (dims4, acount)
    ds["arch_fn"] = ("arch_contact", fn)
    ds["arch_ft"] = ("arch_contact", ft)
    ds["arch_kind"] = ("arch_contact", kind)
    ds["arch_angle"] = ("arch_contact", np.where(kind == 0, th, np.nan))
    ds["arch_contact_instance"] = ("arch_contact", ainst.astype(np.int64))
    ds["bulk_contact_count"] = (dims4, bcount)
    ds["bulk_fn"] = ("bulk_contact", G * rng.exponential(1.0, len(binst)))
    ds["bulk_contact_instance"] = ("bulk_contact", binst.astype(np.int64))
    k = clog.sum(-1)
    n = np.full(k.shape, T)
    lo, hi = wilson(k, n)
    dims3 = ("D_over_d", "mu", "N")
    ds["n_trials"] = (dims3, n.astype(np.int32))
    ds["n_clogged"] = (dims3, k.astype(np.int32))
    ds["n_flowed"] = (dims3, (n - k).astype(np.int32))
    ds["J"] = (dims3, k / n)
    ds["J_low"] = (dims3, lo)
    ds["J_high"] = (dims3, hi)
    return ds


def arch_frame(D, d, clogged):
    """Disks in a column; when clogged, a symmetric three-disk arch at the bottom."""
    R = d / 2
    th = float(theory.theta_eq1(D / d))
    x = np.array([R, D / 2, D - R, R, D - R])
    y = np.array([R, R + d * np.sin(th), R, 3 * R + d, 3 * R + d]) + 0.02
    c = np.array(
        [
            [0, -1, 1, 0, 3 * G, -1.5 * G],
            [0, 1, -np.cos(th), -np.sin(th), 2 * G, G],
            [1, 2, -np.cos(th), np.sin(th), 2 * G, -G],
            [2, -2, -1, 0, 3 * G, 1.5 * G],
            [3, -1, 1, 0, G, 0.0],
        ]
    )
    alive = np.ones(5, bool)
    if not clogged:
        y = y - 0.1
        alive[:3] = False
        c = c[4:]
    return dict(x=x, y=y, alive=alive, contacts=c)


def make_probe(name, clogs=True):
    d = 0.01
    mu, panels = probes.probe_panels(name, probes.probe_config({}))
    rows, frames = [], []
    for p, panel in enumerate(panels):
        D = panel["D_over_d"] * d
        clogged = clogs and panel["want"] == "clogged"
        times = panel["times"] if panel["times"] != "movie" else [0.0, 0.01, 0.02, "final"]
        for t in times:
            final = t == "final"
            fr = arch_frame(D, d, clogged or not final)
            frames.append(dict(fr, panel=p, time=0.3 if final else float(t), final=final))
        rows.append(
            dict(
                D_over_d=panel["D_over_d"],
                mu=mu,
                trial=p,
                outcome=int(clogged),
                match=2 if clogged else 0,
                t_clog=0.3 if clogged else np.nan,
                t_end=0.3,
                D=D,
                H=0.1,
            )
        )
    return probes.assemble(rows, frames, d=d, N=5)


@pytest.fixture(scope="module", params=[True, False], ids=["clogs", "no_clogs"])
def inputs(request, tmp_path_factory):
    root = tmp_path_factory.mktemp("clogs" if request.param else "noclogs")
    for name in MUS:
        ds = make_sweep(name, clogs=request.param)
        if name in CONTACT:
            ds.attrs["engine_settings"] = json.dumps(CONTACT[name])
        if WIDE.get(name):
            ds.attrs.update(dispersity=WIDE[name], size_distribution="uniform")
        io.write_dataset(ds, root / f"sweeps/{name}.nc")
    for name in probes.PROBES:
        io.write_dataset(
            make_probe(name, clogs=request.param), root / f"probes/{name}.nc", fill_integers=False
        )
    return root


@pytest.fixture
def no_simulation(monkeypatch):
    """Plotting must never simulate: any engine or protocol run fails the test."""
    from pipeclog import engine
    from pipeclog.model import protocol

    def refuse(*a, **k):
        raise AssertionError("a plotting function tried to simulate")

    for mod, name in (
        (protocol, "run_trials"),
        (protocol, "run_single"),
        (probes, "run_trials"),
        (probes, "run_single"),
        (engine, "run_trial"),
        (engine, "run_batch"),
    ):
        monkeypatch.setattr(mod, name, refuse)


@pytest.mark.parametrize("fid", sorted(figures.FIGURES))
def test_every_figure_renders(inputs, tmp_path, fid, no_simulation):
    paths = [inputs / p.removeprefix("results/") for p in figures.input_paths(fid)]
    outs = [tmp_path / p.removeprefix("figures/") for p in figures.output_paths(fid)]
    figures.render(fid, paths, outs)
    magic = {".png": b"\x89PNG", ".pdf": b"%PDF", ".gif": b"GIF8"}
    for p in outs:
        assert p.exists() and p.stat().st_size > 1000
        assert p.read_bytes()[:4] == magic[p.suffix]


def test_registry_covers_the_issue():
    wanted = {
        "fig1e",
        "fig1f",
        "fig2a",
        "fig2b",
        "fig2c",
        "fig3b",
        "fig3c",
        "fig4b",
        "fig4c",
        "fig5a",
        "fig5b",
        "figS1a",
        "figS1b",
        "figS1c",
        "figS2",
        "figS3",
        "figS4a",
        "figS4b",
        "figS5a",
        "figS5b",
        "figS6a",
        "figS6b",
        "clog_movie",
    }
    beyond = {"contact_model", "polydisperse"}  # the studies beyond the paper
    assert set(figures.FIGURES) == wanted | beyond
    assert all(figures.FIGURES[f].study for f in beyond)
    outs = figures.all_outputs()
    assert "figures/clog_movie.gif" in outs
    assert all(f"figures/{f}.{e}" in outs for f in wanted - {"clog_movie"} for e in ("png", "pdf"))
    assert figures.left_out({"sweeps": {}}).keys() == wanted - {"fig3b", "fig3c", "figS3",
                                                                "clog_movie"}
    for fid, fig in figures.FIGURES.items():
        assert callable(fig.plot) and fig.plot.__name__ == f"plot_{fid}"
        assert len(figures.caption(fid).strip()) > 40


def test_render_refuses_wrong_inputs(tmp_path):
    with pytest.raises(ValueError, match="reads 2"):
        figures.render("fig1e", [tmp_path / "a.nc"], [tmp_path / "x.png"])
    with pytest.raises(ValueError, match="allowed"):
        figures.render("fig9z", [], [])


def test_ragged_selection_follows_instances():
    ds = make_sweep("mu_scan")
    fn, inst = data.ragged(ds, "arch_fn", D_over_d=2.7, mu=0.75, N=50)
    shape = ds["arch_contact_count"].shape
    ix = np.unravel_index(inst, shape)
    assert np.all(ix[0] == X.index(2.7)) and np.all(ix[1] == 2)
    expect = int(ds["arch_contact_count"].sel(D_over_d=2.7, mu=0.75, N=50).sum())
    assert len(fn) == expect
    # without the instance variable the same samples come from the counts (C order)
    alt, inst2 = data.ragged(
        ds.drop_vars("arch_contact_instance"), "arch_fn", D_over_d=2.7, mu=0.75, N=50
    )
    np.testing.assert_array_equal(alt, fn)
    np.testing.assert_array_equal(inst2, inst)


def test_fraction_curve_counts_only_clogs():
    ds = make_sweep("mu_scan")
    tau = data.free_flow_threshold(ds)
    # the synthetic sweep's disks are 1 cm at g = 9.81 m/s^2: 0.0903047 s (test below)
    assert tau == pytest.approx(0.0903047, rel=1e-6)
    x, P, lo, hi, n = data.fraction_curve(ds, "t_f", lambda t: t > tau, mu=0.4, N=50)
    for xi, Pi, ni in zip(x, P, n, strict=True):
        sub = ds.sel(D_over_d=xi, mu=0.4, N=50)
        clog = sub.outcome.values == 1
        assert ni == clog.sum()
        assert Pi == pytest.approx(np.mean(sub.t_f.values[clog] > tau))
    assert np.all((lo <= P) & (P <= hi))


def test_reference_curves():
    assert theory.theta_eq1(2.0) == pytest.approx(np.pi / 3)
    assert float(theory.D_over_d_eq8(0.4)) == pytest.approx(2.84 / 1.16)  # 2.45
    assert float(theory.D_over_d_eq8(0.9)) == 2.0
    th = theory.theta_eq1(theory.D_over_d_eq8(0.3))
    assert theory.mu_eq7(th) == pytest.approx(0.3)  # Eq. 7 + Eq. 1 = Eq. 8
    # 2 sqrt(2 d / g) (supplement, Fig. S1) is the time a disk falling from rest takes to fall
    # 4 d: for d = 1 cm at 9.81 m/s^2, sqrt(2 x 0.04 m / 9.81 m/s^2) = 0.0903047 s (by hand)
    assert theory.free_flow_time(0.01, 9.81) == pytest.approx(0.0903047, rel=1e-6)
    assert theory.free_flow_time(0.04, 9.81) == pytest.approx(2 * 0.0903047, rel=1e-6)


def test_probe_config_defaults_and_errors():
    cfg = probes.probe_config({"N": 20, "movie": {"mu": 0.5}})
    assert cfg["N"] == 20 and cfg["movie"]["mu"] == 0.5 and cfg["movie"]["D_over_d"] == 2.8
    with pytest.raises(ValueError, match="unknown keys"):
        probes.probe_config({"trials": 3})
    with pytest.raises(ValueError, match="probes.N"):
        probes.probe_config({"N": 1})
    with pytest.raises(ValueError, match="probe 'fig9'"):
        probes.probe_panels("fig9", cfg)


def test_probe_contacts_round_trip(tmp_path):
    ds = make_probe("fig3b")
    io.write_dataset(ds, tmp_path / "p.nc", fill_integers=False)
    back = io.open_dataset(tmp_path / "p.nc")
    for f in range(back.sizes["frame"]):
        np.testing.assert_allclose(probes.frame_contacts(back, f), probes.frame_contacts(ds, f))
    assert back.sizes["frame"] == 2 + 2 + 2 + 5
    assert back["frame_contact_fn"].attrs["units"] == "N m-1"


def test_tiny_probe_run_has_the_paper_frames():
    """A real (tiny) probe: the panels and snapshot times of Fig. 3(b), whatever the
    engine's outcomes are (they change as the engine is tuned: none is hard-coded here)."""
    ds = probes.run_probe(
        "fig3b", {"N": 6, "search_trials": 2, "accuracy": "fast"}, log=lambda *a: None
    )
    mu, panels = probes.probe_panels("fig3b", probes.probe_config({}))
    assert list(ds["probe_D_over_d"].values) == [p["D_over_d"] for p in panels]
    assert np.all(ds["probe_mu"].values == mu)
    fp = ds["frame_panel"].values
    for k, panel in enumerate(panels):
        t = ds["frame_time"].values[fp == k]
        fin = ds["frame_final"].values[fp == k].astype(bool)
        want = [x for x in panel["times"] if x != probes.FINAL]
        t_end = float(ds["probe_t_end"].values[k])
        np.testing.assert_allclose(t[~fin], np.minimum(want, t_end))
        assert fin.sum() == panel["times"].count(probes.FINAL)
        np.testing.assert_allclose(t[fin], t_end)
        out, match = int(ds["probe_outcome"].values[k]), int(ds["probe_match"].values[k])
        assert (out == probes.OUTCOMES[panel["want"]]) == (match > 0)
    assert ds.sizes["disk"] == 6
    assert int(ds["frame_contact_count"].sum()) == ds.sizes["frame_contact"]


def test_configured_figures_and_missing_groups():
    sweeps = {n: {"observables": list(g)} for n, g in figures.NEEDS.items()}
    paper = {f for f, fig in figures.FIGURES.items() if not fig.study}
    # NEEDS names the wider-range study's sweeps too: its figure is configured with them
    assert set(figures.configured({"sweeps": sweeps})) == paper | {"polydisperse"}
    only_n = figures.configured({"sweeps": {"n_scan": {}}})
    assert "fig2a" in only_n and "fig3b" in only_n and "fig2b" not in only_n
    # a config of one's own sweeps draws none of the paper's figures, snapshots included
    assert figures.configured({"sweeps": {"mine": {}}}) == []
    assert "clog_movie" in figures.configured({"sweeps": {"mine": {}}, "probes": {}})
    sweeps["mu_scan"] = {"observables": ["core", "arch"]}
    with pytest.raises(ValueError, match=r"sweeps.mu_scan.observables.*add \['bulk'\]"):
        figures.configured({"sweeps": sweeps})


def test_eq1_is_refused_where_no_three_disk_arch_exists():
    assert float(theory.theta_eq1(2.0)) == pytest.approx(np.pi / 3)
    assert float(theory.theta_eq1(3.0)) == 0.0
    for bad in (1.0, 3.2, [2.5, 4.0]):
        with pytest.raises(ValueError, match="allowed 1 < D/d <= 3"):
            theory.theta_eq1(bad)


def test_arch_size_shares_count_the_clogs_by_arch_size(inputs):
    from pipeclog.figures import beyond

    ds = io.open_dataset(inputs / "sweeps/wide_poly10.nc")
    x, share, n = beyond.arch_size_shares(ds, mu=0.4, N=50)
    sizes = ds["arch_size"].values[:, 0, 0, :]
    clog = (ds["outcome"].values[:, 0, 0, :] == 1) & (ds["arch_found"].values[:, 0, 0, :] == 1)
    for i in range(len(x)):
        s = sizes[i][clog[i]]
        assert n[i] == len(s)
        if len(s):
            np.testing.assert_allclose(share[i], [np.mean(s == 2), np.mean(s == 3),
                                                  np.mean(s == 4), np.mean(s >= 5)])


# figures with error bars: what the line under each says, and how many samples a point holds
CAPTIONED = {"fig1e": "Wilson 95%", "fig2a": "Wilson 95%", "fig2b": "Wilson 95%",
             "fig1f": "standard deviation", "fig4c": "standard error", "fig5b": "standard error",
             "figS1a": "standard error", "figS1c": "Wilson 95%", "figS4b": "standard error"}


def _drawn(fid, inputs, tmp_path, monkeypatch):
    """The matplotlib figure ``fid`` draws, caught as it is saved (footnotes placed)."""
    from pipeclog.figures import style

    style.plt.close("all")  # the figures the earlier calls kept open
    caught, save = [], style.save

    def keep(fig, out):
        style._place_footnotes(fig)
        fig._pipeclog_footnotes = []
        caught.append(fig)
        fig.canvas.draw()
        return style.outputs(out)

    monkeypatch.setattr(style, "save", keep)
    paths = [inputs / p.removeprefix("results/") for p in figures.input_paths(fid)]
    figures.render(fid, paths, [tmp_path / f"{fid}.png"])
    monkeypatch.setattr(style, "save", save)
    return caught[0]


@pytest.mark.parametrize("fid", sorted(CAPTIONED))
def test_error_bars_and_samples_named_on_the_figure(fid, inputs, tmp_path, monkeypatch):
    fig = _drawn(fid, inputs, tmp_path, monkeypatch)
    notes = [t.get_text() for t in fig.texts if t.get_text().startswith("Error bars:")]
    assert len(notes) == 1, [t.get_text() for t in fig.texts]
    assert CAPTIONED[fid] in notes[0]
    assert re.search(r"; \d[\d,]*( to \d[\d,]*)? [a-z].* a point\.", notes[0]), notes[0]
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    for title in titles:  # one title, physical parameters only
        assert "\n" not in title and "error" not in title and "arch sides" not in title


def test_trials_a_point_counted_from_the_data(inputs, tmp_path, monkeypatch):
    """fig2b's line names the decided trials of its plotted points, as the dataset has them."""
    fig = _drawn("fig2b", inputs, tmp_path, monkeypatch)
    ds = xr.open_dataset(inputs / "sweeps/mu_scan.nc")
    n = (ds["n_clogged"] + ds["n_flowed"]).values
    n = n[np.isfinite(ds["J"].values)]
    from pipeclog.figures.style import count_range

    note = next(t.get_text() for t in fig.texts if t.get_text().startswith("Error bars:"))
    assert f"; {count_range(n)} decided trials a point." in note


@pytest.mark.parametrize("fid", ["fig2a", "fig2b", "fig2c", "figS1c", "figS4a"])
def test_legend_off_the_data(fid, inputs, tmp_path, monkeypatch):
    """The legend lies outside the axes, so no curve or cell is hidden under it."""
    fig = _drawn(fid, inputs, tmp_path, monkeypatch)
    ax = next(a for a in fig.axes if a.get_legend() is not None)
    r = fig.canvas.get_renderer()
    box, frame = ax.get_legend().get_window_extent(r), ax.get_window_extent(r)
    assert box.x0 >= frame.x1 - 1 or box.y1 <= frame.y0 + 1, (box, frame)


def test_eight_curves_get_colours_far_apart():
    from matplotlib.colors import to_rgb

    from pipeclog.figures.style import colors

    rgb = np.array([to_rgb(c) for c in colors(8, "plasma")])
    gaps = [np.abs(rgb[i] - rgb[j]).sum() for i in range(8) for j in range(i + 1, 8)]
    assert min(gaps) > 0.3  # eight samples of plasma come within 0.12 of each other
