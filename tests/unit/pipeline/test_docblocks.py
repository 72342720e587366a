"""The docs' generated numbers: every committed doc's blocks are what the committed outputs
give, and a planted stale number, in a doc or in an output, is caught."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from pipeclog.pipeline import docblocks, timings

ROOT = Path(__file__).resolve().parents[3]

TIME_V = """\tCommand being timed: "sleep 1"
\tUser time (seconds): 410.94
\tSystem time (seconds): 30.72
\tElapsed (wall clock) time (h:mm:ss or m:ss): 4:53.31
\tMaximum resident set size (kbytes): 542172
\tExit status: 0
"""


def test_committed_docs_are_up_to_date():
    stale = docblocks.update(ROOT, check=True)
    assert stale == [], ("generated blocks differ from the committed outputs; run "
                         f"`pipeclog docs`: {stale}")


def test_the_docs_quote_generated_numbers():
    """The README and the reproduction page carry the verdicts and times as blocks."""
    readme = (ROOT / "README.md").read_text()
    for spec in ("verdict-counts", "timing main_command", "campaign-total"):
        assert f"<!-- generated: {spec} -->" in readme, spec
    assert "<!-- generated: verdicts -->" in (ROOT / "docs" / "reproduction.md").read_text()


def _copy(tmp_path) -> Path:
    root = tmp_path / "root"
    for rel in ("README.md", "BENCHMARKS.md", "docs", "paper_checks/report.json",
                "paper_checks/memory.json", "paper_checks/filling.json",
                "paper_checks/spheres.json",
                "paper_checks/timings", "paper_checks/campaign"):
        src, dst = ROOT / rel, root / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.npz"))
        else:
            shutil.copy(src, dst)
    return root


def test_a_planted_stale_number_in_a_doc_is_caught(tmp_path):
    root = _copy(tmp_path)
    readme = root / "README.md"
    text = readme.read_text()
    marker = "<!-- generated: verdict-counts -->"
    i = text.index(marker) + len(marker)
    planted = text[:i] + text[i:].replace("pass", "pass (28)", 1)
    readme.write_text(planted)
    assert docblocks.update(root, check=True) == ["README.md: verdict-counts"]
    assert readme.read_text() == planted  # check writes nothing
    assert docblocks.update(root) == ["README.md: verdict-counts"]
    assert readme.read_text() == text
    assert docblocks.update(root, check=True) == []


def test_a_changed_output_makes_the_doc_stale(tmp_path):
    root = _copy(tmp_path)
    report = root / "paper_checks" / "report.json"
    r = json.loads(report.read_text())
    r["claims"]["transition_mu04"]["measured"] += 0.01
    report.write_text(json.dumps(r))
    stale = docblocks.update(root, check=True)
    assert "docs/reproduction.md: verdicts" in stale


def test_a_timing_not_measured_yet_says_so(tmp_path):
    assert docblocks.render("timing nope", tmp_path) == (
        "(not measured yet: no paper_checks/timings/nope.json)")


def test_bad_blocks_are_named(tmp_path):
    doc = tmp_path / "README.md"
    doc.write_text("<!-- generated: nope -->x<!-- end generated -->\n")
    with pytest.raises(docblocks.DocError, match="unknown generated block 'nope'"):
        docblocks.update(tmp_path, check=True)
    doc.write_text("<!-- generated: verdicts -->\nno end\n")
    with pytest.raises(docblocks.DocError, match="without its"):
        docblocks.update(tmp_path, check=True)


def test_time_v_report_parsed_and_recorded(tmp_path):
    f = tmp_path / "t.txt"
    f.write_text("snakemake output\n" + TIME_V)
    path = timings.record("main", f, "cmd", "what", "abc", folder=tmp_path / "timings")
    rec = json.loads(path.read_text())
    assert rec["wall_s"] == pytest.approx(293.31) and rec["user_s"] == 410.94
    assert rec["max_rss_kb"] == 542172 and rec["commit"] == "abc"
    assert timings.minutes(rec["wall_s"]) == "4 min 53 s"
    assert timings.minutes(3725) == "1 h 02 min" and timings.minutes(52.4) == "52 s"
    assert timings.parse_time_v(TIME_V.replace("4:53.31", "1:02:03.5"))["wall_s"] == 3723.5


def test_a_failed_or_foreign_report_is_refused(tmp_path):
    f = tmp_path / "t.txt"
    f.write_text(TIME_V.replace("Exit status: 0", "Exit status: 1"))
    with pytest.raises(ValueError, match="exited with status 1"):
        timings.record("main", f, "cmd", "what", "abc", folder=tmp_path)
    f.write_text("real 0m1.0s\n")
    with pytest.raises(ValueError, match="not a GNU time -v report"):
        timings.record("main", f, "cmd", "what", "abc", folder=tmp_path)
    assert not list(tmp_path.glob("*.json"))


def test_a_block_that_cannot_be_filled_writes_nothing(tmp_path):
    root = _copy(tmp_path)
    (root / "docs" / "zz.md").write_text("<!-- generated: claim nope -->x<!-- end generated -->\n")
    readme = root / "README.md"
    text = readme.read_text()
    readme.write_text(text.replace("<!-- generated: verdict-counts -->",
                                   "<!-- generated: verdict-counts -->stale", 1))
    before = readme.read_text()
    with pytest.raises(docblocks.DocError, match="no such claim"):
        docblocks.update(root)
    assert readme.read_text() == before
