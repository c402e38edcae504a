# Dynamics (world simulator) node parameters (src/amigo_dynamics/src/ros/dynamics_node.cpp), SI.
# Mass properties and geometry are NOT here: they come from each robot's URDF (robot_description)
# through amigo_urdf. The asteroid (mesh, GM, spin period) comes from the bodies.h table by name (the
# `body` argument of launch/world.launch). Actuator limits: config/actuators.yaml (loaded in ~actuators,
# the same file as the actuator bridge). Regolith: config/contact.yaml (~contact). Initial states:
# config/initial_states.yaml (~initial).

# [s] node step: inputs are held over it
dt_s: 0.05
# [-] simulated seconds per wall second (/clock runs this much faster than real time; the achieved
# factor is reported in /diagnostics as achieved_real_time_factor)
real_time_factor: 20.0
# [Hz] wall-clock rate of the node's timer: each tick runs round(real_time_factor / (wall_tick_hz dt_s))
# steps (at least 1) and publishes /clock once (every node receives /clock: 1 kHz x 30 nodes is a load)
wall_tick_hz: 200.0
# [s] sim-time period of odom / TF / wheel, nozzle and contact state (half the control period of
# config/asmc.yaml dt_s: every control step sees fresh odometry)
publish_period_s: 0.25
# [s] commands (nozzle_cmd, wheel_cmd) older than this (sim time) are replaced by zero thrust and zero
# wheel torque (>= the actuator bridge's watchdog_timeout_s)
cmd_timeout_s: 2.0
integrator:
  # [s] RK4 step (the paper's method). The contact penalty (4 corners x 200 N/m on 1.07 kg: ~27 rad/s,
  # damping ~32 1/s) needs h * lambda well inside RK4's stability region (|h lambda| < 2.8) and accurate:
  # 0.01 s gives h lambda ~ 0.4.
  h_s: 0.01
gravity:
  # [m] re-centre distance of the second-order Taylor gravity cache (src/ros/gravity_cache.h): one exact
  # polyhedron evaluation per robot per re-centre instead of four per RK4 substep
  recenter_m: 0.05
  # add the gravity-gradient torque from the field's H (robot.h)
  gradient_torque: true
terrain:
  # contact queries run on a local BVH of the faces near each robot (src/ros/terrain_patch.h; the same
  # contact as on the full mesh by construction, tested): [m] how far the CoM may approach the surface in
  # one node step (>> v dt; 0.25 m covers 5 m/s at dt_s 0.05), and [m] CoM travel that rebuilds the patch
  margin_m: 0.25
  rebuild_m: 0.5
