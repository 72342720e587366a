"""The numba cache folder is named by the engine's source (pipeclog._numba.source_hash): an
edit of any kernel file, in engine/ or in a subfolder of it, a new or renamed file, or an edit
of the flags module gives a new folder, so a stale compiled kernel is never loaded.

Each case runs on a copy of the package in a temporary folder, in a fresh interpreter with
PYTHONPATH at the copy and NUMBA_CACHE_DIR unset, and reads the folder numba was pointed at."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pipeclog
from pipeclog._numba import source_hash

PACKAGE = Path(pipeclog.__file__).parent
PRINT_CACHE_DIR = "import pipeclog._numba, numba; print(numba.config.CACHE_DIR)"


def cache_dir(src: Path, root: Path) -> str:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(src), PIPECLOG_CACHE_DIR=str(root))
    r = subprocess.run([sys.executable, "-c", PRINT_CACHE_DIR], env=env, capture_output=True,
                       text=True, check=True)
    return r.stdout.strip()


def test_every_engine_file_and_the_flags_name_the_cache(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(PACKAGE, src / "pipeclog", ignore=shutil.ignore_patterns("__pycache__"))
    engine = src / "pipeclog" / "engine"
    root = tmp_path / "cache"
    seen = [cache_dir(src, root)]
    assert Path(seen[0]).parent == root
    assert Path(seen[0]).name == f"numba-{source_hash(engine, src / 'pipeclog' / '_numba.py')}"
    assert seen[0] == cache_dir(src, root)  # the same source, the same folder

    def edited(path: Path, text: str):
        path.parent.mkdir(exist_ok=True)
        path.write_text((path.read_text() if path.exists() else "") + text)
        key = cache_dir(src, root)
        assert key not in seen, path
        seen.append(key)

    kernel = sorted(engine.glob("*.py"))[-1]
    edited(kernel, "\n# an edit of a kernel file\n")
    edited(engine / "sub" / "x.py", "X = 1\n")  # a new file in a subfolder
    edited(engine / "sub" / "x.py", "X = 2\n")  # and an edit of it
    (engine / "sub" / "x.py").rename(engine / "sub" / "y.py")  # the same text, renamed
    key = cache_dir(src, root)
    assert key not in seen
    seen.append(key)
    edited(src / "pipeclog" / "_numba.py", "\n# an edit of the flags module\n")
    # outside the engine, an edit names no new folder
    settings = src / "pipeclog" / "model" / "settings.py"
    settings.write_text(settings.read_text() + "\n# an edit outside the engine\n")
    assert cache_dir(src, root) == seen[-1]
