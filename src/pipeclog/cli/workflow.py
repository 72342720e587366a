"""Command-line entries the Snakemake rules call (SI units throughout).

    python -m pipeclog.cli simulate-chunk --d 0.01 --D-over-d 2.5 --mu 0.4 --N 40 \\
        --trials 0:50 --output results/<name>/chunks/....nc
    python -m pipeclog.cli aggregate --sweep n_scan \\
        --output results/<name>/sweeps/n_scan.nc \\
        CHUNK.nc ...
    python -m pipeclog.cli provenance FILE.nc

``main_simulate_chunk(argv)`` and ``main_aggregate(argv)`` are what ``pipeclog
simulate-chunk`` / ``pipeclog aggregate`` run. Every option is checked before any trial
runs; a bad value exits with status 2 and a message naming the option, the value and what
is allowed, and no output file is created.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys

from pipeclog.data import io
from pipeclog.model.observables import GROUPS
from pipeclog.model.protocol import DEFAULT_SEED, PipePoint
from pipeclog.pipeline import grid


def _terminate(signum, frame):  # SIGTERM -> SystemExit, so temporary files are removed
    raise SystemExit(128 + signum)


def _number(name, lo=None, hi=None, open_low=False, integer=False):
    def parse(text):
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            kind = "an integer" if integer else "a number"
            raise argparse.ArgumentTypeError(f"{name}={text!r}: must be {kind}") from None
        if (
            value != value
            or (lo is not None and (value <= lo if open_low else value < lo))
            or (hi is not None and value > hi)
        ):
            raise argparse.ArgumentTypeError(
                f"{name}={text!r} is out of range: allowed {'(' if open_low else '['}{lo}, "
                f"{hi if hi is not None else 'inf'}]"
            )
        return value

    return parse


def _trials(text):
    try:
        if ":" in text:
            a, b = (int(x) for x in text.split(":"))
        else:
            a, b = 0, int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--trials={text!r}: give START:STOP (trial indices, STOP excluded) or a count"
        ) from None
    if a < 0 or b <= a:
        raise argparse.ArgumentTypeError(f"--trials={text!r}: need 0 <= START < STOP")
    return range(a, b)


def _json_object(text):
    try:
        value = json.loads(text)
    except json.JSONDecodeError as err:
        raise argparse.ArgumentTypeError(f"{text!r} is not JSON: {err}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a JSON object")
    return value


def simulate_parser():
    p = argparse.ArgumentParser(
        prog="pipeclog simulate-chunk",
        description="Run a chunk of trials at one grid point and write one netCDF file "
        "(dimension trial; SI units).",
    )
    p.add_argument(
        "--d",
        required=True,
        type=_number("--d", 0.0, 1.0, open_low=True),
        help="disk diameter d in m (e.g. 0.01 for 10 mm)",
    )
    p.add_argument(
        "--D-over-d",
        dest="D_over_d",
        required=True,
        type=_number("--D-over-d", 1.0, 100.0, open_low=True),
        help="pipe width over disk diameter D/d (dimensionless, > 1)",
    )
    p.add_argument(
        "--mu",
        required=True,
        type=_number("--mu", 0.0, 100.0),
        help="friction coefficient, disk-disk and disk-wall (dimensionless, >= 0)",
    )
    p.add_argument(
        "--mu-w",
        dest="mu_w",
        default=None,
        type=_number("--mu-w", 0.0, 100.0),
        help="disk-wall friction if it differs from --mu, which is then disk-disk only "
        "(dimensionless, >= 0; default: --mu)",
    )
    p.add_argument(
        "--N",
        required=True,
        type=_number("--N", 1, 10**6, integer=True),
        help="number of disks, an integer from 1 to 1,000,000",
    )
    p.add_argument(
        "--dispersity",
        default=0.0,
        type=_number("--dispersity", 0.0, 0.25),
        help="relative standard deviation of the disk diameters, their mean being --d "
        "(dimensionless, 0 to 0.25; default 0: every disk of diameter d)",
    )
    p.add_argument(
        "--size-distribution",
        dest="size_distribution",
        default="uniform",
        choices=["uniform", "gaussian"],
        help="the diameters' distribution when --dispersity > 0 (default uniform)",
    )
    p.add_argument(
        "--filling",
        default="simultaneous",
        choices=["simultaneous", "sequential"],
        help="how the bed is made: the column placed at once (default, the paper's) or the "
        "disks dropped one by one from the walls' top, each once the bed is at rest",
    )
    p.add_argument(
        "--dimension",
        default=2,
        type=int,
        choices=[2, 3],
        help="2: disks between two walls (default, the paper's); 3: solid spheres in a "
        "cylinder of diameter D (d is then the spheres' diameter, N their number)",
    )
    p.add_argument(
        "--trials",
        required=True,
        type=_trials,
        help="trial indices START:STOP (STOP excluded) or a count T (= 0:T); "
        "seeds derive from the point and the index",
    )
    p.add_argument(
        "--accuracy",
        default="paper",
        choices=["fast", "paper", "fine"],
        help="engine preset (default: paper; dt 5e-4 s, tol 1e-4)",
    )
    p.add_argument(
        "--engine",
        type=_json_object,
        default={},
        help="engine overrides as a JSON object, SI units: dt (s), tol (1), "
        "max_iter (1), stop_speed (m/s), ... (see pipeclog.model.settings); or "
        '{"model": "soft", "soft": {"stiffness": 1e7, ...}} for the soft model '
        "(pipeclog.model.soft)",
    )
    p.add_argument(
        "--observables",
        nargs="+",
        default=["core"],
        choices=GROUPS,
        help="observable groups (core is always recorded)",
    )
    p.add_argument(
        "--seed",
        type=_number("--seed", 0, 2**63, integer=True),
        default=DEFAULT_SEED,
        help=f"base seed (default {DEFAULT_SEED})",
    )
    p.add_argument(
        "--threads",
        type=_number("--threads", 1, 4096, integer=True),
        default=1,
        help="numba threads for the batch (default 1)",
    )
    p.add_argument("--sweep", default="", help="sweep name (recorded in the file)")
    p.add_argument(
        "--settings-hash",
        default="",
        help="expected settings hash (the chunk directory): refuse on mismatch",
    )
    p.add_argument(
        "--from-archive",
        default="",
        help="restore the chunk from this campaign archive (pipeclog.data.archive, .npz) instead "
        "of simulating it; refused if the archived chunk's settings, seed or trials differ",
    )
    p.add_argument("--output", required=True, help="netCDF file to write (atomically)")
    return p


def _restore(a, h) -> int:
    """--from-archive: the archived chunk, checked against the options it would run with."""
    from pipeclog.data import archive

    try:
        ds = archive.restore(a.from_archive, a.output)
    except (archive.ArchiveError, io.DatasetError) as err:
        print(f"simulate-chunk: {err}", file=sys.stderr)
        return 1
    want = {"settings_hash": h, "seed": a.seed, "sweep": a.sweep}
    got = {k: ds.attrs.get(k) for k in want}
    trials = [int(t) for t in ds.trial.values]
    point = [float(ds.d), float(ds.D_over_d), float(ds.mu), int(ds.N)]
    if (got != want or trials != list(a.trials)
            or point != [a.d, a.D_over_d, a.mu, a.N]):
        print(f"simulate-chunk: {a.from_archive} holds this chunk with {got}, trials "
              f"{trials[0]}..{trials[-1]} at {point}; the options ask for {want}, trials "
              f"{a.trials[0]}..{a.trials[-1]} at {[a.d, a.D_over_d, a.mu, a.N]}",
              file=sys.stderr)
        return 1
    io.write_dataset(ds, a.output)
    print(f"{a.output}: {len(trials)} trials restored from {a.from_archive}")
    return 0


def main_simulate_chunk(argv=None) -> int:
    signal.signal(signal.SIGTERM, _terminate)
    p = simulate_parser()
    a = p.parse_args(argv)
    unknown = sorted(set(a.engine) - set(grid.ENGINE_KEYS) - {"model", "soft"})
    if unknown:
        p.error(f"--engine: unknown settings {unknown}; allowed {list(grid.ENGINE_KEYS)} "
                "and model, soft")
    sweep = {"accuracy": a.accuracy, "observables": a.observables, **a.engine}
    if a.mu_w is not None:
        sweep["mu_w"] = a.mu_w
    if a.dispersity > 0:
        sweep.update(dispersity=a.dispersity, size_distribution=a.size_distribution)
    if a.filling != "simultaneous":
        sweep["filling"] = a.filling
    if a.dimension != 2:
        sweep["dimension"] = a.dimension
    try:
        point = PipePoint(a.d, a.D_over_d, a.mu, a.N, mu_w=a.mu_w, **grid.scene_spec(sweep))
        settings = grid.engine_settings(sweep)
    except ValueError as err:
        p.error(str(err))
    h = grid.settings_hash(sweep, a.seed)
    if a.settings_hash and a.settings_hash != h:
        p.error(
            f"--settings-hash={a.settings_hash}: these options hash to {h}; the chunk "
            "would land in the wrong directory"
        )
    if a.from_archive:
        return _restore(a, h)
    from pipeclog.pipeline.chunks import (
        simulate_chunk,  # deferred: --help and bad options stay fast
    )

    argv = sys.argv[1:] if argv is None else list(argv)
    ds = simulate_chunk(
        point,
        list(a.trials),
        settings,
        sweep=a.sweep,
        seed=a.seed,
        observables=a.observables,
        threads=a.threads,
        accuracy=a.accuracy,
        settings_hash=h,
        command=["python -m pipeclog.cli simulate-chunk", *argv],
    )
    io.write_dataset(ds, a.output)
    print(
        f"{a.output}: {len(a.trials)} trials in {float(ds.wall_seconds):.2f} s wall "
        f"({float(ds.core_seconds) / len(a.trials):.3f} core-s per trial)"
    )
    return 0


def aggregate_parser():
    p = argparse.ArgumentParser(
        prog="pipeclog aggregate",
        description="Combine a sweep's chunk files into one netCDF dataset indexed by "
        "(D_over_d, mu, N, trial), with J and its Wilson 95% interval over "
        "(D_over_d, mu, N). Coordinates: d in m; D_over_d, mu, N dimensionless.",
    )
    p.add_argument("chunks", nargs="+", help="chunk netCDF files (from simulate-chunk)")
    p.add_argument("--sweep", default="", help="sweep name (recorded in the file)")
    p.add_argument(
        "--sweep-config",
        type=_json_object,
        default=None,
        help="the sweep's config block as JSON (recorded, and hashed)",
    )
    p.add_argument("--output", required=True, help="sweep netCDF file to write (atomically)")
    p.add_argument(
        "--table", default=None, help="also write J per point as a tab-separated table here"
    )
    p.add_argument(
        "--regenerate", default="",
        help="the command that remakes the file (the Snakemake target), recorded for "
        "pipeclog provenance",
    )
    return p


def main_aggregate(argv=None) -> int:
    signal.signal(signal.SIGTERM, _terminate)
    p = aggregate_parser()
    a = p.parse_args(argv)
    from pipeclog.pipeline.chunks import aggregate, summary_table

    argv = sys.argv[1:] if argv is None else list(argv)
    short = [x for x in argv if not x.endswith(".nc") or x == a.output]
    if a.regenerate:  # recorded apart, not as part of the command
        k = short.index("--regenerate")
        short = short[:k] + short[k + 2:]
    try:
        ds = aggregate(
            a.chunks,
            sweep=a.sweep,
            sweep_config=a.sweep_config,
            command=[
                "python -m pipeclog.cli aggregate",
                *short,
                f"<{len(a.chunks)} chunk files>",
            ],
            regenerate=a.regenerate,
        )
    except io.DatasetError as err:
        print(f"pipeclog aggregate: error: {err}", file=sys.stderr)
        return 1
    io.write_dataset(ds, a.output)
    if a.table:
        io.write_text(summary_table(ds), a.table)
    print(f"{a.output}: {len(a.chunks)} chunks, {int(ds.n_trials.sum())} trials")
    return 0


def main_provenance(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="pipeclog provenance", description="Print how a pipeclog netCDF file was made."
    )
    p.add_argument("file")
    a = p.parse_args(argv)
    try:
        print(io.describe_provenance(a.file))
    except io.DatasetError as err:
        print(f"pipeclog provenance: error: {err}", file=sys.stderr)
        return 1
    return 0


COMMANDS = {
    "simulate-chunk": main_simulate_chunk,
    "aggregate": main_aggregate,
    "provenance": main_provenance,
}
