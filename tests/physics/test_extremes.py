"""The engine at the edges of the parameter space (issue 6, "Stability at the extremes").

Every case must end (no hang), give no NaN, keep the interpenetration bounded (rigid
contacts: the solver never lets a gap close by more than a step's worth of error), and give
the outcome the physics expects, stated in a comment above each assertion. Sizes are small
(N <= 30, a few trials) except the N = 1000 case (one trial, short discharge).
"""

import numpy as np
import pytest
from conftest import (
    D_DISK,
    R_DISK,
    WEIGHT,
    assert_exit_within_a_step,
    bare_arch_threshold,
    force_rtol,
    run_disks,
    symmetric_arch,
)

from pipeclog import engine
from pipeclog.engine.state import DYREL
from pipeclog.model.observables import compute_observables
from pipeclog.model.protocol import ConvergenceWarning, PipePoint, run_trials
from pipeclog.model.settings import EngineSettings, preset

FLOWED, CLOGGED, UNDECIDED = engine.FLOWED, engine.CLOGGED, engine.UNDECIDED


def pen_bound(settings, height):
    """Largest interpenetration (m) the contact law allows a pile of this height (m).

    With the contact problem solved exactly, theta = 1/2 lets no gap close past zero: a contact
    found at the alert distance ends each step with a gap >= g_m / 2 >= 0 (test_dynamics). So
    an overlap is the error of the stopped Gauss-Seidel solve only: a sweep that changes the
    local velocities by less than tol (relative) leaves a contact closing at up to about
    tol v per step, v <= sqrt(2 g height) the speed of a disk landing from the pile's top;
    rigid contacts never push an overlap out, so these add up over the steps a landing
    disturbs the bed, which we take as 100 (50 ms at the paper's dt, the time the bed of a
    short column takes to come to rest; measured overlaps are 1e-6 to 3e-4 d at tol 1e-6 to
    1e-4, a fifth or less of this bound). A solve stopped at its sweep cap before tol has no
    such bound: those runs are checked by their flags instead.
    """
    return 100 * settings.tol * np.sqrt(2 * settings.g * height) * settings.dt


def check_overlap(pen, settings, height, capped):
    bound = pen_bound(settings, height)
    assert (capped | (pen < bound)).all(), (pen, bound)



def column(D_over_d, mu, N, trials, keep_state=False, **settings):
    """Pipe-protocol trials, checked for NaN and interpenetration; returns the results."""
    res = run_trials(PipePoint(D_DISK, D_over_d, mu, N), trials, EngineSettings(**settings),
                     keep_state=keep_state, threads=1)
    t_clog = engine.STAT_NAMES.index("t_clog")  # NaN by design when nothing clogged
    assert np.isfinite(np.delete(res.stats, t_clog, axis=1)).all()
    if keep_state:
        assert np.isfinite(res.disks).all() and np.isfinite(res.contacts).all()
    check_overlap(res.stat("max_penetration"), res.settings, res.H,
                  res.stat("cap_hits") + res.stat("cap_hits_settle") > 0)
    assert (res.stat("settled") == 1).all()  # the bed came to rest on the plate
    # an undecided trial is one that reached the step cap still moving, nothing else
    und = res.outcome == UNDECIDED
    cap = res.settings.max_discharge_steps
    assert (res.stat("discharge_steps")[und] == cap).all()
    assert (res.stat("max_speed_end")[und] >= res.settings.stop_speed).all()
    # a clogged trial ended with its remaining disks at rest
    clog = res.outcome == CLOGGED
    assert (res.stat("max_speed_end")[clog] < res.settings.stop_speed).all()
    assert (res.stat("remaining")[clog] > 0).all()
    assert (res.stat("remaining")[res.outcome == FLOWED] == 0).all()
    return res


def scene(x, y, D, mu, **kw):
    """A hand-placed scene through the protocol kernel, checked for NaN and overlap."""
    st, disk, cont = run_disks(x, y, D, mu, **kw)
    vals = np.array([v for k, v in st.items() if k != "t_clog"])
    assert np.isfinite(vals).all() and np.isfinite(disk).all() and np.isfinite(cont).all()
    s = EngineSettings(**{k: v for k, v in kw.items() if k in EngineSettings.BOUNDS
                          or k in ("order", "cold_start", "skip_unchanged", "solver")})
    check_overlap(st["max_penetration"], s, max(y) + R_DISK,
                  st["cap_hits"] + st["cap_hits_settle"] > 0)
    return st, disk, cont


# ---------------------------------------------------------------- friction: mu -> 0, mu large
@pytest.mark.parametrize("mu", [0.0, 1e-6])
def test_frictionless_columns_never_clog(mu, solver):
    # Physics: a three-disk arch at D/d = 2.6 needs mu >= tan(theta/2) = 0.33 even under an
    # infinite load (Eq. 7; bare: 3 sin th / (1 + 3 cos th) = 0.53). With mu = 0 or 1e-6 no
    # arch can carry any weight: every trial flows out.
    res = column(2.6, mu, 30, 4, solver=solver)
    assert (res.outcome == FLOWED).all(), res.outcome


@pytest.mark.parametrize("mu", [0.9, 2.0])
def test_high_friction_columns_clog(mu, solver, request):
    # Physics: for mu >= 1/sqrt(3) Eq. 8 allows arches at every D/d > 2, and D/d = 2.6 is deep
    # in the geometric regime (paper Fig. 2(b): J ~ 1 at mu >= 0.6): (nearly) every trial clogs.
    if solver == "nncg" and mu == 0.9:
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "nncg at residual_tol 1e-6: one of the 4 beds does not come to rest on the plate "
            "within max_settle_steps (settled = 0; measured 2026-12-17); nncg's stopping test "
            "for stalled steps is open (issue 15)")))
    res = column(2.6, mu, 30, 4, solver=solver)
    assert (res.outcome == CLOGGED).sum() >= 3, res.outcome


def test_bare_arch_holds_at_very_high_friction(solver):
    # Physics: mu = 2 is far above the bare arch's threshold (0.64 at D/d = 2.5): it holds.
    # The bare arch is statically determinate (force and torque balance), so its disk-disk
    # contacts mobilise f_t / f_n = 3 sin th / (1 + 3 cos th), whatever mu: large friction
    # must not inflate the tangential forces.
    x, y, D, theta = symmetric_arch(2.5)
    mu_c = bare_arch_threshold(theta)
    assert mu_c < 0.7
    st, _, cont = scene(x, y, D, 2.0, tol=1e-6, solver=solver)
    assert st["outcome"] == CLOGGED and st["remaining"] == 3
    pp = cont[cont[:, 1] >= 0]
    np.testing.assert_allclose(np.abs(pp[:, 5]) / pp[:, 4], mu_c, rtol=force_rtol(1e-6))


# ---------------------------------------------------------------- pipe width
def test_single_file_flows(solver):
    # Physics: at D/d = 1.05 the disks form a single file; a contact between two disks is
    # within 3 degrees of vertical, so wall friction (<= mu times a normal force of ~5% of the
    # load) cannot carry the file: every trial flows.
    res = column(1.05, 0.4, 20, 3, solver=solver)
    assert (res.outcome == FLOWED).all(), res.outcome


@pytest.mark.parametrize("D_over_d", [2.0, 2.0 + 1e-9, 2.0 - 1e-9])
@pytest.mark.parametrize("on_plate", [False, True])
def test_exactly_fitting_pair_falls_out(D_over_d, on_plate, solver):
    # Physics: two disks side by side touching both walls (exactly, or 1e-11 m loose or
    # tight) have only horizontal contact normals; gravity is vertical, so no normal force
    # arises (rigid contacts do not push an overlap apart) and friction, however large
    # (mu = 0.9), holds nothing: both fall freely and leave after sqrt(2 y / g).
    D = D_over_d * D_DISK
    y0 = R_DISK if on_plate else 0.05
    st, _, _ = scene([R_DISK, D - R_DISK], [y0, y0], D, 0.9, base=on_plate, solver=solver)
    assert st["outcome"] == FLOWED and st["remaining"] == 0
    assert_exit_within_a_step(st["t_end"], y0 + R_DISK, 5e-4)


@pytest.mark.parametrize("D_over_d", [3.0, 3.0 - 1e-9])
def test_exactly_fitting_row_of_three_falls_out(D_over_d, solver):
    # Physics: as for the pair: three disks in a row across D = 3d (or 1e-11 m tight) have
    # horizontal normals only; the force-free fall is the rigid solution from rest.
    D = D_over_d * D_DISK
    y0 = 0.05
    st, _, _ = scene([R_DISK, 0.5 * D, D - R_DISK], [y0] * 3, D, 0.9, base=False,
                     solver=solver)
    assert st["outcome"] == FLOWED and st["remaining"] == 0
    assert_exit_within_a_step(st["t_end"], y0 + R_DISK, 5e-4)


def test_nearly_flat_arch_holds_or_flags_non_convergence():
    # Physics: at D/d = 3 - 1e-9 the symmetric arch has theta = 3.2e-5 rad; statics holds it
    # for mu > 3 sin th / (1 + 3 cos th) = 2.4e-5, with disk-disk forces G (1 + 3 cos th) /
    # (2 sin th) ~ 6e4 G. The Delassus operator then has a condition number ~ 1/theta^2, so
    # Gauss-Seidel cannot converge within its cap: the engine may let the arch go, but only
    # with the non-convergence flagged (cap hits), never silently; if it holds, with the
    # static forces.
    x, y, D, theta = symmetric_arch(3.0 - 1e-9)
    assert bare_arch_threshold(theta) < 1e-4
    st, _, cont = scene(x, y, D, 0.4, tol=1e-6, max_discharge_steps=400)
    if st["outcome"] == CLOGGED:
        F2 = WEIGHT * (1 + 3 * np.cos(theta)) / (2 * np.sin(theta))
        np.testing.assert_allclose(cont[cont[:, 1] >= 0][:, 4], F2, rtol=1e-2)
    else:
        assert st["outcome"] == FLOWED
        assert st["cap_hits"] + st["cap_hits_settle"] > 0


@pytest.mark.parametrize("D_over_d", [2.0, 2.0 + 1e-9, 2.0 - 1e-9])
def test_columns_at_the_pair_fit_all_flow(D_over_d):
    # Physics: at D/d = 2 (and 1e-9 d either side, which changes no contact law) a
    # three-disk arch has theta = 60 degrees and needs mu >= tan(theta / 2) = 0.577 under a
    # heavy load (Eq. 7; Eq. 8: at mu = 0.4 arches hold only for D/d > 2.45), and the pair
    # that spans the pipe has horizontal normals only: at mu = 0.4 nothing can carry the
    # column, every trial flows out (supplement: "At mu = 0.4, clogging is observed for
    # D/d > 2.45"; the clogs at D/d = 2 need mu >= 0.6, Fig. 2(b)).
    res = column(D_over_d, 0.4, 20, 4)
    assert (res.outcome == FLOWED).all(), res.outcome


@pytest.mark.parametrize("D_over_d", [3.0, 3.0 - 1e-9])
def test_columns_at_the_row_fit_end_decided(D_over_d):
    # Physics: at D/d = 3 the three-disk arch is flat (horizontal normals: it carries
    # nothing); 1e-9 d narrower it holds statically with contact forces ~ 6e4 G that
    # Gauss-Seidel cannot converge to (test_nearly_flat_arch...). Either way the column must
    # settle, discharge and end decided: flowed, or clogged with the rest at rest (column()).
    res = column(D_over_d, 0.4, 20, 4)
    assert (res.outcome != UNDECIDED).all(), res.outcome


# ---------------------------------------------------------------- number of disks
def test_one_disk_flows():
    # Physics: a lone disk touches at most one wall at D/d = 2.6 and has nothing to wedge
    # against: after the plate is removed it falls d and leaves at sqrt(2 d / g).
    res = column(2.6, 0.4, 1, 2, keep_state=True)
    assert (res.outcome == FLOWED).all()
    for t in range(2):
        assert_exit_within_a_step(res.stat("t_end")[t], res.disks[t, 0, DYREL] + R_DISK, 5e-4)


def test_two_disks_flow():
    # Physics: a chain from wall to wall across D = 2.6 d needs at least three disks (two
    # span at most 2d); two disks cannot clog. Released at rest, both fall together: the
    # force-free fall is a rigid solution (no contact closes), so the upper disk leaves at the
    # exact discrete free-fall step of its top, the first n with
    # y_top - g h^2 (n (n - 1) / 2 + n theta) < 0 (test_dynamics).
    res = column(2.6, 0.4, 2, 3, keep_state=True)
    assert (res.outcome == FLOWED).all()
    s = res.settings
    n = np.arange(1, 2000)
    for t in range(3):
        y_top = res.disks[t, :, DYREL].max() + R_DISK
        first = n[y_top - s.g * s.dt**2 * (n * (n - 1) / 2 + n * s.theta) < 0][0]
        assert res.stat("discharge_steps")[t] == first


def test_thousand_disks_one_trial():
    # Physics: 1000 disks settle into a bed below the top of their initial column (nothing
    # rises without energy from outside: phi_b >= pi / (4 (1 + gap) D/d)) and no denser than
    # hexagonal packing (phi_b < pi / (2 sqrt 3), the densest packing of equal disks); over a
    # short discharge (50 steps,
    # 25 ms) the column either clogs or is still moving (undecided at the cap), nothing else.
    # (How long it takes is the benchmark's business, not a test's.)
    res = column(2.6, 0.4, 1000, 1, max_discharge_steps=50)
    phi = 1000 * np.pi * D_DISK**2 / (4 * res.stat("h_p_i")[0] * 2.6 * D_DISK)
    gap = res.point.gap
    assert np.pi / (4 * (1 + gap) * 2.6) <= phi < np.pi / (2 * np.sqrt(3)), phi
    assert res.outcome[0] in (CLOGGED, UNDECIDED)
    assert res.stat("overflow")[0] == 0  # contact capacity sufficed


def test_fast_disks_in_a_wide_pipe_keep_every_contact():
    # At dt = 1e-3 s (the fast preset) disks landing at ~10 m/s make the alert distance ~2 d
    # (twice the fastest disk's step): in a D/d = 3 pipe a disk then lists ~15 neighbours,
    # more than the 8 n + 16 rows a trial starts with. The list must grow: a contact left off
    # it is no contact, disks pass through each other (overlaps of a whole diameter) and the
    # bed is still moving at ~3 m/s when the deposition's steps run out. The campaign's seed
    # and its first trial at N = 500, D/d = 3.0, which did exactly that while the list could
    # not grow.
    s = preset("fast")
    res = run_trials(PipePoint(D_DISK, 3.0, 0.4, 500), [0], s, seed=20250101, threads=1)
    assert res.stat("overflow")[0] == 0
    # the bed comes to rest on the plate, well within the deposition's steps
    assert res.stat("settled")[0] == 1 and res.stat("settle_steps")[0] < s.max_settle_steps
    capped = res.stat("cap_hits") + res.stat("cap_hits_settle") > 0
    assert not capped[0]  # every step converged, so the overlap bound applies
    check_overlap(res.stat("max_penetration"), s, res.H, capped)


# ---------------------------------------------------------------- time step
@pytest.mark.parametrize("dt", [1e-5, 5e-3])
def test_free_fall_exit_time_at_extreme_steps(dt):
    # Physics: a free disk leaves at sqrt(2 (y0 + R) / g) to within one step.
    y0 = 0.1
    st, _, _ = scene([0.013], [y0], 0.026, 0.4, base=False, dt=dt, max_discharge_steps=40000)
    assert st["outcome"] == FLOWED
    assert_exit_within_a_step(st["t_end"], y0 + R_DISK, dt)


@pytest.mark.parametrize("dt", [1e-5, 5e-3])
@pytest.mark.parametrize("side", [0.9, 1.1])
def test_arch_threshold_at_extreme_steps(dt, side):
    # Physics: the bare arch's friction threshold is a static property, independent of dt:
    # 10% above it the arch holds, 10% below it falls out (short caps: 0.2 s of discharge).
    x, y, D, theta = symmetric_arch(2.5)
    mu = side * bare_arch_threshold(theta)
    steps = int(round(0.2 / dt))
    st, _, _ = scene(x, y, D, mu, dt=dt, tol=1e-6, max_discharge_steps=steps,
                     max_settle_steps=max(steps, 100))
    assert st["outcome"] == (CLOGGED if side > 1 else FLOWED)


def test_column_at_tiny_step_short_cap():
    # Physics: at dt = 1e-5 s the deposition is resolved finely (overlaps < 1e-4 d); with a
    # discharge cap of 50 ms the column of 10 disks (~0.1 m tall: its top needs ~0.14 s to
    # fall out) cannot have flowed out: it has clogged or is still moving.
    dt = 1e-5
    res = column(2.6, 0.4, 10, 1, dt=dt, max_settle_steps=200000, max_discharge_steps=5000)
    assert res.outcome[0] in (CLOGGED, UNDECIDED)
    assert res.stat("max_penetration")[0] < 1e-4 * D_DISK


def test_column_at_coarse_step():
    # Physics: at dt = 5e-3 s (10x the paper's) the protocol still settles the bed and ends
    # every discharge decided within its 1 s (200 steps); interpenetration stays below 1% d.
    res = column(2.6, 0.4, 20, 3, dt=5e-3, max_discharge_steps=200, max_settle_steps=2000)
    assert (res.outcome != UNDECIDED).all(), res.outcome


# ---------------------------------------------------------------- unreachable tolerance
UNREACHABLE = dict(tol=1e-12, max_iter=20, check_every=5)


def test_unreachable_tolerance_ends_and_flags():
    # Physics/numerics: 20 sweeps cannot bring the Quad residual to 1e-12, so every loaded
    # step ends at the cap: the run still ends, each such step is counted (cap_hits), the
    # trial is marked unhealthy, and the residual reported is above tol. The arch at D/d = 2.5
    # with mu = 0.9 (threshold 0.64) still holds: 20 sweeps are close enough.
    x, y, D, _ = symmetric_arch(2.5)
    st, _, _ = scene(x, y, D, 0.9, **UNREACHABLE)
    assert st["outcome"] == CLOGGED
    assert st["cap_hits"] > 0 and st["max_residual"] > 1e-12
    assert st["iterations_max"] == 20
    # the clog is decided on a step that stopped at the cap: that trial is not healthy
    assert st["final_converged"] == 0
    res = column(2.6, 0.4, 20, 2, **UNREACHABLE)
    assert (res.stat("cap_hits") > 0).all()
    obs = compute_observables(res, ["core"])
    # a trial whose deciding step did not converge is unhealthy; one that flowed out ended
    # on a contact-free step, which has nothing to converge
    decided_on_cap = res.stat("final_converged") == 0
    assert (obs["healthy"][decided_on_cap] == 0).all()
    assert (decided_on_cap | (res.outcome == FLOWED)).all()


def test_unreachable_tolerance_warns():
    # The non-convergence is also said out loud: run_trials warns (ConvergenceWarning naming
    # the sweep cap and the tolerance) when a trial's discharge hit the cap.
    with pytest.warns(ConvergenceWarning, match=r"hit its cap of 20 sweeps.*tol=1e-12"):
        run_trials(PipePoint(D_DISK, 2.6, 0.4, 20), 1, EngineSettings(**UNREACHABLE))
