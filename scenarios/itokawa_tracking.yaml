# Mothership-tracking navigation (issue 8 item 1): 2 AMIGO robots on Itokawa (amigo1 and amigo3 of the
# default swarm, same starts and sites) whose planners take their launch point from the mothership's
# track estimate (EKF on bearing + range, delivered over the modelled link, projected onto the surface)
# instead of truth; the flown dynamics stay truth, so the landing errors include the navigation error.
# Compare with the same file at `navigation: truth`. SI units; positions in asteroid_fixed, metres.
scenario: itokawa_tracking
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
    start_m: [62.38, 17.89, 112.40]
    sites_m: [[54.35, 19.78, 113.51], [48.40, 30.24, 112.01], [43.37, 36.39, 111.12]]
  - name: amigo3
    start_m: [-75.13, 27.35, 110.05]
    sites_m: [[-70.04, 20.08, 112.20], [-72.52, 5.07, 111.94], [-58.67, 0.00, 115.14]]
params:
  navigation: tracking      # truth | tracking (mission.h "Navigation")
  K_cube_npm: 200.0
  C_cube_nspm: 8.5
  K_sphere_npm: 50.0
  C_sphere_nspm: 8.5
  mu: 0.6
  thrust_n: 30.0e-6
  isp_s: 60.0
  propellant_kg: 0.010
  gains_file: config/asmc.yaml
  dt_s: 0.5
  h_flight_s: 0.5
  h_contact_s: 0.02
  t_max_s: 43200.0
  dwell_s: 600.0
  site_tolerance_m: 5.0
