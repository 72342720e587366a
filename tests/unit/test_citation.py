"""CITATION.cff (Citation File Format 1.2.0) and LICENSE: parseable, complete, and in step
with pyproject.toml and the package."""

import re
import tomllib
from pathlib import Path

import yaml

import pipeclog

ROOT = Path(__file__).resolve().parents[2]
PAPER_TITLE = "Clogging-flowing transition of granular media in a two-dimensional vertical pipe"
# the paper's authors as its LaTeX source lists them (family name, initials)
PAPER_AUTHORS = [("Zhou", "Y."), ("Li", "M."), ("Guan", "Y."), ("Wang", "Y."), ("Liu", "Y."),
                 ("Zou", "Z.")]


def cff():
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


def pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_citation_cff_has_the_required_keys_of_cff_1_2_0():
    c = cff()
    for key in ("cff-version", "message", "title", "authors"):  # required by the schema
        assert c.get(key), key
    assert c["cff-version"] == "1.2.0"
    assert c["type"] == "software"
    for a in c["authors"]:  # a person (family-names) or an entity (name)
        assert isinstance(a, dict) and (a.get("family-names") or a.get("name"))


def test_citation_cff_matches_the_package():
    c = cff()
    assert c["version"] == pipeclog.__version__ == pyproject()["version"]
    assert c["license"] == pyproject()["license"] == "MIT"
    assert "pipeclog" in c["title"]


def test_citation_cff_cites_the_paper_as_its_source_gives_it():
    pc = cff()["preferred-citation"]
    assert pc["type"] == "article" and pc["title"] == PAPER_TITLE
    assert [(a["family-names"], a["given-names"]) for a in pc["authors"]] == PAPER_AUTHORS
    # the source gives no venue, volume or year: the file claims none
    assert not {"journal", "year", "volume", "doi", "pages"} & set(pc)
    assert PAPER_TITLE in " ".join(pipeclog.__doc__.split())


def test_license_is_mit_with_the_copyright_line():
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License\n")
    assert "Copyright (c) 2026 the pipeclog developers" in text
    assert re.search(r"THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND", text)
