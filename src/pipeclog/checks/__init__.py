"""Published claims -> measured statistics -> verdicts (paper_checks/published.yaml -> report).

``run_checks(claims_path, sweep_paths)`` measures every claim of ``published.yaml`` from the
aggregated sweep datasets ``results/<name>/sweeps/{sweep}.nc`` and returns one entry per claim id:
published, measured, low, high (95% interval), verdict in {"pass", "fail", "not enough data"},
the reason, and the per-point numbers behind it. ``write_report`` writes report.md and
report.json. Command line: ``pipeclog check --sweeps results/paper/sweeps --out
paper_checks [--strict]`` (--strict: exit status 1 when any claim fails).

Dataset layout read (see variables.yaml): per-trial variables over (D_over_d, mu, N, trial),
NaN (or any value outside {0, 1, 2} for ``outcome``) where a sweep lacks a point; the ragged
arch contacts ``arch_fn``/``arch_ft``/``arch_kind``/``arch_angle`` over a flat
``arch_contact`` dimension with ``arch_contact_count`` over (D_over_d, mu, N, trial), stored in
the C order of the count's dimensions (CF contiguous ragged array). J is recomputed from
``outcome`` and ``healthy``, so a dataset without J (or with J over all trials) reads the same.

Honesty rules (documented in paper_checks/README.md): a missing sweep, coordinate or variable
gives "not enough data", never "pass"; so does a J point with fewer than ``min_trials``
decided healthy trials or more than ``max_unhealthy_share`` unhealthy / ``max_undecided_share``
undecided trials, a threshold the grid does not bracket, and an interval too wide to decide.
"""

from pipeclog.checks.claims import (
    check_claim,
    load_claims,
    open_sweeps,
    run_checks,
    sweep_files,
    verdict,
)
from pipeclog.checks.data import (
    CANONICAL,
    NED,
    VERDICTS,
    NotEnoughData,
    Source,
    canonical,
    diagnose,
    eq1_theta,
    eq8_boundary,
    index_of,
    j_points,
    resolve,
)
from pipeclog.checks.report import to_json, write_report
from pipeclog.checks.statistics import STATISTICS

__all__ = ["CANONICAL", "NED", "STATISTICS", "VERDICTS", "NotEnoughData", "Source", "canonical",
           "check_claim", "diagnose", "eq1_theta", "eq8_boundary", "index_of", "j_points",
           "load_claims", "open_sweeps", "resolve", "run_checks", "sweep_files",
           "to_json", "verdict", "write_report"]
