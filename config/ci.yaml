# CI grid: tiny, exercises every rule in a few minutes on 2 cores (tests/workflow runs it
# end to end). The sweep names are the ones the figures and checks read; the "n40" sweeps
# use N = 20 here to stay small. Uneven chunks (n_scan N = 10: trials 4, chunk 3) on purpose.
name: ci  # outputs under results/ci/
seed: 20250101
jobs:
  threads: 1
  mem_mb: 500
sweeps:
  n_scan:
    d: 0.01
    D_over_d: [2.0, 2.5, 2.8]
    mu: [0.4]
    N: [10, 20]
    trials: {10: 4, 20: 3}
    chunk: 3
    observables: [core]
    accuracy: {default: fast, 20: paper}  # a preset per N, as config/config.yaml's n_scan
  mu_scan:
    d: 0.01
    D_over_d: [2.5, 2.8]
    mu: [0.25, 0.75]
    N: [20]
    trials: 3
    chunk: 3
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d10:
    d: 0.01
    D_over_d: [2.5, 2.8]
    mu: [0.4]
    N: [20]
    trials: 3
    chunk: 3
    observables: [core, arch, bulk]
    accuracy: fast
  n40_d12:
    d: 0.012
    D_over_d: [2.5, 2.8]
    mu: [0.4]
    N: [20]
    trials: 3
    chunk: 3
    observables: [core]
    accuracy: fast
# speed/accuracy study, tiny: two N = 10 scenes, 2 trials, one value per knob kind
convergence:
  N: 10
  scenes:
    - {D_over_d: 2.5, mu: 0.4}
    - {D_over_d: 2.7, mu: 0.3}
  trials: 2
  reference: {dt: 2.5e-4, tol: 1.0e-5}
  knobs:
    dt: [1.0e-3]
    tol: [1.0e-3]
    order: [shuffled]
    cold_start: [true]
  n_boot: 200
probes:
  N: 10
  search_trials: 2
  accuracy: fast
# the decide loop, tiny: 2 looks, a point doubled from 3 trials to at most 12
decide:
  trials_file: results/ci/decided.yaml
  looks: 2
  budget_core_seconds: 20
  max_trials_per_point: 12
