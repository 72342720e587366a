"""One cache of finished work: results kept compactly in the repository, each entry keyed by
what made it, so a long run can stop, move to another machine and be assembled without
simulating again.

An archive is two files: ``<name>.npz`` (numpy's compressed archive of the entries' arrays)
and its index ``<name>.json``: the format, what the archive holds and, per entry, its key,
its grid point or scene, its cost, its provenance attributes and the variables kept. Two kinds
of entries share this format (``KINDS``):

* ``chunk``: a campaign's chunk files (``pipeclog.data.archive``), listed under ``chunks``,
  keyed by the chunk's path under ``chunks/`` (which names the settings hash of what made it:
  a chunk of other settings has another key and is never restored), arrays
  ``<position>/<variable>``;
* ``job``: a study's jobs (the power study's store), listed under ``jobs``, keyed by the job
  id with the spec that made it beside it (a job whose spec changed is stale), arrays
  ``<job id>/<variable>``.

Floating-point values are kept as float32 (``packed``: 7 significant digits), integers
exactly. Entries are written only from committed code (``require_committed``): an archive
stands for a commit anyone can check out. Every failure to read an archive is a
:class:`CacheError` naming the file.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from pipeclog.data import io

FORMAT = 1
KINDS = {"chunk": ("chunks", "key"), "job": ("jobs", "job")}  # kind: (index list, key field)


class CacheError(ValueError):
    """An archive that is missing, corrupt, or does not hold the entry asked for."""


def packed(values: np.ndarray) -> np.ndarray:
    """An array as the archive keeps it: floats as float32, everything else exactly."""
    return values.astype(np.float32) if values.dtype.kind == "f" else values


def require_committed(path, attrs: dict, allow_dirty: bool = False) -> None:
    """Refuse a result made from a checkout with uncommitted changes (or of unknown commit),
    unless ``allow_dirty``."""
    commit = str(attrs.get("git_commit", "unknown"))
    if not allow_dirty and (commit.endswith("-dirty") or commit == "unknown"):
        raise CacheError(f"{path}: made by git {commit}, not a committed checkout "
                         "(rerun from a clean one, or allow_dirty=true)")


def load_index(path, kind: str) -> dict:
    """The index ``<name>.json`` of an archive of ``kind``, its format checked."""
    path = Path(path)
    try:
        index = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise CacheError(f"{path}: cannot be read as an archive index ({err})") from err
    if index.get("format") != FORMAT:
        raise CacheError(f"{path}: archive format {index.get('format')!r}, expected {FORMAT}")
    if KINDS[kind][0] not in index:
        raise CacheError(f"{path}: not an archive of {KINDS[kind][0]}")
    return index


def read_arrays(npz) -> dict[str, np.ndarray]:
    """Every array of an archive's .npz, read whole."""
    try:
        with np.load(npz) as z:
            return {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile) as err:
        raise CacheError(f"{npz}: corrupt or incomplete ({type(err).__name__}: {err}); "
                         "check it out again from git") from err


def entry_arrays(npz, prefix: str, names) -> dict[str, np.ndarray]:
    """The arrays ``<prefix>/<name>`` of one entry, read from the .npz alone."""
    try:
        with np.load(npz) as z:
            return {n: z[f"{prefix}/{n}"] for n in names}
    except (OSError, KeyError, ValueError, zipfile.BadZipFile) as err:
        raise CacheError(f"{npz}: corrupt or incomplete ({type(err).__name__}: {err}); "
                         "check it out again from git") from err


def write(npz, index: dict, arrays: dict) -> None:
    """Write an archive: the .npz through a temporary file renamed into place, then its index
    (the index names only what the .npz holds)."""
    npz = Path(npz)
    npz.parent.mkdir(parents=True, exist_ok=True)
    tmp = npz.with_name(f".{npz.name}.part")
    try:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)
        tmp.replace(npz)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    io.write_text(json.dumps(index, indent=1, sort_keys=True) + "\n", npz.with_suffix(".json"))


def sources(archive_dir, kind: str, pattern: str = "*.json") -> dict[str, tuple[str, dict]]:
    """{entry key: (archive .npz path, its index entry)} over the indexes of ``archive_dir``
    (none if the folder is absent)."""
    out: dict[str, tuple[str, dict]] = {}
    d = Path(archive_dir) if archive_dir else None
    if d is None or not d.is_dir():
        return out
    entries, key = KINDS[kind]
    for jp in sorted(d.glob(pattern)):
        index = load_index(jp, kind)
        npz = str(jp.with_name(index["archive"]))
        for e in index[entries]:
            out[e[key]] = (npz, e)
    return out


def kept_note(entry: dict) -> str:
    """What a restored dataset says the archive kept of it (its ``archived_as``)."""
    return "float32 of " + " ".join(entry["variables"])


def plain_attrs(attrs: dict) -> dict:
    """A dataset's attributes as JSON values (numpy scalars as Python ones)."""
    return {k: (v.item() if hasattr(v, "item") else v) for k, v in attrs.items()}
