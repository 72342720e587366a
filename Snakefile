# pipeclog: the simulations of Zhou et al., "Clogging-flowing transition of granular media in
# a 2D vertical pipe", as a reproducible workflow (config/README.md explains the configs).
#
#   snakemake -c2 figures        every paper figure and the checks' report at the paper's own
#                                statistics (Table II; config/config.yaml), from the campaign's
#                                archive, a sample of it re-simulated and the outputs compared
#                                with the committed showcase
#   snakemake -c2 publish        copy them into the showcase, figures/ and paper_checks/
#   snakemake -c2 figures --config from_scratch=true        every trial simulated instead
#   snakemake -c2 figures --configfile config/quick.yaml    every figure from scratch, fewer trials
#   snakemake -c2 figures --configfile mine.yaml            your own sweeps, their figures only
#   snakemake -c2 all --configfile config/ci.yaml           tiny grid, every rule
#   snakemake figures --report report.html                  HTML report of a finished run
#
# A --configfile replaces config/config.yaml; several are merged in order (later keys win);
# name the target before --configfile, which takes every word after it as a file.
# Every output goes under results/<name>/, <name> from the last config file (its `name` key,
# else its file stem): runs of different configs never share or overwrite a file, and the
# committed showcase (figures/, paper_checks/report.*) is written only by `publish`.
#
# results/<name>/                            git-ignored
# |-- chunks/<sweep>/<settings hash>/        rule simulate: one file per grid point and
# |       d<d>_Dd<D/d>_mu<mu>_N<N>_t<start>-<stop>.nc    trial range (d in m)
# |-- sweeps/<sweep>.nc                      rule aggregate: (D_over_d, mu, N, trial), J
# |-- tables/<sweep>.tsv                     rule aggregate: J per point (in the report)
# |-- probes/<probe>.nc                      rule probe: snapshot runs for Figs. 3, S3, movie
# |-- figures/                               workflow/rules/figures.smk (list FIGURES), sweep_<sweep>.png
# |-- paper_checks/                          workflow/rules/checks.smk (list CHECKS)
# |-- convergence/                           workflow/rules/convergence.smk
# |-- logs/<rule>/...                        one log per job
# `-- benchmarks/<rule>/...                  Snakemake benchmark: one tsv per job

import os
import re
import subprocess
import sys

from snakemake.logging import logger
from snakemake.utils import min_version

from pipeclog.pipeline import campaign, configs, costs, grid, plan
from pipeclog.studies import filling as _filling
from pipeclog.studies import spheres as _spheres

min_version("8.0")

SRC = os.path.join(workflow.basedir, "src")
# the rules run this checkout's package, whichever environment (pip venv or --use-conda)
shell.prefix(f"set -euo pipefail; export PYTHONPATH={SRC}${{{{PYTHONPATH:+:$PYTHONPATH}}}}; ")


if not workflow.overwrite_configfiles:

    configfile: os.path.join(workflow.basedir, "config", "config.yaml")


try:
    # a bad config stops here in one line naming the key, the value and what is allowed (the
    # words of `pipeclog config validate`), before any job: the schema (an unknown key at any
    # level is named), then the sweeps (with a hint on layering), then the checks beyond the
    # schema; prepare also settles the run name (results/<name>/) and merges the decide loop's
    # trials file (relative to the working directory)
    _schema = configs.load_schema()
    if set(config) <= set(_schema["properties"]):  # else the unknown key is named first
        configs.require_sweeps(config, workflow.overwrite_configfiles)
    configs.validate_schema(config, _schema)
    configs.prepare(config, configfiles=workflow.overwrite_configfiles)
    # `snakemake --report` reads a finished run; before one, say so instead of a missing file
    configs.require_finished_for_report(config, sys.argv, workflow.overwrite_configfiles)
except configs.ConfigError as err:
    sys.exit(f"pipeclog: {err}")
RESULTS = grid.results_dir(config)


report: "workflow/report/workflow.rst"


wildcard_constraints:
    **{**grid.WILDCARDS, "cfg": re.escape(config["name"])},


include: "workflow/rules/simulate.smk"
include: "workflow/rules/campaign.smk"


include: "workflow/rules/figures.smk"
include: "workflow/rules/checks.smk"
include: "workflow/rules/convergence.smk"
include: "workflow/rules/power.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/publish.smk"


onstart:
    # before the first job: what the run will do and what it will cost (the cost model), then
    # the kernels compiled once (or loaded from the cache, ~1 s), so that the simulate jobs
    # that start together never compile the same kernels at once
    _jobs = list(workflow.dag.needrun_jobs())
    _cores = workflow._cores if workflow.local_exec else None
    for _line in plan.dag_lines(_jobs, config, _ARCHIVED, _cores,
                                 measured=plan.measured_costs(_CAMPAIGN.get("archive"))):
        logger.info(_line)
    if any(j.rule.name in ("simulate", "probe", "verify_archive") for j in _jobs):
        logger.info("pipeclog: loading the engine's kernels (compiled once per engine version)")
        # the rules' python (PATH), with this checkout's package, as the rules run it
        _env = {**os.environ, "NUMBA_NUM_THREADS": "1",
                "PYTHONPATH": os.pathsep.join(filter(None, [SRC, os.environ.get("PYTHONPATH")]))}
        if subprocess.run(["python", "-m", "pipeclog.cli", "warm", "--kinds", _WARM_KINDS],
                          env=_env).returncode:
            logger.warning("pipeclog: pipeclog warm failed; each job compiles what it needs")


rule all:
    default_target: True
    localrule: True
    input:
        grid.sweep_paths(config),
        FIGURES,
        CHECKS,
        CONVERGENCE,
        CONTACT,
        MEMORY,
        FILLING,
        SPHERES,
        VERIFY,


rule simulations:
    localrule: True
    input:
        grid.sweep_paths(config),
        VERIFY,


rule figures:
    localrule: True
    input:
        FIGURES,
        FIGURE_CHECKS,
        MEMORY,
        FILLING,
        SPHERES,
        VERIFY,
        SHOWCASE_CHECK,


rule paper_checks:
    localrule: True
    input:
        CHECKS,
        VERIFY,

