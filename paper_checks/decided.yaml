# Trials added by the decide loop (pipeclog decide; pipeclog.decide explains it).
# Read by every run of the config that names this file (decide.trials_file).
looks: 3
alpha: 0.05
budget_core_seconds: 21600.0
looks_taken: 3
trials_added: 16144
core_seconds_estimated: 7152.6
stopped: every claim decided
notes: {}
history:
- look: 1
  undecided:
  - eq8_mu0.25
  - eq8_mu0.5
  - second_peak_mu0.9
  core_seconds: 3322.1
  points: 20
- look: 2
  undecided:
  - eq8_mu0.25
  - second_peak_mu0.9
  core_seconds: 3830.5
  points: 12
trials:
  mu_scan:
  - D_over_d: 2.7
    mu: 0.25
    N: 50
    trials: 2000
    base: 500
  - D_over_d: 2.73
    mu: 0.25
    N: 50
    trials: 2000
    base: 500
  - D_over_d: 2.75
    mu: 0.25
    N: 50
    trials: 2000
    base: 500
  - D_over_d: 2.8
    mu: 0.25
    N: 50
    trials: 2000
    base: 500
  - D_over_d: 2.1
    mu: 0.5
    N: 50
    trials: 1000
    base: 500
  - D_over_d: 2.2
    mu: 0.5
    N: 50
    trials: 1000
    base: 500
  - D_over_d: 2.0
    mu: 0.9
    N: 50
    trials: 2000
    base: 500
  - D_over_d: 2.1
    mu: 0.9
    N: 50
    trials: 2000
    base: 500
  onset_mu05:
  - D_over_d: 2.12
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  - D_over_d: 2.14
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  - D_over_d: 2.16
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  - D_over_d: 2.18
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  - D_over_d: 2.22
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  - D_over_d: 2.24
    mu: 0.5
    N: 50
    trials: 512
    base: 256
  onset_mu025:
  - D_over_d: 2.67
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
  - D_over_d: 2.69
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
  - D_over_d: 2.71
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
  - D_over_d: 2.77
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
  - D_over_d: 2.79
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
  - D_over_d: 2.81
    mu: 0.25
    N: 50
    trials: 1024
    base: 256
