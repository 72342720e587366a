# Conda environment for `snakemake --use-conda` (and `conda env create -f envs/environment.yaml`).
# Same versions as envs/requirements.txt, which is the tested route (pip); this file is not
# exercised by CI here (no conda on the CI machine). The rules import this checkout's
# package through PYTHONPATH (set by the Snakefile), so the package itself is not listed.
name: pipeclog
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - numba=0.68.1
  - llvmlite=0.50.0
  - xarray=2026.9.0
  - pandas=3.1.2
  - netcdf4=1.7.5
  - cftime=1.6.6
  - scipy=1.17.1
  - matplotlib-base=3.11.2
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - snakemake-minimal=9.27.1
  - pytest=9.2.0
