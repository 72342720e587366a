# Beyond the paper: polydisperse disks (figure polydisperse). J(D/d) over a wider range of
# pipes, 1.5 <= D/d <= 5, for equal disks and for disks of unequal sizes (dispersity: the
# diameters' relative standard deviation, their mean d; uniform law), three sweeps equal but
# for it, at N = 50, mu = 0.4, with the fast preset. Run and publish:
#   snakemake --cores 2 figures --configfile config/polydisperse.yaml
#   snakemake --cores 2 publish --configfile config/polydisperse.yaml
# -> figures/polydisperse.{png,pdf}. Its price is printed before the first job.
name: polydisperse  # outputs under results/polydisperse/
publish:
  figures: figures
  files: [polydisperse]   # this study's figure only
seed: 20250101
jobs:
  threads: 1
  mem_mb: 1000
sweeps:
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
