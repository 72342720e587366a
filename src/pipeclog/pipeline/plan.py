"""What a run will do and what it will cost, before it starts.

:func:`plan` sorts the chunk files a target needs into those already on disk, those the
campaign's archive restores, and those to simulate, and prices the last from the measured
cost model (:mod:`pipeclog.pipeline.costs`): core-seconds, and a wall time on the cores
given. A chunk to simulate whose grid point and trials the archive holds under another
settings hash is *stale*: the engine or the sweep's settings changed since the archive was
made, so it is simulated afresh, and the plan counts and prices those apart. The workflow
prints :func:`describe` before its first job; ``pipeclog config validate --target`` prints
the same without running anything.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from pipeclog.pipeline import costs, grid

# the targets :func:`target_sweeps` knows; any other is priced as `all` (every sweep)
TARGETS = ("figures", "simulations", "paper_checks", "all", "publish")


@dataclass
class Plan:
    chunks: int = 0
    present: int = 0
    restored: int = 0
    simulate: list = field(default_factory=list)  # [(chunk path, projected core-seconds)]
    stale: dict = field(default_factory=dict)  # {sweep: (chunks, projected core-seconds)}
    verify_trials: int = 0

    @property
    def core_seconds(self) -> float:
        return sum(c for _, c in self.simulate)


def target_sweeps(config: dict, target: str, figure_sweeps=(), claim_sweeps=()) -> list[str]:
    """The sweeps a target reads: ``figures`` and ``publish`` the sweeps a figure reads
    (``figure_sweeps``: :func:`pipeclog.figures.sweeps_read`), each sweep drawn by its own
    figure, and every sweep when the checks run (the config has a sweep a claim reads);
    the other targets every sweep."""
    sweeps = config.get("sweeps", {})
    if target not in ("figures", "publish"):
        return list(sweeps)
    wanted = set(figure_sweeps)
    wanted |= {n for n, s in sweeps.items() if s.get("sweep_figure", True)}
    if set(claim_sweeps) & set(sweeps):
        wanted |= set(sweeps)  # the checks read every sweep of the config
    return [n for n in sweeps if n in wanted]


def plan(config: dict, sweeps, archived: dict, exists=os.path.exists, model=None,
         measured=None) -> Plan:
    """The plan for every chunk file of ``sweeps``; ``archived`` is
    :func:`pipeclog.data.archive.chunk_sources` of the config's archive (``{}`` for none, or
    when the run simulates from scratch)."""
    paths = [path for name in sweeps for path in grid.chunk_paths(config, name)]
    return price(config, paths, archived, exists, model, measured)


def measured_costs(archive_dir) -> dict[str, float]:
    """{chunk key without its settings hash: measured CPU seconds} over the archive's
    indexes: what each archived chunk cost when it was simulated (none if no archive)."""
    from pathlib import Path

    from pipeclog.data.archive import load_index

    out = {}
    for jp in sorted(Path(archive_dir).glob("*.json")) if archive_dir else []:
        for e in load_index(jp)["chunks"]:
            out[_unhashed(e["key"])] = float(e["cost"]["cpu_seconds"])
    return out


def price(config: dict, paths, archived: dict, exists=os.path.exists, model=None,
          measured=None) -> Plan:
    """The plan for these chunk files (``results/<name>/chunks/<sweep>/<hash>/<file>``). A
    chunk to simulate is priced by ``measured`` (:func:`measured_costs`: what the archive's
    copy of its point and trials cost) where it has one, else by the cost model."""
    from pipeclog.data.archive import chunk_key

    model = model or costs.load_cost_model((config.get("jobs") or {}).get("cost_file"))
    other = {_unhashed(k) for k in archived}
    p = Plan()
    for path in paths:
        p.chunks += 1
        if exists(path):
            p.present += 1
            continue
        key = chunk_key(path)
        if key in archived:
            p.restored += 1
            continue
        name = key.split("/", 1)[0]
        sweep = config["sweeps"][name]
        N, trials = _chunk_N_trials(path)
        per_trial = (costs.trial_cost_seconds(N, grid.accuracy_at(sweep, N), model)
                     * costs.cost_ratio(sweep))
        cost = model["job_overhead_seconds"] + (
            measured[_unhashed(key)] if measured and _unhashed(key) in measured
            else trials * per_trial)
        p.simulate.append((path, cost))
        if _unhashed(key) in other:
            n, c = p.stale.get(name, (0, 0.0))
            p.stale[name] = (n + 1, c + cost)
    return p


def dag_lines(jobs, config: dict, archived: dict, cores, measured=None) -> list[str]:
    """What the workflow's DAG will run (its jobs by rule; Snakemake's ``Job`` objects, or
    anything with ``.rule.name`` and ``.output``), priced: the lines the Snakefile prints
    before the first job. ``cores`` None: a cluster (no wall time projected)."""
    by_rule: dict[str, int] = {}
    chunks = []
    for job in jobs:
        name = job.rule.name
        by_rule[name] = by_rule.get(name, 0) + 1
        if name == "simulate":
            chunks.extend(str(o) for o in job.output)
    # a simulate job never makes an archived chunk (rule restore_archive does)
    p = price(config, chunks, archived, exists=lambda _: False, measured=measured)
    figures = sum(n for r, n in by_rule.items() if r.startswith("figure_") or r == "sweep_figure")
    rest = {r: n for r, n in by_rule.items()
            if not (r.startswith("figure_") or r == "sweep_figure")}
    parts = [f"{n} {r}" for r, n in sorted(rest.items(), key=lambda kv: -kv[1])]
    if figures:
        parts.append(f"{figures} figure")
    total = sum(by_rule.values())
    lines = [f"pipeclog: {total} {'job' if total == 1 else 'jobs'} to run ({', '.join(parts)})"]
    if p.simulate:
        wall = (f", about {_hours(wall_seconds(p, cores))} of wall time on {cores} "
                f"{'core' if cores == 1 else 'cores'}" if cores else "")
        lines.append(f"pipeclog: {len(p.simulate)} simulate jobs, projected at "
                     f"{_hours(p.core_seconds)} of core-time{wall} "
                     f"({_PRICED_BY})")
    for name, (n, c) in sorted(p.stale.items()):
        lines.append(_stale_line(name, n, c))
    return lines


_PRICED_BY = ("priced by the archive's measured costs, else by the cost model "
              "src/pipeclog/pipeline/costs.yaml")


def _stale_line(name: str, n: int, core_seconds: float) -> str:
    return (f"pipeclog: sweep {name}: {n} archived "
            f"{'chunk no longer matches' if n == 1 else 'chunks no longer match'} "
            "the settings hash (the engine or the sweep's settings changed since the "
            f"archive was made): simulated afresh, projected {_hours(core_seconds)} of "
            "core-time")


def wall_seconds(p: Plan, cores: int) -> float:
    """A projection of the simulations' wall time on ``cores`` cores: their core-time shared
    out, and never less than the dearest job."""
    if not p.simulate:
        return 0.0
    cores = max(1, int(cores))
    return max(p.core_seconds / min(cores, len(p.simulate)), max(c for _, c in p.simulate))


def describe(p: Plan, cores: int, target: str) -> list[str]:
    """The plan in a few lines, as the workflow prints it before its first job."""
    lines = [f"pipeclog: target {target!r} reads {p.chunks} chunk files: {p.present} on disk, "
             f"{p.restored} restored from the campaign's archive, {len(p.simulate)} to "
             "simulate"]
    if p.simulate:
        lines.append(
            f"pipeclog: the simulations are projected at {_hours(p.core_seconds)} of core-time, "
            f"about {_hours(wall_seconds(p, cores))} of wall time on {cores} "
            f"{'core' if cores == 1 else 'cores'} ({_PRICED_BY})")
    for name, (n, c) in sorted(p.stale.items()):
        lines.append(_stale_line(name, n, c))
    return lines


def _hours(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _unhashed(key: str) -> str:
    """A chunk key without its settings hash: ``<sweep>/<file>``."""
    parts = key.split("/")
    return "/".join([parts[0], *parts[2:]])


_CHUNK_FILE = re.compile(r"_N(?P<N>\d+)_t(?P<start>\d+)-(?P<stop>\d+)\.nc$")


def _chunk_N_trials(path: str) -> tuple[int, int]:
    """N and the trial count of a chunk file (``..._N<N>_t<start>-<stop>.nc``)."""
    m = _CHUNK_FILE.search(path)
    return int(m["N"]), int(m["stop"]) - int(m["start"])


def claim_sweeps(claims_path) -> set[str]:
    """The sweep names the published claims read (every ``sweep:`` value in the file)."""
    import yaml

    try:
        with open(claims_path) as f:
            doc = yaml.safe_load(f)
    except OSError:
        return set()
    found = set()

    def walk(x):
        if isinstance(x, dict):
            for k, v in x.items():
                if k == "sweep" and isinstance(v, str):
                    found.add(v)
                else:
                    walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)

    walk(doc)
    return found


__all__ = ["Plan", "TARGETS", "claim_sweeps", "dag_lines", "describe", "plan", "price",
           "target_sweeps", "wall_seconds"]
