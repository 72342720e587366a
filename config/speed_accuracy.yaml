# The speed/accuracy study with power (issue "Speed against accuracy, with the power to tell
# settings apart"): the knob screening of quick.yaml's `convergence:` block, plus the presets
# and per-phase candidates against a converged reference, paired on 1280-1792 trials a scene,
# and an N = 500 scene for the presets.
# Layered on quick.yaml (its sweeps and knob screening stay):
#   snakemake --cores 2 power --configfile config/quick.yaml config/speed_accuracy.yaml
#   snakemake --cores 2 convergence --configfile config/quick.yaml config/speed_accuracy.yaml
#   snakemake --cores 2 publish_convergence --configfile config/quick.yaml config/speed_accuracy.yaml
# (`convergence` is the knob screening with this study's results first: the table
# paper_checks/speed_accuracy.md and the figure figures/speed_accuracy.png)
# Cost: the measured figures are in paper_checks/speed_accuracy.md (cost column); about
# 47,000 core-s in all (13 core-hours: at N = 50 the reference 5,200, converged 4,300, fine
# 7,100, newton 3,000, paper 1,900; at N = 500 paper 17,400, dep_fast 3,800, fast 2,800),
# more than a session: run it in parts and keep each part's jobs in the archive below
#   snakemake --cores 2 power_pack --configfile config/quick.yaml config/speed_accuracy.yaml
#   (every job; after part of a run: pipeclog power-archive pack
#   --archive paper_checks/power results/speed_accuracy/power/jobs/*/*.nc)
#   snakemake --cores 1 power_status --configfile config/quick.yaml config/speed_accuracy.yaml
name: speed_accuracy
publish:
  figures: figures
  checks: paper_checks
  files: [speed_accuracy]   # this study's outputs only
seed: 20250101
power:
  d: 0.01
  N: 50
  scenes:
    - {D_over_d: 2.5, mu: 0.4, trials: 1280}
    - {D_over_d: 2.6, mu: 0.4}
    - {D_over_d: 2.8, mu: 0.4, trials: 1280}
    - {D_over_d: 2.7, mu: 0.3}   # just above its Eq. 8 boundary, (3 - mu^2)/(1 + mu^2) = 2.67
    # the paper's largest N, the campaign's main cost: the presets and the cheap deposition,
    # against the paper preset (a converged reference costs ~50 core-s a trial there); J is
    # about 0.25 at D/d = 2.46 and 0.9 at 2.5 (8 fast trials each). First 2048 pairs for a
    # half-width of 0.03: the discordance is 0.47 on the first 285-292 pairs (fast and
    # dep_fast against paper: at J ~ 0.6 as good as independent outcomes, 2 J (1 - J)), which
    # asks for ~1990; jobs of 64 trials (~10 core-min with paper), so a session can stop
    # between them. 2304: at 2048 trials fast's interval against paper was 0.0305 wide on each
    # side (1817 pairs decided in both at a discordance of 0.44, which asks for 1879)
    - {D_over_d: 2.48, mu: 0.4, N: 500, trials: 2304, chunk: 64,
       settings: [paper, fast, dep_fast], reference: paper}
  trials: 1792   # the scenes where J is near 1/2 (discordance up to 0.39 at 1536 pairs, so
                 # up to ~1670 pairs for a half-width of 0.03); 1280 where it is not (the
                 # presets' discordance there, 0.16-0.27 at 512 pairs, asks for 660-1140)
  chunk: 256
  # finished jobs, committed (pipeclog.studies.power.store): `snakemake -c2 power_pack ...`
  # after a run or part of one; a later run restores them instead of simulating
  archive: paper_checks/power
  target_half_width: 0.03
  reference: reference
  settings:
    # converged contact problems (nncg to a complementarity residual of 1e-6) at half the
    # paper's time step, in both phases
    reference: {solver: nncg, residual_tol: 1.0e-6, dt: 2.5e-4}
    paper: {preset: paper}
    fast: {preset: fast}
    # a preset too: 1024 pairs a scene, as its discordance at 256 (0.06-0.22) asks for
    # 240-906 for a half-width of 0.03 (~1.8 core-s a trial)
    fine: {preset: fine, trials: 1024}
    # converged contact problems at the paper's time step
    converged: {solver: nncg, residual_tol: 1.0e-6}
    # the same target by the proximal Newton hand-over (engine/newton.py): 1.4-1.8x cheaper
    # than nncg per N = 50 trial (BENCHMARKS.md, "A proximal Newton hand-over")
    newton: {solver: newton, residual_tol: 1.0e-6}
    # the paper's discharge after the fast preset's deposition (dt 1e-3 s, tol 1e-3)
    dep_fast: {deposition_dt: 1.0e-3, deposition_tol: 1.0e-3, deposition_check_every: 10}
    # converged discharge after the fast preset's deposition (the same packings as fast's
    # and dep_fast's: the three differ only in the discharge)
    converged_dep_fast: {solver: nncg, residual_tol: 1.0e-6, deposition_solver: nlgs,
                         deposition_dt: 1.0e-3, deposition_tol: 1.0e-3,
                         deposition_check_every: 10}
    # converged discharge after a deposition at dt = 1e-3 s with the paper's tolerance: added
    # when the errors without sampling (pipeclog.studies.accuracy) showed that the fast
    # deposition's solver settings (tol 1e-3 tested every 10 sweeps) release a bare
    # three-disk arch from a bed still moving at ~6e-6 m/s, after which it falls even at 1.3
    # times its threshold friction, whatever the discharge's solver
    converged_dep_dt: {solver: nncg, residual_tol: 1.0e-6, deposition_solver: nlgs,
                       deposition_dt: 1.0e-3}
