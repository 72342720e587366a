# Trials added by the decide loop (pipeclog decide; pipeclog.decide explains it).
# Read by every run of the config that names this file (decide.trials_file).
looks: 5
alpha: 0.05
budget_core_seconds: 5000.0
looks_taken: 5
trials_added: 28384
core_seconds_estimated: 3796.4
stopped: after the last of 5 looks
notes: {}
history:
- look: 1
  undecided:
  - transition_mu04
  - transition_mu04_N40
  - transition_independent_of_N
  - eq8_mu0.1
  - eq8_mu0.25
  - eq8_mu0.4
  - eq8_mu0.5
  - second_peak_mu0.6
  - second_peak_mu0.75
  - second_peak_mu0.9
  - theta_independent_of_mu
  core_seconds: 784.0
  points: 68
- look: 2
  undecided:
  - transition_independent_of_N
  - eq8_mu0.25
  - second_peak_mu0.6
  - second_peak_mu0.75
  - second_peak_mu0.9
  - theta_independent_of_mu
  core_seconds: 413.4
  points: 24
- look: 3
  undecided:
  - transition_independent_of_N
  - eq8_mu0.25
  - second_peak_mu0.75
  - second_peak_mu0.9
  core_seconds: 514.0
  points: 14
- look: 4
  undecided:
  - transition_independent_of_N
  - second_peak_mu0.75
  - second_peak_mu0.9
  core_seconds: 2085.0
  points: 64
trials:
  mu_scan:
  - D_over_d: 2.8
    mu: 0.1
    N: 50
    trials: 128
    base: 64
  - D_over_d: 2.85
    mu: 0.1
    N: 50
    trials: 128
    base: 64
  - D_over_d: 2.95
    mu: 0.1
    N: 50
    trials: 128
    base: 64
  - D_over_d: 2.65
    mu: 0.25
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.7
    mu: 0.25
    N: 50
    trials: 512
    base: 64
  - D_over_d: 2.8
    mu: 0.25
    N: 50
    trials: 512
    base: 64
  - D_over_d: 2.7
    mu: 0.3
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.4
    mu: 0.4
    N: 50
    trials: 128
    base: 64
  - D_over_d: 2.5
    mu: 0.4
    N: 50
    trials: 128
    base: 64
  - D_over_d: 2.7
    mu: 0.4
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.7
    mu: 0.5
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.0
    mu: 0.6
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.1
    mu: 0.6
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.7
    mu: 0.6
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.0
    mu: 0.75
    N: 50
    trials: 1024
    base: 64
  - D_over_d: 2.1
    mu: 0.75
    N: 50
    trials: 1024
    base: 64
  - D_over_d: 2.7
    mu: 0.75
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.0
    mu: 0.9
    N: 50
    trials: 1024
    base: 64
  - D_over_d: 2.1
    mu: 0.9
    N: 50
    trials: 1024
    base: 64
  - D_over_d: 2.7
    mu: 0.9
    N: 50
    trials: 256
    base: 64
  onset_N:
  - D_over_d: 2.35
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.37
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.39
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.41
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.43
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.45
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.47
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.49
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.51
    mu: 0.4
    N: 25
    trials: 256
    base: 128
  - D_over_d: 2.35
    mu: 0.4
    N: 40
    trials: 256
    base: 128
  - D_over_d: 2.37
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.39
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.41
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.43
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.45
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.47
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.49
    mu: 0.4
    N: 40
    trials: 512
    base: 128
  - D_over_d: 2.51
    mu: 0.4
    N: 40
    trials: 256
    base: 128
  - D_over_d: 2.35
    mu: 0.4
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.37
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.39
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.41
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.43
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.45
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.47
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.49
    mu: 0.4
    N: 50
    trials: 512
    base: 128
  - D_over_d: 2.51
    mu: 0.4
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.37
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.39
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.41
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.43
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.45
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.47
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.49
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.51
    mu: 0.4
    N: 75
    trials: 256
    base: 128
  - D_over_d: 2.37
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.39
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.41
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.43
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.45
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.47
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.49
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.51
    mu: 0.4
    N: 100
    trials: 256
    base: 96
  - D_over_d: 2.37
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.39
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.41
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.43
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.45
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.47
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.49
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  - D_over_d: 2.51
    mu: 0.4
    N: 200
    trials: 192
    base: 64
  n40_d10:
  - D_over_d: 2.4
    mu: 0.4
    N: 40
    trials: 320
    base: 160
  - D_over_d: 2.5
    mu: 0.4
    N: 40
    trials: 320
    base: 160
  onset_mu05:
  - D_over_d: 2.1
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.12
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.14
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.16
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.18
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.2
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.22
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.24
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.26
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.28
    mu: 0.5
    N: 50
    trials: 256
    base: 128
  n_scan:
  - D_over_d: 2.4
    mu: 0.4
    N: 25
    trials: 128
    base: 64
  - D_over_d: 2.5
    mu: 0.4
    N: 25
    trials: 128
    base: 64
  - D_over_d: 2.4
    mu: 0.4
    N: 40
    trials: 128
    base: 64
  - D_over_d: 2.5
    mu: 0.4
    N: 40
    trials: 128
    base: 64
  - D_over_d: 2.4
    mu: 0.4
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.5
    mu: 0.4
    N: 50
    trials: 256
    base: 64
  - D_over_d: 2.4
    mu: 0.4
    N: 75
    trials: 128
    base: 64
  - D_over_d: 2.5
    mu: 0.4
    N: 75
    trials: 128
    base: 64
  - D_over_d: 2.4
    mu: 0.4
    N: 100
    trials: 128
    base: 48
  - D_over_d: 2.5
    mu: 0.4
    N: 100
    trials: 128
    base: 48
  - D_over_d: 2.4
    mu: 0.4
    N: 200
    trials: 88
    base: 24
  - D_over_d: 2.5
    mu: 0.4
    N: 200
    trials: 88
    base: 24
  onset_mu025:
  - D_over_d: 2.67
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.69
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.71
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.73
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.75
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.77
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.79
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.81
    mu: 0.25
    N: 50
    trials: 1024
    base: 128
  - D_over_d: 2.83
    mu: 0.25
    N: 50
    trials: 512
    base: 128
  onset_mu01:
  - D_over_d: 2.86
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.88
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.9
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.92
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.94
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.96
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 2.98
    mu: 0.1
    N: 50
    trials: 256
    base: 128
  - D_over_d: 3.0
    mu: 0.1
    N: 50
    trials: 256
    base: 128
