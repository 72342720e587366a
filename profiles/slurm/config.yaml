# Snakemake profile: the workflow on a SLURM cluster through snakemake-executor-plugin-slurm
# (pip install -r envs/requirements-slurm.txt). Run from the repository root, on a login node,
# with the project's environment activated (the jobs inherit it: sbatch --export=ALL):
#
#   snakemake simulations --profile profiles/slurm --configfile config/config.yaml
#
# (the target first: --configfile, --default-resources, ... take several values)
#
# profiles/slurm/README.md has the whole story (README.md points to it);
# .ci/slurm_test.sh runs this profile against a real single-node SLURM.
#
# Resources: every rule that runs as a SLURM job declares its own, and the plugin turns them
# into sbatch options; nothing is repeated here:
#   threads          -> --cpus-per-task  (simulate: config key jobs.threads; the rest: 1)
#   resources.mem_mb -> --mem            (simulate: jobs.mem_mb; aggregate, figures,
#                                         paper_checks_report: 2000; probe: 1000)
#   resources.runtime (minutes) -> -t    (simulate: pipeclog.grid.runtime_minutes, i.e.
#                                         3 x (start-up + chunk x the bench's measured
#                                         seconds per trial at N for the sweep's preset),
#                                         at least 5 min (src/pipeclog/pipeline/costs.yaml;
#                                         profiles/slurm/README.md, "Job runtimes");
#                                         aggregate, figures 10; probe 30;
#                                         paper_checks_report 15)
# To change one for a cluster, override per rule, e.g. (note that a --set-resources on the
# command line replaces this whole key):
#   set-resources:
#     simulate:
#       mem_mb: 4000
#       runtime: 120
#       cpus_per_task: 2        # then also set jobs.threads: 2 in the config
#
# Partition and account are deliberately NOT set here (they are the user's/site's): pass
#   --default-resources slurm_account=<account> slurm_partition=<partition>
# or keep them in your own profile and give both, yours last:
#   snakemake simulations --profile profiles/slurm --profile ~/.config/snakemake/mycluster ...
# with, in ~/.config/snakemake/mycluster/config.yaml:
#   default-resources:
#     slurm_account: <account>
#     slurm_partition: <partition>
# (This profile has no `default-resources:` key, so yours is not overridden. Without a
# partition the plugin takes the cluster's default one (`sinfo`); without an account it
# guesses one from `sacct` or submits without -A. Because the plugin then passes -p/-A
# explicitly, SBATCH_PARTITION / SBATCH_ACCOUNT in the environment only apply where it
# finds no default partition / guesses no account: prefer the resources above.)
#
# Job sizes. One `simulate` job runs `chunk` trials of one grid point (config key
# sweeps.<sweep>.chunk, default 50). A job should last minutes, not seconds: thousands of
# short jobs hurt the scheduler and drown in queueing and start-up (~5-10 s per job for
# Snakemake and numba). With config/config.yaml (chunk 250, ~0.13 core-s per N = 50 trial,
# ~10 at N = 500) an N = 50 chunk takes ~35 s, N = 500 ~40 min. Two ways
# to make jobs longer, neither changes any result (seeds depend on the trial index only):
#   1. (recommended) a larger chunk for the sweep, in a copy of the config, e.g.
#      `chunk: 500` (one job per grid point, as long as trials <= 500); the sweep's chunks
#      are then redone once;
#   2. Snakemake job groups, bundling several simulate jobs into one SLURM job, e.g. on the
#      command line (not here, so that a plain run is not affected):
#        --groups simulate=sims --group-components sims=10
#      Measured with plugin 2.8.0 / jobstep 0.6.1 (.ci/slurm_test.sh with SLURM_RUN_ARGS):
#      the group job requests the SUM of its members' CPUs and memory (10 x jobs.threads
#      CPUs, 10 x jobs.mem_mb) but runs them one after the other, so most of that sits idle;
#      prefer 1. unless a larger chunk is not wanted.
# Check the job count first: snakemake simulations --profile profiles/slurm ... -n --quiet rules

executor: slurm

# SLURM jobs queued or running at once (the plugin submits no more than this); well under
# the usual per-user submit limits
jobs: 200

# the shared filesystem may show a finished job's outputs late
latency-wait: 60

# a failed job (node failure, preemption, a transient error) is resubmitted twice with the
# same resources; a job that keeps failing fails the run
restart-times: 2

# after a crash or a cancelled run, redo the jobs that were interrupted instead of stopping
rerun-incomplete: true

# keep running the independent jobs when one fails; resuming later redoes only what is
# missing
keep-going: true

printshellcmds: true
