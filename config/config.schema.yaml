# The config format of the pipeclog workflow: this schema is its documentation.
# Every key has a type, a description (with its SI unit), bounds and, where optional, a
# default. Validated by snakemake.utils.validate at the top of the Snakefile and by
# pipeclog.pipeline.grid.load_config; pipeclog.pipeline.grid.check_config adds the checks a schema cannot
# express (duplicated grid points, trials mappings that miss an N, engine bounds).
# The engine bounds below mirror pipeclog.model.settings.EngineSettings.BOUNDS (a test keeps
# them equal).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: pipeclog workflow configuration
type: object
additionalProperties: false
required: [sweeps]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    maxLength: 64
    description: "the run's name: every output goes under results/<name>/ (chunks, sweeps, tables, figures, checks, logs). Taken from the last --configfile given: its `name` key, else its file stem (mine.yaml -> mine); without --configfile, config/config.yaml's (default)"
  publish:
    type: object
    additionalProperties: false
    description: "where `snakemake publish` copies this run's figures and checks (folders relative to the repository root; config.yaml: figures, paper_checks). Honoured only when the last --configfile sets it, so a config layered on config.yaml never publishes over the showcase"
    properties:
      figures:
        type: string
        pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"
        description: "folder for the figures (e.g. figures)"
      checks:
        type: string
        pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"
        description: "folder for paper_checks' report.md/json and speed_accuracy.md (e.g. paper_checks)"
      files:
        type: array
        items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
        description: "publish only the outputs with these names (file stems, e.g. contact_model); absent: every paper figure and the checks"
  allow_dirty:
    description: "publish even when the run's datasets record a commit with uncommitted changes (set with --config allow_dirty=true; the manifest then names the -dirty commit)"
    type: [boolean, string]
    enum: [true, false, "true", "false", "True", "False", "1", "0", "yes", "no"]
    default: false
  from_scratch:
    description: "simulate every chunk afresh instead of restoring the campaign's archived ones (set with --config from_scratch=true; the default config's whole campaign measured 18.7 CPU hours)"
    type: [boolean, string]
    enum: [true, false, "true", "false", "True", "False", "1", "0", "yes", "no"]
    default: false
  strict:
    description: "paper_checks fails the run when any published claim fails (set with --config strict=true)"
    type: [boolean, string]
    enum: [true, false, "true", "false", "True", "False", "1", "0", "yes", "no"]
    default: false
  seed:
    type: integer
    minimum: 0
    maximum: 9223372036854775807
    default: 20250101
    description: base seed of every trial (1); a trial's seed derives from it, its point and its index
  jobs:
    type: object
    additionalProperties: false
    default: {}
    description: how simulate jobs are sized for a scheduler
    properties:
      threads:
        type: integer
        minimum: 1
        maximum: 256
        default: 1
        description: numba threads per simulate job (1)
      mem_mb:
        type: integer
        minimum: 100
        maximum: 1000000
        default: 1000
        description: memory per simulate job (MB)
      runtime_safety:
        type: number
        minimum: 1
        maximum: 100
        default: 3.0
        description: "a simulate job's runtime resource = this x the measured cost of its trials: job start-up + trials x seconds per trial at its N for its preset (pipeclog.pipeline.grid.runtime_minutes, profiles/slurm/README.md) (1)"
      runtime_floor_minutes:
        type: number
        minimum: 1
        maximum: 10000
        default: 5
        description: "least runtime a simulate job asks for (min)"
      runtime_scale:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 1.0
        description: "how many times slower the compute nodes are than the machine the costs were measured on (1)"
      cost_file:
        type: string
        description: "measured cost model (written by pipeclog bench --save-costs FILE), relative to the repository root; default src/pipeclog/pipeline/costs.yaml"
  campaign:
    type: object
    additionalProperties: false
    required: [archive, parts]
    description: "a long campaign in parts (pipeclog.data.archive): `snakemake --cores 2 campaign_<part> --configfile ...` simulates one part's chunks and archives them in <archive>/<part>.npz (.json index, .tsv J per point), to commit; a chunk an archive holds is restored from it instead of simulated, on any machine"
    properties:
      archive:
        type: string
        pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"
        description: "folder of the archives, relative to the repository root (e.g. paper_checks/campaign)"
      verify_per_part:
        type: integer
        minimum: 1
        maximum: 1000
        default: 3
        description: "grid points per archive (part) whose first archived trial every run simulates again and compares with the archive exactly (rule verify_archive, pipeclog.pipeline.verify; about 0.5 CPU s a trial, 10 at N = 500); a mismatch fails the run (1-1000, default 3)"
      parts:
        type: object
        minProperties: 1
        description: "part name -> its pieces; every grid point in at most one part (checked)"
        propertyNames:
          pattern: "^[A-Za-z][A-Za-z0-9_]*$"
        additionalProperties:
          type: array
          minItems: 1
          description: "the part's pieces: grid points of sweeps"
          items:
            type: object
            additionalProperties: false
            required: [sweep]
            properties:
              sweep: {type: string, description: "a sweep of this config"}
              select:
                type: object
                description: "the sweep's points in this piece: coordinate (D_over_d, mu, N) -> list of its values (absent: every point)"
                propertyNames: {enum: [D_over_d, mu, N]}
                additionalProperties: {type: array, items: {type: number}, minItems: 1}
              trial_range:
                type: array
                description: "[first, last): the piece holds the chunks whose first trial index lies in it (1; last null: no end). Absent: [0, the sweep's trials at N), the base trials, so that the trials the decide loop adds (decide.trials_file) belong to no part until one names them, e.g. {sweep: mu_scan, trial_range: [500, 1000]}"
                minItems: 2
                maxItems: 2
                prefixItems:
                  - {type: integer, minimum: 0}
                  - {type: [integer, "null"], minimum: 1}
              bulk_at:
                type: object
                description: "points whose bulk contacts the archive keeps (coordinate -> values; absent: none): the force distributions of Fig. S6 read a few points, and bulk contacts elsewhere would be most of the archive"
                propertyNames: {enum: [D_over_d, mu, N]}
                additionalProperties: {type: array, items: {type: number}, minItems: 1}
  sweeps:
    type: object
    minProperties: 1
    description: "named sweeps, each a full factorial over its D_over_d x mu x N lists; the figures and checks use n_scan, mu_scan, n40_d10, n40_d12"
    propertyNames:
      pattern: "^[A-Za-z][A-Za-z0-9_]*$"
    additionalProperties:
      $ref: "#/$defs/sweep"
  claims:
    type: string
    default: paper_checks/published.yaml
    description: "the published claims that paper_checks measures (relative to the repository root)"
  decide:
    type: object
    additionalProperties: false
    default: {}
    description: "the decide loop (pipeclog.pipeline.decide, `pipeclog decide`): adds trials where a paper claim is undecided, at a fixed number of looks with the error level split between them"
    properties:
      trials_file:
        type: string
        default: ""
        description: "file (relative to the working directory, the repository root when run from there) holding the trials the loop added; read by every run of this config. Empty (the default): no file, the loop cannot run; each config names its own (config.yaml: paper_checks/decided.yaml)"
      looks:
        type: integer
        minimum: 1
        maximum: 20
        default: 3
        description: "reports the loop may decide on, the first included (1); every interval of the checks is at level 1 - alpha/looks (Bonferroni over the looks)"
      alpha:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.05
        description: "error level of the checks over all looks together (1)"
      budget_core_seconds:
        type: number
        minimum: 0
        maximum: 1.0e+9
        default: 600
        description: "core-seconds of added trials at most, estimated before each look from the points' measured cost per trial (s)"
      max_trials_per_point:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 2048
        description: "a point gets no trials beyond this total (1)"
  probes:
    type: object
    additionalProperties: true
    description: "single-trial snapshot runs for the figures (Figs. 3, S3, the movie; pipeclog.model.probes). No default: a config with this key, or with one of the paper's sweeps, draws the snapshot figures; a config of its own sweeps only does not"
  convergence:
    type: object
    additionalProperties: false
    default: {}
    description: "speed/accuracy study (pipeclog.studies.convergence, rule convergence): each knob changed alone from the base preset, on reference scenes, against the reference setting; absent keys take pipeclog.studies.convergence.design.DEFAULTS"
    properties:
      d:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.01
        description: disk diameter d of the scenes (m)
      N:
        type: integer
        minimum: 1
        maximum: 1000000
        default: 50
        description: number of disks of every scene (1)
      scenes:
        type: array
        minItems: 1
        description: "reference scenes: pipe width over d (1) and friction (1); default D/d 2.4, 2.5, 2.6, 2.8 at mu = 0.4 and D/d = 2.7 at mu = 0.3 (Eq. 8 boundary 2.67)"
        items:
          type: object
          additionalProperties: false
          required: [D_over_d, mu]
          properties:
            D_over_d: {type: number, exclusiveMinimum: 1.0, maximum: 100.0, description: "pipe width over disk diameter (1)"}
            mu: {type: number, minimum: 0.0, maximum: 100.0, description: "friction, disk-disk = disk-wall (1)"}
      trials:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 24
        description: trials per scene and setting (1); trial indices 0..trials-1 in every setting, so the same initial columns
      base:
        type: string
        enum: [fast, paper, fine]
        default: paper
        description: the preset every setting starts from (the baseline)
      reference:
        type: object
        default: {dt: 1.25e-4, tol: 1.0e-6}
        description: "engine overrides of the reference setting, the finest one, against which the error in J is measured (default dt = 1.25e-4 s, tol = 1e-6)"
        additionalProperties: false
        properties: &knobvalues
          dt: {type: number, exclusiveMinimum: 0, minimum: 1.0e-6, maximum: 1.0e-2, description: "time step (s)"}
          tol: {type: number, exclusiveMinimum: 0, minimum: 1.0e-12, maximum: 1.0, description: "Gauss-Seidel 'Quad' tolerance (1)"}
          max_iter: {type: integer, minimum: 1, maximum: 10000000, description: "Gauss-Seidel sweeps per step at most (1)"}
          check_every: {type: integer, minimum: 1, maximum: 1000000, description: "sweeps between convergence tests (1)"}
          order: {type: string, enum: [detection, reversed, shuffled, symmetric], description: "Gauss-Seidel contact order"}
          stop_test: {type: string, enum: [quad_dv, quad, residual], description: "Gauss-Seidel stopping test: LMGC90's QuadDV alone, or its whole 'Quad' test (QuadDV, QuadDVR, |MeanDVoR| below tol), or the step's complementarity residual below residual_tol"}
          solver: {type: string, enum: [nlgs, nncg, newton], description: "contact solver: nlgs (Gauss-Seidel stopped at tol, the default) or nncg (nonsmooth nonlinear conjugate gradient to residual_tol) or newton (those sweeps, then a proximal Newton method where they stall, to residual_tol)"}
          residual_tol: {type: number, minimum: 1.0e-15, maximum: 1.0, description: "nncg's, newton's and the residual stop_test's tolerance on the step's complementarity residual, relative to the impulse scale (1)"}
          stall_sweeps: {type: integer, minimum: 0, maximum: 10000000, description: "nncg only: stop a step whose residual, below 10 residual_tol, has not halved in this many sweeps; 0 (default): off (1)"}
          quad_floor: {type: number, minimum: 0.0, maximum: 1.0, description: "nlgs only: floor of the 'Quad' test's scale; a step whose impulses produce a summed squared local velocity below it is force-free and stops once its sweep's change is below tol times it; LMGC90 1e-18, 0 (default): off (m^2/s^2)"}
          newton_sweeps: {type: string, enum: [nncg, nlgs], description: "newton only: the sweeps before and after its hand-over, nncg's (the default) or the exact-skipping Gauss-Seidel's tested on the residual"}
          newton_handover: {type: integer, minimum: 1, maximum: 10000000, description: "newton only: sweeps before a step is handed over to the Newton method, default 1000 (1)"}
          theta: {type: number, minimum: 0.5, maximum: 1.0, description: "Moreau-Jean theta (1)"}
          cold_start: {type: boolean, description: "forget the contact forces when the plate is removed"}
      knobs:
        type: object
        additionalProperties: false
        description: "values of each knob, each changed alone (a value equal to the base preset's is the baseline); step caps scale with dt so the simulated durations stay the base preset's; default dt 2e-3..1.25e-4 s, tol 1e-2..1e-6, max_iter 200/2000/20000, check_every 1/10/50/200, every order, theta 0.5/0.75/1, cold and warm start"
        properties:
          dt: {type: array, minItems: 1, uniqueItems: true, description: "time steps (s)", items: {type: number, exclusiveMinimum: 0, minimum: 1.0e-6, maximum: 1.0e-2}}
          tol: {type: array, minItems: 1, uniqueItems: true, description: "Gauss-Seidel tolerances (1)", items: {type: number, exclusiveMinimum: 0, minimum: 1.0e-12, maximum: 1.0}}
          max_iter: {type: array, minItems: 1, uniqueItems: true, description: "sweep caps (1)", items: {type: integer, minimum: 1, maximum: 10000000}}
          check_every: {type: array, minItems: 1, uniqueItems: true, description: "sweeps between convergence tests (1)", items: {type: integer, minimum: 1, maximum: 1000000}}
          order: {type: array, minItems: 1, uniqueItems: true, description: "Gauss-Seidel contact orders", items: {type: string, enum: [detection, reversed, shuffled, symmetric]}}
          theta: {type: array, minItems: 1, uniqueItems: true, description: "Moreau-Jean theta values (1)", items: {type: number, minimum: 0.5, maximum: 1.0}}
          cold_start: {type: array, minItems: 1, uniqueItems: true, description: "warm (false) and cold (true) start at the plate's removal", items: {type: boolean}}
      extras:
        type: array
        default: []
        description: "further settings, several knobs at once (engine overrides on the base preset), e.g. {tol: 1e-6, order: shuffled}: does a knob's effect survive a tight tolerance"
        items:
          type: object
          minProperties: 1
          additionalProperties: false
          properties: *knobvalues
      presets:
        type: array
        default: []
        uniqueItems: true
        description: "shipped presets measured as they are (pipeclog.model.settings.PRESETS, their own step caps); the base preset is the baseline"
        items: {type: string, enum: [fast, paper, fine]}
      n_boot:
        type: integer
        minimum: 100
        maximum: 1000000
        default: 2000
        description: bootstrap and permutation replicates of the error in J (1)
  power:
    type: object
    additionalProperties: false
    description: "J with power (pipeclog.studies.power, rule power): candidate settings against a reference setting, paired trials, one job per (setting, scene, chunk); absent keys take pipeclog.studies.power.design.DEFAULTS. Only a config that sets it runs it (config/speed_accuracy.yaml)"
    properties:
      d: {type: number, exclusiveMinimum: 0, maximum: 1, description: "disk diameter (m)"}
      N: {type: integer, minimum: 2, maximum: 100000, description: "disks per trial"}
      scenes:
        type: array
        minItems: 1
        description: "pipe points: D/d and mu"
        items:
          type: object
          additionalProperties: false
          required: [D_over_d, mu]
          properties:
            D_over_d: {type: number, exclusiveMinimum: 1, maximum: 100, description: "pipe width over disk diameter (1)"}
            mu: {type: number, minimum: 0, maximum: 10, description: "friction coefficient (1)"}
            N: {type: integer, minimum: 2, maximum: 100000, description: "disks per trial at this scene (default power.N)"}
            trials: {type: integer, minimum: 1, maximum: 1000000, description: "trials per setting at this scene (default power.trials; a setting's own trials cap it)"}
            chunk: {type: integer, minimum: 1, maximum: 1000000, description: "trials per job at this scene (default power.chunk)"}
            settings: {type: array, minItems: 1, items: {type: string}, description: "the settings run at this scene (default all)"}
            reference: {type: string, description: "this scene's reference setting (default power.reference)"}
      trials: {type: integer, minimum: 1, maximum: 1000000, description: "trials per scene and setting (the same indices in every setting)"}
      equivalence_margin: {type: number, exclusiveMinimum: 0, maximum: 1, description: "a setting is equivalent to the reference when every scene's 95% interval of J - J_ref lies inside +-this (1)"}
      chunk: {type: integer, minimum: 1, maximum: 1000000, description: "trials per job"}
      archive: {type: string, description: "directory of the study's archive (pipeclog.studies.power.store: one .npz + .json per setting, committed); jobs it holds with today's spec are restored, not simulated; empty: none"}
      reference: {type: string, description: "id of the reference setting (one of settings)"}
      target_half_width: {type: number, exclusiveMinimum: 0, maximum: 1, description: "wanted half-width of the 95% interval of J - J_ref per scene (1)"}
      settings:
        type: object
        minProperties: 1
        description: "id -> {preset (default paper), trials (default power.trials), engine overrides (pipeclog.model.settings.EngineSettings fields, deposition_dt/tol/check_every/solver included; checked by pipeclog.studies.power.design.engine_of)}"
        additionalProperties:
          type: [object, "null"]

$defs:
  sweep:
    type: object
    additionalProperties: false
    required: [d, D_over_d, mu, N, trials]
    properties:
      description:
        type: string
        description: free text (what the sweep is for)
      d:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        description: disk diameter d (m), e.g. 0.01 for 10 mm
      D_over_d:
        type: array
        minItems: 1
        uniqueItems: true
        description: pipe widths D over disk diameter d (1), each > 1
        items: {type: number, exclusiveMinimum: 1.0, maximum: 100.0}
      mu:
        type: array
        minItems: 1
        uniqueItems: true
        description: "friction coefficients (1), each >= 0: disk-disk = disk-wall, or disk-disk only (mu_p) when the sweep sets mu_w"
        items: {type: number, minimum: 0.0, maximum: 100.0}
      mu_w:
        type: number
        minimum: 0.0
        maximum: 100.0
        description: "disk-wall friction (1), the same for every point of the sweep; the mu axis is then the disk-disk friction mu_p (absent: mu_w = mu_p = mu). Recorded as the datasets' mu_w attribute; to vary mu_w, one sweep per value"
      dispersity:
        type: number
        minimum: 0.0
        maximum: 0.25
        default: 0.0
        description: "polydisperse disks (beyond the paper): the relative standard deviation of the diameters (1), their mean being d; 0 = every disk of diameter d (the paper). Each trial draws its diameters from its own seed; recorded as the datasets' dispersity attribute and per trial in disk_diameter"
      filling:
        enum: [simultaneous, sequential]
        description: "how the bed is made before the plate's removal (absent: simultaneous, the default, which keeps a sweep's config hash): simultaneous, the column placed at once with the row gap and released (the paper's simulations); or sequential, the disks dropped one by one from the walls' top at their random lateral positions, each once the bed is at rest again (the experiment's filling, beyond the paper's simulations). Rigid contacts only; recorded as the datasets' filling attribute, and a sequential sweep has its own settings hash"
      dimension:
        enum: [2, 3]
        description: "2: disks between two walls (absent: 2, the paper's, which keeps a sweep's config hash); 3: solid steel spheres of diameter d in a vertical cylinder of diameter D with its open lower rim (the 3D study of López et al., beyond the paper), the same protocol and settings (nonlinear Gauss-Seidel only, detection or reversed order; equal spheres filled at once; the core observables only). Recorded as the datasets' dimension attribute; a 3D sweep has its own settings hash"
      size_distribution:
        enum: [uniform, gaussian]
        default: uniform
        description: "the diameters' distribution when dispersity > 0: uniform on d (1 +- sqrt(3) dispersity), or gaussian (normal, redrawn outside d (1 +- 2 dispersity))"
      N:
        type: array
        minItems: 1
        uniqueItems: true
        description: numbers of disks (1), integers >= 1
        items: {type: integer, minimum: 1, maximum: 1000000}
      trials:
        description: "trials per grid point (1): an integer >= 1, or a mapping N -> trials (a 'default' key covers the other N)"
        oneOf:
          - {type: integer, minimum: 1, maximum: 100000000}
          - type: object
            minProperties: 1
            propertyNames: {pattern: "^([0-9]+|default)$"}
            additionalProperties: {type: integer, minimum: 1, maximum: 100000000}
      chunk:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 50
        description: trials per simulate job (1); chunk k holds trials [k*chunk, (k+1)*chunk)
      extra_trials:
        type: array
        default: []
        description: "more trials at single grid points (written by the decide loop into decide.trials_file and merged here; trials = the point's total, >= the sweep's count)"
        items:
          type: object
          additionalProperties: false
          required: [D_over_d, mu, N, trials]
          properties:
            D_over_d: {type: number, exclusiveMinimum: 1.0, maximum: 100.0, description: "grid point's D/d (1)"}
            mu: {type: number, minimum: 0.0, maximum: 100.0, description: "grid point's mu (1)"}
            N: {type: integer, minimum: 1, maximum: 1000000, description: "grid point's N (1)"}
            trials: {type: integer, minimum: 1, maximum: 100000000, description: "total trials at the point (1)"}
      observables:
        type: array
        uniqueItems: true
        minItems: 1
        default: [core]
        description: "observable groups recorded (core always; arch and bulk keep the final state)"
        items: {type: string, enum: [core, arch, bulk, spheres]}
      sweep_figure:
        type: boolean
        description: "(default true) draw this sweep's J(D/d) figure (results/<name>/figures/sweep_<sweep>.png) in `snakemake figures`; false for a sweep only the checks read (config.yaml's onset refinement sweeps), which figures then does not simulate"
      model:
        type: string
        enum: [rigid, soft]
        description: "(default rigid) contact model: rigid (non-smooth contact dynamics, the paper's) or soft (spring-dashpot DEM, pipeclog.model.soft; its settings in `soft`)"
      soft:
        type: object
        additionalProperties: false
        description: "settings of the soft model (model: soft); absent keys take pipeclog.model.soft.SoftSettings' defaults"
        properties:
          stiffness: {type: number, minimum: 1.0e+3, maximum: 1.0e+12, description: "normal stiffness k_n: force per unit thickness per unit overlap (N/m^2)"}
          restitution: {type: number, minimum: 1.0e-3, maximum: 1.0, description: "coefficient of normal restitution e (1)"}
          kt_ratio: {type: number, minimum: 0.0, maximum: 10.0, description: "tangential over normal stiffness (1)"}
          dt_fraction: {type: number, minimum: 1.0e-4, maximum: 0.2, description: "time step over the two-disk contact time (1)"}
          settle_speed: {type: number, minimum: 0.0, maximum: 1.0, description: "deposition ends below this largest speed (m/s)"}
          stop_speed: {type: number, minimum: 0.0, maximum: 1.0, description: "clog criterion: largest speed below (m/s)"}
          settle_seconds: {type: number, minimum: 0.0, maximum: 100.0, description: "deposition time at most (s)"}
          discharge_seconds: {type: number, minimum: 0.0, maximum: 100.0, description: "discharge time at most (s)"}
      accuracy:
        description: "engine preset of the rigid model (pipeclog.model.settings.PRESETS): one for every N, or a mapping N -> preset (a 'default' key, else paper, covers the other N; each N's chunks then carry their own settings hash); the keys below override it"
        default: paper
        oneOf:
          - {type: string, enum: [fast, paper, fine]}
          - type: object
            minProperties: 1
            propertyNames: {pattern: "^([0-9]+|default)$"}
            additionalProperties: {type: string, enum: [fast, paper, fine]}
      cost_ratio:
        type: number
        exclusiveMinimum: 0.0
        maximum: 100.0
        description: "cost of a trial with this sweep's engine settings over the accuracy preset's, as measured (e.g. by the speed/accuracy study), for the projections (campaign parts, pipeclog bench) and the SLURM runtimes only; it changes no result. Absent: 1 (1)"
      # ---- engine overrides (pipeclog.model.settings.EngineSettings; absent = the preset's value)
      dt: {type: number, exclusiveMinimum: 0, minimum: 1.0e-6, maximum: 1.0e-2, description: "time step (s)"}
      theta: {type: number, minimum: 0.5, maximum: 1.0, description: "Moreau-Jean theta (1)"}
      tol: {type: number, exclusiveMinimum: 0, minimum: 1.0e-12, maximum: 1.0, description: "Gauss-Seidel 'Quad' tolerance (1)"}
      max_iter: {type: integer, minimum: 1, maximum: 10000000, description: "Gauss-Seidel sweeps per step at most (1)"}
      check_every: {type: integer, minimum: 1, maximum: 1000000, description: "Gauss-Seidel sweeps between convergence tests (1)"}
      alert: {type: number, minimum: 0.0, maximum: 1.0, description: "alert distance of contact detection (m)"}
      settle_speed: {type: number, minimum: 0.0, maximum: 1.0, description: "the bed counts as at rest below this largest speed (m/s)"}
      max_settle_steps: {type: integer, minimum: 0, maximum: 100000000, description: "deposition steps at most (1)"}
      stop_speed: {type: number, minimum: 0.0, maximum: 1.0, description: "clog criterion: largest speed below this (m/s)"}
      max_discharge_steps: {type: integer, minimum: 1, maximum: 100000000, description: "discharge steps at most (1)"}
      flow_speed: {type: number, minimum: 0.0, maximum: 10.0, description: "a disk faster than this is flowing, for t_f (m/s)"}
      cold_start: {type: boolean, description: "forget the contact forces when the plate is removed"}
      order: {type: string, enum: [detection, reversed, shuffled, symmetric], description: "Gauss-Seidel contact order"}
      stop_test: {type: string, enum: [quad_dv, quad, residual], description: "Gauss-Seidel stopping test: quad_dv (LMGC90's QuadDV alone, the default) or quad (LMGC90's whole 'Quad' test: QuadDV, QuadDVR and |MeanDVoR| below tol) or residual (the step's complementarity residual, relative to the impulse scale, below residual_tol, measured after every check_every-th sweep)"}
      solver: {type: string, enum: [nlgs, nncg, newton], description: "contact solver: nlgs (nonlinear Gauss-Seidel stopped by stop_test at tol, the default) or nncg (nonsmooth nonlinear conjugate gradient on the Gauss-Seidel sweeps, stopped when the step's complementarity residual is below residual_tol) or newton (those sweeps handed over to a proximal semismooth Newton method on the banded local problem when a step is still above residual_tol after newton_handover sweeps)"}
      residual_tol: {type: number, minimum: 1.0e-15, maximum: 1.0, description: "nncg's, newton's and the residual stop_test's tolerance on the step's complementarity residual relative to the impulse scale, tested every check_every sweeps, default 1e-6 (1)"}
      stall_sweeps: {type: integer, minimum: 0, maximum: 10000000, description: "nncg only: a step whose residual, below 10 residual_tol, has not halved in this many sweeps stops there (a hyperstatic bed's floor); 0 (default): off (1)"}
      quad_floor: {type: number, minimum: 0.0, maximum: 1.0, description: "nlgs only: floor of the 'Quad' test's scale, sum |W r|^2 over the contacts; a step below it is force-free and stops once its sweep's change is below tol times it (LMGC90's nlgs: 1e-18); 0 (default): off (m^2/s^2)"}
      newton_sweeps: {type: string, enum: [nncg, nlgs], description: "newton only: the sweeps before and after the hand-over, nncg (the default) or nlgs (the exact-skipping Gauss-Seidel, tested on the residual every check_every sweeps)"}
      newton_handover: {type: integer, minimum: 1, maximum: 10000000, description: "newton only: sweeps a step gets before it is handed over to the proximal Newton method, default 1000 (1)"}
      deposition_dt: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2, description: "the deposition's own time step (s); unset: dt. max_settle_steps counts deposition steps"}
      deposition_tol: {type: number, exclusiveMinimum: 0, maximum: 1.0, description: "the deposition's own Gauss-Seidel tolerance (1); unset: tol"}
      deposition_check_every: {type: integer, minimum: 1, maximum: 1000000, description: "the deposition's own sweeps between convergence tests (1); unset: check_every"}
      deposition_solver: {type: string, enum: [nlgs, nncg, newton], description: "the deposition's own contact solver; unset: solver"}
      skip_unchanged: {type: boolean, description: "skip a contact whose last solve changed nothing while its disks stayed unchanged (bitwise the same results; off only to measure it)"}
      g: {type: number, minimum: 0.0, maximum: 100.0, description: "gravity (m/s^2)"}
