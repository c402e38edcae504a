# Actuator bridge parameters (amigo_gnc actuators.h), SI. Same values as amigo_actuators_params_default().
# Everything marked ASSUMED is not in the paper (NOTES.md) and is a parameter.

# [N] thrust per nozzle. Paper text: 30 uN (its reference [14] says milli-newton; NOTES.md). Every figure
# the project reports states the level used.
thrust_n: 30.0e-6
# [m] nozzle moment arms (ASSUMED; fit the 10 cm chip). Layout, thrust along base_link +z, torque r x F:
#   0 px_inner (0, +0.015)  1 px_outer (0, +0.035)  -> +x torque
#   2 mx_inner (0, -0.015)  3 mx_outer (0, -0.035)  -> -x torque
#   4 py_inner (-0.015, 0)  5 py_outer (-0.035, 0)  -> +y torque
#   6 my_inner (+0.015, 0)  7 my_outer (+0.035, 0)  -> -y torque
# (same order and positions as urdf/gen_urdf.py and amigo_msgs/NozzleState). Torque levels per axis
# direction (eq 8): inner 4.5e-7, outer 1.05e-6, both 1.5e-6 N m.
r_inner_m: 0.015
r_outer_m: 0.035
# [m] z of the chip plane (the nozzle exits) from the CoM of the URDF robot (urdf/amigo.urdf, = robot.c and
# amigo_actuators_params_default(); no effect on torque, thrust is along z).
chip_z_B_m: -0.0886290517099
# [s] specific impulse (ASSUMED, sublimate cold gas 50-70 s): 5.1e-8 kg/s per open nozzle at 30 uN.
isp_s: 60.0
g0_mps2: 9.80665
# [kg] propellant load (ASSUMED 10 g; Figure 11's detumble uses ~0.22 g, a 300 s hop burn ~0.12 g).
propellant_kg: 0.010
# [s] valve update period: valves are on/off for whole periods (no PWM, the chip's torques stay its
# three levels); = the control period.
valve_period_s: 0.5
# [s] minimum valve on-time (ASSUMED MEMS valve): a valve that opens stays open at least this long.
min_on_time_s: 0.02
# [s] commands older than this switch every valve off and the wheel motor torque to 0 (4 missed periods).
watchdog_timeout_s: 2.0
# Reaction wheel (paper: 2.25e-5 kg m^2, 5000 rpm); torque limit ASSUMED (small COTS wheels 0.1-1 mN m).
wheel_J_kgm2: 2.25e-5
wheel_max_speed_radps: 523.5987755982989
wheel_max_torque_nm: 1.0e-4
# [-] commands up to (1 + this) x the limit are accepted (round-off), larger ones refused and counted.
cmd_tolerance_rel: 1.0e-6
