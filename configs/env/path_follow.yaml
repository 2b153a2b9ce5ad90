# boat_gym/PathFollow-v0: every env parameter at its default value.
# Load with gymnasium.make("boat_gym/PathFollow-v0", config="configs/env/path_follow.yaml");
# keywords given to make() override these. Comments: unit; meaning; allowed range.
# Regenerate with: python tests/test_configs.py --write

# --- task (PathFollowConfig)
path_length: 150.0  # m; arc length of the path; in [10, 5000] m
path_spacing: 1.0  # m; distance between the path's polyline points; in [0.1, 20] m
path_modes: 3  # -; sine components of the path's curvature; in [1, 10]
max_curvature: 0.03  # 1/m; largest curvature of the path (1 / turn radius); in [0, 1] 1/m
wavelength: [60.0, 200.0]  # m; range of the curvature components' wavelengths; in [1, 10000] m
lookahead: [5.0, 15.0, 30.0]  # m; arc distances ahead of the closest point that are observed; in [0, 1000] m
initial_offset: 2.0  # m; largest lateral offset of the start from the path; in [0, 100] m
initial_heading_error: 0.3  # rad; largest heading error to the path tangent at the start; in [0, 3.1416] rad
initial_speed: [0.0, 0.0]  # m/s; range of the initial forward speed; in [0, 30] m/s
end_tolerance: 2.0  # m; the end is reached within this arc length of it; in [0, 100] m
success_cross_track: 2.0  # m; success: mean |cross-track error| over the episode below this; in [0, 100] m
max_cross_track: 20.0  # m; the episode ends beyond this distance from the path; in [1, 10000] m
search_back: 5.0  # m; closest-point search: arc length behind the last one; in [0, 1000] m
search_ahead: 25.0  # m; closest-point search: arc length ahead of the last one; in [1, 1000] m
capsize_angle: 70.0  # deg; tilt of the deck that counts as capsizing; in [10, 180] deg
progress_weight: 1.0  # 1/m; reward per metre of progress along the path; in [0, 100] 1/m
cross_track_weight: 0.05  # 1/m; cost per metre of |cross-track error| per step; in [0, 100] 1/m
cross_track_clip: 10.0  # m; the cross-track cost stops growing beyond this; in [0.1, 10000] m
heading_weight: 0.05  # -; cost per step of 1 - cos(heading error); in [0, 100]
action_cost: 0.01  # -; cost per unit squared action per step; in [0, 10]
completion_bonus: 20.0  # -; reward for reaching the end successfully; in [0, 10000]
failure_penalty: 10.0  # -; penalty for capsizing, leaving the path or a blow-up; in [0, 10000]

# --- sea (SeaConfig)
sea_state: 4  # -; WMO sea-state code (0 calm, 3 slight, 4 moderate .. 6 very rough); in [0, 6]
wind_speed: null  # m/s; wind speed at 10 m (overrides sea_state's); in [0, 40] m/s
wind_direction: 0.0  # rad; direction the wind blows towards, from +x (east) towards +y (north); in [-7, 7] rad
ocean_resolution: 64  # -; FFT grid N; a power of two in [16, 1024]
ocean_patch: null  # m; ocean patch size L (None: chosen from the wind speed); in [1, 10000] m
choppiness: 1.0  # -; horizontal displacement factor lambda; in [0, 2]
sea: null  # -; a sea spectrum instead of sea_state / wind_speed, e.g. {spectrum: jonswap, hs: 2.0, tp: 7.5, gamma: 3.3, direction: 0.5, spreading: 10} (m, s, rad; boat_gym.water.spectra.SeaSpectrum.from_dict); None: the Phillips sea of the wind; a mapping or null
wake:  # the wave-particle wake: a mapping of WakeConfig keys over WakeConfig.rl(), or true / false (on / off)
  capacity: 8192  # -; wave particles per wake world (ring buffer; the oldest are overwritten); the envs give each boat this many; in [16, 1.67772e+07]
  radius: 2.0  # m; particle radius r (the crest is 2r wide); in (0, 50] m
  speed: null  # m/s; particle speed c (None: the deep-water phase speed of wavelength 2r, sqrt(g r / pi)); in (0, 100] m/s
  min_amplitude: 0.0002  # m; wave particles (new, damped or split) below this amplitude are dropped; in [0, 1] m
  weak_splits: drop  # -; split children below min_amplitude: dropped (spec 5.2) or the parent runs on unsplit; one of ['keep', 'drop']
  damping_time: 10.0  # s; e-folding time of particle amplitudes (inf: none); in (0, inf] s
  silhouette_resolution: 16  # -; hull silhouette texels per side; a power of two in [8, 256]
  direct_depth_tolerance: 0.05  # m; an upward triangle this close to its texel's top is direct; in [0, 10] m
  map_resolution: 64  # -; displacement map texels per side (per boat); in [8, 4096]
  map_size: 40.0  # m; displacement map width (per boat); in (0, 10000] m
  filter: footprint  # -; per-particle exact splatting, or point splat + windowed convolution (thesis 4.3.3); one of ['footprint', 'exact']
  split_capacity: null  # -; split children staged per world per step (None: max(1024, capacity // 4)); in [1, 1.67772e+07]
  active: true  # -; wave-particle wake on (False: zero maps, no particles); true or false
  hull_window: null  # m; side of the window rebuilt every step around each boat, at most map_size (None: the whole map; the envs: the hull's reach); in (0, 10000] m

# --- boat (BoatConfig)
hull: motorboat  # -; hull name (box, wigley, motorboat) or .obj/.stl/.ply path; a string
hull_params: {}  # m; keyword arguments of the hull builder; a mapping
mass: null  # kg; boat mass (None: the hull's default); in [1, 1e+07] kg
kg: null  # m; centre of gravity above the hull's lowest point, shell-plus-ballast loading (None: the hull's default: box and mesh files a uniform solid, wigley 0.5 draft, motorboat 0.4 depth); in [0.001, 1000] m
com_offset: [0.0, 0.0, 0.0]  # m; centre-of-mass shift from the loading's centre of mass, mesh frame; in [-50, 50] m
physics_mesh: coarse  # -; mesh the hull-water forces are computed on: coarse (a coarser mesh of the same surface where the hull has one, see boat_gym.hull.mesh.PHYSICS_RESOLUTION; mass properties and rendering keep the full mesh) or render (the full mesh); one of ['coarse', 'render']
thrust_max: 1500.0  # N; engine thrust at full throttle; in [0, 1e+07] N
reverse_fraction: 0.5  # -; reverse thrust as a fraction of thrust_max; in [0, 1]
rudder_max: 0.35  # rad; largest deflection of the thrust direction; in [0, 1.3] rad
throttle_rate: 2.0  # 1/s; throttle slew-rate limit, command units per s (the full range -1..1 is 2 units: 2 crosses it in 1 s; 0 = none); in [0, 1000] 1/s
rudder_rate: 4.0  # 1/s; rudder slew-rate limit, command units per s (the full range -1..1 is 2 units: 4 crosses it in 0.5 s; 0 = none); in [0, 1000] 1/s

# --- observation / action modes, rendering (EnvOptions)
obs_type: state  # -; observation: state vector, pixels, or both; one of ['state', 'pixels', 'dict']
action_type: continuous  # -; continuous Box(2) or Discrete(15); one of ['continuous', 'discrete']
residual: none  # -; residual control: the action is a correction added to this baseline controller's action (boat_gym.baselines, default gains), the sum clipped to [-1, 1] and applied; the reward is of the applied controls (none: the action is applied as it is); one of ['none', 'los', 'ilos', 'dp', 'autopilot']
residual_cost: 0.0  # -; with residual: cost per step per unit squared correction (|action|^2), the reward term 'correction', which holds a policy near its baseline; in [0, 100]
render_width: 640  # px; rgb_array frame width; in [16, 4096] px
render_height: 480  # px; rgb_array frame height; in [16, 4096] px
pixel_width: 96  # px; pixel observation width; in [16, 1024] px
pixel_height: 96  # px; pixel observation height; in [16, 1024] px
camera: chase  # -; render camera; one of ['chase', 'top', 'side', 'orbit']
camera_distance: 14.0  # m; camera distance from its look-at point 0.5 m above the boat (chase, side, orbit; top: height above it); at least 4 m, which keeps the eye outside the default hull; in [4, 500] m
camera_pitch: 0.35  # rad; camera elevation above the horizontal (chase, side, orbit; top looks straight down); in [0, 1.55] rad
camera_yaw: 0.0  # rad; camera azimuth, counter-clockwise seen from above: from astern (chase), from abeam to port (side), from west, world-fixed (orbit); top: image rotation, 0 = heading up; in [-7, 7] rad

# --- hull-water force model and integrator (PhysicsConfig)
physics:
  dt: 0.025  # s; physics step (default: 0.1 s control steps of 4 steps, the fewest whose results stay within the validation report's tolerances; see docs/physics.md); in [0.0001, 0.05] s
  substeps: 4  # -; physics steps per control step; in [1, 50]
  rho: 1000.0  # kg/m^3; water density; in [500, 1100] kg/m^3
  gravity: 9.81  # m/s^2; gravitational acceleration; in (0, 20] m/s^2
  nu: 1.0533e-06  # m^2/s; kinematic viscosity of water; in [1e-07, 0.0001] m^2/s
  buoyancy_full_vector: true  # -; buoyancy as the full pressure vector (False: vertical only, as the thesis); true or false
  buoyancy: true  # -; hydrostatic pressure force on; true or false
  viscous: true  # -; ITTC-1957 skin friction on; true or false
  pressure_drag: true  # -; Kerner pressure / suction drag on; true or false
  slamming: true  # -; slamming force on; true or false
  c_pd1: 10.0  # N s/m^3; pressure drag, linear coefficient; in [0, 10000] N s/m^3
  c_pd2: 10.0  # N s^2/m^4; pressure drag, quadratic coefficient; in [0, 10000] N s^2/m^4
  f_p: 0.5  # -; pressure drag falloff exponent; in [0, 5]
  c_sd1: 10.0  # N s/m^3; suction drag, linear coefficient; in [0, 10000] N s/m^3
  c_sd2: 10.0  # N s^2/m^4; suction drag, quadratic coefficient; in [0, 10000] N s^2/m^4
  f_s: 0.5  # -; suction drag falloff exponent; in [0, 5]
  crossflow_drag: 0.0  # -; crossflow drag coefficient C_D of the hull in sway, on its lateral projected area (0: off, as the thesis; see docs/physics.md, Forces); in [0, 5]
  transom_drag: 0.0  # -; form drag coefficient C_T of the transom in sternway, on its submerged area (0: off, as the thesis; see docs/physics.md, Forces); in [0, 5]
  slam_gamma_max: 20.0  # m/s^2; slamming: Gamma_max, the swept-volume acceleration at which the term saturates (reference code: 2.0, with its one-step form at dt = 0.02 s; see docs/physics.md); in [0.001, 10000] m/s^2
  slam_power: 2.0  # -; slamming: exponent p; in [0.1, 10]
  slam_time: 0.1  # s; slamming: impact time scale tau, in place of dt in F_stop and the time over which Gamma is smoothed (None: tau = dt, unsmoothed, as the thesis: not convergent in dt); in [0.001, 10] s
  reynolds_min: 10000.0  # -; ITTC-1957 guard: C_f is evaluated at max(Rn, reynolds_min); in [200, 1e+07]
  max_speed: 200.0  # m/s; a boat faster than this is reported as a physics blow-up; in [1, 10000] m/s
  surface_window_cell: 0.7  # m; largest cell of the surface window sampled once per control step under each hull (None: sample the surface at every hull vertex at every step; see boat_gym.hull.window); in [0.05, 5] m

# --- domain randomisation, drawn uniformly at every reset (RandomizationConfig);
# equal bounds switch a parameter off, null keeps the sea config's value
randomization:
  mass_scale: [1.0, 1.0]  # -; factor on the hull's mass and inertia; in [0.2, 5]
  com_shift_x: [0.0, 0.0]  # m; centre-of-mass shift forward; in [-5, 5] m
  com_shift_y: [0.0, 0.0]  # m; centre-of-mass shift to port; in [-5, 5] m
  com_shift_z: [0.0, 0.0]  # m; centre-of-mass shift upward; in [-5, 5] m
  thrust_scale: [1.0, 1.0]  # -; factor on thrust_max; in [0, 5]
  current_speed: [0.0, 0.0]  # m/s; water current speed (random direction); in [0, 5] m/s
  wind_speed: null  # m/s; wind speed range (None: the sea config's); in [0, 40] m/s
  wind_direction: null  # rad; wind direction range (None: fixed); in [-7, 7] rad
  sea_state: null  # -; sea-state code range (None: fixed); in [0, 6]
  sea_hs: null  # m; significant wave height range of the sea= spectrum (None: fixed); in [0, 40] m
  sea_tp: null  # s; peak period range of the sea= spectrum (None: fixed); in (0, 60] s
  sea_direction: null  # rad; wave direction range of the sea= spectrum (None: fixed); in [-7, 7] rad
