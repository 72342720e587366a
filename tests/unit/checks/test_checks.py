"""pipeclog.checks on synthetic sweeps with the real layout: pass, fail, not enough data."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from synthetic_sweeps import make_sweep, paper_like_J, write_paper_like

from pipeclog import checks
from pipeclog.cli.outputs import check_main

PUBLISHED = Path(__file__).resolve().parents[3] / "paper_checks" / "published.yaml"
N_BOOT = 200  # replicates in these tests (the real report uses published.yaml's default)
ISSUE_CLAIMS = {  # the claims issue 5 asks for, by id
    "transition_mu04", "transition_independent_of_N", "eq8_mu0.1", "eq8_mu0.25", "eq8_mu0.3",
    "eq8_mu0.4", "eq8_mu0.5", "eq8_mu0.6", "eq8_mu0.75", "eq8_mu0.9",
    "transition_decreases_with_mu", "J_increases_with_N", "drop_at_2.73",
    "second_decrease_2.9", "J_near_zero_at_3", "second_peak_mu0.6", "second_peak_mu0.75",
    "second_peak_mu0.9", "theta_eq1", "theta_independent_of_mu", "ft_eq7_near_transition",
    "mobilized_friction_D2.5_mu0.4", "Nf_pp_rises_at_2.73", "Nf_pw_falls_at_2.73",
    "three_disk_arches",
}


def claims_file(tmp_path, ids=None, **defaults):
    doc = yaml.safe_load(PUBLISHED.read_text())
    doc["defaults"].update(n_boot=N_BOOT, **defaults)
    if ids is not None:
        doc["claims"] = [c for c in doc["claims"] if c["id"] in ids]
    path = tmp_path / "published.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def run(tmp_path, sweeps, ids=None, **defaults):
    folder = tmp_path / "sweeps"
    folder.mkdir(exist_ok=True)
    for name, ds in sweeps.items():
        ds.to_netcdf(folder / f"{name}.nc")
    return checks.run_checks(claims_file(tmp_path, ids, **defaults), [folder])[1]


@pytest.fixture(scope="module")
def paper_like(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweeps")
    write_paper_like(folder, trials=60)
    path = claims_file(tmp_path_factory.mktemp("claims"))
    return checks.run_checks(path, [folder])[1]


def test_published_yaml_has_every_claim_of_the_issue():
    _, claims = checks.load_claims(PUBLISHED)
    ids = {c["id"] for c in claims}
    assert ISSUE_CLAIMS <= ids
    for c in claims:
        assert {"claim", "source", "figure", "published", "statistic", "data", "verdict"} <= set(c)


def test_paper_like_data_pass_what_it_was_built_to_pass(paper_like):
    for cid in ("transition_mu04", "transition_mu04_N40", "transition_independent_of_N",
                "eq8_mu0.3", "eq8_mu0.4", "eq8_mu0.5", "eq8_mu0.6", "eq8_mu0.75",
                "eq8_mu0.9", "drop_at_2.73",
                "transition_decreases_with_mu", "theta_eq1", "theta_independent_of_mu",
                "three_disk_arches", "ft_eq7_near_transition", "Nf_pp_rises_at_2.73",
                "Nf_pw_falls_at_2.73", "J_near_zero_at_3"):
        assert paper_like[cid]["verdict"] == "pass", (cid, paper_like[cid])
    r = paper_like["transition_mu04"]
    assert r["low"] <= r["measured"] <= r["high"]
    assert abs(r["measured"] - 2.45) <= 0.05


def test_paper_like_data_fail_and_lack_what_they_lack(paper_like):
    # built with J(2.9) = 0.55 < J(2.5) = 0.9: the supplement's order fails
    assert paper_like["J_order_2.7_2.9_2.5"]["verdict"] == "fail"
    # built with J = 0 up to Eq. 8 at every mu: the one-sided edge claims cannot fail
    for cid in ("eq8_mu0.1", "eq8_mu0.25"):
        assert paper_like[cid]["verdict"] != "fail", paper_like[cid]
    # built without any N dependence or peak at D/d = 2: never a pass
    for cid in ("J_increases_with_N", "second_peak_mu0.6"):
        assert paper_like[cid]["verdict"] != "pass"


def test_a_shifted_threshold_fails_with_its_difference(tmp_path):
    def late(x, mu, N):
        return 0.9 if 2.62 <= x < 2.73 else paper_like_J(x, mu, N) * (x >= 2.73)

    r = run(tmp_path, {"n_scan": make_sweep(J=late, trials=60)}, {"transition_mu04"})
    r = r["transition_mu04"]
    assert r["verdict"] == "fail"
    assert r["difference"] == pytest.approx(r["measured"] - 2.45)
    assert r["measured"] > 2.55
    assert "unhealthy_share" in r["diagnostics"]


def test_a_biased_angle_fails_eq1(tmp_path):
    r = run(tmp_path, {"n40_d10": make_sweep(Ns=(40,), trials=40, theta_bias=0.2)},
            {"theta_eq1"})
    assert r["theta_eq1"]["verdict"] == "fail"


def test_missing_sweeps_and_variables_are_never_a_pass(tmp_path):
    r = run(tmp_path, {})
    assert {v["verdict"] for v in r.values()} == {"not enough data"}
    ds = make_sweep(Ns=(40,), trials=40).drop_vars(["theta_left", "theta_right"])
    r = run(tmp_path, {"n40_d10": ds}, {"theta_eq1"})
    assert r["theta_eq1"]["verdict"] == "not enough data"
    assert "absent" in r["theta_eq1"]["reason"] or "missing" in r["theta_eq1"]["reason"]


def test_too_few_trials_or_unhealthy_points_are_not_enough_data(tmp_path):
    r = run(tmp_path, {"n_scan": make_sweep(trials=6)}, {"transition_mu04", "drop_at_2.73"})
    assert all(v["verdict"] == "not enough data" for v in r.values())
    r = run(tmp_path, {"n_scan": make_sweep(trials=60, healthy_share=0.7)},
            {"transition_mu04", "drop_at_2.73"})
    assert all(v["verdict"] == "not enough data" for v in r.values())
    assert "unhealthy" in r["transition_mu04"]["reason"]


def test_a_grid_that_misses_the_point_is_not_enough_data(tmp_path):
    x = [2.0, 2.1, 2.2, 2.3]  # never reaches the transition
    r = run(tmp_path, {"n_scan": make_sweep(x=x, trials=40)}, {"transition_mu04",
                                                                "drop_at_2.73"})
    assert all(v["verdict"] == "not enough data" for v in r.values())


def test_ragged_layout_mismatch_is_not_enough_data(tmp_path):
    ds = make_sweep(Ns=(40,), trials=30)
    ds = ds.drop_vars("arch_contact_instance")
    ds["arch_contact_count"] = ds["arch_contact_count"] * 2
    r = run(tmp_path, {"n40_d10": ds}, {"ft_eq7_near_transition"})
    assert r["ft_eq7_near_transition"]["verdict"] == "not enough data"


def test_ragged_instance_and_count_layouts_agree():
    ds = make_sweep(Ns=(40,), trials=30)
    a = checks.Source("n40_d10", ds, {"mu": 0.4, "N": 40})
    b = checks.Source("n40_d10", ds.drop_vars("arch_contact_instance"), {"mu": 0.4, "N": 40})
    for ca, cb in zip(a.contacts(5, range(30)), b.contacts(5, range(30)), strict=True):
        assert all(np.array_equal(ca[k], cb[k], equal_nan=True) for k in ca)


@pytest.mark.parametrize(
    "rule, published, interval, expected",
    [
        ({"rule": "within", "tolerance": 0.05}, 2.45, (2.44, 2.42, 2.47), "pass"),
        ({"rule": "within", "tolerance": 0.05}, 2.45, (2.6, 2.55, 2.65), "fail"),
        ({"rule": "within", "tolerance": 0.05}, 2.45, (2.45, 2.2, 2.7), "not enough data"),
        ({"rule": "sign", "direction": "positive"}, None, (0.2, 0.1, 0.3), "pass"),
        ({"rule": "sign", "direction": "positive"}, None, (-0.2, -0.3, -0.1), "fail"),
        ({"rule": "sign", "direction": "negative"}, None, (-0.2, -0.3, -0.1), "pass"),
        ({"rule": "sign", "direction": "positive"}, None, (0.1, -0.1, 0.3), "not enough data"),
        ({"rule": "sign", "direction": "positive", "min_effect": 0.2}, None, (0.15, 0.1, 0.19),
         "fail"),
        ({"rule": "at_most", "limit": 0.1}, None, (0.02, 0.0, 0.07), "pass"),
        ({"rule": "at_most", "limit": 0.1}, None, (0.3, 0.2, 0.4), "fail"),
        ({"rule": "at_most", "limit": 0.1}, None, (0.08, 0.0, 0.2), "not enough data"),
        ({"rule": "within", "tolerance": 0.05}, 2.45, (float("nan"),) * 3, "not enough data"),
        # equivalence: an estimate inside the band with an interval across its edge decides
        # nothing, and so does one outside whose interval reaches back in
        ({"rule": "within", "tolerance": 0.05}, 2.45, (2.44, 2.38, 2.47), "not enough data"),
        ({"rule": "within", "tolerance": 0.05}, 0.0, (0.058, 0.033, 0.112), "not enough data"),
        ({"rule": "within", "tolerance": 0.05}, 0.0, (0.03, -0.05, 0.05), "pass"),
        ({"rule": "at_least", "limit": 2.91}, None, (3.0, 2.93, float("inf")), "pass"),
        ({"rule": "at_least", "limit": 2.91}, None, (2.8, 2.7, 2.85), "fail"),
        ({"rule": "at_least", "limit": 2.91}, None, (3.0, 2.85, float("inf")), "not enough data"),
        ({"rule": "at_most", "limit": 2.05}, None, (2.0, 2.0, 2.0), "pass"),
    ],
)
def test_verdict_rules(rule, published, interval, expected):
    assert checks.verdict(rule, published, *interval)[0] == expected


def test_cli_writes_reports_and_strict_exits_non_zero(tmp_path, capsys):
    folder = tmp_path / "sweeps"
    folder.mkdir()
    make_sweep(J=lambda x, mu, N: 0.9 if x >= 2.62 else 0.0, trials=40).to_netcdf(
        folder / "n_scan.nc")
    claims = claims_file(tmp_path, {"transition_mu04", "theta_eq1"})
    args = ["--sweeps", str(folder), "--claims", str(claims), "--out", str(tmp_path / "out")]
    assert check_main(args) == 0
    assert check_main(args + ["--strict"]) == 1
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert set(report["claims"]) == {"transition_mu04", "theta_eq1"}
    for entry in report["claims"].values():
        assert {"published", "measured", "low", "high", "verdict"} <= set(entry)
        assert entry["verdict"] in checks.VERDICTS
    md = (tmp_path / "out" / "report.md").read_text()
    assert "| `transition_mu04`" in md and "## Fails" in md


def test_bootstrap_is_deterministic(tmp_path):
    sweeps = {"n_scan": make_sweep(trials=40)}
    a = run(tmp_path, sweeps, {"transition_mu04"})["transition_mu04"]
    b = run(tmp_path, sweeps, {"transition_mu04"})["transition_mu04"]
    assert (a["measured"], a["low"], a["high"]) == (b["measured"], b["low"], b["high"])
