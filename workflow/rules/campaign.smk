# A long campaign in parts (config key `campaign`; pipeclog.data.archive). Each part has a target,
#
#   snakemake --cores 2 campaign_<part> --configfile config/config.yaml
#
# that simulates the part's chunks and archives them in <campaign.archive>/<part>.npz, with
# its index (.json) and J per point (.tsv): commit those three files. Any later run of the
# config, on any machine, restores the archived chunks instead of simulating them (rule
# simulate), so the figures and checks of the whole campaign come from its parts' archives.
# `snakemake --cores 2 campaign_status --configfile ...` says which parts are archived.
# Every run that restores archived chunks also re-simulates a fixed sample of their trials
# and compares them with the archive exactly (rule verify_archive, pipeclog.pipeline.verify):
# results/<name>/paper_checks/archive_check.md; a mismatch fails the run, naming the trial.

from pipeclog.data import cache as _cache

_CAMPAIGN = config.get("campaign") or {}
_PARTS = _CAMPAIGN.get("parts", {})
_ARCHIVE_DIR = _CAMPAIGN.get("archive", "")
_CAMPAIGN_DIRTY = "--allow-dirty" if str(config.get("allow_dirty", False)).lower() in (
    "true", "1", "yes") else ""


# the verification's report, for the targets that read restored chunks (Snakefile)
VERIFY = [f"{RESULTS}/paper_checks/archive_check.md"] if _ARCHIVED else []


# no input (as rule restore_archive: the archives are a source, and rule campaign_pack makes
# them): the archive's SHA256SUMS as a param, so that a changed archive is verified again
rule verify_archive:
    output:
        f"{RESULTS}/paper_checks/archive_check.md",
    log:
        f"{RESULTS}/logs/campaign/verify.log",
    params:
        archive=_ARCHIVE_DIR,
        per_part=_CAMPAIGN.get("verify_per_part", 3),
        sums=lambda w: _cache.read_sums(_ARCHIVE_DIR),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS=1 python -m pipeclog.cli archive verify --archive {params.archive:q}"
        " --per-part {params.per_part} --out {output} > {log} 2>&1"


rule campaign_pack:
    input:
        # ancient(): the archive is the chunks' source once written; the chunks a later run
        # restores from it are newer than it, and must not make it be packed again
        lambda w: [ancient(p) for p in campaign.part_chunks(config, w.part)],
    output:
        npz=f"{_ARCHIVE_DIR}/{{part}}.npz",
        index=f"{_ARCHIVE_DIR}/{{part}}.json",
        table=f"{_ARCHIVE_DIR}/{{part}}.tsv",
    wildcard_constraints:
        part="|".join(_PARTS) or "no_part",
    log:
        f"{RESULTS}/logs/campaign/{{part}}.log",
    params:
        bulk=lambda w: campaign.part_bulk_json(config, w.part),
        dirty=_CAMPAIGN_DIRTY,
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli archive pack --part {wildcards.part} --output {output.npz}"
        " --bulk-at {params.bulk:q} {params.dirty} {input} > {log} 2>&1"


for _part in _PARTS:

    rule:
        name:
            f"campaign_{_part}"
        localrule: True
        input:
            f"{_ARCHIVE_DIR}/{_part}.npz",


rule campaign_status:
    localrule: True
    log:
        f"{RESULTS}/logs/campaign/status.log",
    params:
        parts=lambda w: " ".join(
            f"{p}={campaign.part_cost_seconds(config, p) / 3600:.2f}@{'+'.join(campaign.part_hashes(config, p))}"
            for p in _PARTS
        ),
        archive=_ARCHIVE_DIR,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli archive status --archive {params.archive:q} --parts {params.parts}"
        " | tee {log}"
