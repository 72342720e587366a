"""The engine's state and records: every array a kernel passes on, slot by slot, with its shape
and units. This is the one place that names them; the kernels unpack the tuples positionally
(``x, y, vx, ... = S``), in the order of the slot constants below.

Bodies are disks of unit thickness (1 m, as LMGC90's 2D disks: masses in kg per metre of
thickness, forces in N/m). Only ``alive`` disks (``order[:nalive]``, kept sorted by height)
take part. Obstacles: two wall segments x = 0 and x = D from y = 0 to y = H, treated as
zero-thickness capsules so a disk below a wall's lower end meets its rounded corner; and, while
present, a horizontal base plate at y = base_y. A contact names an obstacle by a negative id
(WALL_LEFT, WALL_RIGHT, BASE).

S, the bodies (12 arrays of shape [n], float64):
    x, y      centre (m)
    vx, vy    velocity (m/s); between the two halves of a step, the free velocity
    w         angular velocity (rad/s, counter-clockwise)
    rad       radius (m)
    im        inverse mass 1/m (1/kg)
    iI        inverse moment of inertia 1/I (1/(kg m^2))
    xm, ym    the predicted configuration X + theta h V (m): scratch of the step
    v0x, v0y  the velocity at the step's start (m/s): scratch of the step

W, the contacts (8 arrays; cap rows, of which a step fills [:m]; ``grow_contacts`` makes room):
    ci[cap]       int64, the candidate disk (for a pair, the lower index)
    cj[cap]       int64, the antagonist: a disk (> ci) or an obstacle id (< 0)
    C[cap, 6]     float64, (n_x, n_y, gap (m), W_nn (1/kg), W_tt (1/kg), mu (1)) at the
                  predicted configuration: n the unit normal from the antagonist to the
                  candidate, gap the distance between the surfaces (< 0: overlap), W_nn and
                  W_tt the diagonal of the local Delassus matrix
    R[cap, 2]     float64, the impulse (r_n, r_t) (N s) on the candidate, in the contact frame
    perm[cap]     int64, the sweep order: the solver's row kk is contact perm[kk]
    ws_cnt[n]     int64, the warm-start memory: how many contacts disk i remembers,
    ws_j[n, WARM_SLOTS]     int64, their antagonists,
    ws_r[n, WARM_SLOTS, 2]  float64, and their last impulses (r_n, r_t) (N s)

The solvers' working rows (local.pack builds them from S and W, local.unpack writes back):
    V[n + 3, 8]   a body a row: (v_x (m/s), v_y (m/s), w (rad/s), stamp (the visit at which
                  the velocity last changed), 1/m (1/kg), R/I (1/(kg m)), R (m), 1 for a disk
                  and 0 for an obstacle); rows n, n + 1, n + 2 are the left wall, the right
                  wall and the plate (obstacle id b is row n - 1 - b), at rest with zero
                  inverse mass, so the sweep has no branch on the contact kind
    Q[m, 8]       a contact a row, in sweep order: (n_x, n_y, max(0, gap) / h (m/s), W_nn,
                  W_tt, mu, r_n (N s), r_t (N s)); a row is a cache line
    IJ[m, 2]      uint64, the rows of V of its two bodies

A step returns (m contacts, sweeps, single-contact solves, residual or stopping norm, largest
overlap (m), overflow, rng state).

A trial's record (trial.run_trial; soft.run_soft_trial fills the entries that apply):
    stats[NSTATS]  float64, indexed by the constants below (names in STAT_NAMES)
    disk[n, NDISK] float64, (x (m), y (m), alive (1/0), t_f (s), y at the plate's removal (m))
    cont[rows, 6]  float64, the final contacts: (candidate, antagonist, n_x, n_y, f_n, f_t),
                   forces in N/m (the impulse over the step); a one-row cont is a placeholder
"""

import numpy as np

from pipeclog._numba import jit

# S's slots
S_X, S_Y, S_VX, S_VY, S_W, S_RAD, S_IM, S_II, S_XM, S_YM, S_V0X, S_V0Y = range(12)
# W's slots
W_CI, W_CJ, W_C, W_R, W_PERM, W_WS_CNT, W_WS_J, W_WS_R = range(8)
# C's columns and R's
C_NX, C_NY, C_GAP, C_WNN, C_WTT, C_MU = range(6)
R_N, R_T = range(2)

WALL_LEFT = -1
WALL_RIGHT = -2
BASE = -3

WARM_SLOTS = 12  # remembered contacts per candidate disk (a disk in 2D has at most ~8)

# stats[] layout (CAP_HITS: discharge steps that hit the sweep cap; the deposition's impacts
# are counted apart in CAP_HITS_SETTLE: they do not touch the clog decision)
OUTCOME, SETTLE_STEPS, SETTLED, H_P_I, DISCHARGE_STEPS, T_END, H_P_F, REMAINING = range(8)
MAX_PEN, MAX_RES, ITER_MEAN, ITER_MAX, CAP_HITS, MAX_SPEED_END, OVERFLOW, N_CONTACTS = range(8, 16)
TOTAL_STEPS, TOTAL_ITER, CONTACT_UPDATES, T_CLOG, MAX_RES_DISCHARGE, CAP_HITS_SETTLE = range(
    16, 22
)
FINAL_CONVERGED, RELEASE_SPEED, CONTACT_SOLVES = 22, 23, 24
# then a profile of the work, counted rather than timed: the steps and the contact visits of
# each phase, by the number of sweeps the step took (bins: 1, 2-50, 51-100, 101-1000, more);
# stats[PROFILE + _PROFILE_VISITS * kind + _NBINS * phase + bin], kind 0 steps, 1 visits,
# phase 0 deposition, 1 discharge
PROFILE = 25
SWEEP_BIN_EDGES = (1, 50, 100, 1000)
PROFILE_BINS = ("1", "2-50", "51-100", "101-1000", "over-1000")
PROFILE_PHASES = ("deposition", "discharge")
_NBINS = len(PROFILE_BINS)
_PROFILE_VISITS = _NBINS * len(PROFILE_PHASES)  # offset of the visit counts after the steps
# then the largest complementarity residual of a step (local.complementarity_residual: the
# distance of the step's impulses from solving its contact problem, relative to the impulse
# scale), over every step and over the discharge's
MAX_COMPL = PROFILE + 2 * _PROFILE_VISITS
MAX_COMPL_DISCHARGE = MAX_COMPL + 1
NSTATS = MAX_COMPL + 2
STAT_NAMES = (
    "outcome", "settle_steps", "settled", "h_p_i", "discharge_steps", "t_end", "h_p_f",
    "remaining", "max_penetration", "max_residual", "iterations_mean", "iterations_max",
    "cap_hits", "max_speed_end", "overflow", "contacts_final", "total_steps",
    "total_iterations", "contact_updates", "t_clog", "max_residual_discharge",
    "cap_hits_settle", "final_converged", "release_speed", "contact_solves",
) + tuple(f"{kind}_{phase}_sweeps_{b}" for kind in ("steps", "visits")
          for phase in PROFILE_PHASES for b in PROFILE_BINS) + (
    "max_complementarity", "max_complementarity_discharge",
)

FLOWED, CLOGGED, UNDECIDED = 0, 1, 2
OUTCOME_NAMES = ("flowed", "clogged", "undecided")

# disk[] layout
DX, DY, DALIVE, DTF, DYREL = range(5)
NDISK = 5


@jit
def inverse_mass_and_inertia(rad, rho):
    """Inverse mass ``im[n]`` (1/kg) and inverse moment of inertia ``iI[n]`` (1/(kg m^2)) of
    disks of radius ``rad[n]`` (m) and density ``rho[n]`` (kg/m^3). As in LMGC90's 2D models a
    disk is a cylinder of unit thickness (1 m): m = rho pi R^2 (1 m), and its moment about its
    axis is that of a uniform disk, I = m R^2 / 2."""
    mass = rho * np.pi * rad * rad
    return 1.0 / mass, 2.0 / (mass * rad * rad)


@jit
def grow_contacts(W, m):
    """W = (ci, cj, C, R, perm, ws_cnt, ws_j, ws_r) with room for at least m contacts (and at
    least twice the rows it had); the per-disk warm-start memory is kept. The per-contact
    rows are filled afresh by every step's detection and warm start."""
    ci, cj, C, R, perm, ws_cnt, ws_j, ws_r = W
    cap = max(2 * ci.shape[0], m + m // 4)
    return (np.empty(cap, np.int64), np.empty(cap, np.int64), np.empty((cap, 6)),
            np.zeros((cap, 2)), np.empty(cap, np.int64), ws_cnt, ws_j, ws_r)
