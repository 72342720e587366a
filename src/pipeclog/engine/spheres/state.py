"""The sphere engine's state and records, slot by slot, with shapes and units (the 2D engine's
are in engine/state.py; the two share the trial's stats layout, the outcome codes and the
obstacle ids of the plate and the walls).

Bodies are solid spheres (m = 4/3 pi R^3 rho, I = 2/5 m R^2). The pipe's axis is vertical, along
y as in 2D; a point is (x, y, z). Two scenes (the kernels' ``shape``):
    CYLINDER  the inside of a vertical cylinder of diameter D, axis x = D/2, z = 0, from y = 0
              to y = H: a zero-thickness tube, so a sphere below its lower end meets the rim
              (the circle of radius D/2 at y = 0);
    SLAB      the 2D engine's two walls x = 0 and x = D (zero-thickness, rounded lower edges,
              extruded along z), and two frictionless planes z = -zc and z = +zc: spheres
              confined to a plane, the planar reduction the tests compare with the 2D engine.
and, while present, the horizontal base plate y = base_y. An obstacle is a negative id.

S, the bodies (arrays of shape [n, 3] or [n], float64):
    X[n, 3]   centre (m)
    V[n, 3]   velocity (m/s); between the halves of a step, the free velocity
    Om[n, 3]  angular velocity (rad/s)
    rad[n]    radius (m)
    im[n]     inverse mass (1/kg)
    iI[n]     inverse moment of inertia (1/(kg m^2)), one number: a sphere is isotropic
    Xm[n, 3]  the predicted configuration X + theta h V (m): scratch of the step
    V0[n, 3]  the velocity at the step's start (m/s): scratch of the step

W, the contacts (cap rows, of which a step fills [:m]):
    ci[cap]        int64, the candidate sphere (for a pair, the lower index)
    cj[cap]        int64, the antagonist: a sphere (> ci) or an obstacle id (< 0)
    C[cap, 13]     float64, at the predicted configuration: the unit normal n (3, from the
                   antagonist to the candidate), the tangents t1, t2 (3 each; (n, t1, t2) a
                   right-handed orthonormal frame), gap (m; < 0 overlap), W_nn, W_tt (1/kg;
                   the local Delassus matrix is diag(W_nn, W_tt, W_tt), contacts.py), mu
    R[cap, 3]      float64, the impulse (r_n, r_t1, r_t2) (N s) on the candidate
    ws_cnt[n]      int64, the warm-start memory: how many contacts sphere i remembers,
    ws_j[n, WARM]  int64, their antagonists,
    ws_p[n, WARM, 3]  float64, and their last impulses as vectors in the lab frame (N s): the
                   tangent frame is rebuilt each step, so the memory keeps the vector

A trial's record (trial.run_trial):
    stats[NSTATS]    the 2D engine's layout (engine.state.STAT_NAMES), the same meaning
    disk[n, NSPHERE] (x, y, alive, t_f, y at the plate's removal, z, x and z at the
                     plate's removal) (m, 1/0, s, m, m, m, m): the 2D record's five columns,
                     then z and the rest of the bed's configuration
    cont[rows, 7]    the final contacts: (candidate, antagonist, n_x, n_y, n_z, f_n, |f_t|),
                     forces in N (the impulse over the step); cont_rel the same, of the bed
                     at the plate's removal (the deposition's last step)
"""

import numpy as np

from pipeclog._numba import jit
from pipeclog.engine.state import BASE, NDISK

CYLINDER = 0
SLAB = 1
SHAPES = ("cylinder", "slab")

# obstacle ids: the plate is the 2D engine's; the tube is one obstacle; the slab's walls keep
# the 2D ids (-1 left, -2 right) and its confining planes follow the plate
TUBE = -1
FRONT = -4  # z = -zc, normal +z
BACK = -5  # z = +zc, normal -z
N_OBSTACLES = 5  # rows n .. n + 4 of the solver's body table: id b is row n - 1 - b
assert BASE == -3

WARM_SLOTS = 16  # remembered contacts per candidate (a sphere in a pipe has at most ~12)

# C's columns and R's
C_N, C_T1, C_T2 = 0, 3, 6
C_GAP, C_WNN, C_WTT, C_MU = 9, 10, 11, 12
NC = 13

# the record of a sphere: the 2D disk record's columns, then z
DZ = NDISK
DXREL = NDISK + 1
DZREL = NDISK + 2
NSPHERE = NDISK + 3
NCONT = 7


@jit
def sphere_inverse_mass_and_inertia(rad, rho):
    """Inverse mass im[n] (1/kg) and inverse moment of inertia iI[n] (1/(kg m^2)) of solid
    spheres of radius rad[n] (m) and density rho[n] (kg/m^3): m = 4/3 pi R^3 rho, I = 2/5 m R^2."""
    mass = rho * (4.0 / 3.0) * np.pi * rad * rad * rad
    return 1.0 / mass, 2.5 / (mass * rad * rad)


@jit
def grow_contacts(W, m):
    """W with room for at least m contacts (and at least twice the rows it had); the warm-start
    memory is kept, the per-contact rows are refilled by every step."""
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_p = W
    cap = max(2 * ci.shape[0], m + m // 4)
    return (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, NC)),
            np.zeros((cap, 3)), np.empty(cap, np.int64), ws_cnt, ws_j, ws_p)


@jit
def new_contacts(n, cap):
    """An empty W for n spheres with cap contact rows."""
    return (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, NC)),
            np.zeros((cap, 3)), np.empty(cap, np.int64), np.zeros(n, np.int64),
            np.empty((n, WARM_SLOTS), np.int64), np.empty((n, WARM_SLOTS, 3)))
