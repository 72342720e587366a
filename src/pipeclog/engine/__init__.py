"""Physics only: numba kernels over plain arrays (no files, no xarray, no seeds policy)."""

from pipeclog.engine.core import (
    BASE,
    WALL_LEFT,
    WALL_RIGHT,
    grow_contacts,
    inverse_mass_and_inertia,
)
from pipeclog.engine.trial import (
    CLOGGED,
    FLOWED,
    NSTATS,
    OUTCOME_NAMES,
    PROFILE_BINS,
    PROFILE_PHASES,
    STAT_NAMES,
    UNDECIDED,
    advance,
    contact_capacity,
    rescale_warm_start,
    run_batch,
    run_steps,
    run_trial,
)

__all__ = [
    "BASE", "WALL_LEFT", "WALL_RIGHT", "CLOGGED", "FLOWED", "UNDECIDED", "NSTATS",
    "OUTCOME_NAMES", "PROFILE_BINS", "PROFILE_PHASES", "STAT_NAMES", "advance",
    "contact_capacity", "grow_contacts", "inverse_mass_and_inertia", "rescale_warm_start",
    "run_batch", "run_steps", "run_trial",
]
