"""Mutation check of the physics tests: deliberate physics errors, each applied to a copy of
the package, must each make the physics tests fail.

A mutant is a list of text substitutions in src/pipeclog/engine/ (each must match exactly once,
so a refactor that moves or rewrites the line stops this script instead of silently turning
the mutant into a no-op) and the tests written for what it breaks (its killers). For each
mutant the package is copied to a temporary folder, mutated, and the killers run against the
copy (PYTHONPATH to it, its own NUMBA_CACHE_DIR); the mutant is killed when every one of its
killer tests fails. The unmutated copy runs first and must pass them all, or every kill would
mean nothing.

    python tests/mutation/run_mutants.py            # killers only, kernels as plain Python
    python tests/mutation/run_mutants.py --full     # all of tests/physics against each mutant
    python tests/mutation/run_mutants.py --jit      # compiled kernels (a compile per mutant)
    python tests/mutation/run_mutants.py friction_sign gap_sign     # some mutants only

By default the kernels run as plain Python (NUMBA_DISABLE_JIT=1): the same arithmetic without
a compile of each mutant (about 30 s each); the killer tests are small enough for it. Exit
status 0 when every mutant is killed, 1 otherwise. tests/README.md keeps the last result.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DYN = "tests/physics/test_dynamics.py"
SOLVER = "tests/physics/test_solver.py"
# where the mutated lines live (under src/pipeclog)
STATE = "engine/state.py"
CONTACTS = "engine/contacts.py"
LOCAL = "engine/local.py"
NLGS = "engine/nlgs.py"
STEP = "engine/step.py"
TRIAL = "engine/trial.py"
SPH = "tests/physics/test_spheres_mechanics.py"
SPH_STATE = "engine/spheres/state.py"
SPH_CONTACTS = "engine/spheres/contacts.py"
SPH_LOCAL = "engine/spheres/local.py"
SPH_ROLL = f"{SPH}::test_sliding_sphere_ends_rolling_at_five_sevenths_of_its_speed"
SPH_CONE = f"{SPH}::test_the_single_contact_solve_is_exact_on_the_circular_cone"

# name: (what it breaks, [(file under src/pipeclog, old, new)], [killer test node ids])
MUTANTS = {
    "friction_sign": (
        "the tangential impulse pushes along the slip instead of against it",
        [(LOCAL, "    rt = -utf / wt\n", "    rt = utf / wt\n")],
        [f"{DYN}::test_sliding_disk_ends_rolling_at_two_thirds_of_its_speed",
         f"{DYN}::test_impact_of_two_disks_matches_rigid_body_mechanics"],
    ),
    "inertia_factor": (
        "moment of inertia m R^2 instead of m R^2 / 2",
        [(STATE, "return 1.0 / mass, 2.0 / (mass * rad * rad)",
          "return 1.0 / mass, 1.0 / (mass * rad * rad)")],
        [f"{DYN}::test_sliding_disk_ends_rolling_at_two_thirds_of_its_speed",
         f"{DYN}::test_impact_of_two_disks_matches_rigid_body_mechanics",
         "tests/physics/test_contacts.py::test_broad_phase_finds_exactly_the_brute_force_contacts"],
    ),
    "theta_swap": (
        "positions updated with theta and 1 - theta swapped",
        [(STEP, "x[i] += h * ((1.0 - th) * v0x[i] + th * vx[i])",
          "x[i] += h * (th * v0x[i] + (1.0 - th) * vx[i])"),
         (STEP, "y[i] += h * ((1.0 - th) * v0y[i] + th * vy[i])",
          "y[i] += h * (th * v0y[i] + (1.0 - th) * vy[i])")],
        [f"{DYN}::test_free_fall_is_the_exact_discrete_theta_solution"],
    ),
    "end_velocity_update": (
        "positions updated with the end-of-step velocity only",
        [(STEP, "x[i] += h * ((1.0 - th) * v0x[i] + th * vx[i])", "x[i] += h * vx[i]"),
         (STEP, "y[i] += h * ((1.0 - th) * v0y[i] + th * vy[i])", "y[i] += h * vy[i]")],
        [f"{DYN}::test_free_fall_is_the_exact_discrete_theta_solution",
         f"{DYN}::test_sliding_disk_moves_by_the_exact_discrete_theta_solution"],
    ),
    "theta_swap_x": (
        "the horizontal position updated with theta and 1 - theta swapped (free fall sees y only)",
        [(STEP, "x[i] += h * ((1.0 - th) * v0x[i] + th * vx[i])",
          "x[i] += h * (th * v0x[i] + (1.0 - th) * vx[i])")],
        [f"{DYN}::test_sliding_disk_moves_by_the_exact_discrete_theta_solution"],
    ),
    "wall_mu": (
        "the wall contacts take the disk-disk friction mu_p instead of mu_w",
        [(CONTACTS, "wn_wall, wt_wall, p.mu_w)", "wn_wall, wt_wall, p.mu_p)")],
        [f"{DYN}::test_bare_arch_threshold_of_the_contact_that_binds"],
    ),
    "plate_mu": (
        "the plate contact takes the wall friction mu_w instead of mu_b",
        [(CONTACTS, "wn_wall, wt_wall, p.mu_b)", "wn_wall, wt_wall, p.mu_w)")],
        [f"{DYN}::test_sliding_disk_ends_rolling_at_two_thirds_of_its_speed"],
    ),
    "disk_mu": (
        "the disk-disk contacts take the wall friction mu_w instead of mu_p",
        [(CONTACTS, "dx / dist, dyy / dist, gap, wn, wt, p.mu_p)",
          "dx / dist, dyy / dist, gap, wn, wt, p.mu_w)"),
         (CONTACTS, " " * 33 + "p.mu_p)", " " * 33 + "p.mu_w)")],
        [f"{DYN}::test_bare_arch_threshold_of_the_contact_that_binds",
         f"{DYN}::test_impact_of_two_disks_matches_rigid_body_mechanics"],
    ),
    "gap_sign": (
        "the gap term of the contact law with the wrong sign (an open gap pushes apart)",
        [(LOCAL, "target = unf + Q[k, 2]", "target = unf - Q[k, 2]")],
        [f"{DYN}::test_disk_above_the_plate_falls_freely_until_the_gap_closes_and_never_rebounds"],
    ),
    "wtt_pair_no_rotation": (
        "Delassus W_tt of a disk pair without the rotational terms R^2 / I",
        [(CONTACTS, "wt = wn + ri * ri * iI[i] + rad[j] * rad[j] * iI[j]", "wt = wn")],
        [f"{DYN}::test_impact_of_two_disks_matches_rigid_body_mechanics"],
    ),
    "wtt_obstacle_no_rotation": (
        "Delassus W_tt of a wall or plate contact without the rotational term R^2 / I",
        [(CONTACTS, "wt_wall = im[i] + ri * ri * iI[i]", "wt_wall = im[i]")],
        [f"{DYN}::test_sliding_disk_ends_rolling_at_two_thirds_of_its_speed"],
    ),
    "force_free_exit_unchecked": (
        "a sweep ending with every impulse zero is taken as converged although it changed "
        "impulses (a stale warm start hid a closing contact)",
        [(NLGS, "        elif not loaded and not changed:\n", "        elif not loaded:\n"),
         (NLGS, "err = 1.0 if changed else 0.0  # the change is all", "err = 0.0  #")],
        [f"{SOLVER}::test_stale_warm_impulse_that_opens_a_closing_contact_is_not_converged",
         f"{SOLVER}::test_pyramid_step_with_a_stale_warm_impulse_matches_the_cold_start"],
    ),
    "warm_start_dropped": (
        "contacts found again start from zero impulse (no force memory)",
        [(CONTACTS, "for s in range(ws_cnt[i]):", "for s in range(0):")],
        [f"{DYN}::test_arch_survives_the_plate_removal_only_through_its_force_memory"],
    ),
    "cold_start_forced": (
        "the force memory is always forgotten at the plate's removal",
        [(TRIAL, "    if p.cold_start:\n", "    if True:\n")],
        [f"{DYN}::test_arch_survives_the_plate_removal_only_through_its_force_memory"],
    ),
    "cold_start_ignored": (
        "the cold-start setting does nothing",
        [(TRIAL, "    if p.cold_start:\n", "    if False:\n")],
        [f"{DYN}::test_arch_survives_the_plate_removal_only_through_its_force_memory"],
    ),
    # the sphere engine (engine/spheres)
    "sphere_friction_sign": (
        "spheres: the tangential impulse pushes along the slip",
        [(SPH_LOCAL, "    rt1 = -(ut1 - wt * Q[k, 14]) / wt\n    rt2 = -(ut2 - wt * Q[k, 15]) / wt",
          "    rt1 = (ut1 - wt * Q[k, 14]) / wt\n    rt2 = (ut2 - wt * Q[k, 15]) / wt")],
        [SPH_ROLL, SPH_CONE],
    ),
    "sphere_inertia_shell": (
        "spheres: the moment of inertia of a hollow shell, 2/3 m R^2, not a solid sphere's",
        [(SPH_STATE, "return 1.0 / mass, 2.5 / (mass * rad * rad)",
          "return 1.0 / mass, 1.5 / (mass * rad * rad)")],
        [SPH_ROLL, f"{SPH}::test_inertia_is_a_solid_spheres"],
    ),
    "sphere_pyramid": (
        "spheres: Coulomb's cone replaced by a pyramid (each tangential component clamped)",
        [(SPH_LOCAL, "        rt1 = rt1 / norm * lim\n        rt2 = rt2 / norm * lim",
          "        rt1 = min(max(rt1, -lim), lim)\n        rt2 = min(max(rt2, -lim), lim)")],
        [SPH_CONE, SPH_ROLL],
    ),
    "sphere_spin_sign": (
        "spheres: the candidate's spin turned the wrong way by a tangential impulse",
        [(SPH_LOCAL, "    V[i, 3] -= V[i, 8] * cx\n    V[i, 4] -= V[i, 8] * cy\n"
          "    V[i, 5] -= V[i, 8] * cz",
          "    V[i, 3] += V[i, 8] * cx\n    V[i, 4] += V[i, 8] * cy\n"
          "    V[i, 5] += V[i, 8] * cz")],
        [SPH_ROLL],
    ),
    "sphere_no_rim": (
        "spheres: the tube without its lower end (no rim: the wall goes on below y = 0)",
        [(SPH_CONTACTS, "        py = min(max(yi, 0.0), p.H)\n", "        py = yi\n")],
        [f"{SPH}::test_below_the_end_a_sphere_meets_the_rim"],
    ),
    "sphere_tube_normal": (
        "spheres: the tube's normal points out of the pipe",
        [(SPH_CONTACTS, "_add(C, ci, cj, m, i, TUBE, dr * ex / (rho * dist), dy / dist,",
          "_add(C, ci, cj, m, i, TUBE, -dr * ex / (rho * dist), dy / dist,")],
        [f"{SPH}::test_tube_contact_is_at_the_nearest_wall_point"],
    ),
}


def mutate(src: Path, subs) -> None:
    for rel, old, new in subs:
        path = src / "pipeclog" / rel
        text = path.read_text()
        count = text.count(old)
        if count != 1:
            raise SystemExit(f"run_mutants: {old!r} occurs {count} times in {rel}, not once: "
                             "update the mutant to the engine's current source")
        path.write_text(text.replace(old, new))


def run_tests(src: Path, tests, jit: bool, cache: Path, timeout: float):
    """(pytest exit status, failed node ids without parameters, seconds, output tail); exit
    status None when the run took longer than ``timeout`` seconds."""
    env = {**os.environ, "PYTHONPATH": str(src), "NUMBA_CACHE_DIR": str(cache),
           "NUMBA_NUM_THREADS": "1"}
    env.pop("NUMBA_DISABLE_JIT", None)
    if not jit:
        env["NUMBA_DISABLE_JIT"] = "1"
    t0 = time.perf_counter()
    try:
        out = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-rf", "-p", "no:cacheprovider", *tests],
            cwd=REPO, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, [], time.perf_counter() - t0, f"timed out after {timeout:.0f} s"
    seconds = time.perf_counter() - t0
    failed = sorted({re.sub(r"\[.*$", "", line.split()[1])
                     for line in out.stdout.splitlines() if line.startswith("FAILED ")})
    return out.returncode, failed, seconds, (out.stdout + out.stderr)[-3000:]


def copy_package(tmp: Path, name: str) -> Path:
    src = tmp / name / "src"
    shutil.copytree(REPO / "src" / "pipeclog", src / "pipeclog",
                    ignore=shutil.ignore_patterns("__pycache__"))
    return src


def check_imports_copy(src: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(src), "NUMBA_DISABLE_JIT": "1"}
    where = subprocess.run([sys.executable, "-c", "import pipeclog; print(pipeclog.__file__)"],
                           env=env, capture_output=True, text=True, check=True).stdout.strip()
    if not Path(where).resolve().is_relative_to(src.resolve()):
        raise SystemExit(f"run_mutants: the tests would import {where}, not the copy in {src}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mutants", nargs="*", help=f"some of {', '.join(MUTANTS)} (default: all)")
    ap.add_argument("--full", action="store_true", help="run all of tests/physics per mutant")
    ap.add_argument("--jit", action="store_true",
                    help="compiled kernels (a compile per mutant; use it with --full, where a "
                    "mutant whose solve no longer converges is slow as plain Python)")
    ap.add_argument("--timeout", type=float, default=600.0,
                    help="seconds per mutant's test run; past it the mutant is not killed")
    args = ap.parse_args(argv)
    names = args.mutants or list(MUTANTS)
    unknown = set(names) - set(MUTANTS)
    if unknown:
        ap.error(f"unknown mutant(s) {sorted(unknown)}: allowed {list(MUTANTS)}")
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="pipeclog-mutants-") as tmp:
        tmp = Path(tmp)
        killers = sorted({k for n in names for k in MUTANTS[n][2]})
        base = copy_package(tmp, "unmutated")
        check_imports_copy(base)
        rc, failed, sec, tail = run_tests(base, ["tests/physics"] if args.full else killers,
                                          args.jit, tmp / "unmutated" / "numba", args.timeout)
        print(f"unmutated copy: exit {rc}, {len(failed)} failed, {sec:.0f} s", flush=True)
        if rc != 0:
            print(tail)
            print("run_mutants: the tests fail on the unmutated engine; nothing to measure")
            return 2
        survived = []
        for name in names:
            why, subs, kill = MUTANTS[name]
            src = copy_package(tmp, name)
            mutate(src, subs)
            # each mutant runs its own killers (or everything, with --full)
            rc, failed, sec, tail = run_tests(src, ["tests/physics"] if args.full else kill,
                                              args.jit, tmp / name / "numba", args.timeout)
            killed_by = [k for k in kill if k in failed]
            killed = rc == 1 and len(killed_by) == len(kill)
            # a run past the timeout is not a kill (a hang is not a failing test): it needs a
            # killer that fails fast, or a longer --timeout
            verdict = "killed" if killed else "TIMEOUT" if rc is None else "SURVIVED"
            print(f"{name:26s} {verdict:8s} {sec:5.0f} s  {why}", flush=True)
            for k in kill:
                print(f"    {'fails' if k in failed else 'PASSES'}: {k.split('::')[-1]}")
            others = [f for f in failed if f not in kill]
            if others:
                print(f"    also fails: {', '.join(f.split('::')[-1] for f in others)}")
            if rc not in (0, 1):
                print(tail)
            if not killed:
                survived.append(name)
            shutil.rmtree(tmp / name)
    print(f"{len(names) - len(survived)} of {len(names)} mutants killed"
          f"{' (not killed: ' + ', '.join(survived) + ')' if survived else ''}; "
          f"{time.perf_counter() - t_all:.0f} s in all")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
