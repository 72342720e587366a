"""Per-trial observables from a batch's results, keyed by the names of variables.yaml.

``compute_observables(res, groups)`` returns a dict: per-trial arrays of shape (T,), and for
ragged groups a count variable (T,) plus flat sample arrays (CF contiguous ragged arrays: the
samples of trial t are the ``count[t]`` entries after those of trials 0..t-1).
Group "core" is always computed; "arch" and "bulk" need ``res`` run with ``keep_state=True``
and are filled for clogged trials only (NaN, -1 or a count of 0 otherwise).

Inputs of one trial: ``disk[n, 5]`` (final x, y (m), alive, t_f (s), y at release (m)) and the
final contacts ``contacts[m, 6] = (i, j, n_x, n_y, f_n, f_t)`` with j = -1 the left wall
(x = 0), -2 the right wall (x = D), -3 the base plate, forces per metre of disk thickness
(N/m), n from antagonist j to candidate i (engine/contacts.py).

Definitions (Zhou et al., Fig. 1(d), Eq. 1, Fig. 5 and the supplement):

* phi_b = N pi d^2 / (4 h_p D), the disks' area over the bed's (polydisperse: the sum of
  pi d_i^2 / 4 over the disks); for spheres in a cylinder (dimension 3) the volume fraction
  N (pi d^3 / 6) / (pi D^2 h_p / 4) (model/spheres.py). Spheres have the groups "core" and
  "spheres" (model/sphere_observables.py), not "arch" and "bulk".
* force-carrying contact: f_n > FORCE_EPS G, with G = rho pi R^2 g the weight of one disk per
  metre of thickness (of mean diameter d when polydisperse). The same test defines a
  "positive" normal force for N_f and the bulk forces, so a contact the solver left at
  round-off does not count.
* the arch closest to the bottom end: the lowest chain of force-carrying contacts that joins
  the left wall to the right wall through disks. Among all chains from a disk touching x = 0 to
  a disk touching x = D (disk-disk contacts as graph edges) it is the one whose highest disk
  centre is lowest (a bottleneck path: disks are added bottom-up until the walls connect);
  among those, the one with fewest disks, then the lowest sum of heights. For 2 < D/d < 3
  it is normally three disks (left wall disk, middle disk, right wall disk).
* its contacts: the left wall contact of its first disk, the disk-disk contacts along the
  chain, the right wall contact of its last disk (4 for a three-disk arch).
  arch_fn, arch_ft = f_n, |f_t|; arch_kind 0 disk-disk, 1 disk-wall; arch_angle the angle
  of a disk-disk contact line above the horizontal, arcsin|n_y| (NaN for wall contacts).
* theta_left / theta_right (Fig. 1(d)): the angle above the horizontal of the line from the
  wall disk's centre to its neighbour's centre in the arch (signed: negative if the neighbour
  sits lower). A symmetric three-disk arch has theta = arccos(0.5 D/d - 0.5) (Eq. 1).
* t_f: the free-flowing duration of the arch's leftmost disk (the disk touching x = 0),
  i.e. the last time after the plate's removal at which it moved faster than flow_speed.
* N_f (Fig. 5(b)): contacts per disk among the n_b disks still in the pipe (the bulk),
  counting only contacts with a positive normal force. A disk-disk contact belongs to both
  its disks, so N_f_pp = 2 C_pp / n_b and N_f_pw = C_pw / n_b; their sum is the mean number
  of force-carrying contacts of a bulk disk.
* bulk_fn: f_n of every disk-disk contact in the bulk with a positive normal force.
"""

from __future__ import annotations

import heapq

import numpy as np

from pipeclog.model import spheres
from pipeclog.model.protocol import TrialResults
from pipeclog.model.settings import QUIET_SPEED
from pipeclog.model.sphere_observables import sphere_observables

GROUPS = ("core", "arch", "bulk", "spheres")  # spheres: model/sphere_observables.py

LEFT, RIGHT, BASE = -1, -2, -3  # antagonist ids of the obstacles (engine/state.py)
FORCE_EPS = 1e-3  # a contact carries force if f_n > FORCE_EPS * (weight of one disk)
KIND_DISK, KIND_WALL = 0, 1

ARCH_SCALARS = (
    "arch_found",
    "arch_size",
    "arch_y",
    "theta_left",
    "theta_right",
    "t_f",
    "N_f_pp",
    "N_f_pw",
)
ARCH_RAGGED = ("arch_fn", "arch_ft", "arch_kind", "arch_angle")


def healthy_trials(res: TrialResults) -> np.ndarray:
    """The one definition of a healthy trial (bool per trial): the bed was quiet at release
    (largest speed below QUIET_SPEED = 1e-3 m/s), the deciding last step converged, and no
    contact list kept for the observables was cut short (``overflow``: the engine's own list
    grows as it needs, ``engine.advance``). J leaves unhealthy trials out
    (``stats.outcome_counts``).

    Why these: transient steps (impacts, the arrest of a clog) may stop at the sweep cap
    without harm, but the outcome is decided on the last step, so that one must have
    converged; a disk left rolling on the plate (a free mode of rigid disks) keeps the bed
    from reaching settle_speed, which does not matter below QUIET_SPEED."""
    return (
        (res.stat("release_speed") < QUIET_SPEED)
        & (res.stat("final_converged") > 0)
        & (res.stat("overflow") == 0)
    )


def core_observables(res: TrialResults) -> dict[str, np.ndarray]:
    p = res.point
    h_p_i = res.stat("h_p_i")
    with np.errstate(divide="ignore", invalid="ignore"):
        if p.dimension == 3:  # spheres: a volume fraction
            phi_b = spheres.phi_b(p, h_p_i)
        elif res.diameters is None:
            phi_b = p.N * np.pi * p.d**2 / (4.0 * h_p_i * p.D)
        else:  # polydisperse: the disks' own areas
            phi_b = np.pi * np.sum(res.diameters**2, axis=1) / (4.0 * h_p_i * p.D)
    healthy = healthy_trials(res)
    sizes = {} if res.diameters is None else {
        "disk_count": np.full(len(res.trials), p.N, np.int32),
        "disk_diameter": res.diameters.ravel(),
    }
    return {
        **sizes,
        "outcome": res.outcome,
        "h_p_i": h_p_i,
        "h_p_f": res.stat("h_p_f"),
        "phi_b": phi_b,
        "t_clog": res.stat("t_clog"),
        "t_end": res.stat("t_end"),
        "remaining": res.stat("remaining").astype(np.int32),
        "settle_steps": res.stat("settle_steps").astype(np.int32),
        "discharge_steps": res.stat("discharge_steps").astype(np.int32),
        "settled": res.stat("settled").astype(np.int8),
        "max_penetration": res.stat("max_penetration"),
        "max_residual": res.stat("max_residual"),
        "max_complementarity": res.stat("max_complementarity"),
        "max_complementarity_discharge": res.stat("max_complementarity_discharge"),
        "cap_hits": res.stat("cap_hits").astype(np.int32),
        "iterations_mean": res.stat("iterations_mean"),
        "iterations_max": res.stat("iterations_max").astype(np.int32),
        "max_speed_end": res.stat("max_speed_end"),
        "final_converged": res.stat("final_converged").astype(np.int8),
        "release_speed": res.stat("release_speed"),
        "healthy": healthy.astype(np.int8),
    }


def disk_weight(d: float, density: float, g: float) -> float:
    """G = rho pi R^2 g: weight of one disk per metre of thickness (N/m)."""
    return density * np.pi * (0.5 * d) ** 2 * g


# ---------------------------------------------------------------- the arch of one state
def find_arch(x, y, alive, contacts, G, eps=FORCE_EPS):
    """The lowest left-wall-to-right-wall chain of force-carrying contacts (module docstring).

    ``x[n], y[n]`` (m), ``alive[n]`` (bool), ``contacts[m, 6]``, ``G`` (N/m). Returns None if
    no chain spans the pipe, else a dict: ``disks`` (chain from the left wall to the right
    wall), ``contacts`` (row indices into ``contacts``, in chain order), ``kind``.
    """
    alive = np.asarray(alive, bool)
    c = np.asarray(contacts, float).reshape(-1, 6)
    if len(c) == 0:
        return None
    ci = c[:, 0].astype(np.int64)
    cj = c[:, 1].astype(np.int64)
    carry = c[:, 4] > eps * G
    ok_i = alive[ci]
    ok_j = np.where(cj >= 0, alive[np.maximum(cj, 0)], True)
    carry &= ok_i & ok_j
    left = {int(ci[k]): k for k in np.flatnonzero(carry & (cj == LEFT))}
    right = {int(ci[k]): k for k in np.flatnonzero(carry & (cj == RIGHT))}
    if not left or not right:
        return None
    edges: dict[int, list[tuple[int, int]]] = {}
    for k in np.flatnonzero(carry & (cj >= 0)):
        a, b = int(ci[k]), int(cj[k])
        edges.setdefault(a, []).append((b, k))
        edges.setdefault(b, []).append((a, k))

    # bottleneck height: add disks bottom-up (union-find) until a left disk meets a right disk
    nodes = sorted(set(edges) | set(left) | set(right), key=lambda i: (y[i], i))
    parent = {}

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    has_l, has_r = {}, {}  # per union-find root: holds a left / right wall disk
    y_cut = None
    for i in nodes:
        parent[i] = i
        has_l[i], has_r[i] = i in left, i in right
        for b, _ in edges.get(i, ()):
            if b in parent:
                ra, rb = root(i), root(b)
                if ra != rb:
                    parent[rb] = ra
                    has_l[ra] |= has_l[rb]
                    has_r[ra] |= has_r[rb]
        r = root(i)
        if has_l[r] and has_r[r]:
            y_cut = y[i]
            break
    if y_cut is None:
        return None

    # fewest disks, then lowest sum of heights, among chains below the cut (Dijkstra)
    allowed = set(parent)
    best = {}
    heap = []
    for a in left:
        if a in allowed:
            cost = (1, y[a])
            best[a] = cost
            heapq.heappush(heap, (cost, a, (a,), (left[a],)))
    while heap:
        cost, a, path, cpath = heapq.heappop(heap)
        if best.get(a) != cost:
            continue
        if a in right:
            disks = list(path)
            rows = list(cpath) + [right[a]]
            kind = [KIND_WALL] + [KIND_DISK] * (len(rows) - 2) + [KIND_WALL]
            return dict(disks=disks, contacts=rows, kind=kind)
        for b, k in edges.get(a, ()):
            if b not in allowed or b in path:
                continue
            nc = (cost[0] + 1, cost[1] + y[b])
            if b not in best or nc < best[b]:
                best[b] = nc
                heapq.heappush(heap, (nc, b, path + (b,), cpath + (k,)))
    return None


def arch_angles(x, y, disks):
    """theta on the left and right wall sides (rad): wall disk centre to its arch neighbour."""
    if len(disks) < 2:
        return np.nan, np.nan
    a, b = disks[0], disks[1]
    th_l = np.arctan2(y[b] - y[a], abs(x[b] - x[a]))
    a, b = disks[-1], disks[-2]
    th_r = np.arctan2(y[b] - y[a], abs(x[b] - x[a]))
    return float(th_l), float(th_r)


def bulk_contacts(alive, contacts, G, eps=FORCE_EPS):
    """Indices of disk-disk and disk-wall contacts with a positive normal force in the bulk."""
    c = np.asarray(contacts, float).reshape(-1, 6)
    alive = np.asarray(alive, bool)
    ci = c[:, 0].astype(np.int64)
    cj = c[:, 1].astype(np.int64)
    pos = (c[:, 4] > eps * G) & alive[ci]
    pp = pos & (cj >= 0)
    pp[pp] &= alive[cj[pp]]
    pw = pos & ((cj == LEFT) | (cj == RIGHT))
    return np.flatnonzero(pp), np.flatnonzero(pw)


def trial_arch_bulk(disk, contacts, G):
    """Arch and bulk observables of one final state: (scalars dict, arch rows, bulk f_n)."""
    x, y, tf = disk[:, 0], disk[:, 1], disk[:, 3]
    alive = disk[:, 2] > 0.5
    c = np.asarray(contacts, float).reshape(-1, 6)
    nb = int(alive.sum())
    pp, pw = bulk_contacts(alive, c, G)
    s = dict(
        arch_found=0,
        arch_size=-1,
        arch_y=np.nan,
        theta_left=np.nan,
        theta_right=np.nan,
        t_f=np.nan,
        N_f_pp=np.nan,
        N_f_pw=np.nan,
    )
    if nb > 0 and len(c) > 0:
        s["N_f_pp"] = 2.0 * len(pp) / nb
        s["N_f_pw"] = len(pw) / nb
    arch = find_arch(x, y, alive, c, G) if nb > 0 else None
    rows = np.zeros((0, 4))
    if arch is not None:
        disks = arch["disks"]
        s["arch_found"] = 1
        s["arch_size"] = len(disks)
        s["arch_y"] = float(np.min(y[disks]))
        s["theta_left"], s["theta_right"] = arch_angles(x, y, disks)
        leftmost = disks[int(np.argmin(x[disks]))]
        s["t_f"] = float(tf[leftmost])
        r = c[arch["contacts"]]
        kind = np.asarray(arch["kind"], float)
        angle = np.where(kind == KIND_DISK, np.arcsin(np.clip(np.abs(r[:, 3]), 0, 1)), np.nan)
        rows = np.column_stack([r[:, 4], np.abs(r[:, 5]), kind, angle])
    return s, rows, c[pp, 4]


def arch_bulk_observables(res: TrialResults, groups) -> dict[str, np.ndarray]:
    p = res.point
    G = disk_weight(p.d, p.density, res.settings.g)
    T = len(res.trials)
    scal = {k: np.full(T, np.nan) for k in ARCH_SCALARS}
    scal["arch_found"] = np.zeros(T, np.int8)
    scal["arch_size"] = np.full(T, -1, np.int32)
    arch_count = np.zeros(T, np.int32)
    bulk_count = np.zeros(T, np.int32)
    arch_rows, bulk_rows = [], []
    outcome = res.outcome
    for t in range(T):
        if outcome[t] != 1:
            continue
        s, rows, fn = trial_arch_bulk(res.disks[t], res.contacts[t, : res.n_contacts[t]], G)
        for k, v in s.items():
            scal[k][t] = v
        arch_count[t] = len(rows)
        bulk_count[t] = len(fn)
        arch_rows.append(rows)
        bulk_rows.append(fn)
    out = {}
    if "arch" in groups:
        out.update(scal)
        rows = np.concatenate(arch_rows) if arch_rows else np.zeros((0, 4))
        out["arch_contact_count"] = arch_count
        out["arch_fn"] = rows[:, 0].copy()
        out["arch_ft"] = rows[:, 1].copy()
        out["arch_kind"] = rows[:, 2].astype(np.int8)
        out["arch_angle"] = rows[:, 3].copy()
    if "bulk" in groups:
        out["bulk_contact_count"] = bulk_count
        out["bulk_fn"] = np.concatenate(bulk_rows) if bulk_rows else np.zeros(0)
    return out


def compute_observables(res: TrialResults, groups=("core",)) -> dict[str, np.ndarray]:
    groups = set(groups) | {"core"}
    unknown = groups - set(GROUPS)
    if unknown:
        raise ValueError(f"observables {sorted(unknown)}: allowed {list(GROUPS)}")
    out = core_observables(res)
    extra = groups - {"core", "spheres"}
    if res.point.dimension == 3 and extra:
        raise ValueError(f"observables {sorted(extra)}: spheres (dimension 3) have the "
                         "groups core and spheres")
    if res.point.dimension == 2 and "spheres" in groups:
        raise ValueError("observables ['spheres']: for spheres (dimension 3) only")
    if "spheres" in groups:
        if res.disks is None:
            raise ValueError("observables 'spheres' need run_trials(..., keep_state=True)")
        out.update(sphere_observables(res))
    if extra:
        if res.disks is None:
            raise ValueError("observables 'arch'/'bulk' need run_trials(..., keep_state=True)")
        out.update(arch_bulk_observables(res, groups))
    return out
