"""The price of a run before it starts (pipeclog.pipeline.plan): which chunk files are on
disk, restored from the archive or simulated, the cost model's core-seconds, the stale
chunks (archived under another settings hash), and the DAG summary the workflow prints."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from pipeclog.data.archive import chunk_key
from pipeclog.pipeline import grid, plan

MODEL = {"job_overhead_seconds": 2.0, "seconds_per_trial": {"fast": {10: 0.5, 100: 5.0}},
         "ratio_to_paper": {}}
CONFIG = {
    "name": "t", "seed": 1,
    "sweeps": {"s": {"d": 0.01, "D_over_d": [2.5, 2.8], "mu": [0.4], "N": [10], "trials": 4,
                     "chunk": 2, "accuracy": "fast"},
               "lone": {"d": 0.01, "D_over_d": [2.6], "mu": [0.4], "N": [100], "trials": 1,
                        "chunk": 1, "accuracy": "fast", "sweep_figure": False}},
}


def test_every_chunk_priced_by_the_cost_model():
    p = plan.plan(CONFIG, ["s"], {}, exists=lambda _: False, model=MODEL)
    assert p.chunks == 4 and p.present == 0 and p.restored == 0 and len(p.simulate) == 4
    # each chunk: 2 trials at 0.5 core-s, plus the job's start-up
    assert p.core_seconds == pytest.approx(4 * (2.0 + 2 * 0.5))
    assert p.stale == {}


def test_on_disk_and_archived_chunks_cost_nothing():
    paths = grid.chunk_paths(CONFIG, "s")
    archived = {chunk_key(paths[0]): "a.npz"}
    p = plan.plan(CONFIG, ["s"], archived, exists=lambda q: q == paths[1], model=MODEL)
    assert (p.present, p.restored, len(p.simulate)) == (1, 1, 2)
    assert [q for q, _ in p.simulate] == paths[2:]


def test_a_chunk_archived_under_another_hash_is_stale():
    paths = grid.chunk_paths(CONFIG, "s")
    sweep, h, name = chunk_key(paths[0]).split("/")
    archived = {f"{sweep}/{'0' * len(h)}/{name}": "a.npz"}  # same point and trials, old hash
    p = plan.plan(CONFIG, ["s"], archived, exists=lambda _: False, model=MODEL)
    assert p.restored == 0 and len(p.simulate) == 4
    assert p.stale == {"s": (1, pytest.approx(3.0))}
    lines = plan.describe(p, 2, "figures")
    assert any("sweep s: 1 archived chunk no longer matches the settings hash" in x
               for x in lines), lines


def test_measured_costs_price_a_chunk_before_the_model():
    paths = grid.chunk_paths(CONFIG, "s")
    measured = {plan._unhashed(chunk_key(paths[0])): 40.0}
    p = plan.price(CONFIG, paths[:1], {}, exists=lambda _: False, model=MODEL,
                   measured=measured)
    assert p.core_seconds == pytest.approx(42.0)


def test_wall_time_shares_the_core_time_but_not_below_the_dearest_job():
    p = plan.Plan(simulate=[("a", 10.0), ("b", 10.0), ("c", 100.0)])
    assert plan.wall_seconds(p, 2) == pytest.approx(100.0)
    p = plan.Plan(simulate=[("a", 10.0)] * 10)
    assert plan.wall_seconds(p, 2) == pytest.approx(50.0)
    assert plan.wall_seconds(plan.Plan(), 2) == 0.0


def test_target_sweeps():
    # figures: the sweeps with a figure; the checks read every sweep when a claim reads one
    assert plan.target_sweeps(CONFIG, "figures") == ["s"]
    assert plan.target_sweeps(CONFIG, "figures", claim_sweeps={"s"}) == ["s", "lone"]
    assert plan.target_sweeps(CONFIG, "figures", figure_sweeps={"lone"}) == ["s", "lone"]
    assert plan.target_sweeps(CONFIG, "simulations") == ["s", "lone"]


def test_dag_lines_count_jobs_by_rule_and_price_the_simulations():
    paths = grid.chunk_paths(CONFIG, "s")
    jobs = [SimpleNamespace(rule=SimpleNamespace(name="simulate"), output=[q]) for q in paths]
    jobs += [SimpleNamespace(rule=SimpleNamespace(name=n), output=[])
             for n in ("aggregate", "figure_fig2a", "sweep_figure")]
    lines = plan.dag_lines(jobs, CONFIG, {}, 2)
    assert lines[0] == "pipeclog: 7 jobs to run (4 simulate, 1 aggregate, 2 figure)"
    assert lines[1].startswith("pipeclog: 4 simulate jobs, projected at ")
    assert "on 2 cores" in lines[1]
    # on a cluster (no cores): no wall time
    assert "wall" not in plan.dag_lines(jobs, CONFIG, {}, None)[1]


def test_claim_sweeps_reads_every_sweep_key(tmp_path):
    f = tmp_path / "claims.yaml"
    f.write_text("claims:\n  - id: a\n    data: [{sweep: n_scan}, {sweep: mu_scan}]\n"
                 "  - id: b\n    data: {sweep: onset_N}\n")
    assert plan.claim_sweeps(f) == {"n_scan", "mu_scan", "onset_N"}
    assert plan.claim_sweeps(tmp_path / "absent.yaml") == set()
