"""An interim report of the power study: the per-scene table (power.report.table) over the
jobs its archive (power.store) holds with today's spec, headed with how many jobs and trials
that is and which jobs are missing; never the study's report (its verdicts need every job).
"""

from __future__ import annotations

import json

import xarray as xr

from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.studies.power import design, report, stats, store
from pipeclog.studies.power.store import PowerArchiveError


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
    """``design.against``, its error a PowerArchiveError."""
    try:
        return design.against(block, reference)
    except ValueError as err:
        raise PowerArchiveError(str(err)) from None


def interim(archive_dir, block: dict, seed: int = DEFAULT_SEED,
            reference: str | None = None) -> tuple[str, xr.Dataset]:
    """The per-scene table over the jobs archived with today's spec, headed with how many
    jobs and trials it holds and which jobs are missing; and its summary dataset. With
    ``reference``, every scene is paired against that setting (``against``)."""
    block = design.block_with_defaults(block)
    jobs_block = block
    if reference is not None:
        block = against(block, reference)
    srcs = store.sources(archive_dir)
    sets, missing = [], []
    all_jobs = design.jobs(jobs_block)  # the jobs the study asks for
    for sid, scene, chunk in all_jobs:
        job = design.job_id(sid, scene, chunk)
        spec = design.spec_of(jobs_block, sid, scene, chunk, seed)
        hit = store.source_of(srcs, job, spec)
        if hit:
            sets.append(store.restore(hit[0], job, spec))
        else:
            missing.append(job)
    if not sets:
        raise PowerArchiveError(f"{archive_dir}: holds no job of this block")
    res = stats.summarize(sets, block, partial=True)
    head = [
        "# Interim: the power study's archived jobs"
        + (f", paired against `{reference}`" if reference else ""),
        "",
        f"Not the study's report (its verdicts wait for every job): {len(sets)} of "
        f"{len(all_jobs)} jobs archived, {res.attrs['trials_of_asked']} trials. "
        f"Made by `pipeclog power-archive interim` ({res.attrs['source']}); "
        f"jobs from git {', '.join(c[:10] for c in json.loads(res.attrs['job_commits']))}.",
        "",
        "Missing: " + (_jobs_text(missing) if missing else "none") + ".",
        "",
        "",
    ]
    return "\n".join(head) + report.table(res), res
