# Speed against accuracy (pipeclog.convergence): the engine's accuracy knobs (dt, tol,
# max_iter, check_every, order, theta, cold/warm start) measured on reference scenes, each
# knob changed alone from the base preset, against the finest setting (the reference).
# The config's `convergence:` block (schema: config/config.schema.yaml) sets scenes, trials
# and knob values. One `convergence_setting` job per setting (every scene, one thread, so
# its CPU time is its cost), then `convergence` writes the study dataset, the figure and
# the table:
#
#   snakemake -c2 convergence     results/<name>/convergence/convergence.nc,
#                                 results/<name>/figures/speed_accuracy.png,
#                                 results/<name>/paper_checks/speed_accuracy.md
#
# A setting's job reruns only when what decides it changes (its engine settings, the scenes,
# the trials, the seed: its `spec` param).

import json
import re

from pipeclog import convergence as _conv

_CONV_BLOCK = _conv.block_with_defaults(config.get("convergence", {}))
_CONV_IDS = [s.id for s in _conv.settings_of(_CONV_BLOCK)]
# the study's outputs, for the Snakefile's `all` target
CONVERGENCE = [
    f"{RESULTS}/convergence/convergence.nc",
    f"{RESULTS}/figures/speed_accuracy.png",
    f"{RESULTS}/paper_checks/speed_accuracy.md",
]


rule convergence_setting:
    output:
        "results/{cfg}/convergence/settings/{setting}.nc",
    log:
        "results/{cfg}/logs/convergence/{setting}.log",
    benchmark:
        "results/{cfg}/benchmarks/convergence/{setting}.tsv"
    wildcard_constraints:
        setting="|".join(re.escape(i) for i in _CONV_IDS),
    params:
        spec=lambda w: json.dumps(_conv.spec_of(_CONV_BLOCK, w.setting, config["seed"])),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.convergence run --spec {params.spec:q}"
        " --threads {threads} --out {output} > {log} 2>&1"


rule convergence:
    input:
        expand(f"{RESULTS}/convergence/settings/{{setting}}.nc", setting=_CONV_IDS),
    output:
        nc=CONVERGENCE[0],
        figure=report(
            CONVERGENCE[1],
            caption="../src/pipeclog/figures/captions/speed_accuracy.rst",
            category="Speed and accuracy",
        ),
        table=CONVERGENCE[2],
    log:
        f"{RESULTS}/logs/convergence/report.log",
    params:
        block=json.dumps(_CONV_BLOCK),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/environment.yaml"
    shell:
        "python -m pipeclog.convergence report --block {params.block:q} --inputs {input}"
        " --nc {output.nc} --figure {output.figure} --table {output.table} > {log} 2>&1"
