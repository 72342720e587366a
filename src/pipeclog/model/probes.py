"""Probe runs: single trials with snapshots at the times the paper's force-network figures show.

A probe is a list of panels, each one (D/d, mu) point of the pipe, the outcome the paper shows
there and the times (s after the plate's removal) of its snapshots:

* ``fig3b`` (Fig. 3(b), mu = 0.4): D/d = 2.0 and 2.4 flowing, t = 0 and 0.1875 s; D/d = 2.6
  clogged, t = 0 and the final state; D/d = 2.8 clogged, t = 0, 0.025, 0.055, 0.058 s and the
  final state. Fig. 3(c) (a localized arch) zooms into this probe's clogged final states.
* ``figS3`` (Fig. S3, mu = 0.75, all clogged): the caption's times and the final state.
* ``movie`` (clog_movie.gif, beyond the paper): one clogging trial, a frame every
  ``frame_interval`` seconds until the clog.

For each panel the first trial index (0, 1, ...) whose outcome matches the paper's is taken:
clogged panels whose caption shows the clog forming also ask for a clog no earlier than the
last caption time (``min_t_clog``), so the snapshots show the evolution. Failing that within
``search_trials`` trials, the first trial with the outcome, else trial 0; ``probe_match``
records which (2, 1, 0). Trials are the sweeps' trials: the same seed rule, so a probe's
trial k at a point is trial k of a sweep at that point.

Dataset (``results/<name>/probes/<probe>.nc``; names, units in variables.yaml, group ``probe``):
dims ``panel`` (P), ``frame`` (F, all panels' snapshots in order), ``disk`` (N) and the ragged
``frame_contact``: per panel ``probe_D_over_d``, ``probe_mu``, ``probe_trial``,
``probe_outcome``, ``probe_match``, ``probe_t_clog``, ``probe_t_end``, ``probe_D``,
``probe_H``; per frame ``frame_panel``, ``frame_time`` (s; the final state carries t_end),
``frame_final``, ``frame_contact_lag`` (see run_panel); ``frame_x[frame, disk]``,
``frame_y`` (m), ``frame_alive``; contacts of frame f are the ``frame_contact_count[f]``
rows after those of frames 0..f-1: ``frame_contact_i``, ``frame_contact_j`` (antagonist,
-1 left wall, -2 right wall, -3 plate), ``frame_contact_nx``, ``frame_contact_ny``,
``frame_contact_fn``, ``frame_contact_ft`` (N/m, per metre of disk thickness).
"""

from __future__ import annotations

import copy
import json

import numpy as np
import xarray as xr

from pipeclog import engine
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint, run_single, run_trials
from pipeclog.model.settings import EngineSettings, preset

FINAL = "final"
OUTCOMES = {"flowed": engine.FLOWED, "clogged": engine.CLOGGED}
MAX_MOVIE_FRAMES = 160

# The paper's panels (Fig. 3(b) and Fig. S3 captions): times in s after the plate's removal.
PAPER_PROBES = {
    "fig3b": {
        "mu": 0.4,
        "panels": [
            {"D_over_d": 2.0, "want": "flowed", "times": [0.0, 0.1875]},
            {"D_over_d": 2.4, "want": "flowed", "times": [0.0, 0.1875]},
            {"D_over_d": 2.6, "want": "clogged", "times": [0.0, FINAL]},
            {
                "D_over_d": 2.8,
                "want": "clogged",
                "times": [0.0, 0.025, 0.055, 0.058, FINAL],
                "min_t_clog": 0.058,
            },
        ],
    },
    "figS3": {
        "mu": 0.75,
        "panels": [
            {
                "D_over_d": 2.0,
                "want": "clogged",
                "times": [0.0, 0.050, 0.096, FINAL],
                "min_t_clog": 0.096,
            },
            {
                "D_over_d": 2.4,
                "want": "clogged",
                "times": [0.0, 0.065, 0.130, 0.134, FINAL],
                "min_t_clog": 0.134,
            },
            {
                "D_over_d": 2.6,
                "want": "clogged",
                "times": [0.0, 0.032, 0.064, 0.065, FINAL],
                "min_t_clog": 0.065,
            },
            {
                "D_over_d": 2.8,
                "want": "clogged",
                "times": [0.0, 0.025, 0.050, 0.075, 0.099, FINAL],
                "min_t_clog": 0.099,
            },
        ],
    },
    "movie": {
        "mu": 0.4,
        "panels": [{"D_over_d": 2.8, "want": "clogged", "times": "movie", "min_t_clog": 0.15}],
    },
}
PROBES = tuple(PAPER_PROBES)

# config `probes:` block (the workflow's schema leaves it open; these are its keys)
DEFAULTS = {
    "d": 0.01,  # m, disk diameter
    "N": 40,  # disks per probe trial
    "search_trials": 20,  # trials tried per panel for one with the paper's outcome
    "accuracy": "paper",  # engine preset (pipeclog.model.settings.PRESETS)
    "movie": {"D_over_d": 2.8, "mu": 0.4, "frame_interval": 0.0025},  # clog_movie.gif; s
}
BATCH = 4  # trials run together while searching
LAG_STEPS = 3  # steps before the end searched for the contacts of a final state (run_panel)


def probe_config(block: dict | None) -> dict:
    """The config's ``probes:`` block with defaults filled in; unknown keys are refused."""
    block = dict(block or {})
    unknown = set(block) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"probes: unknown keys {sorted(unknown)}; allowed {sorted(DEFAULTS)}")
    out = copy.deepcopy(DEFAULTS)
    movie = block.pop("movie", None) or {}
    bad = set(movie) - set(DEFAULTS["movie"])
    if bad:
        raise ValueError(
            f"probes.movie: unknown keys {sorted(bad)}; allowed {sorted(DEFAULTS['movie'])}"
        )
    out.update(block)
    out["movie"].update(movie)
    if not (isinstance(out["N"], int) and out["N"] >= 2):
        raise ValueError(f"probes.N={out['N']!r}: must be an integer >= 2")
    if not (isinstance(out["search_trials"], int) and out["search_trials"] >= 1):
        raise ValueError(f"probes.search_trials={out['search_trials']!r}: an integer >= 1")
    if not 0 < float(out["movie"]["frame_interval"]) <= 1.0:
        raise ValueError(
            f"probes.movie.frame_interval={out['movie']['frame_interval']!r}: allowed (0, 1] s"
        )
    return out


def probe_panels(name: str, cfg: dict) -> tuple[float, list[dict]]:
    """(mu, panels) of a probe; the movie takes its point from the config."""
    if name not in PAPER_PROBES:
        raise ValueError(f"probe {name!r}: allowed {list(PAPER_PROBES)}")
    spec = copy.deepcopy(PAPER_PROBES[name])
    if name == "movie":
        spec["mu"] = float(cfg["movie"]["mu"])
        spec["panels"][0]["D_over_d"] = float(cfg["movie"]["D_over_d"])
    return spec["mu"], spec["panels"]


def choose_trial(
    point: PipePoint, want: str, min_t_clog: float, search: int, settings: EngineSettings, seed: int
):
    """First trial index with the wanted outcome (and clog time); (trial, match, stats row).
    match: 2 outcome and clog time as asked, 1 outcome only, 0 neither (trial 0)."""
    target = OUTCOMES[want]
    first_outcome = None
    first_stats = None
    for start in range(0, search, BATCH):
        trials = np.arange(start, min(start + BATCH, search))
        res = run_trials(point, trials, settings, seed=seed)
        t_clog = res.stat("t_clog")
        for k, t in enumerate(trials):
            if first_stats is None:
                first_stats = (int(t), res.stats[k])
            if res.outcome[k] != target:
                continue
            if target != engine.CLOGGED or t_clog[k] >= min_t_clog - 1e-12:
                return int(t), 2, res.stats[k]
            if first_outcome is None:
                first_outcome = (int(t), res.stats[k])
    if first_outcome is not None:
        return first_outcome[0], 1, first_outcome[1]
    return first_stats[0], 0, first_stats[1]


def frame_times(times, stats, settings: EngineSettings, interval: float):
    """Snapshot times (s) for a panel: the caption's, or a movie's frames until the end."""
    t_end = float(stats[engine.STAT_NAMES.index("t_end")])
    final = (settings.max_discharge_steps + 1) * settings.dt
    if times == "movie":
        interval = max(interval, t_end / MAX_MOVIE_FRAMES)
        ts = list(np.arange(0.0, t_end, interval))
        return ts + [final], [False] * len(ts) + [True]
    ts = [final if t == FINAL else float(t) for t in times]
    return ts, [t == FINAL for t in times]


def run_panel(point, trial, times, finals, settings, seed, t_end):
    """Snapshots of one trial: list of frames (time, final, x, y, alive, contacts, lag).

    The engine drops its contact list in a step where a disk leaves the pipe, so a snapshot
    right after such a step (often the final state of a clog) has no contacts. Such a frame
    takes the contacts of the latest of the LAG_STEPS steps before it that has them,
    restricted to the disks still in the pipe; ``lag`` says how many steps earlier (0
    normally, and always 0 once the engine keeps those contacts)."""
    dt = settings.dt
    shown = [min(float(t), t_end) for t in times]
    earlier = [max(t - k * dt, 0.0) for t in shown for k in range(1, LAG_STEPS + 1)]
    asked = list(times) + earlier
    out = run_single(point, trial, settings, seed=seed, snapshot_times=asked)
    t_end = float(out["stats"][engine.STAT_NAMES.index("t_end")])
    order = np.argsort(np.asarray(asked), kind="stable")
    slot = {int(k): s for s, k in enumerate(order)}

    def snap(k):
        s = slot[k]
        nc = int(out["snap_nc"][s])
        return (
            out["snap_disk"][s, :, 0].copy(),
            out["snap_disk"][s, :, 1].copy(),
            out["snap_disk"][s, :, 2] > 0.5,
            out["snap_contacts"][s, :nc].copy(),
        )

    frames = []
    for k in range(len(times)):
        x, y, alive, c = snap(k)
        lag = 0
        if len(c) == 0 and alive.any():
            for j in range(LAG_STEPS):
                cp = snap(len(times) + k * LAG_STEPS + j)[3]
                ci, cj = cp[:, 0].astype(int), cp[:, 1].astype(int)
                keep = alive[ci] & np.where(cj >= 0, alive[np.maximum(cj, 0)], True)
                if keep.any():
                    c, lag = cp[keep], j + 1
                    break
        frames.append(
            dict(
                time=min(float(times[k]), t_end),
                final=bool(finals[k]),
                x=x,
                y=y,
                alive=alive,
                contacts=c,
                lag=lag,
            )
        )
    return frames, out["stats"], out["H"]


def run_probe(name: str, cfg: dict | None = None, seed: int = DEFAULT_SEED, log=print):
    """Run one probe (PAPER_PROBES) with the config's ``probes:`` block; its dataset."""
    cfg = probe_config(cfg)
    mu, panels = probe_panels(name, cfg)
    settings = preset(cfg["accuracy"])
    rows, frames = [], []
    for p, panel in enumerate(panels):
        point = PipePoint(
            d=float(cfg["d"]), D_over_d=float(panel["D_over_d"]), mu=mu, N=int(cfg["N"])
        )
        trial, match, stats = choose_trial(
            point, panel["want"], panel.get("min_t_clog", 0.0), cfg["search_trials"], settings, seed
        )
        times, finals = frame_times(
            panel["times"], stats, settings, float(cfg["movie"]["frame_interval"])
        )
        t_end = float(stats[engine.STAT_NAMES.index("t_end")])
        fr, st, H = run_panel(point, trial, times, finals, settings, seed, t_end)
        outcome = int(st[engine.STAT_NAMES.index("outcome")])
        log(
            f"probe {name} panel {p}: D/d={point.D_over_d:g} mu={mu:g} trial {trial} "
            f"({engine.OUTCOME_NAMES[outcome]}, wanted {panel['want']}, match {match}), "
            f"{len(fr)} frames"
        )
        rows.append(
            dict(
                D_over_d=point.D_over_d,
                mu=mu,
                trial=trial,
                outcome=outcome,
                match=match,
                t_clog=float(st[engine.STAT_NAMES.index("t_clog")]),
                t_end=float(st[engine.STAT_NAMES.index("t_end")]),
                D=point.D,
                H=H,
            )
        )
        frames += [dict(f, panel=p) for f in fr]
    ds = assemble(rows, frames, d=float(cfg["d"]), N=int(cfg["N"]))
    ds.attrs.update(
        probe=name, engine_settings=json.dumps(settings.as_dict(), sort_keys=True), seed=int(seed)
    )
    return ds


def assemble(panels: list[dict], frames: list[dict], d: float, N: int) -> xr.Dataset:
    """The probe dataset from plain panel rows and frames (layout in the module docstring)."""
    P, F = len(panels), len(frames)

    def col(key, dtype):
        return np.array([r[key] for r in panels], dtype)

    ds = xr.Dataset(coords={"d": float(d), "N": np.int32(N)})
    for key, dtype in (
        ("D_over_d", float),
        ("mu", float),
        ("trial", np.int32),
        ("outcome", np.int8),
        ("match", np.int8),
        ("t_clog", float),
        ("t_end", float),
        ("D", float),
        ("H", float),
    ):
        ds[f"probe_{key}"] = ("panel", col(key, dtype) if P else np.zeros(0, dtype))
    ds["frame_panel"] = ("frame", np.array([f["panel"] for f in frames], np.int32))
    ds["frame_time"] = ("frame", np.array([f["time"] for f in frames], float))
    ds["frame_final"] = ("frame", np.array([f["final"] for f in frames], np.int8))
    ds["frame_contact_lag"] = ("frame", np.array([f.get("lag", 0) for f in frames], np.int32))
    shape = (F, N)
    ds["frame_x"] = (("frame", "disk"), np.array([f["x"] for f in frames], float).reshape(shape))
    ds["frame_y"] = (("frame", "disk"), np.array([f["y"] for f in frames], float).reshape(shape))
    ds["frame_alive"] = (
        ("frame", "disk"),
        np.array([f["alive"] for f in frames], np.int8).reshape(shape),
    )
    cs = [np.asarray(f["contacts"], float).reshape(-1, 6) for f in frames]
    ds["frame_contact_count"] = ("frame", np.array([len(c) for c in cs], np.int32))
    c = np.concatenate(cs) if cs else np.zeros((0, 6))
    for k, (key, dtype) in enumerate(
        (
            ("i", np.int32),
            ("j", np.int32),
            ("nx", float),
            ("ny", float),
            ("fn", float),
            ("ft", float),
        )
    ):
        ds[f"frame_contact_{key}"] = ("frame_contact", c[:, k].astype(dtype))
    return ds


def frame_contacts(ds: xr.Dataset, f: int) -> np.ndarray:
    """Contacts of frame f as rows (i, j, n_x, n_y, f_n, f_t)."""
    count = np.asarray(ds["frame_contact_count"].values, np.int64)
    a = int(count[:f].sum())
    b = a + int(count[f])
    keys = ("i", "j", "nx", "ny", "fn", "ft")
    return (
        np.column_stack([np.asarray(ds[f"frame_contact_{k}"].values[a:b], float) for k in keys])
        if b > a
        else np.zeros((0, 6))
    )


def write_probe(name: str, out, cfg: dict | None = None, seed: int = DEFAULT_SEED, command=None):
    """Run a probe and write its dataset atomically, with provenance."""
    from pipeclog.data import io

    ds = run_probe(name, cfg, seed=seed)
    attrs = dict(ds.attrs)
    ds.attrs = io.provenance_attrs(
        f"pipeclog probe {name}", command=command, probe_config=probe_config(cfg), **attrs
    )
    return io.write_dataset(ds, out, fill_integers=False)
