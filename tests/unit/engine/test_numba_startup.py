"""The BLAS probe hidden at import (pipeclog._numba): scipy and numba's linear algebra still
work in the same process afterwards, and the probe is really skipped."""

import subprocess
import sys

CHECK = """
import sys
import pipeclog.engine  # imports pipeclog._numba first
import numba.np.arraymath as am
assert "scipy.linalg" not in sys.modules, "the probe imported scipy.linalg"
assert am._HAVE_BLAS is False
import numpy as np
import scipy.linalg
assert np.allclose(scipy.linalg.solve(np.array([[2.0, 0.0], [0.0, 4.0]]), [2.0, 4.0]), 1.0)
import numba
@numba.njit
def dot(a, b):
    return np.dot(a, b)
assert dot(np.array([1.0, 2.0]), np.array([3.0, 4.0])) == 11.0
print("ok")
"""


def test_scipy_and_numba_linear_algebra_work_after_the_hidden_probe():
    r = subprocess.run([sys.executable, "-c", CHECK], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "ok"
