"""The soft model wired as a sweep setting (model: soft): settings, hashes, determinism."""

import json

import numpy as np
import pytest

from pipeclog.model.protocol import PipePoint
from pipeclog.model.soft import SoftSettings, run_soft_trials
from pipeclog.pipeline import grid
from pipeclog.pipeline.chunks import simulate_chunk

SOFT = {"model": "soft", "soft": {"stiffness": 1.0e7}, "observables": ["core"]}


def test_settings_bounds_name_the_key():
    with pytest.raises(ValueError, match=r"soft setting stiffness=1.0 is out of range"):
        SoftSettings(stiffness=1.0)
    assert SoftSettings().as_dict()["model"] == "soft"


def test_sweep_settings_and_hash():
    s = grid.engine_settings(SOFT)
    assert isinstance(s, SoftSettings) and s.stiffness == 1.0e7
    rigid = grid.settings_hash({"observables": ["core"]}, 1)
    one = grid.settings_hash(SOFT, 1)
    other = grid.settings_hash({**SOFT, "soft": {"stiffness": 1.0e8}}, 1)
    assert len({rigid, one, other}) == 3
    eng = json.loads(grid.engine_json({"sweeps": {"s": SOFT}}, "s"))
    assert eng == {"model": "soft", "soft": {"stiffness": 1.0e7}}


def test_same_seed_same_numbers_whatever_the_chunking():
    point = PipePoint(0.01, 2.6, 0.4, 8)
    s = SoftSettings(stiffness=1.0e7, settle_seconds=0.5, discharge_seconds=0.3)
    both = run_soft_trials(point, [0, 1], s, threads=2)
    apart = [run_soft_trials(point, [t], s, threads=1) for t in (0, 1)]
    np.testing.assert_array_equal(both.stats, np.vstack([a.stats for a in apart]))


def test_chunk_records_the_model():
    ds = simulate_chunk(PipePoint(0.01, 2.6, 0.4, 6), 2,
                        SoftSettings(stiffness=1.0e7, settle_seconds=0.5, discharge_seconds=0.3))
    assert json.loads(ds.attrs["engine_settings"])["model"] == "soft"
    assert set(np.unique(ds.outcome.values)) <= {0, 1, 2} and ds.healthy.dims == ("trial",)


def _sweep(outcome, settings, t_clog=None):
    """A sweep of 2 D/d x 2 mu x 4 trials (outcome[mu][D/d][trial]; 2 = undecided)."""
    import xarray as xr

    o = np.moveaxis(np.asarray(outcome, float), 0, 1)[:, :, None, :]
    t = np.where(o == 1, 0.1 if t_clog is None else t_clog, np.nan)
    dims = ("D_over_d", "mu", "N", "trial")
    ds = xr.Dataset(
        {"outcome": (dims, o), "healthy": (dims, np.ones_like(o)), "t_clog": (dims, t)},
        coords={"D_over_d": [2.5, 2.6], "mu": [0.4, 0.6], "N": [25],
                "trial": np.arange(o.shape[-1]), "d": 0.01})
    ds.attrs["engine_settings"] = json.dumps(settings)
    return ds


SOFT7 = {"model": "soft", "stiffness": 1e7, "restitution": 0.1, "stop_speed": 1e-6}
MU06 = [[0, 0, 0, 0], [0, 0, 0, 0]]


def test_contact_study_table_counts_discordant_pairs():
    from pipeclog.studies.contact import table

    warm = _sweep([[[1, 1, 0, 0], [1, 0, 0, 0]], MU06], {})
    cold = _sweep([[[0, 0, 0, 0], [0, 0, 0, 0]], MU06], {"cold_start": True})
    soft = _sweep([[[1, 0, 0, 1], [1, 0, 0, 2]], MU06], SOFT7)
    stiff = _sweep([[[1, 1, 0, 0], [1, 0, 0, 0]], MU06], {**SOFT7, "stiffness": 1e8})
    # the soft variant at 1e7 with a stricter clog criterion: one of its clogs flows
    rest = _sweep([[[1, 0, 0, 0], [1, 0, 0, 2]], MU06], {**SOFT7, "stop_speed": 1e-8},
                  t_clog=0.3)
    md = table([rest, soft, warm, stiff, cold], ["rest", "soft", "warm", "stiff", "cold"])
    assert "## mu = 0.4" in md and "## mu = 0.6" in md
    assert "| 2.5 | 0.50 [" in md and "soft, k_n = 1e+07 N/m^2, e = 0.1 |" in md
    # against the warm start, pairs decided in both: 4 at 2.5 (2 differ), 3 at 2.6 (none
    # differ): 2 of 7, dJ = (1 - 1) / 7; against the cold start 3 of 7 differ, dJ = +3/7
    row = next(r for r in md.splitlines() if r.startswith("| soft, k_n = 1e+07 N/m^2, e = 0.1 |"))
    assert "| 0.125 | +0.000 [" in row and "0.29 [" in row and "of 7 |" in row
    assert "| +0.429 [" in row and "0.43 [" in row
    # one stiffness up: 1e7 -> 1e8 differ in 2 of 7 pairs, dJ = 0
    assert "| soft, k_n = 1e+07 N/m^2, e = 0.1 | soft, k_n = 1e+08 N/m^2, e = 0.1 | +0.000 [" in md
    # at rest: 1 of the 3 clogs of the default criterion flows with the strict one
    assert "| 1 of 3 | 0.125 | 0.1000 / 0.3000 |" in md
    # the warm start must be there
    with pytest.raises(ValueError, match="no rigid warm-start sweep"):
        table([soft, cold], ["soft", "cold"])
