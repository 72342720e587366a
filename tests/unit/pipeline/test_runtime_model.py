"""SLURM runtimes of the simulate jobs from the measured cost model (costs.runtime_minutes,
src/pipeclog/pipeline/costs.yaml, `pipeclog bench --save-costs`)."""

import math
import re
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from pipeclog.pipeline import campaign, configs, costs, grid
from pipeclog.studies.bench import projection as bench

ROOT = Path(__file__).resolve().parents[3]


def job(N, start, stop, sweep="n_scan"):
    return SimpleNamespace(sweep=sweep, N=N, start=start, stop=stop, d="0.01", D_over_d="2.6",
                           mu="0.4")


def paper_config(**jobs):
    cfg = configs.load_config(ROOT / "config" / "config.yaml")
    cfg["jobs"].update(jobs)
    return cfg


def test_an_n500_chunk_asks_for_the_measured_cost_times_the_safety_factor():
    cfg = paper_config()
    model = costs.load_cost_model()
    # the shipped n_scan runs its N = 500 points at fast: such a chunk is priced at fast's cost
    fast = model["seconds_per_trial"]["fast"][500]
    assert grid.accuracy_at(cfg["sweeps"]["n_scan"], 500) == "fast"
    assert costs.runtime_minutes(cfg, job(500, 0, 250)) == math.ceil(
        3 * (model["job_overhead_seconds"] + 250 * fast) / 60)
    cfg["sweeps"]["n_scan"]["accuracy"] = "paper"  # the same chunk at the paper preset
    per_trial = model["seconds_per_trial"]["paper"][500]
    assert per_trial == 11.1  # BENCHMARKS.md, 2026-12-13: 11.1 s per N = 500 trial (paper)
    minutes = costs.runtime_minutes(cfg, job(500, 0, 250))
    assert minutes == math.ceil(3 * (model["job_overhead_seconds"] + 250 * per_trial) / 60)
    assert 2 * 60 < minutes < 3 * 60  # 2.3 h: 46 min measured, times 3; not the old 21 h
    # the former rule: an assumed 1.0 s per N = 50 trial (config.yaml), scaled as (N/50)^2
    old = 3 * 250 * 1.0 * (500 / 50) ** 2 / 60
    assert old > 20 * 60 and minutes < old / 8


def test_small_chunks_get_the_floor_and_the_runtime_grows_with_n_and_trials():
    cfg = paper_config()
    assert costs.runtime_minutes(cfg, job(50, 0, 250)) == 5  # 250 x 0.138 s x 3 = 1.7 min
    by_N = [costs.runtime_minutes(cfg, job(N, 0, 250)) for N in (25, 75, 200, 500)]
    assert by_N == sorted(by_N) and by_N[-1] > by_N[-2] > by_N[0]
    assert costs.runtime_minutes(cfg, job(500, 250, 300)) < costs.runtime_minutes(
        cfg, job(500, 0, 250))


def test_the_presets_are_priced_apart():
    model = costs.load_cost_model()
    fast = costs.trial_cost_seconds(500, "fast", model)
    paper = costs.trial_cost_seconds(500, "paper", model)
    fine = costs.trial_cost_seconds(500, "fine", model)
    assert fast == 1.22 and paper == 11.1
    assert fine == pytest.approx(8.19 * paper)  # speed_accuracy.md's ratio at N = 50
    cfg = paper_config()
    cfg["sweeps"]["n_scan"]["accuracy"] = "fast"
    assert costs.runtime_minutes(cfg, job(500, 0, 250)) == math.ceil(
        3 * (model["job_overhead_seconds"] + 250 * fast) / 60)


def test_interpolation_between_and_beyond_the_measured_sizes():
    model = costs.load_cost_model()
    paper = model["seconds_per_trial"]["paper"]
    for N, c in paper.items():
        assert costs.trial_cost_seconds(N, "paper", model) == pytest.approx(c)
    mid = costs.trial_cost_seconds(300, "paper", model)
    assert paper[200] < mid < paper[500]
    # beyond N = 500: the slope of the last two sizes in log-log
    slope = math.log(paper[500] / paper[200]) / math.log(500 / 200)
    assert costs.trial_cost_seconds(1000, "paper", model) == pytest.approx(
        paper[500] * 2**slope)
    assert costs.trial_cost_seconds(10, "paper", model) == pytest.approx(paper[25])
    # the bench's projections use the same rule
    assert bench._cost(paper, 300) == mid


def test_config_keys_scale_safety_floor_threads_and_cost_file(tmp_path):
    base = costs.runtime_minutes(paper_config(), job(500, 0, 250))
    assert costs.runtime_minutes(paper_config(runtime_scale=2.0), job(500, 0, 250)) == \
        pytest.approx(2 * base, abs=1)
    assert costs.runtime_minutes(paper_config(runtime_safety=1.5), job(500, 0, 250)) == \
        pytest.approx(base / 2, abs=1)
    assert costs.runtime_minutes(paper_config(runtime_floor_minutes=30), job(50, 0, 250)) == 30
    assert costs.runtime_minutes(paper_config(threads=4), job(500, 0, 250)) < base / 3
    f = tmp_path / "costs.yaml"
    f.write_text(yaml.safe_dump({"job_overhead_seconds": 0.0,
                                 "seconds_per_trial": {"paper": {50: 1.0, 500: 100.0}}}))
    assert costs.runtime_minutes(paper_config(cost_file=str(f)), job(500, 0, 250)) == \
        math.ceil(3 * 250 * 100.0 / 60)
    with pytest.raises(grid.ConfigError, match="cost_file"):
        costs.runtime_minutes(paper_config(cost_file=str(tmp_path / "none.yaml")),
                             job(500, 0, 250))


def test_the_shipped_costs_are_the_documented_measurement():
    # costs.yaml says it is BENCHMARKS.md's run of 2026-12-13: the same numbers
    text = " ".join((ROOT / "BENCHMARKS.md").read_text().split())
    model = costs.load_cost_model()
    assert "531f188" in model["source"]
    p = model["seconds_per_trial"]["paper"]
    assert (f"Seconds per trial by N, one core, `paper`: {p[25]} (N = 25), {p[40]} (40), "
            f"{p[50]} (50), {p[100]} (100), {p[200]} (200), {p[500]} (500)") in text
    f = model["seconds_per_trial"]["fast"]
    assert (f"seconds per trial {f[25]}, {f[40]}, {f[50]}, {f[100]}, {f[200]}, {f[500]} for "
            "N = 25, 40, 50, 100, 200, 500") in text
    assert f"costs {model['job_overhead_seconds']} core-s besides its trials" in text
    ratio = re.search(r"`preset=fine` = [^:]*: cost \d+\.\d+ core-s per trial "
                      r"\((\d+\.\d+)x the baseline",
                      (ROOT / "paper_checks" / "speed_accuracy.md").read_text())
    assert float(ratio[1]) == model["ratio_to_paper"]["fine"]


def test_bench_writes_a_cost_model_the_runtimes_read(tmp_path):
    out = {"cost_per_trial_by_N_and_preset": {"paper": {50: 0.2, 500: 20.0}},
           "job_overhead_seconds": 2.0,
           "machine": {"processor": "node", "cores": 64}}
    model = bench.cost_model(out)
    assert model["ratio_to_paper"] == {"fine": 8.19}  # the shipped ratio, fine not measured
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(model, sort_keys=False))
    loaded = costs.load_cost_model(f)
    assert costs.trial_cost_seconds(500, "paper", loaded) == 20.0
    assert costs.trial_cost_seconds(500, "fine", loaded) == pytest.approx(8.19 * 20.0)
    assert "node" in loaded["source"]


def test_a_sweep_with_its_own_measured_cost_ratio_is_priced_with_it():
    cfg = paper_config()
    model = costs.load_cost_model()
    sweep = cfg["sweeps"]["n_scan"]
    sweep["accuracy"] = "paper"  # one preset for every N (the shipped one runs N = 500 fast)
    ratio = float(sweep.get("cost_ratio", 1.0))
    before = costs.runtime_minutes(cfg, job(500, 0, 250))
    part = campaign.part_cost_seconds(cfg, "n500_a")
    sweep["cost_ratio"] = ratio / 4
    after = costs.runtime_minutes(cfg, job(500, 0, 250))
    assert after == math.ceil(3 * (model["job_overhead_seconds"] + 250 * model[
        "seconds_per_trial"]["paper"][500] * ratio / 4) / 60) and after < before / 3
    chunks = len(campaign.part_chunks(cfg, "n500_a"))
    overhead = chunks * model["job_overhead_seconds"]
    assert campaign.part_cost_seconds(cfg, "n500_a") == pytest.approx(
        overhead + (part - overhead) / 4)
    # a result-neutral key: the chunks (their settings hash) do not change
    assert grid.settings_hash(sweep, 1) == grid.settings_hash(
        {k: v for k, v in sweep.items() if k != "cost_ratio"}, 1)
