"""Configs: the shipped ones load, Table II is exact, bad values stop with the key named."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
import yaml

from pipeclog.model.settings import EngineSettings
from pipeclog.pipeline import campaign, configs, costs, grid

ROOT = Path(__file__).resolve().parents[3]
CONFIGS = ROOT / "config"

# Table II of the supplement (DEM parameters), pipe widths D in mm
TABLE2_D10 = [20, 21, 22, 23, 24, 25, 25.5, 26, 26.5, 27, 27.3, 27.5, 28, 28.5, 29, 29.5, 30]
TABLE2_D12 = [
    24,
    25.2,
    26.4,
    27.6,
    28.8,
    30,
    30.6,
    31.2,
    31.8,
    32.76,
    33,
    34.2,
    33.6,
    34.8,
    35.4,
    36,
]
TABLE2_MU = [0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9]
TABLE2_N = [25, 40, 50, 75, 100, 200, 500]
SWEEPS = {"n_scan", "mu_scan", "n40_d10", "n40_d12"}


def base():
    return {
        "sweeps": {"s": {"d": 0.01, "D_over_d": [2.0, 2.5], "mu": [0.4], "N": [20], "trials": 4}}
    }


def check(config):
    return configs.check_config(configs.validate_schema(config, configs.load_schema()))


@pytest.mark.parametrize("name", ["config", "quick", "ci"])
def test_shipped_configs_load(name):
    config = configs.load_config(CONFIGS / f"{name}.yaml")
    # the figures' sweeps; the paper's config adds the onset_* refinement sweeps of the checks
    assert SWEEPS <= set(config["sweeps"])
    assert all(n in SWEEPS or n.startswith("onset_") for n in config["sweeps"])
    for sweep in config["sweeps"]:
        assert grid.chunk_paths(config, sweep)


def test_polydisperse_config_spans_the_wide_range():
    # beyond the paper: equal disks and two dispersities over 1.5 <= D/d <= 5, else equal
    config = configs.load_config(CONFIGS / "polydisperse.yaml")
    wide = config["sweeps"]
    assert sorted(s.get("dispersity", 0.0) for s in wide.values()) == [0.0, 0.1, 0.2]
    assert all(min(s["D_over_d"]) <= 1.5 and max(s["D_over_d"]) >= 5 for s in wide.values())
    keys = {k for s in wide.values() for k in s}
    keys -= {"description", "dispersity", "size_distribution"}
    for k in keys:
        assert len({repr(s.get(k)) for s in wide.values()}) == 1, k
    for sweep in wide:
        assert grid.chunk_paths(config, sweep)


def test_paper_config_is_table2():
    cfg = configs.load_config(CONFIGS / "config.yaml")["sweeps"]
    d10 = sorted(round(D / 10, 6) for D in TABLE2_D10)
    d12 = sorted(round(D / 12, 6) for D in TABLE2_D12)
    for name in ("n_scan", "mu_scan", "n40_d10"):
        assert cfg[name]["d"] == 0.01
        assert sorted(cfg[name]["D_over_d"]) == d10
    assert cfg["n40_d12"]["d"] == 0.012 and sorted(cfg["n40_d12"]["D_over_d"]) == d12
    assert cfg["n_scan"]["mu"] == [0.4] and cfg["n_scan"]["N"] == TABLE2_N
    assert cfg["mu_scan"]["mu"] == TABLE2_MU and cfg["mu_scan"]["N"] == [50]
    for name in ("n40_d10", "n40_d12"):
        assert cfg[name]["mu"] == [0.4] and cfg[name]["N"] == [40]
    for name, sweep in cfg.items():  # N_t >= 500 for N <= 200, 300 for N = 500
        for N in sweep["N"]:
            # the onset_* refinement points (ours, for the checks): 256 trials a point
            want = 256 if name.startswith("onset_") else (300 if N == 500 else 500)
            assert grid.trials_for(sweep, N) == want
            # the paper preset, but where the power study found the fast one J-equivalent and
            # only J is read (config/config.yaml, "Engine settings")
            fast = (name, N) == ("n_scan", 500)
            assert grid.accuracy_at(sweep, N) == ("fast" if fast else "paper"), (name, N)


def test_paper_campaign_parts_cover_every_point_once():
    config = configs.load_config(CONFIGS / "config.yaml")
    config["name"] = "paper"
    in_parts = [p for part in config["campaign"]["parts"]
                for p in campaign.part_chunks(config, part)]
    every = [p for name in config["sweeps"] for p in grid.chunk_paths(config, name)]
    assert sorted(in_parts) == sorted(every) and len(set(in_parts)) == len(in_parts)
    # each part fits a session: at most 2 core-hours as projected (paper preset per N; the
    # measured cost was ~2x that on the first part: ~2 h on 2 cores)
    for part in config["campaign"]["parts"]:
        cost = campaign.part_cost_seconds(config, part)
        assert cost < 2 * 3600, (part, cost / 3600)


def test_ci_config_is_tiny():
    cfg = configs.load_config(CONFIGS / "ci.yaml")["sweeps"]
    for sweep in cfg.values():
        assert max(sweep["N"]) <= 25 and len(sweep["D_over_d"]) <= 3
        assert all(grid.trials_for(sweep, N) <= 10 for N in sweep["N"])


def test_schema_mirrors_engine_bounds():
    props = configs.load_schema()["$defs"]["sweep"]["properties"]
    for name in grid.ENGINE_KEYS:
        assert name in props, f"engine setting {name} missing from config.schema.yaml"
    for name, (lo, hi, unit) in EngineSettings.BOUNDS.items():
        assert props[name]["minimum"] == lo and props[name]["maximum"] == hi, name
        assert f"({unit})" in props[name]["description"], name


def test_every_schema_key_is_documented():
    def walk(schema, where):
        for key, prop in schema.get("properties", {}).items():
            assert "description" in prop, f"{where}.{key} lacks a description"
            walk(prop, f"{where}.{key}")

    schema = configs.load_schema()
    walk(schema, "config")
    walk(schema["$defs"]["sweep"], "sweep")
    assert schema["additionalProperties"] is False
    assert schema["$defs"]["sweep"]["additionalProperties"] is False


BAD = [
    ("unknown top key", lambda c: c.update(sweeps_typo=1), r"\(top level\).*sweeps_typo"),
    ("unknown sweep key", lambda c: c["sweeps"]["s"].update(trails=3), r"sweeps\.s.*trails"),
    ("wrong type", lambda c: c["sweeps"]["s"].update(mu=["0.4"]), r"sweeps\.s\.mu\.0"),
    ("mu < 0", lambda c: c["sweeps"]["s"].update(mu=[-0.1]), r"sweeps\.s\.mu\.0.*minimum"),
    ("D/d <= 1", lambda c: c["sweeps"]["s"].update(D_over_d=[1.0]), r"sweeps\.s\.D_over_d\.0"),
    ("N < 1", lambda c: c["sweeps"]["s"].update(N=[0]), r"sweeps\.s\.N\.0"),
    ("N not int", lambda c: c["sweeps"]["s"].update(N=[2.5]), r"sweeps\.s\.N\.0"),
    ("trials < 1", lambda c: c["sweeps"]["s"].update(trials=0), r"sweeps\.s\.trials"),
    ("dt <= 0", lambda c: c["sweeps"]["s"].update(dt=0.0), r"sweeps\.s\.dt"),
    ("tol <= 0", lambda c: c["sweeps"]["s"].update(tol=0.0), r"sweeps\.s\.tol"),
    ("accuracy", lambda c: c["sweeps"]["s"].update(accuracy="best"), r"sweeps\.s\.accuracy"),
    ("empty sweep", lambda c: c["sweeps"]["s"].update(mu=[]), r"sweeps\.s\.mu"),
    ("no sweeps", lambda c: c.update(sweeps={}), r"sweeps"),
    (
        "duplicate",
        lambda c: c["sweeps"]["s"].update(D_over_d=[2.5, 2.0, 2.5000000001]),
        r"sweeps\.s\.D_over_d: value 2\.5000000001 duplicates 2\.5",
    ),
    (
        "duplicate int/float",
        lambda c: c["sweeps"]["s"].update(D_over_d=[2, 2.0]),
        r"sweeps\.s\.D_over_d",
    ),
    (
        "trials map misses N",
        lambda c: c["sweeps"]["s"].update(N=[20, 40], trials={20: 3}),
        r"sweeps\.s\.trials: no trial count for N=\[40\]",
    ),
    (
        "trials map extra N",
        lambda c: c["sweeps"]["s"].update(trials={20: 3, 30: 1}),
        r"sweeps\.s\.trials: N=\['30'\] not in",
    ),
    (
        "accuracy map, unknown preset",
        lambda c: c["sweeps"]["s"].update(accuracy={"default": "paper", 20: "best"}),
        r"sweeps\.s\.accuracy",
    ),
    (
        "accuracy map extra N",
        lambda c: c["sweeps"]["s"].update(accuracy={"default": "paper", 30: "fast"}),
        r"sweeps\.s\.accuracy: N=\['30'\] not in",
    ),
    ("bad sweep name", lambda c: c["sweeps"].update({"2x": c["sweeps"]["s"]}), r"2x"),
    (
        "extra trials off the grid",
        lambda c: c["sweeps"]["s"].update(extra_trials=[{"D_over_d": 2.3, "mu": 0.4, "N": 20,
                                                         "trials": 8}]),
        r"sweeps\.s\.extra_trials: point D_over_d=2\.3, mu=0\.4, N=20 is not a grid point",
    ),
    (
        "extra trials < 1",
        lambda c: c["sweeps"]["s"].update(extra_trials=[{"D_over_d": 2.5, "mu": 0.4, "N": 20,
                                                         "trials": 0}]),
        r"sweeps\.s\.extra_trials\.0\.trials",
    ),
    ("decide looks < 1", lambda c: c.update(decide={"looks": 0}), r"decide\.looks"),
]


@pytest.mark.parametrize("case,change,message", BAD, ids=[b[0] for b in BAD])
def test_bad_config_names_the_key(case, change, message):
    config = base()
    change(config)
    with pytest.raises(grid.ConfigError, match=message):
        check(config)


def test_defaults_filled():
    config = check(base())
    s = config["sweeps"]["s"]
    assert s["chunk"] == 50 and s["observables"] == ["core"] and s["accuracy"] == "paper"
    assert config["seed"] == 20250101 and "dt" not in s  # overrides stay absent


def test_chunks_keep_their_ranges_when_trials_grow():
    config = check(base())
    config["sweeps"]["s"]["chunk"] = 3
    before = set(grid.chunk_paths(config, "s"))
    more = copy.deepcopy(config)
    more["sweeps"]["s"]["trials"] = 9
    after = set(grid.chunk_paths(more, "s"))
    # trials 4 -> 9 with chunk 3: [0,3) stays, the partial [3,4) becomes [3,6), [6,9) is new
    assert {p for p in before if p.endswith("t0-3.nc")} <= after
    assert len(after) == 2 * 3 and len(before) == 2 * 2


def test_extra_trials_add_chunks_at_their_point_only(tmp_path):
    config = check(base())
    config["sweeps"]["s"]["chunk"] = 4
    before = set(grid.chunk_paths(config, "s"))
    decided = tmp_path / "decided.yaml"
    decided.write_text(yaml.safe_dump({"trials": {"s": [{"D_over_d": 2.5, "mu": 0.4, "N": 20,
                                                           "trials": 10, "base": 4}],
                                                  "absent": [{"D_over_d": 2.0, "mu": 0.1,
                                                              "N": 5, "trials": 8}]}}))
    configs.apply_decided(config, decided)
    after = set(grid.chunk_paths(config, "s"))
    # 4 -> 10 trials at D/d = 2.5 with chunk 4: [0,4) kept, [4,8) and [8,10) added; 2.0 as it was
    assert before <= after
    new = sorted(p.rsplit("/", 1)[1] for p in after - before)
    assert new == ["d0.01_Dd2.5_mu0.4_N20_t4-8.nc", "d0.01_Dd2.5_mu0.4_N20_t8-10.nc"]
    assert grid.trials_at(config["sweeps"]["s"], 2.0, 0.4, 20) == 4
    assert grid.settings_hash(config["sweeps"]["s"], 1) == grid.settings_hash(base()["sweeps"]["s"]
                                                                             | {"chunk": 4}, 1)
    configs.apply_decided(config, tmp_path / "missing.yaml")  # no file: nothing added, no error


def test_settings_hash_is_per_sweep():
    config = check({"sweeps": {"a": base()["sweeps"]["s"], "b": base()["sweeps"]["s"]}})
    changed = copy.deepcopy(config)
    changed["sweeps"]["b"]["dt"] = 2.5e-4
    assert grid.chunk_paths(changed, "a") == grid.chunk_paths(config, "a")
    assert set(grid.chunk_paths(changed, "b")).isdisjoint(grid.chunk_paths(config, "b"))
    # the chunk layout ignores trials and free text: only physics moves a sweep
    changed["sweeps"]["a"]["description"] = "x"
    assert grid.chunk_paths(changed, "a") == grid.chunk_paths(config, "a")


def test_accuracy_per_N_gives_each_N_its_presets_chunks_and_price():
    """accuracy {default: paper, 40: fast}: the N = 20 chunks are the paper sweep's (same
    settings hash), the N = 40 ones the fast sweep's; each N is priced at its own preset."""
    def sweep_with(accuracy):
        config = base()
        config["sweeps"]["s"].update(N=[20, 40], accuracy=accuracy)
        return check(config)

    mixed = sweep_with({"default": "paper", 40: "fast"})
    paper, fast = sweep_with("paper"), sweep_with("fast")
    s = mixed["sweeps"]["s"]
    assert [grid.accuracy_at(s, N) for N in (20, 40)] == ["paper", "fast"]
    assert grid.engine_settings(s, 40) == grid.engine_settings(fast["sweeps"]["s"])
    assert grid.engine_settings(s, 20) != grid.engine_settings(s, 40)
    with pytest.raises(ValueError, match="per N"):
        grid.engine_settings(s)

    def at(config, N):
        return {p for p in grid.chunk_paths(config, "s") if f"_N{N}_" in p}

    assert at(mixed, 20) == at(paper, 20) and at(mixed, 40) == at(fast, 40)
    assert at(mixed, 20).isdisjoint(at(fast, 20))
    # without a default key the other N run the paper preset, the schema's default
    assert grid.accuracy_at(sweep_with({40: "fast"})["sweeps"]["s"], 20) == "paper"
    # the price of a job follows its N's preset (cost model: src/pipeclog/pipeline/costs.yaml)
    from types import SimpleNamespace

    model = costs.load_cost_model()

    def minutes(config, N):
        config["jobs"] = {"runtime_floor_minutes": 1}
        return costs.runtime_minutes(config, SimpleNamespace(sweep="s", start=0, stop=5000,
                                                            N=N))

    assert minutes(mixed, 40) == minutes(fast, 40) < minutes(paper, 40)
    assert minutes(mixed, 20) == minutes(paper, 20)
    assert costs.trial_cost_seconds(40, "fast", model) < costs.trial_cost_seconds(40, "paper",
                                                                                model)


def test_paths_match_the_rules_and_wildcards():
    smk = (ROOT / "workflow" / "rules" / "simulate.smk").read_text()
    assert grid.CHUNK in smk and grid.SWEEP in smk
    config = configs.load_config(CONFIGS / "config.yaml")
    pattern = grid.CHUNK + ".nc"
    for key, regex in grid.WILDCARDS.items():
        pattern = pattern.replace("{" + key + "}", f"(?P<{key}>{regex})")
    for name in config["sweeps"]:
        for path in grid.chunk_paths(config, name)[:50]:
            assert re.fullmatch(pattern, path), path


def test_fmt_round_trips():
    for x in (0.01, 0.012, 2.73, 2.55, 3.0, 0.1, 1e-5):
        assert float(grid.fmt(x)) == x and "e" not in grid.fmt(x)


def test_load_config_reads_yaml(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(base()))
    assert configs.load_config(path)["sweeps"]["s"]["N"] == [20]


def test_runtime_estimate_grows_with_N():
    from types import SimpleNamespace

    config = configs.load_config(CONFIGS / "config.yaml")
    small = costs.runtime_minutes(config, SimpleNamespace(start=0, stop=50, N=25))
    large = costs.runtime_minutes(config, SimpleNamespace(start=0, stop=50, N=500))
    # the measured model: tests/unit/pipeline/test_runtime_model.py
    assert small == 5 and large > 4 * small
