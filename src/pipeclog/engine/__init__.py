"""Physics only: numba kernels over plain arrays (no files, no xarray, no seeds policy).

The modules, each importing only those above it in this list:
    state.py     the state S and W, the solvers' rows and a trial's record, slot by slot
    contacts.py  detection at the predicted configuration, and the warm start
    local.py     the contact law of one contact on the packed rows; the residual
    nlgs.py      nonlinear Gauss-Seidel (the default solver)
    nncg.py      nonsmooth nonlinear conjugate gradient
    banded.py    band storage and a banded LU solve, for newton.py
    newton.py    sweeps, then a proximal Newton method
    step.py      one Moreau-Jean step: the prediction, the solver's dispatch, the update
    trial.py     the paper's protocol for one trial, and a batch of them
    soft.py      a second contact model (soft disks), in the same protocol
    spheres/     the same method for spheres in a cylinder (or confined to a plane), in the
                 same protocol, reusing the pieces above that do not depend on the dimension
"""

from pipeclog.engine.state import (
    BASE,
    CLOGGED,
    FLOWED,
    NSTATS,
    OUTCOME_NAMES,
    PROFILE_BINS,
    PROFILE_PHASES,
    STAT_NAMES,
    UNDECIDED,
    WALL_LEFT,
    WALL_RIGHT,
    grow_contacts,
    inverse_mass_and_inertia,
)
from pipeclog.engine.trial import (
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
