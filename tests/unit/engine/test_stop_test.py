"""The engine setting ``stop_test`` (settings.py): LMGC90's QuadDV alone by default, its whole
'Quad' test on request; a default left out of as_dict, so settings hashes recorded before the
key existed stay."""

import pytest

from pipeclog.engine.nlgs import STOP_QUAD, STOP_QUAD_DV
from pipeclog.model.settings import PRESETS, EngineSettings
from pipeclog.pipeline.grid import settings_hash


def test_default_is_quad_dv_and_kept_out_of_as_dict():
    s = EngineSettings()
    assert s.stop_test == "quad_dv"
    assert s.kernel(0.026, 1.0, 0.4, 0.4).stop_test == STOP_QUAD_DV
    assert "stop_test" not in s.as_dict()
    assert EngineSettings(**s.as_dict()) == s
    for p in PRESETS.values():
        assert "stop_test" not in p.as_dict()


def test_quad_is_recorded_and_reaches_the_kernel():
    s = EngineSettings(stop_test="quad")
    assert s.kernel(0.026, 1.0, 0.4, 0.4).stop_test == STOP_QUAD
    assert s.as_dict()["stop_test"] == "quad"
    assert EngineSettings(**s.as_dict()) == s
    sweep = {"accuracy": "paper"}
    assert settings_hash({**sweep, "stop_test": "quad"}, 1) != settings_hash(sweep, 1)
    assert settings_hash({**sweep, "stop_test": "quad_dv"}, 1) == settings_hash(sweep, 1)


def test_unknown_stop_test_is_refused():
    with pytest.raises(ValueError, match="stop_test"):
        EngineSettings(stop_test="maxm")
