"""Per-trial observables from a batch's results, keyed by the names of variables.yaml.

``compute_observables(res, groups)`` returns a dict: per-trial arrays of shape (T,), and for
ragged groups a count variable (T,) plus flat sample arrays (CF contiguous ragged arrays).
Group "core" is always computed; "arch" and "bulk" need ``res`` run with ``keep_state=True``.
"""

from __future__ import annotations

import numpy as np

from .protocol import TrialResults

GROUPS = ("core", "arch", "bulk")


def core_observables(res: TrialResults) -> dict[str, np.ndarray]:
    p = res.point
    h_p_i = res.stat("h_p_i")
    with np.errstate(divide="ignore", invalid="ignore"):
        phi_b = p.N * np.pi * p.d**2 / (4.0 * h_p_i * p.D)
    healthy = (
        (res.stat("settled") > 0) & (res.stat("cap_hits") == 0) & (res.stat("overflow") == 0)
    )
    return {
        "outcome": res.outcome,
        "h_p_i": h_p_i,
        "h_p_f": res.stat("h_p_f"),
        "phi_b": phi_b,
        "t_clog": res.stat("t_clog"),
        "t_end": res.stat("t_end"),
        "remaining": res.stat("remaining").astype(np.int32),
        "settle_steps": res.stat("settle_steps").astype(np.int32),
        "discharge_steps": res.stat("discharge_steps").astype(np.int32),
        "settled": res.stat("settled").astype(np.int8),
        "max_penetration": res.stat("max_penetration"),
        "max_residual": res.stat("max_residual"),
        "cap_hits": res.stat("cap_hits").astype(np.int32),
        "iterations_mean": res.stat("iterations_mean"),
        "iterations_max": res.stat("iterations_max").astype(np.int32),
        "max_speed_end": res.stat("max_speed_end"),
        "healthy": healthy.astype(np.int8),
    }


def compute_observables(res: TrialResults, groups=("core",)) -> dict[str, np.ndarray]:
    groups = set(groups) | {"core"}
    unknown = groups - set(GROUPS)
    if unknown:
        raise ValueError(f"observables {sorted(unknown)}: allowed {list(GROUPS)}")
    out = core_observables(res)
    if groups - {"core"}:
        if res.disks is None:
            raise ValueError("observables 'arch'/'bulk' need run_trials(..., keep_state=True)")
        raise NotImplementedError("arch and bulk observables: see issue 4")
    return out
