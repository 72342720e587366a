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
  phi_b:    {dims: [trial], units: "1", long_name: "bulk packing fraction N pi d^2 / (4 h_p_i D) (polydisperse: the sum over the disks of pi d_i^2 / (4 h_p_i D))", dtype: f8, group: core}
  t_clog:   {dims: [trial], units: s, long_name: time of the clog after the plate's removal (NaN if none), dtype: f8, group: core}
  t_end:    {dims: [trial], units: s, long_name: time after the plate's removal at which the run ended, dtype: f8, group: core}
  remaining: {dims: [trial], units: "1", long_name: disks left in the pipe, dtype: i4, group: core}
  settle_steps: {dims: [trial], units: "1", long_name: deposition time steps, dtype: i4, group: core}
  discharge_steps: {dims: [trial], units: "1", long_name: discharge time steps, dtype: i4, group: core}
  settled:  {dims: [trial], units: "1", long_name: 1 if the bed came to rest before the deposition cap, dtype: i1, group: core}
  max_penetration: {dims: [trial], units: m, long_name: largest interpenetration of any contact, dtype: f8, group: core}
  max_residual: {dims: [trial], units: "1", long_name: largest final Gauss-Seidel residual of any step, dtype: f8, group: core}
  max_complementarity: {dims: [trial], units: "1", long_name: "largest complementarity residual of any step's contact law relative to the impulse scale (engine.core.complementarity_residual)", dtype: f8, group: core}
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

  # ---- ragged-array back-references (written by io/pipeline next to each sample dimension):
  # the flat C-order index, into the dims of the count variable, of the instance a sample
  # belongs to (chunk files: the position along trial; sweep files: into D_over_d, mu, N, trial)
  arch_contact_instance: {dims: [arch_contact], units: "1", long_name: flat index of the instance (dims of arch_contact_count) an arch contact belongs to, dtype: i8, group: arch}
  trial_disk_instance: {dims: [trial_disk], units: "1", long_name: flat index of the instance (dims of disk_count) a disk diameter belongs to, dtype: i8, group: core}
  bulk_contact_instance: {dims: [bulk_contact], units: "1", long_name: flat index of the instance (dims of bulk_contact_count) a bulk contact belongs to, dtype: i8, group: bulk}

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
