"""The `convergence` rule end to end on config/ci.yaml (two N = 10 scenes, 2 trials, six
settings): the study dataset, the figure and the table; a rerun has nothing to do, and a
change of one knob value reruns only that setting's job."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from pipeclog import convergence as conv

ROOT = Path(__file__).resolve().parents[2]
CI = ROOT / "config" / "ci.yaml"
BIN = Path(sys.executable).parent
SNAKEMAKE = shutil.which("snakemake", path=str(BIN)) or shutil.which("snakemake")

pytestmark = pytest.mark.skipif(SNAKEMAKE is None, reason="needs snakemake")


def snakemake(workdir, *args, configfile=CI):
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), *args,
           "--configfile", str(configfile)]
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "NUMBA_NUM_THREADS": "1"}
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"snakemake {args} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout + proc.stderr


def test_convergence_rule_on_ci(tmp_path):
    snakemake(tmp_path, "convergence", "-c2")
    ds = xr.load_dataset(tmp_path / "results" / "ci" / "convergence" / "convergence.nc")
    block = yaml.safe_load(CI.read_text())["convergence"]
    ids = [s.id for s in conv.settings_of(block)]
    assert list(ds.setting.values) == ids
    assert ds.sizes["scene"] == len(block["scenes"]) and ds.sizes["trial"] == block["trials"]
    for name in ("J", "J_low", "J_high", "theta_mean", "penetration_max", "residual_max",
                 "undecided_share", "core_seconds_per_trial", "error", "cost", "pareto"):
        assert name in ds and "units" in ds[name].attrs, name
    assert float(ds.error.sel(setting="reference")) == 0.0
    assert (tmp_path / "results" / "ci" / "figures" / "speed_accuracy.png").stat().st_size > 1000
    md = (tmp_path / "results" / "ci" / "paper_checks" / "speed_accuracy.md").read_text()
    assert "| reference |" in md and "## Recommended settings" in md
    assert "Nothing to be done" in snakemake(tmp_path, "convergence", "-n")
    # one knob value changed: only that setting (and the report) rerun
    cfg = yaml.safe_load(CI.read_text())
    cfg["convergence"]["knobs"]["tol"] = [1e-2]
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(cfg))
    out = snakemake(tmp_path, "convergence", "-n", "--quiet", "rules", configfile=changed)
    jobs = {line.split()[0]: int(line.split()[1]) for line in out.splitlines()
            if line.split()[:1] in (["convergence_setting"], ["convergence"])
            and len(line.split()) == 2 and line.split()[1].isdigit()}
    assert jobs == {"convergence_setting": 1, "convergence": 1}, out
