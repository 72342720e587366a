"""Error measures that need no sampling: each setting against analytic values or a tight solve.

Per engine setting (the power study's settings, config/speed_accuracy.yaml):

* ``arch``: the friction at which a bare symmetric three-disk arch (Eq. 1 geometry, wall
  disks on the plate; the protocol's deposition, then the plate removed) holds, found by
  bisection in mu (30 halvings from [0.7, 1.3] mu_c), against its static balance,
  mu_c = 3 sin th / (1 + 3 cos th) (disk-disk contact binding; cos th = (D/d - 1)/2), and
  the same for a middle disk 5 times heavier, mu_c = (k/2 + 1) sin th / (k/2 + (k/2 + 1)
  cos th). Reported: the relative error (mu_sim - mu_c) / mu_c;
* ``free_fall``: a lone disk falling 0.2 s from rest against y0 - g t^2 / 2 (error over d);
* ``at_rest``: the largest speed of a disk left 0.2 s on the plate (m/s; 0 is exact), and
  its kinetic energy per metre of thickness (J/m);
* ``impulses``: the hardest steps of a recorded trial (paper preset; the steps with the most
  sweeps: a landing shock of the deposition, the arch's coming to rest in the discharge;
  N = 50 at D/d = 2.6, mu = 0.4, and a settled N = 200 column), solved again from the same
  warm start with the setting's solver settings (its solver, tolerance, sweep cap, test
  interval and order; dt is the recording's: a fixed problem measures the solver only)
  against our Gauss-Seidel to tol = 1e-10: relative errors of the normal impulses, the
  tangential impulses and the resulting relative velocities, the largest over the steps.

Entry points: ``measure(settings)`` (one setting, a dict of numbers), ``document(settings)``
(every setting's: results/<name>/power/accuracy.json, ``pipeclog accuracy``), ``table(rows)``.
"""

from __future__ import annotations

import warnings

import numpy as np

from pipeclog import engine
from pipeclog.data import io
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import G_STANDARD, STEEL_DENSITY, EngineSettings
from pipeclog.studies import solverdump

D_DISK = 0.01  # m
R_DISK = 0.5 * D_DISK
ARCH_D_OVER_D = (2.5, 2.8)
HEAVY = 5.0  # middle disk's mass over the others' in the loaded arch
BISECTIONS = 30
FALL_TIME = 0.2  # s
REST_TIME = 0.2  # s
RECORDINGS = (  # (N, D/d, mu, trial, phases, count)
    (50, 2.6, 0.4, 0, ("deposition", "discharge"), 2),
    (200, 2.6, 0.4, 0, ("deposition",), 2),
)
TIGHT_TOL = 1e-10


def bare_threshold(theta):
    return 3 * np.sin(theta) / (1 + 3 * np.cos(theta))


def loaded_threshold(theta, k):
    a = 0.5 * k
    return (a + 1) * np.sin(theta) / (a + (a + 1) * np.cos(theta))


def _run(x, y, D, mu, settings, has_base, rho=None, H=1.0):
    """One trial of the protocol on hand-built disks (radius R_DISK): the stats dict."""
    n = len(x)
    rad = np.full(n, R_DISK)
    rho = np.full(n, STEEL_DENSITY) if rho is None else np.asarray(rho, float)
    p = settings.kernel(D, H, mu, mu, base_y=0.0)
    pd = settings.deposition().kernel(D, H, mu, mu, base_y=0.0) if settings.phased else p
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    none = np.zeros(0, np.int64)
    engine.run_trial(np.array(x, float), np.array(y, float), rad, rho, has_base, pd, p,
                     np.uint64(0), stats, np.zeros((n, 5)), np.zeros((cap, 6)), none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    return dict(zip(engine.STAT_NAMES, stats.tolist(), strict=True))


def arch_threshold(settings: EngineSettings, D_over_d: float, k: float = 1.0) -> float:
    """Bisection in mu of the friction at which the symmetric arch holds (clogs)."""
    D = D_over_d * D_DISK
    theta = np.arccos(0.5 * D_over_d - 0.5)
    x = [R_DISK, 0.5 * D, D - R_DISK]
    y = [R_DISK, R_DISK + D_DISK * np.sin(theta), R_DISK]
    rho = [STEEL_DENSITY, k * STEEL_DENSITY, STEEL_DENSITY]
    exact = bare_threshold(theta) if k == 1.0 else loaded_threshold(theta, k)
    lo, hi = 0.7 * exact, 1.3 * exact
    s = settings.replace(max_discharge_steps=max(1, round(2.0 / settings.dt)))
    holds = [_run(x, y, D, m, s, True, rho)["outcome"] == engine.CLOGGED for m in (lo, hi)]
    if holds[0]:
        return -np.inf  # it holds below 0.7 mu_c
    if not holds[1]:
        return np.inf  # it falls at 1.3 mu_c and (the bisection's premise) at any smaller mu
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if _run(x, y, D, mid, s, True, rho)["outcome"] == engine.CLOGGED:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def free_fall_error(settings: EngineSettings) -> float:
    """|y_sim - (y0 - g t^2/2)| / d of a lone disk after FALL_TIME (no contact, no plate)."""
    steps = round(FALL_TIME / settings.dt)
    y0 = 10.0
    s = settings.replace(max_discharge_steps=steps, stop_speed=0.0)
    n = 1
    rad = np.full(n, R_DISK)
    p = s.kernel(0.1, 20.0, 0.4, 0.4)
    cap = engine.contact_capacity(n)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, 5))
    none = np.zeros(0, np.int64)
    engine.run_trial(np.array([0.05]), np.array([y0]), rad, np.full(n, STEEL_DENSITY), False,
                     p, p, np.uint64(0), stats, disk, np.zeros((cap, 6)), none,
                     np.zeros((0, n, 3)), np.zeros((0, cap, 6)), none)
    t = steps * s.dt
    return float(abs(disk[0, 1] - (y0 - 0.5 * s.g * t * t)) / D_DISK)


def at_rest(settings: EngineSettings) -> tuple[float, float]:
    """(largest speed m/s, kinetic energy J/m) of a disk left REST_TIME on the plate."""
    steps = round(REST_TIME / settings.deposition().dt)
    s = settings.replace(max_settle_steps=steps, settle_speed=0.0, max_discharge_steps=1)
    st = _run([0.05], [R_DISK], 0.1, 0.4, s, True)
    v = st["release_speed"]
    m = STEEL_DENSITY * np.pi * R_DISK**2
    return float(v), float(0.5 * m * v * v)


_RECORDED: dict = {}


def recorded_steps():
    """The hard steps of the recordings (module docstring), recorded once per process."""
    if not _RECORDED:
        rec = EngineSettings()
        out = []
        for N, x, mu, trial, phases, count in RECORDINGS:
            probs, _ = solverdump.hard_steps(PipePoint(D_DISK, x, mu, N), trial, rec,
                                             count=count, phases=phases, tight_tol=TIGHT_TOL,
                                             keep_states=True)
            for pr in probs:
                pr["recording"] = f"N={N} {pr['phase']} step {pr['step']}"
            out.extend(probs)
        _RECORDED["steps"] = out
    return _RECORDED["steps"]


def impulse_errors(settings: EngineSettings) -> dict:
    """Largest relative errors over the recorded steps of the normal and tangential impulses
    and of the relative velocities, against the tight solve; and the sweeps it took."""
    worst = {"impulse_n": 0.0, "impulse_t": 0.0, "velocity": 0.0, "sweeps": 0}
    # the setting's solver settings at the recording's dt (the geometry is the problem's)
    rec_p = settings.replace(dt=EngineSettings().dt).kernel(1.0, 1.0, 0.4, 0.4)
    for pr in recorded_steps():
        r, it = solverdump.solve_again(pr, rec_p)
        ref = np.asarray(pr["r_tight"])
        rn, rt = r[0::2] - ref[0::2], r[1::2] - ref[1::2]
        scale = np.linalg.norm(ref) or 1.0
        u = pr["W"] @ r + pr["q"]
        uref = pr["W"] @ ref + pr["q"]
        uscale = np.linalg.norm(pr["q"]) or 1.0
        worst["impulse_n"] = max(worst["impulse_n"], float(np.linalg.norm(rn) / scale))
        worst["impulse_t"] = max(worst["impulse_t"], float(np.linalg.norm(rt) / scale))
        worst["velocity"] = max(worst["velocity"], float(np.linalg.norm(u - uref) / uscale))
        worst["sweeps"] = max(worst["sweeps"], int(it))
    return worst


def measure(settings: EngineSettings) -> dict:
    """Every measure of the module docstring for one setting."""
    out: dict = {}
    for x in ARCH_D_OVER_D:
        theta = np.arccos(0.5 * x - 0.5)
        for k, exact in ((1.0, bare_threshold(theta)), (HEAVY, loaded_threshold(theta, HEAVY))):
            name = f"arch_{'bare' if k == 1.0 else 'loaded'}_{x:g}"
            sim = arch_threshold(settings, x, k)
            out[name] = (sim - exact) / exact
    out["free_fall"] = free_fall_error(settings)
    out["rest_speed"], out["rest_energy"] = at_rest(settings)
    out.update({f"step_{k}": v for k, v in impulse_errors(settings).items()})
    return out


COLUMNS = {
    "arch": "largest |mu_sim - mu_c| / mu_c over the four arches (bare and loaded, D/d 2.5 "
            "and 2.8; inf: falls at 1.3 mu_c)",
    "free_fall": "free-fall drift over d after 0.2 s",
    "rest_speed": "speed of a disk at rest after 0.2 s (m/s)",
    "step_impulse_n": "largest relative error of the normal impulses on the recorded steps",
    "step_impulse_t": "same, tangential impulses",
    "step_velocity": "same, relative velocities (over |q|)",
}


def arch_error(row: dict) -> float:
    """Largest |mu_sim - mu_c| / mu_c over the arches (inf: an arch that never holds below
    1.3 mu_c, or holds at 0.7 mu_c)."""
    return float(max(abs(v) for k, v in row.items() if k.startswith("arch_")))


def arch_text(row: dict) -> str:
    e = arch_error(row)
    if np.isfinite(e):
        return f"{e:.1e}"
    worse = [k for k, v in row.items() if k.startswith("arch_") and not np.isfinite(v)]
    return f"never holds below 1.3 mu_c ({len(worse)} of 4 arches)"


def table(rows: dict) -> str:
    """Markdown: one row per setting."""
    lines = ["| setting | arch threshold error | free fall / d | speed at rest (m/s) | "
             "normal impulse | tangential impulse | velocity | sweeps |",
             "|---|---|---|---|---|---|---|---|"]
    for sid, r in rows.items():
        lines.append(
            f"| {sid} | {arch_text(r)} | {r['free_fall']:.1e} | {r['rest_speed']:.1e} | "
            f"{r['step_impulse_n']:.1e} | {r['step_impulse_t']:.1e} | "
            f"{r['step_velocity']:.1e} | {r['step_sweeps']} |")
    return "\n".join(lines) + "\n"


def document(settings: dict[str, EngineSettings], **provenance) -> dict:
    """Every measure of every setting ({id: EngineSettings}), with the columns' meanings and
    provenance attributes (``provenance``: what made the settings, e.g. the power block)."""
    rows = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for sid, s in settings.items():
            rows[sid] = measure(s)
    return {"provenance": io.provenance_attrs("pipeclog accuracy: error measures without "
                                              "sampling", **provenance),
            "columns": COLUMNS, "settings": rows, "g": G_STANDARD}
