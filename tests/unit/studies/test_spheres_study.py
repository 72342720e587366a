"""The 3D study's claims on points built by hand: each verdict turns with the numbers it
reads, and the rank correlation against its known values."""

import numpy as np
import pytest

from pipeclog.stats.intervals import wilson
from pipeclog.studies.spheres import analysis


def point(x, k, n, mu=0.8, ordered=0, width=1.0, trials=None):
    lo, hi = (float(v) for v in wilson(k, n))
    trials = n if trials is None else trials
    return dict(D_over_d=x, mu=mu, N=40, trials=trials, clogged=k, decided=n, undecided=0,
                unhealthy=0, J=k / n, J_low=lo, J_high=hi, J_all=k / n, J_all_low=lo,
                J_all_high=hi, decided_all=n, clogged_all=k, phi_b=0.4, phi_b_se=0.01,
                order_S=0.1, ordered_share=ordered / trials, ordered_beds=ordered,
                clogs_in_ordered=0, force_width=width, force_tail=0.1, arch_sizes={},
                cpu_per_trial=1.0)


def by_id(cs):
    return {c["id"]: c for c in cs}


def test_a_dip_between_two_clogging_ratios_is_not_monotonic_and_a_ramp_is():
    dip = [point(1.75, 0, 48), point(2.0, 30, 48), point(2.43, 1, 48), point(2.75, 25, 48)]
    assert analysis.non_monotonic(dip) == dict(holds=True, fall=(2.0, 2.43),
                                               rise=(1.75, 2.0))
    ramp = [point(x, k, 48) for x, k in ((1.75, 0), (2.0, 10), (2.43, 20), (2.75, 40))]
    assert not analysis.non_monotonic(ramp)["holds"]
    noisy = [point(x, k, 48) for x, k in ((1.75, 10), (2.0, 14), (2.43, 11), (2.75, 13))]
    assert not analysis.non_monotonic(noisy)["holds"]  # inside the noise


def test_the_peak_at_2_needs_both_neighbours_below():
    pts = [point(1.75, 0, 48), point(2.0, 30, 48), point(2.1, 5, 48)]
    assert analysis.peak_at(pts, 2.0)["holds"]
    pts[2] = point(2.1, 26, 48)
    assert not analysis.peak_at(pts, 2.0)["holds"]


def test_the_claims_turn_with_the_numbers():
    grid = [(1.75, 0), (2.0, 0), (2.1, 6), (2.21, 12), (2.43, 0), (2.75, 20), (3.0, 0)]
    pts = [point(x, k, 48, ordered=40 if k == 0 and x in (2.0, 2.43, 3.0) else 0,
                 width=1.0 + k / 48) for x, k in grid]
    c = by_id(analysis.claims({0.8: pts}))
    assert c["spheres_non_monotonic"]["verdict"] == "pass"
    assert c["spheres_no_clog_at_2_2.43_3"]["verdict"] == "pass"
    assert c["spheres_order_at_2_2.43_3"]["verdict"] == "pass"
    assert c["spheres_dem_clogs_at_2.21"]["verdict"] == "pass"
    assert c["spheres_peak_at_2"]["verdict"] == "fail"
    assert c["spheres_which_at_2"]["measured"]["mu = 0.8"] == "the DEM's (no clogging)"
    assert c["spheres_forces_broader_where_J_higher"]["verdict"] == "pass"
    # a clog at 2 and no order: the DEM's statements fail, the experiment's peak holds
    pts[1] = point(2.0, 30, 48)
    c = by_id(analysis.claims({0.8: pts}))
    assert c["spheres_no_clog_at_2_2.43_3"]["verdict"] == "fail"
    assert c["spheres_peak_at_2"]["verdict"] == "pass"
    assert c["spheres_which_at_2"]["measured"]["mu = 0.8"] == "the experiment's (a peak)"
    # forces narrower where J is higher: the correlation claim fails
    for p in pts:
        p["force_width"] = 2.0 - p["J"]
    c = by_id(analysis.claims({0.8: pts}))
    assert c["spheres_forces_broader_where_J_higher"]["verdict"] == "fail"


def test_spearman_against_known_values():
    x = np.arange(10.0)
    rho, p = analysis.spearman(x, x**3, permutations=2000)
    assert rho == pytest.approx(1.0) and p < 0.01
    rho, _ = analysis.spearman(x, -x, permutations=10)
    assert rho == pytest.approx(-1.0)
    rng = np.random.default_rng(4)
    ps = [analysis.spearman(rng.normal(size=12), rng.normal(size=12), permutations=500,
                            seed=s)[1] for s in range(40)]
    assert np.mean(np.array(ps) < 0.05) <= 0.15  # no correlation: rarely significant
