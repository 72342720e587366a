"""Banded matrices for newton.py: the half-bandwidth of the local Delassus matrix W in contact
order, the product of a matrix in band storage with a vector, and a banded LU solve with
threshold partial pivoting.

Band storage: row ``row`` of a matrix of half-bandwidth ``bw`` holds its entry (row, col) at
``Wb[row, col - row + bw]`` (2 bw + 1 columns); the LU solve works on
``A[row, col - row + 2 bw]`` (3 bw + 1 columns: room for the fill the row exchanges make).
Rows of W come two per contact (normal, tangent), so a matrix of m contacts has 2m rows;
entries in 1/kg, vectors in N s or m/s as newton.py uses them.
"""

import numpy as np

from pipeclog._numba import jit

PIVOT_THRESHOLD = 0.1  # band_solve keeps a diagonal pivot this large against its column


@jit
def half_bandwidth(m, ci, cj, n):
    """Half-bandwidth (rows) of W in contact order: 2 kmax + 2, kmax the largest distance in
    the order between two contacts that share a disk (the + 2 lets a tangent row mix in its
    normal row)."""
    lo = np.full(n, m, np.int64)
    hi = np.full(n, -1, np.int64)
    for k in range(m):
        for b in (ci[k], cj[k]):
            if b >= 0:
                lo[b] = min(lo[b], k)
                hi[b] = max(hi[b], k)
    kmax = 0
    for b in range(n):
        if hi[b] >= 0:
            kmax = max(kmax, hi[b] - lo[b])
    return 2 * kmax + 2


@jit
def band_matvec(n2, Wb, bw, r, out):
    """out[:n2] = Wb r for Wb in band storage of half-bandwidth bw."""
    for row in range(n2):
        s = 0.0
        for col in range(max(0, row - bw), min(n2, row + bw + 1)):
            s += Wb[row, col - row + bw] * r[col]
        out[row] = s


@jit
def band_solve(n, A, bw, x):
    """Solve A d = x in place (x becomes d): banded LU with threshold partial pivoting (the
    diagonal is kept while it is at least PIVOT_THRESHOLD of the column's largest entry, so a
    well-conditioned sticking block needs no row exchange), lower bandwidth bw, upper bandwidth
    up to 2 bw after exchanges, in A[row, col - row + 2 bw]; the fill of each row is tracked,
    so rows without exchanges cost a band of bw. False if a pivot vanishes."""
    ext = np.empty(n, np.int64)  # the last column of each row that may be nonzero
    for i in range(n):
        ext[i] = min(n - 1, i + bw)
    for k in range(n):
        p = k
        big = 0.0
        for i in range(k, min(n, k + bw + 1)):
            big = max(big, abs(A[i, k - i + 2 * bw]))
        if big == 0.0:
            return False
        if abs(A[k, 2 * bw]) < PIVOT_THRESHOLD * big:
            for i in range(k + 1, min(n, k + bw + 1)):
                if abs(A[i, k - i + 2 * bw]) == big:
                    p = i
                    break
        if p != k:
            last = max(ext[k], ext[p])
            for col in range(k, last + 1):
                t = A[k, col - k + 2 * bw]
                A[k, col - k + 2 * bw] = A[p, col - p + 2 * bw]
                A[p, col - p + 2 * bw] = t
            ext[k], ext[p] = last, last
            t = x[k]
            x[k] = x[p]
            x[p] = t
        piv = A[k, 2 * bw]
        ak = A[k]
        stop = ext[k] - k + 2 * bw + 1  # row k's entries: ak[2 bw + 1 : stop]
        for i in range(k + 1, min(n, k + bw + 1)):
            ai = A[i]
            shift = k - i  # column col sits at col - k + 2 bw in ak, at that + shift in ai
            f = ai[2 * bw + shift] / piv
            if f != 0.0:
                for c in range(2 * bw + 1, stop):
                    ai[c + shift] -= f * ak[c]
                ext[i] = max(ext[i], ext[k])
                x[i] -= f * x[k]
            ai[2 * bw + shift] = 0.0
    for k in range(n - 1, -1, -1):
        ak = A[k]
        s = x[k]
        for c in range(2 * bw + 1, ext[k] - k + 2 * bw + 1):
            s -= ak[c] * x[c + k - 2 * bw]
        x[k] = s / ak[2 * bw]
    return True
