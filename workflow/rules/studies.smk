# Studies beyond the paper, each made by its own config (pipeclog.figures FIGURES entries with
# `study`): their tables. The contact-model study (config/contact_model.yaml):
#
#   snakemake -c2 contact_model --configfile config/contact_model.yaml
#       results/contact_model/figures/contact_model.png, .../paper_checks/contact_model.md

_CONTACT_SWEEPS = _figs.sweeps_of("contact_model")
# the table's sweeps beyond the figure's: the soft clog criterion tightened ("at rest")
_CONTACT_TABLE = _CONTACT_SWEEPS + [s for s in ("soft_k1e8_rest",) if s in config["sweeps"]]
CONTACT = (
    [f"{RESULTS}/figures/contact_model.png", f"{RESULTS}/paper_checks/contact_model.md"]
    if all(s in config["sweeps"] for s in _CONTACT_SWEEPS)
    else []
)


rule contact_model_table:
    input:
        [f"{RESULTS}/sweeps/{s}.nc" for s in _CONTACT_TABLE],
    output:
        f"{RESULTS}/paper_checks/contact_model.md",
    log:
        f"{RESULTS}/logs/studies/contact_model.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli contact-table --sweeps {input} --out {output}"
        " > {log} 2>&1"


rule contact_model:
    localrule: True
    input:
        CONTACT,


# Is clogging memoryless? (pipeclog.studies.memory): the avalanches of n_scan's and mu_scan's
# trials as survival times; part of `figures` for any config with both sweeps
MEMORY = (
    [f"{RESULTS}/figures/memory.png", f"{RESULTS}/figures/memory.pdf",
     f"{RESULTS}/paper_checks/memory.md", f"{RESULTS}/paper_checks/memory.json"]
    if all(s in config["sweeps"] for s in ("n_scan", "mu_scan"))
    else []
)


rule memory:
    input:
        n_scan=f"{RESULTS}/sweeps/n_scan.nc",
        mu_scan=f"{RESULTS}/sweeps/mu_scan.nc",
    output:
        png=f"{RESULTS}/figures/memory.png",
        pdf=f"{RESULTS}/figures/memory.pdf",
        md=f"{RESULTS}/paper_checks/memory.md",
        json=f"{RESULTS}/paper_checks/memory.json",
    log:
        f"{RESULTS}/logs/studies/memory.log",
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli memory --n-scan {input.n_scan} --mu-scan {input.mu_scan}"
        " --figure {output.png} {output.pdf} --report {output.md} --json {output.json}"
        " > {log} 2>&1"


# The experiment's filling (pipeclog.studies.filling; config/filling.yaml): both fillings at
# Fig. 1(e, f)'s points, the beds' pair correlation, the wall's friction set apart where the
# config has those sweeps; part of `figures` for any config with the four fill_* sweeps
_FILL_SWEEPS = _filling.sweeps_read(config)
FILLING = (
    [f"{RESULTS}/figures/filling.png", f"{RESULTS}/figures/filling.pdf",
     f"{RESULTS}/paper_checks/filling.md", f"{RESULTS}/paper_checks/filling.json"]
    if _FILL_SWEEPS
    else []
)
# the beds whose pair correlation the study reads: d = 10 mm, five pipes, 32 beds a filling
_FILL_BEDS = {"D_over_d": "2.55 2.7 2.75 2.8 2.9", "trials": 32}
# the campaign's J at mu = 0.3 and 0.4 (N = 50), for the size of a change of mu itself
_FILL_REF = os.path.join(workflow.basedir, "paper_checks", "campaign", "mu_b.tsv")


rule filling_beds:
    output:
        f"{RESULTS}/probes/filling_beds.nc",
    params:
        xs=_FILL_BEDS["D_over_d"],
        trials=_FILL_BEDS["trials"],
    log:
        f"{RESULTS}/logs/studies/filling_beds.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS=1 python -m pipeclog.cli filling-beds --d 0.01"
        " --D-over-d {params.xs} --trials {params.trials} --out {output} > {log} 2>&1"


rule filling:
    input:
        sweeps=[f"{RESULTS}/sweeps/{s}.nc" for s in _FILL_SWEEPS],
        beds=f"{RESULTS}/probes/filling_beds.nc",
    params:
        reference=f"--reference {_FILL_REF}" if os.path.exists(_FILL_REF) else "",
    output:
        png=f"{RESULTS}/figures/filling.png",
        pdf=f"{RESULTS}/figures/filling.pdf",
        md=f"{RESULTS}/paper_checks/filling.md",
        json=f"{RESULTS}/paper_checks/filling.json",
    log:
        f"{RESULTS}/logs/studies/filling.log",
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli filling --sweeps {input.sweeps} --beds {input.beds}"
        " {params.reference} --figure {output.png} {output.pdf}"
        " --report {output.md} --json {output.json} > {log} 2>&1"


# Spheres in a cylinder (pipeclog.studies.spheres; config/spheres.yaml): the pipe in three
# dimensions against López et al.; part of `figures` for any config with sph_* sweeps of spheres
_SPH_SWEEPS = _spheres.sweeps_read(config)
SPHERES = (
    [f"{RESULTS}/figures/spheres.png", f"{RESULTS}/figures/spheres.pdf",
     f"{RESULTS}/paper_checks/spheres.md", f"{RESULTS}/paper_checks/spheres.json"]
    if _SPH_SWEEPS
    else []
)


rule spheres:
    input:
        sweeps=[f"{RESULTS}/sweeps/{s}.nc" for s in _SPH_SWEEPS],
    output:
        png=f"{RESULTS}/figures/spheres.png",
        pdf=f"{RESULTS}/figures/spheres.pdf",
        md=f"{RESULTS}/paper_checks/spheres.md",
        json=f"{RESULTS}/paper_checks/spheres.json",
    log:
        f"{RESULTS}/logs/studies/spheres.log",
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli spheres --sweeps {input.sweeps}"
        " --figure {output.png} {output.pdf} --report {output.md} --json {output.json}"
        " > {log} 2>&1"
