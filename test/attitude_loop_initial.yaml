# Initial state of the closed-loop attitude rostest (test/attitude_loop.test): amigo_1 in free space
# 2 km above Itokawa's pole (gravity ~6e-7 m/s^2: it falls < 0.2 m during the test, no contact), tilted
# by ~0.12 rad from the target (identity in asteroid_fixed) and tumbling slowly (rates relative to
# asteroid_fixed, base_link axes). The node normalises q_AB.
initial:
  amigo_1:
    position_m: [0.0, 0.0, 2000.0]
    velocity_mps: [0.0, 0.0, 0.0]
    q_AB: [0.05, -0.03, 0.02, 0.998]
    omega_BA_B_radps: [0.001, -0.001, 0.002]
    wheel_speed_radps: 0.0
