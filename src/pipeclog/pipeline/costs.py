"""What a run costs before it starts: the measured cost model (``costs.yaml``: seconds per
trial by preset and N, the job start-up) -> core-seconds per trial and chunk, and the SLURM
runtime a chunk job asks for.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from pipeclog.pipeline.grid import ConfigError, accuracy_at


def runtime_minutes(config: dict, wildcards) -> int:
    """The SLURM runtime (min) of one simulate job, from the measured cost of a trial:

        runtime = max(floor, safety x (start-up + trials x cost(N, preset) x scale)
                                      / (threads x 0.9 if threads > 1))

    ``cost(N, preset)``: core-seconds per trial measured by ``pipeclog bench`` for the sweep's
    preset at N (``accuracy_at``, ``trial_cost_seconds``; src/pipeclog/pipeline/costs.yaml,
    or the file ``jobs.cost_file`` names), start-up the bench's measured job overhead; 0.9
    the measured parallel efficiency of a batch (92-94% on 2 cores). Config keys (all optional):
    ``jobs.runtime_safety`` (default 3: the bench prices one D/d per N, other D/d cost up to
    1.7x more at N = 500, and the same machine ran 1.8x slower on some days, BENCHMARKS.md),
    ``jobs.runtime_floor_minutes`` (default 5), ``jobs.runtime_scale`` (default 1: how much
    slower than the measuring machine the cluster's nodes are)."""
    jobs = config.get("jobs") or {}
    sweep = (config.get("sweeps") or {}).get(getattr(wildcards, "sweep", None)) or {}
    accuracy = accuracy_at(sweep, int(wildcards.N))
    trials = int(wildcards.stop) - int(wildcards.start)
    threads = max(1, int(jobs.get("threads", 1)))
    model = load_cost_model(jobs.get("cost_file"))
    per_trial = trial_cost_seconds(int(wildcards.N), accuracy, model) * cost_ratio(sweep)
    per_trial *= float(jobs.get("runtime_scale", 1.0))
    seconds = model["job_overhead_seconds"] + trials * per_trial / (
        threads * 0.9 if threads > 1 else 1.0)
    safety = float(jobs.get("runtime_safety", 3.0))
    floor = float(jobs.get("runtime_floor_minutes", 5.0))
    return max(math.ceil(floor), math.ceil(safety * seconds / 60.0))


COST_MODEL = Path(__file__).with_name("costs.yaml")


def load_cost_model(path=None) -> dict:
    """The measured cost model (``costs.yaml`` format: ``seconds_per_trial`` by preset and N,
    ``job_overhead_seconds``, ``ratio_to_paper`` for presets priced from the paper one's):
    ``path`` (relative to the working directory), or the one shipped with the package."""
    f = Path(path) if path else COST_MODEL
    try:
        model = yaml.safe_load(f.read_text()) or {}
    except OSError as err:
        raise ConfigError(f"config key jobs.cost_file: {str(f)!r} cannot be read "
                          f"({err.strerror})") from None
    per = model.get("seconds_per_trial")
    if not isinstance(per, dict) or not per or not all(
        isinstance(c, dict) and len(c) >= 2 for c in per.values()
    ):
        raise ConfigError(f"cost model {str(f)!r}: seconds_per_trial must map each preset to "
                          "its cost at two or more N, {N: seconds}")
    model.setdefault("job_overhead_seconds", 0.0)
    model.setdefault("ratio_to_paper", {})
    return model


def cost_ratio(sweep: dict) -> float:
    """The sweep's measured cost over its preset's (``cost_ratio``, default 1): engine
    overrides the cost model has no figures for (e.g. the paper preset with the fast
    preset's deposition) are priced as the preset times it."""
    return float(sweep.get("cost_ratio", 1.0))


def trial_cost_seconds(N: int, accuracy: str = "paper", model: dict | None = None) -> float:
    """Core-seconds of one trial of N disks with the ``accuracy`` preset, from the measured
    costs per N (log-log interpolation; beyond the largest N measured, the slope of the last
    two; below the smallest, that one's cost). A preset without figures of its own is the
    paper preset times ``ratio_to_paper``; an unknown one costs as the dearest measured."""
    model = model or load_cost_model()
    per = model["seconds_per_trial"]
    ratio = 1.0
    if accuracy not in per:
        if accuracy in model["ratio_to_paper"] and "paper" in per:
            accuracy, ratio = "paper", float(model["ratio_to_paper"][accuracy])
        else:
            accuracy = max(per, key=lambda k: max(per[k].values()))
    cost = {int(n): float(c) for n, c in per[accuracy].items()}
    if int(N) in cost:
        return ratio * cost[int(N)]
    Ns = np.array(sorted(cost), float)
    cs = np.array([cost[int(n)] for n in Ns])
    if N > Ns[-1]:
        slope = np.log(cs[-1] / cs[-2]) / np.log(Ns[-1] / Ns[-2])
        return ratio * float(cs[-1] * (N / Ns[-1]) ** slope)
    return ratio * float(np.exp(np.interp(np.log(N), np.log(Ns), np.log(cs))))
