# Measured cost of a trial, the model behind each simulate job's SLURM runtime
# (pipeclog.pipeline.costs.runtime_minutes; profiles/slurm/README.md, "Job runtimes").
#
# seconds_per_trial: median core-seconds of one trial on one core, by engine preset and N,
# from `pipeclog bench` (full run, not --quick) of 2026-12-13 at commit 531f188 on the
# development machine (AMD EPYC, 2 cores; BENCHMARKS.md, "The run (2026-12-13 ...)": the
# paper preset's and the --accuracy fast run's "seconds per trial by N"). The bench prices
# N = 500 at D/d = 2.3 and every other N at D/d = 2.6, mu = 0.4.
# job_overhead_seconds: a simulate job's start-up besides its trials (interpreter, imports,
# kernel cache, chunk file), measured by the same bench.
# ratio_to_paper: presets the bench has no per-N figures for, priced as the paper preset's
# cost times this ratio (fine: 8.19x the paper preset's cost per N = 50 trial, measured in one
# run by the knob screening of paper_checks/speed_accuracy.md).
# Regenerate on the cluster's own nodes with `pipeclog bench --save-costs FILE` and point the
# config's jobs.cost_file at FILE.
source: "pipeclog bench, 2026-12-13, commit 531f188, AMD EPYC 2 cores (BENCHMARKS.md)"
job_overhead_seconds: 1.6
seconds_per_trial:
  paper: {25: 0.037, 40: 0.073, 50: 0.138, 100: 0.362, 200: 1.08, 500: 11.1}
  fast: {25: 0.011, 40: 0.019, 50: 0.025, 100: 0.055, 200: 0.152, 500: 1.22}
ratio_to_paper:
  fine: 8.19
