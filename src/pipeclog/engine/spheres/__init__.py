"""The sphere engine: the 2D engine's method (Moreau-Jean, nonlinear Gauss-Seidel with its
stopping tests, rigid inelastic contacts, Coulomb friction on the exact circular cone) for
spheres with six degrees of freedom in a vertical cylinder, or confined to a plane.

The modules, each importing only those above it (and the 2D engine's shared pieces):
    state.py     the state, the contacts, the record, slot by slot; solid-sphere inertia
    contacts.py  detection (tube and rim, slab, plate, pairs) by height, and the warm start
    local.py     the contact law of one contact and its explicit solve; the residual
    nlgs.py      nonlinear Gauss-Seidel with the 2D engine's tests
    step.py      one Moreau-Jean step
    trial.py     the protocol of one trial, and a batch of them
"""

from pipeclog.engine.spheres.state import (
    CYLINDER,
    NCONT,
    NSPHERE,
    SHAPES,
    SLAB,
    sphere_inverse_mass_and_inertia,
)
from pipeclog.engine.spheres.trial import contact_capacity, run_batch, run_steps, run_trial

__all__ = ["CYLINDER", "SLAB", "SHAPES", "NCONT", "NSPHERE", "contact_capacity", "run_batch",
           "run_steps", "run_trial", "sphere_inverse_mass_and_inertia"]
