# pipeclog: the simulations of Zhou et al., "Clogging-flowing transition of granular media in
# a 2D vertical pipe", as a reproducible workflow (config/README.md explains the configs).
#
#   snakemake -c2 figures                                   every figure, default config
#   snakemake -c2 --configfile config/paper.yaml simulations    the full campaign (Table II)
#   snakemake -c2 --configfile config/ci.yaml all              tiny grid, every rule
#   snakemake --report report.html                         HTML report (figures, tables)
#
# A --configfile replaces config/config.yaml (it is not merged into it).
#
# results/                                   git-ignored
# |-- chunks/<sweep>/<settings hash>/        rule simulate: one file per grid point and
# |       d<d>_Dd<D/d>_mu<mu>_N<N>_t<start>-<stop>.nc    trial range (d in m)
# |-- sweeps/<sweep>.nc                      rule aggregate: (D_over_d, mu, N, trial), J
# |-- tables/<sweep>.tsv                     rule aggregate: J per point (in the report)
# |-- logs/<rule>/...                        one log per job
# `-- benchmarks/<rule>/...                  Snakemake benchmark: one tsv per job
# figures/                                   workflow/figures.smk (list FIGURES)
# paper_checks/                              workflow/checks.smk (list CHECKS)

import os

from snakemake.utils import min_version, validate

from pipeclog import grid

min_version("8.0")

SRC = os.path.join(workflow.basedir, "src")
# the rules run this checkout's package, whichever environment (pip venv or --use-conda)
shell.prefix(f"set -euo pipefail; export PYTHONPATH={SRC}${{{{PYTHONPATH:+:$PYTHONPATH}}}}; ")


if not workflow.overwrite_configfiles:

    configfile: os.path.join(workflow.basedir, "config", "config.yaml")


validate(config, "config/config.schema.yaml")
grid.prepare(config)  # merges decide.trials_file (relative to the working directory)


report: "workflow/report/workflow.rst"


wildcard_constraints:
    **grid.WILDCARDS,


include: "workflow/simulate.smk"


for _stage in ("figures", "checks", "convergence"):
    if os.path.exists(os.path.join(workflow.basedir, "workflow", f"{_stage}.smk")):

        include: f"workflow/{_stage}.smk"


FIGURES = globals().get("FIGURES", [])
CHECKS = globals().get("CHECKS", [])
CONVERGENCE = globals().get("CONVERGENCE", [])


rule all:
    default_target: True
    localrule: True
    input:
        grid.sweep_paths(config),
        FIGURES,
        CHECKS,
        CONVERGENCE,


rule simulations:
    localrule: True
    input:
        grid.sweep_paths(config),


rule figures:
    localrule: True
    input:
        FIGURES,


rule paper_checks:
    localrule: True
    input:
        CHECKS,
