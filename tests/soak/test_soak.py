"""Long-run load: thousands of short trials in one process. Memory must not grow and the
results must stay deterministic (the first batch, rerun at the end, gives the same numbers).

Marked ``slow`` and so left out of the default ``python -m pytest -q`` (pyproject's addopts
deselect it); run it on purpose with ``python -m pytest -m slow tests/soak``."""

import os

import numpy as np
import pytest

from pipeclog.model.protocol import PipePoint, run_trials

BATCHES = 30
PER_BATCH = 100  # 3000 trials in all
POINT = PipePoint(0.01, 2.6, 0.4, 6)


def rss_mb():
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


@pytest.mark.slow
def test_thousands_of_trials_keep_memory_flat_and_results_fixed():
    first = run_trials(POINT, np.arange(PER_BATCH), keep_state=True)
    run_trials(POINT, np.arange(PER_BATCH, 2 * PER_BATCH), keep_state=True)
    base = rss_mb()
    for b in range(2, BATCHES):
        res = run_trials(POINT, np.arange(b * PER_BATCH, (b + 1) * PER_BATCH), keep_state=True)
        assert np.isfinite(res.disks).all()
        # every trial ends as the protocol defines: flowed with nobody left, clogged on an
        # arch (at D/d = 2.6 it takes three disks: two span at most 2 d), or undecided at the
        # step cap still moving
        rem = res.stat("remaining")
        assert (rem[res.outcome == 0] == 0).all() and (rem[res.outcome == 1] >= 3).all()
        und = res.outcome == 2
        assert (res.stat("discharge_steps")[und] == res.settings.max_discharge_steps).all()
    grown = rss_mb() - base
    again = run_trials(POINT, np.arange(PER_BATCH), keep_state=True)
    np.testing.assert_array_equal(first.stats, again.stats)
    np.testing.assert_array_equal(first.disks, again.disks)
    assert grown < 20.0, f"resident memory grew by {grown:.1f} MiB over {BATCHES} batches"
