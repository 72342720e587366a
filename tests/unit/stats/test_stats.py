"""Estimators of pipeclog.stats.intervals against known answers: binomial coverage, known
thresholds."""

import numpy as np
import pytest

from pipeclog.stats import intervals as stats

GRID = np.array([2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7])
REPLICATES = 2000  # seeded binomial replicates for the coverage tests


def logistic(x, x0, w, b=1.0):
    return b / (1 + np.exp(-(x - x0) / w))


def test_wilson_coverage_of_a_known_probability():
    rng = np.random.default_rng(1)
    p, n = 0.3, 50
    k = rng.binomial(n, p, REPLICATES)
    lo, hi = stats.wilson(k, np.full(REPLICATES, n))
    coverage = np.mean((lo <= p) & (p <= hi))
    assert 0.93 <= coverage <= 0.97


def test_wilson_edges():
    assert stats.wilson(0, 20)[0] == 0.0
    assert stats.wilson(20, 20)[1] == 1.0
    assert all(np.isnan(stats.wilson(0, 0)))


def test_newcombe_difference_coverage():
    rng = np.random.default_rng(2)
    p1, p2, n = 0.6, 0.4, 60
    k1, k2 = rng.binomial(n, p1, REPLICATES), rng.binomial(n, p2, REPLICATES)
    hits = 0
    for a, b in zip(k1, k2, strict=True):
        _, lo, hi = stats.newcombe_difference(a, n, b, n)
        hits += lo <= p1 - p2 <= hi
    assert 0.93 <= hits / REPLICATES <= 0.97


def test_crossing_of_a_step_lies_in_its_bracket():
    x_c = 2.47  # true step between grid points 2.4 and 2.5
    J = (GRID >= x_c).astype(float)
    c = stats.crossing(GRID, J)
    assert c.status == "ok" and c.bracket == (2.4, 2.5)
    assert c.value == pytest.approx(2.45)  # the interpolation of a 0 -> 1 step: the midpoint
    assert abs(c.value - x_c) <= 0.05  # half the grid spacing


def test_crossing_of_a_known_logistic():
    x = np.round(np.arange(2.0, 2.71, 0.01), 3)
    c = stats.crossing(x, logistic(x, 2.433, 0.02))
    assert c.value == pytest.approx(2.433, abs=0.002)


def test_crossing_skips_the_peak_at_2():
    J = np.array([0.7, 0.1, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    c = stats.crossing(GRID, J)
    assert c.status == "ok" and c.bracket == (2.4, 2.5)


def test_crossing_censoring():
    assert stats.crossing(GRID, np.ones(10)).status == "left_censored"
    c = stats.crossing(GRID, np.zeros(10))
    assert c.status == "not_bracketed" and c.value == np.inf
    # J dips and never comes back: no crossing rising from the window
    assert stats.crossing(GRID, np.r_[np.ones(3), np.zeros(7)]).status == "not_bracketed"


def test_sigmoid_recovers_a_known_midpoint_and_plateau():
    rng = np.random.default_rng(3)
    n = np.full(GRID.size, 400)
    k = rng.binomial(n, logistic(GRID, 2.43, 0.04, 0.8))
    x0, w, b = stats.fit_sigmoid(GRID, k, n)
    assert x0 == pytest.approx(2.43, abs=0.02)
    assert b == pytest.approx(0.8, abs=0.05)
    assert stats.sigmoid_midpoint(GRID, k, n).value == pytest.approx(2.43, abs=0.02)


def test_sigmoid_of_a_step_fits_the_bracket_midpoint():
    n = np.full(GRID.size, 100)
    k = np.where(GRID >= 2.47, 100, 0)
    assert stats.sigmoid_midpoint(GRID, k, n).value == pytest.approx(2.45, abs=1e-3)


def test_sigmoid_needs_a_resolved_rise():
    n = np.full(GRID.size, 100)
    c = stats.sigmoid_midpoint(GRID, np.full(GRID.size, 100), n)  # flat: no rise
    assert c.status == "not_bracketed"


@pytest.mark.parametrize("method", stats.THRESHOLD_METHODS)
def test_threshold_bootstrap_is_seeded_and_covers_the_truth(method):
    rng = np.random.default_rng(4)
    n = np.full(GRID.size, 200)
    k = rng.binomial(n, logistic(GRID, 2.43, 0.05))
    n_boot = 200 if method == "sigmoid" else 1000
    a = stats.threshold(GRID, k, n, method, n_boot=n_boot, rng=stats.rng_for(1, "claim"))
    b = stats.threshold(GRID, k, n, method, n_boot=n_boot, rng=stats.rng_for(1, "claim"))
    assert a["value"] == b["value"] and (a["low"], a["high"]) == (b["low"], b["high"])
    assert a["low"] <= a["value"] <= a["high"]
    assert a["low"] - 0.02 <= 2.43 <= a["high"] + 0.02
    assert a["high"] - a["low"] < 0.1


def test_threshold_half_max_is_independent_of_the_plateau():
    n = np.full(GRID.size, 10_000)
    for b in (0.3, 0.6, 1.0):
        k = np.round(n * logistic(GRID, 2.43, 0.03, b))
        r = stats.threshold(GRID, k, n, "half_max")
        assert r["value"] == pytest.approx(2.43, abs=0.01)


def test_threshold_not_bracketed_and_left_censored():
    n = np.full(GRID.size, 50)
    r = stats.threshold(GRID, np.zeros(GRID.size), n, rng=stats.rng_for(1, "x"))
    assert r["status"] == "not_bracketed" and np.isnan(r["low"])
    r = stats.threshold(GRID, n, n, clip=(2.0, 3.0), rng=stats.rng_for(1, "x"))
    assert r["status"] == "left_censored" and r["value"] == r["low"] == r["high"] == 2.0


def test_bootstrap_counts_and_groups_are_deterministic():
    a = stats.bootstrap_counts([3, 5], [10, 10], 50, stats.rng_for(7, "k"))
    b = stats.bootstrap_counts([3, 5], [10, 10], 50, stats.rng_for(7, "k"))
    assert a.shape == (50, 2) and (a == b).all()
    assert not (a == stats.bootstrap_counts([3, 5], [10, 10], 50, stats.rng_for(7, "j"))).all()
    g = [np.arange(10.0), np.arange(5.0)]
    s = stats.bootstrap_groups(g, lambda gs: gs[0].mean() - gs[1].mean(), 100,
                               stats.rng_for(7, "g"))
    assert s.shape == (100,) and np.isfinite(s).all()


def test_percentile_interval_keeps_infinite_replicates():
    s = np.r_[np.linspace(2.4, 2.5, 90), np.full(10, np.inf)]
    lo, hi = stats.percentile_interval(s)
    assert lo == pytest.approx(2.4, abs=0.01) and hi == np.inf


def test_ols_slope():
    assert stats.ols_slope([1, 2, 3], [2, 4, 6]) == pytest.approx(2.0)
    assert np.isnan(stats.ols_slope([1], [1]))
