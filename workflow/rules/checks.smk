# Paper checks: every claim of paper_checks/published.yaml measured from the sweep datasets
# (pipeclog.checks), with a 95% interval and a verdict; writes
# results/<name>/paper_checks/report.{md,json} (`snakemake publish` copies them to the
# config's publish folder, paper_checks/ for config/config.yaml).
# A sweep of the config that a claim needs and the config lacks gives "not enough data".
#
#   snakemake -c2 paper_checks                       report from the config's sweeps
#   snakemake -c2 paper_checks --config strict=true  and fail when any claim fails
#
# With strict=true a failing claim makes the job fail; Snakemake then removes the outputs, so
# the log (results/<name>/logs/paper_checks/report.log) lists each failing claim.

CHECKS = [f"{RESULTS}/paper_checks/report.md", f"{RESULTS}/paper_checks/report.json"]
# `snakemake figures` makes the report too when the config has a sweep a claim reads (every
# shipped config but the studies'); a config of your own sweeps only gets its figures
_CLAIM_SWEEPS = plan.claim_sweeps(os.path.join(workflow.basedir, config["claims"]))
FIGURE_CHECKS = CHECKS if _CLAIM_SWEEPS & set(config["sweeps"]) else []
_STRICT = str(config.get("strict", False)).lower() in ("true", "1", "yes")
_DECIDE = config.get("decide", {})
# the config files this run was given (the report names them), relative where possible
_CONFIGS = configs.config_names(workflow.overwrite_configfiles)
# every interval at 1 - alpha / looks: the decide loop may look at the report `looks` times
_LEVEL = 1.0 - float(_DECIDE.get("alpha", 0.05)) / int(_DECIDE.get("looks", 1))


rule paper_checks_report:
    input:
        claims=os.path.join(workflow.basedir, config["claims"]),
        sweeps=grid.sweep_paths(config),
        # the decide loop's trials file: its looks and stop reason are in the report header
        decided=[_DECIDE["trials_file"]]
        if _DECIDE.get("trials_file") and os.path.exists(_DECIDE["trials_file"])
        else [],
    output:
        report=CHECKS[0],
        json=CHECKS[1],
    log:
        f"{RESULTS}/logs/paper_checks/report.log",
    params:
        strict="--strict" if _STRICT else "",
        level=_LEVEL,
        configs=" ".join(_CONFIGS),
        decided=f"--decided {_DECIDE['trials_file']}" if _DECIDE.get("trials_file") else "",
        out=lambda wildcards, output: os.path.dirname(output.report),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=15,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli check --claims {input.claims} --sweeps {input.sweeps}"
        " --out {params.out} --level {params.level} {params.decided} {params.strict}"
        " --configs {params.configs}"
        " > {log} 2>&1"
