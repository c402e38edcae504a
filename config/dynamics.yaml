# Dynamics (world simulator) node parameters (src/amigo_dynamics/src/ros/dynamics_node.cpp), SI.
# Mass properties are NOT here: the node takes them from each robot's URDF (robot_description) through
# amigo_urdf. Initial states: config/initial_states.yaml.

# [s] integration / publication step of the simulation (RK4 step of the attitude until robot.h lands)
dt_s: 0.05
# [-] simulated seconds per wall second (/clock runs this much faster than real time)
real_time_factor: 20.0
# [s] sim-time period of odom / TF / wheel, nozzle and contact state
publish_period_s: 0.1
# [s] commands (wrench_cmd, wheel_cmd, nozzle_cmd) older than this (sim time) are replaced by zero
# thrust and zero wheel torque (>= the actuator bridge's watchdog_timeout_s, config/actuators.yaml)
cmd_timeout_s: 2.0
# asteroid name (bodies.h) and its spin period [s]: Itokawa 12.132 h (Kaasalainen et al. 2007), the
# spin about +z of asteroid_fixed. Kept explicit until the node takes it from the bodies.h table.
body: itokawa
spin_period_s: 43675.2
# Input validation: commands beyond the hardware's ceiling are rejected (counted in /diagnostics, never
# integrated). Ceilings derived from config/actuators.yaml with a 1 % margin for round-off:
limits:
  max_force_n: 2.424e-4          # 8 nozzles x 30 uN x 1.01 (all fire in a hop burn)
  max_torque_nm: 2.15e-6          # |(1.5e-6, 1.5e-6, 0)| x 1.01: both pairs of an axis direction on x and y
  max_wheel_torque_nm: 1.01e-4    # wheel_max_torque_nm x 1.01
