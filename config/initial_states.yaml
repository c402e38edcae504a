# Initial states of the simulated robots (dynamics node, private namespace ~initial/<robot>/), SI.
# Frames: position and velocity of the robot's CoM in asteroid_fixed (velocity relative to the rotating
# frame); q_AB maps base_link into asteroid_fixed, scalar last; omega_BA_B is the body rate relative to
# asteroid_fixed in base_link axes; wheel speed relative to the body.
# Positions: robots 5 m apart in x near Itokawa's north pole region (z = 110 m: the shape's semi-axis
# along the pole is ~105 m). Until the contact model is wired in (robot.h) the node holds the CoM here.
initial:
  amigo_1: {position_m: [0.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_2: {position_m: [5.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_3: {position_m: [10.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_4: {position_m: [15.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_5: {position_m: [-5.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_6: {position_m: [-10.0, 0.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_7: {position_m: [0.0, 5.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
  amigo_8: {position_m: [0.0, -5.0, 110.0], velocity_mps: [0, 0, 0], q_AB: [0, 0, 0, 1], omega_BA_B_radps: [0, 0, 0], wheel_speed_radps: 0.0}
