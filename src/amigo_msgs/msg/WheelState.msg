# Reaction wheel about <robot>/base_link +z.
std_msgs/Header header          # frame_id: <robot>/base_link
float64 speed_radps              # [rad/s] wheel speed relative to the body, about base_link +z
float64 speed_cmd_radps          # [rad/s] commanded wheel speed
float64 torque_nm                # [N m] torque the motor applies to the wheel (the body feels -torque_nm), about +z
float64 momentum_nms             # [N m s] wheel angular momentum about +z (J_w (omega_z + speed))
bool saturated                   # true when a speed (5000 rpm) or torque limit clipped the command
