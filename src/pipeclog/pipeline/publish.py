"""Publish a finished run: copy its figures and checks from ``results/<name>/`` into the
committed showcase (``figures/``, ``paper_checks/`` for config/config.yaml; the folders of
the config's ``publish`` key), with a manifest naming what made them.

The workflow never writes the showcase itself: the rules write under ``results/<name>/``
and only this step (``snakemake publish``) copies, so a fresh clone reruns everything, a
small config cannot overwrite the showcase, and a run of a clean checkout records a clean
commit. The manifest (``PUBLISHED.md`` in each destination folder) lists every file with the
run, the config files and the commit recorded by the datasets it comes from, and its SHA-256;
publishing one run keeps the rows of the others' files. Publishing refuses datasets made
from a dirty tree unless ``--allow-dirty``.

    pipeclog publish --name paper --configs config/config.yaml \\
        --datasets results/paper/sweeps/*.nc --pairs SRC DEST [SRC DEST ...]
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

MANIFEST = "PUBLISHED.md"


def showcase_paths(outputs, publish: dict) -> dict[str, str]:
    """{run output: showcase path} for the outputs a config publishes: files under a
    ``paper_checks/`` folder go to ``publish["checks"]``, the J tables (``tables/``) to its
    ``tables/`` folder, paper figures (not the per-sweep
    ``sweep_*`` ones) under ``figures/`` to ``publish["figures"]``, only those named in
    ``publish["files"]`` (file stems) if it is given; nothing for a config without
    ``publish``."""
    out = {}
    for p in outputs:
        parts, name = Path(p).parts, Path(p).name
        sub = ""
        if "paper_checks" in parts[:-1]:
            kind = "checks"
        elif "tables" in parts[:-1]:
            kind, sub = "checks", "tables/"
        elif "figures" in parts[:-1] and not name.startswith("sweep_"):
            kind = "figures"
        else:
            continue
        if kind in publish and ("files" not in publish or Path(p).stem in publish["files"]):
            out[str(p)] = f"{publish[kind]}/{sub}{name}"
    return out


def dataset_commits(paths) -> list[str]:
    """The distinct git commits recorded by the datasets (their ``git_commit`` attribute)."""
    import netCDF4

    commits = set()
    for p in paths:
        with netCDF4.Dataset(p) as nc:
            commits.add(str(getattr(nc, "git_commit", "unknown")))
    return sorted(commits)


def sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def publish(pairs, name, configs, datasets, allow_dirty=False) -> list[Path]:
    """Copy each ``(source, destination)``; write one manifest per destination folder.
    Returns the manifests written. Raises ``ValueError`` (before copying anything) for a
    missing source or datasets from a dirty tree."""
    pairs = [(Path(a), Path(b)) for a, b in pairs]
    missing = [str(a) for a, _ in pairs if not a.is_file()]
    if missing:
        raise ValueError(f"publish: missing outputs of the run {name!r}: {missing}")
    commits = dataset_commits(datasets)
    dirty = [c for c in commits if c.endswith("-dirty") or c == "unknown"]
    if dirty and not allow_dirty:
        raise ValueError(
            f"publish: the datasets of run {name!r} were made from {dirty} (not a clean "
            "commit); rerun from a clean checkout, or pass --allow-dirty to publish anyway"
        )
    folders: dict[Path, list[tuple[Path, Path]]] = {}
    for src, dest in pairs:
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = dest.with_name(f".{dest.name}.part")
        shutil.copyfile(src, tmp)
        os.replace(tmp, dest)
        folders.setdefault(dest.parent, []).append((src, dest))
    written = []
    config_text = ", ".join(f"`{c}`" for c in configs) or "-"
    commit_text = ", ".join(f"`{c}`" for c in commits) or "-"
    for folder, files in folders.items():
        manifest = folder / MANIFEST
        rows = _manifest_rows(manifest)  # other runs' files stay listed
        for src, dest in files:
            rows[dest.name] = (f"| `{dest.name}` | `{name}` | {config_text} | {commit_text} | "
                               f"`{src.as_posix()}` | `{sha256(dest)}` |")
        manifest.write_text("\n".join([*MANIFEST_HEAD, *(rows[k] for k in sorted(rows)), ""]))
        written.append(manifest)
    return written


MANIFEST_HEAD = (
    "# Published outputs",
    "",
    "Each file of this folder that `snakemake publish` copied from a finished run: the run,",
    "its config files, the commit its datasets record (`git_commit`), where it came from and",
    "its SHA-256. Regenerate one: check out the commit and run the config "
    "(`snakemake --cores 2 publish --configfile CONFIG`).",
    "",
    "| file | run | config | commit | from | sha256 |",
    "|---|---|---|---|---|---|",
)


def _manifest_rows(path: Path) -> dict[str, str]:
    """{file name: its row} of an existing manifest (none if absent)."""
    if not path.exists():
        return {}
    rows = {}
    for line in path.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[0].startswith("`") and cells[0] != "`file`":
            rows[cells[0].strip("`")] = line
    return rows
