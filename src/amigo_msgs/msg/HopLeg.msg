# One leg of a hop plan, all in asteroid_fixed (shape-model frame, metres), rotating with the body.
geometry_msgs/Point launch_m             # [m] launch point on the surface
geometry_msgs/Point target_m             # [m] target point on the surface
geometry_msgs/Vector3 burn_dir           # [-] unit burn direction (thrust), asteroid_fixed
float64 burn_s                           # [s] burn duration (all 8 nozzles)
geometry_msgs/Point burn_end_position_m  # [m] position at burn end
geometry_msgs/Vector3 burn_end_velocity_mps # [m/s] velocity at burn end, relative to asteroid_fixed
float64 tof_s                            # [s] ballistic time of flight from burn end to landing
geometry_msgs/Point landing_m            # [m] predicted landing (first surface crossing)
float64 landing_error_m                  # [m] |landing - target|
float64 dv_mps                           # [m/s] delta-v of the burn
float64 propellant_kg                    # [kg] propellant of the burn
