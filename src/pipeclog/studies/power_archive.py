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
the rest.

What is kept of a job: every per-trial variable (``convergence.PER_TRIAL``) as float32 (the
outcomes and counts exactly; 7 significant digits of phi_b, h_p_i, theta), the trial indices,
the scene's coordinates and the CPU and wall seconds exactly. A restored job carries its
original attributes (the commit and settings it was made with) plus ``restored_from`` and
``archived_as``.

A study stopped half way can be read before it ends: ``interim`` restores every job the
archive holds with today's spec and writes the per-scene table of ``power.table`` over the
pairs there are, headed with what is still missing (never the study's report: its verdicts
need every job).

    python -m pipeclog.studies.power_archive pack --archive DIR JOB.nc ...
    python -m pipeclog.studies.power_archive status --archive DIR --block JSON [--seed S]
    python -m pipeclog.studies.power_archive interim --archive DIR --block JSON --table OUT.md
        [--reference SETTING]   (pair against another setting, e.g. the paper preset)
"""

from __future__ import annotations

import argparse
import json
import sys
import zipfile
from pathlib import Path

import numpy as np
import xarray as xr

from pipeclog.data import io
from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.studies import convergence, power

FORMAT = 1
COST = ("cpu_seconds", "wall_seconds")


class PowerArchiveError(ValueError):
    """An archive that is missing, corrupt, or does not hold the job asked for."""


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
    return power.job_id(sid, scene, chunk)


def load_index(path) -> dict:
    path = Path(path)
    try:
        index = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise PowerArchiveError(f"{path}: cannot be read as a power archive index ({err})") \
            from err
    if index.get("format") != FORMAT:
        raise PowerArchiveError(f"{path}: power archive format {index.get('format')!r}, "
                                f"expected {FORMAT}")
    return index


def _read(npz: Path) -> tuple[dict, dict]:
    """(index, {key: array}) of an archive, or empty ones if it does not exist."""
    jp = npz.with_suffix(".json")
    if not npz.exists() and not jp.exists():
        return {}, {}
    index = load_index(jp)
    try:
        with np.load(npz) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile) as err:
        raise PowerArchiveError(f"{npz}: corrupt or incomplete ({type(err).__name__}: {err}); "
                                "check it out again from git") from err
    return index, arrays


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
        commit = str(ds.attrs.get("git_commit", "unknown"))
        if not allow_dirty and (commit.endswith("-dirty") or commit == "unknown"):
            raise PowerArchiveError(f"{path}: made by git {commit}, not a committed checkout "
                                    "(rerun from a clean one, or --allow-dirty)")
        by_setting.setdefault(str(ds.attrs["setting"]), []).append((_job_of(path, ds), ds))
    written = []
    for sid, sets in sorted(by_setting.items()):
        npz = archive_dir / f"{sid}.npz"
        index, old = _read(npz)
        entries = {e["job"]: (e, {n: old[f"{e['job']}/{n}"] for n in ["trial", *e["variables"]]})
                   for e in index.get("jobs", [])}
        for job, ds in sets:
            names = [n for n in convergence.PER_TRIAL if n in ds]
            values = {"trial": ds["trial"].values.astype(np.int64)}
            values.update({n: ds[n].values[0].astype(np.float32) for n in names})
            entries[job] = ({
                "job": job,
                "spec": _spec_text(ds.attrs["spec"]),
                "scene": {"index": int(ds["scene"].values[0]),
                          "D_over_d": float(ds["D_over_d"].values[0]),
                          "mu": float(ds["mu"].values[0])},
                "cost": {k: float(ds[k].values[0]) for k in COST},
                "attrs": {k: (v.item() if hasattr(v, "item") else v)
                          for k, v in ds.attrs.items()},
                "variables": names,
            }, values)
        arrays = {f"{job}/{n}": v for job, (_, vals) in entries.items() for n, v in vals.items()}
        new_index = {
            "format": FORMAT,
            "setting": sid,
            "archive": npz.name,
            "jobs": [entries[j][0] for j in sorted(entries)],
            "created_by": io.provenance_attrs("pipeclog power archive")["source"],
        }
        archive_dir.mkdir(parents=True, exist_ok=True)
        tmp = npz.with_name(f".{npz.name}.part")
        try:
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, **arrays)
            tmp.replace(npz)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        io.write_text(json.dumps(new_index, indent=1, sort_keys=True) + "\n",
                      npz.with_suffix(".json"))
        written.append(npz)
    return written


def sources(archive_dir) -> dict[str, tuple[str, str]]:
    """{job id: (archive .npz, the spec it was made with)} over ``archive_dir`` (none if the
    directory is absent or empty)."""
    out: dict[str, tuple[str, str]] = {}
    d = Path(archive_dir) if archive_dir else None
    if d is None or not d.is_dir():
        return out
    for jp in sorted(d.glob("*.json")):
        index = load_index(jp)
        npz = str(jp.with_name(index["archive"]))
        for e in index["jobs"]:
            out[e["job"]] = (npz, e["spec"])
    return out


def source_of(srcs: dict, job: str, spec: dict) -> list[str]:
    """[the archive] holding ``job`` made with exactly ``spec``, or [] (absent or stale)."""
    hit = srcs.get(job)
    return [hit[0]] if hit is not None and hit[1] == _spec_text(spec) else []


def job_source(srcs: dict, block: dict, jobs: dict, job: str, seed: int) -> list[str]:
    """``source_of`` for the rule power_chunk: ``job`` an id of ``jobs`` ({id: (setting,
    scene, chunk)}), its spec the one ``block`` asks for with ``seed``."""
    return source_of(srcs, job, power.spec_of(block, *jobs[job], seed))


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
    ds = xr.Dataset(coords={
        "scene": ("scene", np.array([sc["index"]], dtype=np.int64)),
        "trial": ("trial", values.pop("trial").astype(np.int64)),
        "D_over_d": ("scene", np.array([sc["D_over_d"]])),
        "mu": ("scene", np.array([sc["mu"]])),
    })
    for n, v in values.items():
        ds[n] = (("scene", "trial"), v.astype(np.float64)[None, :])
    for k in COST:
        ds[k] = ("scene", np.array([e["cost"][k]]))
    convergence._units(ds)
    ds.attrs = {**e["attrs"], "restored_from": archive.name,
                "archived_as": "float32 of " + " ".join(e["variables"])}
    return ds


def status(archive_dir, block: dict, seed: int = DEFAULT_SEED) -> str:
    """Per setting: the jobs the archive holds with today's spec, the stale ones, the rest."""
    block = power.block_with_defaults(block)
    srcs = sources(archive_dir)
    rows = {}
    for sid, scene, chunk in power.jobs(block):
        job = power.job_id(sid, scene, chunk)
        spec = power.spec_of(block, sid, scene, chunk, seed)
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


def _jobs_text(jobs) -> str:
    """Job ids grouped by setting and scene: 'paper/scene4 chunks 1-21; fast/scene0 chunk 3'."""
    by: dict = {}
    for j in jobs:
        head, chunk = j.rsplit("-chunk", 1)
        by.setdefault(head, []).append(int(chunk))
    out = []
    for head, cs in by.items():
        cs = sorted(cs)
        runs, start = [], cs[0]
        for a, b in zip(cs, cs[1:] + [None], strict=True):
            if b != a + 1:
                runs.append(f"{start}" if start == a else f"{start}-{a}")
                start = b
        out.append(f"{head} chunk{'s' if len(cs) > 1 else ''} {', '.join(runs)}")
    return "; ".join(out)


def against(block: dict, reference: str) -> dict:
    """``power.against``, its error a PowerArchiveError."""
    try:
        return power.against(block, reference)
    except ValueError as err:
        raise PowerArchiveError(str(err)) from None


def interim(archive_dir, block: dict, seed: int = DEFAULT_SEED,
            reference: str | None = None) -> tuple[str, xr.Dataset]:
    """The per-scene table over the jobs archived with today's spec, headed with how many
    jobs and trials it holds and which jobs are missing; and its summary dataset. With
    ``reference``, every scene is paired against that setting (``against``)."""
    block = power.block_with_defaults(block)
    jobs_block = block
    if reference is not None:
        block = against(block, reference)
    srcs = sources(archive_dir)
    sets, missing = [], []
    all_jobs = power.jobs(jobs_block)  # the jobs the study asks for
    for sid, scene, chunk in all_jobs:
        job = power.job_id(sid, scene, chunk)
        spec = power.spec_of(jobs_block, sid, scene, chunk, seed)
        hit = source_of(srcs, job, spec)
        if hit:
            sets.append(restore(hit[0], job, spec))
        else:
            missing.append(job)
    if not sets:
        raise PowerArchiveError(f"{archive_dir}: holds no job of this block")
    res = power.summarize(sets, block, partial=True)
    head = [
        "# Interim: the power study's archived jobs"
        + (f", paired against `{reference}`" if reference else ""),
        "",
        f"Not the study's report (its verdicts wait for every job): {len(sets)} of "
        f"{len(all_jobs)} jobs archived, {res.attrs['trials_of_asked']} trials. "
        f"Made by `python -m pipeclog.studies.power_archive interim` ({res.attrs['source']}); "
        f"jobs from git {', '.join(c[:10] for c in json.loads(res.attrs['job_commits']))}.",
        "",
        "Missing: " + (_jobs_text(missing) if missing else "none") + ".",
        "",
        "",
    ]
    return "\n".join(head) + power.table(res), res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeclog.studies.power_archive",
                                 description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("pack", help="add job datasets to the setting archives")
    p.add_argument("--archive", required=True, help="archive directory (config power.archive)")
    p.add_argument("--allow-dirty", action="store_true",
                   help="accept jobs made from a checkout with uncommitted changes")
    p.add_argument("jobs", nargs="+", help="job datasets (.nc) of rule power_chunk")
    s = sub.add_parser("status", help="which jobs of a power block are archived")
    s.add_argument("--archive", required=True, help="archive directory (config power.archive)")
    s.add_argument("--block", required=True, help="JSON of the config's power block")
    s.add_argument("--seed", type=int, default=DEFAULT_SEED, help="the config's seed")
    t = sub.add_parser("interim", help="per-scene table over the archived jobs (a study "
                                       "not yet finished)")
    t.add_argument("--archive", required=True, help="archive directory (config power.archive)")
    t.add_argument("--block", required=True, help="JSON of the config's power block")
    t.add_argument("--seed", type=int, default=DEFAULT_SEED, help="the config's seed")
    t.add_argument("--table", required=True, help="markdown file to write")
    t.add_argument("--reference", help="pair every scene against this setting instead of the "
                                       "study's reference (e.g. paper)")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "pack":
            skipped: list = []
            for npz in pack(a.jobs, a.archive, allow_dirty=a.allow_dirty, skipped=skipped):
                print(npz)
            if skipped:
                print(f"left out {len(skipped)} job(s) restored from the archive",
                      file=sys.stderr)
        elif a.cmd == "interim":
            text, _ = interim(a.archive, json.loads(a.block), a.seed, a.reference)
            io.write_text(text, a.table)
        else:
            print(status(a.archive, json.loads(a.block), a.seed))
    except PowerArchiveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
