"""The decide loop (pipeclog.pipeline.decide) on the ci grid: it adds trials only at the points of
claims that were undecided, never beyond its budget, and the added trials reach the sweeps."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[2]
CI = ROOT / "config" / "ci.yaml"
CLAIMS = "tests/workflow/decide_claims.yaml"  # relative to the repository root
BIN = Path(sys.executable).parent

pytestmark = pytest.mark.skipif(
    shutil.which("snakemake", path=str(BIN)) is None and shutil.which("snakemake") is None,
    reason="needs snakemake",
)


def decide(workdir, *configs, restart=False, looks_now=None):
    cmd = [sys.executable, "-m", "pipeclog.cli", "decide", "--cores", "2", "--configfile", str(CI),
           *map(str, configs)] + (["--restart"] if restart else []) + (
           [f"--looks-now={looks_now}"] if looks_now else []) + [
           "--", "-s", str(ROOT / "Snakefile")]
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "NUMBA_NUM_THREADS": "1"}
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return yaml.safe_load((workdir / "results" / "ci" / "decided.yaml").read_text())


def key(p):
    return (p["sweep"], round(float(p["D_over_d"]), 6), round(float(p["mu"]), 6), int(p["N"]))


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("decide")


@pytest.fixture(scope="module")
def claims(workdir):
    path = workdir / "claims.yaml"
    # a layered file runs under its own name unless it names the run
    path.write_text(yaml.safe_dump({"name": "ci", "claims": CLAIMS}))
    return path


def test_no_budget_adds_nothing(workdir, claims):
    zero = workdir / "budget0.yaml"
    zero.write_text(yaml.safe_dump({"name": "ci", "decide": {"budget_core_seconds": 0}}))
    doc = decide(workdir, claims, zero)
    assert doc["trials"] == {} and doc["trials_added"] == 0
    assert doc["stopped"] == "budget spent" and doc["looks_taken"] == 1


def test_trials_go_only_where_a_claim_is_undecided_within_budget(workdir, claims):
    doc = decide(workdir, claims, restart=True)
    budget = yaml.safe_load(CI.read_text())["decide"]["budget_core_seconds"]
    assert 0 < doc["core_seconds_estimated"] <= budget
    assert doc["looks_taken"] == 2 and doc["trials_added"] > 0
    look1 = json.loads((workdir / "results" / "ci" / "decide" / "look1.json").read_text())["claims"]
    wanted = {key(p) for r in look1.values() if r["verdict"] == "not enough data"
              for p in (r.get("focus") or r.get("points") or [])}
    decided = {key(p) for r in look1.values() if r["verdict"] != "not enough data"
               for p in (r.get("points") or [])}
    added = {(name, round(r["D_over_d"], 6), round(r["mu"], 6), r["N"])
             for name, rows in doc["trials"].items() for r in rows}
    assert look1["undecided_J"]["verdict"] == "not enough data"
    assert look1["decided_share"]["verdict"] == "pass"
    assert added and added <= wanted
    assert added == {("n_scan", 2.5, 0.4, 10)}  # the undecided claim's point, and only it
    assert not (added & (decided - wanted))
    assert "cannot be decided" in doc["notes"]["off_grid"]
    # the added trials are in the sweep datasets, and the report counts them
    for name, rows in doc["trials"].items():
        ds = xr.open_dataset(workdir / "results" / "ci" / "sweeps" / f"{name}.nc")
        for r in rows:
            sel = ds["n_trials"].sel(D_over_d=r["D_over_d"], mu=r["mu"], N=r["N"],
                                     method="nearest")
            assert int(sel) == r["trials"] > r["base"]
            assert np.isclose(float(sel.D_over_d), r["D_over_d"])
    final = json.loads((workdir / "results" / "ci" / "paper_checks" / "report.json").read_text())
    assert final["meta"]["decided"]["looks_taken"] == 2
    assert any(c.get("trials_added", 0) > 0 for c in final["claims"].values())


def test_a_loop_paused_after_each_look_ends_where_one_run_does(workdir, claims):
    # --looks-now 1: the run stops after its look, the next look's trials written and not
    # simulated; run again, it goes on and ends with the trials of one uninterrupted run
    whole = decide(workdir, claims, restart=True)
    first = decide(workdir, claims, restart=True, looks_now=1)
    assert first["looks_taken"] == 1 and first["stopped"].startswith("paused after look 1")
    assert first["trials"] and first["trials"] == whole["trials"]
    for name, rows in first["trials"].items():  # planned, not simulated
        ds = xr.open_dataset(workdir / "results" / "ci" / "sweeps" / f"{name}.nc")
        for r in rows:
            sel = ds["n_trials"].sel(D_over_d=r["D_over_d"], mu=r["mu"], N=r["N"],
                                     method="nearest")
            assert int(sel) == r["base"] < r["trials"]
    again = decide(workdir, claims)
    assert {k: again[k] for k in ("looks_taken", "trials", "trials_added", "stopped")} == {
        k: whole[k] for k in ("looks_taken", "trials", "trials_added", "stopped")}
