"""Statistics of trial outcomes: clogging probability J, its intervals, thresholds and trends.

Inputs are plain arrays over the grid points of one curve J(D/d): ``x[P]`` (D/d, units 1,
increasing), ``k[P]`` (clogged trials) and ``n[P]`` (decided, healthy trials), so J = k / n.
Nothing here reads files; ``pipeclog.checks`` builds these arrays from the sweep datasets.

J has one definition, used by the datasets, the tables, ``pipeclog simulate``, the figures
and the checks (``outcome_counts``): J = n_clogged / (n_clogged + n_flowed) over the healthy
trials (``observables.healthy_trials``: the bed quiet at release, the deciding last step
converged, no contact overflow); an unhealthy trial is left out whatever its outcome and
counted in n_unhealthy, a healthy undecided trial (still moving at the step cap) is left out
and counted in n_undecided.

Estimators (each function's docstring states its own):

- ``wilson``: Wilson score interval of a binomial proportion.
- ``newcombe_difference``: Newcombe's hybrid score interval of p1 - p2 (his method 10).
- ``crossing``: the D/d where J first crosses a level (1/2) rising from the flowing window,
  by linear interpolation between the two grid points that bracket it.
- ``half_max`` (a ``threshold`` method): the same interpolated crossing at half the curve's
  maximum, max(J) / 2; it stays defined when the plateau is below 1/2 (small N).
- ``sigmoid_midpoint``: the midpoint x0 of a logistic b / (1 + exp(-(x - x0)/w)) fitted by
  binomial maximum likelihood to the rise of J (scipy.optimize).
- ``bootstrap_counts`` / ``bootstrap_groups``: the bootstrap over trials. For a binary outcome,
  resampling the n_i trials of point i with replacement is exactly drawing
  k_i* ~ Binomial(n_i, k_i / n_i), which is what ``bootstrap_counts`` does; continuous
  per-trial values are resampled by index within their point.
- ``percentile_interval``, ``ols_slope``: the 95% percentile interval and a least-squares slope
  used for the trend claims ((D/d)_c against mu or log10 N, J against log10 N).

Every random draw comes from ``rng_for(seed, key)``: a numpy SeedSequence of a fixed seed and
the claim's id, so a claim's interval never depends on which other claims ran.
"""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np

Z95 = 1.959963984540054  # two-sided 95% normal quantile
DEFAULT_SEED = 20250101  # the bootstrap seed of the checks (any fixed integer)
N_BOOT = 2000  # bootstrap replicates
THRESHOLD_METHODS = ("interpolation", "half_max", "sigmoid")
MIN_WIDTH = 0.005  # D/d, smallest logistic width: a perfect step fits its bracket's midpoint


def z_of(level):
    """Two-sided normal quantile of a confidence level (1.96 for 0.95)."""
    from scipy.stats import norm

    return float(norm.ppf(0.5 + level / 2.0))


OUTCOME = {"flowed": 0, "clogged": 1, "undecided": 2}  # the datasets' outcome flags


def outcome_counts(outcome, healthy=None, axis=-1) -> dict[str, np.ndarray]:
    """The counts J is made of, summed along ``axis``: n_trials (every trial present;
    NaN or a fill value is absent), n_clogged, n_flowed, n_undecided (healthy trials of
    each outcome), n_unhealthy (``healthy`` 0, any outcome; no ``healthy``: none) and J
    (NaN where no trial is decided). The module docstring has the definition."""
    outcome = np.asarray(outcome, dtype=float)
    present = np.isin(outcome, tuple(OUTCOME.values()))
    ok = present if healthy is None else present & (np.asarray(healthy, dtype=float) == 1)
    n = {"n_trials": present.sum(axis)}
    for key, flag in OUTCOME.items():
        n[f"n_{key}"] = (ok & (outcome == flag)).sum(axis)
    n["n_unhealthy"] = (present & ~ok).sum(axis)
    decided = n["n_clogged"] + n["n_flowed"]
    with np.errstate(invalid="ignore", divide="ignore"):
        n["J"] = np.where(decided > 0, n["n_clogged"] / np.maximum(decided, 1), np.nan)
    return n


def wilson(k, n, z=Z95):
    """Wilson score interval (low, high) for k successes in n trials; (nan, nan) if n == 0."""
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        denom = 1.0 + z * z / n
        centre = (p + z * z / (2 * n)) / denom
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
        lo = np.where(n > 0, np.clip(centre - half, 0.0, 1.0), np.nan)
        hi = np.where(n > 0, np.clip(centre + half, 0.0, 1.0), np.nan)
    if lo.ndim == 0:
        return float(lo), float(hi)
    return lo, hi


def newcombe_difference(k1, n1, k2, n2, z=Z95):
    """Difference p1 - p2 of two proportions with Newcombe's hybrid score interval.

    Newcombe (1998, Stat. Med. 17, 873), method 10: with Wilson limits (l_i, u_i) of each
    proportion, low = d - sqrt((p1 - l1)^2 + (u2 - p2)^2), high = d + sqrt((u1 - p1)^2 +
    (p2 - l2)^2). Returns (d, low, high); nans if either n is 0.
    """
    if n1 <= 0 or n2 <= 0:
        return float("nan"), float("nan"), float("nan")
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson(k1, n1, z)
    l2, u2 = wilson(k2, n2, z)
    d = p1 - p2
    return (
        float(d),
        float(d - np.hypot(p1 - l1, u2 - p2)),
        float(d + np.hypot(u1 - p1, p2 - l2)),
    )


def paired_counts(a, b):
    """Counts of paired binary outcomes a, b (1/0; other values, e.g. undecided, drop the
    pair): (both 1, a only, b only, both 0)."""
    a = np.asarray(a)
    b = np.asarray(b)
    ok = np.isin(a, (0, 1)) & np.isin(b, (0, 1))
    a, b = a[ok], b[ok]
    return (int(np.sum((a == 1) & (b == 1))), int(np.sum((a == 1) & (b == 0))),
            int(np.sum((a == 0) & (b == 1))), int(np.sum((a == 0) & (b == 0))))


def newcombe_paired_difference(e, f, g, h, z=Z95):
    """Difference p1 - p2 of two proportions measured on the same units, with Newcombe's
    hybrid score interval for paired data.

    Newcombe (1998, Stat. Med. 17, 2635), method 10. Counts: e both, f first only, g second
    only, h neither; n = e + f + g + h, p1 = (e + f)/n, p2 = (e + g)/n, d = (f - g)/n. With
    the Wilson limits (l_i, u_i) of each margin and the phi coefficient of the 2x2 table
    (0 when a margin is empty), low = d - sqrt(dl1^2 - 2 phi dl1 du2 + du2^2) with dl1 =
    p1 - l1, du2 = u2 - p2, and high = d + sqrt(du1^2 - 2 phi du1 dl2 + dl2^2). Returns
    (d, low, high); nans if n is 0.
    """
    n = e + f + g + h
    if n <= 0:
        return float("nan"), float("nan"), float("nan")
    p1, p2 = (e + f) / n, (e + g) / n
    l1, u1 = wilson(e + f, n, z)
    l2, u2 = wilson(e + g, n, z)
    denom = float(e + f) * (g + h) * (e + g) * (f + h)
    phi = (e * h - f * g) / np.sqrt(denom) if denom > 0 else 0.0
    d = (f - g) / n
    dl1, du1, dl2, du2 = p1 - l1, u1 - p1, p2 - l2, u2 - p2
    low = d - np.sqrt(max(dl1 * dl1 - 2 * phi * dl1 * du2 + du2 * du2, 0.0))
    high = d + np.sqrt(max(du1 * du1 - 2 * phi * du1 * dl2 + dl2 * dl2, 0.0))
    return float(d), float(max(low, -1.0)), float(min(high, 1.0))


@dataclasses.dataclass(frozen=True)
class Crossing:
    """A threshold estimate on a grid.

    status: "ok" (bracketed by x[j-1] < value <= x[j]), "left_censored" (J >= level from the
    first grid point on: the threshold is at or below x[0]; value = x[0]) or "not_bracketed"
    (J never rises to the level after being below it: the threshold lies beyond the grid;
    value = +inf).
    """

    value: float
    status: str
    bracket: tuple[float, float] | None = None


def crossing(x, J, level=0.5):
    """D/d where J first crosses ``level`` rising from the flowing window (linear interpolation).

    Scanning the grid upwards, the crossing is between the first pair x[j-1], x[j] with
    J[j-1] < level <= J[j]; the estimate interpolates linearly there:
    x[j-1] + (level - J[j-1]) / (J[j] - J[j-1]) * (x[j] - x[j-1]). A point with J >= level
    before the window (the peak at D/d = 2) does not count: a crossing needs a point below the
    level first. The estimate can only be as fine as the grid; the bracket says where it lies.
    """
    x = np.asarray(x, dtype=float)
    J = np.asarray(J, dtype=float)
    below = J < level
    for j in range(1, len(x)):
        if below[j - 1] and not below[j]:
            t = (level - J[j - 1]) / (J[j] - J[j - 1])
            return Crossing(float(x[j - 1] + t * (x[j] - x[j - 1])), "ok", (x[j - 1], x[j]))
    if len(x) and not below.any():
        return Crossing(float(x[0]), "left_censored")
    return Crossing(float("inf"), "not_bracketed")


def rise_window(J):
    """Index range [s, m] of the rise of J: m = first argmax of J, s = argmin of J[:m + 1]."""
    J = np.asarray(J, dtype=float)
    m = int(np.argmax(J))
    s = int(np.argmin(J[: m + 1]))
    return s, m


def fit_sigmoid(x, k, n):
    """Binomial maximum-likelihood fit of J(x) = b / (1 + exp(-(x - x0) / w)).

    Bounds: x0 within [x[0], x[-1]], MIN_WIDTH <= w <= x[-1] - x[0], 0.01 <= b <= 1. The lower
    bound on w makes a perfect step (separable data) fit the midpoint of its bracket. Returns
    (x0, w, b).
    """
    from scipy.optimize import minimize

    x, k, n = (np.asarray(a, dtype=float) for a in (x, k, n))
    span = max(x[-1] - x[0], 2 * MIN_WIDTH)

    def nll(p):
        x0, w, b = p
        z = (x - x0) / w
        sig = 1.0 / (1.0 + np.exp(-z))
        s = np.clip(b * sig, 1e-12, 1 - 1e-12)
        g = -(k / s - (n - k) / (1.0 - s))  # d nll / d s
        ds_dz = b * sig * (1.0 - sig)
        grad = [np.sum(g * ds_dz * (-1.0 / w)), np.sum(g * ds_dz * (-z / w)), np.sum(g * sig)]
        return -np.sum(k * np.log(s) + (n - k) * np.log1p(-s)), np.array(grad)

    J = k / n
    b0 = float(np.clip(J.max(), 0.02, 1.0))
    half = crossing(x, J / b0, 0.5)
    x00 = half.value if half.status == "ok" else float(np.mean(x))
    bounds = [(x[0], x[-1]), (MIN_WIDTH, span), (0.01, 1.0)]
    best = None
    for w0 in (MIN_WIDTH * 4, span / 10):
        r = minimize(nll, [x00, w0, b0], jac=True, method="L-BFGS-B", bounds=bounds)
        if best is None or r.fun < best.fun:
            best = r
    x0, w, b = best.x
    return float(x0), float(w), float(b)


def sigmoid_midpoint(x, k, n, min_points=3):
    """Midpoint x0 of a logistic fitted to the rise of J (see ``rise_window``, ``fit_sigmoid``).

    x0 is where J reaches half its fitted plateau b; it equals the J = 1/2 crossing when b = 1,
    and stays defined when the plateau is below 1/2 (small N). Returns a Crossing with status
    "ok", or "not_bracketed" (value nan) when the rise spans fewer than ``min_points`` points.
    """
    x, k, n = (np.asarray(a, dtype=float) for a in (x, k, n))
    s, m = rise_window(k / n)
    if m - s + 1 < min_points:
        return Crossing(float("nan"), "not_bracketed")
    x0, _, _ = fit_sigmoid(x[s : m + 1], k[s : m + 1], n[s : m + 1])
    return Crossing(x0, "ok", (float(x[s]), float(x[m])))


def rng_for(seed, key):
    """A numpy Generator seeded by (seed, crc32(key)): deterministic and independent per key."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(key.encode())]))


def bootstrap_counts(k, n, n_boot, rng):
    """Bootstrap over trials of counts k[P] of n[P]: k*[B, P] ~ Binomial(n, k / n).

    Resampling the n_i binary outcomes of point i with replacement gives exactly this law.
    """
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(n > 0, k / np.maximum(n, 1), 0.0)
    return rng.binomial(n, p, size=(n_boot, len(n)))


def bootstrap_groups(groups, statistic, n_boot, rng):
    """Bootstrap ``statistic(list_of_arrays) -> float`` resampling each group's items.

    ``groups`` is a list of arrays (one per grid point; the first axis indexes trials); each
    replicate redraws every group with replacement, keeping its size. Returns samples[B].
    """
    out = np.empty(n_boot)
    for b in range(n_boot):
        redrawn = [g[rng.integers(0, len(g), len(g))] if len(g) else g for g in groups]
        out[b] = statistic(redrawn)
    return out


def percentile_interval(samples, level=0.95):
    """Percentile interval of bootstrap samples; infinite samples count (order statistics).

    Uses the inverted empirical CDF so that a replicate at +inf (threshold beyond the grid)
    widens the interval instead of turning it into nan. NaN samples are dropped.
    """
    s = np.asarray(samples, dtype=float)
    s = s[~np.isnan(s)]
    if s.size == 0:
        return float("nan"), float("nan")
    a = (1.0 - level) / 2.0
    lo = np.quantile(s, a, method="inverted_cdf")
    hi = np.quantile(s, 1.0 - a, method="inverted_cdf")
    return float(lo), float(hi)


def ols_slope(x, y):
    """Least-squares slope of y on x (nan if fewer than two finite points or x is constant)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 2 or np.ptp(x) == 0:
        return float("nan")
    xc = x - x.mean()
    return float(np.sum(xc * (y - y.mean())) / np.sum(xc * xc))


def threshold(x, k, n, method="interpolation", level=0.5, clip=None, n_boot=N_BOOT, rng=None,
              conf=0.95):
    """A threshold with its bootstrap interval over trials.

    method "interpolation": ``crossing`` of J = level; "half_max": ``crossing`` of J = max(J)/2;
    "sigmoid": ``sigmoid_midpoint`` (half its fitted plateau; about 3 ms per replicate).
    clip (lo, hi): the studied range; a left-censored estimate (J >= level from x[0] on) is
    set to lo, as Eq. 8 itself is clipped at D/d = 2. Returns a dict: value, low, high (95%
    percentile interval of the replicates; a replicate beyond the grid counts as +inf), status,
    bracket, and boot_failed (share of replicates beyond the grid or without a fit).
    """
    x, k, n = (np.asarray(a, dtype=float) for a in (x, k, n))

    def estimate(kk):
        if method == "interpolation":
            c = crossing(x, kk / n, level)
        elif method == "half_max":
            J = kk / n
            c = crossing(x, J, 0.5 * J.max()) if J.max() > 0 else Crossing(np.inf, "not_bracketed")
        elif method == "sigmoid":
            c = sigmoid_midpoint(x, kk, n)
        else:
            raise ValueError(f"threshold method {method!r}: allowed {THRESHOLD_METHODS}")
        v = c.value
        if clip is not None and c.status == "left_censored":
            v = float(clip[0])
        return c, v

    c, v = estimate(k)
    out = {"value": v, "status": c.status, "bracket": c.bracket, "method": method}
    if c.status == "not_bracketed" or rng is None:
        out.update(low=float("nan"), high=float("nan"), boot_failed=float("nan"))
        return out
    reps = np.array([estimate(kk)[1] for kk in bootstrap_counts(k, n, n_boot, rng)])
    reps = np.where(np.isnan(reps), np.inf, reps)
    out["low"], out["high"] = percentile_interval(reps, conf)
    out["boot_failed"] = float(np.mean(~np.isfinite(reps)))
    out["replicates"] = reps
    return out
