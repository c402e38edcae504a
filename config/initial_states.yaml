# Initial states of the simulated robots (dynamics node, private namespace ~initial/<robot>/), SI.
# Either
#   surface_site_m: [x, y, z] + clearance_m: the robot starts upright at rest on the surface point nearest
#     to the site (asteroid_fixed, shape-file frame), base_link z along the outward normal (q_AB = q_AS of
#     the local surface frame), its lowest cube corner clearance_m above the surface;
# or
#   position_m, velocity_mps (relative to the rotating frame), q_AB (base_link -> asteroid_fixed, scalar
#   last), omega_BA_B_radps (body rate relative to asteroid_fixed, base_link axes).
# And always wheel_speed_radps (relative to the body).
# Sites: a ring near Itokawa's north pole region (z up to the mesh's extent; projected to the surface).
initial:
  amigo_1: {surface_site_m: [20.0, 0.0, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_2: {surface_site_m: [14.1, 14.1, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_3: {surface_site_m: [0.0, 20.0, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_4: {surface_site_m: [-14.1, 14.1, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_5: {surface_site_m: [-20.0, 0.0, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_6: {surface_site_m: [-14.1, -14.1, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_7: {surface_site_m: [-0.0, -20.0, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
  amigo_8: {surface_site_m: [14.1, -14.1, 200.0], clearance_m: 0.002, wheel_speed_radps: 0.0}
