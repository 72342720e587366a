"""`pipeclog scene` and `pipeclog simulate` from the outside: JSON output, bad input, and the
kernels run as plain Python (NUMBA_DISABLE_JIT=1) giving the same numbers as compiled."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

ARCH_DD = 2.5
THETA = np.arccos(0.5 * ARCH_DD - 0.5)
R = 0.005


def arch_scene(mu):
    D = ARCH_DD * 2 * R
    return {"D": D, "H": 0.1, "mu": mu, "base": True,
            "disks": [[R, R, 2 * R], [D / 2, R + 2 * R * np.sin(THETA), 2 * R], [D - R, R, 2 * R]],
            "tol": 1e-6, "max_steps": 3000}


def pipeclog(*args, env=None):
    return subprocess.run([sys.executable, "-m", "pipeclog.cli", *args], capture_output=True,
                          text=True, env={**os.environ, **(env or {})}, timeout=600)


def test_scene_json_reports_a_held_arch(tmp_path):
    f = tmp_path / "arch.json"
    f.write_text(json.dumps(arch_scene(0.7)))  # bare-arch threshold at D/d = 2.5 is 0.61
    out = pipeclog("scene", str(f), "--json")
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    assert res["outcome"] == "clogged" and res["remaining"] == 3
    assert len(res["positions"]) == 3 and res["max_speed"] < 1e-6
    # the end state: velocities per disk left (m/s, m/s, rad/s) and the contact forces (N/m)
    assert res["disks"] == [0, 1, 2] and len(res["velocities"]) == 3
    assert all(len(v) == 3 and max(abs(v[0]), abs(v[1]), abs(v[2]) * R) < 1e-6
               for v in res["velocities"])
    loaded = [c for c in res["contacts"] if c["f_n"] > 0]
    assert sorted((c["i"], c["j"]) for c in loaded if isinstance(c["j"], int)) == [(0, 1), (1, 2)]
    assert sorted(c["j"] for c in loaded if isinstance(c["j"], str)) == ["left wall",
                                                                         "right wall"]
    G = 7800 * np.pi * R**2 * 9.81  # N/m: the weight of one disk per metre of thickness
    # the walls carry the whole weight: the vertical part of f_n n + f_t t, t = (n_y, -n_x)
    assert sum(c["f_n"] * c["normal"][1] - c["f_t"] * c["normal"][0] for c in loaded
               if isinstance(c["j"], str)) == pytest.approx(3 * G, rel=1e-3)
    for c in loaded:
        assert set(c) == {"i", "j", "normal", "f_n", "f_t"}
        assert abs(c["f_t"]) == pytest.approx(1.5 * G, rel=1e-3)  # the arch's statics


def test_scene_runs_a_shipped_scene_by_name_and_lists_them():
    out = pipeclog("scene", "arch_holds", "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["outcome"] == "clogged"
    listing = pipeclog("scene", "--list")
    assert listing.returncode == 0
    for name in ("arch_holds", "arch_collapses", "pair_d2", "pair_d2_capped"):
        assert f"\n{name}\n" in "\n" + listing.stdout
    text = pipeclog("scene", "pair_d2")
    assert text.returncode == 0 and text.stdout.startswith("flowed: 0 disks left")
    none = pipeclog("scene", "no_such_scene")
    assert none.returncode == 2 and "arch_holds" in none.stderr


@pytest.mark.parametrize("mu", [0.5, 0.7])
def test_kernels_as_plain_python_match_compiled(tmp_path, mu):
    f = tmp_path / "arch.json"
    f.write_text(json.dumps(arch_scene(mu)))
    jit = json.loads(pipeclog("scene", str(f), "--json").stdout)
    py = pipeclog("scene", str(f), "--json", env={"NUMBA_DISABLE_JIT": "1"})
    assert py.returncode == 0, py.stderr
    assert json.loads(py.stdout) == jit


@pytest.mark.parametrize(
    "change, message",
    [
        ({"D": -1}, "'D'"),
        ({"mu": -0.1}, "'mu'"),
        ({"disks": [[0.001, 0.05, 0.01]]}, "outside the walls"),
        ({"disks": [[0.012, 0.05, 0.01], [0.015, 0.05, 0.01]]}, "overlap"),
        ({"base": "yes"}, "'base'"),
        ({"colour": 1}, "unknown scene key"),
        ({"deposition_dt": 0.5}, "'deposition_dt'=0.5 is out of range: allowed (0, 0.01] s"),
    ],
)
def test_scene_bad_input_names_the_key(tmp_path, change, message):
    f = tmp_path / "bad.json"
    f.write_text(json.dumps({**arch_scene(0.4), **change}))
    out = pipeclog("scene", str(f), "--json")
    assert out.returncode == 2
    assert message in out.stderr
    assert out.stdout == ""


@pytest.mark.parametrize(
    "change, message",
    [
        # below the open end (no plate): a disk's bottom must be at y >= 0
        ({"base": False, "disks": [[0.0125, 0.003, 0.01]]},
         "disks[0] at y = 0.003 m (diameter 0.01 m) reaches below the open end of the pipe at "
         "y = 0: allowed 0.005 <= y <= 0.095 m"),
        ({"base": {"y": 0.02}, "disks": [[0.0125, 0.021, 0.01]]},
         "disks[0] at y = 0.021 m (diameter 0.01 m) reaches below the base plate at y = 0.02 m: "
         "allowed 0.025 <= y <= 0.095 m"),
        ({"disks": [[0.0125, 0.05, 0.01], [0.0125, 0.0975, 0.01]]},
         "disks[1] at y = 0.0975 m (diameter 0.01 m) reaches above the top of the walls: "
         "allowed y <= 0.095 m"),
        ({"disks": [[0.0125, 0.05, 0.01], [0.0226, 0.05, 0.006]]},
         "disks[1] at x = 0.0226 m (diameter 0.006 m) lies outside the walls: allowed "
         "0.003 <= x <= 0.022 m"),
        ({"disks": [[0.006, 0.05, 0.01], [0.0125, 0.05, 0.01]]},
         "disks[0] and disks[1] overlap by 0.0035 m: their centres are 0.0065 m apart, "
         "allowed >= 0.01 m"),
        # no float noise: 0.1 + 0.2 is shown as 0.3
        ({"D": 0.1 + 0.2, "disks": [[0.1 + 0.2, 0.05, 0.01]]},
         "allowed 0.005 <= x <= 0.295 m"),
        ({"mu": -(0.1 + 0.2)}, "'mu'=-0.3 is out of range"),
    ],
)
def test_scene_refuses_impossible_placements_naming_disk_and_range(tmp_path, change, message):
    from pipeclog.model.scene import SceneError, load_scene

    with pytest.raises(SceneError) as e:
        load_scene({**arch_scene(0.7), **change})
    assert message in str(e.value)
    assert "0000000" not in str(e.value) and "9999999" not in str(e.value)


def test_scene_touching_within_the_tolerance_is_accepted():
    from pipeclog.model.scene import OVERLAP_TOL, load_scene

    sc = arch_scene(0.7)
    eps = 0.5 * OVERLAP_TOL
    sc["disks"] = [[R - eps, R - eps, 2 * R], [3 * R - 2 * eps, R, 2 * R]]
    assert load_scene(sc)["disks"].shape == (2, 4)


def test_scene_missing_or_malformed_file(tmp_path):
    assert "does not exist" in pipeclog("scene", str(tmp_path / "none.json")).stderr
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    out = pipeclog("scene", str(bad))
    assert out.returncode == 2 and "not valid JSON" in out.stderr


def test_simulate_json_counts_and_interval():
    out = pipeclog("simulate", "--D-over-d", "2.7", "--mu", "0.4", "--N", "12", "--trials", "6",
                   "--json", "--threads", "1")
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    assert res["trials"] == 6 == res["clogged"] + res["flowed"] + res["undecided"]
    assert res["ci_low"] <= res["J"] <= res["ci_high"]
    assert res["settings"]["dt"] == 5e-4


@pytest.mark.parametrize(
    "args, message",
    [
        (["--D-over-d", "1.0"], "--D-over-d=1.0"),
        (["--mu", "-1"], "mu"),
        (["--N", "0"], "N"),
        (["--trials", "0"], "--trials"),
        (["--dt", "0"], "dt"),
        (["--tol", "-1"], "tol"),
    ],
)
def test_simulate_bad_option_names_it(args, message):
    base = {"--D-over-d": "2.6", "--mu": "0.4", "--N": "10", "--trials": "2"}
    for k, v in zip(args[::2], args[1::2], strict=True):
        base[k] = v
    out = pipeclog("simulate", *[x for kv in base.items() for x in kv])
    assert out.returncode == 2
    assert message in out.stderr


def test_a_scene_pays_only_for_the_phases_it_has():
    # no plate, no deposition: its settings change no number of the run; with a plate, a
    # deposition at its own (coarser) time step settles in fewer steps and the arch holds
    from pipeclog.model.scene import run_scene

    free = {**arch_scene(0.7), "base": False, "max_steps": 200}
    a = run_scene(free)
    b = run_scene({**free, "deposition_dt": 1e-3, "deposition_tol": 1e-2})
    assert json.dumps(a, sort_keys=True, default=str) == json.dumps(b, sort_keys=True,
                                                                    default=str)
    plated = {**arch_scene(0.7), "max_steps": 3000}
    plated["disks"] = [[x, y + 0.002, dd] for x, y, dd in plated["disks"]]  # 2 mm to fall
    fine = run_scene({**plated, "dt": 1e-4})
    cheap = run_scene({**plated, "dt": 1e-4, "deposition_dt": 1e-3})
    assert fine["outcome"] == cheap["outcome"] == "clogged"
    assert cheap["stats"]["settle_steps"] < fine["stats"]["settle_steps"]
