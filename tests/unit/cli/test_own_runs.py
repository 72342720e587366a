"""A user's own runs (issue 14): the CLI and config that explain themselves, one J, the
loading API, the data dictionary, the CF attributes, publishing."""

from __future__ import annotations

import shlex
import subprocess
import sys
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import yaml

import pipeclog
from pipeclog.cli import commands as cli
from pipeclog.cli import workflow as workflow_cli
from pipeclog.data import io
from pipeclog.pipeline import configs, grid, publish
from pipeclog.stats import intervals as stats

ROOT = Path(__file__).resolve().parents[3]
CI = ROOT / "config" / "ci.yaml"


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    """A real two-point sweep (N = 4, 3 trials each, fast preset, one with mu_w != mu)."""
    tmp = tmp_path_factory.mktemp("own")
    chunks = []
    for D in (2.5, 2.8):
        out = tmp / f"c{D}.nc"
        assert workflow_cli.main_simulate_chunk(
            ["--d", "0.01", "--D-over-d", str(D), "--mu", "0.5", "--mu-w", "0.2", "--N", "4",
             "--trials", "0:3", "--accuracy", "fast", "--observables", "core", "arch",
             "--output", str(out)]) == 0
        chunks.append(str(out))
    sweep = tmp / "s.nc"
    assert workflow_cli.main_aggregate(
        [*chunks, "--sweep", "s", "--output", str(sweep),
         "--regenerate", "snakemake --cores 2 results/x/s.nc --configfile 'my config.yaml'"]) == 0
    return sweep


def test_outcome_counts_is_the_one_J():
    outcome = np.array([1, 1, 0, 2, 1, 0, np.nan])
    healthy = np.array([1, 0, 1, 1, 1, 1, np.nan])
    c = stats.outcome_counts(outcome, healthy)
    assert (c["n_trials"], c["n_clogged"], c["n_flowed"]) == (6, 2, 2)
    assert (c["n_undecided"], c["n_unhealthy"]) == (1, 1)
    assert c["J"] == pytest.approx(0.5)
    assert np.isnan(stats.outcome_counts(np.array([2.0]), np.array([1]))["J"])


def test_sweep_dataset_uses_the_one_J(sweep_file):
    ds = io.open_dataset(sweep_file)
    c = stats.outcome_counts(ds.outcome.values, ds.healthy.values)
    for key in ("n_trials", "n_clogged", "n_flowed", "n_undecided", "n_unhealthy"):
        np.testing.assert_array_equal(ds[key].values, c[key])
    np.testing.assert_array_equal(ds.J.values, c["J"])


def test_mu_w_recorded_and_hashed_apart(sweep_file):
    ds = io.open_dataset(sweep_file)
    assert float(ds.attrs["mu_w"]) == 0.2 and ds.mu.values.tolist() == [0.5]
    base = {"accuracy": "fast", "observables": ["core"]}
    assert grid.settings_hash(base, 1) != grid.settings_hash({**base, "mu_w": 0.2}, 1)
    assert grid.mu_w_option({**base, "mu_w": 0.2}) == "--mu-w 0.2"
    assert grid.mu_w_option(base) == ""


def test_load_sweep(sweep_file):
    s = pipeclog.load_sweep(sweep_file)
    pts = s.points()
    assert len(pts) == 2 and set(pts.columns) >= {"D_over_d", "mu", "N", "J", "J_low", "J_high"}
    assert list(s.curve(mu=0.5, N=4)["D_over_d"]) == [2.5, 2.8]
    with pytest.raises(ValueError, match="no mu = 0.3"):
        s.curve(mu=0.3, N=4)
    assert len(s.trials()) == 6
    contacts = s.samples("arch_contact")
    assert len(contacts) == int(np.nansum(s.dataset.arch_contact_count.values))
    with pytest.raises(ValueError, match=r"no 'bulk_contact' samples.*add 'bulk' to its sweep's "
                                         r"observables"):
        s.samples("bulk_contact")
    with pytest.raises(io.DatasetError, match="no such file"):
        pipeclog.load_sweep(sweep_file.with_name("missing.nc"))


def test_flag_values_have_the_variable_dtype(sweep_file):
    with netCDF4.Dataset(sweep_file) as nc:
        v = nc["outcome"]
        assert v.flag_values.dtype == v.dtype == np.int8
        assert list(v.flag_values) == [0, 1, 2]
        assert nc["arch_contact_count"].ragged_sample_dimension == "arch_contact"
        assert "sample_dimension" not in nc["arch_contact_count"].ncattrs()  # CF DSG only


def test_provenance_prints_a_command_that_pastes(sweep_file, capsys):
    assert workflow_cli.main_provenance([str(sweep_file)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    line = lines[next(i for i, t in enumerate(lines) if t.startswith("to regenerate")) + 2]
    assert shlex.split(line) == ["snakemake", "--cores", "2", "results/x/s.nc", "--configfile",
                                 "my config.yaml"]
    chunk = io.open_dataset(sweep_file.with_name("c2.5.nc"))
    argv = shlex.split(chunk.attrs["command"])  # a chunk's own command, quoted
    assert argv[:3] == ["python", "-m", "pipeclog.cli"] and "--mu-w" in argv


def test_regenerate_command_names_the_config():
    cmd = configs.regenerate_command(None, "results/paper/sweeps/n_scan.nc")
    assert shlex.split(cmd)[-3:] == ["results/paper/sweeps/n_scan.nc", "--configfile",
                                     "config/config.yaml"]


def test_data_dictionary_is_current():
    committed = (ROOT / "src" / "pipeclog" / "data" / "variables.md").read_text()
    assert committed == io.data_dictionary(), "run: pipeclog variables --write"
    for name, spec in io.registry().items():
        assert f"| `{name}` |" in committed and spec.units


def test_version(capsys):
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.startswith(f"pipeclog {pipeclog.__version__} (git ")


def test_errors_name_the_option_as_typed(capsys):
    with pytest.raises(SystemExit):
        cli.main(["simulate", "--D-over-d", "0.5", "--mu", "0.4", "--N", "3"])
    err = capsys.readouterr().err
    assert "--D-over-d=0.5 is out of range: allowed (1.0, 100.0]" in err
    assert cli.as_option("engine setting dt=-1.0 is out of range") == "--dt=-1.0 is out of range"


def test_every_simulate_option_has_help_with_units():
    proc = subprocess.run([sys.executable, "-m", "pipeclog.cli", "simulate", "--help"],
                          capture_output=True, text=True, check=True)
    for option in ("--d ", "--D-over-d", "--mu ", "--mu-w", "--N ", "--dt", "--tol"):
        assert option in proc.stdout
    for unit in ("in m", "in s", "dimensionless", "a count"):
        assert unit in proc.stdout


def test_config_validate(tmp_path, capsys):
    assert cli.main(["config", "validate", str(CI)]) == 0
    assert "run name 'ci'" in capsys.readouterr().out
    mine = tmp_path / "mine.yaml"
    mine.write_text(yaml.safe_dump({"seed": 3}))
    assert cli.main(["config", "validate", str(mine)]) == 1
    err = capsys.readouterr().err
    assert "no sweep defined" in err and "--configfile config/config.yaml mine.yaml" in err
    assert cli.main(["config", "validate", str(CI), str(mine)]) == 0
    out = capsys.readouterr().out
    assert "run name 'mine'" in out and "publishes nothing" in out
    bad = tmp_path / "bad.yaml"
    cfg = yaml.safe_load(CI.read_text())
    cfg["sweeps"]["n_scan"]["mu_w"] = -1
    bad.write_text(yaml.safe_dump(cfg))
    assert cli.main(["config", "validate", str(bad)]) == 1
    assert "sweeps.n_scan.mu_w" in capsys.readouterr().err


def test_layered_file_never_inherits_publish(tmp_path):
    mine = tmp_path / "mine.yaml"
    mine.write_text(yaml.safe_dump({"seed": 3}))
    config = configs.validate_files([ROOT / "config" / "config.yaml", mine], decided=False)
    assert config["name"] == "mine" and "publish" not in config
    config = configs.validate_files([ROOT / "config" / "config.yaml"], decided=False)
    assert config["name"] == "paper" and config["publish"]["figures"] == "figures"


def test_publish_refuses_dirty_or_missing(tmp_path, sweep_file):
    src = tmp_path / "a.png"
    src.write_bytes(b"png")
    dirty = tmp_path / "dirty.nc"
    with netCDF4.Dataset(dirty, "w") as nc:
        nc.git_commit = "abc-dirty"
    with pytest.raises(ValueError, match="not a clean commit"):
        publish.publish([(src, tmp_path / "out" / "a.png")], "x", [], [dirty])
    assert not (tmp_path / "out").exists()  # nothing copied
    with pytest.raises(ValueError, match="missing outputs"):
        publish.publish([(tmp_path / "nope.png", tmp_path / "out" / "a.png")], "x", [], [])
    (m,) = publish.publish([(src, tmp_path / "out" / "a.png")], "x", ["c.yaml"], [dirty],
                           allow_dirty=True)
    assert (tmp_path / "out" / "a.png").read_bytes() == b"png"
    assert "abc-dirty" in m.read_text() and "`c.yaml`" in m.read_text()
    # another run publishing into the same folder keeps the first run's row
    other = tmp_path / "b.png"
    other.write_bytes(b"png2")
    publish.publish([(other, tmp_path / "out" / "b.png")], "y", ["d.yaml"], [dirty],
                    allow_dirty=True)
    text = m.read_text()
    assert "| `a.png` | `x` |" in text and "| `b.png` | `y` |" in text


def test_showcase_paths():
    outs = ["results/d/figures/fig2a.png", "results/d/figures/sweep_x.png",
            "results/d/paper_checks/report.md", "results/d/convergence/convergence.nc"]
    assert publish.showcase_paths(outs, {"figures": "figures", "checks": "paper_checks"}) == {
        "results/d/figures/fig2a.png": "figures/fig2a.png",
        "results/d/paper_checks/report.md": "paper_checks/report.md",
    }
    assert publish.showcase_paths(outs, {}) == {}
