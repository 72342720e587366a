"""The dimension key: a 3D sweep has its own settings hash, its chunks say what they hold, the
simulate job gets the option, the campaign's 2D sweeps keep their hashes, and a 3D sweep
asking for what the sphere engine lacks is refused naming the key."""

import pytest

from pipeclog.pipeline import configs, grid, warm

BASE = {"d": 0.01, "D_over_d": [2.5], "mu": [0.4], "N": [20], "trials": 4, "chunk": 4}


def config(**sweep):
    return {"name": "t", "sweeps": {"s": {**BASE, **sweep}}}


def test_a_3d_sweep_has_its_own_hash_and_option():
    flat = grid.settings_hash(BASE, 1, 20)
    assert grid.settings_hash({**BASE, "dimension": 2}, 1, 20) == flat  # 2 is the default
    assert grid.settings_hash({**BASE, "dimension": 3}, 1, 20) != flat
    assert grid.scene_option({**BASE, "dimension": 3}) == "--dimension 3"
    assert grid.scene_option(BASE) == ""
    assert [k.get("dimension") for k in warm.kinds(config(dimension=3))] == [3]


@pytest.mark.parametrize("sweep,match", [
    ({"dimension": 4}, "dimension"),
    ({"dimension": 3, "observables": ["arch"]}, "groups core and spheres"),
    ({"observables": ["spheres"]}, "for spheres only"),
    ({"dimension": 3, "model": "soft"}, "rigid contacts only"),
    ({"dimension": 3, "solver": "newton"}, "solver='newton'"),
    ({"dimension": 3, "dispersity": 0.1}, "dispersity=0.1"),
])
def test_a_3d_sweep_asking_for_what_spheres_lack_is_refused(sweep, match, tmp_path):
    import yaml

    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump(config(**sweep)))
    with pytest.raises(grid.ConfigError, match=match):
        configs.validate_files([f])


def test_a_3d_chunk_and_its_sweep_say_they_hold_spheres(tmp_path):
    from pipeclog.data import io
    from pipeclog.model.protocol import PipePoint
    from pipeclog.model.settings import preset
    from pipeclog.pipeline.chunks import aggregate, simulate_chunk

    ds = simulate_chunk(PipePoint(0.01, 2.5, 0.4, 8, dimension=3), 2, preset("fast"),
                        observables=["spheres"], threads=1)
    assert ds.attrs["dimension"] == 3
    assert "order_S" in ds and ds["phi_b"].attrs["units"] == "1"
    io.write_dataset(ds, tmp_path / "c.nc")
    sweep = aggregate([tmp_path / "c.nc"], sweep="s")
    assert int(sweep.attrs["dimension"]) == 3
    assert "spheres in a vertical cylinder" in sweep.attrs["title"]
    assert sweep["order_S"].dims == ("D_over_d", "mu", "N", "trial")
