/**
 * @file upright.h
 * @brief Up-righting controller (paper eqs 47-48, issue 6 item 3): a robot at rest tipped over fires
 *        the thruster chip to slide, lift and rotate back to theta = pi/2 in the planar model.
 *
 * Planar coordinates (paper eqs 32-43): g = (x, y, theta), theta = pi/2 upright (body +z up); the
 * chip torque u acts about the plane's normal (positive increases theta); the nozzles that make it
 * also push the robot along body +z, (cos theta, sin theta) in the plane, with n F (n = 1 for the
 * inner or outer level alone, 2 for both).
 *
 * Law. Eq 47 prints S = [x, y_c1, theta - pi/2] and eq 48 xi = [x', y', theta'] for the reused eq 9,
 * but a single torque cannot drive three position errors and eq 9 with a position-only S has no
 * damping. Physically consistent reading (CHOICE, documented):
 *   - the torque channel slides on s = theta' + k1 (theta - theta_ref)  (eq 10's structure on the tilt),
 *     theta_ref = pi/2 + clamp(lean_gain x', +-lean_max_rad): upright, leaning against the horizontal
 *     velocity so that the lift thrust brakes it (a robot that lands sliding trips over its leading
 *     edge when mu > half-width / CoM height = 0.57, seen in the tests)
 *   - u = -tau s - sigma sgn(s) - beta k2 k3 ||xi_a|| sgn(s),  xi_a = [x', y', theta', 1]   (eqs 9, 12, 13)
 *   - eq 47's vector E = [x - x_ref, y_c1 - y_c1_ref, theta - pi/2] measures how far the robot is from
 *     the upright rest pose and drives the adaptation (eqs 14-15 with ||S|| -> ||E||, ||xi|| -> ||xi_a||),
 *     so effort grows while the robot has slid away or its corner is off the ground;
 *   - u is saturated to the chip's levels (eq 8, sign kept): only torques the chip can make.
 *   - done (thrusters off) when |theta - pi/2| <= tol_theta_rad, |theta'| <= tol_rate_radps and the
 *     lean is inside tol_theta_rad; the cube then rests on its bottom face.
 *   - lift (output flag) while |theta - pi/2| > lift_tilt_rad and y' < v_lift_mps (rise slowly while
 *     turning), and whenever y' < -v_descent_max_mps while airborne (y_c1 > air_height_m; brake the descent: land softly, since an edge-first
 *     landing at 1.5 cm/s kicks the robot over again, seen in the tests): the caller then fires the
 *     balanced nozzle pairs too (amigo_actuators MODE_LIFT). y' is eq 48's second component. Why (found on the 3D contact model, test_upright.c): every
 *     nozzle thrusts along body +z from inside the cube's footprint, so about a resting cube edge or
 *     about the sphere's contact the thrust always rolls the robot FURTHER onto its side, and sliding
 *     friction below the CoM does too; the chip's 1.5e-6 N m cannot pivot it up against the contacts
 *     (the CoM must rise over the edge: 9 deg from the 38.6 deg side rest to the 29.7 deg tipping angle
 *     for the URDF robot). The paper's "sliding motion ... and liftoff": with 5-6 nozzles (150-180 uN
 *     against a weight of ~1e-4 N at Itokawa-like gravity) the robot lifts off its side, the torque
 *     levels turn it in the air, and below lift_tilt_rad (inside the tipping angle) it comes down on
 *     its bottom face with the torque channel braking.
 * k2, k3 advance by one explicit Euler step per call (period dt_s), clamped at k2_max, k3_max.
 */
#ifndef AMIGO_GNC_UPRIGHT_H
#define AMIGO_GNC_UPRIGHT_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Up-righting gains and limits. Validate with amigo_upright_params_validate(). */
typedef struct amigo_upright_params {
    double k1;                  /**< [1/s] tilt surface slope, > 0 */
    double tau;                 /**< [N m s] linear reaching gain, > 0 */
    double sigma;               /**< [N m] switching gain, > 0 */
    double beta;                /**< [-] > 1 */
    double p;                   /**< [-] k3 adaptation rate, > 0 */
    double k2_0, k3_0;          /**< [-] initial gains, > 0 */
    double k2_max, k3_max;      /**< [-] clamps, >= initial */
    double u_levels[3];         /**< [N m] chip torque levels about the plane normal, 0 < min < mid < max */
    double thrust_per_nozzle_n; /**< [N] force of one open nozzle along body +z, > 0 */
    double x_ref_m;             /**< [m] x of the upright rest pose (eq 47's first component) */
    double y_c1_ref_m;          /**< [m] corner height of the upright rest pose (0: on the ground) */
    double tol_theta_rad;       /**< [rad] done band on theta - pi/2, > 0 */
    double tol_rate_radps;      /**< [rad/s] done band on theta', > 0 */
    double lift_tilt_rad;       /**< [rad] lift while |theta - pi/2| exceeds this, > 0 (default 0.35: inside the
                                     29.7 deg static tipping angle) */
    double v_lift_mps;          /**< [m/s] lift only while y' is below this, > 0 (default 3e-3) */
    double v_descent_max_mps;   /**< [m/s] lift whenever y' < -this (soft landing), > 0 (default 2e-3) */
    double air_height_m;        /**< [m] y_c1 above this = airborne (descent braking only then), > 0 */
    double lean_gain_radpmps;   /**< [rad/(m/s)] lean against x', >= 0 */
    double lean_max_rad;        /**< [rad] lean limit, in [0, lift_tilt_rad) */
    double dt_s;                /**< [s] control period, > 0 */
} amigo_upright_params;

/** Controller state. */
typedef struct amigo_upright_state {
    double k2, k3;              /**< [-] adaptive gains */
    long n_steps;               /**< [-] */
} amigo_upright_state;

/** Planar state of the robot (the planar model's coordinates). */
typedef struct amigo_upright_input {
    double x_m;                 /**< [m] CoM x along the ground */
    double y_c1_m;              /**< [m] height of the cube corner contact point (eq 41) */
    double theta_rad;           /**< [rad] body +z angle from the ground's +x (pi/2 upright) */
    double xdot_mps;            /**< [m/s] */
    double ydot_mps;            /**< [m/s] */
    double thetadot_radps;      /**< [rad/s] */
} amigo_upright_input;

/** Controller output. */
typedef struct amigo_upright_output {
    double u_cmd_nm;            /**< [N m] unsaturated command */
    double u_nm;                /**< [N m] chip torque (a level, sign kept, or 0) */
    int level;                  /**< [-] signed level 0, +-1, +-2, +-3 */
    int n_nozzles;              /**< [-] nozzles open: 0, 1 (levels 1, 2) or 2 (level 3) */
    double thrust_n;            /**< [N] total thrust along body +z that comes with the torque */
    double s;                   /**< [rad/s] tilt sliding variable */
    double theta_ref_rad;       /**< [rad] reference tilt (pi/2 + lean) */
    double E[3];                /**< [m, m, rad] eq 47's error vector */
    int done;                   /**< [-] 1 inside the done band (u = 0) */
    int lift;                   /**< [-] 1: fire the balanced pairs too (lift off the side) */
} amigo_upright_output;

/** Defaults for the AMIGO chip at 30 uN (levels 4.5e-7 / 1.05e-6 / 1.5e-6 N m); see upright.c. */
amigo_upright_params amigo_upright_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_upright_params_validate(const amigo_upright_params *p);

/** k2 = k2_0, k3 = k3_0. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_upright_init(const amigo_upright_params *p, amigo_upright_state *s);

/** Same as init. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_upright_reset(const amigo_upright_params *p, amigo_upright_state *s);

/**
 * One control step.
 * @return AMIGO_OK; AMIGO_INFO_SATURATED (the level differs from the command); AMIGO_ERR_NULL;
 *         AMIGO_ERR_NONFINITE (input or state NaN/Inf; state and output untouched)
 */
amigo_status amigo_upright_step(const amigo_upright_params *p, amigo_upright_state *s, const amigo_upright_input *in,
                                amigo_upright_output *out);

/**
 * The 3D equivalent (issue 6 item 3): the planar tilt of one body axis from a 3D attitude. With the
 * local surface normal n expressed in body axes, n_B = R_BA n_A, the rotation that brings body +z onto
 * n has components -n_B,y (about body x) and n_B,x (about body y) times angle / sin(angle); per axis
 * the planar coordinates are
 *   axis 0 (torque about body x): theta = pi/2 + atan2(n_B,y, n_B,z),  theta' = omega_x
 *   axis 1 (torque about body y): theta = pi/2 - atan2(n_B,x, n_B,z),  theta' = omega_y
 * so that a positive chip torque about that axis increases theta and theta = pi/2 is upright. The
 * planar x axis (where body +z leans when theta < pi/2) is +y_B for axis 0 and -x_B for axis 1. x_m,
 * y_c1_m and the linear rates are set to 0 (the caller may fill them for eq 47's adaptation).
 * @param q_AB       [-] attitude, maps B -> A (normalised on use)
 * @param omega_BA_B [rad/s] body rate relative to the terrain, B
 * @param n_A        [-] outward surface normal, A (normalised on use)
 * @param axis       0 (body x) or 1 (body y)
 * @param in         out: planar input
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (axis not 0/1, zero-norm q or n)
 */
amigo_status amigo_upright_input_from_3d(const double q_AB[4], const double omega_BA_B[3], const double n_A[3], int axis,
                                         amigo_upright_input *in);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_UPRIGHT_H */
