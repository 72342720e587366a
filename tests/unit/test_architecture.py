"""The house as docs/architecture.md draws it: every module on the map and every module of the
map in the package; imports only from the module's own layer or the layers below it; the
engine importing nothing of the package but its numba helper."""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "src" / "pipeclog"
MAP = ROOT / "docs" / "architecture.md"
# the layers from the ground up: a module may import its own layer's modules and lower ones
LAYERS = ["_numba", "_version", "engine", "stats", "data", "model", "pipeline", "checks",
          "figures", "studies", "cli"]


def modules():
    """{path relative to src/pipeclog: module name} of every module but the package faces."""
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(PKG)
        if p.name in ("__init__.py", "__main__.py"):
            continue
        out[rel.as_posix()] = "pipeclog." + ".".join(rel.with_suffix("").parts)
    return out


def layer_of(module: str) -> int:
    return LAYERS.index(module.split(".")[1])


def imports(path: Path, module: str):
    """Every pipeclog module a file imports, at any level (function-level imports too)."""
    pkg = module.split(".")[:-1] if path.name != "__init__.py" else module.split(".")
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("pipeclog."))
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(pkg[: len(pkg) - node.level + 1] + ([base] if base else []))
            if base.startswith("pipeclog.") or base == "pipeclog":
                for a in node.names:
                    full = f"{base}.{a.name}"
                    sub = PKG.parent / Path(*full.split("."))
                    yield full if sub.with_suffix(".py").exists() or sub.is_dir() else base


def test_the_map_names_every_module_and_only_modules_that_exist():
    text = MAP.read_text()
    named = set(re.findall(r"`([\w/]+\.py)`", text))
    have = set(modules())
    assert sorted(have - named) == [], "modules missing from docs/architecture.md"
    package_paths = {n for n in named if not n.startswith("tests/")
                     and not n.endswith(("__init__.py", "__main__.py"))}
    assert sorted(package_paths - have) == [], "the map names modules that do not exist"


@pytest.mark.parametrize("rel,module", sorted(modules().items()))
def test_imports_run_only_down_the_layers(rel, module):
    path = PKG / rel
    own = layer_of(module)
    for target in imports(path, module):
        if target == "pipeclog":
            continue
        assert layer_of(target) <= own, f"{module} imports {target}, a layer above it"
        if module.startswith("pipeclog.engine."):
            assert target.startswith(("pipeclog.engine", "pipeclog._numba")), \
                f"the engine imports {target}"
