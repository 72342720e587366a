"""Kernels compiled once before the jobs fan out (pipeclog.pipeline.warm), and the message
a cold cache gives (pipeclog._numba)."""

from __future__ import annotations

import io

from pipeclog import _numba
from pipeclog.pipeline import warm


def test_one_kind_per_distinct_simulation():
    config = {"sweeps": {
        "a": {"observables": ["core"]},
        "b": {"observables": ["core"]},
        "c": {"observables": ["core", "arch"]},
        "d": {"observables": ["core"], "dispersity": 0.1},
        "e": {"observables": ["core"], "model": "soft"},
    }}
    kinds = warm.kinds(config)
    assert len(kinds) == 4
    assert kinds[0] == {"model": "rigid", "sizes": {}, "observables": ["core"]}
    assert {"model": "soft", "sizes": {}, "observables": ["core"]} in kinds
    assert kinds[2]["sizes"] == {"dispersity": 0.1, "size_distribution": "uniform"}


def test_a_cold_cache_says_it_compiles(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    monkeypatch.setattr(_numba.numba.config, "CACHE_DIR", str(tmp_path / "cache"))
    out = io.StringIO()
    assert _numba.cache_is_cold() and _numba.say_if_compiling(out)
    assert "compiling the engine's kernels" in out.getvalue()
    # once a kernel is cached, nothing is said
    (tmp_path / "cache" / "k").mkdir(parents=True)
    (tmp_path / "cache" / "k" / "f.nbi").write_bytes(b"")
    out = io.StringIO()
    assert not _numba.cache_is_cold() and not _numba.say_if_compiling(out)
    assert out.getvalue() == ""
