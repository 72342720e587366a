"""Hand-built scenes: a JSON file of disks in the pipe, run through the same protocol kernel.

SCENE.json (SI units; x measured from the left wall, y up from the open end; the pipe is the
two walls x = 0 and x = D from y = 0, its open end, to y = H):
    D, H                 pipe width and wall height (m)
    mu | mu_p, mu_w      friction: one coefficient, or disk-disk and disk-wall apart
    base                 false (no plate), true (plate at y = 0 with the wall friction) or
                         {"y": height (m), "mu": friction}; with a plate the scene settles on
                         it until at rest, the plate is removed, and the discharge follows
    disks                list of [x, y, diameter] or [x, y, diameter, density] (m, kg/m^3);
                         each disk must lie inside the pipe (R <= x <= D - R, R <= y <= H - R,
                         above the plate if there is one) and overlap no other disk, up to
                         OVERLAP_TOL
    dt, max_steps, tol, max_iter, gravity    optional engine settings (s, steps, 1, sweeps,
                         m/s^2); max_steps caps the discharge
    deposition_dt, deposition_tol   optional: the deposition on the plate at its own time
                         step (s) and tolerance (1); a scene with no plate has no deposition
    description          optional text (what the scene shows)

Shipped scenes (``pipeclog scene --list``; run one by name, e.g. ``pipeclog scene
arch_holds``) live in the package folder ``pipeclog/scenes``.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import numpy as np

from pipeclog import engine
from pipeclog.engine.state import DALIVE, DX, DY, NDISK
from pipeclog.model.settings import STEEL_DENSITY, EngineSettings

KEYS = {"D", "H", "mu", "mu_p", "mu_w", "base", "disks", "dt", "max_steps", "tol", "max_iter",
        "gravity", "description", "deposition_dt", "deposition_tol"}
OVERLAP_TOL = 1e-9  # m, overlaps smaller than this count as touching
OBSTACLES = {engine.WALL_LEFT: "left wall", engine.WALL_RIGHT: "right wall",
             engine.BASE: "base"}


class SceneError(ValueError):
    """A scene file that cannot be run; the message names the key and what is allowed."""


def _g(v):
    """A number for a message: 6 significant digits, no float noise (0.30000000000000004)."""
    return f"{v:.6g}" if isinstance(v, int | float) and not isinstance(v, bool) else repr(v)


def _num(scene, key, lo, hi, unit, default=None, open_low=False, optional=False):
    value = scene.get(key, default)
    if optional and key not in scene:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or value != value:
        raise SceneError(f"scene key {key!r}={value!r}: must be a number ({unit})")
    if (value <= lo if open_low else value < lo) or value > hi:
        lb = "(" if open_low else "["
        raise SceneError(f"scene key {key!r}={_g(value)} is out of range: allowed "
                         f"{lb}{_g(lo)}, {_g(hi)}] {unit}")
    return float(value)


def shipped_scenes() -> dict[str, str]:
    """The scenes shipped with the package: {name: description}."""
    out = {}
    for f in sorted(resources.files("pipeclog.model").joinpath("scenes").iterdir(),
                    key=lambda f: f.name):
        if f.name.endswith(".json"):
            out[f.name[:-5]] = json.loads(f.read_text()).get("description", "")
    return out


def shipped_scene_path(name: str):
    """The file of a shipped scene (``arch_holds`` or ``arch_holds.json``), or None."""
    stem = name[:-5] if name.endswith(".json") else name
    if "/" in stem or "\\" in stem or not stem:
        return None
    f = resources.files("pipeclog.model").joinpath("scenes", stem + ".json")
    return f if f.is_file() else None


def _read(source):
    path = Path(source)
    shipped = None if path.is_file() else shipped_scene_path(str(source))
    try:
        text = shipped.read_text() if shipped is not None else path.read_text()
    except FileNotFoundError:
        raise SceneError(f"scene file {str(path)!r} does not exist, nor is it the name of a "
                         f"shipped scene ({', '.join(shipped_scenes())})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneError(f"scene file {str(path)!r} is not valid JSON: {e}") from None


def _check_disks(arr, D, H, base):
    """Refuse any impossible placement, naming the disk and the allowed range."""
    floor = max(0.0, base["y"]) if base else 0.0
    for k, (x, y, dia, rho) in enumerate(arr):
        if not (dia > 0 and rho > 0):
            raise SceneError(f"disks[{k}]: diameter and density must be > 0, got {_g(dia)} m, "
                             f"{_g(rho)} kg/m^3")
        if dia >= D:
            raise SceneError(f"disks[{k}]: diameter {_g(dia)} m must be smaller than "
                             f"D = {_g(D)} m")
        r = dia / 2
        if x - r < -OVERLAP_TOL or x + r > D + OVERLAP_TOL:
            raise SceneError(f"disks[{k}] at x = {_g(x)} m (diameter {_g(dia)} m) lies outside "
                             f"the walls: allowed {_g(r)} <= x <= {_g(D - r)} m")
        if y + r > H + OVERLAP_TOL:
            raise SceneError(f"disks[{k}] at y = {_g(y)} m (diameter {_g(dia)} m) reaches above "
                             f"the top of the walls: allowed y <= {_g(H - r)} m (H = {_g(H)} m)")
        if y - r < floor - OVERLAP_TOL:
            where = (f"the base plate at y = {_g(base['y'])} m" if base and base["y"] > 0
                     else "the open end of the pipe at y = 0")
            raise SceneError(f"disks[{k}] at y = {_g(y)} m (diameter {_g(dia)} m) reaches below "
                             f"{where}: allowed {_g(floor + r)} <= y <= {_g(H - r)} m")
    dx = arr[:, None, 0] - arr[None, :, 0]
    dy = arr[:, None, 1] - arr[None, :, 1]
    dist = np.hypot(dx, dy)
    reach = 0.5 * (arr[:, None, 2] + arr[None, :, 2])
    gap = dist - reach
    np.fill_diagonal(gap, np.inf)
    if (gap < -OVERLAP_TOL).any():
        i, j = np.argwhere(gap < -OVERLAP_TOL)[0]
        raise SceneError(f"disks[{i}] and disks[{j}] overlap by {_g(-gap[i, j])} m: their "
                         f"centres are {_g(dist[i, j])} m apart, allowed >= {_g(reach[i, j])} m "
                         f"(disks must not interpenetrate; tolerance {_g(OVERLAP_TOL)} m)")


def load_scene(source) -> dict:
    """Parse and validate a scene (a path, the name of a shipped scene, or a dict); returns a
    normalised dict."""
    scene = _read(source) if isinstance(source, str | Path) else dict(source)
    if not isinstance(scene, dict):
        raise SceneError("a scene must be a JSON object with keys D, H, mu, base, disks")
    unknown = set(scene) - KEYS
    if unknown:
        raise SceneError(f"unknown scene key(s) {sorted(unknown)}: allowed {sorted(KEYS)}")
    for key in ("D", "H", "disks"):
        if key not in scene:
            raise SceneError(f"scene key {key!r} is missing")
    if not isinstance(scene.get("description", ""), str):
        raise SceneError("scene key 'description' must be a string")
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
            isinstance(v, int | float) and not isinstance(v, bool) and v == v for v in row
        ):
            raise SceneError(f"disks[{k}]={row!r}: must be [x, y, diameter] or "
                             "[x, y, diameter, density] (m, m, m, kg/m^3)")
        arr[k, :3] = row[:3]
        arr[k, 3] = row[3] if len(row) == 4 else STEEL_DENSITY
    _check_disks(arr, D, H, base)
    settings = EngineSettings(
        dt=_num(scene, "dt", 0.0, 1e-2, "s", default=5e-4, open_low=True),
        tol=_num(scene, "tol", 0.0, 1.0, "1", default=EngineSettings.tol, open_low=True),
        max_iter=int(_num(scene, "max_iter", 1, 1e7, "sweeps", default=EngineSettings.max_iter)),
        max_discharge_steps=int(_num(scene, "max_steps", 1, 1e8, "steps",
                                     default=EngineSettings.max_discharge_steps)),
        g=_num(scene, "gravity", 0.0, 100.0, "m/s^2", default=EngineSettings.g),
        deposition_dt=_num(scene, "deposition_dt", 0.0, 1e-2, "s", open_low=True,
                           optional=True),
        deposition_tol=_num(scene, "deposition_tol", 0.0, 1.0, "1", open_low=True,
                            optional=True),
    )
    return dict(D=D, H=H, mu_p=mu_p, mu_w=mu_w, base=base, disks=arr, settings=settings,
                description=scene.get("description", ""))


def _replay_velocities(disks, has_base, pd, p, settle_steps, discharge_steps):
    """The run again, step by step with the engine's own step (``engine.run_steps``) and the
    protocol's bookkeeping (the plate removed after ``settle_steps``, a disk gone once its top
    is below the open end), to read the velocities the trial kernel does not export. Returns
    (x, y, vx, vy, w, alive indices)."""
    from pipeclog.engine.state import WARM_SLOTS

    n = len(disks)
    x, y = disks[:, 0].copy(), disks[:, 1].copy()
    vx, vy, w = np.zeros(n), np.zeros(n), np.zeros(n)
    rad = 0.5 * disks[:, 2]
    im, iI = engine.inverse_mass_and_inertia(rad, disks[:, 3].copy())
    S = (x, y, vx, vy, w, rad, im, iI, *(np.empty(n) for _ in range(4)))
    cap = engine.contact_capacity(n)
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.zeros(n, np.int64),
         np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 2)))
    order = np.argsort(y)
    rng = np.uint64(0)
    counts = np.zeros(3, np.int64)
    if has_base and settle_steps:
        rng = engine.run_steps(S, W, order, n, True, pd, rng, settle_steps, counts)
    if p.cold_start:
        W[5][:] = 0
    elif pd.dt != p.dt:
        engine.rescale_warm_start(W[5], W[7], p.dt / pd.dt)
    nalive = n
    for _ in range(discharge_steps):
        rng = engine.run_steps(S, W, order, nalive, False, p, rng, 1, counts)
        live = order[:nalive]
        gone = y[live] + rad[live] < 0.0
        if gone.any():
            keep = live[~gone]
            nalive = len(keep)
            order[:nalive] = keep
    return x, y, vx, vy, w, np.sort(order[:nalive])


def run_scene(source, settings: EngineSettings | None = None) -> dict:
    """Run a scene through the protocol; returns the outcome and the final state: positions
    (m), velocities [vx, vy, omega] (m/s, m/s, rad/s, counter-clockwise) of the disks left
    (``disks``: their indices in the scene) and the final contacts (``contacts``: rows of
    candidate, antagonist, n_x, n_y, f_n, f_t; forces in N per metre of thickness, the mean
    over the last step; ``contact_list``: the same as dicts)."""
    sc = load_scene(source)
    s = settings or sc["settings"]
    disks = sc["disks"]
    n = len(disks)
    base = sc["base"]
    p = s.kernel(sc["D"], sc["H"], sc["mu_p"], sc["mu_w"],
                 mu_b=base["mu"] if base else None, base_y=base["y"] if base else 0.0)
    # a scene with no plate has no deposition: its settings are never used
    pd = s.deposition().kernel(sc["D"], sc["H"], sc["mu_p"], sc["mu_w"],
                               mu_b=base["mu"] if base else None,
                               base_y=base["y"] if base else 0.0) if s.phased else p
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, NDISK))
    cont = np.zeros((cap, 6))
    none = np.zeros(0, np.int64)
    engine.run_trial(disks[:, 0].copy(), disks[:, 1].copy(), 0.5 * disks[:, 2], disks[:, 3].copy(),
                     bool(base), pd, p, np.uint64(0), stats, disk, cont, none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    st = dict(zip(engine.STAT_NAMES, stats.tolist(), strict=True))
    alive = disk[:, DALIVE] > 0
    idx = np.flatnonzero(alive)
    x, y, vx, vy, w, ridx = _replay_velocities(disks, bool(base), pd, p, int(st["settle_steps"]),
                                               int(st["discharge_steps"]))
    if not (np.array_equal(ridx, idx) and np.array_equal(x[idx], disk[idx, DX])
            and np.array_equal(y[idx], disk[idx, DY])):
        raise RuntimeError("the step-by-step replay of the scene did not end where the trial "
                           "kernel did: its velocities would not be the scene's")
    contacts = cont[: int(st["contacts_final"])]
    return {
        "outcome": engine.OUTCOME_NAMES[int(st["outcome"])],
        "remaining": int(st["remaining"]),
        "steps": int(st["settle_steps"] + st["discharge_steps"]),
        "time": st["t_end"],
        "max_speed": st["max_speed_end"],
        "max_penetration": st["max_penetration"],
        "disks": idx.tolist(),
        "positions": disk[alive][:, [DX, DY]].tolist(),
        "velocities": np.column_stack([vx[idx], vy[idx], w[idx]]).tolist(),
        "contacts": contacts,
        "contact_list": [
            {"i": int(c[0]), "j": OBSTACLES.get(int(c[1]), int(c[1])),
             "normal": [float(c[2]), float(c[3])], "f_n": float(c[4]), "f_t": float(c[5])}
            for c in contacts],
        "stats": st,
    }
