"""Hand-built scenes: a JSON file of disks in the pipe, run through the same protocol kernel.

SCENE.json (SI units; x measured from the left wall, y up from the open end):
    D, H                 pipe width and wall height (m)
    mu | mu_p, mu_w      friction: one coefficient, or disk-disk and disk-wall apart
    base                 false (no plate), true (plate at y = 0 with the wall friction) or
                         {"y": height (m), "mu": friction}; with a plate the scene settles on
                         it until at rest, the plate is removed, and the discharge follows
    disks                list of [x, y, diameter] or [x, y, diameter, density] (m, kg/m^3)
    dt, max_steps, tol, max_iter, gravity    optional engine settings (s, steps, 1, sweeps,
                         m/s^2); max_steps caps the discharge
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from . import engine
from .engine.trial import DALIVE, DX, DY, NDISK
from .settings import STEEL_DENSITY, EngineSettings

KEYS = {"D", "H", "mu", "mu_p", "mu_w", "base", "disks", "dt", "max_steps", "tol", "max_iter",
        "gravity"}
OVERLAP_TOL = 1e-9  # m, overlaps smaller than this count as touching


class SceneError(ValueError):
    """A scene file that cannot be run; the message names the key and what is allowed."""


def _num(scene, key, lo, hi, unit, default=None, open_low=False):
    value = scene.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float) or value != value:
        raise SceneError(f"scene key {key!r}={value!r}: must be a number ({unit})")
    if (value <= lo if open_low else value < lo) or value > hi:
        lb = "(" if open_low else "["
        raise SceneError(f"scene key {key!r}={value!r} is out of range: allowed {lb}{lo}, {hi}]"
                         f" {unit}")
    return float(value)


def load_scene(source) -> dict:
    """Parse and validate a scene (a path or a dict); returns a normalised dict."""
    if isinstance(source, str | Path):
        path = Path(source)
        try:
            scene = json.loads(path.read_text())
        except FileNotFoundError:
            raise SceneError(f"scene file {str(path)!r} does not exist") from None
        except json.JSONDecodeError as e:
            raise SceneError(f"scene file {str(path)!r} is not valid JSON: {e}") from None
    else:
        scene = dict(source)
    if not isinstance(scene, dict):
        raise SceneError("a scene must be a JSON object with keys D, H, mu, base, disks")
    unknown = set(scene) - KEYS
    if unknown:
        raise SceneError(f"unknown scene key(s) {sorted(unknown)}: allowed {sorted(KEYS)}")
    for key in ("D", "H", "disks"):
        if key not in scene:
            raise SceneError(f"scene key {key!r} is missing")
    D = _num(scene, "D", 0.0, 100.0, "m", open_low=True)
    H = _num(scene, "H", 0.0, 1e4, "m", open_low=True)
    if "mu" in scene:
        mu_p = mu_w = _num(scene, "mu", 0.0, 100.0, "1")
    elif "mu_p" in scene and "mu_w" in scene:
        mu_p = _num(scene, "mu_p", 0.0, 100.0, "1")
        mu_w = _num(scene, "mu_w", 0.0, 100.0, "1")
    else:
        raise SceneError("scene needs 'mu' or both 'mu_p' and 'mu_w' (friction, >= 0)")
    base = scene.get("base", False)
    if base is True:
        base = {"y": 0.0, "mu": mu_w}
    elif isinstance(base, dict):
        extra = set(base) - {"y", "mu"}
        if extra:
            raise SceneError(f"unknown key(s) {sorted(extra)} in 'base': allowed ['mu', 'y']")
        base = {"y": _num(base, "y", -1e4, H, "m", default=0.0),
                "mu": _num(base, "mu", 0.0, 100.0, "1", default=mu_w)}
    elif base is not False:
        raise SceneError(f"scene key 'base'={base!r}: allowed false, true or "
                         '{"y": m, "mu": friction}')
    disks = scene["disks"]
    if not isinstance(disks, list) or not disks:
        raise SceneError("scene key 'disks' must be a non-empty list of [x, y, diameter"
                         "(, density)]")
    arr = np.empty((len(disks), 4))
    for k, row in enumerate(disks):
        if not isinstance(row, list) or len(row) not in (3, 4) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in row
        ):
            raise SceneError(f"disks[{k}]={row!r}: must be [x, y, diameter] or "
                             "[x, y, diameter, density] (m, m, m, kg/m^3)")
        arr[k, :3] = row[:3]
        arr[k, 3] = row[3] if len(row) == 4 else STEEL_DENSITY
        x, y, dia, rho = arr[k]
        if not (dia > 0 and rho > 0):
            raise SceneError(f"disks[{k}]: diameter and density must be > 0, got {dia}, {rho}")
        if dia >= D:
            raise SceneError(f"disks[{k}]: diameter {dia} m must be smaller than D = {D} m")
        r = dia / 2
        if x - r < -OVERLAP_TOL or x + r > D + OVERLAP_TOL or y + r > H + OVERLAP_TOL:
            raise SceneError(f"disks[{k}] at ({x}, {y}) with diameter {dia} lies outside the "
                             f"pipe: allowed {r} <= x <= {D - r} m and y <= {H - r} m")
        if base and y - r < base["y"] - OVERLAP_TOL:
            raise SceneError(f"disks[{k}] at y = {y} m reaches below the base plate at "
                             f"y = {base['y']} m")
    dx = arr[:, None, 0] - arr[None, :, 0]
    dy = arr[:, None, 1] - arr[None, :, 1]
    gap = np.hypot(dx, dy) - 0.5 * (arr[:, None, 2] + arr[None, :, 2])
    np.fill_diagonal(gap, np.inf)
    if (gap < -OVERLAP_TOL).any():
        i, j = np.argwhere(gap < -OVERLAP_TOL)[0]
        raise SceneError(f"disks[{i}] and disks[{j}] overlap by {-gap[i, j]:.3g} m: disks must "
                         "not interpenetrate")
    settings = EngineSettings(
        dt=_num(scene, "dt", 0.0, 1e-2, "s", default=5e-4, open_low=True),
        tol=_num(scene, "tol", 0.0, 1.0, "1", default=EngineSettings.tol, open_low=True),
        max_iter=int(_num(scene, "max_iter", 1, 1e7, "sweeps", default=EngineSettings.max_iter)),
        max_discharge_steps=int(_num(scene, "max_steps", 1, 1e8, "steps",
                                     default=EngineSettings.max_discharge_steps)),
        g=_num(scene, "gravity", 0.0, 100.0, "m/s^2", default=EngineSettings.g),
    )
    return dict(D=D, H=H, mu_p=mu_p, mu_w=mu_w, base=base, disks=arr, settings=settings)


def run_scene(source, settings: EngineSettings | None = None) -> dict:
    """Run a scene through the protocol; returns the outcome and the final state."""
    sc = load_scene(source)
    s = settings or sc["settings"]
    disks = sc["disks"]
    n = len(disks)
    base = sc["base"]
    p = s.kernel(sc["D"], sc["H"], sc["mu_p"], sc["mu_w"],
                 mu_b=base["mu"] if base else None, base_y=base["y"] if base else 0.0)
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, NDISK))
    cont = np.zeros((cap, 6))
    none = np.zeros(0, np.int64)
    engine.run_trial(disks[:, 0].copy(), disks[:, 1].copy(), 0.5 * disks[:, 2], disks[:, 3].copy(),
                     bool(base), p, np.uint64(0), stats, disk, cont, none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    st = dict(zip(engine.STAT_NAMES, stats.tolist(), strict=True))
    alive = disk[:, DALIVE] > 0
    return {
        "outcome": engine.OUTCOME_NAMES[int(st["outcome"])],
        "remaining": int(st["remaining"]),
        "steps": int(st["settle_steps"] + st["discharge_steps"]),
        "time": st["t_end"],
        "max_speed": st["max_speed_end"],
        "max_penetration": st["max_penetration"],
        "positions": disk[alive][:, [DX, DY]].tolist(),
        "contacts": cont[: int(st["contacts_final"])],
        "stats": st,
    }
