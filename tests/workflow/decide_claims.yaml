# Claims on the ci grid's coordinates for tests/workflow/test_decide.py (not the paper's): one
# undecided for lack of trials (4 < min_trials at the first look, 9 at the second), one
# decided at the first look, one that no trial can decide (its points are off the grid).
defaults:
  n_boot: 200
  min_trials: 10
claims:
  - id: undecided_J
    claim: (test) J at D/d = 2.5, mu = 0.4, N = 10 is at most 0.5.
    source: test
    figure: fig2a
    published: "<= 0.5"
    statistic: {kind: J_value, at: 2.5}
    data: [{sweep: n_scan, select: {mu: 0.4, N: 10}}]
    verdict: {rule: at_most, limit: 0.5}
  - id: decided_share
    claim: (test) J at D/d = 2.0, mu = 0.4, N = 20 is at most 1 (shown with any trial).
    source: test
    figure: fig2a
    published: "<= 1"
    statistic: {kind: J_value, at: 2.0}
    data: [{sweep: n_scan, select: {mu: 0.4, N: 20}}]
    options: {min_trials: 1}
    verdict: {rule: at_most, limit: 1.0}
  - id: off_grid
    claim: (test) a point the grid lacks.
    source: test
    figure: fig2a
    published: "> 0"
    statistic: {kind: J_difference, a: [2.73], b: [2.75]}
    data: [{sweep: n_scan, select: {mu: 0.4, N: 10}}]
    verdict: {rule: sign, direction: positive, min_effect: 0.0}
