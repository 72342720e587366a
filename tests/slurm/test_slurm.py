"""The workflow on a real single-node SLURM (.ci/slurm_test.sh): the ci grid through
`snakemake --profile profiles/slurm`, every job checked in SLURM's job-completion log, the
sweep datasets compared value for value with a local run.

Opt-in: it needs root (apt-get install slurm-wlm munge, daemons), claims
/etc/slurm/slurm.conf for its duration and takes ~5 minutes on 2 cores. Run it with

    PIPECLOG_SLURM_TEST=1 python -m pytest tests/slurm -q -s
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / ".ci" / "slurm_test.sh"
ENV = "PIPECLOG_SLURM_TEST"

pytestmark = pytest.mark.skipif(
    os.environ.get(ENV, "") in ("", "0"),
    reason=f"the real-SLURM test is opt-in: set {ENV}=1 (needs root, ~5 min; .ci/slurm_test.sh)",
)


def _stop_leftovers(out: str):
    """After a SIGKILL: the daemons the script started (own sessions, pid files in its
    temporary directory, named in its output) and its /etc/slurm/slurm.conf symlink."""
    m = re.search(r"SLURM_CONF=(/tmp/pipeclog-slurm\.\w+)/slurm\.conf", out)
    if not m:
        return
    tmp = Path(m.group(1))
    for pidfile in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
        try:
            os.kill(int((tmp / pidfile).read_text()), signal.SIGKILL)
        except (OSError, ValueError):
            pass
    link = Path("/etc/slurm/slurm.conf")
    if link.is_symlink() and os.readlink(link) == str(tmp / "slurm.conf"):
        link.unlink()


def test_ci_grid_through_slurm_matches_local_run():
    env = {**os.environ, "PYTHON": sys.executable}
    # own process group: on a timeout, SIGINT reaches snakemake (which cancels its SLURM
    # jobs) and the script, whose trap then stops the daemons
    proc = subprocess.Popen(
        ["bash", str(SCRIPT)],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        out, _ = proc.communicate(timeout=600)  # the issue: under 10 minutes
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=90)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
            _stop_leftovers(out)
        pytest.fail(f".ci/slurm_test.sh took over 10 minutes:\n{out[-8000:]}")
    print(out[-4000:])
    assert proc.returncode == 0, (
        f".ci/slurm_test.sh failed (exit {proc.returncode}):\n{out[-8000:]}"
    )
    assert "PASS" in out
