# Mothership tracker node (src/ros/mothership_tracker_node.cpp), SI. Assumed values (the paper gives no
# tracking sensor): a bearing + range sensor on a mothership station-keeping 2 km over the equator.
period_s: 10.0                       # [s] measurement epoch
station_m: [2000.0, 0.0, 0.0]        # [m] station point
station_frame: inertial              # inertial | fixed (asteroid_inertial / asteroid_fixed)
# [m] sphere centre from the robot CoM, base_link axes: from urdf/amigo.urdf through urdfdom, i.e.
# amigo_urdf_model's r_sphere_B_m - r_CM_B_m (= robot params contact_shape.r_sphere_B_m): the sphere_link
# centre 0.55 m above the cube centre minus the CoM 0.0376291 m above it. Regenerate when the URDF
# changes (test_urdf_model.c checks robot.c's copy of the same number against the URDF).
inflatable_offset_B_m: [0.0, 0.0, 0.51237094829]
sigma_angle_rad: 1.0e-4              # [rad] azimuth and elevation noise 1-sigma
sigma_range_m: 0.5                   # [m] range noise 1-sigma
fov_half_angle_rad: 0.5236           # [rad] field-of-view half cone about the boresight (to the asteroid CoM)
min_range_m: 10.0                    # [m]
max_range_m: 20000.0                 # [m]
los_margin_m: 0.5                    # [m] the line of sight stops this short of the sphere centre (its radius)
q_accel_m2s3: 1.0e-5                 # [m^2/s^3] EKF white-acceleration PSD (hops included)
reacquire_gap_s: 600.0               # [s] restart a track after this long unseen
