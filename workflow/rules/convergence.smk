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
# A setting's job reruns only when what decides it changes (its engine settings, the scenes,
# the trials, the seed: its `spec` param).

import json
import re

from pipeclog.studies import convergence as _conv
from pipeclog.studies import power as _power

_CONV_BLOCK = _conv.block_with_defaults(config.get("convergence", {}))
_CONV_IDS = [s.id for s in _conv.settings_of(_CONV_BLOCK)]
# the study's outputs, for the Snakefile's `all` target
CONVERGENCE = [
    f"{RESULTS}/convergence/convergence.nc",
    f"{RESULTS}/figures/speed_accuracy.png",
    f"{RESULTS}/paper_checks/speed_accuracy.md",
]
# the power study (below) also pairs every setting against this one (the paper preset), if
# it runs one besides its reference
_POWER_VS = _power.second_view(config["power"]) if "power" in config else None
_POWER_VS_NC = [f"{RESULTS}/power/power_against_{_POWER_VS}.nc"] if _POWER_VS else []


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
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.studies.convergence run --spec {params.spec:q}"
        " --threads {threads} --out {output} > {log} 2>&1"


rule convergence:
    input:
        settings=expand(f"{RESULTS}/convergence/settings/{{setting}}.nc", setting=_CONV_IDS),
        # with a power study, its results open the report and the figure
        power=f"{RESULTS}/power/power.nc" if "power" in config else [],
        accuracy=f"{RESULTS}/power/accuracy.json" if "power" in config else [],
        vs=_POWER_VS_NC,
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
        block=json.dumps(_CONV_BLOCK),
        power=lambda w, input: (
            f"--power {input.power} --accuracy {input.accuracy}"
            + (f" --power-against {input.vs}" if input.vs else "") if input.power else ""
        ),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.studies.convergence report --block {params.block:q}"
        " --inputs {input.settings} --nc {output.nc} --figure {output.figure}"
        " --table {output.table} {params.power} > {log} 2>&1"


# J with power (pipeclog.studies.power): the presets and candidate settings against a reference, paired,
# hundreds of trials a scene, one job per (setting, scene, chunk of trials). Only a config with
# a `power:` block runs it (config/speed_accuracy.yaml):
#
#   snakemake -c2 power --configfile config/config.yaml config/speed_accuracy.yaml
#       results/<name>/power/power.nc, accuracy.json (pipeclog.studies.accuracy: errors that need no
#       sampling), results/<name>/paper_checks/speed_accuracy_power.md; with it the
#       `convergence` rule's table and figure open with this study
#
# The study takes hours: its finished jobs are kept in the archive `power.archive`
# (pipeclog.studies.power_archive, one .npz + .json per setting, committed), and a job the archive
# holds with today's spec is restored from it, not simulated. After a run (or part of one):
#
#   snakemake -c2 power_pack --configfile ...      adds every finished job to the archive
#   snakemake -c1 power_status --configfile ...    which jobs are archived, stale, missing
#   snakemake -c1 power_interim --configfile ...   per-scene table over the archived jobs

from pipeclog.studies import power_archive as _power_archive

_POWER_BLOCK = _power.block_with_defaults(config["power"]) if "power" in config else None
_POWER_JOBS = {_power.job_id(*j): j for j in _power.jobs(_POWER_BLOCK)} if _POWER_BLOCK else {}
_POWER_ARCHIVE = (_POWER_BLOCK or {}).get("archive", "")
_POWER_ARCHIVED = _power_archive.sources(_POWER_ARCHIVE)
POWER = (
    [
        f"{RESULTS}/power/power.nc",
        f"{RESULTS}/power/accuracy.json",
        f"{RESULTS}/paper_checks/speed_accuracy_power.md",
    ]
    if _POWER_BLOCK
    else []
)


rule power_chunk:
    input:
        # ancient(): an archive written after the job does not make the job stale
        archive=lambda w: [ancient(p) for p in _power_archive.job_source(
            _POWER_ARCHIVED, _POWER_BLOCK, _POWER_JOBS, w.job, config["seed"])],
    output:
        "results/{cfg}/power/jobs/{job}.nc",
    log:
        "results/{cfg}/logs/power/{job}.log",
    benchmark:
        "results/{cfg}/benchmarks/power/{job}.tsv"
    wildcard_constraints:
        job="|".join(re.escape(i) for i in _POWER_JOBS) or "no-power-study",
    params:
        spec=lambda w: json.dumps(
            _power.spec_of(_POWER_BLOCK, *_POWER_JOBS[w.job], config["seed"])
        ),
        restore=lambda w: " ".join(f"--from-archive {p} --job {w.job}" for p in
                                   _power_archive.job_source(_POWER_ARCHIVED, _POWER_BLOCK,
                                                             _POWER_JOBS, w.job, config["seed"])),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.studies.power run --spec {params.spec:q}"
        " --threads {threads} {params.restore} --out {output} > {log} 2>&1"


rule power_report:
    input:
        [f"{RESULTS}/power/jobs/{j}.nc" for j in _POWER_JOBS],
    output:
        nc=f"{RESULTS}/power/power.nc",
        table=f"{RESULTS}/paper_checks/speed_accuracy_power.md",
        vs=_POWER_VS_NC,
    log:
        f"{RESULTS}/logs/power/report.log",
    params:
        block=json.dumps(_POWER_BLOCK),
        vs=lambda w, output: f"--against-nc {output.vs}" if output.vs else "",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.studies.power report --block {params.block:q} --inputs {input}"
        " --nc {output.nc} --table {output.table} {params.vs} > {log} 2>&1"


rule power_accuracy:
    output:
        f"{RESULTS}/power/accuracy.json",
    log:
        f"{RESULTS}/logs/power/accuracy.log",
    params:
        block=json.dumps(_POWER_BLOCK),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS=1 python -m pipeclog.studies.accuracy --block {params.block:q}"
        " --out {output} > {log} 2>&1"


rule power_pack:
    input:
        [f"{RESULTS}/power/jobs/{j}.nc" for j in _POWER_JOBS],
    log:
        f"{RESULTS}/logs/power/pack.log",
    params:
        archive=_POWER_ARCHIVE,
        dirty="--allow-dirty" if str(config.get("allow_dirty", False)).lower() in (
            "true", "1", "yes") else "",
    threads: 1
    conda:
        "../../envs/environment.yaml"
    shell:
        "test -n {params.archive:q} || {{ echo 'power_pack: set power.archive' >&2; exit 2; }};"
        " python -m pipeclog.studies.power_archive pack --archive {params.archive:q} {params.dirty}"
        " {input} > {log} 2>&1"


rule power_status:
    localrule: True
    log:
        f"{RESULTS}/logs/power/status.log",
    params:
        archive=_POWER_ARCHIVE or "-",
        block=json.dumps(_POWER_BLOCK),
        seed=config["seed"],
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.studies.power_archive status --archive {params.archive:q}"
        " --block {params.block:q} --seed {params.seed} | tee {log}"


rule power_interim:
    # the per-scene table over the archived jobs, while the study is not yet finished
    localrule: True
    output:
        f"{RESULTS}/paper_checks/speed_accuracy_interim.md",
    log:
        f"{RESULTS}/logs/power/interim.log",
    params:
        archive=_POWER_ARCHIVE or "-",
        block=json.dumps(_POWER_BLOCK),
        seed=config["seed"],
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.studies.power_archive interim --archive {params.archive:q}"
        " --block {params.block:q} --seed {params.seed} --table {output} > {log} 2>&1"


rule power:
    localrule: True
    input:
        POWER,
