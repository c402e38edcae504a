/**
 * @file rigidbody.h
 * @brief Attitude of the robot as a gyrostat: rigid body plus one reaction wheel (paper eqs 3-6,
 *        eq 6 extended with the wheel's momentum as NOTES.md asks).
 *
 * Equations (B = body, N = inertial; a = wheel spin axis in B; J_B includes the wheel as a rigid
 * mass; J_w the wheel's axial inertia; Omega the wheel speed relative to the body; tau_m the motor
 * torque applied to the wheel, the body feeling -tau_m a):
 *   h_B = J_B omega + J_w Omega a
 *   (J_B - J_w a a^T) domega = -omega x h_B - tau_m a + L_B
 *   dOmega = tau_m / J_w - a . domega
 *   dq_NB = amigo_q_deriv(q_NB, omega)            (eqs 3-5)
 */
#ifndef AMIGO_DYNAMICS_RIGIDBODY_H
#define AMIGO_DYNAMICS_RIGIDBODY_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Mass properties of the gyrostat. Validate with amigo_gyrostat_params_validate(). */
typedef struct amigo_gyrostat_params {
    double J_B_kgm2[9];        /**< [kg m^2] inertia about the CoM incl. wheel, body axes, row-major, SPD */
    double J_wheel_kgm2;       /**< [kg m^2] wheel axial inertia, > 0 (paper: 2.25e-5) */
    double wheel_axis_B[3];    /**< [-] unit wheel spin axis, body axes (AMIGO: +z) */
} amigo_gyrostat_params;

/** AMIGO defaults: J_B as given by the caller is required; wheel 2.25e-5 kg m^2 about +z. */
amigo_gyrostat_params amigo_gyrostat_params_default(void);

/** @return AMIGO_OK or AMIGO_ERR_PARAM (non-symmetric / not positive definite / bad axis), AMIGO_ERR_NULL */
amigo_status amigo_gyrostat_params_validate(const amigo_gyrostat_params *p);

/**
 * Time derivatives of the gyrostat state.
 * @param p               parameters (validated)
 * @param q_NB            [-] attitude, scalar last, maps B components into N
 * @param omega_BN_B      [rad/s] body rate relative to inertial, body axes
 * @param wheel_speed_radps [rad/s] wheel speed relative to the body about the wheel axis
 * @param tau_motor_nm    [N m] motor torque on the wheel about its axis
 * @param L_B_nm          [N m] external torque about the CoM (thrusters, SRP, gravity gradient, contact), body axes
 * @param dq              out: dq_NB/dt
 * @param domega          out: d omega_BN_B / dt [rad/s^2]
 * @param dwheel          out: d wheel_speed / dt [rad/s^2]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_gyrostat_deriv(const amigo_gyrostat_params *p, const double q_NB[4], const double omega_BN_B[3],
                                  double wheel_speed_radps, double tau_motor_nm, const double L_B_nm[3],
                                  double dq[4], double domega[3], double *dwheel);

/**
 * Total angular momentum about the CoM in body axes, h_B = J_B omega + J_w Omega a [N m s].
 * @return AMIGO_OK, AMIGO_ERR_NULL
 */
amigo_status amigo_gyrostat_momentum(const amigo_gyrostat_params *p, const double omega_BN_B[3],
                                     double wheel_speed_radps, double h_B_nms[3]);

/** Rotational kinetic energy 1/2 omega.J omega + 1/2 J_w ((a.omega + Omega)^2 - (a.omega)^2) [J]. */
double amigo_gyrostat_energy(const amigo_gyrostat_params *p, const double omega_BN_B[3], double wheel_speed_radps);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_RIGIDBODY_H */
