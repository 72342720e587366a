# Speed against accuracy (pipeclog.studies.convergence): the engine's accuracy knobs (dt, tol,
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
# The commands read the study's block from results/<name>/<study>/block.json (rule
# study_block, also the power study's: workflow/rules/power.smk; rewritten when the block
# changes, so the report reruns) and compute a job's spec from it (its engine settings, the
# scenes, the trials, the seed); a job reruns exactly when its own spec changes (its `spec`
# param; the block file is ancient() to it).
#
# The commands are pipeclog.cli.studies' (`pipeclog convergence ...` once the top-level
# dispatcher names them; until then `python -m pipeclog.cli ...`).

import re

from pipeclog.cli import studies as _studies
from pipeclog.studies.convergence import design as _conv

_CONV_BLOCK = _conv.block_with_defaults(config.get("convergence", {}))
_CONV_IDS = [s.id for s in _conv.settings_of(_CONV_BLOCK)]
# the study's outputs, for the Snakefile's `all` target
CONVERGENCE = [
    f"{RESULTS}/convergence/convergence.nc",
    f"{RESULTS}/figures/speed_accuracy.png",
    f"{RESULTS}/paper_checks/speed_accuracy.md",
]
# study -> its block with defaults (JSON text); power.smk adds "power"
_BLOCKS = {"convergence": _studies.spec_text(_CONV_BLOCK)}


rule study_block:
    # written again when the block changes (the params trigger)
    localrule: True
    output:
        "results/{cfg}/{study}/block.json",
    log:
        "results/{cfg}/logs/{study}/block.log",
    wildcard_constraints:
        study="convergence|power",
    params:
        text=lambda w: _BLOCKS[w.study],
    run:
        _studies.write_block(params.text, output[0], log[0])


rule convergence_setting:
    input:
        block=ancient("results/{cfg}/convergence/block.json"),
    output:
        "results/{cfg}/convergence/settings/{setting}.nc",
    log:
        "results/{cfg}/logs/convergence/{setting}.log",
    benchmark:
        "results/{cfg}/benchmarks/convergence/{setting}.tsv"
    wildcard_constraints:
        setting="|".join(re.escape(i) for i in _CONV_IDS),
    params:
        spec=lambda w: _studies.spec_text(_conv.spec_of(_CONV_BLOCK, w.setting, config["seed"])),
        seed=config["seed"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.cli convergence run"
        " --block {input.block} --setting {wildcards.setting} --seed {params.seed}"
        " --threads {threads} --out {output} > {log} 2>&1"


rule convergence:
    input:
        unpack(lambda w: POWER_FOR_REPORT),  # with a power study, its results open the page
        settings=expand(f"{RESULTS}/convergence/settings/{{setting}}.nc", setting=_CONV_IDS),
        block=f"{RESULTS}/convergence/block.json",
    output:
        nc=CONVERGENCE[0],
        figure=report(
            CONVERGENCE[1],
            caption="../../src/pipeclog/figures/captions/speed_accuracy.rst",
            category="Speed and accuracy",
        ),
        table=CONVERGENCE[2],
    log:
        f"{RESULTS}/logs/convergence/report.log",
    params:
        power=lambda w, input: (
            f"--power {input.power} --accuracy {input.accuracy}"
            + (f" --power-against {input.vs}" if input.get("vs") else "")
            if input.get("power")
            else ""
        ),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli convergence report --block {input.block}"
        " --inputs {input.settings} --nc {output.nc} --figure {output.figure}"
        " --table {output.table} {params.power} > {log} 2>&1"
