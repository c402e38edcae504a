# Hop sequencer node parameters (src/amigo_gnc/src/ros/sequencer_node.cpp: a shim over the on-board hop
# executive, amigo_gnc hopexec.h, the same core as the batch runner ./amigo sim), SI. Every key is required.
# The values are the batch runner's defaults (amigo_swarm scenario.c amigo_scenario_params_default and
# mission.c: amigo_seq_params_default / amigo_upright_params_default with the scenario's overrides), so
# that the graph flies what ./amigo sim flies; launch/scenario_launch.py writes a scenario's params over
# them. Not here: the route (~route/sites_m, from the scenario), the propellant load, thrust and torque
# levels (~actuators, config/actuators.yaml), the rest height and the robot's mass (its URDF,
# robot_description: h_rest_m = -min corner z, burn acceleration = 8 thrust_n / mass).

# the state machine's thresholds and timers (amigo_seq_params, amigo_gnc/sequencer.h): the core's defaults
sequencer:
  plan_timeout_s: 60.0          # [s] (the executive plans within one step)
  orient_tol_rad: 0.05          # [rad] launch attitude error to start the burn
  orient_rate_tol_radps: 5.0e-4 # [rad/s]
  orient_hold_s: 10.0           # [s]
  orient_timeout_s: 3000.0      # [s] a full detumble at 30 uN is ~1500 s
  burn_timeout_s: 900.0         # [s]
  coast_timeout_s: 20000.0      # [s]
  rest_speed_mps: 1.0e-3        # [m/s] at rest below this ...
  rest_rate_radps: 1.0e-3       # [rad/s] ... and this
  settle_hold_s: 30.0           # [s] rest confirmed after this
  tilt_max_rad: 0.6             # [rad] up-right above this tilt (the scenario's params.upright_tilt_rad)
  tilt_ok_rad: 0.35             # [rad] up-righting done below this (the scenario's params.upright_ok_rad, default 0.35)
  upright_timeout_s: 600.0      # [s] per attempt, from the entry or the last step out of contact
  upright_airborne_max_s: 3600.0 # [s] an attempt also ends after this long out of contact
  upright_max_attempts: 3
  science_dwell_s: 600.0        # [s] (the scenario's params.dwell_s)
  propellant_reserve_kg: 5.0e-4 # [kg] no new hop below this
  liftoff_burn_s: 0.0           # [s] 0: the executive sizes its own lift-off (hopexec/popup_apex_s)
  quiet_after_touchdown: 0      # the executive gates the chip itself (attitude_gate xy_quiet)
  coast_hold_launch: 0
# the executive's own (amigo_hopexec_params; the scenario's params of the same names)
hopexec:
  dt_s: 0.5                     # [s] step period (sim time) = control = valve period
  max_hop_m: 80.0               # [m] legs longer than this are split into equal hops
  cone_rad: 0.7                 # [rad] max angle of the burn from the launch normal
  escape_fraction: 0.7          # [-] burn-end speed limit as a fraction of the local escape speed
  tof_factor: 2.0               # [-] nominal coast f sqrt(2 D / g)
  popup_apex_s: 300.0           # [s] the lift-off's apex this long after its start
  site_tolerance_m: 5.0         # [m] a site is reached when the robot rests within this
  max_correction_hops: 2        # [-] correction hops per site before moving on
  upright_mode: 0               # 0 = pop-up (lift-off + braked fall), 1 = eq 47 in contact (upright.h)
  gravity_refresh_m: 0.5        # [m] re-anchoring distance of the executive's linearised field
  hover_height_m: 10.0          # [m] stage-0 braking ends this high above the rest height
  replan_near_s: 30.0           # [s] ORIENT re-plan period once the attitude is near the launch attitude
  aim_at_hover: 0               # 1 = the arc aims at the hover point over the site, 0 = at the rest point
  # up-righting pop-up (upright_mode 0): lift-off along the tipped +z, a pulsed burn cancelling the
  # horizontal velocity it left, then the hop's landing (hopexec.h)
  upright_flight_s: 350.0       # [s] the lift-off is sized for this ballistic flight
  upright_liftoff_max_s: 250.0  # [s] longest up-righting lift-off
  upright_cancel_rad: 0.8726646259971648 # [rad] cancel attitude: local vertical tilted 50 deg against v_h
  upright_align_rad: 0.1        # [rad] the cancel burn fires below this attitude error
  upright_cancel_mps: 1.0e-3    # [m/s] the cancel burn ends below this horizontal speed
  upright_cancel_reaims: 0      # [-] new cancel attitudes against the residual
  touchdown_attitude_off: 1     # 1 = no attitude control (chip and wheel) after a landing's first touchdown
# eq 47 up-righting controller (amigo_upright_params, upright.h defaults; used with upright_mode 1). The
# torque levels and the force of a nozzle come from ~actuators, the period from hopexec/dt_s.
upright:
  k1: 0.02                      # [1/s]
  tau: 1.0e-2                   # [N m s]
  sigma: 1.5e-7                 # [N m]
  beta: 1.5                     # [-]
  p: 1.0e-6                     # [-]
  k2_0: 1.0e-2
  k3_0: 1.0e-6
  k2_max: 2.0e-2
  k3_max: 5.0e-6
  x_ref_m: 0.0                  # [m]
  y_c1_ref_m: 0.0               # [m]
  tol_theta_rad: 0.02           # [rad]
  tol_rate_radps: 2.0e-4        # [rad/s]
  lift_tilt_rad: 0.35           # [rad]
  v_lift_mps: 1.5e-3            # [m/s]
  v_descent_max_mps: 7.0e-4     # [m/s]
  air_height_m: 1.0e-3          # [m]
  lean_gain_radpmps: 30.0       # [rad/(m/s)]
  lean_max_rad: 0.3             # [rad]
# [s] odometry / contact older than this (sim time): no step, no commands (the bridge's watchdog acts)
odom_timeout_s: 2.0
# [s] wall time the node waits for an executive step before it holds the last command and publishes the
# step's result at the next grid step (steps that plan take tens of ms: docs/ros_api.md)
step_wait_wall_s: 0.02
