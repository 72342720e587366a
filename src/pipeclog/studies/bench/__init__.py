"""`pipeclog bench`: what the engine costs, on fixed reference workloads.

Workloads (each timed in one process after a warm-up, so compile time is reported apart):
  trial_N50      full trials of the protocol, N = 50, mu = 0.4, D/d = 2.6, one core
  trial_N500     full trial, N = 500, mu = 0.4, D/d = 2.3, one core
  static_N200    a settled column of N = 200 on its plate (D/d = 2.6): pure solver throughput
Figures: seconds per trial (median over trials run one by one), steps per second, contacts
per step, Gauss-Seidel sweeps per step, nanoseconds per contact update (one single-contact
solve inside a sweep: core time / solves; the solver skips contacts whose inputs did not
change, so ns per visit = core time / (sweeps x contacts) is given too), the deposition's
share of the work, the solver alone on one step of the static column against its floor (the
same solves with none of the solver's bookkeeping), the speedup of a batch from one core to
all, peak memory, and the projected cost of config/config.yaml (the paper's) and
config/quick.yaml from measured per-N costs of the preset each of their sweeps uses, plus
the measured start-up of each simulation job (imports, loading the compiled kernels,
writing the chunk file).
"""
