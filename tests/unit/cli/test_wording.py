"""The command line's wording: every command's help reads as printed (no doubled percent
signs, its own program name), errors name the option with its allowed range in words, and
counts agree with their nouns."""

from __future__ import annotations

import pytest

from pipeclog.cli import commands
from pipeclog.model.protocol import MAX_N, PipePoint

ALL = sorted(set(commands.COMMANDS) | set(commands.ELSEWHERE))


def _help(name, capsys):
    with pytest.raises(SystemExit) as exit_:
        commands.main([name, "--help"])
    assert exit_.value.code == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("name", ALL)
def test_help_reads_as_printed(name, capsys):
    text = _help(name, capsys)
    assert "%%" not in text
    assert text.startswith(f"usage: pipeclog {name}"), text.splitlines()[0]
    assert "python -m" not in text.splitlines()[0]


def test_wilson_percent_printed_once(capsys):
    assert "Wilson 95% interval" in _help("simulate", capsys)
    assert "Wilson 95% interval" in _help("aggregate", capsys)


def test_top_level_help_describes_every_command(capsys):
    assert commands.main(["--help"]) == 0
    out = capsys.readouterr().out
    description = out.split("commands:")[0]
    for name in ALL:
        assert name in description, name


def test_dimensionless_range_in_words(capsys):
    with pytest.raises(SystemExit):
        commands.main(["simulate", "--D-over-d", "0.8", "--mu", "0.4", "--N", "3"])
    err = capsys.readouterr().err
    assert "allowed (1.0, 100.0] (dimensionless)" in err
    assert "] 1" not in err


@pytest.mark.parametrize("N", [0, MAX_N + 1, 10**8])
def test_N_bounded_as_the_schema_bounds_it(N, capsys):
    with pytest.raises(ValueError, match=f"N={N}: must be an integer, allowed 1 to 1,000,000"):
        PipePoint(0.01, 2.5, 0.4, N)
    with pytest.raises(SystemExit) as exit_:
        commands.main(["simulate", "--D-over-d", "2.5", "--mu", "0.4", "--N", str(N),
                       "--trials", "1"])
    assert exit_.value.code == 2
    assert "--N" in capsys.readouterr().err


def test_schema_bound_is_the_engine_bound():
    import yaml

    from pipeclog.pipeline.configs import SCHEMA

    schema = yaml.safe_load(open(SCHEMA))
    n = schema["$defs"]["sweep"]["properties"]["N"]
    assert n["items"]["maximum"] == MAX_N
