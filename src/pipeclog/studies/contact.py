"""The contact-model study's tables (``paper_checks/contact_model.md``, config
config/contact_model.yaml): for every friction coefficient of the sweeps, J(D/d) of every
variant (rigid warm start, rigid cold start, the soft model at several stiffnesses) with Wilson
95% intervals; pooled over the D/d points, each variant against both rigid variants trial by
trial (the same seed gives the same initial column in every variant); the soft model against
itself one stiffness up (does it converge as it stiffens?); and the soft clog criterion
tightened (what "at rest" means for vibrating soft contacts). Reads sweep datasets only.

Paired statistics: a pair is one trial index at one point, healthy and decided (clogged or
flowed) in both variants. dJ = J_a - J_b over the pairs with Newcombe's paired 95% interval
(stats.newcombe_paired_difference); the discordant share is the fraction of pairs whose
outcomes differ (Wilson 95%).

    pipeclog contact-table --sweeps A.nc B.nc ... --out contact_model.md
"""

from __future__ import annotations

import numpy as np

from pipeclog.data import io
from pipeclog.figures.contact import variant
from pipeclog.model.soft import SoftSettings
from pipeclog.stats.intervals import (
    newcombe_paired_difference,
    outcome_counts,
    paired_counts,
    wilson,
)


def settings(ds) -> dict:
    return io.engine_settings(ds)


def is_soft(ds) -> bool:
    return settings(ds).get("model") == "soft"


def roles(datasets):
    """(warm, cold, softs, rests): the rigid warm start, the rigid cold start (or None), the
    soft variants at the default clog criterion in increasing stiffness, and (strict, base)
    pairs of a soft variant with another clog criterion and the default one at its
    stiffness."""
    rigid = [ds for ds in datasets if not is_soft(ds)]
    warm = next((ds for ds in rigid if not settings(ds).get("cold_start")), None)
    if warm is None:
        raise ValueError("contact_study: no rigid warm-start sweep among the inputs")
    cold = next((ds for ds in rigid if settings(ds).get("cold_start")), None)
    default_stop = SoftSettings().stop_speed
    soft = [ds for ds in datasets if is_soft(ds)]
    softs = sorted((ds for ds in soft
                    if settings(ds).get("stop_speed", default_stop) == default_stop),
                   key=lambda ds: settings(ds)["stiffness"])
    rests = []
    for ds in soft:
        s = settings(ds)
        if s.get("stop_speed", default_stop) != default_stop:
            base = next((b for b in softs if settings(b)["stiffness"] == s["stiffness"]
                         and settings(b)["restitution"] == s["restitution"]), None)
            rests.append((ds, base))
    return warm, cold, softs, rests


def decided(ds, mu) -> np.ndarray:
    """Outcomes at one mu, every (D_over_d, N, trial) flattened; unhealthy trials as 2."""
    sub = ds.sel(mu=mu)
    o = np.asarray(sub.outcome.values, np.int64)
    return np.where(np.asarray(sub.healthy.values) == 1, o, 2).reshape(-1)


def paired(a, b, mu) -> dict:
    """dJ = J_a - J_b with its interval, and the discordant share, over the pairs at mu."""
    e, f, g, h = paired_counts(decided(a, mu), decided(b, mu))
    n = e + f + g + h
    d, lo, hi = newcombe_paired_difference(e, f, g, h)
    dlo, dhi = wilson(f + g, n) if n else (np.nan, np.nan)
    return {"n": n, "dJ": d, "low": lo, "high": hi, "disc": (f + g) / n if n else np.nan,
            "disc_low": float(dlo), "disc_high": float(dhi)}


def _J(c) -> str:
    n = int(c["n_clogged"] + c["n_flowed"])
    if n == 0:
        return "—"
    lo, hi = wilson(int(c["n_clogged"]), n)
    return f"{float(c['J']):.2f} [{float(lo):.2f}, {float(hi):.2f}] ({n})"


def _dJ(p) -> str:
    if not p["n"]:
        return "—"
    return f"{p['dJ']:+.3f} [{p['low']:+.3f}, {p['high']:+.3f}]"


def _disc(p) -> str:
    if not p["n"]:
        return "—"
    return f"{p['disc']:.2f} [{p['disc_low']:.2f}, {p['disc_high']:.2f}] of {p['n']}"


def undecided_share(ds, mu) -> float:
    o = decided(ds, mu)
    healthy = np.asarray(ds.sel(mu=mu).healthy.values).reshape(-1) == 1
    return float(np.mean(o[healthy] == 2)) if healthy.any() else float("nan")


def t_clog_median(ds, mu, mask=None) -> float:
    t = np.asarray(ds.sel(mu=mu).t_clog.values, float).reshape(-1)
    ok = np.isfinite(t) if mask is None else np.isfinite(t) & mask
    return float(np.median(t[ok])) if ok.any() else float("nan")


def point_table(datasets, labels, mu) -> list[str]:
    base = datasets[0]
    out = ["| D/d | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    counts = [outcome_counts(ds.outcome.sel(mu=mu).values, ds.healthy.sel(mu=mu).values)
              for ds in datasets]
    for i, xi in enumerate(base.D_over_d.values):
        cells = [_J({k: v[i, 0] for k, v in c.items()}) for c in counts]
        out.append(f"| {xi:g} | " + " | ".join(cells) + " |")
    pooled = [outcome_counts(ds.outcome.sel(mu=mu).values.reshape(-1),
                             ds.healthy.sel(mu=mu).values.reshape(-1)) for ds in datasets]
    out.append("| all D/d | " + " | ".join(_J(c) for c in pooled) + " |")
    return out


def table(datasets, names) -> str:
    warm, cold, softs, rests = roles(datasets)
    mus = [float(m) for m in warm.mu.values]
    N = int(warm.N.values[0])
    out = [
        "# Contact model: which clogging results belong to the physics",
        "",
        f"J(D/d) at mu = {', '.join(f'{m:g}' for m in mus)}, N = {N}, "
        f"d = {float(warm.d) * 1e3:g} mm, every variant from the same initial columns (the "
        "same seeds); J = clogged / (clogged + flowed) over the healthy trials, Wilson 95% "
        "intervals, decided trials in parentheses. Made by `pipeclog contact-table` "
        "from the sweeps " + ", ".join(f"`{n}`" for n in names)
        + f" (source: `{warm.attrs.get('source', '?')}`).",
        "",
        "Paired statistics (same trial index at the same point, healthy and decided in both): "
        "dJ = J - J_other with Newcombe's paired 95% interval; discordant: the share of pairs "
        "whose outcomes differ, Wilson 95%.",
    ]
    shown = [warm, *([cold] if cold is not None else []), *softs]
    labels = [variant(ds, tex=False) for ds in shown]
    for mu in mus:
        out += ["", f"## mu = {mu:g}", "", "J per point:", ""]
        out += point_table(shown, labels, mu)
        out += ["", "Pooled over the D/d points, against the two rigid variants:", "",
                "| variant | undecided | dJ vs rigid warm | discordant vs rigid warm "
                "| dJ vs rigid cold | discordant vs rigid cold |", "|---|---|---|---|---|---|"]
        for ds, label in zip(shown[1:], labels[1:], strict=True):
            pw = paired(ds, warm, mu)
            pc = paired(ds, cold, mu) if cold is not None and ds is not cold else None
            out.append(f"| {label} | {undecided_share(ds, mu):.3f} | {_dJ(pw)} | {_disc(pw)} | "
                       f"{_dJ(pc) if pc else '—'} | {_disc(pc) if pc else '—'} |")
        if len(softs) > 1:
            out += ["", "The soft model one stiffness up (does J settle as k_n grows?):", "",
                    "| from | to | dJ (to - from) | discordant |", "|---|---|---|---|"]
            for a, b in zip(softs[:-1], softs[1:], strict=True):
                p = paired(b, a, mu)
                out.append(f"| {variant(a, tex=False)} | {variant(b, tex=False)} | {_dJ(p)} | "
                           f"{_disc(p)} |")
        for strict, base in rests:
            if base is None:
                continue
            p = paired(strict, base, mu)
            ob, os_ = decided(base, mu), decided(strict, mu)
            # the clogs of the default criterion that the strict one lets flow: arches that
            # were still creeping at 1e-6 m/s and fell later
            fell = int(np.sum((ob == 1) & (os_ == 0)))
            both = (ob == 1) & (os_ == 1)
            s_stop = settings(strict)["stop_speed"]
            b_stop = settings(base)["stop_speed"]
            out += ["", f"At rest: the clog criterion at {s_stop:g} m/s instead of {b_stop:g} "
                    f"({variant(base, tex=False)}):", "",
                    "| dJ (strict - default) | discordant | clogs that later flowed "
                    "| undecided (strict) | median t_clog, default / strict (s) |",
                    "|---|---|---|---|---|",
                    f"| {_dJ(p)} | {_disc(p)} | {fell} of {int(np.sum(ob == 1))} | "
                    f"{undecided_share(strict, mu):.3f} | "
                    f"{t_clog_median(base, mu, both):.4f} / "
                    f"{t_clog_median(strict, mu, both):.4f} |"]
    return "\n".join(out) + "\n"
