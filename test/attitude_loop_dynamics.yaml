# Dynamics node overrides of the closed-loop rostest: a coarser step and publication period so that
# 100x real time stays light on a 2-core machine (RK4 on the attitude at 0.1 s is far below its
# stability/accuracy limits for rates ~1e-3 rad/s).
dt_s: 0.1
publish_period_s: 0.5
