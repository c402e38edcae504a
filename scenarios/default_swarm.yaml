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
robots:                     # start points and sites on gentle terrain (slope to the local vertical < 6 deg
                            # within 5 m; a 10 cm cube under a 1 m sphere tips on steeper ground)
  - name: amigo1
    start_m: [62.38, 17.89, 112.40]
    sites_m: [[54.35, 19.78, 113.51], [48.40, 30.24, 112.01], [43.37, 36.39, 111.12]]
  - name: amigo2
    start_m: [-16.92, 95.97, 81.77]
    sites_m: [[-23.74, 95.20, 82.32], [-33.62, 103.46, 73.37], [-44.62, 91.49, 85.41]]
  - name: amigo3
    start_m: [-75.13, 27.35, 110.05]
    sites_m: [[-70.04, 20.08, 112.20], [-72.52, 5.07, 111.94], [-58.67, 0.00, 115.14]]
  - name: amigo4
    start_m: [-32.93, -90.47, 80.78]
    sites_m: [[-24.97, -87.08, 84.47], [-28.92, -100.86, 70.78], [-22.52, -105.93, 65.07]]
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
