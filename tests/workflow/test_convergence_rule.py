"""The `convergence` rule end to end on config/ci.yaml (two N = 10 scenes, 2 trials, six
settings): the study dataset, the figure and the table; a rerun has nothing to do, and a
change of one knob value reruns only that setting's job. The power study's archive through
Snakemake: `power_pack` keeps the finished jobs, a later run in another directory restores
them (rule power_chunk with --from-archive) instead of simulating, and a setting whose spec
changed is simulated again."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from pipeclog.studies.convergence import design as conv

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


POWER_BLOCK = {
    "N": 10, "trials": 2, "chunk": 2,
    "scenes": [{"D_over_d": 2.6, "mu": 0.4}],
    "reference": "ref",
    "settings": {"ref": {"solver": "nncg"}, "fast": {"preset": "fast"}},
}


def _power_config(tmp_path, block, name):
    cfg = yaml.safe_load(CI.read_text())
    cfg["power"] = block
    cfg["allow_dirty"] = True  # a test runs from whatever checkout it is in
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_packed_jobs_are_restored_elsewhere_and_stale_ones_rerun(tmp_path):
    archive = tmp_path / "archive"
    cfg = _power_config(tmp_path, {**POWER_BLOCK, "archive": str(archive)}, "one")
    first = tmp_path / "first"
    snakemake(first, "power_pack", "-c2", configfile=cfg)
    # each setting's archive and the folder's checksums (data/cache.py)
    assert sorted(p.name for p in archive.iterdir()) == ["SHA256SUMS", "fast.json", "fast.npz",
                                                       "ref.json", "ref.npz"]
    jobs = first / "results" / "ci" / "power" / "jobs"
    # another directory (a fresh clone): both jobs come from the archive
    second = tmp_path / "second"
    out = snakemake(second, "power_status", "-c1", configfile=cfg)
    assert "ref: 1 of 1 jobs archived" in out and "left: 0 jobs" in out
    snakemake(second, "power_interim", "-c1", configfile=cfg)
    interim = (second / "results/ci/paper_checks/speed_accuracy_interim.md").read_text()
    assert "2 of 2 jobs archived" in interim and "Missing: none." in interim
    assert "| fast | D/d=" in interim
    snakemake(second, "results/ci/power/jobs/ref/scene0-chunk0.nc",
              "results/ci/power/jobs/fast/scene0-chunk0.nc", "-c2",
              configfile=cfg)
    for sid in ("ref", "fast"):
        got = xr.load_dataset(second / f"results/ci/power/jobs/{sid}/scene0-chunk0.nc")
        want = xr.load_dataset(jobs / sid / "scene0-chunk0.nc")
        assert got.attrs["restored_from"] == f"{sid}.npz"
        assert list(got.outcome.values[0]) == list(want.outcome.values[0])
        log = (second / f"results/ci/logs/power/{sid}/scene0-chunk0.log")
        assert not log.exists() or "Traceback" not in log.read_text()
    # fast's settings changed: its job is simulated, ref's still restored
    changed = _power_config(tmp_path, {**POWER_BLOCK, "archive": str(archive), "settings": {
        **POWER_BLOCK["settings"], "fast": {"preset": "fast", "tol": 5e-4}}}, "two")
    third = tmp_path / "third"
    out = snakemake(third, "power_status", "-c1", configfile=changed)
    assert "fast: 0 of 1 jobs archived, 1 stale" in out
    snakemake(third, "results/ci/power/jobs/ref/scene0-chunk0.nc",
              "results/ci/power/jobs/fast/scene0-chunk0.nc", "-c2",
              configfile=changed)
    fast = xr.load_dataset(third / "results/ci/power/jobs/fast/scene0-chunk0.nc")
    ref = xr.load_dataset(third / "results/ci/power/jobs/ref/scene0-chunk0.nc")
    assert "restored_from" not in fast.attrs and ref.attrs["restored_from"] == "ref.npz"


def test_power_report_pairs_every_setting_against_paper_too(tmp_path):
    block = {**POWER_BLOCK, "settings": {**POWER_BLOCK["settings"], "paper": {}}}
    cfg = _power_config(tmp_path, block, "vs")
    snakemake(tmp_path, "results/ci/power/power_against_paper.nc", "-c2", configfile=cfg)
    res = xr.load_dataset(tmp_path / "results/ci/power/power.nc")
    vs = xr.load_dataset(tmp_path / "results/ci/power/power_against_paper.nc")
    assert res.attrs["reference"] == "ref" and vs.attrs["reference"] == "paper"
    names = list(vs.setting.values)
    # the same pairs read from the other side
    assert float(vs["dJ"].values[names.index("ref"), 0]) == -float(
        res["dJ"].values[names.index("paper"), 0])
    md = (tmp_path / "results/ci/paper_checks/speed_accuracy_power.md").read_text()
    assert "## Paired against `paper`" in md
    # the knob report reads it (dry run: the input is there), and a study without paper
    # has no such output
    assert "power_against_paper.nc" in snakemake(tmp_path, "convergence", "-n", configfile=cfg)
    plain = _power_config(tmp_path, POWER_BLOCK, "plain")
    assert "power_against" not in snakemake(tmp_path, "power_report", "-n", "-F",
                                            configfile=plain)
