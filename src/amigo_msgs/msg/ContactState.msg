# Contact of one robot with the asteroid surface, as the dynamics node's regolith contact model sees it.
std_msgs/Header header            # stamp: sim time; frame_id: asteroid_fixed
bool in_contact                   # true while any contact point penetrates the surface
uint32 n_points                   # [-] contact points active now (cube corners, sphere)
geometry_msgs/Vector3 force_A_n   # [N] total contact force on the robot (normal + friction), asteroid_fixed
geometry_msgs/Vector3 torque_B_nm # [N m] total contact torque about the robot's CoM, <robot>/base_link axes
float64 max_penetration_m         # [m] deepest penetration now (0 when not in contact)
float64 altitude_m                # [m] signed distance of the robot's lowest point above the surface (< 0: penetrating)
bool sticking                     # true while static friction holds every contact point (stick model)
uint32 touchdowns                 # [-] contact onsets (bounces included) since start
geometry_msgs/Point[] points_A_m  # [m] active contact points, asteroid_fixed
