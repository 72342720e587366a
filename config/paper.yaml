# The paper's full simulation campaign: exactly the supplement's Table II (Zhou et al.,
# "Clogging-flowing transition of granular media in a 2D vertical pipe", Table II: DEM
# parameters), laid out as the sweeps the figures need rather than as a full factorial.
#   d = 10 mm: D = 20, 21, 22, 23, 24, 25, 25.5, 26, 26.5, 27, 27.3, 27.5, 28, 28.5, 29,
#              29.5, 30 mm; mu in {0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9};
#              N in {25, 40, 50, 75, 100, 200, 500}; N_t >= 500 (N <= 200), 300 (N = 500)
#   d = 12 mm: D = 24, 25.2, 26.4, 27.6, 28.8, 30, 30.6, 31.2, 31.8, 32.76, 33, 34.2, 33.6,
#              34.8, 35.4, 36 mm; mu = 0.4; N = 40; N_t >= 500
# Chunks of 250 trials: every simulation job costs ~2 core-s besides its trials (interpreter,
# imports, kernel cache, file; `pipeclog bench`), so 576 jobs cost 0.3 core-hours of start-up
# where chunks of 50 (2812 jobs) cost 1.7; the longest job (250 trials of N = 500, paper
# preset) takes ~40 min. Results do not depend on the chunking.
# Engine settings: the paper preset (Methods: dt = 5e-4 s, N_s = 2000 discharge steps, clog
# below 1e-6 m/s). Run: snakemake -c<cores> --configfile config/paper.yaml simulations
name: paper  # outputs under results/paper/
publish:
  figures: figures/paper
  checks: paper_checks/paper
seed: 20250101
jobs:
  threads: 1
  mem_mb: 2000
sweeps:
  n_scan:
    description: "Fig. 2(a): J(D/d) for various N at mu = 0.4, d = 10 mm (Table II)"
    d: 0.01
    # D/d = D / 10 mm for the 17 pipes of Table II
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [25, 40, 50, 75, 100, 200, 500]
    trials: {default: 500, 500: 300}
    chunk: 250
    observables: [core, arch, bulk]
    accuracy: paper
  mu_scan:
    description: "Fig. 2(b,c), S1, S2, S4-S6: J(D/d) and arches for all mu at N = 50, d = 10 mm"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9]
    N: [50]
    trials: 500
    chunk: 250
    observables: [core, arch, bulk]
    accuracy: paper
  n40_d10:
    description: "Fig. 1(e,f), 4, 5: N = 40, mu = 0.4, d = 10 mm"
    d: 0.01
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 500
    chunk: 250
    observables: [core, arch, bulk]
    accuracy: paper
  n40_d12:
    description: "Fig. 1(e,f): N = 40, mu = 0.4, d = 12 mm"
    d: 0.012
    # D/d = D / 12 mm for the 16 pipes of Table II (32.76 mm -> 2.73; 34.2 mm -> 2.85)
    D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6, 2.65, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]
    mu: [0.4]
    N: [40]
    trials: 500
    chunk: 250
    observables: [core, arch, bulk]
    accuracy: paper
