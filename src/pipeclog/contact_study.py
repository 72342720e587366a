"""The contact-model study's table (``paper_checks/contact_model.md``, config
config/contact_model.yaml): J(D/d) of every variant (rigid warm start, rigid cold start, the
soft model at several stiffnesses) with Wilson 95% intervals, the pooled J of each over the
D/d points, and against the rigid warm start (the paper's model) the discordant share: the
fraction of trials, decided in both and started from the same column (same seed), whose
outcome differs. Reads sweep datasets only.

    python -m pipeclog.contact_study --sweeps A.nc B.nc ... --out contact_model.md
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from . import io
from .figures.contact import variant
from .stats import outcome_counts, wilson


def _J(c) -> str:
    n = int(c["n_clogged"] + c["n_flowed"])
    if n == 0:
        return "—"
    lo, hi = wilson(int(c["n_clogged"]), n)
    return f"{float(c['J']):.2f} [{float(lo):.2f}, {float(hi):.2f}] ({n})"


def table(datasets, names) -> str:
    base = datasets[0]
    x = base.D_over_d.values
    mu, N = float(base.mu.values[0]), int(base.N.values[0])
    labels = [variant(ds, tex=False) for ds in datasets]
    out = [
        "# Contact model: which clogging results belong to the physics",
        "",
        f"J(D/d) at mu = {mu:g}, N = {N}, d = {float(base.d) * 1e3:g} mm, every variant from "
        "the same initial columns (the same seeds); J = clogged / (clogged + flowed) over the "
        "healthy trials, Wilson 95% intervals, decided trials in parentheses. Made by "
        "`python -m pipeclog.contact_study` from the sweeps "
        + ", ".join(f"`{n}`" for n in names)
        + f" (source: `{base.attrs.get('source', '?')}`).",
        "",
        "| D/d | " + " | ".join(labels) + " |",
        "|---|" + "---|" * len(labels),
    ]
    counts = [outcome_counts(ds.outcome.values, ds.healthy.values) for ds in datasets]
    for i, xi in enumerate(x):
        cells = [_J({k: v[i, 0, 0] for k, v in c.items()}) for c in counts]
        out.append(f"| {xi:g} | " + " | ".join(cells) + " |")
    pooled = [outcome_counts(ds.outcome.values.reshape(-1), ds.healthy.values.reshape(-1))
              for ds in datasets]
    out.append("| all D/d | " + " | ".join(_J(c) for c in pooled) + " |")
    out += ["", "Against the rigid model with the warm start (the paper's), trial by trial:", "",
            "| variant | discordant share [95%] | J - J_rigid,warm pooled |", "|---|---|---|"]
    ref = base.outcome.values
    ref_ok = (base.healthy.values == 1) & np.isin(ref, (0, 1))
    J0 = float(pooled[0]["J"])
    for ds, label, c in zip(datasets[1:], labels[1:], pooled[1:], strict=True):
        o = ds.outcome.values
        both = ref_ok & (ds.healthy.values == 1) & np.isin(o, (0, 1))
        k, n = int((both & (o != ref)).sum()), int(both.sum())
        lo, hi = wilson(k, n)
        share = f"{k / n:.2f} [{float(lo):.2f}, {float(hi):.2f}] of {n}" if n else "—"
        out.append(f"| {label} | {share} | {float(c['J']) - J0:+.2f} |")
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeclog.contact_study", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweeps", nargs="+", required=True,
                    help="sweep datasets, the rigid warm start first")
    ap.add_argument("--out", required=True, help="Markdown file to write")
    a = ap.parse_args(argv)
    try:
        datasets = [io.open_dataset(p, kind="sweep") for p in a.sweeps]
    except io.DatasetError as err:
        print(f"contact_study: {err}", file=sys.stderr)
        return 1
    names = [str(ds.attrs.get("sweep", "?")) for ds in datasets]
    io.write_text(table(datasets, names), a.out)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
