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
stands for a commit anyone can check out. Every archive folder holds ``SHA256SUMS`` (the
format of ``sha256sum``, so ``sha256sum -c SHA256SUMS`` checks it by hand too): the checksum
of each archive's two files, written with them and checked before any is read
(``check_sums``), so a corrupt or truncated file is named and nothing is taken from it. Every
failure to read an archive is a :class:`CacheError` naming the file.
"""

from __future__ import annotations

import hashlib
import json
import zipfile
from pathlib import Path

import numpy as np

from pipeclog.data import io

FORMAT = 1
SUMS = "SHA256SUMS"  # the checksums of an archive folder's files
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
    record_sums(npz.parent, [npz, npz.with_suffix(".json")])


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_sums(archive_dir) -> dict[str, str]:
    """{file name: SHA-256} of an archive folder's ``SHA256SUMS`` (empty if it has none)."""
    path = Path(archive_dir) / SUMS
    if not path.exists():
        return {}
    sums = {}
    for line in path.read_text().splitlines():
        digest, _, name = line.partition("  ")
        if len(digest) != 64 or not name:
            raise CacheError(f"{path}: not a checksum line: {line!r}")
        sums[name] = digest
    return sums


def record_sums(archive_dir, files) -> None:
    """Write the checksums of ``files`` (in ``archive_dir``) into its ``SHA256SUMS``, keeping
    the other files' lines."""
    archive_dir = Path(archive_dir)
    sums = read_sums(archive_dir)
    for f in files:
        sums[Path(f).name] = _sha256(Path(f))
    io.write_text("".join(f"{d}  {n}\n" for n, d in sorted(sums.items())), archive_dir / SUMS)


def check_sums(archive_dir, files) -> None:
    """Refuse the archive files whose content is not what ``SHA256SUMS`` recorded (a corrupt
    or truncated checkout), or that it does not list, naming the first such file."""
    archive_dir = Path(archive_dir)
    sums = read_sums(archive_dir)
    for f in files:
        name = Path(f).name
        if name not in sums:
            raise CacheError(f"{archive_dir / name}: not in {archive_dir / SUMS} (an archive "
                             "file is written with its checksum: pack it again)")
        if _sha256(archive_dir / name) != sums[name]:
            raise CacheError(f"{archive_dir / name}: its SHA-256 is not the one {SUMS} "
                             "recorded: the file is corrupt or truncated (check it out again "
                             "from git); nothing was restored from it")


def sources(archive_dir, kind: str, pattern: str = "*.json") -> dict[str, tuple[str, dict]]:
    """{entry key: (archive .npz path, its index entry)} over the indexes of ``archive_dir``
    (none if the folder is absent)."""
    out: dict[str, tuple[str, dict]] = {}
    d = Path(archive_dir) if archive_dir else None
    if d is None or not d.is_dir():
        return out
    entries, key = KINDS[kind]
    for jp in sorted(d.glob(pattern)):
        check_sums(d, [jp])
        index = load_index(jp, kind)
        npz = str(jp.with_name(index["archive"]))
        check_sums(d, [npz])
        for e in index[entries]:
            out[e[key]] = (npz, e)
    return out


def kept_note(entry: dict) -> str:
    """What a restored dataset says the archive kept of it (its ``archived_as``)."""
    return "float32 of " + " ".join(entry["variables"])


def plain_attrs(attrs: dict) -> dict:
    """A dataset's attributes as JSON values (numpy scalars as Python ones)."""
    return {k: (v.item() if hasattr(v, "item") else v) for k, v in attrs.items()}
