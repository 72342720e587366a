# The dataset contract: every variable a pipeclog netCDF file may hold, with its CF attributes.
# io.py builds every netCDF attribute from this table; a test fails if a written variable is
# missing here or lacks units. Dimensionless quantities carry units "1".
#
# dims: the dimensions in a per-chunk (raw) file. Aggregated sweep files replace `trial` by
# (D_over_d, mu, N, trial); ragged sample dimensions stay flat (see io.py).
# group: which observable set records it (a sweep's `observables:` list selects groups;
# "core" is always recorded).

coordinates:
  d:        {units: m, long_name: disk diameter, dtype: f8}
  D_over_d: {units: "1", long_name: pipe width over disk diameter, dtype: f8}
  mu:       {units: "1", long_name: "friction coefficient: disk-disk, and disk-wall unless the file has a mu_w attribute", dtype: f8}
  N:        {units: "1", long_name: number of disks, dtype: i4}
  trial:    {units: "1", long_name: trial index (seeds derive from it), dtype: i4}

variables:
  # ---- core: every sweep
  outcome:
    {dims: [trial], units: "1", long_name: trial outcome, dtype: i1, group: core,
     flag_values: [0, 1, 2], flag_meanings: flowed clogged undecided}
  h_p_i:    {dims: [trial], units: m, long_name: bed height before discharge (top of highest disk), dtype: f8, group: core}
  h_p_f:    {dims: [trial], units: m, long_name: bed height after discharge (0 if empty), dtype: f8, group: core}
  phi_b:    {dims: [trial], units: "1", long_name: "bulk packing fraction N pi d^2 / (4 h_p_i D) (polydisperse: the sum over the disks of pi d_i^2 / (4 h_p_i D)); for spheres (dimension attribute 3) the volume fraction N (pi d^3 / 6) / (pi D^2 h_p_i / 4)", dtype: f8, group: core}
  t_clog:   {dims: [trial], units: s, long_name: time of the clog after the plate's removal (NaN if none), dtype: f8, group: core}
  t_end:    {dims: [trial], units: s, long_name: time after the plate's removal at which the run ended, dtype: f8, group: core}
  remaining: {dims: [trial], units: "1", long_name: disks left in the pipe, dtype: i4, group: core}
  settle_steps: {dims: [trial], units: "1", long_name: deposition time steps, dtype: i4, group: core}
  discharge_steps: {dims: [trial], units: "1", long_name: discharge time steps, dtype: i4, group: core}
  settled:  {dims: [trial], units: "1", long_name: 1 if the bed came to rest before the deposition cap, dtype: i1, group: core}
  max_penetration: {dims: [trial], units: m, long_name: largest interpenetration of any contact, dtype: f8, group: core}
  max_residual: {dims: [trial], units: "1", long_name: largest final Gauss-Seidel residual of any step, dtype: f8, group: core}
  max_complementarity: {dims: [trial], units: "1", long_name: "largest complementarity residual of any step's contact law relative to the impulse scale (engine.local.complementarity_residual)", dtype: f8, group: core}
  max_complementarity_discharge: {dims: [trial], units: "1", long_name: "largest complementarity residual of a discharge step relative to the impulse scale", dtype: f8, group: core}
  cap_hits: {dims: [trial], units: "1", long_name: discharge steps whose Gauss-Seidel hit the iteration cap, dtype: i4, group: core}
  iterations_mean: {dims: [trial], units: "1", long_name: mean Gauss-Seidel sweeps per step, dtype: f8, group: core}
  iterations_max: {dims: [trial], units: "1", long_name: largest Gauss-Seidel sweeps in a step, dtype: i4, group: core}
  max_speed_end: {dims: [trial], units: m s-1, long_name: largest disk speed at the end of the run, dtype: f8, group: core}
  final_converged: {dims: [trial], units: "1", long_name: 1 if the Gauss-Seidel of the deciding last step reached its tolerance, dtype: i1, group: core}
  release_speed: {dims: [trial], units: m s-1, long_name: largest disk speed when the plate is removed, dtype: f8, group: core}
  disk_count: {dims: [trial], units: "1", long_name: "disks of the trial whose diameters disk_diameter holds (polydisperse sweeps only)", dtype: i4, group: core, sample_dimension: trial_disk}
  disk_diameter: {dims: [trial_disk], units: m, long_name: "diameter of a disk of the trial, bottom of the initial column first (polydisperse sweeps only)", dtype: f8, group: core}
  healthy:  {dims: [trial], units: "1", long_name: "1 if the bed was quiet at release (largest speed below 1e-3 m/s), the deciding last step converged and no kept contact list was cut short; J leaves the others out", dtype: i1, group: core}

  # ---- arch: clogged trials only (NaN / -1 otherwise)
  arch_found: {dims: [trial], units: "1", long_name: 1 if a spanning arch was identified, dtype: i1, group: arch}
  arch_size:  {dims: [trial], units: "1", long_name: disks in the lowest spanning arch, dtype: i4, group: arch}
  arch_y:     {dims: [trial], units: m, long_name: height of the lowest arch's lowest disk centre, dtype: f8, group: arch}
  theta_left:  {dims: [trial], units: rad, long_name: "arch angle theta (Fig. 1d) on the left wall side", dtype: f8, group: arch}
  theta_right: {dims: [trial], units: rad, long_name: "arch angle theta (Fig. 1d) on the right wall side", dtype: f8, group: arch}
  t_f:        {dims: [trial], units: s, long_name: free-flowing duration of the arch's leftmost disk, dtype: f8, group: arch}
  N_f_pp:     {dims: [trial], units: "1", long_name: disk-disk contacts per disk in the bulk at the clog, dtype: f8, group: arch}
  N_f_pw:     {dims: [trial], units: "1", long_name: disk-wall contacts per disk in the bulk at the clog, dtype: f8, group: arch}
  arch_contact_count: {dims: [trial], units: "1", long_name: contacts of the lowest arch, dtype: i4, group: arch, sample_dimension: arch_contact}
  arch_fn:    {dims: [arch_contact], units: N m-1, long_name: normal force of an arch contact per unit disk thickness, dtype: f8, group: arch}
  arch_ft:    {dims: [arch_contact], units: N m-1, long_name: magnitude of the tangential force of an arch contact per unit disk thickness, dtype: f8, group: arch}
  arch_kind:  {dims: [arch_contact], units: "1", long_name: arch contact kind, dtype: i1, group: arch, flag_values: [0, 1], flag_meanings: disk_disk disk_wall}
  arch_angle: {dims: [arch_contact], units: rad, long_name: angle of a disk-disk arch contact line above the horizontal, dtype: f8, group: arch}

  # ---- bulk forces: clogged trials only
  bulk_contact_count: {dims: [trial], units: "1", long_name: disk-disk contacts in the bulk at the clog, dtype: i4, group: bulk, sample_dimension: bulk_contact}
  bulk_fn:    {dims: [bulk_contact], units: N m-1, long_name: normal force of a disk-disk contact in the bulk per unit disk thickness, dtype: f8, group: bulk}

  # ---- spheres in a cylinder (dimension 3; model/sphere_observables.py): the bed in every
  # trial, the arch in clogged trials only
  order_S:    {dims: [trial], units: "1", long_name: "largest share of the bed's inner spheres with one local environment (n_b, q4, q6, distance from the axis)", dtype: f8, group: spheres}
  order_q6:   {dims: [trial], units: "1", long_name: "mean Steinhardt q6 of the bed's inner spheres", dtype: f8, group: spheres}
  bed_fn_cv:  {dims: [trial], units: "1", long_name: "coefficient of variation of the bed's sphere-sphere normal forces at the plate's removal", dtype: f8, group: spheres}
  bed_fn_tail: {dims: [trial], units: "1", long_name: "share of the bed's sphere-sphere normal forces above twice their mean, at the plate's removal", dtype: f8, group: spheres}
  arch_spheres: {dims: [trial], units: "1", long_name: "spheres of the clogging arch (0: none blocks; -1: not clogged)", dtype: i4, group: spheres}
  arch_wall_contacts: {dims: [trial], units: "1", long_name: "force-carrying tube contacts of the clogging arch (-1: not clogged)", dtype: i4, group: spheres}
  bed_contact_count: {dims: [trial], units: "1", long_name: "force-carrying sphere-sphere contacts of the bed at the plate's removal", dtype: i4, group: spheres, sample_dimension: bed_contact}
  bed_fn_norm: {dims: [bed_contact], units: "1", long_name: "normal force of a bed contact over its trial's mean", dtype: f8, group: spheres}
  arch_sphere_count: {dims: [trial], units: "1", long_name: "spheres of the clogging arch (samples)", dtype: i4, group: spheres, sample_dimension: arch_sphere}
  arch_sphere_x: {dims: [arch_sphere], units: m, long_name: "x of an arch sphere's centre (the axis at x = D/2, z = 0)", dtype: f8, group: spheres}
  arch_sphere_y: {dims: [arch_sphere], units: m, long_name: "height of an arch sphere's centre", dtype: f8, group: spheres}
  arch_sphere_z: {dims: [arch_sphere], units: m, long_name: "z of an arch sphere's centre", dtype: f8, group: spheres}
  arch3_contact_count: {dims: [trial], units: "1", long_name: "force-carrying contacts of the clogging arch of spheres", dtype: i4, group: spheres, sample_dimension: arch3_contact}
  arch3_fn:   {dims: [arch3_contact], units: N, long_name: "normal force of a contact of the arch of spheres", dtype: f8, group: spheres}
  arch3_kind: {dims: [arch3_contact], units: "1", long_name: "contact kind of the arch of spheres", dtype: i1, group: spheres, flag_values: [0, 1], flag_meanings: sphere_sphere sphere_tube}

  # ---- ragged-array back-references (written by io/pipeline next to each sample dimension):
  # the flat C-order index, into the dims of the count variable, of the instance a sample
  # belongs to (chunk files: the position along trial; sweep files: into D_over_d, mu, N, trial)
  arch_contact_instance: {dims: [arch_contact], units: "1", long_name: flat index of the instance (dims of arch_contact_count) an arch contact belongs to, dtype: i8, group: arch}
  trial_disk_instance: {dims: [trial_disk], units: "1", long_name: flat index of the instance (dims of disk_count) a disk diameter belongs to, dtype: i8, group: core}
  bulk_contact_instance: {dims: [bulk_contact], units: "1", long_name: flat index of the instance (dims of bulk_contact_count) a bulk contact belongs to, dtype: i8, group: bulk}
  bed_contact_instance: {dims: [bed_contact], units: "1", long_name: flat index of the instance (dims of bed_contact_count) a bed contact belongs to, dtype: i8, group: spheres}
  arch_sphere_instance: {dims: [arch_sphere], units: "1", long_name: flat index of the instance (dims of arch_sphere_count) an arch sphere belongs to, dtype: i8, group: spheres}
  arch3_contact_instance: {dims: [arch3_contact], units: "1", long_name: flat index of the instance (dims of arch3_contact_count) an arch contact of spheres belongs to, dtype: i8, group: spheres}

  # ---- cost: one value per chunk file (dims []); sweep files hold their sums over
  # (D_over_d, mu, N). Not covered by the determinism guarantee (they are timings).
  wall_seconds: {dims: [], units: s, long_name: wall-clock time of the chunk's batch of trials, dtype: f8, group: cost}
  core_seconds: {dims: [], units: s, long_name: wall-clock time times threads of the chunk's batch of trials, dtype: f8, group: cost}
  cpu_seconds:  {dims: [], units: s, long_name: process CPU time (all threads) of the chunk's batch of trials, dtype: f8, group: cost}

  # ---- aggregate: sweep files only, dims (D_over_d, mu, N); J over decided trials
  n_trials:    {dims: [D_over_d, mu, N], units: "1", long_name: trials recorded at the point, dtype: i4, group: aggregate}
  n_clogged:   {dims: [D_over_d, mu, N], units: "1", long_name: healthy trials that clogged, dtype: i4, group: aggregate}
  n_flowed:    {dims: [D_over_d, mu, N], units: "1", long_name: healthy trials that flowed out entirely, dtype: i4, group: aggregate}
  n_undecided: {dims: [D_over_d, mu, N], units: "1", long_name: healthy trials stopped at the discharge step cap without a verdict, dtype: i4, group: aggregate}
  n_unhealthy: {dims: [D_over_d, mu, N], units: "1", long_name: "trials with healthy = 0, any outcome (bed not quiet at release, deciding step unconverged or a kept contact list cut short)", dtype: i4, group: aggregate}
  J:           {dims: [D_over_d, mu, N], units: "1", long_name: "clogging probability n_clogged / (n_clogged + n_flowed), healthy decided trials only", dtype: f8, group: aggregate}
  J_low:       {dims: [D_over_d, mu, N], units: "1", long_name: lower end of the Wilson 95% interval of J, dtype: f8, group: aggregate}
  J_high:      {dims: [D_over_d, mu, N], units: "1", long_name: upper end of the Wilson 95% interval of J, dtype: f8, group: aggregate}
  core_seconds_per_trial: {dims: [D_over_d, mu, N], units: s, long_name: core seconds per trial at the point (sum of chunk core_seconds over n_trials), dtype: f8, group: aggregate}

  # ---- probe: single-trial snapshot runs for the force-network figures (probes.py);
  # dims panel (a point of a probe), frame (a snapshot), disk, frame_contact (ragged)
  probe_D_over_d: {dims: [panel], units: "1", long_name: pipe width over disk diameter of the panel, dtype: f8, group: probe}
  probe_mu:      {dims: [panel], units: "1", long_name: friction coefficient of the panel, dtype: f8, group: probe}
  probe_trial:   {dims: [panel], units: "1", long_name: trial index shown in the panel, dtype: i4, group: probe}
  probe_outcome: {dims: [panel], units: "1", long_name: outcome of the trial shown, dtype: i1, group: probe, flag_values: [0, 1, 2], flag_meanings: flowed clogged undecided}
  probe_match:   {dims: [panel], units: "1", long_name: "2 outcome and clog time as the paper shows, 1 outcome only, 0 neither (trial 0)", dtype: i1, group: probe}
  probe_t_clog:  {dims: [panel], units: s, long_name: time of the clog after the plate's removal (NaN if none), dtype: f8, group: probe}
  probe_t_end:   {dims: [panel], units: s, long_name: time after the plate's removal at which the run ended, dtype: f8, group: probe}
  probe_D:       {dims: [panel], units: m, long_name: pipe width, dtype: f8, group: probe}
  probe_H:       {dims: [panel], units: m, long_name: wall height, dtype: f8, group: probe}
  frame_panel:   {dims: [frame], units: "1", long_name: panel a snapshot belongs to, dtype: i4, group: probe}
  frame_time:    {dims: [frame], units: s, long_name: time of a snapshot after the plate's removal, dtype: f8, group: probe}
  frame_final:   {dims: [frame], units: "1", long_name: 1 if the snapshot shows the final state, dtype: i1, group: probe}
  frame_x:       {dims: [frame, disk], units: m, long_name: disk centre x, dtype: f8, group: probe}
  frame_y:       {dims: [frame, disk], units: m, long_name: disk centre y, dtype: f8, group: probe}
  frame_alive:   {dims: [frame, disk], units: "1", long_name: 1 if the disk is still in the pipe, dtype: i1, group: probe}
  frame_contact_count: {dims: [frame], units: "1", long_name: contacts of a snapshot, dtype: i4, group: probe, sample_dimension: frame_contact}
  frame_contact_i:  {dims: [frame_contact], units: "1", long_name: candidate disk of a contact, dtype: i4, group: probe}
  frame_contact_j:  {dims: [frame_contact], units: "1", long_name: "antagonist of a contact: disk index, -1 left wall, -2 right wall, -3 base plate", dtype: i4, group: probe}
  frame_contact_nx: {dims: [frame_contact], units: "1", long_name: contact normal x (from antagonist to candidate), dtype: f8, group: probe}
  frame_contact_ny: {dims: [frame_contact], units: "1", long_name: contact normal y (from antagonist to candidate), dtype: f8, group: probe}
  frame_contact_fn: {dims: [frame_contact], units: N m-1, long_name: normal force of a contact per unit disk thickness, dtype: f8, group: probe}
  frame_contact_ft: {dims: [frame_contact], units: N m-1, long_name: "signed tangential force along t = (n_y, -n_x) per unit disk thickness", dtype: f8, group: probe}
  frame_contact_lag: {dims: [frame], units: "1", long_name: "steps before the snapshot its contacts come from (0; > 0 only for a final state whose last step lost its contacts to a departing disk)", dtype: i4, group: probe}

# ---- the speed-accuracy studies (pipeclog.studies): datasets of their own, per scene and
# setting rather than per grid point, which give some of the names above other dims and
# meanings (an outcome as a float with NaN, J per setting and scene, a scene's mu): one table
# per kind of file (io.registry(<kind>); written by io.write_dataset(..., study=<kind>)).
# Dims are the file's own; an entry `*run_x` or `<<: *run_x` is the runs' variable x (the
# same units and long_name), in the study dataset stacked over setting.
studies:
  runs:
    description: "One setting's trials at every scene of a study (pipeclog.studies.runner): results/<name>/convergence/settings/<setting>.nc, and a power job (one scene, one chunk of trials) results/<name>/power/jobs/<setting>/scene<k>-chunk<c>.nc, also as restored from the power archive."
    variables:
      scene:                  &run_scene {dims: [scene], units: "1", long_name: "scene index", dtype: i8}
      trial:                  &run_trial {dims: [trial], units: "1", long_name: "trial index (same seeds in every setting)", dtype: i8}
      D_over_d:               &run_D_over_d {dims: [scene], units: "1", long_name: "pipe width over disk diameter", dtype: f8}
      mu:                     &run_mu {dims: [scene], units: "1", long_name: "friction coefficient", dtype: f8}
      outcome:                &run_outcome {dims: [scene, trial], units: "1", long_name: "0 flowed, 1 clogged, 2 undecided", dtype: f8}
      arch_found:             &run_arch_found {dims: [scene, trial], units: "1", long_name: "a spanning arch was found (clogged trials)", dtype: f8}
      theta_left:             &run_theta_left {dims: [scene, trial], units: "rad", long_name: "arch angle on the left wall side", dtype: f8}
      theta_right:            &run_theta_right {dims: [scene, trial], units: "rad", long_name: "arch angle on the right wall side", dtype: f8}
      max_penetration:        &run_max_penetration {dims: [scene, trial], units: "m", long_name: "largest interpenetration of the trial", dtype: f8}
      max_residual:           &run_max_residual {dims: [scene, trial], units: "1", long_name: "largest Gauss-Seidel residual at a convergence test (Quad norm)", dtype: f8}
      max_residual_discharge: &run_max_residual_discharge {dims: [scene, trial], units: "1", long_name: "same, discharge only", dtype: f8}
      cap_hits:               &run_cap_hits {dims: [scene, trial], units: "1", long_name: "discharge steps that hit the sweep cap max_iter", dtype: f8}
      cap_hits_settle:        &run_cap_hits_settle {dims: [scene, trial], units: "1", long_name: "deposition steps that hit the sweep cap max_iter", dtype: f8}
      settled:                &run_settled {dims: [scene, trial], units: "1", long_name: "the bed came to rest before the deposition cap", dtype: f8}
      iterations_mean:        &run_iterations_mean {dims: [scene, trial], units: "1", long_name: "Gauss-Seidel sweeps per step, mean over the trial", dtype: f8}
      t_end:                  &run_t_end {dims: [scene, trial], units: "s", long_name: "discharge time at the end of the trial", dtype: f8}
      h_p_i:                  &run_h_p_i {dims: [scene, trial], units: "m", long_name: "bed height at the plate's removal", dtype: f8}
      phi_b:                  &run_phi_b {dims: [scene, trial], units: "1", long_name: "packing fraction of the bed at the plate's removal", dtype: f8}
      cpu_seconds:            &run_cpu_seconds {dims: [scene], units: "s", long_name: "CPU time of the scene's batch (one thread: core-seconds)", dtype: f8}
      wall_seconds:           &run_wall_seconds {dims: [scene], units: "s", long_name: "wall time of the scene's batch", dtype: f8}
  convergence:
    description: "The knob screening's study dataset (pipeclog.studies.convergence.stats.summarize): results/<name>/convergence/convergence.nc, the runs of every setting stacked over setting, and per setting and scene or per setting the summaries."
    variables:
      setting:                {dims: [setting], units: "1", long_name: "setting id: baseline, reference, <knob>-<value>, extra-<k> or preset-<name>", dtype: object}
      scene:                  *run_scene
      trial:                  *run_trial
      D_over_d:               *run_D_over_d
      mu:                     *run_mu
      knob:                   {dims: [setting], units: "1", long_name: "what the setting changes: baseline, reference, extra, preset or a knob's name", dtype: object}
      value:                  {dims: [setting], units: "1", long_name: "the knob's value as printed (the preset's name for a preset)", dtype: object}
      label:                  {dims: [setting], units: "1", long_name: "the setting as the tables name it", dtype: object}
      outcome:                {<<: *run_outcome, dims: [setting, scene, trial]}
      arch_found:             {<<: *run_arch_found, dims: [setting, scene, trial]}
      theta_left:             {<<: *run_theta_left, dims: [setting, scene, trial]}
      theta_right:            {<<: *run_theta_right, dims: [setting, scene, trial]}
      max_penetration:        {<<: *run_max_penetration, dims: [setting, scene, trial]}
      max_residual:           {<<: *run_max_residual, dims: [setting, scene, trial]}
      max_residual_discharge: {<<: *run_max_residual_discharge, dims: [setting, scene, trial]}
      cap_hits:               {<<: *run_cap_hits, dims: [setting, scene, trial]}
      cap_hits_settle:        {<<: *run_cap_hits_settle, dims: [setting, scene, trial]}
      settled:                {<<: *run_settled, dims: [setting, scene, trial]}
      iterations_mean:        {<<: *run_iterations_mean, dims: [setting, scene, trial]}
      t_end:                  {<<: *run_t_end, dims: [setting, scene, trial]}
      h_p_i:                  {<<: *run_h_p_i, dims: [setting, scene, trial]}
      phi_b:                  {<<: *run_phi_b, dims: [setting, scene, trial]}
      cpu_seconds:            {<<: *run_cpu_seconds, dims: [setting, scene]}
      wall_seconds:           {<<: *run_wall_seconds, dims: [setting, scene]}
      J:                      {dims: [setting, scene], units: "1", long_name: "clogging probability (clogged / decided)", dtype: f8}
      J_low:                  {dims: [setting, scene], units: "1", long_name: "Wilson 95% lower limit of J", dtype: f8}
      J_high:                 {dims: [setting, scene], units: "1", long_name: "Wilson 95% upper limit", dtype: f8}
      n_clogged:              {dims: [setting, scene], units: "1", long_name: "clogged trials", dtype: i8}
      n_decided:              {dims: [setting, scene], units: "1", long_name: "decided trials", dtype: i8}
      undecided_share:        {dims: [setting, scene], units: "1", long_name: "share of undecided trials", dtype: f8}
      theta_mean:             {dims: [setting, scene], units: "deg", long_name: "mean arch angle (theta_left + theta_right)/2, clogged trials", dtype: f8}
      penetration_max:        {dims: [setting, scene], units: "m", long_name: "largest interpenetration", dtype: f8}
      residual_max:           {dims: [setting, scene], units: "1", long_name: "largest solver residual (Quad norm)", dtype: f8}
      core_seconds_per_trial: {dims: [setting, scene], units: "s", long_name: "core-seconds per trial", dtype: f8}
      dJ_ref:                 {dims: [setting, scene], units: "1", long_name: "J - J_ref", dtype: f8}
      dJ_ref_low:             {dims: [setting, scene], units: "1", long_name: "Newcombe 95% lower limit of J - J_ref", dtype: f8}
      dJ_ref_high:            {dims: [setting, scene], units: "1", long_name: "Newcombe 95% upper limit of J - J_ref", dtype: f8}
      error:                  {dims: [setting], units: "1", long_name: "mean over scenes of |J - J_ref|", dtype: f8}
      error_low:              {dims: [setting], units: "1", long_name: "bootstrap 95% lower limit of error", dtype: f8}
      error_high:             {dims: [setting], units: "1", long_name: "bootstrap 95% upper limit of error", dtype: f8}
      error_floor:            {dims: [setting], units: "1", long_name: "error expected from sampling alone (permutation median)", dtype: f8}
      error_p:                {dims: [setting], units: "1", long_name: "paired permutation p-value of error", dtype: f8}
      error_base:             {dims: [setting], units: "1", long_name: "mean over scenes of |J - J_baseline|", dtype: f8}
      error_base_low:         {dims: [setting], units: "1", long_name: "bootstrap 95% lower limit of error_base", dtype: f8}
      error_base_high:        {dims: [setting], units: "1", long_name: "bootstrap 95% upper limit of error_base", dtype: f8}
      error_base_floor:       {dims: [setting], units: "1", long_name: "error_base expected from sampling alone (permutation median)", dtype: f8}
      error_base_p:           {dims: [setting], units: "1", long_name: "paired permutation p-value of error_base", dtype: f8}
      flip_ref:               {dims: [setting], units: "1", long_name: "share of paired trials whose outcome differs from the reference's", dtype: f8}
      flip_ref_indep:         {dims: [setting], units: "1", long_name: "flip_ref expected if the two were independent", dtype: f8}
      flip_base:              {dims: [setting], units: "1", long_name: "share of paired trials whose outcome differs from the baseline's", dtype: f8}
      flip_base_indep:        {dims: [setting], units: "1", long_name: "flip_base expected if the two were independent", dtype: f8}
      scenes_beyond:          {dims: [setting], units: "1", long_name: "scenes whose Newcombe interval of J - J_ref excludes 0", dtype: f8}
      theta_all:              {dims: [setting], units: "deg", long_name: "mean arch angle over every clogged trial", dtype: f8}
      theta_all_se:           {dims: [setting], units: "deg", long_name: "standard error of theta_all", dtype: f8}
      theta_dev_ref:          {dims: [setting], units: "deg", long_name: "mean over scenes of |theta_mean - theta_mean_ref|", dtype: f8}
      penetration_over_d:     {dims: [setting], units: "1", long_name: "largest interpenetration over d", dtype: f8}
      residual_median:        {dims: [setting], units: "1", long_name: "median over trials of max_residual", dtype: f8}
      residual_all_max:       {dims: [setting], units: "1", long_name: "largest max_residual", dtype: f8}
      cap_hit_share:          {dims: [setting], units: "1", long_name: "share of trials with a discharge step at the sweep cap", dtype: f8}
      cap_hits_mean:          {dims: [setting], units: "1", long_name: "discharge steps at the sweep cap per trial", dtype: f8}
      undecided_all:          {dims: [setting], units: "1", long_name: "share of undecided trials, all scenes", dtype: f8}
      cost:                   {dims: [setting], units: "s", long_name: "core-seconds per trial, all scenes", dtype: f8}
      iterations_mean_all:    {dims: [setting], units: "1", long_name: "Gauss-Seidel sweeps per step", dtype: f8}
      pareto:                 {dims: [setting], units: "1", long_name: "on the Pareto front of (cost, error)", dtype: i1}
      engine_settings:        &engine_settings {dims: [setting], units: "1", long_name: "engine settings of the setting (JSON, step caps included)", dtype: object}
  power:
    description: "The power study's dataset (pipeclog.studies.power.stats.summarize): results/<name>/power/power.nc, and power_against_<setting>.nc (the same jobs paired against another setting); per setting and scene, against the scene's reference on the pairs of trials decided in both."
    variables:
      setting:         {dims: [setting], units: "1", long_name: "setting id (a key of the power block's settings)", dtype: object}
      scene:           {dims: [scene], units: "1", long_name: "scene index", dtype: i8}
      D_over_d:        {dims: [scene], units: "1", long_name: "pipe width over disk diameter", dtype: f8}
      mu:              {dims: [scene], units: "1", long_name: "friction coefficient", dtype: f8}
      N:               {dims: [scene], units: "1", long_name: "number of disks at the scene", dtype: i8}
      reference:       {dims: [scene], units: "1", long_name: "the setting the scene's trials are paired against", dtype: object}
      n_pairs:         {dims: [setting, scene], units: "1", long_name: "pairs of trials decided in both the setting and the reference", dtype: f8}
      J:               {dims: [setting, scene], units: "1", long_name: "clogging probability (clogged / decided)", dtype: f8}
      J_low:           {dims: [setting, scene], units: "1", long_name: "Wilson 95% lower limit of J", dtype: f8}
      J_high:          {dims: [setting, scene], units: "1", long_name: "Wilson 95% upper limit of J", dtype: f8}
      J_ref:           {dims: [setting, scene], units: "1", long_name: "the reference's J on the same pairs", dtype: f8}
      dJ:              {dims: [setting, scene], units: "1", long_name: "J - J_ref on the paired trials", dtype: f8}
      dJ_low:          {dims: [setting, scene], units: "1", long_name: "Newcombe paired 95% lower limit of dJ", dtype: f8}
      dJ_high:         {dims: [setting, scene], units: "1", long_name: "Newcombe paired 95% upper limit of dJ", dtype: f8}
      half_width:      {dims: [setting, scene], units: "1", long_name: "half the width of the dJ interval", dtype: f8}
      discordant:      {dims: [setting, scene], units: "1", long_name: "share of pairs whose outcomes differ", dtype: f8}
      discordant_low:  {dims: [setting, scene], units: "1", long_name: "Wilson 95% lower limit of the discordant share", dtype: f8}
      discordant_high: {dims: [setting, scene], units: "1", long_name: "Wilson 95% upper limit of the discordant share", dtype: f8}
      mcnemar_p:       {dims: [setting, scene], units: "1", long_name: "exact McNemar p-value of dJ = 0", dtype: f8}
      trials_needed:   {dims: [setting, scene], units: "1", long_name: "pairs needed for the target half-width at this discordance", dtype: f8}
      cost:            {dims: [setting, scene], units: "s", long_name: "CPU time per trial, one thread (core-seconds per trial)", dtype: f8}
      max_penetration: {dims: [setting, scene], units: "m", long_name: "largest interpenetration over the trials", dtype: f8}
      undecided:       {dims: [setting, scene], units: "1", long_name: "share of the setting's trials left undecided", dtype: f8}
      theta_shift:     {dims: [setting, scene], units: "degree", long_name: "mean arch angle minus the reference's (clogged trials with an arch)", dtype: f8}
      phi_b_shift:     {dims: [setting, scene], units: "1", long_name: "mean packing fraction minus the reference's (paired trials)", dtype: f8}
      ks_phi_b_D:      {dims: [setting, scene], units: "1", long_name: "two-sample KS statistic of phi_b against the reference", dtype: f8}
      ks_phi_b_p:      {dims: [setting, scene], units: "1", long_name: "KS p-value of phi_b", dtype: f8}
      ks_h_p_i_D:      {dims: [setting, scene], units: "1", long_name: "two-sample KS statistic of h_p_i against the reference", dtype: f8}
      ks_h_p_i_p:      {dims: [setting, scene], units: "1", long_name: "KS p-value of h_p_i", dtype: f8}
      ks_theta_D:      {dims: [setting, scene], units: "1", long_name: "two-sample KS statistic of theta against the reference", dtype: f8}
      ks_theta_p:      {dims: [setting, scene], units: "1", long_name: "KS p-value of theta", dtype: f8}
      engine_settings: *engine_settings
  packing:
    description: "Beds at the plate's removal, for the pair correlation of the filling study (pipeclog.studies.filling.packing): results/<name>/probes/packing.nc. The trials are the sweeps' own (same point, seed and index), stopped one step after the removal."
    variables:
      filling:     {dims: [filling], units: "1", long_name: "how the bed was made: simultaneous or sequential", dtype: object}
      D_over_d:    {dims: [D_over_d], units: "1", long_name: "pipe width over disk diameter", dtype: f8}
      trial:       {dims: [trial], units: "1", long_name: "trial index (seeds derive from it)", dtype: i8}
      disk:        {dims: [disk], units: "1", long_name: "disk index (the order the disks entered)", dtype: i8}
      x:           {dims: [filling, D_over_d, trial, disk], units: "m", long_name: "disk centre across the pipe at the plate's removal (one step later)", dtype: f8}
      y:           {dims: [filling, D_over_d, trial, disk], units: "m", long_name: "disk centre height at the plate's removal", dtype: f8}
      h_p_i:       {dims: [filling, D_over_d, trial], units: "m", long_name: "bed height at the plate's removal (top of the highest disk)", dtype: f8}
      phi_b:       {dims: [filling, D_over_d, trial], units: "1", long_name: "packing fraction N pi d^2 / (4 h_p_i D)", dtype: f8}
      cpu_seconds: {dims: [filling, D_over_d], units: "s", long_name: "CPU time of the beds' batch", dtype: f8}
