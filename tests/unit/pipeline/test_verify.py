"""The archive verified by re-simulation (pipeline.verify): archived trials simulated again
match exactly, and an archived number that is not what the engine gives is named, with the
trial, its point, its part and its settings."""

import numpy as np
import pytest

from pipeclog.cli.campaign import archive_main
from pipeclog.data import archive, cache, io
from pipeclog.model.protocol import PipePoint
from pipeclog.model.settings import preset
from pipeclog.pipeline import verify
from pipeclog.pipeline.chunks import simulate_chunk

HASH = "0123456789"


def _archive(tmp_path, points, part="p"):
    # N = 25 at mu = 0.6: trial 0 clogs at D/d = 2.6 (an arch of four contacts to compare)
    paths = []
    for D_over_d in points:
        point = PipePoint(d=0.01, D_over_d=D_over_d, mu=0.6, N=25)
        ds = simulate_chunk(point, 2, preset("fast"), sweep="s", observables=("core", "arch"),
                            threads=1, settings_hash=HASH)
        ds.attrs["git_commit"] = "0" * 40  # as if made by a committed checkout
        path = tmp_path / f"results/x/chunks/s/{HASH}/d0.01_Dd{D_over_d:g}_mu0.6_N25_t0-2.nc"
        io.write_dataset(ds, path)
        paths.append(path)
    adir = tmp_path / "archive"
    archive.pack(paths, adir / f"{part}.npz", part=part)
    return adir


def test_the_sample_follows_its_rule_over_every_part():
    assert verify._spaced(7, 3) == [0, 3, 6]
    assert verify._spaced(2, 3) == [0, 1]
    assert verify._spaced(5, 1) == [0]


def test_archived_trials_simulated_again_match_exactly(tmp_path):
    adir = _archive(tmp_path, [2.3, 2.6, 2.7])
    items = verify.sample(adir, per_part=2)
    assert [(i["part"], i["trial"]) for i in items] == [("p", 0), ("p", 0)]
    assert [i["entry"]["coords"]["D_over_d"] for i in items] == [2.3, 2.7]
    result = verify.verify(adir, per_part=3)
    assert len(result["checked"]) == 3 and result["mismatches"] == []
    assert archive_main(["verify", "--archive", str(adir), "--out", str(tmp_path / "v.md")]) == 0
    assert "3 of 3 archived trials" in (tmp_path / "v.md").read_text()


@pytest.mark.parametrize("name", ["phi_b", "outcome", "arch_fn"])
def test_an_archived_number_the_engine_does_not_give_is_named(tmp_path, capsys, name):
    adir = _archive(tmp_path, [2.6])
    npz = adir / "p.npz"
    arrays = cache.read_arrays(npz)
    key = f"0/{name}"
    assert arrays[key].size  # the clogged trial 0 has an arch
    changed = arrays[key].copy()
    changed[0] = changed[0] + (1 if changed.dtype.kind in "iu" else np.float32(1e-3))
    arrays[key] = changed
    index = archive.load_index(adir / "p.json")
    cache.write(npz, index, arrays)  # with fresh checksums: the file is sound, its number wrong
    result = verify.verify(adir, per_part=1)
    (m,) = result["mismatches"]
    assert (m["part"], m["D_over_d"], m["trial"], m["settings_hash"]) == ("p", 2.6, 0, HASH)
    assert any(d.startswith(name + " ") for d in m["differences"])
    assert archive_main(["verify", "--archive", str(adir)]) == 1
    err = capsys.readouterr().err
    assert "part p" in err and "D/d = 2.6" in err and "trial 0" in err and HASH in err
