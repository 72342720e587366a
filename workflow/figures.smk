# Figures: one `probe` job per snapshot run (results/probes/<probe>.nc, pipeclog.probes) and
# one rule per figure (pipeclog.figures.FIGURES: its datasets, its plotting function, its
# caption file). Figures read datasets only; nothing here simulates but the probes.
# Sweeps the figures read must record the observable groups in pipeclog.figures.NEEDS
# (n40_d10 and mu_scan: core, arch, bulk). The config's `probes:` block: pipeclog.probes.

import json

from pipeclog import figures as _figs
from pipeclog.probes import PROBES as _PROBES
from pipeclog.probes import probe_config as _probe_config

# the figures whose sweeps this config defines (every figure for the shipped configs);
# a sweep lacking an observable group a figure needs stops here, naming the key
_FIGURE_IDS = _figs.configured(config)
FIGURES = _figs.all_outputs(ids=_FIGURE_IDS)
_probe_config(config.get("probes", {}))  # an unknown or out-of-range probes key stops here


rule probe:
    output:
        "results/probes/{probe}.nc",
    log:
        "results/logs/probe/{probe}.log",
    benchmark:
        "results/benchmarks/probe/{probe}.tsv"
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
        "../envs/environment.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pipeclog.probes {wildcards.probe}"
        " --block {params.block:q} --seed {params.seed} --out {output} > {log} 2>&1"


for _fid in _FIGURE_IDS:

    rule:
        name:
            f"figure_{_fid}"
        input:
            _figs.input_paths(_fid),
        output:
            [
                report(
                    p,
                    caption=f"../src/pipeclog/figures/captions/{_fid}.rst",
                    category="Figures",
                    labels={"figure": _fid},
                )
                if p.endswith((".png", ".gif"))
                else p
                for p in _figs.output_paths(_fid)
            ],
        log:
            f"results/logs/figure/{_fid}.log",
        params:
            fid=_fid,
        threads: 1
        resources:
            mem_mb=2000,
            runtime=10,
        conda:
            "../envs/environment.yaml"
        shell:
            "python -m pipeclog.figures {params.fid} --inputs {input} --out {output}"
            " > {log} 2>&1"
