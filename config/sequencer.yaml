# Hop sequencer node parameters (src/amigo_gnc/src/ros/sequencer_node.cpp), SI. The state machine's
# thresholds (~sequencer/, every field of amigo_seq_params, amigo_gnc/sequencer.h) are the core's stated
# defaults except where noted; the robot's route comes from the scenario (launch/scenario_launch.py writes
# ~route/sites_m), the propellant load from config/actuators.yaml (~actuators).
sequencer:
  plan_timeout_s: 600.0         # [s] sim time; the plan_hop call blocks this node while the sim runs on
                                # (at 50x real time a 2 s planner call is 100 s of sim time; core default 60)
  orient_tol_rad: 0.05          # [rad] launch attitude error to start the burn
  orient_rate_tol_radps: 5.0e-4 # [rad/s]
  orient_hold_s: 10.0           # [s]
  orient_timeout_s: 3000.0      # [s] a full detumble at 30 uN is ~1500 s
  burn_timeout_s: 900.0         # [s]
  coast_timeout_s: 20000.0      # [s]
  rest_speed_mps: 1.0e-3        # [m/s] at rest below this ...
  rest_rate_radps: 1.0e-3       # [rad/s] ... and this
  settle_hold_s: 30.0           # [s] rest confirmed after this
  tilt_max_rad: 0.35            # [rad] up-right above this tilt (20 deg)
  tilt_ok_rad: 0.1              # [rad] up-righting done below this
  upright_timeout_s: 600.0      # [s] per attempt
  upright_max_attempts: 3
  science_dwell_s: 600.0        # [s] (the scenario's params.dwell_s overrides)
  propellant_reserve_kg: 5.0e-4 # [kg] no new hop below this
  # [s] lift-off burn (all 8 nozzles along the current body +z) opening ORIENT / UPRIGHT when the robot
  # rests on the ground (it cannot turn there: chip torque 1.5e-6 N m < gravity moment about a cube edge
  # ~3e-6 N m on Itokawa). 40 s at 8 x 30 uN on 1.06 kg against ~6e-5 m/s^2 gives ~7 mm/s up, ~0.5 m of
  # climb and ~4 min of free flight for the ASMC to turn (0.2 rad, the graph's planner cone, takes ~120 s
  # bang-bang). Longer lift-offs start the burn higher above the surface than planned (overshoot).
  liftoff_burn_s: 40.0
  # 1: thrusters and wheel off in TOUCHDOWN and in COAST after a bounce (the chip's torque nozzles push
  # along body +z with 30-60 uN, close to the weight: firing them while bouncing makes the robot skip away)
  quiet_after_touchdown: 1
  # 1: hold the launch attitude in COAST (no turn to the site frame in flight): turning fires single
  # nozzles, 30-60 uN along body +z against a ~6e-5 N weight, which lengthened an 8 m hop to ~15 m in the
  # graph; the robot lands tilted by at most the planner cone (config/scenario_graph.yaml)
  coast_hold_launch: 1
# [s] sim-time period of the state machine (= the control period of config/asmc.yaml)
step_period_s: 0.5
# [s] odometry / contact older than this (sim time): no step, no commands (the bridge's watchdog acts)
odom_timeout_s: 2.0
# [s] time of flight asked of the planner per leg; 0 = least propellant
plan_tof_s: 0.0
