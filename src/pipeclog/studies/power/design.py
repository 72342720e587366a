"""The power study's design: its settings, scenes and jobs, no I/O.

The knob screening (pipeclog.studies.convergence) screens every knob on 24 trials a scene,
where sampling alone moves J by ~0.07. This study (config block ``power:``, schema in
config/config.schema.yaml; the study config config/speed_accuracy.yaml; absent keys take
DEFAULTS) measures the few settings a user would choose between (the presets, and
candidates built from per-phase settings) with enough trials to tell them apart:

* scenes: pipe points at one N (a scene may have its own ``N``, ``trials``, ``chunk``,
  ``settings`` and ``reference``); every setting runs the same trial indices (the same
  initial columns: a trial's seed depends only on its point and index), ``trials`` of them,
  or its own ``trials`` (a costly setting may run fewer: it is paired on the indices it has);
* settings: a ``preset`` (default ``paper``) with engine overrides, the per-phase ones
  (``deposition_dt``, ``deposition_tol``, ``deposition_check_every``,
  ``deposition_solver``) included; unless overridden, the discharge's step cap is scaled
  with dt and the deposition's with the deposition's dt, so every setting simulates the
  preset's durations (EngineSettings.with_caps_scaled_from); ``reference``: the id of the
  finest setting;
* jobs: one per (setting, scene, chunk of ``chunk`` trials), id ``<setting>/scene<k>-chunk<c>``
  (``job_id``), so a campaign can stop and go on, and its cost (CPU time of the batch, one
  thread) is measured per chunk. ``spec_of`` is what decides a job's dataset (the runner's
  spec, pipeclog.studies.runner, with ``scene_index`` and ``trial_start``): the rule
  ``power_chunk`` reruns a job when it changes, and the archive (power.store) restores a
  job only with the spec it was made with.
"""

from __future__ import annotations

import json
import math

from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.model.settings import EngineSettings, preset
from pipeclog.studies.convergence import design as convergence

DEFAULTS = {
    "d": 0.01,
    "N": 50,
    # the knob study's scenes but D/d = 2.4, where J = 0 in every setting
    "scenes": convergence.DEFAULTS["scenes"][1:],
    "trials": 512,
    "chunk": 256,
    "reference": "reference",
    "settings": {
        "reference": {"solver": "nncg", "dt": 2.5e-4},
        "paper": {},
        "fast": {"preset": "fast"},
    },
    "target_half_width": 0.03,
    "equivalence_margin": 0.05,
    "archive": "",  # pipeclog.studies.power.store: finished jobs kept in the repository
}


def block_with_defaults(block: dict | None) -> dict:
    out = json.loads(json.dumps(DEFAULTS))
    out.update(block or {})
    if out["reference"] not in out["settings"]:
        raise ValueError(f"power.reference={out['reference']!r}: not one of power.settings "
                         f"{sorted(out['settings'])}")
    for k, sc in enumerate(out["scenes"]):
        for sid in [sc.get("reference", out["reference"])] + list(sc.get("settings") or []):
            if sid not in out["settings"]:
                raise ValueError(f"power.scenes[{k}]: setting {sid!r} is not one of "
                                 f"power.settings {sorted(out['settings'])}")
    for sid in out["settings"]:
        if not sid.replace("_", "").replace("-", "").isalnum():
            raise ValueError(f"power.settings.{sid}: a setting id is letters, digits, _ and -")
        engine_of(out, sid)  # every setting builds (an unknown key or a bad value says so)
    return out


def engine_of(block: dict, sid: str) -> EngineSettings:
    """A setting's engine settings: its preset, its overrides, step caps scaled with dt."""
    spec = dict(block["settings"][sid] or {})
    spec.pop("trials", None)
    base = preset(spec.pop("preset", "paper"))
    fields = EngineSettings.__dataclass_fields__
    unknown = sorted(k for k in spec if k not in fields)
    if unknown:
        raise ValueError(f"power.settings.{sid}: unknown engine settings {unknown}")
    return base.replace(**spec).with_caps_scaled_from(base, keep=spec)


def trials_of(block: dict, sid: str, scene: int | None = None) -> int:
    """A setting's trials at a scene: the scene's count (else the block's), capped by the
    setting's own count if it has one (a costly setting may run fewer)."""
    T = int(block["trials"])
    if scene is not None and "trials" in block["scenes"][scene]:
        T = int(block["scenes"][scene]["trials"])
    own = (block["settings"][sid] or {}).get("trials")
    return T if own is None else min(T, int(own))


def scene_settings(block: dict, scene: int) -> list[str]:
    """The settings run at a scene (its ``settings`` list, else every one), reference first."""
    sc = block["scenes"][scene]
    ids = list(sc.get("settings") or block["settings"])
    ref = reference_of(block, scene)
    return [ref] + [i for i in ids if i != ref]


def reference_of(block: dict, scene: int) -> str:
    return block["scenes"][scene].get("reference", block["reference"])


def scene_N(block: dict, scene: int) -> int:
    return int(block["scenes"][scene].get("N", block["N"]))


def chunk_of(block: dict, scene: int) -> int:
    """Trials per job at a scene (its own ``chunk``, else the block's): an N = 500 scene's jobs
    are kept short, so a session can stop and go on between them."""
    return int(block["scenes"][scene].get("chunk", block["chunk"]))


def jobs(block: dict) -> list[tuple[str, int, int]]:
    """(setting, scene index, chunk index) of every job, chunk by chunk."""
    block = block_with_defaults(block)
    out = []
    for sid in block["settings"]:
        for c in range(max(math.ceil(trials_of(block, sid, k) / chunk_of(block, k))
                           for k in range(len(block["scenes"])))):
            for k in range(len(block["scenes"])):
                if (sid in scene_settings(block, k)
                        and c * chunk_of(block, k) < trials_of(block, sid, k)):
                    out.append((sid, k, c))
    return out


def against(block: dict, reference: str) -> dict:
    """The block with every scene paired against ``reference`` (a setting of the block) in
    place of its own reference: the same jobs read from another side (a candidate against
    the ``paper`` preset rather than against the converged reference). A scene the
    reference did not run at gives no pairs."""
    block = block_with_defaults(block)
    if reference not in block["settings"]:
        raise ValueError(f"reference {reference!r}: not one of power.settings "
                         f"{sorted(block['settings'])}")
    out = json.loads(json.dumps(block))
    out["reference"] = reference
    for sc in out["scenes"]:
        sc.pop("reference", None)
    return out


def second_view(block: dict) -> str | None:
    """The setting the report also pairs every other against: ``paper`` (what a campaign
    would swap for a cheaper preset) when the block runs it and it is not the reference."""
    block = block_with_defaults(block)
    return ("paper" if "paper" in block["settings"] and block["reference"] != "paper"
            else None)


def job_id(sid: str, scene: int, chunk: int) -> str:
    return f"{sid}/scene{scene}-chunk{chunk}"


def spec_of(block: dict, sid: str, scene: int, chunk: int, seed: int = DEFAULT_SEED) -> dict:
    """What decides one job's dataset (the rule's params: a change reruns only it)."""
    block = block_with_defaults(block)
    size = chunk_of(block, scene)
    T = trials_of(block, sid, scene)
    start = chunk * size
    if not (0 <= start < T):
        raise ValueError(f"power: setting {sid} has no chunk {chunk} ({T} trials)")
    sc = block["scenes"][scene]
    overrides = dict(block["settings"][sid] or {})
    overrides.pop("trials", None)
    return {
        "setting": {"id": sid, "knob": "power", "value": sid, "overrides": overrides},
        "engine": engine_of(block, sid).as_dict(),
        "d": float(block["d"]),
        "N": scene_N(block, scene),
        "scenes": [[float(sc["D_over_d"]), float(sc["mu"])]],
        "scene_index": int(scene),
        "trial_start": int(start),
        "trials": int(min(size, T - start)),
        "seed": int(seed),
    }
