"""The paper's protocol with spheres in a cylinder, end to end through the model layer: the
same seed gives the same numbers whatever the chunking and the thread count; the bed at the
plate's removal is inside the tube, with overlaps at the solver's scale; a frictionless column
never clogs; the record's shapes and units."""

import warnings

import numpy as np
import pytest

from pipeclog import engine
from pipeclog.engine.spheres.state import DXREL, DZREL
from pipeclog.engine.state import DYREL
from pipeclog.model.observables import compute_observables
from pipeclog.model.protocol import PipePoint, run_trials
from pipeclog.model.settings import preset

d = 0.01


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def test_same_seed_same_numbers_whatever_the_chunking_and_threads():
    point = PipePoint(d, 2.3, 0.6, 12, dimension=3)
    s = preset("fast")
    whole = run_trials(point, 4, s, threads=2)
    parts = [run_trials(point, [t], s, threads=1) for t in range(4)]
    np.testing.assert_array_equal(whole.stats, np.vstack([p.stats for p in parts]))
    again = run_trials(point, [2, 3], s, threads=2)
    np.testing.assert_array_equal(again.stats, whole.stats[2:])


@pytest.mark.parametrize("D_over_d", [1.6, 2.5, 3.5])
def test_the_bed_is_inside_the_tube_with_overlaps_at_the_solvers_scale(D_over_d):
    point = PipePoint(d, D_over_d, 0.4, 15, dimension=3)
    res = run_trials(point, 2, preset("paper"), keep_state=True)
    for t in range(2):
        # the rigid law lets an impact's overlap stand (no push-out): within the largest the
        # trial's own steps reported, and that small
        pen = res.stat("max_penetration")[t]
        assert pen < 0.05 * d
        disk = res.disks[t]
        X = np.column_stack([disk[:, DXREL], disk[:, DYREL], disk[:, DZREL]])
        rho = np.hypot(X[:, 0] - 0.5 * point.D, X[:, 2])
        assert rho.max() <= 0.5 * point.D - 0.5 * d + pen * (1 + 1e-9)
        assert X[:, 1].min() >= 0.5 * d - pen * (1 + 1e-9)  # on the plate, not through it
        dist = np.linalg.norm(X[:, None] - X[None], axis=2) + np.eye(len(X))
        assert dist.min() >= d - pen * (1 + 1e-9)
    obs = compute_observables(res, ["core", "spheres"])
    phi = obs["phi_b"]
    assert np.all((0.2 < phi) & (phi < np.pi / (3 * np.sqrt(2))))  # below the densest packing


def test_a_frictionless_column_of_spheres_never_clogs():
    res = run_trials(PipePoint(d, 2.5, 0.0, 15, dimension=3), 3, preset("fast"))
    assert (res.outcome == engine.FLOWED).all()


def test_the_sphere_record():
    point = PipePoint(d, 2.6, 0.5, 10, dimension=3)
    res = run_trials(point, 2, preset("fast"), keep_state=True)
    assert res.disks.shape == (2, 10, 8)
    assert res.contacts.shape[2] == 7 and res.contacts_release.shape == res.contacts.shape
    obs = compute_observables(res, ["core", "spheres"])
    for name in ("order_S", "order_q6", "bed_fn_cv", "arch_spheres", "bed_contact_count"):
        assert obs[name].shape == (2,)
    assert len(obs["bed_fn_norm"]) == obs["bed_contact_count"].sum()
    assert np.allclose([obs["bed_fn_norm"][:obs["bed_contact_count"][0]].mean()], [1.0])
