# State of the 8 cold-gas nozzles of the MEMS thruster chip (thrust along <robot>/base_link +z).
# Nozzle order (index 0..7): +x inner, +x outer, -x inner, -x outer, +y inner, +y outer, -y inner, -y outer,
# named after the sign of the body torque they produce; positions in urdf/amigo.urdf (nozzle_<i> frames).
std_msgs/Header header          # stamp: sim time of the command; frame_id: <robot>/base_link
bool[8] valve_open               # [-] valve state now
float64[8] on_time_s             # [s] commanded on-time within the current valve period
float64 valve_period_s           # [s] valve update period (1 / valve update rate)
float64[8] thrust_n              # [N] thrust each nozzle delivers now (0 when closed), along base_link +z
float64 propellant_kg            # [kg] propellant left in the tank
float64 propellant_used_kg       # [kg] propellant used since start
bool hop_burn                    # true while all nozzles fire for a hop burn
