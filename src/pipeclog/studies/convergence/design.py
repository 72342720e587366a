"""The knob screening's design: its settings, what each runs, no I/O.

The study (config block ``convergence:``, schema in config/config.schema.yaml; absent keys
take DEFAULTS):

* scenes: pipe points at one N (default: D/d in {2.4, 2.5, 2.6, 2.8} at mu = 0.4 and
  mu = 0.3 at D/d = 2.7, just above its Eq. 8 boundary (3 - mu^2)/(1 + mu^2) = 2.67), N = 50,
  ``trials`` trials each, with the same trial indices (so the same initial columns: a
  trial's seed depends only on its point and index) for every setting;
* settings: the ``base`` preset (the baseline), each knob of ``knobs`` changed alone to each
  of its values, the ``reference`` (the finest: dt = 1.25e-4 s with tol = 1e-6), the
  ``extras`` (several knobs at once, e.g. a sweep order at tol = 1e-6) and the ``presets`` as
  shipped. A knob value equal to the baseline's is the baseline. Whatever dt a setting has,
  its step caps are scaled so the simulated durations stay the base preset's (1 s of
  discharge, 3 s of deposition at most: EngineSettings.with_caps_scaled_from).

``spec_of(block, setting_id, seed)`` is what decides a setting's dataset (the runner's spec,
pipeclog.studies.runner): the rule ``convergence_setting`` reruns a setting when it changes.
"""

from __future__ import annotations

import dataclasses
import json
import math

from pipeclog.model.protocol import DEFAULT_SEED
from pipeclog.model.settings import EngineSettings, preset

KNOBS = ("dt", "tol", "max_iter", "check_every", "order", "theta", "cold_start")
# direction of refinement: values sorted from the coarsest to the finest
FINER = {
    "dt": lambda v: -v,
    "tol": lambda v: -v,
    "max_iter": lambda v: v,
    "check_every": lambda v: -v,
    "theta": lambda v: v,
}
DEFAULTS = {
    "d": 0.01,
    "N": 50,
    "scenes": [
        {"D_over_d": 2.4, "mu": 0.4},
        {"D_over_d": 2.5, "mu": 0.4},
        {"D_over_d": 2.6, "mu": 0.4},
        {"D_over_d": 2.8, "mu": 0.4},
        {"D_over_d": 2.7, "mu": 0.3},
    ],
    "trials": 24,
    "base": "paper",
    "reference": {"dt": 1.25e-4, "tol": 1e-6},
    "knobs": {
        "dt": [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4],
        "tol": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6],
        "max_iter": [200, 2000, 20000],
        "check_every": [1, 10, 50, 200],
        "order": ["detection", "reversed", "shuffled", "symmetric"],
        "theta": [0.5, 0.75, 1.0],
        "cold_start": [False, True],
    },
    "extras": [],
    "presets": [],
    "n_boot": 2000,
}


@dataclasses.dataclass(frozen=True)
class Setting:
    id: str  # file-name safe: "baseline", "reference", "dt-0.002", "order-shuffled", "extra-0"
    knob: str  # "baseline", "reference", "extra", "preset" or one of KNOBS
    value: str  # printable value of the knob ("" for baseline and reference)
    overrides: dict  # engine overrides on top of the base preset (before step scaling)

    @property
    def label(self) -> str:
        return label_of(self.knob, self.value, self.overrides)


def label_of(knob: str, value: str, overrides: dict) -> str:
    """A setting as the tables name it: baseline, reference, knob=value, or an extra's
    overrides joined by '+'."""
    if knob in ("baseline", "reference"):
        return knob
    if knob == "extra":
        return "+".join(f"{k}={fmt(v)}" for k, v in overrides.items())
    return f"{knob}={value}"


def block_with_defaults(block: dict | None) -> dict:
    out = json.loads(json.dumps(DEFAULTS))
    for key, value in (block or {}).items():
        if key == "knobs" and isinstance(value, dict):
            out["knobs"] = dict(value)  # the config's knobs replace the defaults' knob list
        else:
            out[key] = value
    return out


def fmt(v) -> str:
    """A knob value as ids and labels print it (booleans lower case, floats %g)."""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _same(a, b) -> bool:
    if isinstance(a, float | int) and not isinstance(a, bool):
        return isinstance(b, float | int) and not isinstance(b, bool) and math.isclose(
            float(a), float(b), rel_tol=1e-12
        )
    return a == b


def settings_of(block: dict) -> list[Setting]:
    """Every setting of the study, baseline first, reference last but the extras."""
    block = block_with_defaults(block)
    base = preset(block["base"])
    out = [Setting("baseline", "baseline", "", {})]
    for knob, values in block["knobs"].items():
        if knob not in KNOBS:
            raise ValueError(f"convergence.knobs.{knob}: not a knob (allowed {list(KNOBS)})")
        for v in values:
            if _same(v, getattr(base, knob)):
                continue  # the baseline itself
            out.append(Setting(f"{knob}-{fmt(v)}", knob, fmt(v), {knob: v}))
    out.append(Setting("reference", "reference", "", dict(block["reference"])))
    for k, extra in enumerate(block.get("extras") or []):
        out.append(Setting(f"extra-{k}", "extra", "", dict(extra)))
    for name in block.get("presets") or []:
        preset(name)  # a known preset
        if name != block["base"]:  # the base preset is the baseline
            out.append(Setting(f"preset-{name}", "preset", name, {}))
    ids = [s.id for s in out]
    if len(set(ids)) != len(ids):
        raise ValueError(f"convergence: duplicated settings {ids}")
    return out


def engine_of(block: dict, setting: Setting) -> EngineSettings:
    """The base preset with the setting's overrides; step caps scaled to keep durations."""
    block = block_with_defaults(block)
    if setting.knob == "preset":
        return preset(setting.value)  # as shipped, its own step caps included
    base = preset(block["base"])
    return base.replace(**setting.overrides).with_caps_scaled_from(base,
                                                                    keep=setting.overrides)


def spec_of(block: dict, setting_id: str, seed: int = DEFAULT_SEED) -> dict:
    """What decides one setting's dataset (the rule's params: a change reruns only it)."""
    block = block_with_defaults(block)
    setting = {s.id: s for s in settings_of(block)}[setting_id]
    return {
        "setting": dataclasses.asdict(setting),
        "engine": engine_of(block, setting).as_dict(),
        "d": float(block["d"]),
        "N": int(block["N"]),
        "scenes": [[float(s["D_over_d"]), float(s["mu"])] for s in block["scenes"]],
        "trials": int(block["trials"]),
        "seed": int(seed),
    }
