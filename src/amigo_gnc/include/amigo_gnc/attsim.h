/**
 * @file attsim.h
 * @brief Free-flight attitude simulation of one AMIGO robot: gyrostat dynamics (rigidbody.h,
 *        paper eqs 3-6 with the wheel), the ASMC (asmc.h, eqs 8-15) and the actuator bridge
 *        (actuators.h) in closed loop, plus the bang-bang lower bound on the settle time.
 *
 * Loop, per control period dt (= asmc.dt_s = act.valve_period_s, validated):
 *   at t_k the controller reads the TRUE state (the paper: "attitude and rate are known"), the
 *   bridge turns its saturated torque into valve and wheel commands (stamped t_k, so its watchdog
 *   never trips), and the dynamics are integrated over [t_k, t_k + dt] with the period-average
 *   thruster torque and the wheel motor torque held (zero-order hold), plus the optional disturbance
 *   torque evaluated at every RK4 stage. Integration: classical fixed-step RK4 (the paper's method),
 *   ceil(dt / h_s) sub-steps per period, quaternion renormalised after every sub-step.
 *   Translation is not simulated (the thrusters' +z force is reported by the bridge only).
 *
 * Reference frame R: inertial here (free flight over a slowly spinning asteroid for a few thousand
 * seconds; omega_BR_B = omega_BN_B). The target q_RT is the landing site's surface frame.
 *
 * Settled (issue 6): ||q_v|| <= tol_qv and ||omega|| <= tol_omega_radps at every RK4 sub-step from
 * the settle time to t_end (q_v of the shortest-path error q_TB). settle_s is the first sub-step
 * time after the last violation; not settled when the last sub-step violates.
 *
 * Overshoot (documented definition): the largest error angle 2 atan2(||q_v||, q_w) reached after the
 * robot first enters the approach box (||q_v|| <= tol_qv and ||omega|| <= 10 tol_omega_radps), so
 * that a tumble passing through the target at speed does not count. 0 when never entered.
 */
#ifndef AMIGO_GNC_ATTSIM_H
#define AMIGO_GNC_ATTSIM_H

#include "amigo_dynamics/rigidbody.h"
#include "amigo_dynamics/status.h"
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/asmc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Simulation parameters. Validate with amigo_attsim_params_validate(). */
typedef struct amigo_attsim_params {
    amigo_gyrostat_params body;     /**< TRUE plant mass properties (may differ from any model: +-20 % tests) */
    amigo_asmc_params asmc;         /**< controller */
    amigo_actuators_params act;     /**< actuators (valve_period_s must equal asmc.dt_s) */
    double q_RT[4];                 /**< [-] target attitude (site frame), unit within 1e-6 */
    double h_s;                     /**< [s] RK4 step, 0 < h_s <= asmc.dt_s */
    double t_end_s;                 /**< [s] duration, > 0 */
    double tol_qv;                  /**< [-] settle band on ||q_v||, > 0 (issue 6: 0.01) */
    double tol_omega_radps;         /**< [rad/s] settle band on ||omega||, > 0 (issue 6: 2e-4) */
    double L_const_B_nm[3];         /**< [N m] constant disturbance torque, body axes (0 by default) */
    unsigned stuck_closed_mask;     /**< [-] nozzles stuck closed (bit i = nozzle i), 0 by default */
    double wheel_speed0_radps;      /**< [rad/s] initial wheel speed, |.| <= wheel limit */
} amigo_attsim_params;

/**
 * Disturbance torque hook (SRP, gravity gradient, ...). Called at every RK4 stage.
 * @param t_s time [s]; @param q_RB attitude; @param omega_BR_B rate [rad/s]; @param L_B_nm out [N m] body axes
 * @return 0 ok, non-zero aborts the run (AMIGO_ERR_INTEGRATOR)
 */
typedef int (*amigo_attsim_disturbance_fn)(double t_s, const double q_RB[4], const double omega_BR_B[3],
                                           double L_B_nm[3], void *user);

/** One time-history sample (at each control step t_k, with the commands held over [t_k, t_k + dt)). */
typedef struct amigo_attsim_sample {
    double t_s;                     /**< [s] */
    double q_RB[4];                 /**< [-] attitude */
    double omega_BR_B[3];           /**< [rad/s] body rate */
    double u_B_nm[3];               /**< [N m] controller's saturated torque (x, y chip levels, z wheel) */
    double torque_thr_B_nm[3];      /**< [N m] torque the thrusters actually applied (faults, latches) */
    double wheel_torque_nm;         /**< [N m] wheel motor torque (body feels -this about the wheel axis) */
    double wheel_speed_radps;       /**< [rad/s] wheel speed relative to the body */
    double propellant_used_kg;      /**< [kg] cumulative */
    double qv_norm;                 /**< [-] ||q_v|| of the error */
    double k2, k3;                  /**< [-] adaptive gains */
    int level_xy[2];                /**< [-] signed chip levels commanded */
} amigo_attsim_sample;

/** Sample callback; return non-zero to stop the run early (result reflects the time reached). */
typedef int (*amigo_attsim_sample_fn)(const amigo_attsim_sample *s, void *user);

/** Run summary. */
typedef struct amigo_attsim_result {
    int settled;                    /**< [-] 1 when settled by t_end */
    double settle_s;                /**< [s] settle time (NaN when not settled) */
    double overshoot_rad;           /**< [rad] see the file comment */
    double propellant_kg;           /**< [kg] propellant used */
    double t_end_s;                 /**< [s] time reached */
    double q_RB[4];                 /**< [-] final attitude */
    double omega_BR_B[3];           /**< [rad/s] final rate */
    double wheel_speed_radps;       /**< [rad/s] final wheel speed */
    double max_wheel_speed_radps;   /**< [rad/s] max |wheel speed| over the run (sub-steps) */
    double max_wheel_torque_nm;     /**< [N m] max |wheel motor torque| */
    long n_control_steps;           /**< [-] */
    long n_offlevel_xy;             /**< [-] x/y torques applied that are not 0 or a chip level (must be 0) */
    long n_saturated;               /**< [-] controller steps whose command was saturated */
} amigo_attsim_result;

/**
 * Defaults: the hand-model AMIGO robot of amigo_attsim_robot_inertia() (no cameras; programs take the
 * URDF's mass properties instead, see amigo_attitude), the ASMC
 * and actuator defaults, identity target, h = 0.25 s, t_end = 6000 s, bands 0.01 / 2e-4 rad/s.
 */
amigo_attsim_params amigo_attsim_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (sub-params invalid, dt mismatch, bounds above) */
amigo_status amigo_attsim_params_validate(const amigo_attsim_params *p);

/**
 * Default robot inertia about its CoM: a 1.0 kg, 10 cm uniform cube (wheel included) with a 1 m
 * diameter Mylar thin spherical shell (1.27e-5 m x 1390 kg/m^3 -> 0.05547 kg) resting on the cube's
 * top face (sphere centre 0.55 m above the cube centre). Body z = cube axis toward the sphere.
 * Results: m = 1.055459 kg, CoM 0.028899 m above the cube centre,
 * Jxx = Jyy = 0.026804 kg m^2, Jzz = 0.010910 kg m^2, products 0. This hand model omits the cameras and
 * the chip / wheel split of urdf/amigo.urdf (m = 1.06546 kg, Jxx = 0.037385 kg m^2), which is the
 * robot the programs fly (urdf_model.h).
 * @param J_B_kgm2 out [kg m^2] row-major; @param mass_kg out (may be NULL); @param com_above_cube_m out (may be NULL)
 */
void amigo_attsim_robot_inertia(double J_B_kgm2[9], double *mass_kg, double *com_above_cube_m);

/**
 * Run the closed loop from an initial state.
 * @param p        parameters (validated inside)
 * @param q0_RB    [-] initial attitude (normalised inside; norm must be within [0.5, 2])
 * @param omega0_BR_B [rad/s] initial rate
 * @param dist     disturbance hook or NULL; @param dist_user its user pointer
 * @param cb       sample callback or NULL; @param cb_user its user pointer
 * @param res      out: summary
 * @return AMIGO_OK; AMIGO_ERR_NULL; AMIGO_ERR_NONFINITE (initial state); AMIGO_ERR_RANGE (quaternion
 *         norm, wheel speed above its limit); AMIGO_ERR_PARAM; AMIGO_ERR_INTEGRATOR (the disturbance hook
 *         failed or the state became non-finite). On failure @p res is untouched.
 */
amigo_status amigo_attsim_run(const amigo_attsim_params *p, const double q0_RB[4], const double omega0_BR_B[3],
                              amigo_attsim_disturbance_fn dist, void *dist_user, amigo_attsim_sample_fn cb,
                              void *cb_user, amigo_attsim_result *res);

/**
 * Time-optimal rest-to-origin time of the double integrator x'' = u, |u| <= a, from (x0, v0)
 * (bang-bang with one switch on the curve x = -v|v| / (2a)).
 * @return the time [s]; NaN when a <= 0 or an input is non-finite
 */
double amigo_attsim_double_integrator_time(double x0, double v0, double a);

/**
 * Bang-bang lower bound on the settle time (documented reference, not a proof for the coupled 3D
 * problem: the gyroscopic coupling and the per-axis split of the rotation vector can let a run beat it,
 * e.g. Figure 11 with -20 % inertia settles at 0.97 of it): per body axis i, a decoupled double integrator with the largest torque the actuators
 * allow, a_i = u_max_i / J_ii (x, y: the chip's u_max; z: the wheel torque limit), starting from the
 * error rotation vector component theta_i = phi e_i (phi = 2 atan2(||q_v||, q_w), e = q_v/||q_v||)
 * and rate omega_i; the time-optimal time to (0, 0), minimised over the equivalent targets
 * theta_i - 2 pi k for the integers k around the angle where a full-authority stop would end (a
 * spinning axis finishes its turns instead of reversing). This includes
 * the time to null the initial rate (w_i / a_i) and the rest-to-rest slew. The bound is the largest axis time.
 * @param J_B_kgm2 [kg m^2] plant inertia (diagonal used); @param u_max_B_nm [N m] per-axis torque limits
 * @param q_RB, omega_BR_B initial state; @param q_RT target
 * @param t_axis_s out (may be NULL): the three axis times; @param t_bound_s out: their maximum
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM (J_ii or u_max_i <= 0)
 */
amigo_status amigo_attsim_bangbang_bound(const double J_B_kgm2[9], const double u_max_B_nm[3], const double q_RB[4],
                                         const double omega_BR_B[3], const double q_RT[4], double t_axis_s[3],
                                         double *t_bound_s);

/** Environment of the ready-made disturbance hook amigo_attsim_env_disturbance(). */
typedef struct amigo_attsim_env {
    double gm_m3s2;                 /**< [m^3/s^2] asteroid GM (point mass for the gravity gradient) */
    double r_BA_R_m[3];             /**< [m] robot position relative to the asteroid CoM, R axes (held fixed) */
    double J_B_kgm2[9];             /**< [kg m^2] inertia for the gravity-gradient torque */
    double sun_dir_R[3];            /**< [-] unit vector from the robot toward the Sun, R axes */
    double p_srp_npm2;              /**< [N/m^2] solar pressure at the asteroid (4.56e-6 / d_AU^2) */
    double area_m2;                 /**< [m^2] cross-section (1 m sphere: 0.785) */
    double c_r;                     /**< [-] 1 + albedo (paper eq 17) */
    double r_cp_B_m[3];             /**< [m] centre of pressure (sphere centre) from the CoM, body axes */
} amigo_attsim_env;

/**
 * Disturbance hook: gravity-gradient torque 3 GM / r^3 (r_hat_B x J r_hat_B) plus the SRP torque
 * r_cp_B x F_B, F = -c_r p A sun_dir (pushes away from the Sun); @p user is an amigo_attsim_env.
 * @return 0, or -1 when user or an output is NULL
 */
int amigo_attsim_env_disturbance(double t_s, const double q_RB[4], const double omega_BR_B[3], double L_B_nm[3],
                                 void *user);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_ATTSIM_H */
