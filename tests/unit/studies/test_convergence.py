"""The speed/accuracy study's bookkeeping and statistics (pipeclog.studies.convergence), on
synthetic outcomes; one tiny end-to-end run of two settings."""

import json

import numpy as np
import pytest
import xarray as xr

from pipeclog.model.settings import preset
from pipeclog.pipeline.configs import load_schema, validate_schema
from pipeclog.studies import runner, speed_accuracy
from pipeclog.studies.convergence import design, report, stats
from pipeclog.studies.power import design as power_design


def test_settings_one_knob_at_a_time_baseline_once():
    block = {"knobs": {"dt": [1e-3, 5e-4], "order": ["detection", "shuffled"],
                       "cold_start": [False, True]}}
    ids = [s.id for s in design.settings_of(block)]
    # the values equal to the paper preset's (dt = 5e-4, detection, warm) are the baseline
    assert ids == ["baseline", "dt-0.001", "order-shuffled", "cold_start-true", "reference"]


def test_step_caps_scale_with_dt():
    block = design.block_with_defaults({})
    base = preset("paper")
    for s in design.settings_of(block):
        e = design.engine_of(block, s)
        assert e.max_discharge_steps * e.dt == pytest.approx(base.max_discharge_steps * base.dt)
        assert e.max_settle_steps * e.dt == pytest.approx(base.max_settle_steps * base.dt)
    ref = {s.id: s for s in design.settings_of(block)}["reference"]
    e = design.engine_of(block, ref)
    assert (e.dt, e.tol, e.max_discharge_steps) == (1.25e-4, 1e-6, 8000)


def test_one_step_cap_rule_for_both_studies():
    """A deposition of its own dt stretches the deposition's cap by that dt, in either study
    (EngineSettings.with_caps_scaled_from): 3 s of deposition at 1e-3 s, 1 s of discharge at
    the paper's 5e-4 s; a cap the setting sets itself stays."""
    over = {"deposition_dt": 1e-3, "deposition_tol": 1e-3}
    block = {"knobs": {}, "extras": [over, {**over, "max_settle_steps": 100}]}
    extra = {s.id: s for s in design.settings_of(block)}
    knob = design.engine_of(block, extra["extra-0"])
    pw = power_design.block_with_defaults({"reference": "dep", "settings": {"dep": over}})
    power = power_design.engine_of(pw, "dep")
    assert knob == power
    assert (knob.max_discharge_steps, knob.max_settle_steps) == (2000, 3000)
    assert design.engine_of(block, extra["extra-1"]).max_settle_steps == 100
    base = preset("paper")
    assert base.with_caps_scaled_from(base) == base


def test_spec_changes_only_with_its_setting():
    a = design.spec_of({"knobs": {"tol": [1e-3]}}, "baseline")
    b = design.spec_of({"knobs": {"tol": [1e-3, 1e-5]}}, "baseline")
    assert a == b
    c = design.spec_of({"knobs": {"tol": [1e-3]}, "trials": 7}, "baseline")
    assert c != a and c["trials"] == 7


def test_default_block_matches_schema_and_config():
    schema = load_schema()
    cfg = validate_schema({"sweeps": {"s": {"d": 0.01, "D_over_d": [2.5], "mu": [0.4],
                                            "N": [10], "trials": 1}},
                           "convergence": design.DEFAULTS}, schema)
    assert cfg["convergence"]["trials"] == design.DEFAULTS["trials"]
    with pytest.raises(ValueError, match="convergence"):
        validate_schema({"sweeps": {"s": {"d": 0.01, "D_over_d": [2.5], "mu": [0.4],
                                          "N": [10], "trials": 1}},
                         "convergence": {"knobs": {"dtt": [1e-3]}}}, schema)


def test_paired_error_zero_for_identical_and_significant_for_shifted():
    rng = np.random.default_rng(0)
    a = (rng.random((5, 40)) < 0.5).astype(float)
    E, lo, hi, floor, p = stats.paired_error(a, a.copy(), 500, np.random.default_rng(1))
    assert E == lo == hi == 0 and p == 1.0
    b = np.zeros_like(a)  # every trial flows: |J - J_ref| = J_ref ~ 0.5 in every scene
    E, lo, hi, floor, p = stats.paired_error(b, a, 500, np.random.default_rng(1))
    assert E == pytest.approx(a.mean(), abs=1e-12) and lo <= E <= hi
    assert floor < 0.2 and p < 0.01
    # undecided outcomes (2) are not decided: J of all-undecided is NaN and skipped
    u = a.copy()
    u[0] = 2
    assert np.isfinite(stats.paired_error(u, a, 100, np.random.default_rng(2))[0])


def test_flips_and_pareto():
    a = np.array([[0, 1, 1, 0]], float)
    b = np.array([[0, 1, 0, 1]], float)
    share, indep = stats.flips(a, b)
    assert share == 0.5 and indep == pytest.approx(0.5)
    front = stats.pareto([1, 2, 3, 0.5], [0.1, 0.05, 0.2, 0.3])
    assert front.tolist() == [True, True, False, True]


def test_tiny_study_end_to_end(tmp_path):
    block = {"N": 6, "trials": 2, "scenes": [{"D_over_d": 2.6, "mu": 0.4}],
             "knobs": {"tol": [1e-3]}, "reference": {"tol": 1e-5}, "n_boot": 100}
    dss = []
    for s in design.settings_of(block):
        spec = json.loads(json.dumps(design.spec_of(block, s.id)))
        path = runner.write(runner.run_setting(spec), tmp_path / f"{s.id}.nc")
        dss.append(xr.load_dataset(path))
    ds = stats.summarize(dss, block)
    assert list(ds.setting.values) == ["baseline", "tol-0.001", "reference"]
    assert ds.sizes == {"setting": 3, "scene": 1, "trial": 2}
    assert float(ds.error.sel(setting="reference")) == 0.0
    assert (ds.cost > 0).all() and (ds.penetration_over_d < 0.01).all()
    runner.write(ds, tmp_path / "convergence.nc", stats.TABLE)
    back = xr.load_dataset(tmp_path / "convergence.nc")
    assert back.J.attrs["units"] == "1" and back.cost.attrs["units"] == "s"
    # every variable's units and long_name from the registry (data/variables.yaml)
    for name, var in back.variables.items():
        assert var.attrs["units"] and var.attrs["long_name"], name
    one = xr.load_dataset(tmp_path / "baseline.nc")
    assert all("units" in var.attrs for var in one.variables.values())
    md = report.table(ds)
    assert "| tol=0.001 |" in md and "## The knobs" in md
    (png,) = speed_accuracy.plot(ds, tmp_path / "speed_accuracy.png")
    assert png.stat().st_size > 1000
