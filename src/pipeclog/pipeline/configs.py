"""Config files -> the validated config: layering, schema validation, run names, checks.

The config format is documented by ``config/config.schema.yaml`` (JSON schema, validated by
``snakemake.utils.validate`` in the Snakefile and by :func:`load_config` here).
:func:`check_config` adds what a schema cannot say: a grid point listed twice (values that
round to the same point key, 1e-6, are the same point), a sweep with no points, a ``trials``
mapping that misses an N, engine overrides out of range, campaign parts that overlap. Errors
are :class:`~pipeclog.pipeline.grid.ConfigError` naming the key (``sweeps.<name>.<key>``),
the value and what is allowed.
"""

from __future__ import annotations

import copy
import re
import shlex
from pathlib import Path

import yaml

from pipeclog.data.points import coordinate_key
from pipeclog.model.protocol import PipePoint
from pipeclog.model.spheres import check_settings as check_sphere_settings
from pipeclog.pipeline.campaign import part_points, piece_chunk_ranges
from pipeclog.pipeline.grid import (
    WILDCARDS,
    ConfigError,
    engine_settings,
    observables,
    points,
    run_name,
    scene_spec,
    sweep_paths,
)

SCHEMA = Path(__file__).resolve().parents[3] / "config" / "config.schema.yaml"


DEFAULT_CONFIG = SCHEMA.with_name("config.yaml")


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
                k = coordinate_key(v)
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
        grid_keys = {(coordinate_key(x), coordinate_key(m), int(n)) for x, m, n in points(sweep)}
        for e in sweep.get("extra_trials", []):
            key = (coordinate_key(e["D_over_d"]), coordinate_key(e["mu"]), int(e["N"]))
            if key not in grid_keys:
                raise ConfigError(
                    f"config key {where}.extra_trials: point D_over_d={e['D_over_d']}, "
                    f"mu={e['mu']}, N={e['N']} is not a grid point of the sweep"
                )
        if sweep.get("model") == "soft" and sweep.get("filling", "simultaneous") != "simultaneous":
            raise ConfigError(f"config key {where}.filling={sweep['filling']!r}: the soft "
                              "contact model fills the pipe at once only; allowed "
                              "'simultaneous' (or model: rigid)")
        dim = sweep.get("dimension", 2)
        if dim == 3 and sweep.get("model", "rigid") == "soft":
            raise ConfigError(f"config key {where}.dimension=3: spheres have rigid contacts "
                              "only; allowed model: rigid (or dimension: 2)")
        groups = set(observables(sweep))
        if dim == 3 and groups - {"core", "spheres"}:
            raise ConfigError(f"config key {where}.observables={sweep['observables']!r}: "
                              "spheres (dimension 3) have the groups core and spheres")
        if dim != 3 and "spheres" in groups:
            raise ConfigError(f"config key {where}.observables: 'spheres' is for spheres "
                              "only (dimension: 3)")
        try:
            for N in sweep["N"]:
                s = engine_settings(sweep, N)
                if dim == 3:
                    check_sphere_settings(s)
            for D_over_d in sweep["D_over_d"]:
                for mu in sweep["mu"]:
                    for N in sweep["N"]:
                        PipePoint(float(sweep["d"]), float(D_over_d), float(mu), int(N),
                                  mu_w=sweep.get("mu_w"), **scene_spec(sweep))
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
                    grid_values = {coordinate_key(v) for v in sweep[coord]}
                    bad = [v for v in values if coordinate_key(v) not in grid_values]
                    if bad:
                        raise ConfigError(f"config key {where}.{key}.{coord}: {bad} not in "
                                          f"sweeps.{name}.{coord} {sweep[coord]}")
            span = piece.get("trial_range")
            if span is not None and span[1] is not None and span[1] <= span[0]:
                raise ConfigError(f"config key {where}.trial_range: {span} is empty (need "
                                  "[first, last) with last > first, or last null: no end)")
            for point in part_points(sweep, piece.get("select")):
                for a, _ in piece_chunk_ranges(sweep, piece, *point):
                    key = (name, *(coordinate_key(v) for v in point[:2]), int(point[2]), a)
                    if key in owner:
                        raise ConfigError(f"config key {where}: the chunk of trials from {a} "
                                          f"at the point D_over_d={point[0]}, mu={point[1]}, "
                                          f"N={point[2]} of sweep {name} is also in part "
                                          f"{owner[key]}")
                    owner[key] = part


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
