"""The power study (pipeclog.studies.power) and the errors without sampling
(pipeclog.studies.accuracy)."""

import warnings

import numpy as np
import pytest
import xarray as xr

from pipeclog.model.settings import preset
from pipeclog.stats.intervals import newcombe_paired_difference, paired_counts
from pipeclog.studies import accuracy, runner
from pipeclog.studies.power import design, figure, report, stats

TINY = {
    "N": 10, "trials": 6, "chunk": 4,
    "scenes": [{"D_over_d": 2.6, "mu": 0.4}, {"D_over_d": 2.7, "mu": 0.3},
               # a scene of its own: another N, fewer trials, two settings, its own reference
               {"D_over_d": 2.6, "mu": 0.4, "N": 14, "trials": 3, "settings": ["fast"],
                "reference": "paper"}],
    "reference": "ref",
    "settings": {"ref": {"solver": "nncg"}, "paper": {}, "fast": {"preset": "fast", "trials": 4},
                 "dep_fast": {"deposition_dt": 1e-3, "deposition_tol": 1e-3}},
}


@pytest.mark.parametrize("p1, p2, rho, n", [(0.5, 0.45, 0.0, 300), (0.7, 0.7, 0.5, 200),
                                            (0.15, 0.05, 0.3, 400)])
def test_paired_interval_covers_the_true_difference_95_percent_of_the_time(p1, p2, rho, n):
    # correlated paired outcomes with known margins (a latent Gaussian pair): the interval of
    # Newcombe's method 10 must cover p1 - p2 in about 95% of the replicates; a wrong
    # formula (phi's sign, the Wilson limits swapped) falls far outside [0.92, 0.975]
    from scipy.stats import norm

    rng = np.random.default_rng(7)
    reps = 2000
    za, zb = norm.ppf(p1), norm.ppf(p2)
    cover = 0
    for _ in range(reps):
        u = rng.standard_normal(n)
        v = rho * u + np.sqrt(1 - rho * rho) * rng.standard_normal(n)
        a = (u < za).astype(int)
        b = (v < zb).astype(int)
        d, lo, hi = newcombe_paired_difference(*paired_counts(a, b))
        cover += lo <= p1 - p2 <= hi
    assert 0.92 <= cover / reps <= 0.975, cover / reps


def test_paired_counts_drop_undecided_pairs():
    assert paired_counts([1, 1, 0, 0, 2], [1, 0, 1, 0, 1]) == (1, 1, 1, 1)
    d, lo, hi = newcombe_paired_difference(30, 0, 0, 70)
    assert d == 0 and lo < 0 < hi and hi - lo < 0.1  # no discordance: a narrow interval


def test_block_errors_name_the_setting():
    with pytest.raises(ValueError, match="power.reference='nope'"):
        design.block_with_defaults({**TINY, "reference": "nope"})
    with pytest.raises(ValueError, match=r"power.settings.bad: unknown engine settings \['dtt'\]"):
        design.block_with_defaults({**TINY, "settings": {**TINY["settings"], "bad": {"dtt": 1}}})
    with pytest.raises(ValueError, match="deposition_dt=0.5 is out of range"):
        design.block_with_defaults({**TINY, "settings": {**TINY["settings"],
                                                        "bad": {"deposition_dt": 0.5}}})


def test_chunks_cover_each_settings_trials_once_and_caps_follow_each_phase_dt():
    b = design.block_with_defaults(TINY)
    for sid in b["settings"]:
        idx = []
        for s, k, c in design.jobs(b):
            if s == sid and k == 0:
                sp = design.spec_of(b, s, k, c)
                idx += range(sp["trial_start"], sp["trial_start"] + sp["trials"])
        assert idx == list(range(design.trials_of(b, sid)))
    e = design.engine_of(b, "dep_fast")
    assert e.max_discharge_steps == 2000 and e.max_settle_steps == 3000  # 3 s at 1e-3 s
    with pytest.raises(ValueError, match="no chunk 2"):
        design.spec_of(b, "paper", 0, 2)


def test_a_scene_with_its_own_chunk_keeps_the_other_jobs_and_covers_its_trials_once():
    """A scene's ``chunk`` (short jobs at N = 500): more trials there add jobs, and every job
    that was there keeps its spec (an archived job stays valid)."""
    b = design.block_with_defaults(TINY)
    more = design.block_with_defaults(
        {**TINY, "scenes": TINY["scenes"][:2] + [{**TINY["scenes"][2], "trials": 7,
                                                   "chunk": 3}]})
    before = design.jobs(b)
    after = design.jobs(more)
    assert set(before) <= set(after)
    for j in before:
        if j[1] != 2:
            assert design.spec_of(b, *j) == design.spec_of(more, *j)
    for sid in ("paper", "fast"):
        idx = []
        for s, k, c in after:
            if s == sid and k == 2:
                sp = design.spec_of(more, s, k, c)
                assert sp["trials"] <= 3
                idx += range(sp["trial_start"], sp["trial_start"] + sp["trials"])
        assert idx == list(range(design.trials_of(more, sid, 2)))
    # the scene's first chunk of 3 trials is the old job of 3 trials, spec for spec
    assert design.spec_of(b, "paper", 2, 0) == design.spec_of(more, "paper", 2, 0)


@pytest.fixture(scope="module")
def tiny_study():
    b = design.block_with_defaults(TINY)
    with warnings.catch_warnings():  # capped trials at N = 10 are flagged and kept in the data
        warnings.simplefilter("ignore")
        sets = [runner.run_setting(design.spec_of(b, *j), study="power") for j in design.jobs(b)]
    return b, sets, stats.summarize(sets, b)


def test_summary_pairs_on_shared_trials_and_the_reference_matches_itself(tiny_study):
    b, sets, res = tiny_study
    ref = list(res.setting.values).index("ref")
    assert np.all(res["dJ"].values[ref][:2] == 0) and np.all(res["discordant"].values[ref][:2] == 0)
    assert np.isnan(res["J"].values[ref][2])  # not run at the third scene
    fast = list(res.setting.values).index("fast")
    assert np.all(res["n_pairs"].values[fast] <= 4)  # paired on its 4 trials only
    # J recomputed by hand from the job datasets
    o = np.concatenate([ds.outcome.values[0] for ds in sets
                        if ds.attrs["setting"] == "paper" and int(ds.scene.values[0]) == 0])
    assert res["J"].values[list(res.setting.values).index("paper"), 0] == pytest.approx(
        np.mean(o[np.isin(o, (0, 1))] == 1))


def test_a_scene_runs_its_own_settings_trials_n_and_reference(tiny_study):
    b, sets, res = tiny_study
    own = [design.spec_of(b, *j) for j in design.jobs(b) if j[1] == 2]
    assert sorted(sp["setting"]["id"] for sp in own) == ["fast", "paper"]
    assert all(sp["N"] == 14 and sp["trials"] == 3 for sp in own)
    names = list(res.setting.values)
    assert np.isnan(res["J"].values[names.index("dep_fast"), 2])
    assert res.reference.values[2] == "paper" and int(res.N.values[2]) == 14
    # paper is the reference there: its verdict rests on the other two scenes only
    assert list(stats.compared(res, names.index("paper"))) == [True, True, False]
    assert list(stats.compared(res, names.index("fast"))) == [True, True, True]
    with pytest.raises(ValueError, match=r"power.scenes\[0\]: setting 'nope'"):
        design.block_with_defaults({**TINY, "scenes": [{"D_over_d": 2.6, "mu": 0.4,
                                                       "settings": ["nope"]}]})


def test_report_and_figure_from_a_tiny_study(tiny_study, tmp_path):
    b, sets, res = tiny_study
    path = tmp_path / "p.nc"
    res.to_netcdf(path)
    res = xr.load_dataset(path)
    acc = {sid: {"arch_bare_2.5": 1e-6, "arch_loaded_2.5": np.inf, "free_fall": 0.0,
                 "rest_speed": 0.0, "step_impulse_n": 0.1, "step_impulse_t": 0.1,
                 "step_velocity": 1e-3 * (i + 1), "step_sweeps": 10}
           for i, sid in enumerate(b["settings"])}
    text = report.section(res, acc)
    summary = text.split("Columns:")[0]  # the summary table, before the per-scene one
    rows = [ln for ln in summary.splitlines() if ln.startswith("| **") or ln.startswith("| dep")]
    assert rows[0].startswith("| **paper**") and rows[1].startswith("| **fast**")
    head = next(ln for ln in text.splitlines() if ln.startswith("| setting | cost"))
    assert all(r.count("|") == head.count("|") for r in rows)  # every row fills the columns
    assert "never holds below 1.3 mu_c (1 of 4 arches)" in text
    assert "cost (N = 14)" in text and "N=14 (against paper)" in text
    # the recommendation applies its rules: an arch that never holds disqualifies every
    # setting here (each has one in acc), so nothing is shipped
    assert "fails the deterministic checks: an arch threshold off its static balance" in text
    assert "no new preset" in text
    from pipeclog.figures import style
    from pipeclog.studies.speed_accuracy import (
        plot,  # the knob panel needs a knob study: power alone here
    )

    fig = style.plt.figure()
    axes = [fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)]
    figure.plot_panels(res, acc, axes)
    fig.savefig(tmp_path / "f.png")
    fig.savefig("/tmp/tiny_power.png")
    assert plot  # imported: the combined figure's entry point exists


def test_the_report_also_pairs_every_setting_against_paper(tiny_study, tmp_path):
    b, sets, res = tiny_study
    assert design.second_view(b) == "paper"
    assert design.second_view({**b, "reference": "paper"}) is None
    vs = stats.summarize(sets, design.against(b, "paper"))
    names = list(vs.setting.values)
    assert list(vs.reference.values) == ["paper"] * 3
    # the reference against paper is minus paper against the reference, on the same pairs
    np.testing.assert_allclose(vs["dJ"].values[names.index("ref"), :2],
                               -res["dJ"].values[names.index("paper"), :2])
    # the scene whose own reference was paper reads the same from either side
    fast = names.index("fast")
    assert vs["dJ"].values[fast, 2] == res["dJ"].values[fast, 2]
    text = report.against_section(vs, None)
    head = next(ln for ln in text.splitlines() if ln.startswith("| setting"))
    rows = {ln.split("|")[1].strip(): ln for ln in text.splitlines()
            if ln.startswith("| ") and not ln.startswith("| setting")}
    assert set(rows) == {"**fast**", "dep_fast", "ref"}  # paper itself has no row
    assert all(r.count("|") == head.count("|") for r in rows.values())
    assert "N = 10: " in rows["**fast**"] and "N = 14: " in rows["**fast**"]
    assert "N = 14" not in rows["dep_fast"] and rows["dep_fast"].count("| – |") == 1
    # verdicts per N are the study's rules on that N's scenes only
    for a in (fast, names.index("dep_fast")):
        for n, mask in ((10, [True, True, False]), (14, [False, False, True])):
            v = stats.verdict(vs, a, mask)
            if (stats.compared(vs, a) & mask).any():
                assert f"N = {n}: {v}" in rows["**fast**" if a == fast else "dep_fast"]
    assert "### Against the `paper` preset" in report.section(res, None, vs)
    with pytest.raises(ValueError, match="reference 'nope': not one of power.settings"):
        design.against(b, "nope")


def test_labels_placed_do_not_overlap():
    from pipeclog.figures import style

    fig, axes = style.figure(3.4, 2.5)
    ax = axes[0, 0]
    x = np.array([1.0, 1.05, 1.1, 1.15, 2.0])
    y = np.array([0.5, 0.5, 0.51, 0.5, 0.2])
    ax.plot(x, y, "o")
    ax.set_xlim(0.5, 3)
    ax.set_ylim(0, 1)
    bars = [(1.1, 0.3, 0.9), (2.0, 0.05, 0.6)]  # error bars through two of the points
    ax.legend(["points"], loc="upper right")
    style.place_labels(ax, x, y, [f"setting {i}" for i in range(5)], bars=bars)
    r = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(r) for t in ax.texts]
    assert len(boxes) == 5
    assert not any(boxes[i].overlaps(boxes[j]) for i in range(5) for j in range(i + 1, 5))
    # nor a marker (a square of +-2.5 points), an error bar or the legend
    px = fig.dpi / 72
    marks = [ax.transData.transform((a, b)) for a, b in zip(x, y, strict=True)]
    for b in boxes:
        assert not any(b.x0 < cx + 2.5 * px and cx - 2.5 * px < b.x1 and b.y0 < cy + 2.5 * px
                       and cy - 2.5 * px < b.y1 for cx, cy in marks)
        for bx, lo, hi in bars:
            (cx, y0), (_, y1) = ax.transData.transform([(bx, lo), (bx, hi)])
            assert not (b.x0 < cx < b.x1 and b.y0 < y1 and y0 < b.y1)
        assert not b.overlaps(ax.get_legend().get_window_extent(r))


def test_a_dense_cluster_gets_labels_off_each_other_with_leaders():
    """Twenty-five long labels on points packed into a corner (the knob screening's panel):
    the near offsets run out, the farther places (with leader lines) must still keep every
    label off every other, every marker and the axes' edges."""
    from pipeclog.figures import style

    fig, axes = style.figure(6.0, 3.5)
    ax = axes[0, 0]
    rng = np.random.default_rng(3)
    x = 10 ** rng.uniform(-1.0, -0.5, 25)
    y = rng.uniform(0.02, 0.08, 25)
    ax.plot(x, y, "o", ms=4)
    ax.set_xscale("log")
    ax.set_xlim(0.03, 3)
    ax.set_ylim(0, 0.6)
    style.place_labels(ax, x, y, [f"knob_{i}=value{i}" for i in range(25)])
    r = fig.canvas.get_renderer()
    boxes = [style._text_box(t, r) for t in ax.texts]  # the text, not its leader line
    inside = ax.get_window_extent(r)
    assert len(boxes) == 25
    assert not any(boxes[i].overlaps(boxes[j]) for i in range(25) for j in range(i + 1, 25))
    assert all(inside.x0 <= b.x0 and b.x1 <= inside.x1 and inside.y0 <= b.y0
               and b.y1 <= inside.y1 for b in boxes)
    marks = [ax.transData.transform((a, b)) for a, b in zip(x, y, strict=True)]
    h = 2.5 * fig.dpi / 72
    for b in boxes:
        assert not any(b.x0 < cx + h and cx - h < b.x1 and b.y0 < cy + h and cy - h < b.y1
                       for cx, cy in marks)
    assert any(t.arrow_patch is not None for t in ax.texts)  # some sit farther, with a leader


def test_arch_threshold_of_a_converged_setting_is_the_static_balance():
    # the bisection lands on mu_c = 3 sin th / (1 + 3 cos th) (bare) and on the loaded arch's
    # threshold within 1e-4: a wrong friction law or torque moves it by far more
    s = preset("paper", tol=1e-6)
    for x, k in ((2.5, 1.0), (2.8, 5.0)):
        th = np.arccos(0.5 * x - 0.5)
        exact = accuracy.bare_threshold(th) if k == 1 else accuracy.loaded_threshold(th, k)
        assert accuracy.arch_threshold(s, x, k) == pytest.approx(exact, rel=1e-4)


def test_free_fall_is_exact_at_theta_half_and_lags_g_h_t_over_2_at_theta_one():
    assert accuracy.free_fall_error(preset("paper")) < 1e-9
    s = preset("paper", theta=1.0)
    expected = s.g * s.dt * accuracy.FALL_TIME / 2 / accuracy.D_DISK
    assert accuracy.free_fall_error(s) == pytest.approx(expected, rel=1e-6)


def test_disk_on_the_plate_stays_at_rest():
    v, e = accuracy.at_rest(preset("fast"))
    assert v < 1e-12 and e < 1e-20


def test_a_scene_sets_its_trials_and_a_setting_may_cap_them():
    block = design.block_with_defaults({
        "N": 10, "trials": 100, "chunk": 50,
        "scenes": [{"D_over_d": 2.6, "mu": 0.4}, {"D_over_d": 2.5, "mu": 0.4, "trials": 300},
                   {"D_over_d": 2.7, "mu": 0.3, "trials": 60}],
        "reference": "ref",
        "settings": {"ref": {"solver": "nncg"}, "fine": {"preset": "fine", "trials": 80}},
    })
    assert [design.trials_of(block, "ref", k) for k in range(3)] == [100, 300, 60]
    assert [design.trials_of(block, "fine", k) for k in range(3)] == [80, 80, 60]
    ref_jobs = [j for j in design.jobs(block) if j[0] == "ref" and j[1] == 1]
    assert len(ref_jobs) == 6  # a scene may ask for more trials than the block's default
