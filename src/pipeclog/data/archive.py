"""The campaign archive: finished chunk files kept compactly in the repository, so a long
campaign can run in parts, on different machines, and be assembled (figures, checks) without
simulating again.

A *part* of a campaign (config key ``campaign.parts``) is a set of grid points of one or more
sweeps. When its chunks are finished, ``pack`` writes one archive for it,
``<campaign.archive>/<part>.npz``, with an index ``<part>.json`` (the chunk paths it holds, its
provenance) and a table ``<part>.tsv`` (J per point with its counts, interval and cost). On any
machine, the chunks the index lists are restored from the archive instead of being simulated:
the Snakemake rule ``restore_archive`` writes every chunk of the run that an archive holds in
one job (``restore_all``, about 0.05 s a chunk), and ``simulate`` makes only the others
(``pipeclog simulate-chunk --from-archive`` restores a single chunk, checked against the
options it would run with). A part stopped before
its end can leave a *checkpoint*: its finished chunks packed as ``<part>.checkpoint.npz``
(``pack`` on any chunk files); they are restored like any archived chunk, so the part's next
run simulates only the rest, and its archive, once written, holds them all (the checkpoint's
three files are then deleted).

What an archive keeps of a chunk (``KEEP_TRIAL``, ``KEEP_SAMPLE``): the per-trial variables
the figures, the checks and the health rule read, and the arch contacts (of spheres too: the
3D study's per-trial variables, its bed forces and its arch spheres); floating-point values
as float32 (7 significant digits: 1e-9 rad in an arch angle, 1e-7 relative in a force),
integers exactly; bulk contacts only at the points the part names (``bulk_at``: the figures'
force distributions read a few points), since at every point they would be most of the
archive. A restored chunk carries its
original provenance attributes, ``restored_from`` (the archive) and ``archived_as`` (what was
kept); the solver diagnostics an archive drops (residuals, sweep counts) are absent from it, and
its sweep dataset has them only for the chunks simulated in place. The archive's file format
and its checks are ``pipeclog.data.cache``'s (entries of kind ``chunk``).

    pipeclog archive pack --part NAME --output DIR/NAME.npz [--bulk-at JSON] CHUNK.nc ...
    pipeclog archive status --archive DIR --parts NAME ...
    pipeclog archive restore --archive DIR --chunks results/<name>/chunks
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from pipeclog.data import cache, io, points
from pipeclog.data.cache import CacheError as ArchiveError

# per-trial variables kept (the rest are solver diagnostics, recorded in the chunk files of the
# machine that ran them)
KEEP_TRIAL = (
    "outcome", "healthy", "settled", "final_converged", "remaining", "cap_hits",
    "h_p_i", "h_p_f", "phi_b", "t_clog", "t_end", "max_penetration", "release_speed",
    "max_speed_end", "arch_found", "arch_size", "arch_y", "theta_left", "theta_right", "t_f",
    "N_f_pp", "N_f_pw", "arch_contact_count", "bulk_contact_count",
    "disk_count",  # polydisperse chunks only
    # spheres (the 3D study's observable group)
    "order_S", "order_q6", "bed_fn_cv", "bed_fn_tail", "arch_spheres", "arch_wall_contacts",
    "bed_contact_count", "arch_sphere_count", "arch3_contact_count",
)
KEEP_SAMPLE = {"arch_contact": ("arch_fn", "arch_ft", "arch_kind", "arch_angle"),
               "bulk_contact": ("bulk_fn",),
               "trial_disk": ("disk_diameter",),
               "bed_contact": ("bed_fn_norm",),
               "arch_sphere": ("arch_sphere_x", "arch_sphere_y", "arch_sphere_z"),
               "arch3_contact": ("arch3_fn", "arch3_kind")}
COORDS = ("d", "D_over_d", "mu", "N")
COST = ("wall_seconds", "core_seconds", "cpu_seconds")


def chunk_key(chunk_path: str) -> str:
    """The archive key of a chunk: its path from ``chunks/`` on (the run name stays out, so
    an archive serves any checkout of the config)."""
    parts = Path(chunk_path).parts
    if "chunks" not in parts:
        raise ArchiveError(f"{chunk_path}: not a chunk path (results/<name>/chunks/...)")
    return "/".join(parts[parts.index("chunks") + 1:])


def _selected(ds, select: dict | None) -> bool:
    if not select:
        return False
    return all(any(points.same(float(ds[k]), v) for v in values)
               for k, values in select.items())


def pack(paths, output, part: str = "", bulk_at: dict | None = None,
         allow_dirty: bool = False) -> dict:
    """Write the archive of these chunk files (``output``: the .npz; the .json index and .tsv
    table beside it); returns the index. ``bulk_at``: {sweep: {coordinate: values}}, the
    points whose bulk contacts are kept. Chunks made from a checkout with uncommitted changes
    are refused unless ``allow_dirty``: an archive stands for committed code."""
    output = Path(output)
    bulk_at = bulk_at or {}
    arrays, entries = {}, []
    for i, path in enumerate(sorted(str(p) for p in paths)):
        ds = io.open_dataset(path, kind="chunk")
        cache.require_committed(path, ds.attrs, allow_dirty)
        keep_bulk = _selected(ds, bulk_at.get(str(ds.attrs.get("sweep", ""))))
        kept = [n for n in KEEP_TRIAL if n in ds and (keep_bulk or n != "bulk_contact_count")]
        kept += [n for s, names in KEEP_SAMPLE.items() if keep_bulk or s != "bulk_contact"
                 for n in names if n in ds]
        for n in kept:
            arrays[f"{i}/{n}"] = cache.packed(ds[n].values)
        arrays[f"{i}/trial"] = ds["trial"].values
        entries.append({
            "key": chunk_key(path),
            "coords": {k: ds[k].values.item() for k in COORDS},
            "cost": {k: float(ds[k]) for k in COST if k in ds},
            "attrs": cache.plain_attrs(ds.attrs),
            "variables": kept,
            "bulk": keep_bulk,
        })
    index = {
        "format": cache.FORMAT,
        "part": part,
        "archive": output.name,
        "chunks": entries,
        "bulk_at": bulk_at,
        "created_by": io.provenance_attrs("pipeclog campaign archive")["source"],
    }
    cache.write(output, index, arrays)
    io.write_text(points_table(entries, arrays), output.with_suffix(".tsv"))
    return index


def points_table(entries, arrays) -> str:
    """J per point of the archived chunks (tab-separated, the columns of the sweeps' tables;
    the cost as process CPU time per trial, steadier than wall time on a shared machine):
    the part's results at a glance, without restoring anything."""
    from pipeclog.stats.intervals import outcome_counts, wilson

    per = {}
    for i, e in enumerate(entries):
        c = e["coords"]
        key = (e["attrs"].get("sweep", ""), c["d"], c["D_over_d"], c["mu"], c["N"])
        o, h = arrays[f"{i}/outcome"], arrays[f"{i}/healthy"]
        acc = per.setdefault(key, {"o": [], "h": [], "cpu": 0.0})
        acc["o"].append(o)
        acc["h"].append(h)
        acc["cpu"] += e["cost"].get("cpu_seconds", np.nan)
    cols = ["sweep", "d_m", "D_over_d", "mu", "N", "n_trials", "n_clogged", "n_flowed",
            "n_undecided", "n_unhealthy", "J", "J_low", "J_high", "cpu_seconds_per_trial"]
    out = ["\t".join(cols)]
    for key in sorted(per):
        acc = per[key]
        o, h = np.concatenate(acc["o"]), np.concatenate(acc["h"])
        n = outcome_counts(o, h)
        k, dec = int(n["n_clogged"]), int(n["n_clogged"] + n["n_flowed"])
        lo, hi = wilson(k, dec) if dec else (np.nan, np.nan)
        row = [key[0], f"{key[1]:g}", f"{key[2]:g}", f"{key[3]:g}", str(key[4]),
               str(int(n["n_trials"])), str(k), str(int(n["n_flowed"])),
               str(int(n["n_undecided"])), str(int(n["n_unhealthy"])),
               f"{float(n['J']):.4f}", f"{float(lo):.4f}", f"{float(hi):.4f}",
               f"{acc['cpu'] / len(o):.4f}"]
        out.append("\t".join(row))
    return "\n".join(out) + "\n"


def load_index(path) -> dict:
    return cache.load_index(path, "chunk")


def chunk_sources(archive_dir) -> dict[str, str]:
    """{chunk key: archive .npz path} over every index in ``archive_dir`` (none if absent)."""
    return {key: npz for key, (npz, _) in cache.sources(archive_dir, "chunk").items()}


def restore(archive, chunk_path) -> xr.Dataset:
    """The chunk dataset at ``chunk_path`` as the archive keeps it."""
    archive = Path(archive)
    index = load_index(archive.with_suffix(".json"))
    key = chunk_key(chunk_path)
    pos = next((i for i, e in enumerate(index["chunks"]) if e["key"] == key), None)
    if pos is None:
        raise ArchiveError(f"{archive}: holds no chunk {key}")
    e = index["chunks"][pos]
    values = cache.entry_arrays(archive, str(pos), ["trial", *e["variables"]])
    c = e["coords"]
    ds = xr.Dataset(coords={"d": float(c["d"]), "D_over_d": float(c["D_over_d"]),
                            "mu": float(c["mu"]), "N": np.int32(c["N"]),
                            "trial": ("trial", values.pop("trial").astype(np.int32))})
    for n, v in values.items():
        spec = io.spec(n)
        ds[n] = (spec.dims, v.astype(np.dtype(spec.dtype)))
    for count, sample in io.ragged_pairs().items():
        if count in ds:
            ds[f"{sample}_instance"] = (sample, np.repeat(np.arange(ds.sizes["trial"]),
                                                          ds[count].values.astype(np.int64)))
    for k, v in e["cost"].items():
        ds[k] = float(v)
    ds.attrs = {**e["attrs"], "restored_from": f"{archive.name} (part {index['part']})",
                "archived_as": cache.kept_note(e)}
    return io.annotate(ds)


def restore_all(archive_dir, chunks_dir) -> tuple[int, int]:
    """Write every chunk the archives (and checkpoints) of ``archive_dir`` hold that
    ``chunks_dir`` lacks, each as :func:`restore` gives it (what the rule ``simulate``
    writes for it, byte for byte), in one process: ~0.1 s a chunk against ~2 s for a
    ``simulate-chunk --from-archive`` job. Returns (restored, already there)."""
    done = there = 0
    for key, npz in chunk_sources(archive_dir).items():
        target = Path(chunks_dir) / key
        if target.exists():
            there += 1
            continue
        io.write_dataset(restore(npz, target), target)
        done += 1
    return done, there
