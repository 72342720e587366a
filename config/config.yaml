# The default config: the paper's simulation campaign at its own statistics, exactly the
# supplement's Table II (Zhou et al., "Clogging-flowing transition of granular media in a 2D
# vertical pipe", Table II: DEM parameters), laid out as the sweeps the figures need rather
# than as a full factorial.
#   d = 10 mm: D = 20, 21, 22, 23, 24, 25, 25.5, 26, 26.5, 27, 27.3, 27.5, 28, 28.5, 29,
#              29.5, 30 mm; mu in {0.1, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9};
#              N in {25, 40, 50, 75, 100, 200, 500}; N_t >= 500 (N <= 200), 300 (N = 500)
#   d = 12 mm: D = 24, 25.2, 26.4, 27.6, 28.8, 30, 30.6, 31.2, 31.8, 32.76, 33, 34.2, 33.6,
#              34.8, 35.4, 36 mm; mu = 0.4; N = 40; N_t >= 500
#
#   snakemake --cores 2 figures      every figure and the checks' report (results/paper/),
#                                    from the campaign's archive, a sample re-simulated
#   snakemake --cores 2 publish      the same, copied into the showcase figures/, paper_checks/
#   snakemake --cores 2 figures --config from_scratch=true    every trial simulated afresh
#                                    (measured: 18.7 CPU hours; on a cluster --profile slurm)
#
# Its trials are archived: paper_checks/campaign/<part>.npz holds every chunk of the campaign
# (docs: paper_checks/campaign/README.md), checked against its SHA256SUMS before use. A run
# restores the chunks it needs from there instead of simulating them, and re-simulates a fixed
# sample of the archived trials (campaign.verify_per_part a part) to show that the engine at
# this commit still makes them bit for bit (results/paper/paper_checks/archive_check.md). A
# chunk the archive lacks, or whose settings hash changed with the engine, is simulated.
# Config/quick.yaml runs every figure from scratch at reduced statistics instead.
#
# Chunks of 250 trials (100 for n_scan, whose N = 500 trials cost ~11 core-s each). Results do
# not depend on the chunking.
# Engine settings: the paper preset (Methods: dt = 5e-4 s, N_s = 2000 discharge steps, clog
# below 1e-6 m/s) everywhere but n_scan's N = 500 points, which run the fast preset
# (`accuracy: {default: paper, 500: fast}`): paired against the paper preset in the power
# study (paper_checks/speed_accuracy.md; 2304 trials at N = 500, D/d = 2.48) it moves J by
# -0.010 [-0.039, +0.019] at a sixth of the cost (and by at most 0.015 at N = 50): equivalent
# in J at a 0.05 margin. It does change the packing and the arch angles (Kolmogorov-Smirnov
# p < 1e-40 for phi_b and theta at N = 500), and a bare three-disk arch does not hold with it
# below 1.3 times its friction threshold; so it runs only where J alone is read: n_scan's
# N = 500 points feed Fig. 2(a) and the drop at 2.73 (paper_checks/published.yaml), and the
# arch claims read n_scan at N <= 200 only. The onset and arch claims' points stay at paper.
#
# The campaign was simulated in parts (`campaign` below), each a target that simulates its
# chunks and archives them (commit paper_checks/campaign/<part>.{npz,json,tsv}):
#   snakemake --cores 2 campaign_<part>     # one part
#   snakemake --cores 2 campaign_status     # which parts are archived, at which settings
name: paper  # outputs under results/paper/
publish:
  figures: figures
  checks: paper_checks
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
    chunk: 100
    observables: [core, arch]
    accuracy: {default: paper, 500: fast}  # see "Engine settings" above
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
    observables: [core, arch]
    accuracy: paper
  # ---- refinement near the published edges, read by the checks only (no sweep figure):
  # points 0.02 apart within 0.1 of (D/d)_c = 2.45 at mu = 0.4 for every N of
  # Fig. 2(a) up to 200, and of Eq. 8's edge at each mu whose edge lies in 2 < D/d < 3, as in
  # config/quick.yaml; 256 trials a point (0 clogs of 256: J < 0.015 at 95%).
  onset_N:
    description: "paper_checks: the onset of clogging near (D/d)_c = 2.45 at mu = 0.4, N = 25 ... 200"
    d: 0.01
    D_over_d: [2.35, 2.37, 2.39, 2.41, 2.43, 2.45, 2.47, 2.49, 2.51, 2.53, 2.55]
    mu: [0.4]
    N: [25, 40, 50, 75, 100, 200]
    trials: 256
    chunk: 128
    observables: [core]
    accuracy: paper
    sweep_figure: false
  onset_mu01:
    description: "paper_checks: the onset of clogging near Eq. 8's edge 2.960 at mu = 0.1, N = 50"
    d: 0.01
    D_over_d: [2.86, 2.88, 2.90, 2.92, 2.94, 2.96, 2.98, 3.00]
    mu: [0.1]
    N: [50]
    trials: 256
    chunk: 128
    observables: [core]
    accuracy: paper
    sweep_figure: false
  onset_mu025:
    description: "paper_checks: the onset of clogging near Eq. 8's edge 2.765 at mu = 0.25, N = 50"
    d: 0.01
    D_over_d: [2.67, 2.69, 2.71, 2.73, 2.75, 2.77, 2.79, 2.81, 2.83, 2.85, 2.87]
    mu: [0.25]
    N: [50]
    trials: 256
    chunk: 128
    observables: [core]
    accuracy: paper
    sweep_figure: false
  onset_mu03:
    description: "paper_checks: the onset of clogging near Eq. 8's edge 2.670 at mu = 0.3, N = 50"
    d: 0.01
    D_over_d: [2.57, 2.59, 2.61, 2.63, 2.65, 2.67, 2.69, 2.71, 2.73, 2.75, 2.77]
    mu: [0.3]
    N: [50]
    trials: 256
    chunk: 128
    observables: [core]
    accuracy: paper
    sweep_figure: false
  onset_mu05:
    description: "paper_checks: the onset of clogging near Eq. 8's edge 2.200 at mu = 0.5, N = 50"
    d: 0.01
    D_over_d: [2.10, 2.12, 2.14, 2.16, 2.18, 2.20, 2.22, 2.24, 2.26, 2.28, 2.30]
    mu: [0.5]
    N: [50]
    trials: 256
    chunk: 128
    observables: [core]
    accuracy: paper
    sweep_figure: false
# The decide loop (`pipeclog decide --configfile config/config.yaml`, paper_checks/README.md):
# more trials where a claim is undecided at Table II's counts, at most 3 looks (every interval
# of the checks at 1 - 0.05/3 = 98.3%, the first look included: the report of the base
# parts was look 1), at most 6 core-hours added (a third of the parts' ~17) and 2048 trials a
# point. Fixed before any look. One look a run, `pipeclog decide --configfile
# config/config.yaml --looks-now 1`; the trials a look adds belong to no part of the base
# campaign (a part holds its points' base trials): each look's additions get a part of their
# own (decide2, decide3 below), archived like the others (config/README.md, "A campaign in
# parts"). Run: look 1 left 3 claims undecided, look 2 one fewer, look 3 none; 16,144 trials
# added (paper_checks/decided.yaml).
decide:
  trials_file: paper_checks/decided.yaml
  looks: 3
  alpha: 0.05
  budget_core_seconds: 21600
  max_trials_per_point: 2048
# The campaign's parts: each a set of grid points, ~0.4-1.9 core-hours as the cost model
# projects them (the paper preset's measured cost per N at D/d = 2.6); measured, the first
# part cost ~2x its projection (flowing trials at small D/d run longer), so each stays within
# ~2 h on 2 cores. Bulk
# contacts are archived only where Fig. S6 reads them (n40_d10 at its D/d family, mu_scan at
# D/d = 2.7).
campaign:
  archive: paper_checks/campaign
  parts:
    n40:
      - {sweep: n40_d10, bulk_at: {D_over_d: [2.5, 2.6, 2.7, 2.8, 2.9]}}
      - {sweep: n40_d12}
    mu_a:
      - {sweep: mu_scan, select: {mu: [0.1, 0.25]}, bulk_at: {D_over_d: [2.7]}}
      - {sweep: onset_mu01}
      - {sweep: onset_mu025}
    mu_b:
      - {sweep: mu_scan, select: {mu: [0.3, 0.4]}, bulk_at: {D_over_d: [2.7]}}
      - {sweep: onset_mu03}
    mu_c:
      - {sweep: mu_scan, select: {mu: [0.5, 0.6]}, bulk_at: {D_over_d: [2.7]}}
      - {sweep: onset_mu05}
    mu_d:
      - {sweep: mu_scan, select: {mu: [0.75, 0.9]}, bulk_at: {D_over_d: [2.7]}}
    # n_scan and onset_N at N = 25, 40, 50 in two parts, each archive under 2 MiB
    n_a:
      - {sweep: n_scan, select: {N: [25, 40]}}
      - {sweep: onset_N, select: {N: [25, 40]}}
    n_a50:
      - {sweep: n_scan, select: {N: [50]}}
      - {sweep: onset_N, select: {N: [50]}}
    n_b:
      - {sweep: n_scan, select: {N: [75]}}
      - {sweep: onset_N, select: {N: [75]}}
    n_c:
      - {sweep: n_scan, select: {N: [100]}}
      - {sweep: onset_N, select: {N: [100]}}
    n_d:
      - {sweep: n_scan, select: {N: [200], D_over_d: [2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.55, 2.6]}}
    n_e:
      - {sweep: n_scan, select: {N: [200], D_over_d: [2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0]}}
    n_f:
      - {sweep: onset_N, select: {N: [200]}}
    # n_scan's N = 500 at the fast preset: ~0.4 core-hours projected a part
    n500_a:
      - {sweep: n_scan, select: {N: [500], D_over_d: [2.0, 2.1, 2.2, 2.3]}}
    n500_b:
      - {sweep: n_scan, select: {N: [500], D_over_d: [2.4, 2.5, 2.55, 2.6]}}
    n500_c:
      - {sweep: n_scan, select: {N: [500], D_over_d: [2.65, 2.7, 2.73, 2.75, 2.8]}}
    n500_d:
      - {sweep: n_scan, select: {N: [500], D_over_d: [2.85, 2.9, 2.95, 3.0]}}
    # the trials the decide loop added (paper_checks/decided.yaml), one part a look
    decide2:
      - {sweep: mu_scan, select: {mu: [0.25, 0.5, 0.9]}, trial_range: [500, 1000]}
      - {sweep: onset_mu025, trial_range: [256, 512]}
      - {sweep: onset_mu05, trial_range: [256, 512]}
    decide3:
      - {sweep: mu_scan, select: {mu: [0.25, 0.9]}, trial_range: [1000, 2000]}
      - {sweep: onset_mu025, trial_range: [512, 1024]}
