"""The benchmark's pieces on tiny workloads: the figures it prints exist and add up."""

import warnings

import numpy as np
import pytest

from pipeclog.model.protocol import ConvergenceWarning, PipePoint
from pipeclog.model.settings import preset
from pipeclog.studies.bench import measure, projection, workloads

FIELDS = ("seconds_per_trial", "steps_per_second", "contacts_per_step", "iterations_per_step",
          "ns_per_contact_update", "ns_per_contact_visit", "solved_share")


def test_trial_figures_are_consistent():
    w = workloads.time_trials(PipePoint(0.01, 2.6, 0.4, 12), range(2), preset("fast"))
    assert all(np.isfinite(w[k]) and w[k] > 0 for k in FIELDS)
    assert 0 < w["solved_share"] <= 1 and 0 < w["deposition_share"] < 1
    # a solve costs at least a visit: the skipped visits are in the same time
    assert w["ns_per_contact_update"] >= w["ns_per_contact_visit"]


def test_soft_model_figures_are_consistent():
    out = workloads.time_soft(PipePoint(0.01, 2.6, 0.4, 6), range(1), stiffnesses=(1e7, 4e7),
                          rigid=0.01)
    lo, hi = out["1e+07"], out["4e+07"]
    assert lo["seconds_per_trial"] > 0 and lo["ratio_to_rigid"] > 0
    # the time step follows the contact time (dt ~ k^-1/2): 4x the stiffness, half the step
    assert hi["dt"] / lo["dt"] == pytest.approx(0.5, rel=1e-9)
    assert hi["steps_per_trial"] > 0


def test_solver_floor_and_static_column():
    f = workloads.solver_floor(N=20, sweeps=5, repeats=2, samples=1)
    assert f["contacts"] > 20
    assert all(f[k] > 0 for k in ("solver_ns", "solver_skipping_ns_per_visit", "floor_ns"))
    assert 0 < f["solver_skipping_solved_share"] <= 1
    st = workloads.static_column(N=20, steps=5)
    assert st["iterations_per_step"] >= 1 and st["steps_per_second"] > 0


# Two sweeps whose trials and jobs are counted here by hand (not by bench or grid): a sweep of
# fast trials at N = 10 (4 trials in chunks of 3: 2 jobs a point) and N = 20 (3 trials: 1 job),
# two widths each, and a sweep of paper trials at N = 40 (5 trials in chunks of 2: 3 jobs a
# point), two frictions.
HAND_CONFIG = """
sweeps:
  a:
    d: 0.01
    D_over_d: [2.5, 2.8]
    mu: [0.4]
    N: [10, 20]
    trials: {10: 4, 20: 3}
    chunk: 3
    accuracy: fast
  b:
    d: 0.01
    D_over_d: [2.6]
    mu: [0.25, 0.75]
    N: [40]
    trials: 5
    chunk: 2
    accuracy: paper
"""


def test_projection_counts_every_trial_and_job_of_a_config(tmp_path):
    cfg_path = tmp_path / "hand.yaml"
    cfg_path.write_text(HAND_CONFIG)
    # seconds per trial measured at N = 10 and 20 only: N = 40 is extrapolated on the log-log
    # line through them, slope log(c20 / c10) / log 2 (fast: log 3 / log 2, so x3 per doubling
    # of N; paper: x2)
    costs = {"paper": {10: 1.0, 20: 2.0}, "fast": {10: 0.5, 20: 1.5}}
    # sweep a (fast): 2 points x (4 x 0.5 + 3 x 1.5) = 13; sweep b (paper, N = 40: 2 x 2.0 =
    # 4.0 s a trial): 2 points x 5 x 4.0 = 40
    trials, jobs = projection.project(cfg_path, costs)
    assert trials == pytest.approx(13.0 + 40.0, rel=1e-12)
    # jobs: sweep a 2 x (2 + 1) = 6, sweep b 2 x 3 = 6
    assert jobs == 12
    # every sweep priced as fast: sweep b at 1.5 x 3 = 4.5 s a trial, 2 x 5 x 4.5 = 45
    assert projection.project(cfg_path, costs, "fast") == (
        pytest.approx(13.0 + 45.0, rel=1e-12), 12)
    # a sweep's measured cost_ratio scales its own price (not when every sweep is forced to
    # one preset): sweep b at a quarter of the paper preset's cost, 40 / 4 = 10
    cfg_path.write_text(HAND_CONFIG + "    cost_ratio: 0.25\n")
    assert projection.project(cfg_path, costs) == (pytest.approx(13.0 + 10.0, rel=1e-12), 12)
    assert projection.project(cfg_path, costs, "fast") == (
        pytest.approx(13.0 + 45.0, rel=1e-12), 12)
    # a preset per N: sweep a paper at N = 20 (2.0 s a trial), fast at N = 10 as before:
    # 2 points x (4 x 0.5 + 3 x 2.0) = 16
    cfg_path.write_text(HAND_CONFIG.replace("    accuracy: fast\n",
                                            "    accuracy: {default: fast, 20: paper}\n"))
    assert projection.project(cfg_path, costs) == (pytest.approx(16.0 + 40.0, rel=1e-12), 12)
    assert projection.presets_of(cfg_path) == {"fast", "paper"}
    # between measured sizes the cost is interpolated on the log-log line: at the geometric
    # mean of 10 and 20 it is the geometric mean of the costs
    assert projection._cost(costs["fast"], np.sqrt(200.0)) == pytest.approx(np.sqrt(0.75),
                                                                            rel=1e-12)


def test_a_runs_benchmark_files_price_the_campaign_point_by_point(tmp_path):
    # the two simulate jobs of one point of the hand config's sweep a (N = 10: trials 0-3 and
    # 3-4), as Snakemake writes their benchmark files
    cfg_path = tmp_path / "hand.yaml"
    cfg_path.write_text(HAND_CONFIG)
    folder = tmp_path / "benchmarks" / "simulate" / "a" / "h"
    folder.mkdir(parents=True)
    for a, b, cpu in ((0, 3, 3.0), (3, 4, 2.0)):
        (folder / f"d0.01_Dd2.5_mu0.4_N10_t{a}-{b}.tsv").write_text(
            "s\th:m:s\tmax_rss\tcpu_time\n9.0\t0:00:09\t100.0\t" + f"{cpu}\n")
    per_point, total, jobs = projection.run_point_costs(tmp_path, cfg_path, job_s=1.0)
    assert jobs == 2 and total == 5.0
    # less a second of start-up per job: (2 + 1) core-seconds over 4 trials
    assert per_point == {(0.01, 2.5, 0.4, 10): (0.75, "fast")}
    costs = {"paper": {10: 1.0, 20: 2.0}, "fast": {10: 0.5, 20: 1.5}}
    priced, share = projection.project_from_run(cfg_path, costs, per_point)
    # the per-N price (53 s, test above) with that point's 4 trials at 0.75 s instead of 0.5
    assert priced == pytest.approx(53.0 - 4 * 0.5 + 4 * 0.75, rel=1e-12)
    # 4 of the config's 2 x (4 + 3) + 2 x 5 = 24 trials were priced from the run
    assert share == pytest.approx(4 / 24, rel=1e-12)


def test_a_missing_run_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="--from-run"):
        projection.run_point_costs(tmp_path / "nowhere", projection.REPO / "config" / "ci.yaml",
                                   1.0)


def test_convergence_warnings_are_collected_once_and_other_warnings_pass(monkeypatch):
    def fake_measure(quick, accuracy, from_run, run_config):
        for _ in range(2):
            warnings.warn("1 of 1 trials hit the cap", ConvergenceWarning, stacklevel=1)
        warnings.warn("something else", UserWarning, stacklevel=1)
        return {}

    monkeypatch.setattr(measure, "_measure", fake_measure)
    with pytest.warns(UserWarning, match="something else"):
        out = measure.run()
    assert out["convergence_warnings"] == ["1 of 1 trials hit the cap"]


def test_hard_step_table_compares_the_solvers_on_the_same_steps():
    rows = workloads.hard_step_solvers(PipePoint(0.01, 2.6, 0.4, 50), 0, preset("paper"), count=1,
                                   repeats=1)
    assert [r["phase"] for r in rows] == ["deposition", "discharge"]
    for r in rows:
        assert set(r["by"]) == set(workloads.HARD_STEP_SOLVERS)
        assert all(v["seconds"] > 0 and v["sweeps"] > 0 for v in r["by"].values())
    landing = rows[0]["by"]
    # the heaviest landing: the preset's loose test stops far from a solution, the converged
    # solvers reach the target, newton through its Newton steps after the hand-over
    assert landing["nlgs"]["residual"] > 1e-6
    assert landing["nncg"]["residual"] < workloads.HARD_STEP_TOL
    assert landing["newton"]["residual"] < workloads.HARD_STEP_TOL
    assert landing["newton"]["newton_steps"] > 0
