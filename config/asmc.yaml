# ASMC attitude controller gains (paper eqs 8-15), SI units. Same values as amigo_asmc_params_default()
# (src/amigo_gnc/src/core/asmc.c); the attitude tool reads this file with --gains, the attitude controller
# node loads it into its private namespace. The paper gives no gains: these were tuned in the free-flight
# simulation (amigo_attitude) at 30 uN per nozzle, arms 15/35 mm (torque levels 4.5e-7, 1.05e-6, 1.5e-6
# N m), robot inertia Jxx = Jyy = 0.02680, Jzz = 0.01091 kg m^2 (the hand model without cameras,
# amigo_attsim_robot_inertia() in src/amigo_gnc/src/core/attsim.c; the URDF robot, urdf/amigo.urdf, has
# Jxx = Jyy = 0.0374, Jzz = 0.01086 kg m^2 and is what the programs fly: src/amigo_gnc/CONTROL.md).
#
# Physics that sets them: the chip's largest torque gives a = u_max / Jxx = 5.6e-5 rad/s^2 on x and y
# (nulling 0.075 rad/s takes ~1340 s), the wheel (1e-4 N m) ~9e-3 rad/s^2 on z.

# [1/s] sliding surface S = w + k1 qv (eq 10). On S = 0 the error decays like exp(-k1 t / 2); the
# surface is only followable while its deceleration demand (k1/2)^2 |theta| stays below a, i.e.
# k1 <~ 2 sqrt(a / |theta|) = 0.015-0.03 for |theta| <= 0.25-1 rad. A sweep over 0.008-0.05 gave the
# shortest settle times of Figures 11/12 at 0.02 (1428 s / 807 s; 0.008: 2201 s / 1475 s).
k1: 0.02
# [rad/s] cap of the surface's rate demand k1 ||qv|| (project extension, 0 = the paper's eq 10 exactly).
# Without it a residual spin slower than k1 makes S change sign every half turn; with one nozzle stuck
# closed the two directions are unequal and the robot can lock into a steady spin (seen with nozzle 3
# stuck on Figure 11 at k1 = 0.02). Capping the demand at 0.01 rad/s gives rate nulling priority; it only
# acts while ||qv|| > 0.5.
omega_slew_max: 0.01
# [N m s] linear reaching gain per body axis (eq 9). x, y: tau |S| + sigma must stay below u_min inside
# a dead band |S| < (u_min - sigma - u_a) / tau = 1.5e-5 rad/s (no firing at rest), and reach u_max for
# |S| >~ 1.4e-4 rad/s (bang-bang outside). z (wheel, continuous): tau_z dt / Jzz = 0.09 << 1 keeps the
# sampled loop stable at dt = 0.5 s.
tau: [1.0e-2, 1.0e-2, 2.0e-3]
# [N m] switching gain (eq 9): a third of u_min on x, y so that sigma + max|u_a| < u_min (dead band);
# small on z (the wheel chatters by sigma_z dt / Jzz = 1e-6 rad/s per step).
sigma: [1.5e-7, 1.5e-7, 2.0e-8]
# [-] adaptation (eqs 12, 14), > 1.
beta: 1.5
# [-] adaptation rate of k3 (eq 15): k3 goes from k3_0 to k3_max after ~130 s of ||S|| ~ 0.03 rad/s.
p: 1.0e-6
# [-] initial gains (eqs 14-15): u_a = beta k2 k3 ||xi|| starts at 1.5e-8 N m (3 % of u_min).
k2_0: 1.0e-2
k3_0: 1.0e-6
# [-] clamps (eq 14 grows like k2^3 and escapes in finite time): max |u_a| = 1.5 x 0.02 x 5e-6 = 1.5e-7 N m
# (x ||xi|| ~ 1), a third of u_min, so the adaptive term adds switching effort against unknown torques
# but never destroys the dead band around the target.
k2_max: 2.0e-2
k3_max: 5.0e-6
# [rad/s] no adaptation while ||S|| <= this (dead-zone modification; ~ the settle rate band 2e-4).
adapt_deadzone: 2.0e-4
# [N m] wheel torque limit used by the controller's z saturation (= config/actuators.yaml wheel_max_torque_nm).
u_max_z: 1.0e-4
# [s] control period (Euler step of eqs 14-15) = the valve period of config/actuators.yaml.
dt_s: 0.5
