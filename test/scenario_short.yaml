# Short scenario of test/scenario_run.test: two robots of scenarios/default_swarm.yaml, one ~8 m hop each
# (their first sites), on Itokawa. Same format as scenarios/*.yaml (the MISSION engineer's scenario.c);
# the rostest flies it on the coarse mesh (scenario_body:=itokawa_1622) to keep it short.
scenario: ros_short
seed: 1
body:
  name: itokawa
  shape: shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj
  gravity_shape: shapes/itokawa_geodesynets_8112v_16220f_km.obj
  units: km
  gm_m3s2: 2.34268
  period_s: 43675.2
robots:
  - name: amigo1
    start_m: [62.38, 17.89, 112.40]
    sites_m: [[54.35, 19.78, 113.51]]
  - name: amigo3
    start_m: [-75.13, 27.35, 110.05]
    sites_m: [[-70.04, 20.08, 112.20]]
params:
  thrust_n: 30.0e-6
  isp_s: 60.0
  propellant_kg: 0.010
  dwell_s: 60.0
  site_tolerance_m: 5.0
  t_max_s: 6000.0
