# Default config: every figure of the paper at reduced trial counts, on the Table II D/d
# grid (config/paper.yaml has the paper's counts and its dt). Target: `snakemake -c2 figures`
# in at most 20 minutes on a 2-core laptop.
#
# Engine: the `fast` preset (dt = 1e-3 s, tol = 1e-3), 0.16x the paper preset's cost, so a
# laptop buys more trials. paper_checks/speed_accuracy.md (config/speed_accuracy.yaml, 512-1536
# paired trials a scene) puts its J within -0.044 [-0.075, -0.012] of a converged reference
# at every N = 50 scene (the paper preset: -0.057 [-0.087, -0.026]), but it cannot hold a bare
# three-disk arch (its loose solves release the arch from a creeping bed): read its J near
# the onset with care. config/paper.yaml keeps the paper preset (dt = 5e-4 s).
# Sizing: `pipeclog bench` measures the fast preset at 0.008, 0.016, 0.024, 0.058, 0.15 and
# 1.3 core-s per trial for N = 25, 40, 50, 100, 200, 500: ~10 core-minutes of trials here;
# the ~290 jobs' start-up (~1.7 core-s each) and the figures come on top.
# To re-size: change the trials, check `snakemake -n figures`, and read the measured cost in
# results/default/tables/<sweep>.tsv (core_seconds_per_trial).
name: default  # outputs under results/default/
publish:
  figures: figures
  checks: paper_checks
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
    trials: {default: 64, 100: 48, 200: 24, 500: 4}
    chunk: 64
    observables: [core]
    accuracy: fast
  mu_scan:
    description: "Fig. 2(b,c), S1, S2, S4-S6: J(D/d) and arches for all mu at N = 50 (reduced trials)"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9]
    N: [50]
    trials: 64
    chunk: 64
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d10:
    description: "Fig. 1(e,f), 4, 5: N = 40, mu = 0.4, d = 10 mm (reduced trials)"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 160
    chunk: 160
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d12:
    description: "Fig. 1(e,f): N = 40, mu = 0.4, d = 12 mm (reduced trials)"
    d: 0.012
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 128
    chunk: 128
    observables: [core]
    accuracy: fast
  # ---- refinement near the published edges, for paper_checks only (`snakemake figures` does
  # not run them): points 0.02 apart within 0.1 of (D/d)_c = 2.45 at mu = 0.4 for every N
  # of Fig. 2(a) up to 200, and of Eq. 8's edge at each mu whose edge lies in 2 < D/d < 3.
  # 128 trials a point tell a J of a few percent from zero (0 of 128: J < 0.03 at 95%).
  # Measured cost: ~300 core-s for onset_N, ~40 core-s for each onset_mu sweep (fast preset).
  onset_N:
    description: "paper_checks: the onset of clogging near (D/d)_c = 2.45 at mu = 0.4, N = 25 ... 200"
    d: 0.01
    D_over_d: [2.35, 2.37, 2.39, 2.41, 2.43, 2.45, 2.47, 2.49, 2.51, 2.53, 2.55]
    mu: [0.4]
    N: [25, 40, 50, 75, 100, 200]
    trials: {default: 128, 100: 96, 200: 64}
    chunk: 128
    observables: [core]
    accuracy: fast
    sweep_figure: false  # run by paper_checks only, not by `snakemake figures`
  onset_mu01:
    description: "paper_checks: the onset of clogging near Eq. 8's edge (3 - mu^2)/(1 + mu^2) = 2.960 at mu = 0.1, N = 50"
    d: 0.01
    D_over_d: [2.86, 2.88, 2.90, 2.92, 2.94, 2.96, 2.98, 3.00]
    mu: [0.1]
    N: [50]
    trials: 128
    chunk: 128
    observables: [core]
    accuracy: fast
    sweep_figure: false  # run by paper_checks only, not by `snakemake figures`
  onset_mu025:
    description: "paper_checks: the onset of clogging near Eq. 8's edge (3 - mu^2)/(1 + mu^2) = 2.765 at mu = 0.25, N = 50"
    d: 0.01
    D_over_d: [2.67, 2.69, 2.71, 2.73, 2.75, 2.77, 2.79, 2.81, 2.83, 2.85, 2.87]
    mu: [0.25]
    N: [50]
    trials: 128
    chunk: 128
    observables: [core]
    accuracy: fast
    sweep_figure: false  # run by paper_checks only, not by `snakemake figures`
  onset_mu03:
    description: "paper_checks: the onset of clogging near Eq. 8's edge (3 - mu^2)/(1 + mu^2) = 2.670 at mu = 0.3, N = 50"
    d: 0.01
    D_over_d: [2.57, 2.59, 2.61, 2.63, 2.65, 2.67, 2.69, 2.71, 2.73, 2.75, 2.77]
    mu: [0.3]
    N: [50]
    trials: 128
    chunk: 128
    observables: [core]
    accuracy: fast
    sweep_figure: false  # run by paper_checks only, not by `snakemake figures`
  onset_mu05:
    description: "paper_checks: the onset of clogging near Eq. 8's edge (3 - mu^2)/(1 + mu^2) = 2.200 at mu = 0.5, N = 50"
    d: 0.01
    D_over_d: [2.10, 2.12, 2.14, 2.16, 2.18, 2.20, 2.22, 2.24, 2.26, 2.28, 2.30]
    mu: [0.5]
    N: [50]
    trials: 128
    chunk: 128
    observables: [core]
    accuracy: fast
    sweep_figure: false  # run by paper_checks only, not by `snakemake figures`
  # ---- beyond the paper (figure polydisperse): a wider D/d range, and disks of unequal
  # sizes (dispersity: the diameters' relative standard deviation, mean d; uniform law),
  # three sweeps equal but for it; 39 jobs, ~5 core-minutes with the fast preset
  wide_mono:
    description: "Beyond the paper: J(D/d) for 1.5 <= D/d <= 5, equal disks, mu = 0.4, N = 50"
    d: 0.01
    D_over_d: &wide [1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.5, 5.0]
    mu: [0.4]
    N: [50]
    trials: 128
    chunk: 128
    observables: [core, arch]
    accuracy: fast
    sweep_figure: false  # drawn together in figure polydisperse
  wide_poly10:
    description: "Beyond the paper: J(D/d), diameters of relative standard deviation 0.1 (uniform)"
    d: 0.01
    D_over_d: *wide
    mu: [0.4]
    N: [50]
    dispersity: 0.1
    size_distribution: uniform
    trials: 128
    chunk: 128
    observables: [core, arch]
    accuracy: fast
    sweep_figure: false
  wide_poly20:
    description: "Beyond the paper: J(D/d), diameters of relative standard deviation 0.2 (uniform)"
    d: 0.01
    D_over_d: *wide
    mu: [0.4]
    N: [50]
    dispersity: 0.2
    size_distribution: uniform
    trials: 128
    chunk: 128
    observables: [core, arch]
    accuracy: fast
    sweep_figure: false
# The decide loop (`pipeclog decide`, paper_checks/README.md): more trials where a claim is
# undecided, at most 5 looks (every interval of the checks at 1 - 0.05/5 = 99%), at most
# 5000 core-s (estimated from each point's measured cost) and 1024 trials a point. This is
# the loop's second design, fixed before its run (`pipeclog decide --restart`, which starts
# again from the base trials): the first (3 looks, 1200 core-s, 2048 a point) left 4 claims
# undecided. 1024 a point keeps `snakemake figures`, which reads the added trials of its
# sweeps, near its 20-minute budget; the second peaks at D/d = 2 would need ~10^5 trials
# (their differences sit at the 0.05 edge), which no cap here would reach.
decide:
  trials_file: paper_checks/decided.yaml
  looks: 5
  alpha: 0.05
  budget_core_seconds: 5000
  max_trials_per_point: 1024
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
