# Figure 9 of the paper: one robot on Itokawa from an initial to a final position through two waypoints
# (three legs of ~43, ~46 and ~30 m; points on gentle terrain). SI, asteroid_fixed metres.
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
    start_m: [43.34, 107.28, 53.95]
    sites_m: [[4.17, 119.40, 41.14], [-17.71, 100.45, 76.86], [-44.62, 91.49, 85.41]]
params:
  gains_file: config/asmc.yaml
  dwell_s: 120.0
  max_hop_m: 25.0          # split the ~45 m legs (the paper: longer excursions take several hops)
  t_max_s: 43200.0
