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
        ({"disks": [[0.001, 0.05, 0.01]]}, "outside the pipe"),
        ({"disks": [[0.012, 0.05, 0.01], [0.015, 0.05, 0.01]]}, "overlap"),
        ({"base": "yes"}, "'base'"),
        ({"colour": 1}, "unknown scene key"),
    ],
)
def test_scene_bad_input_names_the_key(tmp_path, change, message):
    f = tmp_path / "bad.json"
    f.write_text(json.dumps({**arch_scene(0.4), **change}))
    out = pipeclog("scene", str(f), "--json")
    assert out.returncode == 2
    assert message in out.stderr
    assert out.stdout == ""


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
        (["--D-over-d", "1.0"], "D_over_d"),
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
