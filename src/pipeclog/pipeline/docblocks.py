"""The numbers the docs quote, written from the outputs that hold them, never typed.

A doc (README.md, docs/*.md) marks each generated number or table:

    <!-- generated: verdicts -->
    ...table written from paper_checks/report.json...
    <!-- end generated -->

or inline, ``<!-- generated: timing main_command -->4 min 53 s<!-- end generated -->``.
``update`` rewrites every marked block from the committed outputs (``snakemake publish``
runs it after copying, ``pipeclog docs`` by hand); ``update(..., check=True)`` writes nothing
and returns the blocks that differ, which the test suite requires to be none.

Blocks (name and arguments after ``generated:``):

    verdicts              the checks' table: claim, published, measured [interval], verdict
    verdict-counts        '27 of 29 pass, 2 fail' (inline)
    claim ID              one claim's measured value and interval (inline)
    campaign              the archive's parts: chunks, trials, CPU hours
    campaign-total        '184,136 trials in 1,201 chunks, 18.7 CPU hours' (inline)
    timings               every timing record of paper_checks/timings/
    timing NAME           one record's wall time (inline)
    memory-regimes        is clogging memoryless, regime by regime (paper_checks/memory.json)
    memory-saving         what the memoryless law would save, where it predicts J at every N
    memory-clock          the discharge rate and how the flow time ranks with the avalanche
    filling-changes       what sequential filling changes, per d (paper_checks/filling.json)
    filling-claims        the Supplement's statements on the filling and their verdicts
    filling-phi           phi_b's range over D/d, per filling and d (inline)
    filling-drop          J at D/d = 2.73 and 2.75, per filling and d (inline)
    filling-moved         at how many pipes sequential filling moves J, below and above 2.73
    filling-order         where sequential beds order most, against the simultaneous ones
    filling-wall          the wall's friction set apart: J's change and the onset against Eq. 8
    memory-fits           the D/d whose J(N) the memoryless law fits (inline)
    spheres-claims        López et al.'s statements on spheres and their verdicts
                          (paper_checks/spheres.json)
    spheres-verdicts      the same, statement and verdict only
    spheres-ratios        J and the ordered beds at López et al.'s aspect ratios, per mu
    spheres-total         the 3D study's trials and CPU hours (inline)
"""

from __future__ import annotations

import json
import re
from collections import Counter
from pathlib import Path

from pipeclog.data import io
from pipeclog.pipeline import campaign, timings

DOCS = ("README.md", "docs/*.md", "BENCHMARKS.md")
BLOCK = re.compile(r"(<!-- generated: ([^>]*?) -->)(.*?)(<!-- end generated -->)", re.S)
REPORT = Path("paper_checks") / "report.json"
CAMPAIGN = Path("paper_checks") / "campaign"


class DocError(ValueError):
    pass


def _report(root: Path) -> dict:
    return json.loads((root / REPORT).read_text())["claims"]


def _num(x) -> str:
    return f"{x:.4g}" if isinstance(x, float) else str(x)


def _verdict_counts(root: Path) -> str:
    claims = _report(root)
    counts = Counter(r["verdict"] for r in claims.values())
    known = [v for v in ("pass", "fail", "not enough data") if counts[v]]
    order = known + sorted(set(counts) - set(known))
    words = [f"{counts[v]} {v}" for v in order]
    words[0] = f"{counts[order[0]]} of {len(claims)} {order[0]}"
    return ", ".join(words)


def _verdicts(root: Path) -> str:
    rows = ["| claim | published | measured [interval] | verdict | figure |",
            "| --- | --- | --- | --- | --- |"]
    for cid, r in _report(root).items():
        measured = (f"{_num(r['measured'])} [{_num(r['low'])}, {_num(r['high'])}]"
                    if r.get("measured") is not None else "—")
        text = r["claim"].replace("|", "\\|")
        rows.append(f"| `{cid}`: {text} | {_num(r['published'])} | {measured} | "
                    f"**{r['verdict']}** | {r.get('figure') or '—'} |")
    return "\n".join(rows)


def _claim(root: Path, cid: str) -> str:
    claims = _report(root)
    if cid not in claims:
        raise DocError(f"block 'claim {cid}': no such claim in {REPORT}; "
                       f"allowed: {', '.join(claims)}")
    r = claims[cid]
    return f"{_num(r['measured'])} [{_num(r['low'])}, {_num(r['high'])}]"


def _parts(root: Path) -> list[tuple[str, int, int, float]]:
    """(part, chunks, trials, CPU hours) of every archived part (checkpoints left out)."""
    out = []
    for p in sorted((root / CAMPAIGN).glob("*.json")):
        if p.name.endswith(".checkpoint.json"):
            continue
        index = json.loads(p.read_text())
        out.append((index["part"], *campaign.archived_totals(index)))
    return out


def _campaign_total(root: Path) -> str:
    parts = _parts(root)
    chunks, trials = sum(p[1] for p in parts), sum(p[2] for p in parts)
    cpu = sum(p[3] for p in parts)
    return f"{trials:,} trials in {chunks:,} chunks, {cpu:.1f} CPU hours"


def _campaign(root: Path) -> str:
    parts = _parts(root)
    rows = ["| part | chunks | trials | CPU hours |", "| --- | --- | --- | --- |"]
    for part, chunks, trials, cpu in parts:
        rows.append(f"| `{part}` | {chunks:,} | {trials:,} | {cpu:.2f} |")
    rows.append(f"| all {len(parts)} parts | **{sum(p[1] for p in parts):,}** | "
                f"**{sum(p[2] for p in parts):,}** | **{sum(p[3] for p in parts):.1f}** |")
    return "\n".join(rows)


def _timings(root: Path) -> str:
    rows = ["| what | wall time | user CPU | peak memory | commit, date | command |",
            "| --- | --- | --- | --- | --- | --- |"]
    for rec in timings.load(root / timings.FOLDER).values():
        rows.append(f"| {rec['what']} | {timings.minutes(rec['wall_s'])} | "
                    f"{timings.minutes(rec['user_s'])} | {rec['max_rss_kb'] / 1024:.0f} MiB | "
                    f"{rec['commit'][:7]}, {rec['date']} | `{rec['command']}` |")
    records = timings.load(root / timings.FOLDER)
    machines = sorted({r["machine"] for r in records.values()})
    return "\n".join(rows) + ("\n\nMeasured with GNU `time -v` on " + "; ".join(machines)
                              + "." if machines else "")


def _timing(root: Path, name: str) -> str:
    """One record's wall time; a record not made yet says so (a doc may name a timing
    before its first measurement, as the test command's own time must be)."""
    if not timings.NAME.fullmatch(name):
        raise DocError(f"block 'timing {name}': a record name is lower-case letters, digits "
                       "and _")
    records = timings.load(root / timings.FOLDER)
    if name not in records:
        return f"(not measured yet: no {timings.FOLDER.as_posix()}/{name}.json)"
    return timings.minutes(records[name]["wall_s"])


MEMORY = Path("paper_checks") / "memory.json"


def _memory(root: Path) -> dict:
    return json.loads((root / MEMORY).read_text())


def _memory_regimes(root: Path) -> str:
    rows = ["| regime (mu = 0.4) | D/d | points | hazard falls with the disks gone | "
            "hazard rises | pooled trend b [95%] |", "| --- | --- | --- | --- | --- | --- |"]
    for name, r in _memory(root)["regimes"].items():
        pb = r.get("pooled") or {}
        b = "—" if pb.get("b") is None else (f"{pb['b']:.2f} [{pb['low']:.2f}, "
                                             f"{pb['high']:.2f}]")
        rows.append(f"| {name} | {r['range'][0]:g} to {r['range'][1]:g} | {r['points']} | "
                    f"{r['falling']} | {r['rising']} | {b} |")
    return "\n".join(rows)


def _memory_clock(root: Path) -> str:
    import numpy as np

    pts = [p for p in _memory(root)["points"] if p.get("rate") is not None]
    rates = np.array([p["rate"] for p in pts])
    rho = np.array([p["rank_corr"] for p in pts if p.get("rank_corr") is not None])
    lo, hi = np.percentile(rates, [5, 95])
    return (f"clogged trials let {lo:.0f} to {hi:.0f} disks go a second (5th to 95th "
            f"percentile of {len(rates)} points) and their time to the clog ranks with their "
            f"avalanche (median Spearman correlation {np.median(rho):.2f})")


def _memory_saving(root: Path) -> str:
    rows = [r for r in _memory(root)["J_of_N"] if r.get("cost")]
    if not rows:
        return "at no D/d: the prediction from the largest N misses somewhere at every one"
    return "; ".join(
        f"at D/d = {r['D_over_d']:g}, {r['cost']['trials_needed']:,} trials at the largest N "
        f"({r['cost']['cpu_seconds_needed']:,.0f} CPU s) against the scan's "
        f"{r['cost']['cpu_seconds_scan']:,.0f} CPU s" for r in rows)


def _memory_fits(root: Path) -> str:
    rows = [r for r in _memory(root)["J_of_N"] if "fit" in r]
    ok = [r for r in rows if r["verdict"] == "memoryless"]
    names = ", ".join(f"{r['D_over_d']:g}" for r in ok)
    return f"{len(ok)} of the {len(rows)} D/d with clogs and without saturation ({names})"


FILLING = Path("paper_checks") / "filling.json"


def _filling(root: Path) -> dict:
    return json.loads((root / FILLING).read_text())


def _filling_changes(root: Path) -> str:
    rows = ["| d | wall friction | phi_b, mean change | J at D/d <= 2.73: mean change, mean "
            "size, points changed | J at D/d > 2.73: the same | CPU per trial, sequential "
            "over simultaneous |",
            "| --- | --- | --- | --- | --- | --- |"]

    def js(r):
        return (f"{r['mean_dJ']:+.2f}, {r['mean_abs_dJ']:.2f}, {r['significant']} of "
                f"{r['points']}")

    for c in _filling(root)["comparisons"]:
        wall = "mu_w = mu" if c["mu_w"] is None else f"mu_w = {c['mu_w']:g}"
        rows.append(f"| {c['d'] * 1e3:g} mm | {wall} | {c['all']['mean_dphi']:+.3f} | "
                    f"{js(c['below'])} | {js(c['above'])} | {c['cpu_ratio_median']:.1f} |")
    return "\n".join(rows)


def _filling_claims(root: Path) -> str:
    rows = ["| the Supplement says | verdict |", "| --- | --- |"]
    for c in _filling(root)["claims"]:
        rows.append(f"| {c['statement']} | {c['verdict']} |")
    return "\n".join(rows)


def _filling_phi(root: Path) -> str:
    out = []
    for g in _filling(root)["groups"]:
        if g["mu_w"] is None:
            phis = [p["phi_b"] for p in g["points"]]
            out.append(f"{g['filling']} at d = {g['d'] * 1e3:g} mm {min(phis):.3f} to "
                       f"{max(phis):.3f}")
    return "; ".join(out)


def _filling_drop(root: Path) -> str:
    out = []
    for g in _filling(root)["groups"]:
        if g["mu_w"] is not None:
            continue
        J = {p["D_over_d"]: p for p in g["points"]}
        if 2.73 in J and 2.75 in J:
            a, b = J[2.73], J[2.75]
            out.append(f"{g['filling']} at d = {g['d'] * 1e3:g} mm from {a['J']:.2f} to "
                       f"{b['J']:.2f}")
    return "; ".join(out)


def _filling_moved(root: Path) -> str:
    cs = [c for c in _filling(root)["comparisons"] if c["mu_w"] is None]
    b = [sum(c[k]["significant"] for c in cs) for k in ("below", "above")]
    n = [sum(c[k]["points"] for c in cs) for k in ("below", "above")]
    return (f"at {b[0]} of {n[0]} pipes with D/d <= 2.73 and {b[1]} of {n[1]} above "
            f"(both disk sizes; Newcombe 95% intervals of the change excluding 0)")


def _filling_order(root: Path) -> str:
    beds = _filling(root)["beds"]
    seq = [r for r in beds if r["filling"] == "sequential"]
    top = max(seq, key=lambda r: r["ordered_beds"])
    sim = next(r for r in beds if r["filling"] == "simultaneous"
               and r["D_over_d"] == top["D_over_d"])
    out = (f"at D/d = {top['D_over_d']:g}, {top['ordered_beds']} of {top['beds']} sequential "
           f"beds are ordered (phi_b {top['phi_b']:.3f}) against {sim['ordered_beds']} of "
           f"{sim['beds']} simultaneous ones (phi_b {sim['phi_b']:.3f})")
    if "clogs_ordered" in top:
        out += (f"; {top['clogs_ordered']} of the {top['ordered_beds']} ordered sequential "
                f"beds clog, {top['clogs_disordered']} of the "
                f"{top['beds'] - top['ordered_beds']} others")
    return out


def _filling_wall(root: Path) -> str:
    c = next((c for c in _filling(root)["claims"] if c["id"] == "filling_wall_friction"), None)
    if c is None:
        return "not run"
    m = c["measured"]
    firsts = "; ".join(f"{k}: {'none' if v is None else f'{v:g}'}"
                       for k, v in m["first_clogging_pipe"].items())
    eq8 = ", ".join(f"{v:.3f} for mu_w = {k}" for k, v in m["eq8_onset_with_mu_w"].items())
    return (f"J moves at {m['significant']} of {m['points']} points (mean |dJ| "
            f"{m['mean_abs_dJ']:.2f}, sampling alone {m['noise_abs_dJ']:.2f}); the first pipe "
            f"that clogs (Wilson lower limit above 0): {firsts}; Eq. 8 with the wall's "
            f"friction puts the onset at {eq8}")


SPHERES = Path("paper_checks") / "spheres.json"


def _spheres(root: Path) -> dict:
    return json.loads((root / SPHERES).read_text())


def _spheres_claims(root: Path) -> str:
    rows = ["| López et al. (as the paper reports them) | verdict | measured |",
            "| --- | --- | --- |"]
    for c in _spheres(root)["claims"]:
        measured = "; ".join(f"{k}: {v:.3g}" if isinstance(v, float) else f"{k}: {v}"
                             for k, v in c["measured"].items())
        rows.append(f"| {c['statement']} | {c['verdict']} | {measured} |")
    return "\n".join(rows)


def _spheres_verdicts(root: Path) -> str:
    rows = ["| López et al. (as the paper reports them) | verdict |", "| --- | --- |"]
    for c in _spheres(root)["claims"]:
        verdict = c["verdict"] if c["verdict"] != "reported" else "; ".join(
            f"{k}: {v}" for k, v in c["measured"].items())  # the answer is the measurement
        rows.append(f"| {c['statement']} | {verdict} |")
    return "\n".join(rows)


def _spheres_ratios(root: Path) -> str:
    res = _spheres(root)
    xs = res["lopez_ratios"]
    rows = ["| D/d | " + " | ".join(f"mu = {g['mu']:g}: J [95%], ordered beds"
                                    for g in res["groups"]) + " |",
            "| --- |" + " --- |" * len(res["groups"])]
    for x in xs:
        cells = []
        for g in res["groups"]:
            p = next((p for p in g["points"] if abs(p["D_over_d"] - x) < 1e-9), None)
            cells.append("—" if p is None else
                         f"{p['J']:.2f} [{p['J_low']:.2f}, {p['J_high']:.2f}], "
                         f"{p['ordered_beds']} of {p['trials']}")
        rows.append(f"| {x:g} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def _spheres_total(root: Path) -> str:
    res = _spheres(root)
    return f"{res['trials']:,} trials, {res['cpu_seconds'] / 3600:.1f} CPU hours"


# name -> (renderer(root, *args), inline)
RENDERERS = {
    "verdicts": (_verdicts, False),
    "verdict-counts": (_verdict_counts, True),
    "claim": (_claim, True),
    "campaign": (_campaign, False),
    "campaign-total": (_campaign_total, True),
    "timings": (_timings, False),
    "timing": (_timing, True),
    "memory-regimes": (_memory_regimes, False),
    "memory-fits": (_memory_fits, True),
    "memory-saving": (_memory_saving, True),
    "memory-clock": (_memory_clock, True),
    "filling-changes": (_filling_changes, False),
    "filling-claims": (_filling_claims, False),
    "filling-phi": (_filling_phi, True),
    "filling-drop": (_filling_drop, True),
    "filling-moved": (_filling_moved, True),
    "filling-order": (_filling_order, True),
    "filling-wall": (_filling_wall, True),
    "spheres-claims": (_spheres_claims, False),
    "spheres-verdicts": (_spheres_verdicts, False),
    "spheres-ratios": (_spheres_ratios, False),
    "spheres-total": (_spheres_total, True),
}


def render(spec: str, root: Path) -> str:
    """The text of the block ``spec`` ('timing main_command'), as it sits between markers."""
    name, *args = spec.split()
    if name not in RENDERERS:
        raise DocError(f"unknown generated block {name!r}; allowed: {', '.join(RENDERERS)}")
    fn, inline = RENDERERS[name]
    try:
        text = fn(Path(root), *args)
    except (OSError, KeyError, ValueError) as err:
        if isinstance(err, DocError):
            raise
        raise DocError(f"block '{spec}': its output cannot be read ({err})") from err
    return text if inline else f"\n{text}\n"


def docs(root: Path) -> list[Path]:
    root = Path(root)
    return sorted({p for pattern in DOCS for p in root.glob(pattern) if p.is_file()})


def update(root: Path = Path("."), check: bool = False, files=None) -> list[str]:
    """Rewrite every generated block of the docs under ``root`` (or of ``files``); with
    ``check`` write nothing. Returns 'file: block' for each block whose text differed."""
    root = Path(root)
    stale, writes = [], []
    for path in files if files is not None else docs(root):
        path = Path(path)
        text = path.read_text()
        if text.count("<!-- generated:") != len(BLOCK.findall(text)):
            raise DocError(f"{path}: a '<!-- generated: NAME -->' marker without its "
                           "'<!-- end generated -->'")

        def fill(m, path=path):
            new = render(m.group(2), root)
            if new != m.group(3):
                stale.append(f"{path.relative_to(root) if path.is_relative_to(root) else path}"
                             f": {m.group(2)}")
            return m.group(1) + new + m.group(4)

        out = BLOCK.sub(fill, text)
        if out != text:
            writes.append((path, out))
    if not check:  # every block rendered before any file is written: all or nothing
        for path, out in writes:
            io.write_text(out, path)
    return stale
