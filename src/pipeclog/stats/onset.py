"""The onset of clogging: the D/d where the clogging probability J leaves zero.

The paper's critical value (D/d)_c and its Eq. 8 are the edge of the flowing region, where J
stops being zero, not where J reaches 1/2 (that crossing moves with N by construction, as J
rises with N at every D/d above the edge). This module estimates that edge from the counts of
one curve, ``x[P]`` (D/d, units 1), ``k[P]`` clogged of ``n[P]`` decided trials.

Model (a change point with a rising law above it)::

    J(x) = 0                                   for x <= x_c
    J(x) = 1 - exp(-((x - x_c) / w) ** s)      for x >  x_c

with the onset x_c, the rise width w (D/d) and the shape s at the onset (s = 1: J grows
linearly from x_c, s = 2: quadratically) as free parameters, w in [W_MIN, W_MAX] and s in
[S_MIN, S_MAX]. Each point's clogs are binomial, so the log-likelihood is
sum_i k_i log J(x_i) + (n_i - k_i) log(1 - J(x_i)); a clog at x_i <= x_c is impossible, so
x_c lies strictly below the first point with a clog. The nuisance parameters (w, s) are
maximised out on a grid (the profile likelihood of x_c), and the interval at ``level`` is the
set of x_c whose profile log-likelihood is within chi2_2(level) / 2 of its maximum (2 degrees
of freedom, not 1: see DOF). The shape
is left free on purpose: a fixed s would fix how fast J leaves zero, and with it how far below
the first clog the onset is put; profiling over s makes the interval carry that uncertainty.
W_MAX bounds how slowly J may rise: without a bound a curve with no clog at all could never
exclude an onset, since an arbitrarily slow rise fits zeros anywhere. W_MAX = 1 (J reaching
63% over the whole 2 < D/d < 3 range) is far slower than any rise measured here or drawn in
the paper's Fig. 2.

``onset_slope`` fits several curves at once with x_c linear in a covariate t (log10 N, or mu)
and each curve's own (w, s), and profiles the slope. ``tests/unit/test_onset.py`` draws
outcomes from known onsets at the trial counts of the configs and checks bias and coverage.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2

W_MIN, W_MAX = 0.005, 1.0  # rise width (D/d): from a step below the grid spacing to the range
S_MIN, S_MAX = 0.5, 3.0  # shape at the onset: from steeper than linear to cubic
# The onset is a change point, where the likelihood ratio is not chi2 with 1 degree of freedom:
# on synthetic curves at our trial counts the chi2_1 cut covered the true onset 0.91 of the
# time at 95%, the chi2_2 cut 0.97 (tests/unit/test_onset.py measures it), so the interval
# uses 2 degrees of freedom.
DOF = 2
X_STEP = 0.002  # D/d resolution of the onset grid (a tenth of the refinement spacing)
BELOW = 0.3  # D/d searched below the first point


def _nuisance_grid():
    w = np.geomspace(W_MIN, W_MAX, 32)
    s = np.geomspace(S_MIN, S_MAX, 10)
    return w[:, None, None], s[None, :, None]


def profile(x, k, n, lo=None, hi=None):
    """Profile log-likelihood of the onset on a grid.

    Returns (grid[G], loglik[G], top): loglik at each onset of the grid (maximised over w and s)
    and ``top``, the log-likelihood of an onset at or above the last point (every J = 0:
    0 if the curve has no clog, -inf otherwise). The grid spans [lo, hi] (default: BELOW under
    the first point to the last point) in steps of X_STEP.
    """
    x, k, n = (np.asarray(a, dtype=float) for a in (x, k, n))
    lo = x.min() - BELOW if lo is None else lo
    hi = x.max() if hi is None else hi
    grid = np.arange(lo, hi + 0.5 * X_STEP, X_STEP)
    W, S = _nuisance_grid()
    ll = np.empty(grid.size)
    logW, pos = np.log(W), k > 0
    block = 128
    for a in range(0, grid.size, block):
        u = np.maximum(x - grid[a:a + block, None, None, None], 0.0)  # [G, 1, 1, P]
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.exp(S * (np.log(u) - logW))  # [G, W, S, P]: -log(1 - J)
            logp = np.log(-np.expm1(-z[..., pos]))
        ll[a:a + block] = np.max((k[pos] * logp).sum(-1) - ((n - k) * z).sum(-1), axis=(1, 2))
    # a clog at or below the onset is impossible (the sum gives -inf there, or nan from 0*inf)
    ll[np.isnan(ll)] = -np.inf
    top = 0.0 if not np.any(k > 0) else -np.inf
    return grid, ll, top


def _interval(grid, ll, top, level):
    cut = chi2.ppf(level, DOF) / 2.0
    best = max(np.max(ll), top)
    inside = ll >= best - cut
    low = grid[inside].min() if inside.any() else np.inf
    high = np.inf if top >= best - cut else grid[inside].max()
    return float(low), float(high), best


def onset(x, k, n, level=0.95, clip=None):
    """The onset x_c of J(x) with its profile-likelihood interval at ``level``.

    Returns a dict: value, low, high, status ("ok"; "beyond": no clog on the curve, so the
    onset lies at or above its last point and high = inf; "below": the interval reaches the
    bottom of the search), the fitted w and s, and the per-point counts. ``clip`` (lo, hi):
    the studied range; estimates and bounds below lo are set to lo (Eq. 8 is clipped at 2).
    """
    x, k, n = (np.asarray(a, dtype=float) for a in (x, k, n))
    order = np.argsort(x)
    x, k, n = x[order], k[order], n[order]
    grid, ll, top = profile(x, k, n)
    low, high, best = _interval(grid, ll, top, level)
    if top >= best:
        value, status = float(x.max()), "beyond"
    else:
        value, status = float(grid[np.argmax(ll)]), "ok"
    if low <= grid[0] + 0.5 * X_STEP:
        low, status = -np.inf, "below" if status == "ok" else status
    if clip is not None:
        value, low, high = (max(v, float(clip[0])) for v in (value, low, high))
    w, s = fit_shape(x, k, n, value) if status == "ok" else (np.nan, np.nan)
    return {"value": value, "low": low, "high": high, "status": status, "w": w, "s": s,
            "level": level, "model": "J = 1 - exp(-((x - x_c)/w)^s) above x_c, 0 below"}


def fit_shape(x, k, n, xc):
    """The (w, s) of the grid that maximise the likelihood at onset xc."""
    W, S = _nuisance_grid()
    u = np.maximum(np.asarray(x, float) - xc, 0.0)
    z = (u / W) ** S
    with np.errstate(divide="ignore"):
        logp = np.where(k > 0, np.log(-np.expm1(-z)), 0.0)
    tot = np.sum(k * logp - (n - k) * z, axis=-1)
    i, j = np.unravel_index(np.argmax(tot), tot.shape)
    return float(W[i, 0, 0]), float(S[0, j, 0])


def model_J(x, xc, w, s):
    """J(x) of the onset model (for plotting a fit and for synthetic tests)."""
    u = np.maximum(np.asarray(x, dtype=float) - xc, 0.0)
    return -np.expm1(-((u / w) ** s))


def onset_slope(curves, t, level=0.95, b_max=1.0, b_step=0.002):
    """Slope b of x_c = a + b (t - mean t) over several curves, by profile likelihood.

    ``curves``: list of (x, k, n); ``t``: one covariate value per curve (log10 N, or mu).
    Each curve keeps its own (w, s); a and b are common. The slope is searched in
    [-b_max, b_max]; an interval that reaches an end is reported as infinite on that side.
    Returns a dict: value, low, high, intercept (x_c at mean t), per-curve onsets.
    """
    t = np.asarray(t, dtype=float)
    tc = t - t.mean()
    lo = min(np.min(c[0]) for c in curves) - BELOW
    hi = max(np.max(c[0]) for c in curves)
    profs = [profile(*c, lo=lo, hi=hi) for c in curves]
    grid = profs[0][0]
    B = np.arange(-b_max, b_max + 0.5 * b_step, b_step)
    best_a = np.full(B.size, -np.inf)
    arg_a = np.zeros(B.size)
    for i, b in enumerate(B):
        tot = np.zeros(grid.size)
        for (g, ll, top), dt in zip(profs, tc, strict=True):
            # np.interp cannot carry -inf: a large finite stand-in, below any real value
            lf = np.where(np.isfinite(ll), ll, -1e12)
            tot += np.interp(grid + b * dt, g, lf, left=lf[0],
                             right=top if np.isfinite(top) else -1e12)
        j = int(np.argmax(tot))
        best_a[i], arg_a[i] = tot[j], grid[j]
    cut = chi2.ppf(level, DOF) / 2.0
    m = int(np.argmax(best_a))
    inside = best_a >= best_a[m] - cut
    low = -np.inf if inside[0] else float(B[inside].min())
    high = np.inf if inside[-1] else float(B[inside].max())
    return {"value": float(B[m]), "low": low, "high": high, "intercept": float(arg_a[m]),
            "level": level}
