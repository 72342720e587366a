"""The campaign archive (pipeclog.data.archive): chunks packed and restored keep what the figures,
the checks and the health rule read (integers exactly, floats to float32), bulk contacts only
where asked, and a sweep aggregated from restored chunks gives the same J as from the
simulated ones; the CLI refuses an archive whose chunk does not match its options."""

import json
from pathlib import Path

import numpy as np
import pytest

from pipeclog.cli.campaign import archive_main
from pipeclog.cli.workflow import main_simulate_chunk
from pipeclog.data import archive, io
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import preset
from pipeclog.pipeline import campaign, configs, grid
from pipeclog.pipeline.chunks import aggregate, simulate_chunk

FAST = preset("fast", max_settle_steps=600, max_discharge_steps=300)
SWEEP = {"accuracy": "fast", "observables": ["core", "arch", "bulk"]}


@pytest.fixture(scope="module")
def chunks(tmp_path_factory):
    """Four chunks of 3 trials (two points, two trial ranges) as the workflow lays them out."""
    root = tmp_path_factory.mktemp("run") / "results" / "x" / "chunks" / "s" / "h0"
    root.mkdir(parents=True)
    paths = []
    for x in (2.6, 2.8):
        for a in (0, 3):
            ds = simulate_chunk(PipePoint(0.01, x, 0.6, 12), range(a, a + 3), FAST, sweep="s",
                                observables=("core", "arch", "bulk"), settings_hash="h0")
            ds.attrs["git_commit"] = "0" * 40  # as from a clean checkout
            p = root / f"d0.01_Dd{x:g}_mu0.6_N12_t{a}-{a + 3}.nc"
            io.write_dataset(ds, p)
            paths.append(str(p))
    return paths


def test_pack_restore_keeps_what_is_read(chunks, tmp_path):
    out = tmp_path / "campaign" / "p1.npz"
    index = archive.pack(chunks, out, part="p1", bulk_at={"s": {"D_over_d": [2.8]}})
    assert len(index["chunks"]) == 4 and out.with_suffix(".json").exists()
    for path in chunks:
        orig = io.open_dataset(path)
        back = archive.restore(out, path)
        for name in ("outcome", "healthy", "arch_size", "remaining", "arch_contact_count",
                     "arch_kind", "trial"):
            np.testing.assert_array_equal(back[name].values, orig[name].values)
        for name in ("phi_b", "theta_left", "arch_fn", "h_p_i", "t_clog"):
            np.testing.assert_allclose(back[name].values, orig[name].values, rtol=1e-6)
        assert "max_residual" not in back and back.attrs["settings_hash"] == "h0"
        assert back.attrs["git_commit"] == orig.attrs["git_commit"]
        assert "p1" in back.attrs["restored_from"]
        has_bulk = float(orig.D_over_d) == 2.8
        assert ("bulk_fn" in back) == has_bulk and ("bulk_contact_count" in back) == has_bulk
        if has_bulk:
            np.testing.assert_allclose(back.bulk_fn.values, orig.bulk_fn.values, rtol=1e-6)
    # the table: J per point from the archived outcomes
    rows = out.with_suffix(".tsv").read_text().splitlines()
    assert rows[0].startswith("sweep\td_m\tD_over_d") and len(rows) == 3


def test_sweep_from_restored_and_simulated_chunks(chunks, tmp_path):
    out = tmp_path / "a.npz"
    archive.pack(chunks[:2], out, part="a")  # the D/d = 2.6 chunks, no bulk kept
    restored = []
    for p in chunks[:2]:
        q = tmp_path / f"r{len(restored)}.nc"
        io.write_dataset(archive.restore(out, p), q)
        restored.append(str(q))
    mixed = aggregate(restored + chunks[2:], sweep="s")
    fresh = aggregate(chunks, sweep="s")
    for name in ("J", "n_clogged", "n_flowed", "n_unhealthy"):
        np.testing.assert_array_equal(mixed[name].values, fresh[name].values)
    np.testing.assert_allclose(mixed.theta_left.values, fresh.theta_left.values, rtol=1e-6)
    # bulk contacts only from the simulated chunks (D/d = 2.8), the rest not recorded
    at26 = mixed.bulk_contact_count.sel(D_over_d=2.6).values
    assert np.isnan(at26).all()
    np.testing.assert_array_equal(mixed.bulk_contact_count.sel(D_over_d=2.8).values,
                                  fresh.bulk_contact_count.sel(D_over_d=2.8).values)
    assert mixed.sizes["bulk_contact"] == int(fresh.bulk_contact_count.sel(D_over_d=2.8).sum())
    # solver diagnostics: only where simulated in place
    assert np.isnan(mixed.max_residual.sel(D_over_d=2.6).values).all()


def test_restore_all_writes_what_the_simulate_rule_writes(chunks, tmp_path, capsys):
    adir = tmp_path / "campaign"
    archive.pack(chunks[:2], adir / "a.npz", part="a")
    archive.pack(chunks[2:3], adir / "b.checkpoint.npz", part="b")
    into = tmp_path / "results" / "x" / "chunks"
    here = into / "s" / "h0"
    first = here / Path(chunks[0]).name
    io.write_dataset(archive.restore(adir / "a.npz", chunks[0]), first)  # as rule simulate
    before = first.read_bytes()
    assert archive_main(["restore", "--archive", str(adir), "--chunks", str(into)]) == 0
    assert "2 chunks restored" in capsys.readouterr().out
    assert sorted(p.name for p in here.iterdir()) == sorted(Path(c).name for c in chunks[:3])
    assert first.read_bytes() == before  # a chunk already there is left as it is
    for c, src in ((chunks[1], "a.npz"), (chunks[2], "b.checkpoint.npz")):
        ref = tmp_path / "ref.nc"
        io.write_dataset(archive.restore(adir / src, c), ref)  # what the rule would write
        assert (here / Path(c).name).read_bytes() == ref.read_bytes()
    assert archive.restore_all(adir, into) == (0, 3)
    # no such archive folder: a clear error, nothing written
    assert archive_main(["restore", "--archive", str(tmp_path / "nope"), "--chunks",
                         str(tmp_path / "other")]) == 1
    assert "no such folder" in capsys.readouterr().err and not (tmp_path / "other").exists()


def test_dirty_chunks_refused(chunks, tmp_path):
    ds = io.open_dataset(chunks[0])
    ds.attrs["git_commit"] = "abc-dirty"
    p = tmp_path / "chunks" / "s" / "h0" / "d0.01_Dd2.6_mu0.6_N12_t0-3.nc"
    p.parent.mkdir(parents=True)
    io.write_dataset(ds, p)
    with pytest.raises(archive.ArchiveError, match="not a committed checkout"):
        archive.pack([str(p)], tmp_path / "d.npz")
    assert not (tmp_path / "d.npz").exists()
    archive.pack([str(p)], tmp_path / "d.npz", allow_dirty=True)


def test_cli_restores_or_refuses(chunks, tmp_path, capsys):
    out = tmp_path / "c.npz"
    archive.pack(chunks, out, part="c")
    h = grid.settings_hash(SWEEP, 20250101)
    target = tmp_path / "results" / "x" / "chunks" / "s" / h / "d0.01_Dd2.6_mu0.6_N12_t0-3.nc"
    target.parent.mkdir(parents=True)
    args = ["--d", "0.01", "--D-over-d", "2.6", "--mu", "0.6", "--N", "12", "--trials", "0:3",
            "--accuracy", "fast", "--observables", "core", "arch", "bulk", "--sweep", "s",
            "--from-archive", str(out), "--output", str(target)]
    # the archive holds this point's chunk under another settings hash (h0): not this chunk
    assert main_simulate_chunk(args) == 1
    assert "holds no chunk" in capsys.readouterr().err and not target.exists()
    # an index that lists the chunk under the asked key but with other settings: refused
    index = json.loads(out.with_suffix(".json").read_text())
    for e in index["chunks"]:
        e["key"] = e["key"].replace("/h0/", f"/{h}/")
    out.with_suffix(".json").write_text(json.dumps(index))
    assert main_simulate_chunk(args) == 1
    assert "the options ask for" in capsys.readouterr().err and not target.exists()
    # with the settings it was made with, restored
    for e in index["chunks"]:
        e["attrs"]["settings_hash"] = h
    out.with_suffix(".json").write_text(json.dumps(index))
    assert main_simulate_chunk(args) == 0 and target.exists()
    assert io.open_dataset(target, kind="chunk").sizes["trial"] == 3


def test_campaign_parts_checked():
    cfg = {"sweeps": {"s": {"d": 0.01, "D_over_d": [2.5, 2.6], "mu": [0.4], "N": [10],
                            "trials": 4, "chunk": 4, "accuracy": "fast"}},
           "campaign": {"archive": "a", "parts": {
               "one": [{"sweep": "s", "select": {"D_over_d": [2.5]}}],
               "two": [{"sweep": "s", "select": {"D_over_d": [2.6]}}]}}}
    configs.check_config(cfg)
    cfg["name"] = "t"
    assert campaign.part_chunks(cfg, "one") == [
        p for p in grid.chunk_paths(cfg, "s") if "Dd2.5_" in p]
    cfg["campaign"]["parts"]["two"][0]["select"] = {"D_over_d": [2.5, 2.6]}
    with pytest.raises(grid.ConfigError, match="also in part one"):
        configs.check_config(cfg)
    cfg["campaign"]["parts"]["two"][0]["select"] = {"D_over_d": [2.7]}
    with pytest.raises(grid.ConfigError, match=r"\[2.7\] not in sweeps.s.D_over_d"):
        configs.check_config(cfg)
    cfg["campaign"]["parts"]["two"][0] = {"sweep": "nope"}
    with pytest.raises(grid.ConfigError, match="'nope' is not a sweep"):
        configs.check_config(cfg)


def test_trials_the_decide_loop_adds_belong_to_no_part_until_one_names_them():
    # a part holds a point's base trials by default: the decide loop's added chunks do not
    # make an archived part incomplete; a part with a trial_range takes them
    cfg = {"sweeps": {"s": {"d": 0.01, "D_over_d": [2.5, 2.6], "mu": [0.4], "N": [10],
                            "trials": 4, "chunk": 2, "accuracy": "fast",
                            "extra_trials": [{"D_over_d": 2.6, "mu": 0.4, "N": 10,
                                              "trials": 8}]}},
           "campaign": {"archive": "a", "parts": {"base": [{"sweep": "s"}]}}, "name": "t"}
    configs.check_config(cfg)
    every = grid.chunk_paths(cfg, "s")
    assert len(every) == 2 + 4
    base = campaign.part_chunks(cfg, "base")
    assert base == [p for p in every if p.endswith(("t0-2.nc", "t2-4.nc"))] and len(base) == 4
    cfg["campaign"]["parts"]["look2"] = [{"sweep": "s", "trial_range": [4, 6]}]
    cfg["campaign"]["parts"]["look3"] = [{"sweep": "s", "trial_range": [6, None]}]
    configs.check_config(cfg)
    for part, trials in (("look2", "t4-6"), ("look3", "t6-8")):
        names = [Path(p).name for p in campaign.part_chunks(cfg, part)]
        assert names == [f"d0.01_Dd2.6_mu0.4_N10_{trials}.nc"], part
    in_parts = [p for part in cfg["campaign"]["parts"] for p in campaign.part_chunks(cfg, part)]
    assert sorted(in_parts) == sorted(every)
    # the projected cost counts the piece's chunks only
    model = {"job_overhead_seconds": 1.0, "ratio_to_paper": {},
             "seconds_per_trial": {"fast": {10: 0.5, 20: 1.0}}}
    costs = {k: campaign.part_cost_seconds(cfg, k, model) for k in ("base", "look2", "look3")}
    assert costs["base"] > 2 * costs["look2"] > 0 and costs["look2"] == costs["look3"]
    # a chunk in two parts, and an empty range, are config errors
    cfg["campaign"]["parts"]["look3"][0]["trial_range"] = [4, None]
    with pytest.raises(grid.ConfigError, match="trials from 4 .* also in part look2"):
        configs.check_config(cfg)
    cfg["campaign"]["parts"]["look3"][0]["trial_range"] = [6, 6]
    with pytest.raises(grid.ConfigError, match=r"trial_range: \[6, 6\] is empty"):
        configs.check_config(cfg)


def test_status_names_archived_parts_and_checkpoints(chunks, tmp_path):
    archive.pack(chunks[:2], tmp_path / "a.npz", part="a")
    archive.pack(chunks[2:3], tmp_path / "b.checkpoint.npz", part="b")
    text = campaign.status(tmp_path, ["a", "b", "c"], {"b": 1.5, "c": 2.0})
    assert "a: archived, 2 chunks, 6 trials" in text
    assert "b: not archived, ~1.50 core-hours projected; its checkpoint holds 1 finished" in text
    assert "c: not archived, ~2.00 core-hours projected" in text and "left: ~3.5" in text
    # a checkpoint's chunks are restored like an archive's
    assert len(archive.chunk_sources(tmp_path)) == 3


def test_status_reports_an_archive_of_other_settings_as_stale(chunks, tmp_path):
    # the part's chunks carry the settings hash of the engine settings that made them; once
    # the config asks for other settings (another hash) the archive is never restored, and
    # status must not call the part archived
    archive.pack(chunks[:2], tmp_path / "a.npz", part="a")
    made = {campaign._hash_of(e["key"]) for e in archive.load_index(tmp_path / "a.json")["chunks"]}
    assert campaign.status(tmp_path, ["a"], {"a": 1.0}, {"a": sorted(made)}).startswith(
        "a: archived")
    text = campaign.status(tmp_path, ["a"], {"a": 1.0}, {"a": ["0123456789"]})
    assert text.startswith("a: STALE archive (chunks of settings hash " + ", ".join(sorted(made)))
    assert "the config asks for 0123456789" in text and "left: ~1.0" in text
    archive.pack(chunks[2:3], tmp_path / "b.checkpoint.npz", part="b")
    text = campaign.status(tmp_path, ["b"], {"b": 1.0}, {"b": ["0123456789"]})
    assert "b: not archived" in text and "its checkpoint is STALE (settings hash" in text
    assert "b: not archived" in campaign.status(tmp_path, ["b"], {"b": 1.0}, {"b": sorted(made)})
    # the command line form: NAME=HOURS@HASH+HASH
    assert archive_main(["status", "--archive", str(tmp_path), "--parts",
                         "a=1.0@0123456789+abcdefabcd"]) == 0


def test_a_corrupt_archive_is_named_and_nothing_is_restored_from_it(tmp_path):
    # an archive's files are checked against the SHA256SUMS written with them before any is
    # read: a truncated .npz (a bad checkout) is refused naming it, and nothing is restored
    point = PipePoint(d=0.01, D_over_d=2.5, mu=0.4, N=6)
    path = tmp_path / "results/x/chunks/s/0123456789/d0.01_Dd2.5_mu0.4_N6_t0-2.nc"
    ds = simulate_chunk(point, 2, preset("fast"), sweep="s", observables=("core",))
    ds.attrs["git_commit"] = "0" * 40
    io.write_dataset(ds, path)
    adir = tmp_path / "archive"
    archive.pack([path], adir / "p.npz", part="p")
    assert archive.chunk_sources(adir)  # intact: listed
    npz = adir / "p.npz"
    npz.write_bytes(npz.read_bytes()[:-50])
    into = tmp_path / "restored"
    with pytest.raises(archive.ArchiveError, match=r"p\.npz: its SHA-256 .* corrupt or truncated"):
        archive.restore_all(adir, into)
    assert not into.exists()
    assert archive_main(["restore", "--archive", str(adir), "--chunks", str(into)]) == 1
    assert not into.exists()
