"""The power study's archive (pipeclog.studies.power.store): finished jobs packed per setting,
restored exactly as kept, stale ones refused, and the study's statistics unchanged by the trip;
the interim report over them (power.interim)."""

import warnings

import numpy as np
import pytest
import xarray as xr

from pipeclog.cli.studies import COMMANDS, spec_text
from pipeclog.studies import runner
from pipeclog.studies.power import design, interim, stats, store
from pipeclog.studies.power.store import PowerArchiveError

BLOCK = {
    "N": 10, "trials": 5, "chunk": 3,
    "scenes": [{"D_over_d": 2.6, "mu": 0.4}],
    "reference": "ref",
    "settings": {"ref": {"solver": "nncg"}, "fast": {"preset": "fast"}},
}


@pytest.fixture(scope="module")
def jobs(tmp_path_factory):
    """The block's four jobs, written where rule power_chunk writes them."""
    root = tmp_path_factory.mktemp("power") / "jobs"
    b = design.block_with_defaults(BLOCK)
    paths = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for j in design.jobs(b):
            ds = runner.run_setting(design.spec_of(b, *j), study="power")
            ds.attrs["git_commit"] = "0" * 40  # as a clean checkout would name it
            paths[design.job_id(*j)] = runner.write(
                ds, root / f"{design.job_id(*j)}.nc")
    return b, paths


def test_a_restored_job_is_the_job_as_kept_and_the_study_is_unchanged(jobs, tmp_path):
    b, paths = jobs
    written = store.pack(paths.values(), tmp_path)
    assert sorted(p.name for p in written) == ["fast.npz", "ref.npz"]
    srcs = store.sources(tmp_path)
    assert sorted(srcs) == sorted(paths)
    restored = []
    for sid, k, c in design.jobs(b):
        job = design.job_id(sid, k, c)
        spec = design.spec_of(b, sid, k, c)
        (npz,) = store.source_of(srcs, job, spec)
        got = store.restore(npz, job, spec)
        want = xr.load_dataset(paths[job])
        assert list(got.trial.values) == list(want.trial.values)
        for name in runner.PER_TRIAL:
            np.testing.assert_array_equal(got[name].values,
                                          want[name].values.astype(np.float32).astype(float))
        np.testing.assert_array_equal(got.outcome.values, want.outcome.values)  # exact
        for name in ("cpu_seconds", "wall_seconds", "D_over_d", "mu", "scene"):
            np.testing.assert_array_equal(got[name].values, want[name].values)
        assert got.attrs["spec"] == want.attrs["spec"]
        assert got.attrs["git_commit"] == want.attrs["git_commit"]
        assert got.attrs["restored_from"] == f"{sid}.npz"
        assert got.outcome.attrs["units"] == "1" and got.h_p_i.attrs["units"] == "m"
        restored.append(got)
    a = stats.summarize([xr.load_dataset(p) for p in paths.values()], b)
    r = stats.summarize(restored, b)
    for name in ("J", "dJ", "dJ_low", "dJ_high", "discordant", "n_pairs", "mcnemar_p", "cost",
                 "undecided", "max_penetration", "half_width"):
        np.testing.assert_allclose(r[name].values, a[name].values, rtol=1e-6, err_msg=name)
    np.testing.assert_array_equal(r["J"].values, a["J"].values)  # outcomes are exact


def test_packing_merges_and_a_job_of_another_spec_is_stale(jobs, tmp_path):
    b, paths = jobs
    first, *rest = sorted(paths)
    store.pack([paths[first]], tmp_path)
    assert sorted(store.sources(tmp_path)) == [first]
    store.pack([paths[j] for j in rest], tmp_path)
    assert sorted(store.sources(tmp_path)) == sorted(paths)  # the first one kept
    # the preset's settings changed (a new engine default, say): the archived job is stale
    sid, k, c = next(j for j in design.jobs(b) if design.job_id(*j) == first)
    spec = design.spec_of(b, sid, k, c)
    spec["engine"]["tol"] = spec["engine"]["tol"] / 2
    assert store.source_of(store.sources(tmp_path), first, spec) == []
    with pytest.raises(PowerArchiveError, match="another spec"):
        store.restore(tmp_path / f"{sid}.npz", first, spec)
    changed = {**b, "settings": {**b["settings"], "fast": {"preset": "fast", "tol": 5e-4}}}
    text = store.status(tmp_path, changed)
    assert "ref: 2 of 2 jobs archived" in text
    assert "fast: 0 of 2 jobs archived, 2 stale" in text and "left: 2 jobs" in text


def test_bad_inputs_are_refused_with_the_reason(jobs, tmp_path):
    b, paths = jobs
    job = sorted(paths)[0]
    ds = xr.load_dataset(paths[job])
    ds.attrs["git_commit"] = ds.attrs["git_commit"] + "-dirty"
    dirty = runner.write(ds, tmp_path / "jobs" / f"{job}.nc")
    with pytest.raises(PowerArchiveError, match="not a committed checkout"):
        store.pack([dirty], tmp_path / "a")
    assert not (tmp_path / "a").exists()  # nothing written
    misnamed = runner.write(xr.load_dataset(paths[job]), tmp_path / "x" / "y.nc")
    with pytest.raises(PowerArchiveError, match="scene<k>-chunk<c>"):
        store.pack([misnamed], tmp_path / "a")
    store.pack([paths[job]], tmp_path / "a")
    npz = next((tmp_path / "a").glob("*.npz"))
    spec = design.spec_of(b, *next(j for j in design.jobs(b) if design.job_id(*j) == job))
    with pytest.raises(PowerArchiveError, match="holds no job fast/scene9-chunk0"):
        store.restore(npz, "fast/scene9-chunk0", spec)
    npz.write_bytes(npz.read_bytes()[:100])
    with pytest.raises(PowerArchiveError, match="corrupt or incomplete"):
        store.restore(npz, job, spec)


def _first_job(b):
    """(setting, job id, spec) of the block's first job."""
    sid, k, c = design.jobs(b)[0]
    return sid, design.job_id(sid, k, c), design.spec_of(b, sid, k, c)


def test_the_run_command_restores_from_the_archive(jobs, tmp_path):
    b, paths = jobs
    store.pack(paths.values(), tmp_path / "a")
    sid, job, spec = _first_job(b)
    out = tmp_path / "out.nc"
    block = tmp_path / "block.json"  # as rule study_block writes it
    block.write_text(spec_text(b))
    run = ["run", "--block", str(block), "--job", job, "--from-archive",
           str(tmp_path / "a" / f"{sid}.npz")]
    assert COMMANDS["power"]([*run, "--seed", str(spec["seed"]), "--out", str(out)]) == 0
    got = xr.load_dataset(out)
    assert got.attrs["restored_from"] == f"{sid}.npz"
    assert got.attrs["spec"] == xr.load_dataset(paths[job]).attrs["spec"]
    np.testing.assert_array_equal(got.outcome.values, xr.load_dataset(paths[job]).outcome.values)
    # another seed: not the job archived, refused, nothing written
    out2 = tmp_path / "out2.nc"
    assert COMMANDS["power"]([*run, "--seed", str(spec["seed"] + 1), "--out", str(out2)]) == 2
    assert not out2.exists()


def test_packing_leaves_out_restored_jobs(jobs, tmp_path):
    b, paths = jobs
    store.pack(paths.values(), tmp_path / "a")
    sid, job, spec = _first_job(b)
    restored = runner.write(
        store.restore(tmp_path / "a" / f"{sid}.npz", job, spec),
        tmp_path / "run" / f"{job}.nc")
    skipped: list = []
    assert store.pack([restored], tmp_path / "b", skipped=skipped) == []
    assert skipped == [str(restored)] and not (tmp_path / "b").exists()
    # packed again with the archive it came from, the entry keeps its original attributes
    store.pack([restored, paths[job]], tmp_path / "a")
    entry = next(e for e in store.load_index(tmp_path / "a" / f"{sid}.json")["jobs"]
                 if e["job"] == job)
    assert "restored_from" not in entry["attrs"]


def test_interim_summarizes_the_archived_jobs_and_names_the_missing(jobs, tmp_path):
    b, paths = jobs
    first = sorted(paths)[:3]  # three of the four jobs: one chunk of one setting missing
    store.pack([paths[j] for j in first], tmp_path)
    (missing,) = sorted(set(paths) - set(first))
    text, res = interim.interim(tmp_path, b)
    assert f"Missing: {missing.replace('-chunk', ' chunk ')}." in text
    assert "3 of 4 jobs archived" in text
    sid = missing.split("/")[0]
    a = list(res.setting.values).index(sid)
    have = 5 - 3 if missing.endswith("chunk0") else 3  # chunks of 3 trials out of 5
    assert int(res["n_pairs"].values[a, 0]) == have
    assert res.attrs["trials_of_asked"] == f"{5 + have} of 10"
    # with every job the interim numbers are the report's
    store.pack([paths[missing]], tmp_path)
    _, full = interim.interim(tmp_path, b)
    want = stats.summarize([xr.load_dataset(p) for p in paths.values()], b)
    np.testing.assert_array_equal(full["J"].values, want["J"].values)
    np.testing.assert_array_equal(full["dJ"].values, want["dJ"].values)
    with pytest.raises(PowerArchiveError, match="holds no job"):
        interim.interim(tmp_path / "empty", b)


def test_interim_against_another_setting_pairs_the_same_jobs(jobs, tmp_path):
    b, paths = jobs
    store.pack(paths.values(), tmp_path)
    text, res = interim.interim(tmp_path, b, reference="fast")
    assert "paired against `fast`" in text and "Missing: none." in text
    flipped = interim.interim(tmp_path, b)[1]
    a_ref, a_fast = (list(res.setting.values).index(s) for s in ("ref", "fast"))
    # ref against fast is minus fast against ref, on the same pairs
    assert res["dJ"].values[a_ref, 0] == pytest.approx(-flipped["dJ"].values[a_fast, 0])
    assert res["n_pairs"].values[a_ref, 0] == flipped["n_pairs"].values[a_fast, 0]
    with pytest.raises(PowerArchiveError, match="not one of power.settings"):
        interim.interim(tmp_path, b, reference="nope")
