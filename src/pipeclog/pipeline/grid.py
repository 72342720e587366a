"""The validated grid: a config's sweeps -> grid points, trial chunks and file paths.

File layout (relative to the working directory), one folder per run name (:func:`run_name`)::

    results/<name>/chunks/<sweep>/<settings hash>/d<d>_Dd<D/d>_mu<mu>_N<N>_t<start>-<stop>.nc
    results/<name>/sweeps/<sweep>.nc           results/<name>/tables/<sweep>.tsv

``d`` in m, numbers written positionally (``0.01``, ``2.73``). The settings hash covers
what decides a trial's result besides its point and index (engine settings after the
preset and overrides, seed, observable groups): changing them moves a sweep to a new
directory, so only that sweep reruns. Chunk ``k`` of a point holds trials
``[k*chunk, min((k+1)*chunk, trials))``: raising ``trials`` adds chunks, it keeps the old
ones (a last, partial chunk is redone whole). Two coordinate values are the same grid point
when they round to the same key (``pipeclog.data.points``, 1e-6: the seed rule's resolution).
"""

from __future__ import annotations

import numpy as np

from pipeclog.data.io import canonical_json, config_hash
from pipeclog.data.points import coordinate_key
from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.model.settings import EngineSettings, preset

ENGINE_KEYS = tuple(f.name for f in EngineSettings.__dataclass_fields__.values())


NUMBER = r"[0-9]+(\.[0-9]+)?"


WILDCARDS = {
    "cfg": r"[A-Za-z0-9][A-Za-z0-9_.-]*",  # the run name (pinned to this run's by the Snakefile)
    "sweep": r"[A-Za-z][A-Za-z0-9_]*",
    "hash": r"[0-9a-f]{10}",
    "d": NUMBER,
    "D_over_d": NUMBER,
    "mu": NUMBER,
    "N": r"[0-9]+",
    "start": r"[0-9]+",
    "stop": r"[0-9]+",
}


CHUNK = "results/{cfg}/chunks/{sweep}/{hash}/d{d}_Dd{D_over_d}_mu{mu}_N{N}_t{start}-{stop}"


SWEEP = "results/{cfg}/sweeps/{sweep}"


def fmt(x) -> str:
    """A number as it appears in a file name: positional, shortest round-trip form."""
    return np.format_float_positional(float(x), trim="-")


def accuracy_at(sweep: dict, N: int) -> str:
    """The sweep's engine preset at N: ``accuracy`` names one preset for every N, or maps N to
    a preset (a 'default' key, else the paper preset, covers the other N)."""
    return str(_at_N(sweep.get("accuracy", "paper"), N, "paper"))


def _at_N(value, N: int, default=None):
    """A sweep key's value at N: the value itself, or, for a mapping N -> value, its entry
    for N (keys as strings or integers), else its 'default' entry, else ``default``."""
    if not isinstance(value, dict):
        return value
    return value.get(str(int(N)), value.get(int(N), value.get("default", default)))


def engine_settings(sweep: dict, N: int | None = None):
    """The sweep's engine settings at N: EngineSettings (rigid, its preset at N and the
    overrides) or, with ``model: soft``, pipeclog.model.soft.SoftSettings. N may be left out
    only when the preset is the same for every N."""
    if sweep.get("model", "rigid") == "soft":
        from pipeclog.model.soft import SoftSettings

        return SoftSettings(**(sweep.get("soft") or {}))
    if N is None and isinstance(sweep.get("accuracy"), dict):
        raise ValueError(f"accuracy={sweep['accuracy']} sets the preset per N: "
                         "the engine settings need an N")
    overrides = {k: sweep[k] for k in ENGINE_KEYS if k in sweep}
    return preset(sweep.get("accuracy", "paper") if N is None else accuracy_at(sweep, N),
                  **overrides)


def trials_for(sweep: dict, N: int) -> int:
    return int(_at_N(sweep["trials"], N))


def trials_at(sweep: dict, D_over_d: float, mu: float, N: int) -> int:
    """Trials at one grid point: the sweep's count for N, or more where ``extra_trials``
    (written by the decide loop, ``pipeclog.pipeline.decide``) raises it."""
    total = trials_for(sweep, N)
    key = (coordinate_key(D_over_d), coordinate_key(mu), int(N))
    for e in sweep.get("extra_trials", []):
        if (coordinate_key(e["D_over_d"]), coordinate_key(e["mu"]), int(e["N"])) == key:
            total = max(total, int(e["trials"]))
    return total


def chunk_ranges(sweep: dict, N: int, D_over_d=None, mu=None) -> list[tuple[int, int]]:
    """Trial ranges of the chunks of a point (of any point with this N if D_over_d is None)."""
    total = trials_for(sweep, N) if D_over_d is None else trials_at(sweep, D_over_d, mu, N)
    size = int(sweep["chunk"])
    return [(a, min(a + size, total)) for a in range(0, total, size)]


def mu_w_option(sweep: dict) -> str:
    """The simulate job's ``--mu-w`` option for a sweep with its own wall friction."""
    return "" if sweep.get("mu_w") is None else f"--mu-w {fmt(sweep['mu_w'])}"


def size_spec(sweep: dict) -> dict:
    """The sweep's disk sizes as PipePoint keywords: {} for monodisperse disks (the paper),
    else dispersity and size_distribution."""
    w = float(sweep.get("dispersity", 0.0) or 0.0)
    if w == 0:
        return {}
    return {"dispersity": w, "size_distribution": str(sweep.get("size_distribution",
                                                                "uniform"))}


def scene_spec(sweep: dict) -> dict:
    """The sweep's scene as PipePoint keywords beyond the point: its disk sizes
    (``size_spec``) and, where they are not the paper's, its filling and its dimension."""
    spec = size_spec(sweep)
    filling = str(sweep.get("filling", "simultaneous") or "simultaneous")
    if filling != "simultaneous":
        spec["filling"] = filling
    if int(sweep.get("dimension", 2) or 2) != 2:
        spec["dimension"] = int(sweep["dimension"])
    return spec


def scene_option(sweep: dict) -> str:
    """The simulate job's ``--dispersity``/``--size-distribution``/``--filling``/``--dimension``
    options (none for the paper's scene: equal disks in 2D, filled at once)."""
    spec = scene_spec(sweep)
    out = []
    if "dispersity" in spec:
        out.append(f"--dispersity {fmt(spec['dispersity'])} "
                   f"--size-distribution {spec['size_distribution']}")
    if "filling" in spec:
        out.append(f"--filling {spec['filling']}")
    if "dimension" in spec:
        out.append(f"--dimension {spec['dimension']}")
    return " ".join(out)


def observables(sweep: dict) -> list[str]:
    groups = list(sweep.get("observables", ["core"]))
    return groups if "core" in groups else ["core", *groups]


def settings_spec(sweep: dict, seed: int, N: int | None = None) -> dict:
    """Everything besides point and trial index that decides a chunk's content (of a chunk
    of N disks: the preset may depend on N, ``accuracy_at``)."""
    spec = {
        "engine": engine_settings(sweep, N).as_dict(),
        "seed": int(seed),
        "observables": observables(sweep),
    }
    if sweep.get("mu_w") is not None:  # only then: sweeps with mu_w = mu keep their hash
        spec["mu_w"] = float(sweep["mu_w"])
    spec.update(scene_spec(sweep))  # likewise: monodisperse, simultaneous sweeps keep theirs
    return spec


def settings_hash(sweep: dict, seed: int, N: int | None = None) -> str:
    """The hash of ``settings_spec``: the chunk directory. A sweep whose preset is the same
    for every N has one hash, whichever way ``accuracy`` names it."""
    return config_hash(settings_spec(sweep, seed, N))[:10]


def points(sweep: dict):
    for D_over_d in sweep["D_over_d"]:
        for mu in sweep["mu"]:
            for N in sweep["N"]:
                yield float(D_over_d), float(mu), int(N)


def chunk_paths(config: dict, name: str, points_wanted=None, ranges=None) -> list[str]:
    """The chunk files of a sweep (of its points in ``points_wanted``, if given; of the trial
    ranges ``ranges(D_over_d, mu, N)`` returns, if given, else every chunk)."""
    sweep = config["sweeps"][name]
    hashes = {N: settings_hash(sweep, config.get("seed", DEFAULT_SEED), N) for N in sweep["N"]}
    out = []
    for D_over_d, mu, N in points(sweep):
        if points_wanted is not None and (D_over_d, mu, N) not in points_wanted:
            continue
        h = hashes[N]
        got = chunk_ranges(sweep, N, D_over_d, mu) if ranges is None else ranges(D_over_d, mu, N)
        for a, b in got:
            out.append(
                CHUNK.format(
                    cfg=run_name(config),
                    sweep=name,
                    hash=h,
                    d=fmt(sweep["d"]),
                    D_over_d=fmt(D_over_d),
                    mu=fmt(mu),
                    N=N,
                    start=a,
                    stop=b,
                )
                + ".nc"
            )
    return out


def sweep_paths(config: dict, suffix=".nc") -> list[str]:
    return [SWEEP.format(cfg=run_name(config), sweep=name) + suffix for name in config["sweeps"]]


PRESENTATION_KEYS = ("sweep_figure",)  # sweep keys that change no number (not in its hash)


def sweep_json(config: dict, name: str) -> str:
    """The sweep's config block and the seed, as canonical JSON (sweep file provenance)."""
    block = {k: v for k, v in config["sweeps"][name].items() if k not in PRESENTATION_KEYS}
    return canonical_json({"sweep": name, "seed": config.get("seed", DEFAULT_SEED), **block})


def engine_json(config: dict, name: str) -> str:
    sweep = config["sweeps"][name]
    out = {k: sweep[k] for k in ENGINE_KEYS if k in sweep}
    if sweep.get("model", "rigid") == "soft":
        out.update(model="soft", soft=sweep.get("soft") or {})
    return canonical_json(out)


def run_name(config: dict) -> str:
    """The config's run name (``default`` for a config dict built without one)."""
    return str(config.get("name") or "default")


def results_dir(config: dict) -> str:
    """``results/<name>``: where every output of this run goes."""
    return f"results/{run_name(config)}"


class ConfigError(ValueError):
    """A config value that is not allowed; the message names the key."""
