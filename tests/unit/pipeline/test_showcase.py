"""A run against the committed showcase (pipeclog.pipeline.showcase): identical files, text
that differs only where it names a commit or a config, and real differences."""

from __future__ import annotations

from pipeclog.pipeline import showcase

C1 = "d67025a94a4f7c58ecc5dbfec8fceb2555a72427"
C2 = "c7b88c7c0ffee00000000000000000000000abcd"


def _pair(tmp_path, name, a, b):
    src, dest = tmp_path / "run" / name, tmp_path / "show" / name
    for p, text in ((src, a), (dest, b)):
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(text) if isinstance(text, bytes) else p.write_text(text)
    return src, dest


def test_verdicts(tmp_path):
    same = _pair(tmp_path, "fig.png", b"\x89PNG same", b"\x89PNG same")
    report = _pair(tmp_path, "report.md",
                   f"source: `pipeclog 0.1.0 (git {C2})` of `config/config.yaml`\nJ = 0.51\n",
                   f"source: `pipeclog 0.1.0 (git {C1})` of `config/paper.yaml`\nJ = 0.51\n")
    moved = _pair(tmp_path, "report.json", f'{{"git": "{C2}", "J": 0.52}}',
                  f'{{"git": "{C1}", "J": 0.51}}')
    figure = _pair(tmp_path, "fig2a.png", b"\x89PNG a", b"\x89PNG b")
    missing = (tmp_path / "run" / "fig.png", tmp_path / "show" / "absent.png")
    verdicts = [v for _, _, v in showcase.compare([same, report, moved, figure, missing])]
    assert verdicts == ["identical", "same but for commits and configs", "differs", "differs",
                        "not in the showcase"]


def test_a_config_hash_is_not_masked():
    # 64 hex digits (a settings or config hash) are numbers the run must reproduce
    h = "5ca7ae5e10eb874fdea0cf5e63e2033a98bf5b9a9cc3431b737cf508d87e29f9"
    assert h in showcase.masked(f"config_hash: `{h}`")
    assert C1 not in showcase.masked(f"commit `{C1}`")


def test_summary_names_what_differs(tmp_path):
    a = _pair(tmp_path, "x.md", "one", "one")
    b = _pair(tmp_path, "y.png", b"1", b"2")
    text = showcase.summary(showcase.compare([a, b]))
    assert text.startswith("1 of 2 files as the committed showcase has them")
    assert "1 differ" in text and "y.png" in text
