# Choices of the ROS graph when it flies a scenario (read by launch/scenario_launch.py, which writes them
# into each robot's node parameters), SI.
# [rad] burn direction within this of the launch normal (the hop planner's cone, config/planner.yaml has
# the core's 60 deg). The graph's robot starts each hop at rest on its cube, lifts off and turns in the
# free flight to the burn direction (config/sequencer.yaml liftoff_burn_s); the chip's torque nozzles push
# along body +z while turning, so every radian turned before the burn and back to the site frame after it
# adds velocity error. A narrower cone (steeper, longer hops) keeps both turns short.
planner_cone_half_angle_rad: 0.2
# [m] the robots start at rest this far above the surface (lowest cube corner), upright (5 mm: the batch
# runner's start, amigo_swarm mission.c)
start_clearance_m: 0.005
