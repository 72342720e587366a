"""Chunks -> sweep datasets: layout, padding, J and its interval, ragged samples, refusals,
and chunk invariance of real (tiny) simulations."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pipeclog.data import io
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import preset
from pipeclog.pipeline.chunks import COST, aggregate, simulate_chunk, summary_table

POINT = PipePoint(0.01, 2.5, 0.4, 8)  # tiny: 8 disks, a few trials
COST_VARS = (*COST, "core_seconds_per_trial")


def fake_chunk(D_over_d, mu, N, trials, outcome, arch=None, **attrs):
    """A chunk dataset with the layout simulate_chunk writes, without simulating."""
    trials = np.asarray(trials, np.int32)
    ds = xr.Dataset(
        coords={
            "d": 0.01,
            "D_over_d": D_over_d,
            "mu": mu,
            "N": np.int32(N),
            "trial": ("trial", trials),
        }
    )
    ds["outcome"] = ("trial", np.asarray(outcome, np.int8))
    ds["healthy"] = ("trial", np.ones(len(trials), np.int8))
    ds["remaining"] = ("trial", np.asarray(outcome, np.int32) * 3)
    if arch is not None:
        counts = np.asarray(arch, np.int32)
        ds["arch_contact_count"] = ("trial", counts)
        # each sample's value encodes its trial, so the layout can be checked
        ds["arch_fn"] = ("arch_contact", np.repeat(trials.astype(float) + D_over_d, counts))
        ds["arch_contact_instance"] = ("arch_contact", np.repeat(np.arange(len(trials)), counts))
    ds["wall_seconds"] = 1.0
    ds["core_seconds"] = 2.0
    ds["cpu_seconds"] = 2.0
    ds.attrs = io.provenance_attrs(
        "fake",
        command=["pytest"],
        engine_settings={"dt": 5e-4},
        seed=1,
        seed_rule="rule",
        observables="core arch",
        settings_hash="abc",
        **attrs,
    )
    return ds


def write(tmp_path, name, ds):
    return io.write_dataset(ds, tmp_path / name)


def test_aggregate_layout_padding_and_J(tmp_path):
    paths = [
        write(tmp_path, "a.nc", fake_chunk(2.5, 0.4, 10, [0, 1], [1, 0], arch=[4, 0])),
        write(tmp_path, "b.nc", fake_chunk(2.5, 0.4, 10, [2, 3], [1, 2], arch=[3, 0])),
        write(tmp_path, "c.nc", fake_chunk(2.0, 0.4, 10, [0, 1, 2], [0, 0, 1], arch=[0, 0, 2])),
    ]
    ds = aggregate(paths, sweep="x", sweep_config={"sweep": "x", "trials": 4})
    assert ds.outcome.dims == ("D_over_d", "mu", "N", "trial")
    assert list(ds.D_over_d.values) == [2.0, 2.5] and list(ds.trial.values) == [0, 1, 2, 3]
    assert float(ds.d) == 0.01
    # D/d = 2.0 has no trial 3: NaN
    assert np.isnan(ds.outcome.sel(D_over_d=2.0, trial=3)).all()
    sel = ds.sel(mu=0.4, N=10)
    assert sel.n_trials.values.tolist() == [3, 4]
    assert sel.n_clogged.values.tolist() == [1, 2] and sel.n_undecided.values.tolist() == [0, 1]
    np.testing.assert_allclose(sel.J.values, [1 / 3, 2 / 3])  # undecided left out
    assert (ds.J_low <= ds.J + 1e-12).all() and (ds.J <= ds.J_high + 1e-12).all()
    np.testing.assert_allclose(sel.core_seconds.values, [2.0, 4.0])
    np.testing.assert_allclose(sel.core_seconds_per_trial.values, [2 / 3, 1.0])
    # ragged: samples in C order of (D_over_d, mu, N, trial), each pointing to its instance
    idx = np.unravel_index(ds.arch_contact_instance.values, ds.arch_contact_count.shape)
    D_of = ds.D_over_d.values[idx[0]]
    t_of = ds.trial.values[idx[3]]
    np.testing.assert_array_equal(ds.arch_fn.values, t_of + D_of)
    assert np.all(np.diff(ds.arch_contact_instance.values) >= 0)
    assert int(np.nansum(ds.arch_contact_count)) == ds.sizes["arch_contact"] == 9
    assert ds.attrs["config_hash"] and ds.attrs["chunks"] == 3
    # round trip: on disk integer variables keep their dtype, missing values come back NaN
    path = io.write_dataset(ds, tmp_path / "sweep.nc")
    back = io.open_dataset(path, kind="sweep")
    raw = xr.open_dataset(path, mask_and_scale=False)
    assert raw.outcome.dtype == np.int8 and raw.n_trials.dtype == np.int32
    xr.testing.assert_equal(back.outcome, ds.outcome)
    for name in back.variables:
        assert back[name].attrs.get("units"), f"{name} lacks units"
    assert "2.5\t0.4\t10\t4" in summary_table(back)


def test_aggregate_refuses_duplicated_trials(tmp_path):
    a = write(tmp_path, "a.nc", fake_chunk(2.5, 0.4, 10, [0, 1], [1, 0]))
    b = write(tmp_path, "b.nc", fake_chunk(2.5, 0.4, 10, [1, 2], [1, 0]))
    with pytest.raises(io.DatasetError, match=r"b\.nc and .*a\.nc both hold trials"):
        aggregate([a, b])


def test_aggregate_refuses_mixed_settings(tmp_path):
    a = write(tmp_path, "a.nc", fake_chunk(2.5, 0.4, 10, [0], [1]))
    other = fake_chunk(2.0, 0.4, 10, [0], [1])
    other.attrs["settings_hash"] = "def"
    b = write(tmp_path, "b.nc", other)
    with pytest.raises(io.DatasetError, match=r"disagree on settings_hash: .*a\.nc.*b\.nc"):
        aggregate([a, b])


def test_aggregate_keeps_per_N_settings_apart(tmp_path):
    """A sweep whose preset depends on N (config accuracy {N: preset}) may mix engine settings
    between its N, never within one N, and records each N's settings."""
    def chunk(name, N, trials, dt, h):
        ds = fake_chunk(2.5, 0.4, N, trials, [1] * len(trials))
        ds.attrs.update(engine_settings=io.canonical_json({"dt": dt, "g": 9.81}),
                        settings_hash=h)
        return write(tmp_path, name, ds)

    a, b = chunk("a.nc", 10, [0, 1], 5e-4, "paperhash"), chunk("b.nc", 20, [0], 1e-3, "fasthash")
    per_N = {"sweep": "x", "accuracy": {"default": "paper", "20": "fast"}}
    with pytest.raises(io.DatasetError, match="disagree on engine_settings"):
        aggregate([a, b], sweep_config={"sweep": "x", "accuracy": "paper"})
    ds = aggregate([a, b], sweep_config=per_N)
    assert io.engine_settings(ds, 10) == {"dt": 5e-4, "g": 9.81}
    assert io.engine_settings(ds, 20) == {"dt": 1e-3, "g": 9.81}
    assert io.engine_settings(ds) == {"g": 9.81}  # what every N shares
    assert ds.attrs["settings_hash"] == "N=10:paperhash N=20:fasthash"
    c = chunk("c.nc", 20, [1], 5e-4, "paperhash")  # N = 20 at two settings: refused
    with pytest.raises(io.DatasetError, match=r"disagree on engine_settings: .*b\.nc.*c\.nc"):
        aggregate([a, b, c], sweep_config=per_N)
    # the other attributes must agree across every N, as in any sweep
    other = fake_chunk(2.5, 0.4, 30, [0], [1])
    other.attrs.update(seed=2)
    with pytest.raises(io.DatasetError, match="disagree on seed"):
        aggregate([a, b, write(tmp_path, "d.nc", other)], sweep_config=per_N)
    # one preset for every N: the attributes of a plain sweep
    plain = aggregate([a, chunk("e.nc", 20, [0], 5e-4, "paperhash")], sweep_config=per_N)
    assert plain.attrs["engine_settings"] == io.canonical_json({"dt": 5e-4, "g": 9.81})
    assert plain.attrs["settings_hash"] == "paperhash"


@pytest.mark.parametrize("damage", ["truncate", "missing"])
def test_aggregate_names_a_bad_file(tmp_path, damage):
    good = write(tmp_path, "good.nc", fake_chunk(2.5, 0.4, 10, [0], [1]))
    bad = write(tmp_path, "bad.nc", fake_chunk(2.0, 0.4, 10, [0], [1]))
    if damage == "truncate":
        bad.write_bytes(bad.read_bytes()[:500])
    else:
        bad.unlink()
    with pytest.raises(io.DatasetError, match=r"bad\.nc"):
        aggregate([good, bad])


@pytest.fixture(scope="module")
def settings():
    return preset("fast")


def test_simulate_chunk_layout(settings):
    ds = simulate_chunk(POINT, [0, 1], settings, sweep="t", threads=1, observables=["core"])
    assert ds.sizes["trial"] == 2 and ds.trial.values.tolist() == [0, 1]
    for name in ("d", "D_over_d", "mu", "N"):
        assert ds[name].ndim == 0
    assert float(ds.d) == 0.01 and int(ds.N) == 8
    for name in ds.variables:
        assert ds[name].attrs.get("units"), f"{name} lacks units"
    assert float(ds.wall_seconds) > 0 and float(ds.core_seconds) >= float(ds.wall_seconds)
    assert set(np.unique(ds.outcome.values)) <= {0, 1, 2}
    assert "SeedSequence" in ds.attrs["seed_rule"]


def test_chunk_invariance(tmp_path, settings):
    """Trials 0..3 as one chunk or as two give identical sweep values (seeds come from the
    trial index, not from the job)."""
    kw = dict(threads=1, observables=["core", "arch", "bulk"])
    whole = simulate_chunk(POINT, [0, 1, 2, 3], settings, **kw)
    parts = [simulate_chunk(POINT, t, settings, **kw) for t in ([0, 1], [2, 3])]
    one = aggregate([io.write_dataset(whole, tmp_path / "whole.nc")])
    two = aggregate([io.write_dataset(p, tmp_path / f"p{i}.nc") for i, p in enumerate(parts)])
    keep = [n for n in one.data_vars if n not in COST_VARS]
    assert "outcome" in keep and "arch_contact_count" in keep
    xr.testing.assert_equal(one[keep], two[keep])  # values, dims, coords (not the history)
    for name in keep:
        a, b = ({k: np.asarray(v).tolist() for k, v in x[name].attrs.items()} for x in (one, two))
        assert a == b
