"""The dataset contract: registry, atomic writes, clear errors on unusable files, provenance."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pipeclog.data import io


def small_dataset():
    ds = xr.Dataset(
        coords={
            "d": 0.01,
            "D_over_d": 2.5,
            "mu": 0.4,
            "N": np.int32(10),
            "trial": ("trial", np.arange(3, dtype=np.int32)),
        }
    )
    ds["outcome"] = ("trial", np.array([0, 1, 2], np.int8))
    ds["healthy"] = ("trial", np.ones(3, np.int8))
    ds["h_p_i"] = ("trial", np.array([0.1, 0.2, np.nan]))
    ds.attrs = io.provenance_attrs("test", command=["pytest"])
    return ds


def test_registry_entries_are_complete():
    reg = io.registry()
    for name, s in reg.items():
        assert s.units, f"{name} lacks units"
        assert s.long_name, f"{name} lacks long_name"
        np.dtype(s.dtype)
    for count, sample in io.ragged_pairs().items():
        assert len(reg[count].dims) == 1
        assert any(s.dims == (sample,) for s in reg.values()), sample
        if reg[count].dims == ("trial",):  # per-trial ragged data: aggregate needs the index
            assert f"{sample}_instance" in reg
    # dimensionless quantities carry "1", never an empty string or "none"
    assert reg["D_over_d"].units == "1" and reg["J"].units == "1"


def test_sweep_dims():
    assert io.spec("outcome").sweep_dims() == ("D_over_d", "mu", "N", "trial")
    assert io.spec("wall_seconds").sweep_dims() == ("D_over_d", "mu", "N")
    assert io.spec("J").sweep_dims() == ("D_over_d", "mu", "N")
    assert io.spec("arch_fn").sweep_dims() == ("arch_contact",)


def test_write_sets_registry_attributes(tmp_path):
    path = io.write_dataset(small_dataset(), tmp_path / "a.nc")
    ds = io.open_dataset(path, kind="chunk")
    for name in ds.variables:
        assert ds[name].attrs["units"] == io.spec(name).units
        assert ds[name].attrs["long_name"]
    assert ds.outcome.attrs["flag_meanings"] == "flowed clogged undecided"
    assert ds.outcome.dtype == np.int8  # chunk files: no _FillValue, integers stay integers
    assert np.isnan(ds.h_p_i.values[2])
    for key in (
        "Conventions",
        "title",
        "source",
        "history",
        "references",
        "git_commit",
        "numba_version",
    ):
        assert ds.attrs[key]
    assert ds.attrs["Conventions"] == "CF-1.8"


def test_unknown_variable_is_refused_and_nothing_written(tmp_path):
    ds = small_dataset()
    ds["not_in_registry"] = ("trial", np.zeros(3))
    with pytest.raises(KeyError, match="not_in_registry"):
        io.write_dataset(ds, tmp_path / "a.nc")
    assert list(tmp_path.iterdir()) == []


def test_write_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "a.nc"
    io.write_dataset(small_dataset(), path)
    before = path.read_bytes()
    real = xr.Dataset.to_netcdf

    def half_then_fail(self, target, *args, **kwargs):
        real(self, target, *args, **kwargs)
        with open(target, "r+b") as fh:
            fh.truncate(100)
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", half_then_fail)
    with pytest.raises(OSError, match="simulated"):
        io.write_dataset(small_dataset(), path)
    with pytest.raises(OSError, match="simulated"):
        io.write_dataset(small_dataset(), tmp_path / "new.nc")
    # the old file is untouched, the new one never appeared, no temporary is left
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]


def test_written_file_is_readable_by_others(tmp_path):
    path = io.write_dataset(small_dataset(), tmp_path / "a.nc")
    assert path.stat().st_mode & 0o044  # not mkstemp's private 0600


def test_open_missing_file(tmp_path):
    with pytest.raises(io.DatasetError, match="nope.nc: no such file"):
        io.open_dataset(tmp_path / "nope.nc")


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty"])
def test_open_damaged_file_names_it(tmp_path, damage):
    path = io.write_dataset(small_dataset(), tmp_path / "bad.nc")
    data = path.read_bytes()
    path.write_bytes(
        {"truncate": data[: len(data) // 2], "garbage": b"\x00junk" * 50, "empty": b""}[damage]
    )
    with pytest.raises(io.DatasetError, match=r"bad\.nc: cannot be read as netCDF"):
        io.open_dataset(path)


def test_open_file_lacking_variables(tmp_path):
    ds = small_dataset().drop_vars("healthy")
    path = io.write_dataset(ds, tmp_path / "c.nc")
    with pytest.raises(io.DatasetError, match=r"c\.nc: lacks required variables \['healthy'\]"):
        io.open_dataset(path, kind="chunk")


def test_sweep_integers_get_fill_value(tmp_path):
    ds = xr.Dataset(
        coords={
            "d": 0.01,
            "D_over_d": ("D_over_d", [2.0, 2.5]),
            "mu": ("mu", [0.4]),
            "N": ("N", np.array([10], np.int32)),
            "trial": ("trial", np.arange(2, dtype=np.int32)),
        }
    )
    ds["outcome"] = (
        ("D_over_d", "mu", "N", "trial"),
        np.array([0, 1, 2, np.nan]).reshape(2, 1, 1, 2),
    )
    path = io.write_dataset(ds, tmp_path / "s.nc")
    raw = xr.open_dataset(path, mask_and_scale=False)
    assert raw.outcome.dtype == np.int8
    assert int(raw.outcome.values.ravel()[3]) == io.NETCDF_FILL["i1"]
    back = io.open_dataset(path)
    np.testing.assert_array_equal(back.outcome.values.ravel(), [0, 1, 2, np.nan])


def test_describe_provenance(tmp_path):
    path = io.write_dataset(small_dataset(), tmp_path / "a.nc")
    text = io.describe_provenance(path)
    assert "to regenerate" in text and "pytest" in text
