# Publish: the committed showcase, copied from this run (pipeclog.pipeline.publish), with a manifest
# (PUBLISHED.md: files, SHA-256, config, the datasets' commits), then the docs' generated
# numbers rewritten from them (pipeclog.pipeline.docblocks). Only a config whose last file
# sets `publish` (config/config.yaml: figures/, paper_checks/; the studies' configs: their
# own files) publishes; the rules above never write there.
#
#   snakemake -c2 publish               paper figures and the checks' report
#   snakemake -c2 publish_convergence   the speed/accuracy study's figure and table

from pipeclog.pipeline.publish import showcase_paths as _showcase

_PUB = config.get("publish", {})
_PUB_CONFIGS = " ".join(configs.config_names(workflow.overwrite_configfiles))
_PUB_MAIN = _showcase(FIGURES + CHECKS + CONTACT + TABLES + MEMORY + FILLING + SPHERES, _PUB)
# what `snakemake figures` makes of the showcase, compared with the committed copy
_PUB_FIGURES = _showcase(FIGURES + FIGURE_CHECKS + TABLES + MEMORY + FILLING + SPHERES, _PUB)
SHOWCASE_CHECK = [f"{RESULTS}/paper_checks/showcase_check.md"] if _PUB_FIGURES else []
_PUB_CONV = _showcase(CONVERGENCE, _PUB)
_PUB_DIRTY = str(config.get("allow_dirty", False)).lower() in ("true", "1", "yes")
_PUB_SHELL = (
    "if [ -z '{params.pairs}' ]; then echo 'the config {params.name} publishes nothing"
    " (its last config file has no publish key)' >&2; exit 1; fi;"
    " python -m pipeclog.cli publish --name {params.name} --configs {params.configs}"
    " --datasets {input.datasets} --pairs {params.pairs} {params.dirty} > {log} 2>&1"
    " && printf '%s\\n' {params.pairs} > {output}"
)


# The showcase files are not the rules' outputs (a committed copy newer than the run's
# would make Snakemake skip the run): each publish rule's output is the list of what it
# copied, under results/<name>/, so `publish` on a fresh clone runs what it publishes.
rule publish:
    localrule: True
    input:
        outputs=list(_PUB_MAIN),
        datasets=grid.sweep_paths(config) if _PUB_MAIN else [],
    output:
        f"{RESULTS}/logs/publish/published.txt",
    log:
        f"{RESULTS}/logs/publish/publish.log",
    params:
        pairs=" ".join(f"{a} {b}" for a, b in _PUB_MAIN.items()),
        configs=_PUB_CONFIGS,
        name=config["name"],
        dirty="--allow-dirty" if _PUB_DIRTY else "",
    conda:
        "../../envs/environment.yaml"
    shell:
        _PUB_SHELL


rule showcase_check:
    localrule: True
    input:
        list(_PUB_FIGURES),
    output:
        SHOWCASE_CHECK,
    log:
        f"{RESULTS}/logs/publish/showcase_check.log",
    params:
        pairs=" ".join(f"{a} {b}" for a, b in _PUB_FIGURES.items()),
        name=config["name"],
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli publish --name {params.name} --pairs {params.pairs}"
        " --compare {output} 2>&1 | tee {log}"


rule publish_convergence:
    localrule: True
    input:
        outputs=list(_PUB_CONV),
        datasets=(CONVERGENCE[:1] + POWER[:1]) if _PUB_CONV else [],
    output:
        f"{RESULTS}/logs/publish/published_convergence.txt",
    log:
        f"{RESULTS}/logs/publish/publish_convergence.log",
    params:
        pairs=" ".join(f"{a} {b}" for a, b in _PUB_CONV.items()),
        configs=_PUB_CONFIGS,
        name=config["name"],
        dirty="--allow-dirty" if _PUB_DIRTY else "",
    conda:
        "../../envs/environment.yaml"
    shell:
        _PUB_SHELL
