"""Does this run reproduce the committed showcase? Each output a config publishes, compared
with the showcase's copy (``figures/``, ``paper_checks/``) byte for byte.

A text file (``.md``, ``.json``, ``.tsv``) that differs only where it names a commit or a
config file (a report names the commit its datasets were made at, which moves with every
commit, and the config files of its run) counts as the same, and is reported as such: the
commit and config names are masked, every other character is compared. A binary file (a
figure) must be identical. The comparison never fails the run: an engine of your own may
well make other numbers. It writes ``results/<name>/paper_checks/showcase_check.md``.
"""

from __future__ import annotations

import re
from pathlib import Path

from pipeclog.pipeline.publish import sha256

TEXT = (".md", ".json", ".tsv", ".txt")
# a commit (40 hex digits, or 7 or more after "git "), a -dirty mark, a config file's path
_MASKS = (
    (re.compile(r"\bgit [0-9a-f]{7,40}(-dirty)?\b"), "git <commit>"),
    (re.compile(r"(?<![0-9a-f])[0-9a-f]{40}(-dirty)?(?![0-9a-f])"), "<commit>"),
    (re.compile(r"\bconfig/[A-Za-z0-9_./-]+\.yaml\b"), "<config>"),
    (re.compile(r"(?<![A-Za-z0-9_./-])[A-Za-z0-9_.-]+\.yaml(?=[`'\"])"), "<config>"),
)


def masked(text: str) -> str:
    """The text with every commit and config path replaced by a placeholder."""
    for pattern, placeholder in _MASKS:
        text = pattern.sub(placeholder, text)
    return text


def compare(pairs) -> list[tuple[str, str, str]]:
    """``(run output, showcase copy, verdict)`` for each pair; verdict ``identical``, ``same
    but for commits and configs``, ``differs`` or ``not in the showcase``."""
    out = []
    for src, dest in pairs:
        src, dest = Path(src), Path(dest)
        if not dest.is_file():
            verdict = "not in the showcase"
        elif sha256(src) == sha256(dest):
            verdict = "identical"
        elif src.suffix in TEXT and masked(src.read_text()) == masked(dest.read_text()):
            verdict = "same but for commits and configs"
        else:
            verdict = "differs"
        out.append((str(src), str(dest), verdict))
    return out


def summary(result) -> str:
    same = sum(v != "differs" and v != "not in the showcase" for _, _, v in result)
    masked_n = sum(v == "same but for commits and configs" for _, _, v in result)
    return (f"{same} of {len(result)} files as the committed showcase has them"
            + (f" ({masked_n} but for the lines naming a commit or a config)" if masked_n else "")
            + ("" if same == len(result) else
               f"; {len(result) - same} differ: "
               + ", ".join(Path(d).as_posix() for _, d, v in result
                           if v in ("differs", "not in the showcase"))))


def report_text(result, name: str) -> str:
    lines = [
        "# This run against the committed showcase",
        "",
        f"Each output of the run `{name}` that `snakemake publish` would copy, compared with "
        "the committed copy (pipeclog.pipeline.showcase: text files with their commits and "
        "config paths masked, figures byte for byte).",
        "",
        f"Summary: {summary(result)}.",
        "",
        "| run output | showcase | verdict |",
        "|---|---|---|",
        *(f"| `{s}` | `{d}` | {v} |" for s, d, v in result),
        "",
    ]
    return "\n".join(lines)
