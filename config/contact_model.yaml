# The contact-model study (issue "A second contact model"): J(D/d) at mu = 0.4 and 0.6, N = 25
# for the rigid model (the paper's; warm start, and cold start) and the soft model (spring-
# dashpot DEM, pipeclog.model.soft) at four stiffnesses over two orders of magnitude, every
# variant from the same initial columns (same seeds), and the soft model's clog criterion
# ("at rest") tightened a hundredfold at one stiffness. Run:
#   snakemake --cores 2 contact_model --configfile config/contact_model.yaml
#   snakemake --cores 2 publish --configfile config/contact_model.yaml
# -> figures/contact_model.png, paper_checks/contact_model.md. Cost (measured on the run,
# process CPU time per trial): rigid 0.09-0.14 s, soft 0.25, 0.45, 0.82, 2.5 s at k_n = 1e7,
# 3e7, 1e8, 1e9 N/m^2 (the time step follows the contact time, dt ~ k_n^-1/2); the whole study
# 54 CPU minutes.
name: contact_model
publish:
  figures: figures
  checks: paper_checks
  files: [contact_model]   # this study's outputs only, never the default config's showcase
seed: 20250101
sweeps:
  rigid_warm:
    description: "rigid contacts, warm start (the paper's model), N = 25"
    d: 0.01
    D_over_d: &grid [2.4, 2.5, 2.6, 2.7, 2.8]
    mu: &mus [0.4, 0.6]
    N: [25]
    trials: 64
    chunk: 64
    accuracy: paper
  rigid_cold:
    description: "rigid contacts, cold start at the plate's removal"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 64
    accuracy: paper
    cold_start: true
  soft_k1e7:
    description: "soft contacts, k_n = 1e7 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 32
    model: soft
    soft: {stiffness: 1.0e+7, restitution: 0.1}
  soft_k3e7:
    description: "soft contacts, k_n = 3e7 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 32
    model: soft
    soft: {stiffness: 3.0e+7, restitution: 0.1}
  soft_k1e8:
    description: "soft contacts, k_n = 1e8 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 32
    model: soft
    soft: {stiffness: 1.0e+8, restitution: 0.1}
  soft_k1e9:
    description: "soft contacts, k_n = 1e9 N/m^2, e = 0.1"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 16
    model: soft
    soft: {stiffness: 1.0e+9, restitution: 0.1}
  soft_k1e8_rest:
    description: "soft contacts, k_n = 1e8 N/m^2, e = 0.1, at rest below 1e-8 m/s (not 1e-6)"
    d: 0.01
    D_over_d: *grid
    mu: *mus
    N: [25]
    trials: 64
    chunk: 32
    model: soft
    soft: {stiffness: 1.0e+8, restitution: 0.1, stop_speed: 1.0e-8}
    sweep_figure: false
