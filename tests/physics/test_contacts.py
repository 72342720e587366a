"""Contact detection and its bookkeeping against brute force and geometry: the broad phase,
the walls as capsules (rounded ends), the capacity of the contact list and of the warm-start
slots, and the initial column of the protocol.

Detection is called directly (engine/contacts.py ``detect``) on hand-made configurations; the
expectations are computed here from the geometry, pair by pair, with no sweep.
"""

import numpy as np
import pytest
from conftest import D_DISK, R_DISK, RHO

from pipeclog import engine
from pipeclog.engine.contacts import detect, remember, warm_start
from pipeclog.engine.state import (
    BASE,
    W_C,
    W_CI,
    W_CJ,
    W_PERM,
    W_R,
    W_WS_CNT,
    W_WS_J,
    W_WS_R,
    WALL_LEFT,
    WALL_RIGHT,
    WARM_SLOTS,
    grow_contacts,
)
from pipeclog.model.protocol import PipePoint, initial_column, pipe_height
from pipeclog.model.settings import EngineSettings


def run_detect(x, y, rad, D, H, alert, has_base=True, cap=None, mu=(0.5, 0.3, 0.2)):
    """detect() on disks at (x, y); returns (contacts as {(i, j): (nx, ny, gap, wn, wt, mu)},
    the list in detection order, overflow, the count detect returned)."""
    x, y, rad = (np.asarray(a, float) for a in (x, y, rad))
    n = len(x)
    im, iI = engine.inverse_mass_and_inertia(rad, np.full(n, RHO))
    p = EngineSettings().kernel(D, H, mu[0], mu[1], mu_b=mu[2], base_y=0.0)
    cap = engine.contact_capacity(n) if cap is None else cap
    ci, cj, C = np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6))
    order = np.argsort(y, kind="stable")
    m, overflow = detect(order, n, x, y, rad, rad.max(), im, iI, has_base, p, alert, ci, cj, C)
    found = [((int(ci[k]), int(cj[k])), tuple(C[k])) for k in range(min(m, cap))]
    return dict(found), found, overflow, m


def brute_force(x, y, rad, D, H, alert, has_base=True, mu=(0.5, 0.3, 0.2)):
    """Every contact with gap <= alert, from the geometry: pairs (i < j, normal from j to i),
    each wall as the segment x = 0 (or D), 0 <= y <= H (closest point: y clipped to
    [0, H]), the plate y = 0."""
    mass = RHO * np.pi * rad**2
    inertia = 0.5 * mass * rad**2
    out = {}
    n = len(x)
    for i in range(n):
        wn = 1 / mass[i]
        wt = wn + rad[i] ** 2 / inertia[i]
        for wall, xw in ((WALL_LEFT, 0.0), (WALL_RIGHT, D)):
            dx, dy = x[i] - xw, y[i] - min(max(y[i], 0.0), H)
            dist = np.hypot(dx, dy)
            if dist - rad[i] <= alert:
                out[(i, wall)] = (dx / dist, dy / dist, dist - rad[i], wn, wt, mu[1])
        if has_base and y[i] - rad[i] <= alert:
            out[(i, BASE)] = (0.0, 1.0, y[i] - rad[i], wn, wt, mu[2])
        for j in range(i + 1, n):
            dx, dy = x[i] - x[j], y[i] - y[j]
            dist = np.hypot(dx, dy)
            if dist - rad[i] - rad[j] <= alert:
                wn2 = 1 / mass[i] + 1 / mass[j]
                wt2 = wn2 + rad[i] ** 2 / inertia[i] + rad[j] ** 2 / inertia[j]
                out[(i, j)] = (dx / dist, dy / dist, dist - rad[i] - rad[j], wn2, wt2, mu[0])
    return out


def dense_packing(rng, n, D, r_lo, r_hi, slack):
    """Disks dropped one by one at random x, each coming to rest on the highest disk below
    (or the plate), then lifted by a random slack in [0, slack]: a dense, polydisperse
    column with many gaps on both sides of any alert distance."""
    xs, ys, rs = [], [], []
    for _ in range(n):
        r = rng.uniform(r_lo, r_hi)
        x = rng.uniform(r, D - r)
        y = r
        for a, c, q in zip(xs, ys, rs, strict=True):
            if abs(x - a) < r + q:
                y = max(y, c + np.sqrt((r + q) ** 2 - (x - a) ** 2))
        xs.append(x)
        ys.append(y + rng.uniform(0, slack))
        rs.append(r)
    return np.array(xs), np.array(ys), np.array(rs)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("alert", [1e-4, 2e-3])
def test_broad_phase_finds_exactly_the_brute_force_contacts(seed, alert):
    # A polydisperse column (radii 0.5 to 1.5 R, so the sweep's reach must use the largest
    # radius) in a pipe 2.6 d wide, with the top disks above the walls' upper end: the sweep
    # over the height order must return the same contacts as the test of every pair, with
    # the same normal, gap, Delassus diagonal and friction coefficient.
    rng = np.random.default_rng(seed)
    D = 2.6 * D_DISK
    x, y, rad = dense_packing(rng, 60, D, 0.5 * R_DISK, 1.5 * R_DISK, 1.5 * alert)
    H = 0.8 * y.max()
    got, _, overflow, _ = run_detect(x, y, rad, D, H, alert)
    want = brute_force(x, y, rad, D, H, alert)
    assert not overflow
    assert set(got) == set(want)
    # the column tests something: many pairs in contact and many just beyond the alert
    # distance (a sweep that stops early or reaches too far would differ on them)
    assert sum(j >= 0 for _, j in want) >= 40
    assert len(brute_force(x, y, rad, D, H, 3 * alert)) - len(want) >= 10
    for key, row in want.items():
        np.testing.assert_allclose(got[key], row, rtol=1e-12, atol=1e-15, err_msg=str(key))


@pytest.mark.parametrize("end", ["lower", "upper"])
@pytest.mark.parametrize("wall", [WALL_LEFT, WALL_RIGHT])
@pytest.mark.parametrize("angle", [0.2, 0.8, 1.4])
def test_wall_ends_are_rounded(end, wall, angle):
    # The walls are zero-thickness capsules: past an end, a disk meets the end point, with the
    # normal from that point to its centre and the gap |centre - point| - R. A disk at a
    # distance R + a/2 from the corner, at `angle` from the wall's axis, is in contact; at
    # R + 2a it is not (a: alert distance).
    D, H, a = 2.6 * D_DISK, 0.5, 1e-3
    xw = 0.0 if wall == WALL_LEFT else D
    yw = 0.0 if end == "lower" else H
    inward = 1.0 if wall == WALL_LEFT else -1.0
    outward = -1.0 if end == "lower" else 1.0
    for dist, touching in ((R_DISK + 0.5 * a, True), (R_DISK + 2 * a, False)):
        nx, ny = inward * np.sin(angle), outward * np.cos(angle)
        x, y = xw + dist * nx, yw + dist * ny
        got, _, _, _ = run_detect([x], [y], [R_DISK], D, H, a, has_base=False)
        assert ((0, wall) in got) == touching
        if touching:
            np.testing.assert_allclose(got[(0, wall)][:3], (nx, ny, 0.5 * a), rtol=1e-12,
                                       atol=1e-15)


def test_a_full_contact_list_is_flagged_and_counts_every_contact():
    # With room for fewer contacts than there are, detection must say so (overflow), keep
    # the ones it found first, never write past the list, and count them all (the room the
    # step is taken again with).
    rng = np.random.default_rng(4)
    D = 2.6 * D_DISK
    x, y, rad = dense_packing(rng, 20, D, R_DISK, R_DISK, 0.0)
    _, full, overflow, m = run_detect(x, y, rad, D, 1.0, 1e-3)
    assert not overflow and len(full) > 20 and m == len(full)
    cap = len(full) - 5
    _, part, overflow, m = run_detect(x, y, rad, D, 1.0, 1e-3, cap=cap)
    assert overflow and part == full[:cap] and m == len(full)
    _, exact, overflow, m = run_detect(x, y, rad, D, 1.0, 1e-3, cap=len(full))
    assert not overflow and exact == full and m == len(full)


def test_contact_capacity_covers_every_contact_a_pipe_allows():
    # Equal disks in a pipe narrower than 3 d: a disk touches at most 6 others (the 2D kissing
    # number), so at most 3 n pairs, plus at most one wall each side and the plate per disk:
    # 6 n contacts at most; the alert distance (1e-3 m = d / 10) adds no seventh neighbour.
    # (A step with fast disks lists more, at an alert distance that grows with their speed:
    # the list then grows, test_engine_physics.py.)
    for n in (1, 2, 10, 500, 5000):
        assert engine.contact_capacity(n) >= 6 * n
    # a disk is the candidate of at most its 6 neighbours and 2 obstacles (a wall, the
    # plate): the warm-start slots hold all of them
    assert WARM_SLOTS >= 8


def test_grown_contact_arrays_keep_the_slots_state_py_documents():
    # W's slots as engine/state.py names them: a grown W has per-contact rows of the stated
    # shapes and types, room for the contacts asked for (at least twice the rows), and the
    # very same per-disk warm-start memory.
    n, cap = 5, 4
    W = (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
         np.zeros((cap, 2)), np.empty(cap, np.int64), np.arange(n, dtype=np.int64),
         np.zeros((n, WARM_SLOTS), np.int64), np.ones((n, WARM_SLOTS, 2)))
    for m in (3, 9, 40):
        W2 = grow_contacts(W, m)
        rows = W2[W_CI].shape[0]
        assert len(W2) == 8 and rows >= max(m, 2 * cap)
        for slot in (W_CI, W_CJ, W_PERM):
            assert W2[slot].shape == (rows,) and W2[slot].dtype == np.int64
        assert W2[W_C].shape == (rows, 6) and W2[W_R].shape == (rows, 2)
        assert (W2[W_R] == 0.0).all()  # no impulse before the warm start
        for slot in (W_WS_CNT, W_WS_J, W_WS_R):
            assert np.shares_memory(W2[slot], W[slot])
            np.testing.assert_array_equal(W2[slot], W[slot])


def test_warm_start_slots_overflow_drops_only_the_extra_contacts():
    # More contacts for one candidate than it has slots: the first WARM_SLOTS are remembered
    # and found again with their impulses; the rest start from zero (Gauss-Seidel then solves
    # them from scratch), and no other disk's memory is touched.
    n = WARM_SLOTS + 4
    m = WARM_SLOTS + 3 + 1  # disk 0 with WARM_SLOTS + 3 antagonists, disk 1 with one
    ci = np.array([0] * (WARM_SLOTS + 3) + [1], np.int64)
    cj = np.array(list(range(2, WARM_SLOTS + 5)) + [0], np.int64)
    R = np.column_stack([np.arange(1.0, m + 1), -np.arange(1.0, m + 1)])
    order = np.arange(n)
    ws_cnt = np.zeros(n, np.int64)
    ws_j = np.empty((n, WARM_SLOTS), np.int64)
    ws_r = np.empty((n, WARM_SLOTS, 2))
    remember(m, ci, cj, R, order, n, ws_cnt, ws_j, ws_r)
    R2 = np.full((m, 2), np.nan)
    warm_start(m, ci, cj, R2, ws_cnt, ws_j, ws_r)
    np.testing.assert_array_equal(R2[:WARM_SLOTS], R[:WARM_SLOTS])
    np.testing.assert_array_equal(R2[WARM_SLOTS:-1], 0.0)
    np.testing.assert_array_equal(R2[-1], R[-1])


# ---------------------------------------------------------------- the initial column
@pytest.mark.parametrize("D_over_d", [1.5, 2.6, 4.0])
@pytest.mark.parametrize("N", [1, 7, 40])
def test_initial_column_is_one_disk_per_row(D_over_d, N):
    # The protocol's preparation: one disk per row, rows d (1 + gap) apart (so no two disks
    # overlap whatever their lateral positions), the lowest gap d above the plate, every disk
    # between the walls; the walls end two diameters above the column's top.
    point = PipePoint(D_DISK, D_over_d, 0.4, N)
    x, y = initial_column(point, np.random.default_rng(11))
    d, gap = point.d, point.gap
    np.testing.assert_allclose(y, 0.5 * d + gap * d + d * (1 + gap) * np.arange(N),
                               rtol=1e-12)
    assert (x >= 0.5 * d).all() and (x <= point.D - 0.5 * d).all()
    if N > 1:
        assert np.unique(x).size == N  # random lateral positions
    top = y[-1] + 0.5 * d
    assert pipe_height(point) == pytest.approx(top + 2 * d, rel=1e-12)
