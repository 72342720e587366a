"""Campaign parts (config key ``campaign.parts``): which grid points and chunks each part
holds, what it is projected to cost, and which of its points keep their bulk contacts in the
archive, and how far the campaign's archive has come (``status``). A part is a set of pieces,
each a sweep with an optional ``select`` of its coordinate values and a ``trial_range``; no
chunk belongs to two parts (``configs.check_config``).
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

from pipeclog.data import archive
from pipeclog.data.points import coordinate_key
from pipeclog.pipeline.costs import cost_ratio, load_cost_model, trial_cost_seconds
from pipeclog.pipeline.grid import accuracy_at, chunk_paths, chunk_ranges, points, trials_for


def part_points(sweep: dict, select: dict | None):
    """The sweep's grid points (D_over_d, mu, N) that a part's ``select`` keeps."""
    keep = {c: {coordinate_key(v) for v in values} for c, values in (select or {}).items()}
    for point in points(sweep):
        coords = dict(zip(("D_over_d", "mu", "N"), point, strict=True))
        if all(coordinate_key(coords[c]) in values for c, values in keep.items()):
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


# ------------------------------------------------------------ the campaign's archive
def _hash_of(key: str) -> str:
    """The settings hash in a chunk key (<sweep>/<hash>/<file>)."""
    return key.split("/")[1]


def _stale_hashes(index_path: Path, wanted) -> set[str]:
    """The settings hashes of the index's chunks that are not in ``wanted`` (none when
    ``wanted`` is None: nothing to compare with)."""
    if wanted is None:
        return set()
    return {_hash_of(e["key"]) for e in archive.load_index(index_path)["chunks"]} - set(wanted)


def status(archive_dir, parts, projected: dict | None = None,
           hashes: dict | None = None) -> str:
    """A line per part: archived (chunks, trials, CPU hours of its jobs' trials, the commit)
    or not yet (with its projected core-hours, if given); then the total left. ``hashes``
    ({part: settings hashes the config asks for}): an archive holding chunks of any other
    hash is *stale* (made with other engine settings, so never restored): said so, and
    counted as left."""
    lines, left = [], 0.0
    projected = projected or {}
    hashes = hashes or {}
    for part in parts:
        jp = Path(archive_dir) / f"{part}.json"
        stale = _stale_hashes(jp, hashes.get(part)) if jp.exists() else set()
        if stale:
            cost = projected.get(part)
            left += cost or 0.0
            lines.append(f"{part}: STALE archive (chunks of settings hash "
                         f"{', '.join(sorted(stale))}; the config asks for "
                         f"{', '.join(sorted(hashes[part]))}): it is never restored; delete "
                         f"{part}.npz, .json and .tsv and rerun the part"
                         + (f", ~{cost:.2f} core-hours projected" if cost is not None else ""))
            continue
        if not jp.exists():
            cost = projected.get(part)
            left += cost or 0.0
            cp = Path(archive_dir) / f"{part}.checkpoint.json"
            held = ""
            if cp.exists():
                old = _stale_hashes(cp, hashes.get(part))
                held = (f"; its checkpoint is STALE (settings hash {', '.join(sorted(old))}): "
                        "delete its three files" if old else
                        f"; its checkpoint holds {len(archive.load_index(cp)['chunks'])} "
                        "finished chunks")
            lines.append(f"{part}: not archived" + (f", ~{cost:.2f} core-hours projected"
                                                    if cost is not None else "") + held)
            continue
        index = archive.load_index(jp)
        _, trials, cpu_h = archived_totals(index)
        lines.append(f"{part}: archived, {len(index['chunks'])} chunks, {trials} trials, "
                     f"{cpu_h:.2f} CPU hours, made by {index['created_by']}")
    if projected:
        lines.append(f"left: ~{left:.1f} core-hours projected")
    return "\n".join(lines)


def archived_totals(index: dict) -> tuple[int, int, float]:
    """(chunks, trials, CPU hours of its jobs' trials) of an archived part's index."""
    chunks = index["chunks"]
    return (len(chunks), sum(_trials(e["key"]) for e in chunks),
            sum(e["cost"].get("cpu_seconds", 0.0) for e in chunks) / 3600)


def _trials(key: str) -> int:
    start, stop = Path(key).stem.rsplit("_t", 1)[1].split("-")
    return int(stop) - int(start)
