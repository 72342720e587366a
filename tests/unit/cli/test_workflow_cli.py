"""The rules' command-line entries: bad options exit 2 naming the option, before any trial
runs and without an output file; help texts name SI units; aggregate names a bad file."""

from __future__ import annotations

import re

import pytest

from pipeclog.cli import commands
from pipeclog.data import io
from pipeclog.pipeline.grid import settings_hash

GOOD = ["--d", "0.01", "--D-over-d", "2.5", "--mu", "0.4", "--N", "6", "--trials", "0:2"]


def with_option(option, value):
    args = list(GOOD)
    if option in args:
        args[args.index(option) + 1] = value
    else:
        args += [option, value]
    return args


BAD = [
    ("--D-over-d", "1.0", r"--D-over-d='1.0' is out of range: allowed \(1.0, 100.0\]"),
    ("--D-over-d", "wide", r"--D-over-d='wide': must be a number"),
    ("--mu", "-0.1", r"--mu='-0.1' is out of range: allowed \[0.0"),
    ("--N", "0", r"--N='0' is out of range"),
    ("--N", "2.5", r"--N='2.5': must be an integer"),
    ("--d", "0", r"--d='0' is out of range"),
    ("--trials", "3:1", r"--trials='3:1': need 0 <= START < STOP"),
    ("--trials", "0", r"--trials='0': need 0 <= START < STOP"),
    ("--engine", '{"dt": 0}', r"engine setting dt=0 is out of range"),
    ("--engine", '{"tol": -1}', r"engine setting tol=-1 is out of range"),
    ("--engine", '{"dtt": 1}', r"--engine: unknown settings \['dtt'\]"),
    ("--engine", "dt=1", r"is not JSON"),
    ("--accuracy", "best", r"invalid choice: 'best'"),
    ("--settings-hash", "0000000000", r"--settings-hash=0000000000: these options hash to"),
]


@pytest.mark.parametrize("option,value,message", BAD, ids=[f"{o}={v}" for o, v, _ in BAD])
def test_bad_option(tmp_path, capsys, option, value, message):
    out = tmp_path / "chunk.nc"
    with pytest.raises(SystemExit) as exit_:
        commands.main(["simulate-chunk", *with_option(option, value), "--output", str(out)])
    assert exit_.value.code == 2
    assert re.search(message, capsys.readouterr().err)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_help_names_units(capsys):
    with pytest.raises(SystemExit):
        commands.main(["simulate-chunk", "--help"])
    text = capsys.readouterr().out
    assert "in m" in text and "dimensionless" in text and "dt (s)" in text
    with pytest.raises(SystemExit):
        commands.main(["aggregate", "--help"])
    assert "d in m" in capsys.readouterr().out


def test_simulate_then_aggregate(tmp_path, capsys):
    h = settings_hash({"accuracy": "fast", "observables": ["core"]}, 20250101)
    chunk = tmp_path / "c.nc"
    args = [*GOOD, "--accuracy", "fast", "--settings-hash", h, "--output", str(chunk)]
    assert commands.main(["simulate-chunk", *args]) == 0
    ds = io.open_dataset(chunk, kind="chunk")
    assert ds.attrs["settings_hash"] == h and "simulate-chunk" in ds.attrs["command"]
    sweep, table = tmp_path / "s.nc", tmp_path / "s.tsv"
    rc = commands.main(
        [
            "aggregate",
            "--sweep",
            "t",
            "--sweep-config",
            '{"trials": 2}',
            "--output",
            str(sweep),
            "--table",
            str(table),
            str(chunk),
        ]
    )
    assert rc == 0 and table.read_text().startswith("D_over_d\tmu\tN")
    assert io.open_dataset(sweep, kind="sweep").attrs["sweep"] == "t"
    assert commands.main(["provenance", str(sweep)]) == 0
    assert "to regenerate" in capsys.readouterr().out


def test_aggregate_truncated_chunk(tmp_path, capsys):
    bad = tmp_path / "bad_chunk.nc"
    bad.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00" * 64)
    out = tmp_path / "sweep.nc"
    assert commands.main(["aggregate", "--output", str(out), str(bad)]) == 1
    assert "bad_chunk.nc: cannot be read as netCDF" in capsys.readouterr().err
    assert not out.exists()


def test_unknown_subcommand(capsys):
    assert commands.main(["simulate-chunks"]) == 2
    assert "simulate-chunk" in capsys.readouterr().err
