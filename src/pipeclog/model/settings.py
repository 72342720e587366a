"""Engine settings: the numerical knobs of the contact dynamics, with their units and bounds.

Defaults follow the paper (Methods: dt = 5e-4 s, at most 2000 discharge steps, clog when the
largest speed is below 1e-6 m/s) and LMGC90's usual choices (theta = 0.5, Gauss-Seidel 'Quad'
tolerance; see shared/reference/contact-dynamics.md). Presets trade accuracy for speed; their
measured cost and error are in paper_checks/speed_accuracy.md.
"""

from __future__ import annotations

import dataclasses
from collections import namedtuple

G_STANDARD = 9.81  # m/s^2, gravity used by the paper's LMGC90 runs (LMGC90 default)
STEEL_DENSITY = 7800.0  # kg/m^3, stainless steel disks (paper, Methods)

# m^2/s^2 (and J/m for its energy sums): below this LMGC90's nlgs module takes the 'Quad'
# test's sums as no force at all (compute_convergence_norms_nlgs: SumWRWR and SumWRR > 1e-18)
LMGC90_QUAD_FLOOR = 1e-18

QUIET_SPEED = 1e-3  # m/s: largest disk speed at the plate's removal for a healthy trial

ORDERS = {"detection": 0, "reversed": 1, "shuffled": 2, "symmetric": 3}
# Gauss-Seidel stopping tests (engine/nlgs.py): LMGC90's QuadDV alone, or its whole 'Quad'
# test (QuadDV, QuadDVR and |MeanDVoR| each below tol)
# or the step's complementarity residual below residual_tol (the measure nncg and newton stop on)
STOP_TESTS = {"quad_dv": 0, "quad": 1, "residual": 2}
# contact solvers (engine/step.py): nonlinear Gauss-Seidel with the stopping test above,
# or nonsmooth nonlinear conjugate gradient on its sweeps to residual_tol (engine/nncg.py), or
# those sweeps handed over to a proximal semismooth Newton method when they stall
# (engine/newton.py)
SOLVERS = {"nlgs": 0, "nncg": 1, "newton": 2}
# the sweeps newton runs before and after its hand-over (engine/newton.py SWEEPS_*)
NEWTON_SWEEPS = {"nncg": 0, "nlgs": 1}
# settings added after results were recorded: left out of as_dict() while at their default,
# so the settings hash (grid.settings_hash) of every chunk recorded before them stays
LATER_SETTINGS = ("stop_test", "solver", "residual_tol", "stall_sweeps", "quad_floor",
                  "deposition_dt", "deposition_tol", "deposition_check_every",
                  "deposition_solver", "newton_sweeps", "newton_handover")
# the settings a deposition may take apart from the discharge's (the deposition only has to
# produce the packing; the discharge decides whether an arch holds): deposition_<name>
PHASE_SETTINGS = ("dt", "tol", "check_every", "solver")

# the kernels' view of the settings (a numba-friendly named tuple; floats and ints only)
KernelParams = namedtuple(
    "KernelParams",
    "D H g dt theta tol max_iter check_every alert mu_p mu_w mu_b base_y settle_speed "
    "max_settle_steps stop_speed max_discharge_steps flow_speed cold_start order skip "
    "stop_test solver residual_tol stall_sweeps quad_floor newton_sweeps newton_handover",
)


@dataclasses.dataclass(frozen=True)
class EngineSettings:
    """Numerical settings shared by every trial of a run (SI units)."""

    dt: float = 5e-4  # s, time step (paper: 5e-4 s)
    theta: float = 0.5  # 1, Moreau-Jean theta
    tol: float = 1e-4  # 1, Gauss-Seidel 'Quad' tolerance (LMGC90's module default)
    max_iter: int = 20000  # sweeps per step at most
    check_every: int = 50  # sweeps between convergence tests (as LMGC90)
    alert: float = 1e-3  # m, alert distance of contact detection
    settle_speed: float = 1e-5  # m/s, the bed counts as at rest below this largest speed
    max_settle_steps: int = 6000  # deposition steps at most (3 s at 5e-4 s: N = 500 needs 1.2 s)
    stop_speed: float = 1e-6  # m/s, clog criterion (paper, Methods)
    max_discharge_steps: int = 2000  # discharge steps at most (paper, Methods: N_s = 2000)
    flow_speed: float = 1e-3  # m/s, a disk faster than this is flowing (for t_f)
    cold_start: bool = False  # forget the contact forces when the plate is removed
    order: str = "detection"  # Gauss-Seidel contact order: detection, reversed, shuffled, symmetric
    # re-solve a contact only if a disk of it moved since its last solve changed nothing: the
    # same numbers bitwise, fewer solves (off only to measure what it saves)
    skip_unchanged: bool = True
    g: float = G_STANDARD  # m/s^2
    # the Gauss-Seidel stopping test: "quad_dv" (LMGC90's QuadDV alone, the default) or "quad"
    # (LMGC90's whole 'Quad' test: QuadDV, QuadDVR and |MeanDVoR| below tol) or "residual"
    # (the step's complementarity residual below residual_tol, measured after every
    # check_every-th sweep: the test nncg and newton stop on)
    stop_test: str = "quad_dv"
    # the contact solver: "nlgs" (nonlinear Gauss-Seidel stopped by stop_test at tol, the
    # default) or "nncg" (nonsmooth nonlinear conjugate gradient on the Gauss-Seidel sweeps,
    # stopped when the step's complementarity residual, relative to the impulse scale, is
    # below residual_tol, tested every check_every sweeps; tol and stop_test unused) or
    # "newton" (sweeps, then a proximal Newton method on the banded local problem for a step
    # they leave above residual_tol after newton_handover sweeps)
    solver: str = "nlgs"
    # 1, the tolerance on the residual of nncg, newton and stop_test "residual" (1e-8 is out
    # of reach of sweep-based iterations on some steps of a hyperstatic bed: BENCHMARKS.md,
    # "Contact solvers for issue 15")
    residual_tol: float = 1e-6
    # sweeps, nncg only (0: off): a step whose residual has not halved in this many sweeps,
    # and is below 10 residual_tol (engine/nncg.py STALL_FACTOR), stops there. The stall of a
    # hyperstatic bed: the velocities have converged while the impulses drift along the null
    # space of the Delassus matrix, and the residual sits on a floor for thousands of sweeps
    # (BENCHMARKS.md, "A stop for stalled steps")
    stall_sweeps: int = 0
    # m^2/s^2, nlgs only (0: off): the floor of the 'Quad' test's scale. A step whose impulses
    # produce a summed squared local velocity sum |W_kk r_k|^2 below it carries no force
    # worth the name, and converges once its sweep's change is below tol times the floor
    # (err = sqrt(sum |W dr|^2 / max(sum |W r|^2, quad_floor)); the energy sums of the
    # whole 'Quad' test are floored by the same number, in J/m). LMGC90's nlgs declares such
    # a step converged outright below 1e-18 (LMGC90_QUAD_FLOOR). Without the floor a falling
    # column with one contact closing at rounding level (u_n ~ -1e-17 m/s) grows that
    # impulse by rounding each sweep, the relative change falls as 1/sweeps, and the step
    # runs 1/tol sweeps (BENCHMARKS.md, "The 'Quad' test's floor")
    quad_floor: float = 0.0
    # newton only: the sweeps before and after the hand-over, "nncg" (the default) or "nlgs"
    # (the exact-skipping Gauss-Seidel tested on the residual every check_every sweeps: a
    # deep quiet column costs a few loads per contact instead of a solve), and how many sweeps
    # a step gets before it is handed over
    newton_sweeps: str = "nncg"
    newton_handover: int = 1000
    # the deposition's own dt (s), tol, check_every and solver; None: the discharge's. The
    # deposition's step cap max_settle_steps counts deposition steps; at the plate's removal
    # the warm-start impulses are rescaled to the discharge's dt (the same forces)
    deposition_dt: float | None = None
    deposition_tol: float | None = None
    deposition_check_every: int | None = None
    deposition_solver: str | None = None

    BOUNDS = {
        "dt": (1e-6, 1e-2, "s"),
        "theta": (0.5, 1.0, "1"),
        "tol": (1e-12, 1.0, "1"),
        "max_iter": (1, 10**7, "1"),
        "check_every": (1, 10**6, "1"),
        "alert": (0.0, 1.0, "m"),
        "settle_speed": (0.0, 1.0, "m/s"),
        "max_settle_steps": (0, 10**8, "1"),
        "stop_speed": (0.0, 1.0, "m/s"),
        "max_discharge_steps": (1, 10**8, "1"),
        "flow_speed": (0.0, 10.0, "m/s"),
        "g": (0.0, 100.0, "m/s^2"),
        "residual_tol": (1e-15, 1.0, "1"),
        "stall_sweeps": (0, 10**7, "1"),
        "quad_floor": (0.0, 1.0, "m^2/s^2"),
        "newton_handover": (1, 10**7, "1"),
    }

    def __post_init__(self):
        for name, (lo, hi, unit) in self.BOUNDS.items():
            value = getattr(self, name)
            self._check(name, value, lo, hi, unit)
        for name in PHASE_SETTINGS:
            value = getattr(self, f"deposition_{name}")
            if value is None or name == "solver":
                continue
            lo, hi, unit = self.BOUNDS[name]
            self._check(f"deposition_{name}", value, lo, hi, unit)
        if self.order not in ORDERS:
            raise ValueError(f"engine setting order={self.order!r}: allowed {sorted(ORDERS)}")
        if self.newton_sweeps not in NEWTON_SWEEPS:
            raise ValueError(f"engine setting newton_sweeps={self.newton_sweeps!r}: allowed "
                             f"{sorted(NEWTON_SWEEPS)}")
        if self.stop_test not in STOP_TESTS:
            raise ValueError(f"engine setting stop_test={self.stop_test!r}: allowed "
                             f"{sorted(STOP_TESTS)}")
        for name in ("solver", "deposition_solver"):
            value = getattr(self, name)
            if value not in SOLVERS and not (name != "solver" and value is None):
                raise ValueError(f"engine setting {name}={value!r}: allowed {sorted(SOLVERS)}")

    @staticmethod
    def _check(name, value, lo, hi, unit):
        base = name.removeprefix("deposition_")
        if isinstance(value, bool) or not isinstance(value, int | float) or value != value:
            raise ValueError(f"engine setting {name}={value!r}: must be a number")
        if not (lo <= value <= hi) or (base in ("dt", "tol") and value <= 0):
            raise ValueError(
                f"engine setting {name}={value!r} is out of range: allowed "
                f"{'(' if base in ('dt', 'tol') else '['}{lo}, {hi}] {unit}"
            )

    def replace(self, **changes) -> EngineSettings:
        return dataclasses.replace(self, **changes)

    @property
    def phased(self) -> bool:
        """The deposition has settings of its own."""
        return any(getattr(self, f"deposition_{n}") is not None for n in PHASE_SETTINGS)

    def deposition(self) -> EngineSettings:
        """The settings the deposition runs with (the discharge's where it has none)."""
        own = {n: getattr(self, f"deposition_{n}") for n in PHASE_SETTINGS}
        return self.replace(**{n: v for n, v in own.items() if v is not None},
                            **{f"deposition_{n}": None for n in PHASE_SETTINGS})

    def with_caps_scaled_from(self, base: EngineSettings, keep=()) -> EngineSettings:
        """These settings with ``base``'s step caps stretched to the same simulated durations
        (a study's setting made from a preset whose dt it changes): the discharge's cap by
        the discharge's dt, base.max_discharge_steps base.dt / dt (at least 1), the
        deposition's by the deposition's dt, which is what the settle phase runs at. A cap
        named in ``keep`` (the setting's own overrides) stays as it is."""
        s = self
        if "max_discharge_steps" not in keep:
            s = s.replace(max_discharge_steps=max(1, round(base.max_discharge_steps * base.dt
                                                           / s.dt)))
        if "max_settle_steps" not in keep:
            s = s.replace(max_settle_steps=round(base.max_settle_steps * base.deposition().dt
                                                 / s.deposition().dt))
        return s

    def as_dict(self) -> dict:
        out = dataclasses.asdict(self)
        for name in LATER_SETTINGS:
            if out[name] == EngineSettings.__dataclass_fields__[name].default:
                del out[name]
        return out

    def kernel(self, D, H, mu_p, mu_w, mu_b=None, base_y=0.0) -> KernelParams:
        return KernelParams(
            D=float(D), H=float(H), g=float(self.g), dt=float(self.dt), theta=float(self.theta),
            tol=float(self.tol), max_iter=int(self.max_iter),
            check_every=int(self.check_every), alert=float(self.alert),
            mu_p=float(mu_p), mu_w=float(mu_w),
            mu_b=float(mu_w if mu_b is None else mu_b), base_y=float(base_y),
            settle_speed=float(self.settle_speed), max_settle_steps=int(self.max_settle_steps),
            stop_speed=float(self.stop_speed), max_discharge_steps=int(self.max_discharge_steps),
            flow_speed=float(self.flow_speed), cold_start=int(bool(self.cold_start)),
            order=int(ORDERS[self.order]), skip=int(bool(self.skip_unchanged)),
            stop_test=int(STOP_TESTS[self.stop_test]), solver=int(SOLVERS[self.solver]),
            residual_tol=float(self.residual_tol), stall_sweeps=int(self.stall_sweeps),
            quad_floor=float(self.quad_floor),
            newton_sweeps=int(NEWTON_SWEEPS[self.newton_sweeps]),
            newton_handover=int(self.newton_handover),
        )


# Measured in paper_checks/speed_accuracy.md. The knob screening (N = 50, five scenes near the
# transition, 24 trials each) chose them; the paired study with power (512-1536 trials a scene,
# against a converged reference: nncg to a residual of 1e-6 at dt = 2.5e-4 s) found that every
# preset's J differs from the reference's by up to ~0.05 at one scene (paper -0.057, fast -0.044
# at D/d = 2.7, mu = 0.3; fine -0.059 at 2.8): the rigid problem's non-unique forces, not a
# preset's error alone.
#   paper  the paper's dt = 5e-4 s; the 20000-sweep cap leaves 8% of trials with a capped
#          step instead of 62% with 2000; 0.22 core-s per N = 50 trial
#   fast   dt = 1e-3 s, tol = 1e-3, tested every 10 sweeps: 0.16x the paper's cost, largest
#          overlap 3% of d; a bare three-disk arch does not hold even at 1.3 mu_c
#   fine   dt = 2.5e-4 s, tol = 1e-6: ~8x the paper's cost, overlaps 30x smaller, no gain in J
#   paper and fine floor the 'Quad' test's scale as LMGC90 does (quad_floor = 1e-18): on
#          trials that flow 2.6-3.8x fewer sweeps, 1.1-1.6x less time (median); fast keeps the
#          bare test (the default config's committed results were made with it; ~5% there)
PRESETS = {
    "paper": EngineSettings(quad_floor=LMGC90_QUAD_FLOOR),
    "fast": EngineSettings(dt=1e-3, tol=1e-3, check_every=10, max_discharge_steps=1000,
                           max_settle_steps=3000),
    "fine": EngineSettings(dt=2.5e-4, tol=1e-6, max_discharge_steps=4000, max_settle_steps=12000,
                           quad_floor=LMGC90_QUAD_FLOOR),
}


def preset(name: str, **overrides) -> EngineSettings:
    if name not in PRESETS:
        raise ValueError(f"accuracy={name!r}: allowed {sorted(PRESETS)}")
    return PRESETS[name].replace(**{k: v for k, v in overrides.items() if v is not None})
