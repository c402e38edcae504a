# The default mission (issue 7): 4 AMIGO robots on Itokawa, each hopping through 3 science sites with a
# science dwell at each. SI units; positions in asteroid_fixed (the shape file's frame), metres; a point
# is projected onto the surface (it must lie within params.site_surface_tol_m of it).
scenario: default_swarm
seed: 1
body:
  name: itokawa
  shape: shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj    # surface + contact (49152 faces)
  gravity_shape: shapes/itokawa_geodesynets_8112v_16220f_km.obj   # polyhedral gravity (16220 faces; same GM)
  units: km
  gm_m3s2: 2.34268          # body_constants.csv (G * 3.51e10 kg)
  period_s: 43675.2         # 12.132 h
robots:
  - name: amigo1
    start_m: [65.85, 0.00, 114.06]
    sites_m: [[64.44, 11.36, 113.33], [60.74, 22.11, 111.95], [65.76, 37.96, 108.44]]
  - name: amigo2
    start_m: [0.00, 111.56, 64.41]
    sites_m: [[-18.21, 103.25, 73.41], [-39.87, 109.53, 67.30], [-56.62, 98.06, 79.29]]
  - name: amigo3
    start_m: [-65.56, 0.00, 113.56]
    sites_m: [[-64.03, -11.29, 112.61], [-70.99, -25.84, 107.89], [-64.56, -37.27, 106.46]]
  - name: amigo4
    start_m: [0.00, -107.95, 62.33]
    sites_m: [[8.23, -94.02, 79.19], [19.21, -108.92, 63.85], [36.04, -99.03, 73.79]]
params:
  # regolith (assumed, contact.h defaults): corner and sphere penalty stiffness/damping, friction
  K_cube_npm: 200.0
  C_cube_nspm: 8.5
  K_sphere_npm: 50.0
  C_sphere_nspm: 8.5
  mu: 0.6
  thrust_n: 30.0e-6         # per nozzle (paper text; NOTES.md)
  isp_s: 60.0               # assumed sublimate cold gas
  propellant_kg: 0.010
  gains_file: config/asmc.yaml
  dt_s: 0.5                 # lockstep = control = valve period
  h_flight_s: 0.5
  h_contact_s: 0.02
  t_max_s: 43200.0
  dwell_s: 600.0
  site_tolerance_m: 5.0
dispersions:                # used by `./amigo sim --runs N`
  attitude_rad: 0.05
  inertia_frac: 0.2
  regolith_frac: 0.3
  misalign_rad: 0.005
  nozzle_fail_prob: 0.1
