"""The validated grid: a config's sweeps -> grid points, trial chunks and file paths.

The config format is documented by ``config/config.schema.yaml`` (JSON schema, validated by
``snakemake.utils.validate`` in the Snakefile and by :func:`load_config` here).
:func:`check_config` adds what a schema cannot say: a grid point listed twice (values that
round to the same seed key, 1e-6, are the same point), a sweep with no points, a ``trials``
mapping that misses an N, engine overrides out of range. Errors are :class:`ConfigError`
naming the key (``sweeps.<name>.<key>``), the value and what is allowed.

File layout (relative to the working directory), one folder per run name (:func:`run_name`)::

    results/<name>/chunks/<sweep>/<settings hash>/d<d>_Dd<D/d>_mu<mu>_N<N>_t<start>-<stop>.nc
    results/<name>/sweeps/<sweep>.nc           results/<name>/tables/<sweep>.tsv

``d`` in m, numbers written positionally (``0.01``, ``2.73``). The settings hash covers
what decides a trial's result besides its point and index (engine settings after the
preset and overrides, seed, observable groups): changing them moves a sweep to a new
directory, so only that sweep reruns. Chunk ``k`` of a point holds trials
``[k*chunk, min((k+1)*chunk, trials))``: raising ``trials`` adds chunks, it keeps the old
ones (a last, partial chunk is redone whole).
"""

from __future__ import annotations

import copy
import functools
import json
import math
import re
import shlex
from pathlib import Path

import numpy as np
import yaml

from pipeclog.data.io import canonical_json, config_hash
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint
from pipeclog.model.settings import EngineSettings, preset

SCHEMA = Path(__file__).resolve().parents[3] / "config" / "config.schema.yaml"
DEFAULT_CONFIG = SCHEMA.with_name("config.yaml")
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


class ConfigError(ValueError):
    """A config value that is not allowed; the message names the key."""


def fmt(x) -> str:
    """A number as it appears in a file name: positional, shortest round-trip form."""
    return np.format_float_positional(float(x), trim="-")


def load_schema(path=SCHEMA) -> dict:
    return yaml.safe_load(Path(path).read_text())


def load_config(path, schema=SCHEMA) -> dict:
    """Read, schema-validate (with defaults) and check a config file; its run name and
    publish folders as :func:`settle_name` gives them."""
    config = yaml.safe_load(Path(path).read_text()) or {}
    config = validate_schema(config, load_schema(schema))
    return check_config(settle_name(config, [path]))


def merge_configs(files) -> dict:
    """Config files layered in order, as ``snakemake --configfile A B`` does: nested
    mappings merged key by key, later values win."""
    doc: dict = {}
    for f in files:
        path = Path(f)
        if not path.is_file():
            raise ConfigError(f"config file {f}: no such file")
        try:
            layer = yaml.safe_load(path.read_text()) or {}
        except yaml.YAMLError as err:
            raise ConfigError(f"config file {f}: not valid YAML ({err})") from None
        if not isinstance(layer, dict):
            raise ConfigError(f"config file {f}: must be a mapping of config keys")
        doc = _merge(doc, layer)
    return doc


def _merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def validate_files(files, schema=SCHEMA, decided=True) -> dict:
    """The config the workflow runs for ``--configfile files...``: layered, schema-checked
    with defaults, run name settled, the decide loop's trials merged (``decided``), checked."""
    config = merge_configs(files)
    require_sweeps(config, files)
    config = settle_name(validate_schema(config, load_schema(schema)), files)
    trials_file = (config.get("decide") or {}).get("trials_file")
    if decided and trials_file:
        apply_decided(config, trials_file)
    return check_config(config)


def settle_name(config: dict, configfiles) -> dict:
    """Set ``name`` (the results folder, ``results/<name>/``) from the last config file of
    ``configfiles`` (config/config.yaml when there are none): its own ``name`` key, else its
    file stem. Drop ``publish`` unless that file sets it, so a config layered on
    config.yaml (``--configfile config/config.yaml mine.yaml``) runs under its own name and
    can never publish over the showcase. In place; returns the config."""
    last = Path(list(configfiles)[-1]) if configfiles else DEFAULT_CONFIG
    try:
        own = yaml.safe_load(last.read_text()) or {}
    except OSError as err:
        raise ConfigError(f"config file {last}: cannot be read ({err.strerror})") from None
    name = own.get("name") or last.stem
    if not re.fullmatch(WILDCARDS["cfg"], str(name)):
        raise ConfigError(
            f"config key name: {name!r} is not a folder name (letters, digits, _ . -)"
        )
    config["name"] = str(name)
    if "publish" not in own:
        config.pop("publish", None)
    return config


def config_names(configfiles) -> list[str]:
    """The config files of a run as the reports name them: relative to the working
    directory where they lie under it (no machine's absolute path in a committed file)."""
    out = []
    for f in configfiles or [DEFAULT_CONFIG]:
        p = Path(f).resolve()
        for base in (Path.cwd().resolve(), SCHEMA.parents[1]):  # the working dir, the repo
            if p.is_relative_to(base):
                out.append(p.relative_to(base).as_posix())
                break
        else:
            out.append(p.name)
    return out


def regenerate_command(configfiles, target: str, cores: int = 2) -> str:
    """The Snakemake command that remakes ``target`` from the repository root (with
    config/config.yaml named when no config file was given: the same run either way)."""
    # the target before --configfile, which takes every word after it as a file
    return shlex.join(["snakemake", "--cores", str(cores), target, "--configfile",
                       *config_names(configfiles)])


def require_finished_for_report(config: dict, argv, configfiles) -> None:
    """For ``snakemake --report``: the report shows a finished run's files, so a run whose
    sweep datasets are missing gets a message saying which run to finish first."""
    if not any(a == "--report" or a.startswith("--report=") for a in argv):
        return
    missing = [p for p in sweep_paths(config) if not Path(p).exists()]
    if missing:
        run = regenerate_command(configfiles, "all")
        raise ConfigError(
            f"snakemake --report shows the files of a finished run, and run "
            f"{run_name(config)!r} has none yet ({missing[0]} and {len(missing) - 1} more "
            f"missing): run it first ({run}, or the target you want in the report), "
            "then --report"
        )


def require_sweeps(config: dict, configfiles) -> None:
    """A config without sweeps, with the hint a user layering their own file needs."""
    if not config.get("sweeps"):
        given = " ".join(config_names(configfiles))
        raise ConfigError(
            f"config key sweeps: no sweep defined by {given} (need at least one). A "
            "--configfile replaces config/config.yaml; to change a few keys of it, layer "
            f"yours on it: --configfile config/config.yaml {given}"
        )


def results_dir(config: dict) -> str:
    """``results/<name>``: where every output of this run goes."""
    return f"results/{run_name(config)}"


def run_name(config: dict) -> str:
    """The config's run name (``default`` for a config dict built without one)."""
    return str(config.get("name") or "default")


def prepare(config: dict, schema=SCHEMA, base=None, configfiles=None) -> dict:
    """For the Snakefile, after ``snakemake.utils.validate``: fill the defaults the
    validator does not reach (inside each sweep), settle the run name from the config files
    given (:func:`settle_name`), merge the decide loop's trials file (``decide.trials_file``,
    relative to ``base``) and run :func:`check_config`, in place."""
    config.update(with_defaults(config, load_schema(schema)))
    settle_name(config, configfiles)
    trials_file = (config.get("decide") or {}).get("trials_file")
    if trials_file:
        apply_decided(config, Path(base or ".") / trials_file)
    return check_config(config)


def validate_schema(config: dict, schema: dict) -> dict:
    """jsonschema validation naming the offending key; fills the schema's defaults."""
    import jsonschema  # here, not at the top: a simulation job never validates (0.1 s less)

    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(config),
        key=lambda e: list(map(str, e.absolute_path)),
    )
    if errors:
        e = errors[0]
        key = ".".join(map(str, e.absolute_path)) or "(top level)"
        desc = e.schema.get("description", "") if isinstance(e.schema, dict) else ""
        raise ConfigError(f"config key {key}: {e.message}" + (f" ({desc})" if desc else ""))
    return with_defaults(config, schema)


def with_defaults(config: dict, schema: dict) -> dict:
    """A copy of ``config`` with the schema's defaults filled in at every level (engine
    overrides have none: absent means the preset's value)."""
    config = copy.deepcopy(config)
    _fill(config, schema)
    for sweep in config.get("sweeps", {}).values():
        if isinstance(sweep, dict):
            _fill(sweep, schema["$defs"]["sweep"])
    return config


def _fill(obj: dict, schema: dict):
    for key, prop in schema.get("properties", {}).items():
        if key not in obj and "default" in prop:
            obj[key] = copy.deepcopy(prop["default"])
        if isinstance(obj.get(key), dict) and "properties" in prop:
            _fill(obj[key], prop)


def _seed_key(x) -> int:
    return int(round(float(x) * 1e6))  # the resolution of the seed rule (protocol.py)


def check_config(config: dict) -> dict:
    """Checks beyond the schema; returns the config (defaults filled by the caller)."""
    sweeps = config.get("sweeps") or {}
    if not sweeps:
        raise ConfigError("config key sweeps: no sweep defined (need at least one)")
    for name, sweep in sweeps.items():
        where = f"sweeps.{name}"
        for key in ("D_over_d", "mu", "N"):
            values = sweep.get(key)
            if not values:
                raise ConfigError(
                    f"config key {where}.{key}: empty, the sweep has no grid "
                    "points (need at least one value)"
                )
            seen = {}
            for v in values:
                k = _seed_key(v)
                if k in seen:
                    raise ConfigError(
                        f"config key {where}.{key}: value {v!r} duplicates {seen[k]!r} "
                        "(grid points must differ by more than 1e-6)"
                    )
                seen[k] = v
        for key in ("trials", "accuracy"):  # the keys that may map N -> value
            values = sweep.get(key)
            if not isinstance(values, dict):
                continue
            values = sweep[key] = {str(k): v for k, v in values.items()}  # JSON-like
            extra = [k for k in values if k != "default" and int(k) not in sweep["N"]]
            if extra:
                raise ConfigError(
                    f"config key {where}.{key}: N={extra} not in {where}.N {sweep['N']}"
                )
            missing = [n for n in sweep["N"] if str(n) not in values]
            if missing and "default" not in values and key == "trials":  # accuracy: paper
                raise ConfigError(
                    f"config key {where}.trials: no trial count for N={missing} "
                    "(give each N or a 'default')"
                )
        grid_keys = {(_seed_key(x), _seed_key(m), int(n)) for x, m, n in points(sweep)}
        for e in sweep.get("extra_trials", []):
            if (_seed_key(e["D_over_d"]), _seed_key(e["mu"]), int(e["N"])) not in grid_keys:
                raise ConfigError(
                    f"config key {where}.extra_trials: point D_over_d={e['D_over_d']}, "
                    f"mu={e['mu']}, N={e['N']} is not a grid point of the sweep"
                )
        try:
            for N in sweep["N"]:
                engine_settings(sweep, N)
            for D_over_d in sweep["D_over_d"]:
                for mu in sweep["mu"]:
                    for N in sweep["N"]:
                        PipePoint(float(sweep["d"]), float(D_over_d), float(mu), int(N),
                                  mu_w=sweep.get("mu_w"), **size_spec(sweep))
        except ValueError as err:
            raise ConfigError(f"config key {where}: {err}") from None
    _check_campaign(config)
    return config


def _check_campaign(config: dict) -> None:
    """Each piece of a campaign part names a sweep of the config and values of its grid, and
    no grid point belongs to two parts (its chunks would be archived twice)."""
    parts = (config.get("campaign") or {}).get("parts", {})
    owner = {}
    for part, pieces in parts.items():
        for k, piece in enumerate(pieces):
            where = f"campaign.parts.{part}[{k}]"
            name = piece["sweep"]
            if name not in config["sweeps"]:
                raise ConfigError(f"config key {where}.sweep: {name!r} is not a sweep of the "
                                  f"config (sweeps: {sorted(config['sweeps'])})")
            sweep = config["sweeps"][name]
            for key in ("select", "bulk_at"):
                for coord, values in (piece.get(key) or {}).items():
                    grid_values = {_seed_key(v) for v in sweep[coord]}
                    bad = [v for v in values if _seed_key(v) not in grid_values]
                    if bad:
                        raise ConfigError(f"config key {where}.{key}.{coord}: {bad} not in "
                                          f"sweeps.{name}.{coord} {sweep[coord]}")
            span = piece.get("trial_range")
            if span is not None and span[1] is not None and span[1] <= span[0]:
                raise ConfigError(f"config key {where}.trial_range: {span} is empty (need "
                                  "[first, last) with last > first, or last null: no end)")
            for point in part_points(sweep, piece.get("select")):
                for a, _ in piece_chunk_ranges(sweep, piece, *point):
                    key = (name, *(_seed_key(v) for v in point[:2]), int(point[2]), a)
                    if key in owner:
                        raise ConfigError(f"config key {where}: the chunk of trials from {a} "
                                          f"at the point D_over_d={point[0]}, mu={point[1]}, "
                                          f"N={point[2]} of sweep {name} is also in part "
                                          f"{owner[key]}")
                    owner[key] = part


def part_points(sweep: dict, select: dict | None):
    """The sweep's grid points (D_over_d, mu, N) that a part's ``select`` keeps."""
    keep = {c: {_seed_key(v) for v in values} for c, values in (select or {}).items()}
    for point in points(sweep):
        coords = dict(zip(("D_over_d", "mu", "N"), point, strict=True))
        if all(_seed_key(coords[c]) in values for c, values in keep.items()):
            yield point


def part_cost_seconds(config: dict, part: str, model: dict | None = None) -> float:
    """Projected core-seconds of a campaign part: every chunk's trials at the measured cost
    per trial of its N and preset (``trial_cost_seconds``) plus the job start-up."""
    model = model or load_cost_model((config.get("jobs") or {}).get("cost_file"))
    total = 0.0
    for piece in config["campaign"]["parts"][part]:
        sweep = config["sweeps"][piece["sweep"]]
        per_trial = {N: trial_cost_seconds(N, accuracy_at(sweep, N), model)
                     * cost_ratio(sweep) for N in sweep["N"]}
        for D_over_d, mu, N in part_points(sweep, piece.get("select")):
            for a, b in piece_chunk_ranges(sweep, piece, D_over_d, mu, N):
                total += model["job_overhead_seconds"] + (b - a) * per_trial[N]
    return total


def part_bulk_json(config: dict, part: str) -> str:
    """The part's ``bulk_at`` per sweep, as pipeclog.data.archive pack's --bulk-at takes it."""
    return json.dumps({piece["sweep"]: piece["bulk_at"]
                       for piece in config["campaign"]["parts"][part] if piece.get("bulk_at")},
                      sort_keys=True)


def piece_chunk_ranges(sweep: dict, piece: dict, D_over_d, mu, N) -> list[tuple[int, int]]:
    """The trial ranges of a point's chunks that a campaign part's piece holds: the chunks that
    start in its ``trial_range`` [first, last), by default [0, the sweep's count at N), so
    that trials the decide loop adds later (``extra_trials``) are no part's until a part of
    their own names them."""
    first, last = piece.get("trial_range") or (0, trials_for(sweep, N))
    last = math.inf if last is None else last
    return [(a, b) for a, b in chunk_ranges(sweep, N, D_over_d, mu) if first <= a < last]


def part_chunks(config: dict, part: str) -> list[str]:
    """The chunk paths of a campaign part, in config order."""
    out = []
    for piece in config["campaign"]["parts"][part]:
        name = piece["sweep"]
        sweep = config["sweeps"][name]
        wanted = set(part_points(sweep, piece.get("select")))
        out += chunk_paths(config, name, points_wanted=wanted,
                           ranges=functools.partial(piece_chunk_ranges, sweep, piece))
    return out


def part_hashes(config: dict, part: str) -> list[str]:
    """The settings hashes of a campaign part's chunks (sorted): an archive of the part whose
    chunks carry another hash was made with other engine settings."""
    return sorted({Path(p).parent.name for p in part_chunks(config, part)})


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
    key = (_seed_key(D_over_d), _seed_key(mu), int(N))
    for e in sweep.get("extra_trials", []):
        if (_seed_key(e["D_over_d"]), _seed_key(e["mu"]), int(e["N"])) == key:
            total = max(total, int(e["trials"]))
    return total


def chunk_ranges(sweep: dict, N: int, D_over_d=None, mu=None) -> list[tuple[int, int]]:
    """Trial ranges of the chunks of a point (of any point with this N if D_over_d is None)."""
    total = trials_for(sweep, N) if D_over_d is None else trials_at(sweep, D_over_d, mu, N)
    size = int(sweep["chunk"])
    return [(a, min(a + size, total)) for a in range(0, total, size)]


def apply_decided(config: dict, path) -> dict:
    """Merge the trials added by the decide loop (a YAML file {sweep: [{D_over_d, mu, N,
    trials}]}, see ``pipeclog.pipeline.decide``) into the sweeps' ``extra_trials``, in place. A
    missing file adds nothing; a sweep of the file that the config lacks is skipped (the
    file may serve a larger config)."""
    path = Path(path)
    if not path.exists():
        return config
    doc = yaml.safe_load(path.read_text()) or {}
    for name, rows in (doc.get("trials") or {}).items():
        if name in config["sweeps"]:
            sweep = config["sweeps"][name]
            sweep["extra_trials"] = [*sweep.get("extra_trials", []), *rows]
    return config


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


def size_option(sweep: dict) -> str:
    """The simulate job's ``--dispersity``/``--size-distribution`` options (none if
    monodisperse)."""
    spec = size_spec(sweep)
    if not spec:
        return ""
    return (f"--dispersity {fmt(spec['dispersity'])} "
            f"--size-distribution {spec['size_distribution']}")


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
    spec.update(size_spec(sweep))  # likewise: monodisperse sweeps keep their hash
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


def runtime_minutes(config: dict, wildcards) -> int:
    """The SLURM runtime (min) of one simulate job, from the measured cost of a trial:

        runtime = max(floor, safety x (start-up + trials x cost(N, preset) x scale)
                                      / (threads x 0.9 if threads > 1))

    ``cost(N, preset)``: core-seconds per trial measured by ``pipeclog bench`` for the sweep's
    preset at N (``accuracy_at``, ``trial_cost_seconds``; src/pipeclog/pipeline/costs.yaml, or the file
    ``jobs.cost_file`` names), start-up the bench's measured job overhead; 0.9 the measured
    parallel efficiency of a batch (92-94% on 2 cores). Config keys (all optional):
    ``jobs.runtime_safety`` (default 3: the bench prices one D/d per N, other D/d cost up to
    1.7x more at N = 500, and the same machine ran 1.8x slower on some days, BENCHMARKS.md),
    ``jobs.runtime_floor_minutes`` (default 5), ``jobs.runtime_scale`` (default 1: how much
    slower than the measuring machine the cluster's nodes are)."""
    jobs = config.get("jobs") or {}
    sweep = (config.get("sweeps") or {}).get(getattr(wildcards, "sweep", None)) or {}
    accuracy = accuracy_at(sweep, int(wildcards.N))
    trials = int(wildcards.stop) - int(wildcards.start)
    threads = max(1, int(jobs.get("threads", 1)))
    model = load_cost_model(jobs.get("cost_file"))
    per_trial = trial_cost_seconds(int(wildcards.N), accuracy, model) * cost_ratio(sweep)
    per_trial *= float(jobs.get("runtime_scale", 1.0))
    seconds = model["job_overhead_seconds"] + trials * per_trial / (
        threads * 0.9 if threads > 1 else 1.0)
    safety = float(jobs.get("runtime_safety", 3.0))
    floor = float(jobs.get("runtime_floor_minutes", 5.0))
    return max(math.ceil(floor), math.ceil(safety * seconds / 60.0))


COST_MODEL = Path(__file__).with_name("costs.yaml")


def load_cost_model(path=None) -> dict:
    """The measured cost model (``costs.yaml`` format: ``seconds_per_trial`` by preset and N,
    ``job_overhead_seconds``, ``ratio_to_paper`` for presets priced from the paper one's):
    ``path`` (relative to the working directory), or the one shipped with the package."""
    f = Path(path) if path else COST_MODEL
    try:
        model = yaml.safe_load(f.read_text()) or {}
    except OSError as err:
        raise ConfigError(f"config key jobs.cost_file: {str(f)!r} cannot be read "
                          f"({err.strerror})") from None
    per = model.get("seconds_per_trial")
    if not isinstance(per, dict) or not per or not all(
        isinstance(c, dict) and len(c) >= 2 for c in per.values()
    ):
        raise ConfigError(f"cost model {str(f)!r}: seconds_per_trial must map each preset to "
                          "its cost at two or more N, {N: seconds}")
    model.setdefault("job_overhead_seconds", 0.0)
    model.setdefault("ratio_to_paper", {})
    return model


def cost_ratio(sweep: dict) -> float:
    """The sweep's measured cost over its preset's (``cost_ratio``, default 1): engine
    overrides the cost model has no figures for (e.g. the paper preset with the fast
    preset's deposition) are priced as the preset times it."""
    return float(sweep.get("cost_ratio", 1.0))


def trial_cost_seconds(N: int, accuracy: str = "paper", model: dict | None = None) -> float:
    """Core-seconds of one trial of N disks with the ``accuracy`` preset, from the measured
    costs per N (log-log interpolation; beyond the largest N measured, the slope of the last
    two; below the smallest, that one's cost). A preset without figures of its own is the
    paper preset times ``ratio_to_paper``; an unknown one costs as the dearest measured."""
    model = model or load_cost_model()
    per = model["seconds_per_trial"]
    ratio = 1.0
    if accuracy not in per:
        if accuracy in model["ratio_to_paper"] and "paper" in per:
            accuracy, ratio = "paper", float(model["ratio_to_paper"][accuracy])
        else:
            accuracy = max(per, key=lambda k: max(per[k].values()))
    cost = {int(n): float(c) for n, c in per[accuracy].items()}
    if int(N) in cost:
        return ratio * cost[int(N)]
    Ns = np.array(sorted(cost), float)
    cs = np.array([cost[int(n)] for n in Ns])
    if N > Ns[-1]:
        slope = np.log(cs[-1] / cs[-2]) / np.log(Ns[-1] / Ns[-2])
        return ratio * float(cs[-1] * (N / Ns[-1]) ** slope)
    return ratio * float(np.exp(np.interp(np.log(N), np.log(Ns), np.log(cs))))
