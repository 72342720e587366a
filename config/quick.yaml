# The quick config: every figure of the paper and the checks' report simulated from scratch
# at reduced trial counts, on the Table II D/d grid, for a user who wants to watch the engine
# make every figure (without the default config's refinement sweeps near the onsets: the
# checks read the coarse grid, so their intervals are wider) (config/config.yaml, the default, restores the paper's own statistics from
# the campaign's archive instead). Nothing of it is committed: it publishes nothing.
#
#   snakemake --cores 2 figures --configfile config/quick.yaml      # results/quick/
#
# Its jobs and their projected core-time are printed before the first job (and by
# `pipeclog config validate config/quick.yaml`); the measured wall time is in BENCHMARKS.md.
# Engine: the `fast` preset (dt = 1e-3 s, tol = 1e-3), a sixth of the paper preset's cost,
# so the two cores buy more trials. paper_checks/speed_accuracy.md (config/speed_accuracy.yaml)
# measures how far its J sits from a converged reference; it cannot hold a bare three-disk
# arch (its loose solves release the arch from a creeping bed): read its J near the onset
# with care. To re-size: change the trials, and read the price `snakemake -n figures
# --configfile config/quick.yaml` prints; results/quick/tables/<sweep>.tsv has the measured
# cost of each point (core_seconds_per_trial).
name: quick  # outputs under results/quick/
seed: 20250101
jobs:
  threads: 1
  mem_mb: 1000
sweeps:
  n_scan:
    description: "Fig. 2(a): J(D/d) for various N at mu = 0.4, d = 10 mm (reduced trials)"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [25, 40, 50, 75, 100, 200, 500]
    trials: {default: 48, 75: 32, 100: 32, 200: 16, 500: 4}
    chunk: 48
    observables: [core]
    accuracy: fast
  mu_scan:
    description: "Fig. 2(b,c), S1, S2, S4-S6: J(D/d) and arches for all mu at N = 50 (reduced trials)"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9]
    N: [50]
    trials: 48
    chunk: 48
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d10:
    description: "Fig. 1(e,f), 4, 5: N = 40, mu = 0.4, d = 10 mm (reduced trials)"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 128
    chunk: 128
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d12:
    description: "Fig. 1(e,f): N = 40, mu = 0.4, d = 12 mm (reduced trials)"
    d: 0.012
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 96
    chunk: 96
    observables: [core]
    accuracy: fast
# Speed/accuracy study (workflow/rules/convergence.smk, `snakemake -c2 convergence`): each knob
# alone from the paper preset on five N = 50 scenes, against the reference (dt = 1.25e-4 s,
# tol = 1e-6), plus two combinations and the shipped fast/fine presets: 24 settings x 5 scenes
# x 24 trials. Measured: ~730 core-s in all (the reference 0.9 and shuffled+tol=1e-6 0.84
# core-s per trial, paper 0.17), ~6 min on 2 free cores. Results:
# paper_checks/speed_accuracy.md, figures/speed_accuracy.png.
convergence:
  d: 0.01
  N: 50
  scenes:
    - {D_over_d: 2.4, mu: 0.4}
    - {D_over_d: 2.5, mu: 0.4}
    - {D_over_d: 2.6, mu: 0.4}
    - {D_over_d: 2.8, mu: 0.4}
    - {D_over_d: 2.7, mu: 0.3}   # just above its Eq. 8 boundary, (3 - mu^2)/(1 + mu^2) = 2.67
  trials: 24
  base: paper
  reference: {dt: 1.25e-4, tol: 1.0e-6}
  knobs:
    dt: [2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4, 1.25e-4]
    tol: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6]
    max_iter: [200, 2000, 20000]
    check_every: [1, 10, 50]
    order: [detection, reversed, shuffled, symmetric]
    theta: [0.5, 0.75, 1.0]
    cold_start: [false, true]
  extras:
    - {tol: 1.0e-6, order: shuffled}   # does the sweep order still matter at a tight tolerance?
    - {dt: 1.0e-3, tol: 1.0e-3, check_every: 10}        # candidate fast preset
  presets: [fast, fine]   # the shipped presets as they are (paper is the baseline)
