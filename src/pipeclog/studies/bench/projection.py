"""The bench's projections: what a config's simulations cost, from measured per-trial costs.

Costs are core-seconds per trial by preset and N (``costs[preset][N]``, measured by the
bench's workloads); a config's sweeps are priced point by point (its trials at each grid
point times the cost at that N, log-log interpolated: the SLURM runtimes' rule,
pipeline.costs.trial_cost_seconds), or from a finished run's Snakemake benchmark files.
``cost_model`` turns a bench run into the cost model file of the SLURM runtimes.
"""

from __future__ import annotations

import re
from pathlib import Path

from pipeclog.pipeline import configs, grid
from pipeclog.pipeline.costs import cost_ratio, load_cost_model, trial_cost_seconds

REPO = Path(__file__).resolve().parents[4]


def sweep_points(cfg):
    """(N, D_over_d, mu, trials, jobs) of every grid point of a config's sweeps (a config as
    `pipeline.configs.load_config` gives it, defaults filled in)."""
    out = []
    for sweep in (cfg.get("sweeps") or {}).values():
        for N in sweep["N"]:
            for Dd in sweep["D_over_d"]:
                for mu in sweep["mu"]:
                    t = grid.trials_at(sweep, Dd, mu, N)  # with any trials the decide loop added
                    jobs = len(grid.chunk_ranges(sweep, N, Dd, mu))
                    out.append((int(N), float(Dd), float(mu), t, jobs))
    return out


def load_config(path):
    """A config as the workflow runs it: validated, defaults filled, and the decide loop's
    trials file (``decide.trials_file``, relative to the working directory) merged."""
    cfg = configs.load_config(path)
    trials_file = (cfg.get("decide") or {}).get("trials_file")
    return configs.apply_decided(cfg, trials_file) if trials_file else cfg


def _cost(cost_per_N, N):
    """Seconds per trial at N from measured sizes (log-log interpolation, and extrapolation
    with the slope of the last two sizes): the SLURM runtimes' rule,
    ``pipeline.costs.trial_cost_seconds``."""
    return trial_cost_seconds(N, "measured", {"seconds_per_trial": {"measured": cost_per_N},
                                                   "ratio_to_paper": {}})


def presets_of(cfg_path):
    cfg = load_config(cfg_path)
    return {grid.accuracy_at(sw, N) for sw in (cfg.get("sweeps") or {}).values()
            for N in sw.get("N", [])}


def project(cfg_path, costs, accuracy=None):
    """(core-seconds of a config's trials, number of simulation jobs) from per-N costs of
    each sweep's preset at that N (``costs[preset][N]``, ``grid.accuracy_at``) times its
    ``cost_ratio``
    (``pipeline.costs.cost_ratio``), or of the preset ``accuracy`` for every sweep. Job start-up
    (`job_overhead`) comes on top per job; plotting is not included."""
    cfg = load_config(cfg_path)
    total = 0.0
    jobs = 0
    for sweep in (cfg.get("sweeps") or {}).values():
        ratio = 1.0 if accuracy else cost_ratio(sweep)
        for N, _Dd, _mu, t, nj in sweep_points({"sweeps": {"s": sweep}}):
            cost = costs[accuracy or grid.accuracy_at(sweep, N)]
            total += _cost(cost, N) * t * ratio
            jobs += nj
    return total, jobs


_CHUNK_NAME = re.compile(
    r"d(?P<d>[0-9.e+-]+)_Dd(?P<Dd>[0-9.e+-]+)_mu(?P<mu>[0-9.e+-]+)_N(?P<N>\d+)"
    r"_t(?P<a>\d+)-(?P<b>\d+)\.tsv$")


def run_point_costs(results, run_cfg_path, job_s):
    """Measured core-seconds per trial of every grid point of a finished workflow run: the
    cpu_time of each simulate job's Snakemake benchmark file
    (``results/<name>/benchmarks/simulate/<sweep>/<hash>/d.._t<a>-<b>.tsv``), less the
    job start-up `job_s`, over its trials. Returns ({(d, D/d, mu, N): (seconds per trial,
    preset)}, total core-seconds of the jobs, jobs)."""
    root = Path(results) / "benchmarks" / "simulate"
    if not root.is_dir():
        raise FileNotFoundError(f"--from-run {results}: no {root} (run the workflow first)")
    sweeps = configs.load_config(run_cfg_path)["sweeps"]
    sums = {}
    total = 0.0
    jobs = 0
    for f in sorted(root.glob("*/*/*.tsv")):
        m = _CHUNK_NAME.search(f.name)
        sweep = f.parent.parent.name
        if not m or sweep not in sweeps:
            continue
        pre = grid.accuracy_at(sweeps[sweep], int(m["N"]))
        lines = f.read_text().splitlines()
        header, values = lines[0].split("\t"), lines[-1].split("\t")
        cpu = float(values[header.index("cpu_time")])
        trials = int(m["b"]) - int(m["a"])
        # a point simulated by sweeps of different presets keeps the first preset read
        key = (float(m["d"]), float(m["Dd"]), float(m["mu"]), int(m["N"]))
        c, t, first = sums.get(key, (0.0, 0, pre))
        if first == pre:
            sums[key] = (c + max(cpu - job_s, 0.0), t + trials, pre)
        total += cpu
        jobs += 1
    if not jobs:
        raise ValueError(f"--from-run {results}: no simulate benchmark files of the sweeps of "
                         f"{run_cfg_path} under {root}")
    per_point = {k: (c / t, pre) for k, (c, t, pre) in sums.items() if t}
    return per_point, total, jobs


def project_from_run(cfg_path, costs, per_point, accuracy=None):
    """Core-seconds of a config's trials priced point by point from a run's measured costs
    (`run_point_costs`), converted to each sweep's preset by the per-N ratio of the presets'
    costs (``costs``), or to the preset ``accuracy`` for every sweep; points the run did not
    simulate are priced per N. Returns (core-seconds, share of the trials priced from the
    run)."""
    cfg = load_config(cfg_path)
    total = 0.0
    measured = 0
    trials = 0
    for sweep in (cfg.get("sweeps") or {}).values():
        d = float(sweep["d"])
        for N, Dd, mu, t, _ in sweep_points({"sweeps": {"s": sweep}}):
            target = accuracy or grid.accuracy_at(sweep, N)
            hit = per_point.get((d, Dd, mu, N))
            if hit and hit[1] in costs and target in costs:
                total += t * hit[0] * _cost(costs[target], N) / _cost(costs[hit[1]], N)
                measured += t
            else:
                total += t * _cost(costs[target], N)
            trials += t
    return total, measured / max(trials, 1)




def cost_model(out, ratio_to_paper=None) -> dict:
    """The measured per-trial costs of a bench run (``measure.run``'s dict) as a cost model
    for the SLURM runtimes (the format of src/pipeclog/pipeline/costs.yaml, read by
    ``pipeclog.pipeline.costs.load_cost_model``; a config uses it through
    ``jobs.cost_file``). Presets the run did not measure keep the shipped model's ratio to the
    paper preset."""
    from datetime import date

    from pipeclog.data.io import git_commit

    per = {name: {int(N): float(c) for N, c in sorted(cost.items())}
           for name, cost in sorted(out["cost_per_trial_by_N_and_preset"].items())}
    ratios = ratio_to_paper if ratio_to_paper is not None else load_cost_model().get(
        "ratio_to_paper", {})
    m = out["machine"]
    return dict(
        source=f"pipeclog bench, {date.today().isoformat()}, commit {git_commit()}, "
               f"{m['processor']}, {m['cores']} cores",
        job_overhead_seconds=float(out["job_overhead_seconds"]),
        seconds_per_trial=per,
        ratio_to_paper={k: float(v) for k, v in ratios.items() if k not in per},
    )
