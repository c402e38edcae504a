# A route of one or more hops for one robot.
std_msgs/Header header           # frame_id: asteroid_fixed
string robot                     # robot name (TF prefix), e.g. amigo_1
HopLeg[] legs                    # legs in order
float64 total_dv_mps             # [m/s] sum of leg delta-v
float64 total_propellant_kg      # [kg] sum of leg propellant
float64 plan_wall_s              # [s] wall time the planner took
