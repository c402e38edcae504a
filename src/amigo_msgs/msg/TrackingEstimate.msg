# Mothership EKF estimate of one robot's inflatable centre, asteroid_fixed.
std_msgs/Header header           # frame_id: asteroid_fixed; stamp: time of the estimate
string robot                     # robot name
geometry_msgs/Point position_m          # [m] estimated position, asteroid_fixed
geometry_msgs/Vector3 velocity_mps      # [m/s] estimated velocity relative to asteroid_fixed
float64[36] covariance           # [m^2, m^2/s, m^2/s^2] row-major 6x6 covariance of (position, velocity)
bool visible                     # line of sight clear and in view at the last measurement
float64 last_measurement_s       # [s] sim time of the last accepted measurement
uint32 measurements              # [-] measurements accepted so far
