"""Per-trial observables of spheres in a cylinder (group "spheres"; model/spheres.py is the
scene), for the 3D study against López et al. (Phys. Rev. E 102, 010902(R), 2020). They need
``run_trials(..., keep_state=True)``; the bed's are filled for every trial, the arch's for
clogged trials only.

Inputs of a trial: ``disk[n, 8]`` (final x, y, alive, t_f, y at release, final z, x and z at
release; m), the final contacts and the bed's at the plate's removal, rows
``(i, j, n_x, n_y, n_z, f_n, |f_t|)`` (forces in N; j = -1 the tube, -3 the plate).

Definitions:

* Force-carrying contact: f_n > FORCE_EPS G, G = rho (pi d^3 / 6) g the weight of a sphere
  (the 2D rule, model/observables.py).
* The bed's inner spheres: those at rest before the release whose centre is at least one d
  above the plate and one d below the bed's top (the layers against the plate and at the free
  surface are not the packing's interior).
* Local environment of an inner sphere: its neighbours are the spheres whose centres are
  within NEIGHBOUR_RANGE d; its bond-orientational invariants q_4, q_6 (Steinhardt et al.,
  Phys. Rev. B 28, 784 (1983)), computed with the addition theorem,
  q_l = sqrt(sum_jk P_l(b_j . b_k)) / n_b over the unit bond vectors b, which are invariant
  under rotations (about the axis too); its distance rho from the axis; and n_b.
* order_S: the largest share of the inner spheres that have one environment (the same n_b,
  q_4, q_6 and rho within SAME_Q and SAME_RHO d of one sphere's). A column crystal in a
  tube has a screw symmetry that carries every sphere onto the next, so all its spheres have
  one environment (order_S near 1; near 1/k for a crystal of k kinds of site); in a
  disordered bed few share one (order_S small). Tests: a perfect helix gives 1, a random bed
  of the same density much less.
* order_q6: the mean q_6 of the inner spheres.
* bed_fn_cv, bed_fn_tail: of the force-carrying sphere-sphere contacts of the bed at the
  plate's removal, the coefficient of variation of f_n (standard deviation over mean) and
  the share above twice the mean: the width of the force distribution, in every trial.
  bed_fn_norm: those forces over the trial's mean (the distribution's samples).
* The clogging arch: spheres still in the pipe are added by height, bottom-up, each joined
  to the added spheres it touches with a force-carrying contact; a cluster blocks the tube
  when its force-carrying tube contacts surround the axis: the largest gap between their
  azimuths is at most a half-turn (so the horizontal wall forces can balance; the 2D arch's
  "left wall to right wall" is the case of two azimuths pi apart). The first cluster that
  blocks is the arch: arch_spheres its spheres, arch_wall_contacts its tube contacts,
  arch3_fn / arch3_kind its contacts' normal forces (0 sphere-sphere, 1 sphere-tube), and
  arch_sphere_x/y/z its spheres' centres (the picture of an arch).
"""

from __future__ import annotations

import numpy as np

from pipeclog.engine.spheres.state import DXREL, DZ, DZREL
from pipeclog.engine.state import DALIVE, DX, DY, DYREL

FORCE_EPS = 1e-3  # as in 2D: a contact carries force if f_n > FORCE_EPS * (one sphere's weight)
NEIGHBOUR_RANGE = 1.1  # d: neighbours of a sphere at rest (its contacts are at ~1.0 d)
SAME_Q = 0.03  # 1: two environments are one when q_4 and q_6 differ by less
SAME_RHO = 0.03  # d: ... and their distances from the axis by less
TUBE = -1
HALF_TURN = np.pi * (1.0 + 1e-9)

SCALARS = ("order_S", "order_q6", "bed_fn_cv", "bed_fn_tail")


def sphere_weight(d: float, density: float, g: float) -> float:
    """G = rho (pi d^3 / 6) g (N)."""
    return density * np.pi * d**3 / 6.0 * g


def bond_invariants(bonds: np.ndarray, ls=(4, 6)) -> np.ndarray:
    """Steinhardt's q_l of one sphere from its unit bond vectors bonds[n_b, 3] (NaN if none)."""
    nb = len(bonds)
    if nb == 0:
        return np.full(len(ls), np.nan)
    cos = np.clip(bonds @ bonds.T, -1.0, 1.0)
    out = []
    for lval in ls:
        coef = np.zeros(lval + 1)
        coef[lval] = 1.0
        s = np.polynomial.legendre.legval(cos, coef).sum()
        out.append(np.sqrt(max(s, 0.0)) / nb)
    return np.array(out)


def environments(X, d, D, inner):
    """(n_b, q_4, q_6, rho / d) of the spheres ``inner`` (indices) of a bed X[n, 3] (m)."""
    axis = np.array([0.5 * D, 0.0])
    out = np.empty((len(inner), 4))
    for k, i in enumerate(inner):
        delta = X - X[i]
        dist = np.linalg.norm(delta, axis=1)
        nb = (dist > 0.0) & (dist < NEIGHBOUR_RANGE * d)
        bonds = delta[nb] / dist[nb, None]
        q4, q6 = bond_invariants(bonds)
        rho = np.hypot(X[i, 0] - axis[0], X[i, 2] - axis[1])
        out[k] = (nb.sum(), q4, q6, rho / d)
    return out


def order_parameter(X, d, D):
    """(order_S, order_q6) of a bed X[n, 3] at rest (m); NaN with no inner sphere."""
    y = X[:, 1]
    top = y.max() + 0.5 * d
    inner = np.flatnonzero((y >= 1.5 * d) & (y <= top - 1.5 * d))
    if len(inner) == 0:
        return np.nan, np.nan
    env = environments(X, d, D, inner)
    same = ((env[:, None, 0] == env[None, :, 0])
            & (np.abs(env[:, None, 1] - env[None, :, 1]) < SAME_Q)
            & (np.abs(env[:, None, 2] - env[None, :, 2]) < SAME_Q)
            & (np.abs(env[:, None, 3] - env[None, :, 3]) < SAME_RHO))
    return float(same.sum(axis=1).max() / len(inner)), float(np.nanmean(env[:, 2]))


def bed_forces(cont_rel, G):
    """The force-carrying sphere-sphere normal forces of the bed at release (N)."""
    rows = cont_rel[cont_rel[:, 0] >= 0]
    f = rows[(rows[:, 1] >= 0) & (rows[:, 5] > FORCE_EPS * G), 5]
    return f


def find_arch(X, alive, cont, D, G):
    """The clogging arch of a final state (module docstring): (its spheres' indices, the
    rows of cont that are its contacts), or (None, None) if no cluster blocks."""
    live = np.flatnonzero(alive)
    if len(live) == 0:
        return None, None
    carrying = cont[cont[:, 5] > FORCE_EPS * G]
    pairs = carrying[carrying[:, 1] >= 0][:, :2].astype(np.int64)
    wall = carrying[carrying[:, 1] == TUBE]
    azimuth = {}
    for r in wall:
        i = int(r[0])
        azimuth.setdefault(i, []).append(np.arctan2(X[i, 2], X[i, 0] - 0.5 * D))
    neighbours = {int(i): [] for i in live}
    for a, b in pairs:
        if a in neighbours and b in neighbours:
            neighbours[a].append(b)
            neighbours[b].append(a)
    parent = {}

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    members = {}
    angles = {}
    for i in live[np.argsort(X[live, 1], kind="stable")]:
        i = int(i)
        parent[i] = i
        members[i] = [i]
        angles[i] = list(azimuth.get(i, []))
        for j in neighbours[i]:
            if j in parent:
                ri, rj = root(i), root(j)
                if ri != rj:
                    parent[rj] = ri
                    members[ri] += members.pop(rj)
                    angles[ri] += angles.pop(rj)
        r = root(i)
        if _surrounds(angles[r]):
            arch = np.array(sorted(members[r]))
            inside = np.isin(cont[:, 0], arch) & ((cont[:, 1] == TUBE) | np.isin(cont[:, 1], arch))
            rows = np.flatnonzero(inside & (cont[:, 5] > FORCE_EPS * G))
            return arch, rows
    return None, None


def _surrounds(angles) -> bool:
    """Do these azimuths (rad) leave no gap wider than a half-turn?"""
    if len(angles) < 2:
        return False
    a = np.sort(np.mod(angles, 2.0 * np.pi))
    gaps = np.diff(np.concatenate([a, [a[0] + 2.0 * np.pi]]))
    return bool(gaps.max() <= HALF_TURN)


def sphere_observables(res) -> dict[str, np.ndarray]:
    """The group's variables over a batch's trials (ragged samples flat, trial by trial)."""
    p = res.point
    G = sphere_weight(p.d, p.density, res.settings.g)
    T = len(res.trials)
    out = {k: np.full(T, np.nan) for k in SCALARS}
    out["arch_spheres"] = np.full(T, -1, np.int32)
    out["arch_wall_contacts"] = np.full(T, -1, np.int32)
    counts = {k: np.zeros(T, np.int32) for k in ("bed_contact_count", "arch_sphere_count",
                                                 "arch3_contact_count")}
    samples = {k: [] for k in ("bed_fn_norm", "arch_sphere_x", "arch_sphere_y",
                               "arch_sphere_z", "arch3_fn", "arch3_kind")}
    outcome = res.outcome
    for t in range(T):
        disk = res.disks[t]
        bed = np.column_stack([disk[:, DXREL], disk[:, DYREL], disk[:, DZREL]])
        out["order_S"][t], out["order_q6"][t] = order_parameter(bed, p.d, p.D)
        f = bed_forces(res.contacts_release[t], G)
        counts["bed_contact_count"][t] = len(f)
        if len(f):
            mean = f.mean()
            out["bed_fn_cv"][t] = f.std() / mean
            out["bed_fn_tail"][t] = float(np.mean(f > 2.0 * mean))
            samples["bed_fn_norm"].append(f / mean)
        if outcome[t] != 1:
            continue
        X = np.column_stack([disk[:, DX], disk[:, DY], disk[:, DZ]])
        cont = res.contacts[t, : res.n_contacts[t]]
        arch, rows = find_arch(X, disk[:, DALIVE] > 0.5, cont, p.D, G)
        if arch is None:
            out["arch_spheres"][t] = 0
            out["arch_wall_contacts"][t] = 0
            continue
        kind = (cont[rows, 1] < 0).astype(np.int8)
        out["arch_spheres"][t] = len(arch)
        out["arch_wall_contacts"][t] = int(kind.sum())
        counts["arch_sphere_count"][t] = len(arch)
        counts["arch3_contact_count"][t] = len(rows)
        for c, name in enumerate(("arch_sphere_x", "arch_sphere_y", "arch_sphere_z")):
            samples[name].append(X[arch, c])
        samples["arch3_fn"].append(cont[rows, 5])
        samples["arch3_kind"].append(kind)
    out.update(counts)
    for name, parts in samples.items():
        dtype = np.int8 if name == "arch3_kind" else np.float64
        out[name] = np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype)
    return out
