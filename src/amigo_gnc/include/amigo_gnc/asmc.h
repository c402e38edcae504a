/**
 * @file asmc.h
 * @brief Adaptive sliding-mode attitude controller (ASMC) under the thruster chip's three-level
 *        saturation and the reaction wheel's continuous saturation (paper eqs 8-15, after Zhu et al.,
 *        IEEE TIE 58(10) 2011).
 *
 * Frames: R is the reference frame the attitude is measured in (asteroid_fixed in flight, or an
 * inertial frame in the free-flight test bench); T is the target frame (the local surface frame S of
 * the landing site, `<robot>/site`, assumed fixed in R); B is the body (`<robot>/base_link`).
 *
 * Law, per control step (period dt):
 *   q_TB  = q_RT^* (x) q_RB, sign chosen so that q_TB.w >= 0 (shortest path)
 *   qv    = vector part of q_TB (the paper's q_v, "identity" = aligned with T)
 *   S     = omega_BR_B + k1' qv, k1' = k1, or omega_slew_max / ||qv|| when k1 ||qv|| exceeds
 *           omega_slew_max > 0 (rate-demand cap, a project extension; 0 = eq 10 exactly)   (eq 10)
 *   xi    = [qv, omega_BR_B, 1],  ||xi|| = sqrt(|qv|^2 + |omega|^2 + 1)   (eq 13)
 *   u_a   = beta k2 k3 ||xi|| S / ||S||   (S/||S|| as in Zhu et al.; the paper's eq 12 prints
 *           ||S||/S, a slip, NOTES.md; u_a = 0 when ||S|| = 0)     (eq 12)
 *   u     = -tau S - sigma sgn(S) - u_a,  sgn(0) = +1              (eqs 9, 11)
 *   u_sat: x, y -> eq 8 levels (|u_i| picks 0, u_min, u_mid, u_max, sign kept);
 *          z    -> clamp to +-u_max_z (the wheel's continuous saturation)
 *   k2, k3 advanced AFTER computing u, by one explicit Euler step of eqs 14-15 over dt:
 *     k2 += dt beta k2^3 k3 ||xi|| ||S||,  k3 += dt p ||xi|| ||S||
 *
 * Choices where the paper is silent (documented, parameters):
 * - Eqs 14-15 are integrated inside the controller state (explicit Euler, period dt). Eq 14 grows like
 *   k2^3 and has a finite escape time, so k2 and k3 are clamped to k2_max, k3_max, and adaptation is
 *   frozen while ||S|| <= adapt_deadzone (the standard dead-zone modification of adaptive laws: with
 *   a quantised actuator S never reaches 0, and without it the gains would drift up forever and the
 *   controller would fire the largest level at every step around the target).
 * - The rate-demand cap: a residual spin slower than k1 makes the paper's S change sign twice per
 *   turn; with unequal authority in the two directions (a nozzle stuck closed) the robot was seen to
 *   lock into a steady spin. Capping the demand gives rate nulling priority (config/asmc.yaml).
 * - The reference rate is omega_BR_B: when R rotates (asteroid_fixed), the caller subtracts the
 *   frame's rate, omega_BR_B = omega_BN_B - C_BR omega_RN_R.
 */
#ifndef AMIGO_GNC_ASMC_H
#define AMIGO_GNC_ASMC_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** ASMC gains and limits (paper eqs 8-15). Validate with amigo_asmc_params_validate(). */
typedef struct amigo_asmc_params {
    double k1;                 /**< [1/s]   sliding surface S = w + k1 qv, > 0 (eq 10)            */
    double tau[3];             /**< [N m s] linear reaching gain per body axis, > 0 (eq 9)        */
    double sigma[3];           /**< [N m]   switching gain per body axis, > 0 (eq 9)              */
    double beta;               /**< [-]     adaptation, > 1 (eqs 12, 14)                          */
    double p;                  /**< [-]     adaptation rate of k3, > 0 (eq 15; unit N m s / rad^2 in SI
                                            bookkeeping, kept dimensionless as in the paper)    */
    double k2_0;               /**< [-]     initial k2, > 0 (eq 14)                               */
    double k3_0;               /**< [-]     initial k3, > 0 (eq 15)                               */
    double k2_max;             /**< [-]     clamp of k2 (eq 14 has a finite escape time), >= k2_0 */
    double k3_max;             /**< [-]     clamp of k3, >= k3_0                                  */
    double adapt_deadzone;     /**< [rad/s] no adaptation while ||S|| <= this, >= 0               */
    double omega_slew_max;     /**< [rad/s] cap of the surface's rate demand k1 ||qv||, >= 0; 0 = off
                                            (the paper's eq 10 exactly)                         */
    double u_levels_xy[3];     /**< [N m]   thruster torque levels 0 < min < mid < max (eq 8)     */
    double u_max_z;            /**< [N m]   wheel torque limit, > 0                               */
    double dt_s;               /**< [s]     control period (Euler step of eqs 14-15), > 0         */
} amigo_asmc_params;

/** Controller state: the adaptive gains of eqs 14-15. */
typedef struct amigo_asmc_state {
    double k2;                 /**< [-] current k2 */
    double k3;                 /**< [-] current k3 */
    long n_steps;              /**< [-] steps taken since init/reset */
} amigo_asmc_state;

/** Measured attitude and target. */
typedef struct amigo_asmc_input {
    double q_RB[4];            /**< [-] body attitude, maps B -> R, scalar last; normalised on use, norm in [0.5, 2] */
    double omega_BR_B[3];      /**< [rad/s] body rate relative to R, body axes */
    double q_RT[4];            /**< [-] target attitude (site frame, q_AS when R = asteroid_fixed), maps T -> R */
} amigo_asmc_input;

/** Controller output. */
typedef struct amigo_asmc_output {
    double u_cmd_B[3];         /**< [N m] unsaturated command of eq 9, body axes */
    double u_B[3];             /**< [N m] saturated torque (eq 8 on x, y; wheel clamp on z), body axes */
    double S[3];               /**< [rad/s] sliding surface (eq 10) */
    double q_TB[4];            /**< [-] attitude error (shortest path, w >= 0) */
    double u_a_B[3];           /**< [N m] adaptive term (eq 12) */
    double k2, k3;             /**< [-] gains used for this step (before the update) */
    int level_xy[2];           /**< [-] signed level index of x and y: 0, +-1 (min), +-2 (mid), +-3 (max) */
} amigo_asmc_output;

/**
 * Defaults tuned for the AMIGO robot at 30 uN per nozzle (moment arms 15 mm / 35 mm; see
 * config/asmc.yaml for the reasoning). These are the same values as config/asmc.yaml.
 */
amigo_asmc_params amigo_asmc_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (any bound listed in amigo_asmc_params violated or non-finite) */
amigo_status amigo_asmc_params_validate(const amigo_asmc_params *p);

/** Set k2 = k2_0, k3 = k3_0. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_asmc_init(const amigo_asmc_params *p, amigo_asmc_state *s);

/** Same as amigo_asmc_init (restart the adaptation). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_asmc_reset(const amigo_asmc_params *p, amigo_asmc_state *s);

/**
 * Eq 8 for one axis: the magnitude of @p u picks 0 (< levels[0]), levels[0], levels[1] or levels[2],
 * sign kept. Pure.
 * @param levels [N m] min < mid < max
 * @param u      [N m] requested torque
 * @param level  out (may be NULL): signed level index 0, +-1, +-2, +-3
 * @return the saturated torque [N m]
 */
double amigo_asmc_sat_levels(const double levels[3], double u, int *level);

/**
 * One control step: eqs 10, 12, 13, 9, 8, then the eqs 14-15 update of @p s.
 * @param p   parameters (validated by the caller once; checked for NULL only)
 * @param s   adaptive state, advanced by one period
 * @param in  attitude, rate, target
 * @param out torque command
 * @return AMIGO_OK; AMIGO_INFO_SATURATED when the saturation changed the command on some axis;
 *         AMIGO_ERR_NULL; AMIGO_ERR_NONFINITE (NaN/Inf input or state); AMIGO_ERR_RANGE (a quaternion
 *         norm outside [0.5, 2]). On failure @p s and @p out are untouched.
 */
amigo_status amigo_asmc_step(const amigo_asmc_params *p, amigo_asmc_state *s, const amigo_asmc_input *in,
                             amigo_asmc_output *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_ASMC_H */
