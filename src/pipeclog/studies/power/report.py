"""The power study's report: paper_checks/speed_accuracy_power.md and its section of
paper_checks/speed_accuracy.md.

``table(ds)``: one row per setting and scene (J, dJ = J - J_ref with its Newcombe paired
95% interval, the discordant share, McNemar's p, the pairs there are and the pairs the
precision target needs, KS p-values, cost in core-seconds per trial); ``section(ds, acc,
vs)``: the study's section, its summary table (``summary_table``), the rules' outcome
(``recommend``), the same jobs paired against the paper preset (``against_section``), the
per-scene table and the errors without sampling (``acc``: pipeclog.studies.accuracy's rows).
Reads the study dataset (power.stats.summarize) only.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from pipeclog.studies import accuracy
from pipeclog.studies.power.stats import (
    ARCH_TOLERANCE,
    OVERLAP_LIMIT,
    compared,
    cost_at,
    is_preset,
    order,
    passes_deterministic,
    verdict,
    worst_scene,
)


def _scene_label(ds, k):
    N = int(ds.N.values[k]) if "N" in ds.coords else int(ds.attrs["N"])
    own = "" if N == int(ds.attrs["N"]) else f", N={N}"
    ref = str(ds.reference.values[k]) if "reference" in ds.coords else ds.attrs["reference"]
    vs = "" if ref == ds.attrs["reference"] else f" (against {ref})"
    return f"D/d={ds.D_over_d.values[k]:g}, mu={ds.mu.values[k]:g}{own}{vs}"


def table(ds: xr.Dataset) -> str:
    """Markdown: one row per setting and scene, the reference's J beside each."""
    ref = ds.attrs["reference"]
    w = float(ds.attrs["target_half_width"])
    lines = [
        f"Reference: `{ref}`. N = {ds.attrs['N']}, d = {ds.attrs['d']} m. Paired on the "
        "trials decided in both. Columns: **J** [Wilson 95%]; **dJ** = J - J_ref "
        "[Newcombe paired 95%]; **disc.**: discordant share [Wilson 95%]; **p**: exact "
        "McNemar; **n**: pairs; **need**: pairs for a half-width of "
        f"{w:g} at this discordance; **KS p** of phi_b / theta against the reference; "
        "**cost**: core-s per trial.",
        "",
        "| setting | scene | J | dJ | disc. | p | n | need | KS p phi_b / theta | cost |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for a, sid in enumerate(ds.setting.values):
        for k in range(ds.sizes["scene"]):
            if not np.isfinite(ds["J"].values[a, k]):
                continue  # not run at this scene
            v = {n: float(ds[n].values[a, k]) for n in ds.data_vars
                 if ds[n].dims == ("setting", "scene") and ds[n].dtype.kind == "f"}
            ok = v["half_width"] <= w + 1e-12
            lines.append(
                f"| {sid} | {_scene_label(ds, k)} | {v['J']:.3f} [{v['J_low']:.3f}, "
                f"{v['J_high']:.3f}] | {v['dJ']:+.3f} [{v['dJ_low']:+.3f}, "
                f"{v['dJ_high']:+.3f}]{'' if ok else ' (wide)'} | {v['discordant']:.3f} "
                f"[{v['discordant_low']:.3f}, {v['discordant_high']:.3f}] | "
                f"{v['mcnemar_p']:.3g} | {int(v['n_pairs'])} | {int(v['trials_needed'])} | "
                f"{v['ks_phi_b_p']:.2g} / {v['ks_theta_p']:.2g} | {v['cost']:.3f} |")
    return "\n".join(lines) + "\n"




def _min(x) -> float:
    x = np.asarray(x, float)
    return float(np.min(x[np.isfinite(x)])) if np.isfinite(x).any() else float("nan")


def _maxabs(x) -> float:
    """The entry of largest magnitude (sign kept); NaN if none is finite."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    return float(x[np.argmax(np.abs(x))]) if len(x) else float("nan")




def _other_Ns(ds) -> list[int]:
    Ns = ds.N.values if "N" in ds.coords else [int(ds.attrs["N"])]
    return sorted({int(n) for n in Ns} - {int(ds.attrs["N"])})


def summary_table(ds, acc: dict | None) -> str:
    """Markdown: one row per setting, presets first: cost, dJ at its worst scene, the widest
    half-width, discordance, KS, overlap, the deterministic errors and the verdict."""
    d = float(ds.attrs["d"])
    others = _other_Ns(ds)
    cost_cols = "".join(f" cost (N = {n}) |" for n in others)
    lines = [f"| setting | cost (core-s, N = {ds.attrs['N']}) |{cost_cols} worst dJ [95%] "
             "(scene) | widest half-width | discordant | phi_b shift (KS p) | "
             "theta shift, deg (KS p) | overlap / d | undecided | arch threshold error | "
             "step velocity error | verdict |",
             "|---|---|" + "---|" * len(others) + "---|---|---|---|---|---|---|---|---|---|"]
    for a in order(ds):
        sid = str(ds.setting.values[a])
        m = compared(ds, a)
        r = (acc or {}).get(sid)
        det = (f"{accuracy.arch_text(r)} | {r['step_velocity']:.1e}" if r else "– | –")
        costs = "".join(f" {cost_at(ds, a, n):.2f} |" if np.isfinite(cost_at(ds, a, n))
                        else " – |" for n in others)
        if m.any():
            k = worst_scene(ds, a)
            hw, disc = ds["half_width"].values[a][m], ds["discordant"].values[a][m]
            errs = (f"{ds['dJ'].values[a][k]:+.3f} [{ds['dJ_low'].values[a][k]:+.3f}, "
                    f"{ds['dJ_high'].values[a][k]:+.3f}] ({_scene_label(ds, k)}) | "
                    f"{np.max(hw):.3f} | {np.min(disc):.2f}-{np.max(disc):.2f} | "
                    f"{_maxabs(ds['phi_b_shift'].values[a][m]):+.4f} "
                    f"({_min(ds['ks_phi_b_p'].values[a][m]):.2g}) | "
                    f"{_maxabs(ds['theta_shift'].values[a][m]):+.2f} "
                    f"({_min(ds['ks_theta_p'].values[a][m]):.2g})")
        else:
            errs = "– | – | – | – | –"
        pen = np.nanmax(ds["max_penetration"].values[a]) / d
        und = np.nanmax(ds["undecided"].values[a])
        lines.append(
            f"| {'**' + sid + '**' if is_preset(ds, sid) else sid} | {cost_at(ds, a):.3f} |"
            f"{costs} {errs} | {pen:.1e} | {und:.3f} | {det} | {verdict(ds, a)} |")
    return "\n".join(lines) + "\n"


def section(ds, acc: dict | None, vs: xr.Dataset | None = None) -> str:
    """The power study's part of paper_checks/speed_accuracy.md; ``vs``: the same jobs
    summarized against ``second_view`` (against_section)."""
    block = json.loads(ds.attrs["block"])
    w = float(ds.attrs["target_half_width"])
    margin = float(ds.attrs["equivalence_margin"])
    S = ds.sizes["scene"]
    met = [str(ds.setting.values[a]) for a in order(ds) if compared(ds, a).any()
           and np.all(ds["half_width"].values[a][compared(ds, a)] <= w + 1e-12)]
    settings_text = "; ".join(
        f"`{sid}`: " + (", ".join(f"{k} = {v}" for k, v in (spec or {}).items()) or
                        "preset paper") for sid, spec in block["settings"].items())
    out = [
        "## Presets and candidates, with power",
        "",
        "Generated by `snakemake -c2 power` (`pipeclog.studies.power`, "
        f"`pipeclog.studies.accuracy`, git "
        f"{ds.attrs.get('git_commit', '?')[:10]}; jobs from git "
        f"{', '.join(c[:10] for c in json.loads(ds.attrs['job_commits']))}). "
        f"N = {ds.attrs['N']}, d = {ds.attrs['d']} m; scenes "
        + ", ".join(_scene_label(ds, k) for k in range(S))
        + f"; trials per scene: {block['trials']} (or the setting's or the scene's own "
        "count), the same "
        "trial indices (the same initial columns) in every setting. Settings: "
        + settings_text + ". Step caps scale with dt so every setting simulates the same "
        "durations.",
        "",
        f"Verdicts (fixed before the run): **equivalent**: at every scene the 95% interval of "
        f"dJ = J - J_ref lies inside +-{margin:g}; **differs**: at some scene the exact "
        "McNemar p < 0.05/m (m: the scenes where the setting was compared; Bonferroni); "
        "otherwise **not resolved**. A scene may have its own N, trials, settings and "
        "reference (named in its label). "
        f"Precision target: half-width <= {w:g} at every scene, met by: "
        + (", ".join(f"`{m}`" for m in met) if met else "none") + ".",
        "",
        summary_table(ds, acc),
        "Columns: cost is the mean over the scenes at that N of the CPU time per trial (one "
        "thread); "
        "worst dJ is at the scene where |dJ| is largest, with Newcombe's paired interval; "
        "discordant: the range over the scenes of the share of paired trials whose outcomes "
        "differ; phi_b and theta shifts: the mean minus the reference's at the scene where "
        "it is largest in magnitude (phi_b over the paired trials, theta over the clogged "
        "trials with an arch), with the smallest two-sample Kolmogorov-Smirnov p-value over "
        "the scenes (uncorrected; at D/d = 2.7 the arch angle spreads over 0.01 deg, so a "
        "shift of 0.1 deg is a tiny p); overlap: the largest "
        "interpenetration over every trial; undecided: the largest share of undecided trials "
        "over the scenes; arch threshold error and step velocity error: below (no sampling).",
        "",
        "### What follows (rules fixed before the run)",
        "",
        f"A setting may be used for J when its verdict is **equivalent** and it passes the "
        f"deterministic checks: every arch threshold within {ARCH_TOLERANCE:g} (relative) of "
        f"its static balance, overlaps below {OVERLAP_LIMIT:.0%} of d, no undecided trial.",
        "",
        *recommend(ds, acc),
        "",
        *([against_section(vs, acc)] if vs is not None else []),
        "### Per scene",
        "",
        table(ds),
    ]
    if acc:
        out += [
            "### Errors that need no sampling",
            "",
            "`pipeclog.studies.accuracy`: "
            + "; ".join(f"**{k}**: {v}" for k, v in accuracy.COLUMNS.items())
            + ". Recorded steps: the paper preset's hardest steps (most sweeps) of an N = 50 "
            "trial (deposition and discharge) and an N = 200 deposition at D/d = 2.6, "
            "mu = 0.4, each solved again from its warm start with the setting's solver "
            "settings at the recording's dt, against our Gauss-Seidel to tol = 1e-10. The "
            "impulses of a hyperstatic bed are not unique (several force networks give the "
            "same motion): their error can be large where the velocities agree.",
            "",
            accuracy.table(acc),
        ]
    return "\n".join(out) + "\n"




def recommend(ds, acc) -> list[str]:
    """The rules (fixed before the run) applied: per setting, whether it may be used for J,
    and the cheapest candidate to ship as a preset: a setting that is not a preset, whose
    verdict is 'equivalent', that passes the deterministic checks (passes_deterministic) and
    costs less than the paper preset."""
    lines = []
    paper_cost = next((cost_at(ds, a) for a in range(ds.sizes["setting"])
                       if str(ds.setting.values[a]) == "paper"), np.inf)
    ship = []
    for a in order(ds):
        sid = str(ds.setting.values[a])
        if sid == ds.attrs["reference"]:
            continue
        v = verdict(ds, a)
        ok, why = passes_deterministic(ds, acc, a)
        lines.append(f"- `{sid}` ({cost_at(ds, a):.3f} core-s per trial): J {v}"
                     + ("" if ok else f"; fails the deterministic checks: {why}") + ".")
        if not is_preset(ds, sid) and v == "equivalent" and ok and cost_at(ds, a) < paper_cost:
            ship.append((cost_at(ds, a), sid))
    if ship:
        lines.append(f"- Shipped as a preset: `{min(ship)[1]}` (the cheapest candidate that is "
                     "equivalent to the reference, passes the deterministic checks and costs "
                     "less than `paper`).")
    else:
        lines.append("- No candidate is equivalent to the reference, passes the deterministic "
                     "checks and costs less than `paper`: no new preset.")
    return lines


def against_section(vs: xr.Dataset, acc: dict | None) -> str:
    """The same jobs paired against another setting (``second_view``: the paper preset):
    dJ per scene, and per N whether a setting may stand in for it, by the same rules."""
    ref = vs.attrs["reference"]
    S = vs.sizes["scene"]
    Ns = vs.N.values if "N" in vs.coords else np.full(S, int(vs.attrs["N"]))
    margin = float(vs.attrs["equivalence_margin"])
    w = float(vs.attrs["target_half_width"])
    rows = [a for a in order(vs) if str(vs.setting.values[a]) != ref and compared(vs, a).any()]
    head = " | ".join(_scene_label(vs, k) for k in range(S))
    lines = [
        f"### Against the `{ref}` preset",
        "",
        f"The same jobs paired against `{ref}` (what a campaign would swap for a cheaper "
        f"setting): dJ = J - J_{ref} [Newcombe paired 95%] at each scene (*wide*: half-width "
        f"above {w:g}), and the verdict at each N by the rules above with `{ref}` in place "
        "of the reference.",
        "",
        f"| setting | {head} | verdict |",
        "|---|" + "---|" * S + "---|",
    ]
    texts = []
    for a in rows:
        sid = str(vs.setting.values[a])
        cells = []
        for k in range(S):
            if not compared(vs, a)[k]:
                cells.append("–")
                continue
            hw = float(vs["half_width"].values[a, k])
            cells.append(f"{vs['dJ'].values[a, k]:+.3f} [{vs['dJ_low'].values[a, k]:+.3f}, "
                         f"{vs['dJ_high'].values[a, k]:+.3f}]"
                         + ("" if hw <= w + 1e-12 else " *wide*"))
        per_n = [(n, verdict(vs, a, Ns == n)) for n in sorted({int(x) for x in Ns})
                 if (compared(vs, a) & (Ns == n)).any()]
        lines.append(f"| {'**' + sid + '**' if is_preset(vs, sid) else sid} | "
                     + " | ".join(cells) + " | "
                     + "; ".join(f"N = {n}: {v}" for n, v in per_n) + " |")
        ok, why = passes_deterministic(vs, acc, a)
        at = ", ".join(f"N = {n}" for n, v in per_n if v == "equivalent")
        if at:
            texts.append(f"- `{sid}` ({cost_at(vs, a):.3f} core-s per trial at N = "
                         f"{vs.attrs['N']}) may stand in for `{ref}` for J at {at} (every "
                         f"interval inside +-{margin:g})"
                         + (f"; it fails the deterministic checks: {why}" if not ok else "")
                         + ".")
    if not texts:
        texts.append(f"- No setting is equivalent to `{ref}` at any N.")
    return "\n".join(lines) + "\n\n" + "\n".join(texts) + "\n"
