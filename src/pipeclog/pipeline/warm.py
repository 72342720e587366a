"""Compile the engine's kernels once, before the workflow's jobs fan out.

numba compiles a kernel on its first call and keeps it in the on-disk cache
(:mod:`pipeclog._numba`); without this step the first simulate jobs, started together,
would each compile the same kernels at once. :func:`warm` runs one small trial of every kind
of work the config's sweeps ask for (rigid or soft contacts, equal or polydisperse disks,
with the observables they record), which compiles what those jobs call, or loads it from the
cache in about a second when it is already there.
"""

from __future__ import annotations

import time

from pipeclog.pipeline import grid


def kinds(config: dict) -> list[dict]:
    """The distinct kinds of simulation the config's sweeps run: one dict a kind, with
    ``model`` (rigid or soft), the ``sizes`` keywords (dispersity) and ``observables``, and
    ``dimension`` 3 for spheres. The filling is no kind of its own: both fillings run the
    same compiled kernels."""
    out = []
    for sweep in config.get("sweeps", {}).values():
        kind = {"model": sweep.get("model", "rigid"), "sizes": grid.size_spec(sweep),
                "observables": grid.observables(sweep)}
        if int(sweep.get("dimension", 2) or 2) == 3:
            kind["dimension"] = 3  # spheres: kernels of their own
        if kind not in out:
            out.append(kind)
    return out


def warm(config: dict, log=print) -> float:
    """One 10-disk trial of each kind the config runs; the seconds taken."""
    return warm_kinds(kinds(config), log)


def warm_kinds(kinds_list, log=print) -> float:
    """One 10-disk trial of each kind (fast preset for rigid contacts); the seconds taken."""
    from pipeclog.model.protocol import PipePoint
    from pipeclog.model.settings import preset
    from pipeclog.pipeline.chunks import simulate_chunk

    t0 = time.perf_counter()
    for kind in kinds_list:
        point = PipePoint(0.01, 2.6, 0.4, 10, **kind["sizes"],
                          **({"dimension": 3} if kind.get("dimension") == 3 else {}))
        sweep = {"model": kind["model"]}
        settings = grid.engine_settings(sweep) if kind["model"] == "soft" else preset("fast")
        t = time.perf_counter()
        simulate_chunk(point, 1, settings, observables=kind["observables"], threads=1)
        log(f"{'spheres, ' if kind.get('dimension') == 3 else ''}"
            f"{kind['model']} contacts, sizes {kind['sizes'] or 'equal'}, observables "
            f"{' '.join(kind['observables'])}: {time.perf_counter() - t:.1f} s")
    return time.perf_counter() - t0
