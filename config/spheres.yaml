# Beyond the paper: its future work, the pipe in three dimensions (issue "Spheres in a
# cylinder"). Solid steel spheres of d = 10 mm in a vertical cylinder, the paper's protocol
# and engine settings (preset paper), against the statements of López et al., Phys. Rev. E
# 102, 010902(R) (2020), as Zhou et al. report them. N = 40 spheres, D/d from 1.5 to 4 with
# López et al.'s aspect ratios (2, 2.21, 2.43, 3) on the grid, three frictions; 48 trials a
# point (a Wilson 95% half-width of at most 0.14). In archived parts (paper_checks/spheres), so
# a run restores them:
#   snakemake --cores 2 figures --configfile config/spheres.yaml
#   snakemake --cores 2 publish --configfile config/spheres.yaml
# One part afresh: snakemake --cores 2 campaign_sph_mu04 --configfile config/spheres.yaml
name: spheres  # outputs under results/spheres/
publish:
  figures: figures
  checks: paper_checks
  files: [spheres]   # this study's figure and report only
seed: 20250101
jobs:
  threads: 1
  mem_mb: 1000
sweeps:
  sph_mu04:
    description: "spheres, N = 40, mu = 0.4, d = 10 mm"
    dimension: 3
    d: 0.01
    D_over_d: &dd [1.5, 1.75, 2.0, 2.1, 2.21, 2.3, 2.43, 2.5, 2.6, 2.75, 2.9, 3.0, 3.25, 3.5, 4.0]
    mu: [0.4]
    N: [40]
    trials: 48
    chunk: 48
    observables: [core, spheres]
    accuracy: paper
    cost_ratio: 26.0  # measured: 0.6 to 3.1 core s a trial (N = 40 scans) over costs.yaml's 0.073
    sweep_figure: false
  sph_mu06:
    description: "spheres, N = 40, mu = 0.6, d = 10 mm"
    dimension: 3
    d: 0.01
    D_over_d: *dd
    mu: [0.6]
    N: [40]
    trials: 48
    chunk: 48
    observables: [core, spheres]
    accuracy: paper
    cost_ratio: 26.0
    sweep_figure: false
  sph_mu08:
    description: "spheres, N = 40, mu = 0.8, d = 10 mm"
    dimension: 3
    d: 0.01
    D_over_d: *dd
    mu: [0.8]
    N: [40]
    trials: 48
    chunk: 48
    observables: [core, spheres]
    accuracy: paper
    cost_ratio: 26.0
    sweep_figure: false
campaign:
  archive: paper_checks/spheres
  parts:
    sph_mu04:
      - {sweep: sph_mu04, trial_range: [0, null]}
    sph_mu06:
      - {sweep: sph_mu06, trial_range: [0, null]}
    sph_mu08:
      - {sweep: sph_mu08, trial_range: [0, null]}
