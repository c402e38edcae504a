# One AMIGO, one ~25 m hop on Bennu (northern hemisphere, gentle terrain) (OSIRIS-REx shape model, 14744 faces). SI, asteroid_fixed metres.
scenario: bennu_single_hop
seed: 7
body:
  name: bennu
  shape: shapes/bennu_osirisrex_geodesynets_7374v_14744f_km.obj
  gravity_shape: shapes/bennu_osirisrex_geodesynets_739v_1474f_km.obj
  units: km
  gm_m3s2: 4.892            # body_constants.csv
  period_s: 15465.8         # 4.296057 h
robots:
  - name: amigo1
    start_m: [-87.49, 6.12, 217.08]
    sites_m: [[-88.14, -18.73, 212.28]]
params:
  gains_file: config/asmc.yaml
  dwell_s: 300.0
  t_max_s: 21600.0
dispersions:
  attitude_rad: 0.05
  inertia_frac: 0.2
  regolith_frac: 0.3
  misalign_rad: 0.005
  nozzle_fail_prob: 0.1
