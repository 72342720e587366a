# The contact-model study (issue "A second contact model"): J(D/d) at mu = 0.4, N = 25 for
# the rigid model (the paper's; warm start, and cold start) and the soft model (spring-
# dashpot DEM, pipeclog.soft_model) at three stiffnesses over an order of magnitude, every
# variant from the same initial columns (same seeds). Run:
#   snakemake --cores 2 contact_model --configfile config/contact_model.yaml
#   snakemake --cores 2 publish --configfile config/contact_model.yaml
# -> figures/contact_model.png, paper_checks/contact_model.md. Cost (pipeclog.soft_model at
# N = 25, measured): about 1, 1.7 and 3 core-s per soft trial at k_n = 1e7, 3e7, 1e8 N/m^2
# (the time step follows the contact time, dt ~ k_n^-1/2), 0.05 for a rigid one.
name: contact_model
publish:
  figures: figures
  checks: paper_checks
  files: [contact_model]   # this study's outputs only, never the default config's showcase
seed: 20250101
sweeps:
  rigid_warm:
    description: "rigid contacts, warm start (the paper's model), mu = 0.4, N = 25"
    d: 0.01
    D_over_d: &grid [2.4, 2.5, 2.6, 2.7, 2.8]
    mu: [0.4]
    N: [25]
    trials: 32
    chunk: 32
    accuracy: paper
  rigid_cold:
    description: "rigid contacts, cold start at the plate's removal"
    d: 0.01
    D_over_d: *grid
    mu: [0.4]
    N: [25]
    trials: 32
    chunk: 32
    accuracy: paper
    cold_start: true
  soft_k1e7:
    description: "soft contacts, k_n = 1e7 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: [0.4]
    N: [25]
    trials: 32
    chunk: 16
    model: soft
    soft: {stiffness: 1.0e+7, restitution: 0.1}
  soft_k3e7:
    description: "soft contacts, k_n = 3e7 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: [0.4]
    N: [25]
    trials: 32
    chunk: 16
    model: soft
    soft: {stiffness: 3.0e+7, restitution: 0.1}
  soft_k1e8:
    description: "soft contacts, k_n = 1e8 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: [0.4]
    N: [25]
    trials: 32
    chunk: 8
    model: soft
    soft: {stiffness: 1.0e+8, restitution: 0.1}
