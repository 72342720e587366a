"""A sphere engine step as an explicit contact problem u = W r + q (for the tests of the local
Delassus blocks and the Siconos fc3d cross-check): W assembled from the contact Jacobian H,
column by column, by the engine's own local velocity on unit body velocities, and the body
masses (W = H M^-1 H^T); q the local velocity of the free velocities plus the gap term."""

import numpy as np

from pipeclog.engine.spheres.local import natural_map_terms, pack, packed_velocity
from pipeclog.engine.spheres.state import N_OBSTACLES, new_contacts
from pipeclog.engine.spheres.step import predict
from pipeclog.engine.spheres.trial import contact_capacity, new_state


def step_problem(X, Vel, rad, im, iI, p, shape=0, zc=0.0, has_base=True):
    """(W [3m, 3m], q [3m], mu [m], the packed rows (V, Q, IJ), the state S after the step's
    prediction, its contacts, their order, m) of one step from centres X, velocities Vel."""
    n = len(X)
    S = new_state(np.asarray(X, float), rad, im, iI)
    S[1][:] = Vel
    Wc = new_contacts(n, contact_capacity(n))
    order = np.argsort(S[0][:, 1])
    m, _, _ = predict(S, Wc, order, n, has_base, p, shape, zc)
    ci, cj, C = Wc[0], Wc[1], Wc[2]
    perm = np.empty(m, np.int64)
    V, Q, IJ = pack(m, ci, cj, C, np.zeros((m, 3)), perm, S[1], S[2], rad, im, iI, order, n,
                    p.dt, 0)
    q = np.empty(3 * m)
    for k in range(m):
        u = packed_velocity(Q, V, k, IJ[k, 0], IJ[k, 1])
        q[3 * k:3 * k + 3] = (u[0] + Q[k, 9], u[1], u[2])
    H = np.zeros((3 * m, 6 * n))
    for b in range(n):
        for c in range(6):
            Vu = V.copy()
            Vu[:, :6] = 0.0
            Vu[b, c] = 1.0
            for k in range(m):
                H[3 * k:3 * k + 3, 6 * b + c] = packed_velocity(Q, Vu, k, IJ[k, 0], IJ[k, 1])
    minv = np.column_stack([im, im, im, iI, iI, iI]).ravel()
    W = H @ (minv[:, None] * H.T)
    assert V.shape[0] == n + N_OBSTACLES
    return W, q, Q[:, 12].copy(), (V, Q, IJ), S, Wc, order, m


def residual(W, q, mu, r, gh):
    """The natural-map residual of impulses r on u = W r + q, relative to the impulse scale
    (the engine's measure, rho = 1 / W_nn a contact)."""
    u = W @ r + q
    se = sr = 0.0
    for k in range(len(mu)):
        s = slice(3 * k, 3 * k + 3)
        e2, r2 = natural_map_terms(*r[s], *u[s], mu[k], 1.0 / W[3 * k, 3 * k], gh)
        se += e2
        sr += r2
    return float(np.sqrt(se / sr)) if sr > 0 else 0.0
