# Figure 9 of the paper: one robot on Itokawa from an initial to a final position through two waypoints
# (three legs of ~31, ~32 and ~50 m). SI, asteroid_fixed metres.
scenario: itokawa_figure9
seed: 9
body:
  name: itokawa
  shape: shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj
  gravity_shape: shapes/itokawa_geodesynets_8112v_16220f_km.obj
  units: km
  gm_m3s2: 2.34268
  period_s: 43675.2
robots:
  - name: amigo1
    start_m: [60.62, 105.00, 32.49]
    sites_m: [[31.04, 115.85, 32.14], [0.00, 122.25, 32.76], [-48.12, 132.21, 37.70]]
params:
  gains_file: config/asmc.yaml
  dwell_s: 120.0
  t_max_s: 43200.0
