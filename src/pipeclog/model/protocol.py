"""The pipe scene of the paper: initial placement, seeds, and batches of trials.

Preparation (paper, Methods and supplement): the N disks are placed at once with a prescribed
gap inside the closed pipe, with random lateral positions, then fall and settle on the base
plate. Here they are laid out one disk per row, row pitch d (1 + gap) (so no two overlap
whatever their lateral positions), the lowest gap d above the plate, each disk at a uniformly
random lateral position between the walls. The wall height H is the top of that initial column
plus two diameters.

A trial's random numbers come only from its coordinates and index (numpy SeedSequence with
spawn key (d in um, D/d in 1e-6, mu in 1e-6, N, trial)), never from the job that ran it, so a
trial's result does not depend on how trials are split into chunks.

Polydisperse disks (``PipePoint.dispersity`` > 0, beyond the paper): each trial draws its N
diameters first, from the same generator, with mean d and relative standard deviation
``dispersity`` (``size_distribution`` "uniform": uniform on d (1 +- sqrt(3) dispersity);
"gaussian": normal, redrawn outside d (1 +- 2 dispersity), so its standard deviation is 0.88
dispersity d), then the lateral positions (each disk between the walls) and the rows (each
row's pitch the two radii plus the gap). With ``dispersity`` = 0 no diameter is drawn and the
trial is the monodisperse one, bit for bit.

Sequential filling (``PipePoint.filling`` "sequential", beyond the paper's simulations; the
experiment's filling, Methods: disks introduced "randomly and sequentially" from the top of
the pipe with the outlet closed): the same random lateral positions, but the disks enter one
at a time, bottom row's first, each dropped from rest at the top of the walls once the bed is
at rest again (engine.trial._fill_one_by_one). By hand, a disk falls the pipe's height in a
quarter of a second and the bed comes to rest in less, so each disk meets a bed at rest: the
slow-hand limit this rule takes. The default "simultaneous" is the paper's, bit for bit.
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numba
import numpy as np

from pipeclog import engine
from pipeclog.data.points import coordinate_key
from pipeclog.engine.state import DALIVE, DTF, DX, DY, DYREL, NDISK
from pipeclog.model import spheres
from pipeclog.model.settings import QUIET_SPEED, STEEL_DENSITY, EngineSettings

SEED_RULE = (
    "numpy.random.SeedSequence(entropy=seed, spawn_key=(round(d*1e6), round(D_over_d*1e6), "
    "round(mu*1e6), N, trial)); placement from default_rng(seq), solver RNG from "
    "seq.generate_state(1, uint64)"
)
DEFAULT_SEED = 20250101
DEFAULT_GAP = 0.1  # prescribed vertical gap between rows, in units of d
SIZE_DISTRIBUTIONS = ("uniform", "gaussian")
FILLINGS = ("simultaneous", "sequential")  # the column at once (the paper's), or disk by disk
MAX_DISPERSITY = 0.25  # 1: relative standard deviation of the diameters, at most
MAX_N = 1_000_000  # disks in one trial, at most (the config schema's bound)
# the largest diameter a distribution can draw, over d, at relative standard deviation w
_SPREAD = {"uniform": np.sqrt(3.0), "gaussian": 2.0}


@dataclasses.dataclass(frozen=True)
class PipePoint:
    """One point of the parameter space (SI units)."""

    d: float  # m, disk diameter
    D_over_d: float  # 1, pipe width over disk diameter
    mu: float  # 1, friction coefficient (mu_p = mu_w = mu unless mu_w is given)
    N: int  # number of disks
    mu_w: float | None = None  # 1, disk-wall friction if different from mu
    density: float = STEEL_DENSITY  # kg/m^3
    gap: float = DEFAULT_GAP  # 1, vertical row gap over d
    dispersity: float = 0.0  # 1, relative standard deviation of the diameters (0: all d)
    size_distribution: str = "uniform"  # of the diameters, when dispersity > 0
    filling: str = "simultaneous"  # FILLINGS: how the bed is made before the plate's removal
    dimension: int = 2  # 2: disks between two walls (the paper); 3: spheres in a cylinder

    def __post_init__(self):
        check_number("d", self.d, 1e-5, 1.0, "m", open_low=False)
        check_number("D_over_d", self.D_over_d, 1.0, 100.0, "1", open_low=True)
        check_number("mu", self.mu, 0.0, 100.0, "1")
        if self.mu_w is not None:
            check_number("mu_w", self.mu_w, 0.0, 100.0, "1")
        check_number("density", self.density, 0.0, 1e6, "kg/m^3", open_low=True)
        check_number("gap", self.gap, 0.0, 10.0, "1")
        if (isinstance(self.N, bool) or not isinstance(self.N, int | np.integer)
                or not 1 <= self.N <= MAX_N):
            raise ValueError(f"N={self.N!r}: must be an integer, allowed 1 to {MAX_N:,}")
        check_number("dispersity", self.dispersity, 0.0, MAX_DISPERSITY, "1")
        if self.size_distribution not in SIZE_DISTRIBUTIONS:
            raise ValueError(f"size_distribution={self.size_distribution!r}: one of "
                             f"{list(SIZE_DISTRIBUTIONS)}")
        if self.filling not in FILLINGS:
            raise ValueError(f"filling={self.filling!r}: one of {list(FILLINGS)}")
        if isinstance(self.dimension, bool) or self.dimension not in spheres.DIMENSIONS:
            raise ValueError(f"dimension={self.dimension!r}: allowed {list(spheres.DIMENSIONS)}")
        if self.dimension == 3:
            spheres.check_point(self)
        if self.d_max >= self.D:
            raise ValueError(
                f"D_over_d={self.D_over_d!r}: the largest disk of dispersity={self.dispersity} "
                f"({self.size_distribution}) is {self.d_max / self.d:.3g} d, which does not fit "
                f"the pipe: allowed D_over_d > {self.d_max / self.d:.3g}")

    @property
    def d_max(self) -> float:
        """m: the largest diameter the size distribution can draw (d if monodisperse)."""
        if self.dispersity == 0:
            return self.d
        return self.d * (1.0 + _SPREAD[self.size_distribution] * self.dispersity)

    @property
    def D(self) -> float:
        return self.D_over_d * self.d


def check_number(name, value, lo, hi, unit, open_low=False):
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating) or (
        value != value
    ):
        raise ValueError(f"{name}={value!r}: must be a number")
    if (value <= lo if open_low else value < lo) or value > hi:
        lb = "(" if open_low else "["
        unit = "(dimensionless)" if unit == "1" else unit
        raise ValueError(f"{name}={value!r} is out of range: allowed {lb}{lo}, {hi}] {unit}")


def seed_sequence(point: PipePoint, trial: int, seed: int = DEFAULT_SEED):
    # the coordinates' keys (pipeclog.data.points): two values are the same grid point exactly
    # when they seed the same trials
    key = (coordinate_key(point.d), coordinate_key(point.D_over_d), coordinate_key(point.mu),
           int(point.N), int(trial))
    return np.random.SeedSequence(entropy=int(seed), spawn_key=key)


def disk_diameters(point: PipePoint, rng: np.random.Generator) -> np.ndarray:
    """The N diameters (m) of a trial; no draw from ``rng`` when the point is monodisperse."""
    d, w, n = point.d, point.dispersity, point.N
    if w == 0:
        return np.full(n, d)
    if point.size_distribution == "uniform":
        return d * (1.0 + np.sqrt(3.0) * w * (2.0 * rng.random(n) - 1.0))
    z = rng.standard_normal(n)
    out = np.abs(z) > 2.0
    while out.any():  # truncated at two standard deviations: redraw those outside
        z[out] = rng.standard_normal(int(out.sum()))
        out = np.abs(z) > 2.0
    return d * (1.0 + w * z)


def initial_column(point: PipePoint, rng: np.random.Generator, diameters=None):
    """Centres (x[N], y[N]) in m of the initial column, bottom row just above the plate, for
    disks of these ``diameters`` (default: all d)."""
    d = point.d
    D = point.D
    if diameters is None or point.dispersity == 0:
        x = 0.5 * d + (D - d) * rng.random(point.N)
        y = 0.5 * d + point.gap * d + d * (1.0 + point.gap) * np.arange(point.N)
        return x, y
    r = 0.5 * np.asarray(diameters, float)
    x = r + (D - 2.0 * r) * rng.random(point.N)
    pitch = np.concatenate([[r[0] + point.gap * d], r[1:] + r[:-1] + point.gap * d])
    return x, np.cumsum(pitch)


def pipe_height(point: PipePoint) -> float:
    """m: the walls' height, two of the largest diameters above the tallest initial column."""
    if point.dispersity == 0:
        return point.d * (1.0 + point.gap) * point.N + 2.0 * point.d
    return (point.d_max + point.gap * point.d) * point.N + 2.0 * point.d_max


@dataclasses.dataclass
class TrialResults:
    """Per-trial results of a batch. ``stats[T, NSTATS]`` (columns: engine.STAT_NAMES),
    and when kept: ``disks[T, N, 5]`` (final x, y, alive, t_f, y at release) and
    ``contacts[T, cap, 6]`` with ``n_contacts[T]``."""

    point: PipePoint
    settings: EngineSettings
    trials: np.ndarray
    seed: int
    stats: np.ndarray
    disks: np.ndarray | None
    contacts: np.ndarray | None
    D: float
    H: float
    wall_seconds: float
    threads: int
    diameters: np.ndarray | None = None  # m, [T, N]: each trial's disks (None: all d)
    # spheres (dimension 3) with keep_state: the bed's contacts at the plate's removal,
    # [T, cap, 7] as ``contacts`` (rows past them have candidate -9)
    contacts_release: np.ndarray | None = None

    def stat(self, name):
        return self.stats[:, engine.STAT_NAMES.index(name)]

    @property
    def outcome(self):
        return self.stat("outcome").astype(np.int8)

    @property
    def n_contacts(self):
        return self.stat("contacts_final").astype(np.int64)


def fill_from(point: PipePoint, H: float) -> float:
    """m: the height sequentially filled disks are dropped from (the walls' top H), or 0 for
    the simultaneous filling (the kernel's ``fill_from``)."""
    return float(H) if point.filling == "sequential" else 0.0


def kernel_params(point: PipePoint, settings: EngineSettings):
    """(wall height H in m, the kernels' parameter tuple) of a point (the discharge's)."""
    H = pipe_height(point)
    mu_w = point.mu if point.mu_w is None else point.mu_w
    return H, settings.kernel(point.D, H, point.mu, mu_w)


def phase_params(point: PipePoint, settings: EngineSettings):
    """(H in m, the deposition's parameter tuple, the discharge's) of a point."""
    H, p = kernel_params(point, settings)
    if not settings.phased:
        return H, p, p
    return H, kernel_params(point, settings.deposition())[1], p


def prepare(point: PipePoint, trials, seed=DEFAULT_SEED, diameters=False):
    """Initial centres X0[T, N], Y0 (m) and solver seeds[T] of the trials; with
    ``diameters``, also the diameters DIAM[T, N] (m)."""
    trials = np.asarray(trials, dtype=np.int64)
    T, n = len(trials), point.N
    X0 = np.empty((T, n))
    Y0 = np.empty((T, n))
    DIAM = np.empty((T, n))
    seeds = np.empty(T, np.uint64)
    for k, t in enumerate(trials):
        seq = seed_sequence(point, int(t), seed)
        rng = np.random.default_rng(seq)
        DIAM[k] = disk_diameters(point, rng)
        X0[k], Y0[k] = initial_column(point, rng, DIAM[k])
        seeds[k] = seq.generate_state(1, np.uint64)[0]
    return (X0, Y0, seeds, DIAM) if diameters else (X0, Y0, seeds)


def trial_indices(trials) -> np.ndarray:
    """The trial indices of a batch: ``trials`` a count T (0 ... T-1) or a sequence."""
    if isinstance(trials, int | np.integer):
        return np.arange(int(trials), dtype=np.int64)
    return np.asarray(trials, dtype=np.int64)


def batch_arrays(point: PipePoint, trials, seed, keep_state):
    """The inputs and output buffers of a batch: (trial indices, X0[T, n], Y0, seeds[T],
    RAD, RHO, stats[T, NSTATS], disks, conts), the last two of one trial unless kept."""
    trials = trial_indices(trials)
    X0, Y0, seeds, DIAM = prepare(point, trials, seed, diameters=True)
    T, n = X0.shape
    RAD = np.full((T, n), 0.5 * point.d) if point.dispersity == 0 else 0.5 * DIAM
    RHO = np.full((T, n), point.density)
    cap = engine.contact_capacity(n)
    stats = np.zeros((T, engine.NSTATS))
    disks = np.zeros((T if keep_state else 1, n, NDISK))
    conts = np.zeros((T if keep_state else 1, cap, 6))
    return trials, X0, Y0, seeds, RAD, RHO, stats, disks, conts


def run_timed(threads, batch):
    """Run ``batch()`` (a parallel kernel over trials, one trial per chunk) on ``threads``
    numba threads (default: all); returns (wall seconds, threads)."""
    threads = threads or numba.config.NUMBA_NUM_THREADS
    old = numba.get_num_threads()
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    t0 = time.perf_counter()
    try:
        with numba.parallel_chunksize(1):
            batch()
    finally:
        numba.set_num_threads(old)
    return time.perf_counter() - t0, threads


def run_trials(point: PipePoint, trials, settings: EngineSettings | None = None,
               seed: int = DEFAULT_SEED, keep_state: bool = False, threads: int | None = None):
    """Run the trials with these indices (an int or a sequence) at one point, in parallel."""
    settings = settings or EngineSettings()
    if point.dimension == 3:
        return _run_sphere_trials(point, trials, settings, seed, keep_state, threads)
    trials, X0, Y0, seeds, RAD, RHO, stats, disks, conts = batch_arrays(point, trials, seed,
                                                                         keep_state)
    H, pd, p = phase_params(point, settings)
    wall, threads = run_timed(threads, lambda: engine.run_batch(
        X0, Y0, RAD, RHO, pd, p, seeds, stats, disks, conts, keep_state, fill_from(point, H)))
    _warn_unhealthy(point, settings, stats)
    return TrialResults(point, settings, trials, int(seed), stats,
                        disks if keep_state else None, conts if keep_state else None,
                        point.D, H, wall, threads,
                        diameters=2.0 * RAD if point.dispersity > 0 else None)


def _run_sphere_trials(point, trials, settings, seed, keep_state, threads):
    """``run_trials`` for spheres in a cylinder (model/spheres.py): the same seeds, the same
    results record (disks[T, N, 8]: the 2D columns, then z, x and z at the release;
    contacts[T, cap, 7]: (i, j, n_x, n_y, n_z, f_n, |f_t|) in N; with ``keep_state``,
    ``contacts_release`` too: the bed's at the plate's removal)."""
    spheres.check_settings(settings)
    trials = trial_indices(trials)
    rngs = [np.random.default_rng(seed_sequence(point, int(t), seed)) for t in trials]
    X0, RAD, RHO, stats, disks, conts, rel = spheres.batch_arrays(point, rngs, keep_state)
    H, pd, p = phase_params(point, settings)
    wall, threads = run_timed(threads, lambda: spheres.run_batch(
        X0, RAD, RHO, pd, p, stats, disks, conts, rel, keep_state))
    _warn_unhealthy(point, settings, stats)
    return TrialResults(point, settings, trials, int(seed), stats,
                        disks if keep_state else None, conts if keep_state else None,
                        point.D, H, wall, threads,
                        contacts_release=rel if keep_state else None)


class ConvergenceWarning(UserWarning):
    """The contact solver stopped at its iteration cap, or the bed did not settle, in trials."""


def _tolerance(settings) -> str:
    if settings.solver in ("nncg", "newton"):
        return f"residual_tol={settings.residual_tol}"
    return f"tol={settings.tol}"


def _warn_unhealthy(point, settings, stats):
    capped = int((stats[:, engine.STAT_NAMES.index("cap_hits")] > 0).sum())
    # a disk may roll on the plate for ever (no rolling resistance): only a loud bed counts
    unsettled = int((stats[:, engine.STAT_NAMES.index("release_speed")] >= QUIET_SPEED).sum())
    if capped:
        warnings.warn(
            f"{capped} of {len(stats)} trials at D/d={point.D_over_d}, mu={point.mu}, "
            f"N={point.N}: the contact solver ({settings.solver}) hit its cap of "
            f"{settings.max_iter} sweeps during the discharge without reaching its tolerance "
            f"({_tolerance(settings)}; flagged in cap_hits; a trial "
            "whose deciding last step stopped there is unhealthy)",
            ConvergenceWarning, stacklevel=3)
    if unsettled:
        warnings.warn(
            f"{unsettled} of {len(stats)} trials at D/d={point.D_over_d}, mu={point.mu}, "
            f"N={point.N}: the bed still moved faster than {QUIET_SPEED} m/s after "
            f"{settings.max_settle_steps} deposition steps (release_speed; the trials count as "
            "unhealthy)", ConvergenceWarning, stacklevel=3)


def run_single(point: PipePoint, trial: int, settings: EngineSettings | None = None,
               seed: int = DEFAULT_SEED, snapshot_times=()):
    """One trial, serially, with snapshots of the discharge at the given times (s after the
    plate's removal; a time past the end shows the final state)."""
    settings = settings or EngineSettings()
    if point.dimension == 3:
        raise ValueError("dimension=3: a single trial with snapshots is for disks only; "
                         "run_trials runs spheres")
    X0, Y0, seeds, DIAM = prepare(point, [trial], seed, diameters=True)
    n = point.N
    rad = np.full(n, 0.5 * point.d) if point.dispersity == 0 else 0.5 * DIAM[0]
    rho = np.full(n, point.density)
    H, pd, p = phase_params(point, settings)
    cap = engine.contact_capacity(n)
    steps = np.array(sorted(int(round(t / settings.dt)) for t in snapshot_times), np.int64)
    S = len(steps)
    stats = np.zeros(engine.NSTATS)
    disk = np.zeros((n, NDISK))
    cont = np.zeros((cap, 6))
    snap_disk = np.zeros((S, n, 3))
    snap_cont = np.zeros((S, cap, 6))
    snap_nc = np.zeros(S, np.int64)
    engine.run_trial(X0[0], Y0[0], rad, rho, True, pd, p, seeds[0], stats, disk, cont, steps,
                     snap_disk, snap_cont, snap_nc, fill_from(point, H))
    n_contacts = int(stats[engine.STAT_NAMES.index("contacts_final")])
    return dict(stats=stats, disk=disk, contacts=cont[:n_contacts], snap_steps=steps,
                diameters=2.0 * rad,
                snap_disk=snap_disk, snap_contacts=snap_cont, snap_nc=snap_nc, D=point.D, H=H,
                dt=settings.dt)


__all__ = ["PipePoint", "run_trials", "run_single", "SEED_RULE", "DALIVE", "DTF", "DX", "DY",
           "DYREL"]
