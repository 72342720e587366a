"""The power study's archive: finished jobs kept compactly in the repository, so the study
(hours of CPU time: pipeclog.studies.power) can run over several sessions and machines, and its
report be made again without simulating.

One archive per setting, ``<power.archive>/<setting>.npz`` with its index ``<setting>.json``:
for every job it holds (a job: one setting, one scene, one chunk of trials), its spec (what
decides its numbers: engine settings, scene, trial indices, seed), its provenance attributes
and its cost. The rule ``power_chunk`` restores a job from the archive (``restore``) when the
archive holds it *with the spec the config asks for today*; a job whose spec changed (a
preset's settings changed, say) is stale: it is simulated again and the next ``pack``
replaces its entry. ``pack`` merges: it adds or replaces the jobs it is given and keeps the
others, so a study stopped half way packs what it finished, and its next run simulates only
the rest (``status`` says which jobs are archived, stale or missing).

What is kept of a job: every per-trial variable (``runner.PER_TRIAL``) as float32 (the
outcomes and counts exactly; 7 significant digits of phi_b, h_p_i, theta), the trial indices,
the scene's coordinates and the CPU and wall seconds exactly. A restored job carries its
original attributes (the commit and settings it was made with) plus ``restored_from`` and
``archived_as``. A study stopped half way is read before it ends by power.interim.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from pipeclog.data import cache, io
from pipeclog.data.cache import CacheError as PowerArchiveError
from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.studies import runner
from pipeclog.studies.power import design

COST = ("cpu_seconds", "wall_seconds")
__all__ = ["PowerArchiveError", "load_index", "pack", "restore", "source_of", "sources",
           "status"]  # PowerArchiveError: data.cache's error (missing, corrupt, not the job)


def _spec_text(spec) -> str:
    """A spec in one canonical form (its JSON with sorted keys), whatever it came from."""
    if isinstance(spec, str):
        spec = json.loads(spec)
    return json.dumps(spec, sort_keys=True, separators=(",", ":"))


def _job_of(path: str, ds: xr.Dataset) -> str:
    """The job id of a job file, from its path (rule power_chunk writes jobs/<id>.nc, the id
    being <setting>/scene<k>-chunk<c>), checked against the dataset's own attributes."""
    p = Path(path)
    sid, stem = p.parent.name, p.stem
    spec = json.loads(ds.attrs["spec"])
    try:
        scene, chunk = (int(x) for x in stem.removeprefix("scene").split("-chunk"))
    except ValueError:
        raise PowerArchiveError(f"{path}: not named <setting>/scene<k>-chunk<c>.nc as rule "
                                "power_chunk names a job") from None
    if sid != str(ds.attrs["setting"]) or scene != int(spec["scene_index"]):
        raise PowerArchiveError(f"{path}: its name does not match its dataset (setting "
                                f"{ds.attrs['setting']}, scene {spec['scene_index']})")
    return design.job_id(sid, scene, chunk)


def load_index(path) -> dict:
    """A setting archive's index ``<setting>.json``, its format checked."""
    return cache.load_index(path, "job")


def _read(npz: Path) -> tuple[dict, dict]:
    """(index, {key: array}) of an archive, or empty ones if it does not exist."""
    jp = npz.with_suffix(".json")
    if not npz.exists() and not jp.exists():
        return {}, {}
    return load_index(jp), cache.read_arrays(npz)


def pack(paths, archive_dir, allow_dirty: bool = False, skipped: list | None = None
         ) -> list[Path]:
    """Add the job datasets ``paths`` to the archives in ``archive_dir`` (one per setting),
    replacing entries of the same job, keeping the others. Jobs made from a checkout with
    uncommitted changes are refused unless ``allow_dirty``. A job restored from an archive
    (attribute ``restored_from``) is already archived and is left out (appended to
    ``skipped``), so packing every job file of a run adds only the ones it simulated.
    Returns the archives written."""
    archive_dir = Path(archive_dir)
    by_setting: dict[str, list[tuple[str, xr.Dataset]]] = {}
    for path in sorted(str(p) for p in paths):
        try:
            ds = xr.load_dataset(path)
        except (OSError, ValueError) as err:
            raise PowerArchiveError(f"{path}: cannot be read as a power job ({err})") from err
        if "spec" not in ds.attrs or "setting" not in ds.attrs:
            raise PowerArchiveError(f"{path}: not a power job dataset (no spec or setting)")
        if "restored_from" in ds.attrs:
            if skipped is not None:
                skipped.append(path)
            continue
        cache.require_committed(path, ds.attrs, allow_dirty)
        by_setting.setdefault(str(ds.attrs["setting"]), []).append((_job_of(path, ds), ds))
    written = []
    for sid, sets in sorted(by_setting.items()):
        npz = archive_dir / f"{sid}.npz"
        index, old = _read(npz)
        entries = {e["job"]: (e, {n: old[f"{e['job']}/{n}"] for n in ["trial", *e["variables"]]})
                   for e in index.get("jobs", [])}
        for job, ds in sets:
            names = [n for n in runner.PER_TRIAL if n in ds]
            values = {"trial": ds["trial"].values.astype(np.int64)}
            values.update({n: cache.packed(ds[n].values[0]) for n in names})
            entries[job] = ({
                "job": job,
                "spec": _spec_text(ds.attrs["spec"]),
                "scene": {"index": int(ds["scene"].values[0]),
                          "D_over_d": float(ds["D_over_d"].values[0]),
                          "mu": float(ds["mu"].values[0])},
                "cost": {k: float(ds[k].values[0]) for k in COST},
                "attrs": cache.plain_attrs(ds.attrs),
                "variables": names,
            }, values)
        arrays = {f"{job}/{n}": v for job, (_, vals) in entries.items() for n, v in vals.items()}
        new_index = {
            "format": cache.FORMAT,
            "setting": sid,
            "archive": npz.name,
            "jobs": [entries[j][0] for j in sorted(entries)],
            "created_by": io.provenance_attrs("pipeclog power archive")["source"],
        }
        cache.write(npz, new_index, arrays)
        written.append(npz)
    return written


def sources(archive_dir) -> dict[str, tuple[str, str]]:
    """{job id: (archive .npz, the spec it was made with)} over ``archive_dir`` (none if the
    directory is absent or empty)."""
    return {job: (npz, e["spec"]) for job, (npz, e) in cache.sources(archive_dir, "job").items()}


def source_of(srcs: dict, job: str, spec: dict) -> list[str]:
    """[the archive] holding ``job`` made with exactly ``spec``, or [] (absent or stale)."""
    hit = srcs.get(job)
    return [hit[0]] if hit is not None and hit[1] == _spec_text(spec) else []


def job_source(srcs: dict, block: dict, jobs: dict, job: str, seed: int) -> list[str]:
    """``source_of`` for the rule power_chunk: ``job`` an id of ``jobs`` ({id: (setting,
    scene, chunk)}), its spec the one ``block`` asks for with ``seed``."""
    return source_of(srcs, job, design.spec_of(block, *jobs[job], seed))


def restore(archive, job: str, spec: dict) -> xr.Dataset:
    """The job's dataset as the archive keeps it; refused if the archive holds the job with
    another spec than ``spec`` (its numbers would not be the ones asked for)."""
    archive = Path(archive)
    index, arrays = _read(archive)
    e = next((e for e in index.get("jobs", []) if e["job"] == job), None)
    if e is None:
        raise PowerArchiveError(f"{archive}: holds no job {job}")
    if e["spec"] != _spec_text(spec):
        raise PowerArchiveError(f"{archive}: job {job} was made with another spec (stale)")
    try:
        values = {n: arrays[f"{job}/{n}"] for n in ["trial", *e["variables"]]}
    except KeyError as err:
        raise PowerArchiveError(f"{archive}: job {job} incomplete ({err}); check it out again "
                                "from git") from err
    sc = e["scene"]
    trial = values.pop("trial")
    ds = runner.dataset([sc["index"]], trial, [sc["D_over_d"]], [sc["mu"]],
                        {n: v.astype(np.float64)[None, :] for n, v in values.items()},
                        *([e["cost"][k]] for k in COST))
    ds.attrs = {**e["attrs"], "restored_from": archive.name, "archived_as": cache.kept_note(e)}
    return ds


def status(archive_dir, block: dict, seed: int = DEFAULT_SEED) -> str:
    """Per setting: the jobs the archive holds with today's spec, the stale ones, the rest."""
    block = design.block_with_defaults(block)
    srcs = sources(archive_dir)
    rows = {}
    for sid, scene, chunk in design.jobs(block):
        job = design.job_id(sid, scene, chunk)
        spec = design.spec_of(block, sid, scene, chunk, seed)
        kind = ("archived" if source_of(srcs, job, spec)
                else "stale" if job in srcs else "missing")
        r = rows.setdefault(sid, {"archived": 0, "stale": 0, "missing": 0})
        r[kind] += 1
    lines = [f"{sid}: {r['archived']} of {sum(r.values())} jobs archived"
             + (f", {r['stale']} stale (other settings: simulated again)" if r["stale"] else "")
             for sid, r in rows.items()]
    left = sum(r["stale"] + r["missing"] for r in rows.values())
    lines.append(f"left: {left} jobs to simulate")
    return "\n".join(lines)
