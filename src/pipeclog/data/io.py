"""The dataset contract on disk: the variable registry, atomic netCDF writes, provenance.

Every netCDF attribute of a variable (``units``, ``long_name``, ``flag_values``,
``flag_meanings``, the ragged arrays' ``ragged_sample_dimension``) comes from
``variables.yaml`` through :func:`registry`; :func:`annotate` refuses a variable the
registry does not know, so a written variable can never lack units. Dimensionless
quantities carry ``units = "1"``.

Two kinds of file share the registry:

* a *chunk* (one grid point, a range of trials): coordinates ``d``, ``D_over_d``, ``mu``,
  ``N`` (scalars) and ``trial``; per-trial variables over ``trial``; cost scalars (dims ());
* a *sweep* (one sweep, all its points): per-trial variables over
  ``(D_over_d, mu, N, trial)``, cost and aggregate variables over ``(D_over_d, mu, N)``;
  ``d`` stays a scalar coordinate.

Ragged per-trial samples (the contacts of an arch, the bulk contacts) are contiguous ragged
arrays in CF's layout (CF 9.3.3) without its discrete-sampling attributes (see RAGGED_ATTR):
a count variable over the instance dims with attribute ``ragged_sample_dimension``, the
samples along that flat dimension in C order of the instances, and a
``<sample_dimension>_instance`` variable holding each sample's flat C-order instance index
(``numpy.unravel_index(idx, count.shape)`` gives its position).

Missing values in sweep files: floats are NaN; integer variables keep their registry dtype on
disk with ``_FillValue`` = netCDF4's default fill of that dtype (e.g. -127 for i1), so
xarray decodes them to float64 with NaN (open with ``mask_and_scale=False`` to get the raw
integers). Chunk files have no missing values and no ``_FillValue`` on integers.

Writes are atomic (:func:`write_dataset`): a temporary name in the target's directory,
fsync, rename; a failed or interrupted write leaves no file under the target name.
:func:`open_dataset` turns every way a file can be unusable into a :class:`DatasetError`
that names the file.
"""

from __future__ import annotations

import dataclasses
import datetime
import functools
import hashlib
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from pipeclog._version import __version__

# CF-1.8: the newest version the CF checker (cfchecker 4.1) knows; the files use nothing of
# 1.9 or later (tests/cf runs the checker on a chunk and a sweep file)
CONVENTIONS = "CF-1.8"
# the attribute naming a count variable's sample dimension. Not CF's ``sample_dimension``:
# CF keeps that for discrete sampling geometries, whose feature types (point, timeSeries,
# trajectory, profile, ...) do not describe the contacts of a trial, and its checker rejects
# the attribute in a file without ``featureType`` (CF 9.4)
RAGGED_ATTR = "ragged_sample_dimension"
REFERENCES = (
    "Y. Zhou, M. Li, Y. Guan, Y. Wang, Y. Liu, Z. Zou, 'Clogging-flowing transition of "
    "granular media in a two-dimensional vertical pipe' (simulations: supplement, Table II)"
)
POINT_DIMS = ("D_over_d", "mu", "N")
NETCDF_FILL = {"i1": -127, "i2": -32767, "i4": -2147483647, "i8": -9223372036854775806}
REQUIRED = {
    "chunk": ("d", "D_over_d", "mu", "N", "trial", "outcome", "healthy"),
    "sweep": ("d", "D_over_d", "mu", "N", "trial", "outcome", "J", "J_low", "J_high"),
}


class DatasetError(ValueError):
    """A dataset file that is missing, unreadable, truncated or breaks the contract."""


@dataclasses.dataclass(frozen=True)
class VarSpec:
    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str
    dtype: str
    group: str
    is_coordinate: bool = False
    extra: tuple = ()  # (attr, value) pairs: flag_values, flag_meanings, sample_dimension

    @property
    def attrs(self) -> dict:
        extra = dict(self.extra)
        if "flag_values" in extra:  # CF: flag_values of the variable's own type
            extra["flag_values"] = np.asarray(extra["flag_values"], dtype=np.dtype(self.dtype))
        if "sample_dimension" in extra:
            extra[RAGGED_ATTR] = extra.pop("sample_dimension")
        return {"units": self.units, "long_name": self.long_name, **extra}

    @property
    def sample_dimension(self) -> str | None:
        return dict(self.extra).get("sample_dimension")

    def sweep_dims(self) -> tuple[str, ...]:
        """Dims in a sweep file: trial -> (D_over_d, mu, N, trial), () -> (D_over_d, mu, N)."""
        if self.is_coordinate or self.group == "aggregate":
            return self.dims
        if self.dims == ():
            return POINT_DIMS
        if self.dims == ("trial",):
            return (*POINT_DIMS, "trial")
        return self.dims


@functools.cache
def _tables() -> dict:
    return yaml.safe_load(resources.files("pipeclog.data").joinpath("variables.yaml").read_text())


@functools.cache
def registry(study: str | None = None) -> dict[str, VarSpec]:
    """name -> VarSpec for every coordinate and variable of variables.yaml; with ``study``,
    for every variable of that kind of study dataset (section ``studies``: the datasets of
    pipeclog.studies, which give some of the sweeps' names other dims and meanings)."""
    table = _tables()
    if study is not None:
        entries = table["studies"][study]["variables"]
        return {name: VarSpec(name=name, dims=tuple(e.get("dims", ())), units=str(e["units"]),
                              long_name=str(e["long_name"]), dtype=str(e["dtype"]),
                              group=study) for name, e in entries.items()}
    out = {}
    for section, is_coord in (("coordinates", True), ("variables", False)):
        for name, entry in table[section].items():
            entry = dict(entry)
            spec = VarSpec(
                name=name,
                dims=(name,) if is_coord and name == "trial" else tuple(entry.pop("dims", ())),
                units=str(entry.pop("units")),
                long_name=str(entry.pop("long_name")),
                dtype=str(entry.pop("dtype")),
                group=str(entry.pop("group", "coordinate")),
                is_coordinate=is_coord,
                extra=tuple(sorted(entry.items())),
            )
            out[name] = spec
    return out


def spec(name: str, study: str | None = None) -> VarSpec:
    try:
        return registry(study)[name]
    except KeyError:
        raise KeyError(
            f"variable {name!r} is not in pipeclog/data/variables.yaml"
            + (f" (studies.{study})" if study else "") + ": add it there (units, "
            "long_name, dims, dtype, group) before writing it"
        ) from None


def data_dictionary() -> str:
    """Every coordinate and variable of the registry as a Markdown table (the data
    dictionary, ``src/pipeclog/data/variables.md``: ``pipeclog variables --write``)."""
    out = [
        "# Data dictionary",
        "",
        "Every coordinate and variable a pipeclog netCDF file can hold, generated from",
        "`src/pipeclog/data/variables.yaml` by `pipeclog variables --write` (a test keeps the two",
        "equal). Dims are those of a chunk file (one grid point); in a sweep file a per-trial",
        "variable is over (D_over_d, mu, N, trial) and a per-chunk scalar over (D_over_d, mu,",
        "N). Ragged groups: the count variable names its sample dimension (attribute",
        "`ragged_sample_dimension`); the",
        "`<sample_dimension>_instance` variable gives each sample's flat C-order index into",
        "the count's dims (`pipeclog.load_sweep(...).samples(...)` unpacks them).",
        "",
        "| name | dims | units | dtype | group | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for name, s in registry().items():
        extra = dict(s.extra)
        meaning = s.long_name
        if "flag_values" in extra:
            pairs = zip(extra["flag_values"], str(extra["flag_meanings"]).split(), strict=True)
            meaning += " (" + ", ".join(f"{v} = {m}" for v, m in pairs) + ")"
        if "sample_dimension" in extra:
            meaning += f"; sample_dimension: {extra['sample_dimension']}"
        dims = ", ".join(s.dims) if s.dims else "(scalar)"
        group = "coordinate" if s.is_coordinate else s.group
        out.append(f"| `{name}` | {dims} | {s.units} | {s.dtype} | {group} | {meaning} |")
    studies = _tables().get("studies") or {}
    if studies:
        out += ["", "## Study datasets", "",
                "The speed-accuracy studies (`pipeclog.studies`) write datasets of their own,",
                "per scene and setting, one table per kind of file (section `studies`).", ""]
    for study, entry in studies.items():
        out += [f"### {study}", "", str(entry["description"]), "",
                "| name | dims | units | dtype | meaning |", "|---|---|---|---|---|"]
        out += [f"| `{name}` | {', '.join(s.dims) if s.dims else '(scalar)'} | {s.units} | "
                f"{s.dtype} | {s.long_name} |" for name, s in registry(study).items()]
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def ragged_pairs() -> dict[str, str]:
    """count variable -> its sample dimension."""
    return {n: s.sample_dimension for n, s in registry().items() if s.sample_dimension}


def annotate(ds: xr.Dataset, study: str | None = None) -> xr.Dataset:
    """Set every variable's and coordinate's CF attributes from the registry (in place);
    ``study``: from that study table's (section ``studies``)."""
    for name in list(ds.variables):
        ds[name].attrs.update(spec(str(name), study).attrs)
    return ds


def _encoding(ds: xr.Dataset, fill_integers: bool, study: str | None = None) -> dict:
    enc = {}
    for name, var in ds.variables.items():
        s = spec(str(name), study)
        e = {"dtype": np.dtype(s.dtype)}
        padded = fill_integers and "trial" in var.dims and var.ndim > 1
        if s.dtype in NETCDF_FILL and padded and not s.is_coordinate:
            e["_FillValue"] = NETCDF_FILL[s.dtype]
        elif s.dtype.startswith("f") and not s.is_coordinate:
            e["_FillValue"] = np.nan
        else:
            e["_FillValue"] = None
        if var.ndim:
            e.update(zlib=True, complevel=4, shuffle=True)
        enc[name] = e
    return enc


def _temporary(path: Path) -> str:
    """An empty file next to ``path`` with the permissions a plain open() would give."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return tmp


def write_dataset(ds: xr.Dataset, path, fill_integers: bool | None = None,
                  study: str | None = None) -> Path:
    """Write ``ds`` atomically to ``path`` (netCDF4): temporary file, fsync, rename.

    Attributes come from the registry (``study``: that study table of it). ``fill_integers``
    (default: True for files with a ``D_over_d`` dimension, i.e. sweeps) gives integer
    per-trial variables a ``_FillValue`` (the only ones that can have missing values).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    annotate(ds, study)
    if fill_integers is None:
        fill_integers = "D_over_d" in ds.dims
    tmp = _temporary(path)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4",
                     encoding=_encoding(ds, fill_integers, study))
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:  # make the rename itself durable
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass
    return path


def write_text(text: str, path) -> Path:
    """Write a small text file atomically (temporary name, fsync, rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temporary(path)
    try:
        with open(tmp, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def open_dataset(path, kind: str | None = None, required=()) -> xr.Dataset:
    """Open and load a pipeclog netCDF file; a :class:`DatasetError` names the file if it is
    missing, unreadable or truncated, or lacks the variables of its ``kind`` ("chunk",
    "sweep") or ``required``."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(f"{path}: no such file")
    if not path.is_file():
        raise DatasetError(f"{path}: not a regular file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as err:  # netCDF4/HDF5 raise OSError, RuntimeError, ValueError, ...
        raise DatasetError(
            f"{path}: cannot be read as netCDF ({type(err).__name__}: {err}); the file is "
            "truncated or corrupt: delete it and rerun the rule that makes it"
        ) from err
    need = list(REQUIRED.get(kind, ())) + list(required)
    missing = [n for n in need if n not in ds.variables]
    if missing:
        raise DatasetError(
            f"{path}: lacks required variables {missing}"
            + (f" of a pipeclog {kind} file" if kind else "")
        )
    return ds


# ---------------------------------------------------------------- provenance


WORKFLOW_OUTPUTS = ("paper_checks/decided.yaml",)


@functools.cache
def git_commit() -> str:
    """The package checkout's commit, '<sha>-dirty' with uncommitted changes to tracked
    files, or 'unknown' outside a git checkout. The one tracked file a run itself rewrites
    (WORKFLOW_OUTPUTS: the decide loop's trials file, recorded in each sweep's config
    instead) does not make it dirty; every other output goes under results/ (ignored)."""
    root = Path(__file__).resolve().parents[3]
    try:
        sha = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            check=True,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        status = subprocess.run(
            [
                "git",
                "--no-optional-locks",
                "-C",
                str(root),
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                ".",
                *(f":(exclude){p}" for p in WORKFLOW_OUTPUTS),
            ],
            check=True,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{sha}-dirty" if status.strip() else sha


def canonical_json(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_json_default)


def _json_default(obj):
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, tuple | set | frozenset):
        return list(obj)
    raise TypeError(f"not JSON serialisable: {obj!r}")


def config_hash(obj) -> str:
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()


def _command_text(command) -> str:
    """A command as text that runs when pasted into a shell: a list's first item is the
    program (it may be several words, ``python -m ...``), the rest are quoted arguments."""
    if command is None:
        return shlex.join([Path(sys.argv[0]).name, *sys.argv[1:]])
    if isinstance(command, str):
        return command
    command = [str(c) for c in command]
    return " ".join([command[0], shlex.join(command[1:])]) if len(command) > 1 else command[0]


def provenance_attrs(title: str, command=None, **extra) -> dict:
    """Global attributes every pipeclog file carries; ``extra`` values that are not str,
    int or float are stored as canonical JSON."""
    import numba  # deferred: the registry and readers do not need numba

    commit = git_commit()
    command = _command_text(command)
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    attrs = {
        "Conventions": CONVENTIONS,
        "title": title,
        "source": f"pipeclog {__version__} (git {commit})",
        "history": f"{now}: {command}",
        "references": REFERENCES,
        "pipeclog_version": __version__,
        "git_commit": commit,
        "numba_version": numba.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "command": command,
    }
    for key, value in extra.items():
        if isinstance(value, bool) or not isinstance(value, str | int | float):
            value = canonical_json(value)
        attrs[key] = value
    return attrs


def engine_settings(ds, N: int | None = None) -> dict:
    """A dataset's engine settings (its ``engine_settings`` attribute, {} if none): at N for
    a sweep whose preset depends on N ({"by_N": {N: settings}}, pipeline.aggregate); without
    N, the settings that every N shares."""
    raw = ds.attrs.get("engine_settings")
    settings = json.loads(raw) if raw else {}
    if "by_N" not in settings:
        return settings
    per = settings["by_N"]
    if N is not None:
        return dict(per[str(int(N))])
    first, *rest = per.values()
    return {k: v for k, v in first.items() if all(r.get(k) == v for r in rest)}


def describe_provenance(path) -> str:
    """How a file was made and how to regenerate it (for ``pipeclog provenance FILE``)."""
    ds = open_dataset(path)
    a = ds.attrs
    lines = [
        f"{path}",
        f"  title:           {a.get('title', '?')}",
        f"  source:          {a.get('source', '?')}",
        f"  history:         {a.get('history', '?')}",
        f"  numba:           {a.get('numba_version', '?')}",
        f"  seed:            {a.get('seed', '?')}  ({a.get('seed_rule', '?')})",
        f"  engine settings: {a.get('engine_settings', '?')}",
        f"  config hash:     {a.get('config_hash', '?')}",
    ]
    commit = str(a.get("git_commit", "unknown"))
    checkout = (
        f"git checkout {commit.removesuffix('-dirty')}"
        if commit != "unknown"
        else "(commit unknown)"
    )
    note = (
        "  (the tree was dirty: uncommitted changes are not recorded)"
        if commit.endswith("-dirty")
        else ""
    )
    again = a.get("regenerate") or a.get("command", "?")
    lines += ["to regenerate (from the repository root):", f"  {checkout}{note}", f"  {again}"]
    if "sweep_config" in a:
        lines.append(f"  sweep config:  {a['sweep_config']}")
    return "\n".join(lines)
