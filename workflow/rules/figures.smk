# Figures: one `probe` job per snapshot run (results/<name>/probes/<probe>.nc,
# pipeclog.model.probes), one rule per paper figure (pipeclog.figures.FIGURES: its datasets, its
# plotting function, its caption file), and `sweep_figure`: J(D/d) of every sweep, whatever
# its name (results/<name>/figures/sweep_<sweep>.png). A paper figure whose sweeps the
# config lacks is named on every run (never dropped silently). Figures read datasets only;
# nothing here simulates but the probes.
# Sweeps the figures read must record the observable groups in pipeclog.figures.NEEDS
# (n40_d10 and mu_scan: core, arch, bulk). The config's `probes:` block: pipeclog.model.probes.

import json

from snakemake.logging import logger

from pipeclog import figures as _figs
from pipeclog.model.probes import PROBES as _PROBES
from pipeclog.model.probes import probe_config as _probe_config

# the figures whose sweeps this config defines (every figure for the shipped configs);
# a sweep lacking an observable group a figure needs stops here, naming the key
_FIGURE_IDS = _figs.configured(config)
_FIGURE_DIR = f"{RESULTS}/figures"
# the paper figures, then one J(D/d) figure per sweep
FIGURES = _figs.all_outputs(_FIGURE_DIR, ids=_FIGURE_IDS) + [
    f"{_FIGURE_DIR}/sweep_{name}.png"
    for name, sweep in config["sweeps"].items()
    if sweep.get("sweep_figure", True)
]
for _fid, _lacks in _figs.left_out(config).items():
    logger.warning(f"figure {_fid} left out: the config has no sweep {', '.join(_lacks)}")
_probe_config(config.get("probes", {}))  # an unknown or out-of-range probes key stops here


rule probe:
    output:
        "results/{cfg}/probes/{probe}.nc",
    log:
        "results/{cfg}/logs/probe/{probe}.log",
    benchmark:
        "results/{cfg}/benchmarks/probe/{probe}.tsv"
    wildcard_constraints:
        probe="|".join(_PROBES),
    params:
        block=json.dumps(config.get("probes", {})),
        seed=config["seed"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.cli probe {wildcards.probe}"
        " --block {params.block:q} --seed {params.seed} --out {output} > {log} 2>&1"


for _fid in _FIGURE_IDS:

    rule:
        name:
            f"figure_{_fid}"
        input:
            _figs.input_paths(_fid, RESULTS),
        output:
            [
                report(
                    p,
                    caption=f"../../src/pipeclog/figures/captions/{_fid}.rst",
                    category="Figures",
                    labels={"figure": _fid},
                )
                if p.endswith((".png", ".gif"))
                else p
                for p in _figs.output_paths(_fid, _FIGURE_DIR)
            ],
        log:
            f"{RESULTS}/logs/figure/{_fid}.log",
        params:
            fid=_fid,
        threads: 1
        resources:
            mem_mb=2000,
            runtime=10,
        conda:
            "../../envs/environment.yaml"
        shell:
            "python -m pipeclog.cli figure {params.fid} --inputs {input} --out {output}"
            " > {log} 2>&1"


rule sweep_figure:
    input:
        "results/{cfg}/sweeps/{sweep}.nc",
    output:
        report(
            "results/{cfg}/figures/sweep_{sweep}.png",
            caption="../../src/pipeclog/figures/captions/sweep.rst",
            category="Sweeps",
            labels={"sweep": "{sweep}"},
        ),
    log:
        "results/{cfg}/logs/figure/sweep_{sweep}.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/environment.yaml"
    shell:
        "python -m pipeclog.cli figure sweep --inputs {input} --out {output} > {log} 2>&1"
