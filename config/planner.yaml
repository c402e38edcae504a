# Hop planner node constraints (~planner/, amigo_gnc planner.h amigo_planner_params), SI. The robot's
# mass comes from its URDF, thrust (8 nozzles), Isp and propellant from config/actuators.yaml (~actuators),
# the asteroid (mesh, GM, spin period) from bodies.h by name. Values = amigo_planner_params_default()
# (src/amigo_gnc/src/core/planner.c documents them); numerics (land_tol_m, terrain_sample_s, rtol, atol)
# may be overridden here, otherwise the core's defaults apply.
burn_max_s: 3600.0            # [s] longest burn allowed
cone_half_angle_rad: 1.0471975511965976   # [rad] burn direction within 60 deg of the launch normal
escape_speed_frac: 0.9        # [-] inertial speed <= 0.9 sqrt(2U) after the burn (escape guard)
terrain_clearance_m: 0.05     # [m] minimum altitude along the path away from the ends
terrain_end_m: 2.0            # [m] samples this close to launch or landing are exempt from the terrain test
max_hop_m: 150.0              # [m] longest single hop (chord); longer segments are split
mass_flow: 1                  # [-] 1: mass decreases during the burn (rocket equation)
jacobi_guard: 0               # [-] 1: also apply the Jacobi escape test
