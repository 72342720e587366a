# Published claims of Zhou et al., "Clogging-flowing transition of granular media in a 2D
# vertical pipe", as data. `pipeclog.checks` measures each one from the sweep datasets.
#
# Per claim:
#   id         unique, used as the key of report.json
#   claim      the sentence it comes from, in our own short words
#   source     where the paper says it (section / figure / equation)
#   figure     the figure id that shows it (figures/<figure>.*)
#   published  the paper's value (a number, or a text for a qualitative claim)
#   statistic  what measures it (kind + parameters; see paper_checks/README.md)
#   data       candidate (sweep, selection) pairs; the first one present is used, except with
#              `pool: true` (one curve from all present candidates: the refinement sweeps near
#              an edge and the coarse figure sweeps) and for arch_share (pools every candidate)
#   verdict    the rule that decides it, from the claim's interval (level: the checks' level,
#              1 - alpha / looks of the decide loop, config key decide):
#                within:   pass if the whole interval lies inside [published - tolerance,
#                          published + tolerance]; fail if it lies wholly outside; else
#                          undecided (an equivalence test)
#                sign:     pass if the interval lies beyond min_effect on the claimed side
#                          (direction positive / negative); fail if it lies below min_effect;
#                          else undecided. min_effect > 0 where the paper claims an effect of a
#                          size ("abrupt", "peak"): an effect shown smaller fails.
#                at_most / at_least: pass if the interval lies wholly on the claimed side of
#                          limit; fail if it lies wholly on the other; else undecided.
#   explain    what could explain a difference, where the paper itself hints at it
#   decision   (comment) why this statistic is the paper's quantity
#
# D/d values are the grid of Table II (supplement): d = 10 mm gives 2.0, 2.1, ..., 2.5, 2.55,
# 2.6, 2.65, 2.7, 2.73, 2.75, 2.8, 2.85, 2.9, 2.95, 3.0. The onset_* sweeps of the config add
# points 0.02 apart within 0.1 of each published edge.

defaults:
  # The intervals carry the uncertainty; the minima only keep an estimate from resting on a
  # handful of trials (the default config runs 16-32 trials per point, the paper >= 500).
  min_trials: 10            # decided (flowed or clogged), healthy trials a J point needs
  min_events: 10            # clogged trials with a three-disk arch a per-arch statistic needs
  max_unhealthy_share: 0.05 # share of a point's trials with healthy = 0 that we tolerate
  max_undecided_share: 0.05 # share of a point's trials with outcome = 2 (step cap) we tolerate
  n_boot: 2000              # bootstrap replicates
  seed: 20250101            # bootstrap seed (numpy SeedSequence with the claim id)

sources:
  onset_mu04_N50: &onset_mu04_N50
    - {sweep: onset_N, select: {mu: 0.4, N: 50}}
    - {sweep: n_scan, select: {mu: 0.4, N: 50}}
    - {sweep: mu_scan, select: {mu: 0.4, N: 50}}
  mu04_N50: &mu04_N50
    - {sweep: n_scan, select: {mu: 0.4, N: 50}}
    - {sweep: mu_scan, select: {mu: 0.4, N: 50}}
  mu04_N40: &mu04_N40
    - {sweep: n40_d10, select: {mu: 0.4, N: 40}}
    - {sweep: n_scan, select: {mu: 0.4, N: 40}}
  arches_mu04: &arches_mu04
    - {sweep: n40_d10, select: {mu: 0.4, N: 40}}
    - {sweep: n_scan, select: {mu: 0.4, N: 50}}
    - {sweep: mu_scan, select: {mu: 0.4, N: 50}}

claims:
  # ---------------------------------------------------------------- the transition at mu = 0.4
  # decision: (D/d)_c is the edge of the flowing region, where J leaves zero ("clogging occurs
  # in the regions where 2.45 < D/d < 3", "below this line [Eq. 8] there exists a flowing
  # region"), not where J reaches 1/2: the onset statistic (paper_checks/README.md). The J = 1/2
  # crossing is kept as the secondary claims half_crossing_* (reported, its move with N shown).
  - id: transition_mu04
    claim: A critical (D/d)_c of about 2.45 separates flowing from clogging at mu = 0.4.
    source: Results, Fig. 2(a); Eq. 8 with mu = 0.4 gives 2.448
    figure: fig2a
    published: 2.45
    statistic: {kind: onset, range: [2.0, 2.7]}
    pool: true
    data: *onset_mu04_N50
    verdict: {rule: within, tolerance: 0.05}

  - id: transition_mu04_N40
    claim: At N = 40 and mu = 0.4 clogging starts above D/d = 2.45 (besides the peak at 2).
    source: Results, Fig. 1(e) (simulation curve)
    figure: fig1e
    published: 2.45
    statistic: {kind: onset, range: [2.05, 2.7]}   # from 2.05: the peak at 2 is another regime
    pool: true
    data:
      - {sweep: onset_N, select: {mu: 0.4, N: 40}}
      - {sweep: n40_d10, select: {mu: 0.4, N: 40}}
      - {sweep: n_scan, select: {mu: 0.4, N: 40}}
    verdict: {rule: within, tolerance: 0.05}

  # decision: "the increase in N does not affect the value of (D/d)_c": the slope of the onset
  # against log10 N over N = 25 ... 200 (one joint fit, each N its own rise); N = 500 has 4
  # trials a point in the default config and is left out. Within 0.05 per decade: a move of
  # less than the tolerance of (D/d)_c itself over the decade of N the paper shows.
  - id: transition_independent_of_N
    claim: Increasing N does not move (D/d)_c (sharp transition).
    source: Results, Fig. 2(a)
    figure: fig2a
    published: 0.0
    statistic:
      kind: onset_slope
      range: [2.0, 2.7]
      over: N
      transform: log10         # slope in D/d per decade of N
      values: [25, 40, 50, 75, 100, 200]
      b_max: 1.0
    pool: true
    data:
      - {sweep: onset_N, select: {mu: 0.4}}
      - {sweep: n_scan, select: {mu: 0.4}}
    verdict: {rule: within, tolerance: 0.05}

  # decision: secondary, reported: the J = 1/2 crossing rises toward smaller D/d as N grows,
  # because J grows with N at every D/d above the onset. The paper makes no claim on it; the
  # claim below records its move per decade of N so that the report shows it ("sign", J rises
  # with N so the crossing moves down).
  - id: half_crossing_moves_with_N
    claim: (secondary) The D/d where J reaches 1/2 moves down as N grows, unlike the onset.
    source: "not a claim of the paper: follows from J increasing with N (Results, Fig. 2(a))"
    figure: fig2a
    published: "< 0"
    statistic:
      kind: threshold_slope
      method: half_max
      range: [2.0, 2.7]
      over: N
      transform: log10
      values: [25, 40, 50, 75, 100, 200]
    data: [{sweep: n_scan, select: {mu: 0.4}}]
    verdict: {rule: sign, direction: negative, min_effect: 0.0}

  # ------------------------------------------------------------------ Eq. 8 for every mu (Fig. 2c)
  # decision: Eq. 8, (3 - mu^2)/(1 + mu^2), is the edge of the flowing region at each mu: the
  # onset of each mu's J(D/d) at N = 50. For mu = 0.1 and 0.25 the edge lies in 2.73 < D/d < 3,
  # where the paper says its theory "slightly underestimates the actual range": there the claim
  # is onset >= Eq. 8 - 0.05. For mu >= 0.6 Eq. 8 is below 2: no flowing region in 2 <= D/d,
  # i.e. onset <= 2.05. The fit stops below the drop at 2.73 where the edge lies below it, so
  # that the fall of J after 2.73 does not bend the rising law.
  - id: eq8_mu0.1
    claim: The flowing region extends at least to (3 - mu^2)/(1 + mu^2) = 2.960 at mu = 0.1.
    source: Eq. 8; Fig. 2(c); Results (limits of the theory)
    figure: fig2c
    published: 2.960
    statistic: {kind: onset, range: [2.0, 3.0]}
    pool: true
    data:
      - {sweep: onset_mu01, select: {mu: 0.1, N: 50}}
      - {sweep: mu_scan, select: {mu: 0.1, N: 50}}
    verdict: {rule: at_least, limit: 2.910}
  - id: eq8_mu0.25
    claim: The flowing region extends at least to (3 - mu^2)/(1 + mu^2) = 2.765 at mu = 0.25.
    source: Eq. 8; Fig. 2(c); Results (limits of the theory)
    figure: fig2c
    published: 2.765
    statistic: {kind: onset, range: [2.0, 2.95]}
    pool: true
    data:
      - {sweep: onset_mu025, select: {mu: 0.25, N: 50}}
      - {sweep: mu_scan, select: {mu: 0.25, N: 50}}
    verdict: {rule: at_least, limit: 2.715}
  - id: eq8_mu0.3
    claim: The flowing region ends at (3 - mu^2)/(1 + mu^2) = 2.670 at mu = 0.3.
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.670
    statistic: {kind: onset, range: [2.0, 2.73]}
    pool: true
    data:
      - {sweep: onset_mu03, select: {mu: 0.3, N: 50}}
      - {sweep: mu_scan, select: {mu: 0.3, N: 50}}
    verdict: {rule: within, tolerance: 0.05}
  - id: eq8_mu0.4
    claim: The flowing region ends at (3 - mu^2)/(1 + mu^2) = 2.448 at mu = 0.4.
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.448
    statistic: {kind: onset, range: [2.0, 2.7]}
    pool: true
    data:
      - {sweep: onset_N, select: {mu: 0.4, N: 50}}
      - {sweep: mu_scan, select: {mu: 0.4, N: 50}}
    verdict: {rule: within, tolerance: 0.05}
  - id: eq8_mu0.5
    claim: The flowing region ends at (3 - mu^2)/(1 + mu^2) = 2.200 at mu = 0.5.
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.200
    statistic: {kind: onset, range: [2.0, 2.5]}
    pool: true
    data:
      - {sweep: onset_mu05, select: {mu: 0.5, N: 50}}
      - {sweep: mu_scan, select: {mu: 0.5, N: 50}}
    verdict: {rule: within, tolerance: 0.05}
  - id: eq8_mu0.6
    claim: At mu = 0.6 Eq. 8 leaves no flowing region ((3 - mu^2)/(1 + mu^2) = 1.94 < 2).
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.0
    statistic: {kind: onset, range: [2.0, 2.3], clip: [2.0, 3.0]}
    data: [{sweep: mu_scan, select: {mu: 0.6, N: 50}}]
    verdict: {rule: at_most, limit: 2.05}
  - id: eq8_mu0.75
    claim: At mu = 0.75 Eq. 8 leaves no flowing region ((3 - mu^2)/(1 + mu^2) = 1.56 < 2).
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.0
    statistic: {kind: onset, range: [2.0, 2.3], clip: [2.0, 3.0]}
    data: [{sweep: mu_scan, select: {mu: 0.75, N: 50}}]
    verdict: {rule: at_most, limit: 2.05}
  - id: eq8_mu0.9
    claim: At mu = 0.9 Eq. 8 leaves no flowing region ((3 - mu^2)/(1 + mu^2) = 1.21 < 2).
    source: Eq. 8; Fig. 2(c)
    figure: fig2c
    published: 2.0
    statistic: {kind: onset, range: [2.0, 2.3], clip: [2.0, 3.0]}
    data: [{sweep: mu_scan, select: {mu: 0.9, N: 50}}]
    verdict: {rule: at_most, limit: 2.05}

  # ----------------------------------------------------------------------------- trends of J
  # decision: "(D/d)_c decreases when mu increases": the slope of the onset against mu over
  # the mu whose edge lies inside 2 < D/d < 3 (0.25 ... 0.5; at 0.1 the edge is at or beyond
  # 3, at 0.6 and above below 2). A decrease counts when it exceeds 0.5 D/d per unit mu (a fall
  # of 0.125 over mu = 0.25 ... 0.5, more than twice the tolerance of an edge); Eq. 8 falls by
  # 2.3 per unit mu there.
  - id: transition_decreases_with_mu
    claim: (D/d)_c decreases as mu increases.
    source: Results, Fig. 2(b)
    figure: fig2b
    published: "< -0.5 (Eq. 8 slope from mu = 0.25 to 0.5: -2.3)"
    statistic:
      kind: onset_slope
      over: mu
      b_max: 6.0
      curves:
        - {value: 0.25, range: [2.0, 2.95], data: [{sweep: onset_mu025, select: {mu: 0.25, N: 50}}, {sweep: mu_scan, select: {mu: 0.25, N: 50}}]}
        - {value: 0.3, data: [{sweep: onset_mu03, select: {mu: 0.3, N: 50}}, {sweep: mu_scan, select: {mu: 0.3, N: 50}}]}
        - {value: 0.4, data: *onset_mu04_N50}
        - {value: 0.5, data: [{sweep: onset_mu05, select: {mu: 0.5, N: 50}}, {sweep: mu_scan, select: {mu: 0.5, N: 50}}]}
      range: [2.0, 2.73]
    pool: true
    data: [{sweep: mu_scan}]
    verdict: {rule: sign, direction: negative, min_effect: 0.5}

  # decision: the paper's Fig. 2(a): at each D/d of the clogging regime J is higher for larger
  # N. Measured as the slope of the window-mean J against log10 N over N = 25 ... 200 (N = 500
  # has 4 trials a point in the default config).
  - id: J_increases_with_N
    claim: J increases with N.
    source: Results, Fig. 2(a)
    figure: fig2a
    published: "> 0"
    statistic:
      kind: J_window_slope
      window: [2.5, 2.9]       # the clogging regime at mu = 0.4
      over: N
      transform: log10         # slope of the window-mean J per decade of N
      values: [25, 40, 50, 75, 100, 200]
    data: [{sweep: n_scan, select: {mu: 0.4}}]
    verdict: {rule: sign, direction: positive, min_effect: 0.0}

  # decision: "the clogging probability decreases abruptly at D/d = 2.73" (Fig. 2(a, b), every
  # N and mu): J at 2.73 against J just above it, 2.75, averaged over the curves of Figs.
  # 2(a, b) where the drop can show: a curve is left out where J at 2.7 (other trials) is
  # >= 0.95 (stuck at 1 on both sides) or <= 0.05 (no clogging yet). Pooling makes one test,
  # not one per curve. A drop counts as abrupt above 0.05 in J over 0.02 in D/d.
  - id: drop_at_2.73
    claim: J drops abruptly at D/d = 2.73.
    source: Results and Conclusion; Fig. 2(a,b) (dashed line at 2.73)
    figure: fig2a
    published: "> 0.05 (mean over curves of J(2.73) - J(2.75))"
    statistic:
      kind: J_drop
      a: 2.73
      b: 2.75
      saturated_at: 2.7
      saturation: 0.95
      floor: 0.05
      curves:
        - {sweep: n_scan, select: {mu: 0.4}, over: N}
        - {sweep: mu_scan, select: {N: 50}, over: mu}
    data: [{sweep: n_scan}]
    verdict: {rule: sign, direction: positive, min_effect: 0.05}
    explain: The paper links the drop to the bottom wall disk touching two disks above 2.73;
      the N_f claims below test that mechanism.

  # decision: "a second significant decrease in J occurs at around D/d = 2.9" at mu = 0.4,
  # N = 50 (Fig. 2(a)): J just below against just above 2.9, the grid's 2.85 and 2.95. Kept.
  - id: second_decrease_2.9
    claim: A second decrease of J occurs around D/d = 2.9 (mu = 0.4).
    source: Conclusion; Fig. 2(a)
    figure: fig2a
    published: "> 0 (J(2.85) - J(2.95))"
    statistic: {kind: J_difference, a: [2.85], b: [2.95]}
    data: *mu04_N50
    verdict: {rule: sign, direction: positive, min_effect: 0.0}

  # decision: "it becomes very unlikely to form a three-particle arch" at D/d = 3: J at 3.0
  # at most 0.1 ("very unlikely" read as one clog in ten at most). Kept.
  - id: J_near_zero_at_3
    claim: At D/d = 3 a three-disk arch, hence a clog, becomes very unlikely (J near 0).
    source: Results (after Eq. 1); Fig. 2(a)
    figure: fig2a
    published: "~0 (at most 0.1)"
    statistic: {kind: J_value, at: 3.0}
    data: *mu04_N50
    verdict: {rule: at_most, limit: 0.1}

  # decision: the supplement's "J(2.7) > J(2.9) > J(2.5)", at mu = 0.4: the smaller of the
  # two differences, positive. Kept.
  - id: J_order_2.7_2.9_2.5
    claim: At mu = 0.4, J(2.7) > J(2.9) > J(2.5).
    source: Supplement, Sec. III (discussion of Fig. S6)
    figure: fig2a
    published: "> 0 (smaller of the two differences)"
    statistic: {kind: J_chain, points: [2.7, 2.9, 2.5]}
    data: *mu04_N50
    verdict: {rule: sign, direction: positive, min_effect: 0.0}

  # -------------------------------------------------------- the second peak at D/d = 2 (mu >= 0.6)
  # decision: "the second nonmonotonicity in J observed at D/d = 2 for mu >= 0.6": J higher at
  # 2 than at the next point of the paper's grid, 2.1 (a fixed pair: the minimum over a range,
  # used before, is biased low by the scatter of the points it picks from). A peak counts above
  # 0.05 in J.
  - id: second_peak_mu0.6
    claim: J has a second peak at D/d = 2 for mu >= 0.6 (here mu = 0.6).
    source: Results (limits of the theory); Supplement Sec. II; Fig. 2(b)
    figure: fig2b
    published: "> 0.05 (J(2.0) - J(2.1))"
    statistic: {kind: J_difference, a: [2.0], b: [2.1]}
    data: [{sweep: mu_scan, select: {mu: 0.6, N: 50}}]
    verdict: {rule: sign, direction: positive, min_effect: 0.05}
    disagreement: &second_peak_disagreement At the paper's settings and Table II's 500
      trials a point (`paper` preset; the campaign's parts mu_c and mu_d,
      paper_checks/campaign/mu_c.tsv and mu_d.tsv) J(2.0) - J(2.1) is 0.048 - 0.138 =
      -0.09 at mu = 0.6, 0.68 - 0.47 = +0.21 at mu = 0.75 and 0.85 - 0.75 = +0.10 at mu = 0.9,
      that is a peak at D/d = 2 from mu = 0.75 on and none at 0.6, where the paper's Fig. 2(b) has
      one from mu = 0.6. With the default config's `fast` settings (dt = 1e-3 s, Gauss-Seidel
      tolerance 1e-3) the excess is at most small at every mu >= 0.6 (the curve below), so
      the numerical settings move the peak; which of the fast preset's (its time step, or its
      loose tolerance tested every 10 sweeps, which cannot hold even a bare three-disk arch at
      1.3 times its friction threshold, paper_checks/speed_accuracy.md) is not measured. At
      D/d = 2 two disks wedge side by side between the walls, held by the horizontal forces
      the paper invokes; at mu = 0.6 our wedged pairs seldom hold (J(2.0) = 0.05), so in our
      model the friction they need lies above 0.6.
  - id: second_peak_mu0.75
    claim: J has a second peak at D/d = 2 for mu >= 0.6 (here mu = 0.75).
    source: Results (limits of the theory); Supplement Sec. II; Fig. 2(b)
    figure: fig2b
    published: "> 0.05 (J(2.0) - J(2.1))"
    statistic: {kind: J_difference, a: [2.0], b: [2.1]}
    data: [{sweep: mu_scan, select: {mu: 0.75, N: 50}}]
    verdict: {rule: sign, direction: positive, min_effect: 0.05}
    disagreement: *second_peak_disagreement
  - id: second_peak_mu0.9
    claim: J has a second peak at D/d = 2 for mu >= 0.6 (here mu = 0.9).
    source: Results (limits of the theory); Supplement Sec. II; Fig. 2(b)
    figure: fig2b
    published: "> 0.05 (J(2.0) - J(2.1))"
    statistic: {kind: J_difference, a: [2.0], b: [2.1]}
    data: [{sweep: mu_scan, select: {mu: 0.9, N: 50}}]
    verdict: {rule: sign, direction: positive, min_effect: 0.05}
    disagreement: *second_peak_disagreement

  # -------------------------------------------------------------------------- arch geometry
  # decision: Fig. 4(c) draws the mean angle against Eq. 1 over the whole range: the largest
  # deviation of the per-point mean (both angles of each three-disk arch) from Eq. 1, within
  # 0.05 rad. A maximum over points leans high with scatter, which can only make a pass harder.
  - id: theta_eq1
    claim: The mean arch angle follows Eq. 1, theta = arccos(D/(2d) - 1/2).
    source: Eq. 1; Fig. 4(b,c) (d = 10 mm, N = 40, mu = 0.4)
    figure: fig4c
    published: 0.0
    statistic: {kind: theta_deviation, range: [2.05, 2.95]}   # largest |mean theta - Eq. 1|, rad
    data: *mu04_N40
    verdict: {rule: within, tolerance: 0.05}
    explain: Eq. 1 assumes a symmetric arch; the paper finds wider theta distributions above
      D/d = 2.5, which move the mean where the distribution is skewed.

  # decision: "hardly depends on mu": the change of the mean angle across mu = 0.1 ... 0.9 by a
  # least-squares line through the per-mu means (the range max - min, used before, is biased
  # above zero by the scatter of the means), within 0.05 rad (3 degrees).
  - id: theta_independent_of_mu
    claim: The mean arch angle hardly depends on mu (D/d = 2.7).
    source: Results (after Eq. 1); Supplement Fig. S4(a)
    figure: figS4a
    published: 0.0
    statistic: {kind: theta_range, at: 2.7, over: mu, measure: change}   # rad, see decision
    data: [{sweep: mu_scan, select: {N: 50}}]
    verdict: {rule: within, tolerance: 0.05}
    disagreement: The mean angle at D/d = 2.7 stays within 0.025 rad of Eq. 1 (0.555 rad) for
      mu <= 0.6 but falls by 0.07-0.08 rad at mu = 0.75 and 0.9 (the values below); mu = 0.1
      and 0.25 have no three-disk clog at 2.7 to measure. High friction lets asymmetric arches
      hold, whose two angles are not both the symmetric arch's; their mean moves down. The
      paper's Fig. S4(a) may pool fewer high-mu arches, or read "hardly" at a coarser scale than
      our 0.05 rad; the per-mu means are the measurement to compare with its figure.

  # decision: "clogging is mediated by a three-particle arch" for 2 < D/d < 3: the share of
  # clogs with an identified arch whose arch has three disks, within 0.05 of 1. Kept. n_scan
  # counts at N <= 200 only: config/config.yaml runs its N = 500 points at the fast preset,
  # which leaves J unchanged but not the arches (config/config.yaml, "Engine settings").
  - id: three_disk_arches
    claim: Every clog for 2 < D/d < 3 is mediated by a three-disk arch.
    source: Results (discussion of Fig. 3); Fig. 3(c)
    figure: fig3c
    published: 1.0
    statistic: {kind: arch_share, size: 3, open_range: [2.0, 3.0]}
    data:
      - {sweep: n_scan, select: {N: 25}}
      - {sweep: n_scan, select: {N: 40}}
      - {sweep: n_scan, select: {N: 50}}
      - {sweep: n_scan, select: {N: 75}}
      - {sweep: n_scan, select: {N: 100}}
      - {sweep: n_scan, select: {N: 200}}
      - {sweep: mu_scan}
      - {sweep: n40_d10}
      - {sweep: n40_d12}
    verdict: {rule: within, tolerance: 0.05}

  # ------------------------------------------------------------------------ arch contact forces
  # decision: Fig. 5(a) at the transition (D/d = 2.5, mu = 0.4): the median over disk-disk
  # arch contacts of f_t / ((1 - cos theta) f_n / sin theta), within 0.15 of 1. Kept.
  - id: ft_eq7_near_transition
    claim: In arches near the transition f_t is close to (1 - cos theta) f_n / sin theta.
    source: Results, Fig. 5(a); Eq. 7
    figure: fig5a
    published: 1.0
    statistic: {kind: contact_ratio, mode: eq7, at: 2.5, kinds: [0]}   # median f_t / (tan(theta/2) f_n)
    data: *arches_mu04
    verdict: {rule: within, tolerance: 0.15}

  # decision: "f_t becomes very nearly equal to but marginally less than mu f_n" near the
  # transition: the median of f_t / (mu f_n) over arch contacts within 0.1 of 1. Kept.
  - id: mobilized_friction_D2.5_mu0.4
    claim: Near the transition (D/d = 2.5, mu = 0.4) arch contacts nearly reach f_t = mu f_n.
    source: Results (Fig. 5(a)); Supplement Fig. S5(a)
    figure: figS5a
    published: 1.0
    statistic: {kind: contact_ratio, mode: mobilized, at: 2.5, kinds: [0, 1]}   # median f_t / (mu f_n)
    data: *arches_mu04
    verdict: {rule: within, tolerance: 0.1}
    explain: By Eqs. 4-6 the disk-disk and disk-wall contacts saturate together; a solver
      tolerance that leaves residual force imbalance lowers the mobilized friction.

  - id: mobilized_friction_mu0.3_D2.7
    claim: Near the transition (mu = 0.3, D/d = 2.7) arch contacts nearly reach f_t = mu f_n.
    source: Supplement Fig. S5(b)
    figure: figS5b
    published: 1.0
    statistic: {kind: contact_ratio, mode: mobilized, at: 2.7, kinds: [0, 1]}
    data: [{sweep: mu_scan, select: {mu: 0.3, N: 50}}]
    verdict: {rule: within, tolerance: 0.1}

  # -------------------------------------------------------------------------- bulk contacts
  # decision: Fig. 5(b): N_f "starts to increase (decrease) for D/d ~ 2.73": the mean over
  # clogs at the two points after 2.73 minus the two before, with the claimed sign. The paper
  # gives no size, so any shown change of the claimed sign passes (min_effect 0). Kept.
  - id: Nf_pp_rises_at_2.73
    claim: Disk-disk contacts per disk N_f start to increase at D/d ~ 2.73 (mu = 0.4).
    source: Results, Fig. 5(b)
    figure: fig5b
    published: "> 0 (mean over 2.75, 2.8 minus mean over 2.65, 2.7)"
    statistic: {kind: mean_difference, variable: N_f_pp, after: [2.75, 2.8], before: [2.65, 2.7]}
    data: *arches_mu04
    verdict: {rule: sign, direction: positive, min_effect: 0.0}

  - id: Nf_pw_falls_at_2.73
    claim: Disk-wall contacts per disk N_f start to decrease at D/d ~ 2.73 (mu = 0.4).
    source: Results, Fig. 5(b)
    figure: fig5b
    published: "< 0 (mean over 2.75, 2.8 minus mean over 2.65, 2.7)"
    statistic: {kind: mean_difference, variable: N_f_pw, after: [2.75, 2.8], before: [2.65, 2.7]}
    data: *arches_mu04
    verdict: {rule: sign, direction: negative, min_effect: 0.0}
