# Dynamics node overrides of the closed-loop rostest: a coarser node step, RK4 step and publication
# period so that 100x real time stays light on a 2-core machine. Free flight (no contact): RK4 at 0.05 s
# on body rates ~1e-3 rad/s is far inside its accuracy limits.
dt_s: 0.1
publish_period_s: 0.5
integrator:
  h_s: 0.05
