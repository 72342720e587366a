"""The benchmark's pieces on tiny workloads: the figures it prints exist and add up."""

import warnings

import numpy as np
import pytest

from pipeclog import bench, grid
from pipeclog.protocol import ConvergenceWarning, PipePoint
from pipeclog.settings import preset

FIELDS = ("seconds_per_trial", "steps_per_second", "contacts_per_step", "iterations_per_step",
          "ns_per_contact_update", "ns_per_contact_visit", "solved_share")


def test_trial_figures_are_consistent():
    w = bench.time_trials(PipePoint(0.01, 2.6, 0.4, 12), range(2), preset("fast"))
    assert all(np.isfinite(w[k]) and w[k] > 0 for k in FIELDS)
    assert 0 < w["solved_share"] <= 1 and 0 < w["deposition_share"] < 1
    # a solve costs at least a visit: the skipped visits are in the same time
    assert w["ns_per_contact_update"] >= w["ns_per_contact_visit"]


def test_solver_floor_and_static_column():
    f = bench.solver_floor(N=20, sweeps=5, repeats=2, samples=1)
    assert f["contacts"] > 20
    assert all(f[k] > 0 for k in ("solver_ns", "solver_skipping_ns_per_visit", "floor_ns"))
    assert 0 < f["solver_skipping_solved_share"] <= 1
    st = bench.static_column(N=20, steps=5)
    assert st["iterations_per_step"] >= 1 and st["steps_per_second"] > 0


def test_projection_counts_every_trial_and_job_of_a_config():
    costs = {"paper": {25: 1.0, 50: 2.0}, "fast": {25: 0.5, 50: 1.0}}
    cfg_path = bench.REPO / "config" / "ci.yaml"
    cfg = grid.load_config(cfg_path)
    points = bench.sweep_points(cfg)
    expected = sum(t * bench._cost(costs["fast"], N) for N, _, _, t, _ in points)
    trials, jobs = bench.project(cfg_path, costs, "fast")
    assert np.isclose(trials, expected)
    assert np.isclose(bench.project(cfg_path, costs, "paper")[0], 2 * trials)
    # one job per chunk of each point
    assert jobs == sum(len(grid.chunk_ranges(sw, N)) * len(sw["D_over_d"]) * len(sw["mu"])
                       for sw in cfg["sweeps"].values() for N in sw["N"])
    assert jobs >= len(points)


def test_a_runs_benchmark_files_price_the_campaign_point_by_point(tmp_path):
    # two simulate jobs of one point of the ci config's first sweep, as Snakemake writes them
    cfg_path = bench.REPO / "config" / "ci.yaml"
    cfg = grid.load_config(cfg_path)
    name, sweep = next(iter(cfg["sweeps"].items()))
    d, Dd, mu, N = sweep["d"], sweep["D_over_d"][0], sweep["mu"][0], sweep["N"][0]
    folder = tmp_path / "benchmarks" / "simulate" / name / "h"
    folder.mkdir(parents=True)
    for a, b, cpu in ((0, 4, 3.0), (4, 8, 5.0)):
        (folder / f"d{d}_Dd{Dd}_mu{mu}_N{N}_t{a}-{b}.tsv").write_text(
            "s\th:m:s\tmax_rss\tcpu_time\n9.0\t0:00:09\t100.0\t" + f"{cpu}\n")
    per_point, total, jobs = bench.run_point_costs(tmp_path, cfg_path, job_s=1.0)
    assert jobs == 2 and total == 8.0
    preset_name = sweep.get("accuracy", "paper")
    assert per_point == {(float(d), float(Dd), float(mu), int(N)): ((2.0 + 4.0) / 8, preset_name)}
    costs = {"paper": {N: 1.0, 2 * N: 2.0}, "fast": {N: 0.5, 2 * N: 1.0}}
    priced, share = bench.project_from_run(cfg_path, costs, per_point)
    plain, _ = bench.project(cfg_path, costs)
    t = grid.trials_for(sweep, N)
    # that one point costs its measured 0.75 s per trial instead of the per-N figure
    assert np.isclose(priced, plain - t * costs[preset_name][N] + t * 0.75)
    assert 0 < share < 1


def test_a_missing_run_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="--from-run"):
        bench.run_point_costs(tmp_path / "nowhere", bench.REPO / "config" / "ci.yaml", 1.0)


def test_convergence_warnings_are_collected_once_and_other_warnings_pass(monkeypatch):
    def fake_measure(quick, accuracy, from_run, run_config):
        for _ in range(2):
            warnings.warn("1 of 1 trials hit the cap", ConvergenceWarning, stacklevel=1)
        warnings.warn("something else", UserWarning, stacklevel=1)
        return {}

    monkeypatch.setattr(bench, "_measure", fake_measure)
    with pytest.warns(UserWarning, match="something else"):
        out = bench.run()
    assert out["convergence_warnings"] == ["1 of 1 trials hit the cap"]
