# Attitude controller node parameters beyond the ASMC gains (config/asmc.yaml) and the actuator model
# (config/actuators.yaml, loaded into ~actuators for the torque levels), SI.
# [s] odometry older than this (sim time) -> zero torque command (4 control periods)
odom_timeout_s: 2.0
