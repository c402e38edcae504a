# Dynamics (world simulator) node parameters (src/amigo_dynamics/src/ros/dynamics_node.cpp), SI.
# Mass properties and geometry are NOT here: they come from each robot's URDF (robot_description)
# through amigo_urdf. The asteroid (mesh, GM, spin period) comes from the bodies.h table by name (the
# `body` argument of launch/world.launch). Actuator limits: config/actuators.yaml (loaded in ~actuators,
# the same file as the actuator bridge). Regolith: config/contact.yaml (~contact). Initial states:
# config/initial_states.yaml (~initial).

# [s] node step: the terrain patch, the gravity cache re-anchor, the sleep test and the touchdown count
# run once per step (commands change only between wall ticks, i.e. every clock_period_s)
dt_s: 0.25
# [-] simulated seconds per wall second (/clock runs this much faster than real time; the achieved
# factor is reported in /diagnostics as achieved_real_time_factor)
real_time_factor: 20.0
# [s] sim time between /clock messages (a multiple of dt_s): one wall tick every clock_period_s /
# real_time_factor runs clock_period_s / dt_s steps, then publishes /clock once. Every node of the graph
# receives /clock (~6 per robot), so this sets the graph's message load: 0.5 s = the control period of
# config/asmc.yaml, actuators.yaml, sequencer.yaml (each control timer fires once per /clock message).
# The node lowers it to the smallest control period it finds on the parameter server
# (<robot>/attitude_controller/dt_s, actuator_bridge/valve_period_s, sequencer/hopexec/dt_s).
clock_period_s: 0.5
# [s] sim-time period of odom / TF / wheel, nozzle and contact state (= clock_period_s: each /clock
# message follows a fresh state; touchdowns between publications are counted at every step)
publish_period_s: 0.5
# [s] sim-time period of joint_states (the wheel angle: visualisation only). Debian's robot_state_publisher
# 1.15.2 makes two parameter-server calls (searchParam tf_prefix, hasParam) for every joint_states
# message it turns into TF: at 0.25 s and 200x that kept rosmaster at ~25 % of a core with 4 robots.
joint_state_period_s: 5.0
# [s] commands (nozzle_cmd, wheel_cmd) older than this (sim time) are replaced by zero thrust and zero
# wheel torque (>= the actuator bridge's watchdog_timeout_s)
cmd_timeout_s: 2.0
integrator:
  # [s] RK4 step while a terrain patch is in reach (the paper's method). The contact penalty (4 corners x
  # 200 N/m on 1.07 kg: ~27 rad/s, damping ~32 1/s) needs h * lambda well inside RK4's stability region
  # (|h lambda| < 2.8) and accurate: 0.01 s gives h lambda ~ 0.4.
  h_s: 0.01
  # [s] RK4 step when no contact is possible over the node step (terrain patch: none in reach): gravity,
  # thrust and the gyrostat only; body rates <= 0.5 rad/s give omega h <= 0.05 (local error ~ 3e-9 rad).
  h_free_s: 0.1
# a robot at rest in contact (relative speed and body rate below these) with no thrust and no wheel
# torque is not integrated until a command acts on it (the batch runner's sleeping, mission.c); 0 = never
sleep:
  speed_mps: 1.0e-4   # [m/s]
  rate_radps: 1.0e-4  # [rad/s]
gravity:
  # [m] re-centre distance of the second-order Taylor gravity cache (core field_cache.h): one exact
  # polyhedron evaluation per robot per re-centre instead of four per RK4 substep
  recenter_m: 0.05
  # add the gravity-gradient torque from the field's H (robot.h)
  gradient_torque: true
terrain:
  # contact queries run on a local BVH of the faces near each robot (terrain_patch.h; the same contact as
  # on the full mesh by construction, tested). Each step the node bounds the CoM travel, dt (|v| + a_max dt)
  # + 1 cm: no terrain (and RK4 at h_free_s) when the CoM is farther than the contact reach + that travel
  # from the surface; the patch when the travel is <= margin_m, the full mesh beyond. [m] margin_m (0.25 m
  # covers ~1 m/s at dt_s 0.25), [m] CoM travel that rebuilds the patch, [-] capacity (Itokawa: < 50 faces)
  margin_m: 0.25
  rebuild_m: 0.5
  max_faces: 4096
