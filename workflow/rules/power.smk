# J with power (pipeclog.studies.power): the presets and candidate settings against a
# reference, paired, hundreds of trials a scene, one job per (setting, scene, chunk of trials).
# Only a config with a `power:` block runs it (config/speed_accuracy.yaml):
#
#   snakemake -c2 power --configfile config/config.yaml config/speed_accuracy.yaml
#       results/<name>/power/power.nc, accuracy.json (pipeclog.studies.accuracy: errors that
#       need no sampling), results/<name>/paper_checks/speed_accuracy_power.md; with it the
#       `convergence` rule's table and figure open with this study
#
# The study takes hours: its finished jobs are kept in the archive `power.archive`
# (pipeclog.studies.power.store, one .npz + .json per setting, committed), and a job the
# archive holds with today's spec is restored from it, not simulated. After a run (or part
# of one):
#
#   snakemake -c2 power_pack --configfile ...      adds every finished job to the archive
#   snakemake -c1 power_status --configfile ...    which jobs are archived, stale, missing
#   snakemake -c1 power_interim --configfile ...   per-scene table over the archived jobs
#
# The commands read the block from results/<name>/power/block.json (rule study_block,
# convergence.smk); a job reruns when its own spec changes (its `spec` param).

from pipeclog.studies.power import design as _power
from pipeclog.studies.power import store as _store

_POWER_BLOCK = _power.block_with_defaults(config["power"]) if "power" in config else None
_POWER_JOBS = {_power.job_id(*j): j for j in _power.jobs(_POWER_BLOCK)} if _POWER_BLOCK else {}
_POWER_JOB_NCS = [f"{RESULTS}/power/jobs/{j}.nc" for j in _POWER_JOBS]
_POWER_BLOCK_JSON = f"{RESULTS}/power/block.json"
_POWER_ARCHIVE = (_POWER_BLOCK or {}).get("archive", "")
_POWER_ARCHIVED = _store.sources(_POWER_ARCHIVE)
# every setting is also paired against this one (the paper preset), if the study runs it
# besides its reference
_POWER_VS = _power.second_view(_POWER_BLOCK) if _POWER_BLOCK else None
_POWER_VS_NC = [f"{RESULTS}/power/power_against_{_POWER_VS}.nc"] if _POWER_VS else []
POWER = (
    [
        f"{RESULTS}/power/power.nc",
        f"{RESULTS}/power/accuracy.json",
        f"{RESULTS}/paper_checks/speed_accuracy_power.md",
    ]
    if _POWER_BLOCK
    else []
)
# the inputs that put this study at the head of the `convergence` rule's page
POWER_FOR_REPORT = (
    {"power": POWER[0], "accuracy": POWER[1], **({"vs": _POWER_VS_NC[0]} if _POWER_VS else {})}
    if POWER
    else {}
)
_BLOCKS["power"] = _studies.spec_text(_POWER_BLOCK)


# [the archive holding job w.job with today's spec], or [] (simulate it)
_archived = lambda w: _store.job_source(
    _POWER_ARCHIVED, _POWER_BLOCK, _POWER_JOBS, w.job, config["seed"]
)


rule power_chunk:
    input:
        # ancient(): a block or an archive written after the job does not make it stale
        block=ancient("results/{cfg}/power/block.json"),
        archive=lambda w: [ancient(p) for p in _archived(w)],
    output:
        "results/{cfg}/power/jobs/{job}.nc",
    log:
        "results/{cfg}/logs/power/{job}.log",
    benchmark:
        "results/{cfg}/benchmarks/power/{job}.tsv"
    wildcard_constraints:
        job="|".join(re.escape(i) for i in _POWER_JOBS) or "no-power-study",
    params:
        spec=lambda w: _studies.spec_text(
            _power.spec_of(_POWER_BLOCK, *_POWER_JOBS[w.job], config["seed"])
        ),
        seed=config["seed"],
        restore=lambda w: " ".join(f"--from-archive {p}" for p in _archived(w)),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.cli power run"
        " --block {input.block} --job {wildcards.job} --seed {params.seed}"
        " --threads {threads} {params.restore} --out {output} > {log} 2>&1"


rule power_report:
    input:
        jobs=_POWER_JOB_NCS,
        block=_POWER_BLOCK_JSON,
    output:
        nc=f"{RESULTS}/power/power.nc",
        table=f"{RESULTS}/paper_checks/speed_accuracy_power.md",
        vs=_POWER_VS_NC,
    log:
        f"{RESULTS}/logs/power/report.log",
    params:
        vs=lambda w, output: f"--against-nc {output.vs}" if output.vs else "",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli power report --block {input.block}"
        " --inputs {input.jobs} --nc {output.nc} --table {output.table} {params.vs}"
        " > {log} 2>&1"


rule power_accuracy:
    input:
        block=_POWER_BLOCK_JSON,
    output:
        f"{RESULTS}/power/accuracy.json",
    log:
        f"{RESULTS}/logs/power/accuracy.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS=1 python -m pipeclog.cli accuracy"
        " --block {input.block} --out {output} > {log} 2>&1"


rule power_pack:
    input:
        _POWER_JOB_NCS,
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
        " python -m pipeclog.cli power-archive pack --archive {params.archive:q}"
        " {params.dirty} {input} > {log} 2>&1"


rule power_status:
    localrule: True
    input:
        block=_POWER_BLOCK_JSON,
    log:
        f"{RESULTS}/logs/power/status.log",
    params:
        archive=_POWER_ARCHIVE or "-",
        seed=config["seed"],
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli power-archive status --archive {params.archive:q}"
        " --block {input.block} --seed {params.seed} | tee {log}"


rule power_interim:
    # the per-scene table over the archived jobs, while the study is not yet finished
    localrule: True
    input:
        block=_POWER_BLOCK_JSON,
    output:
        f"{RESULTS}/paper_checks/speed_accuracy_interim.md",
    log:
        f"{RESULTS}/logs/power/interim.log",
    params:
        archive=_POWER_ARCHIVE or "-",
        seed=config["seed"],
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli power-archive interim --archive {params.archive:q}"
        " --block {input.block} --seed {params.seed} --table {output} > {log} 2>&1"


rule power:
    localrule: True
    input:
        POWER,
