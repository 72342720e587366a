"""The onset statistic (pipeclog.stats.onset) on outcomes drawn from known onsets, at the trial
counts of config/config.yaml: the coarse figure grid with 64 trials a point and the refinement
points, 0.02 apart within 0.1 of the edge, with 128. An estimator biased beyond its interval, or an
interval that misses the true onset more often than its level allows, fails here.
"""

import numpy as np
import pytest

from pipeclog.stats import onset

COARSE = np.array([2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7])
FINE = np.round(np.arange(2.35, 2.551, 0.02), 2)
REPLICATES = 60  # per design; at a true coverage of 0.95, 51 or fewer hits has p < 0.002


def design():
    x = np.union1d(COARSE, FINE)
    n = np.where(np.isin(x, FINE), 128, 64)
    return x, n


def draw(rng, x, n, xc, w, s):
    return rng.binomial(n, onset.model_J(x, xc, w, s))


@pytest.mark.parametrize("xc, w, s", [(2.45, 0.15, 1.0), (2.43, 0.2, 2.0), (2.47, 0.1, 3.0)])
def test_onset_is_unbiased_and_covers_at_its_level(xc, w, s):
    rng = np.random.default_rng(20250101)
    x, n = design()
    est, hits, half = [], 0, []
    for _ in range(REPLICATES):
        r = onset.onset(x, draw(rng, x, n, xc, w, s), n)
        est.append(r["value"])
        hits += r["low"] <= xc <= r["high"]
        half.append(0.5 * (r["high"] - r["low"]))
    # coverage at 95%: 51 of 60 or fewer is 3.5 standard deviations below 57
    assert hits >= 52, f"coverage {hits}/{REPLICATES}"
    # bias: the mean estimate within the typical half-width of the true onset (biased beyond
    # its interval fails; the sampling error of the mean, ~ half-width / 2 / sqrt(60), is far
    # below), and within a fifth of the claims' tolerance, 0.05
    bias = abs(np.mean(est) - xc)
    assert bias < np.median(half) and bias < 0.01, (np.mean(est), np.median(half))


def test_onset_lies_below_the_first_clog_and_above_the_zeros():
    x = np.array([2.3, 2.35, 2.4, 2.45, 2.5, 2.55, 2.6])
    n = np.full(x.size, 200)
    k = np.array([0, 0, 0, 0, 5, 30, 80])
    r = onset.onset(x, k, n)
    # a clog at 2.5 makes any onset at or above 2.5 impossible; 0 of 200 at 2.45 and below
    # with 30 of 200 at 2.55 makes an onset far below 2.4 improbable
    assert r["high"] < 2.5
    assert 2.4 < r["value"] < 2.5
    assert r["low"] > 2.3


def test_a_curve_without_clogs_has_its_onset_beyond_the_grid():
    x = np.round(np.arange(2.86, 3.001, 0.02), 2)
    n = np.full(x.size, 512)
    r = onset.onset(x, np.zeros(x.size), n)
    assert r["status"] == "beyond" and r["high"] == np.inf
    # zeros at 512 trials a point exclude an onset well below them, even with the slowest
    # rise the model allows (w = W_MAX, s = S_MAX), so the lower bound is finite, above the
    # bottom of the search, and below the last point
    assert x[0] - onset.BELOW < r["low"] < x[-1]


def test_left_censored_onset_is_clipped_to_the_range():
    x = np.array([2.0, 2.1, 2.2, 2.3])
    n = np.full(4, 64)
    r = onset.onset(x, np.array([10, 20, 40, 60]), n, clip=(2.0, 3.0))
    assert r["value"] == 2.0 and r["high"] <= 2.0


def test_onset_slope_finds_a_known_trend_and_no_trend():
    rng = np.random.default_rng(7)
    x, n = design()
    Ns = np.array([25, 40, 50, 75, 100, 200])
    t = np.log10(Ns)
    for b_true in (0.0, 0.15):
        curves = [(x, draw(rng, x, n, 2.45 + b_true * (ti - t.mean()), 0.15, 1.5), n)
                  for ti in t]
        r = onset.onset_slope(curves, t)
        assert r["low"] <= b_true <= r["high"], (b_true, r)
        if b_true:
            assert r["low"] > 0, r
