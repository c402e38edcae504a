/**
 * @file robot.h
 * @brief The full robot state and its time derivative for the simulator: translation in the rotating
 *        asteroid-fixed frame (paper eq 1), attitude as a gyrostat with the reaction wheel (eqs 3-6
 *        extended, rigidbody.h), 8 thrust-only nozzles, gravity and gravity-gradient torque from a
 *        field (field.h), extra force/torque (SRP), and regolith contact (contact.h).
 *
 * Frames: O = shape-file origin, A = asteroid_fixed (rotating at the constant rate omega_AN_A about an
 * axis through the asteroid's centre of mass C), N = asteroid_inertial, B = <robot>/base_link (origin
 * at the robot's CoM, z out of the top: the thrust direction).
 *
 * State (amigo_robot_state, packed in a double[AMIGO_ROBOT_NY] for the integrator, AMIGO_ROBOT_Y_*):
 *   r_BO_A   [m]     CoM position relative to O, A components
 *   v_BO_A   [m/s]   CoM velocity relative to the rotating frame A (d/dt in A), A components
 *   q_AB     [-]     attitude, maps B into A, scalar last
 *   omega_BN_B [rad/s] body rate relative to INERTIAL, B components (the gyrostat needs inertial rates;
 *                    the rate relative to the terrain is omega_BA_B = omega_BN_B - R_BA omega_AN_A)
 *   wheel    [rad/s] wheel speed relative to the body about wheel_axis_B
 *   m_prop_used [kg] propellant spent (integral of sum(thrust) / (Isp g0)); a tally only: the mass
 *                    properties stay constant (a 1000 s burn of all 8 nozzles at 30 uN and Isp 60 s
 *                    spends 0.4 g, 0.04 % of the robot mass)
 *   s_contact [m]    the 9 stick-spring displacements of contact.h, A components
 *
 * Equations (m mass, J_B inertia about the CoM incl. the wheel as rigid mass, w = omega_AN_A constant):
 *   dr/dt = v
 *   dv/dt = g(r) + F/m - 2 w x v - w x (w x (r - r_CO_A))                                    (eq 1)
 *   dq_AB/dt = 1/2 q_AB (x) [omega_BA_B, 0]  (amigo_q_deriv with omega_BA_B)                 (eqs 3-5)
 *   gyrostat (rigidbody.h) with L_B = thrust + contact + gravity gradient + extra torques      (eq 6+)
 *   F = R_AB sum_i T_i axis_i + F_contact + F_extra_A
 *   L_gg_B = sum_ijk: (L_gg)_i = -eps_ijk (H_B J_B)_kj, H_B = R_BA H_A R_AB (exact for a rigid body in a
 *            field whose gradient is uniform over the body; for a point mass it is 3 mu/r^3 r x J r)
 *   dm_prop/dt = sum_i T_i / (Isp g0)
 *   ds_k/dt = contact.h stick-spring rates
 *
 * Mass properties come only through amigo_robot_params, and PROGRAMS TAKE THEM FROM THE URDF: every
 * program (the dynamics node, amigo_sim, amigo_bench_mission, amigo_attitude, amigo_hop) loads
 * urdf/amigo.urdf with amigo_urdf_model_load_file() and calls amigo_urdf_model_fill_robot_params()
 * (urdf_model.h, library amigo_urdf, C++ over urdfdom; this core stays free of urdfdom and takes the
 * filled struct from its caller). amigo_robot_params_default() is a documented stand-in for core unit
 * tests only; its numbers are the URDF's, and test_urdf_model.c checks that they still match it.
 * What the fill does (urdf_model.h, amigo_urdf_model): mass_kg = mass_kg; J_B_kgm2 = J_C_B_kgm2;
 * J_wheel_kgm2, wheel_axis_B, wheel_speed_max_radps (when > 0) as named; r_nozzle_B_m[i] =
 * r_nozzle_B_m[i] - r_CM_B_m; thrust_axis_B[i] = thrust_axis_B[i]; contact_shape.r_corner_B_m[k] =
 * cube_corners_B_m[k] - r_CM_B_m (n_corners = 8); contact_shape.r_sphere_B_m = r_sphere_B_m - r_CM_B_m;
 * contact_shape.sphere_radius_m = sphere_radius_m. Every position here is relative to the CoM.
 * Not in the URDF (keep them from amigo_robot_params_default() or configuration): thrust_max_n,
 * isp_s, wheel_torque_max_nm, contact, gravity_gradient.
 */
#ifndef AMIGO_DYNAMICS_ROBOT_H
#define AMIGO_DYNAMICS_ROBOT_H

#include <stddef.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/field.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of nozzles on the thruster chip. */
#define AMIGO_ROBOT_N_NOZZLES 8
/** Standard gravity for Isp [m/s^2]. */
#define AMIGO_ROBOT_G0 9.80665

/** Offsets into the packed state vector. */
#define AMIGO_ROBOT_Y_R 0       /**< r_BO_A [m], 3 values */
#define AMIGO_ROBOT_Y_V 3       /**< v_BO_A [m/s], 3 values */
#define AMIGO_ROBOT_Y_Q 6       /**< q_AB, 4 values (x y z w) */
#define AMIGO_ROBOT_Y_W 10      /**< omega_BN_B [rad/s], 3 values */
#define AMIGO_ROBOT_Y_WHEEL 13  /**< wheel speed [rad/s] */
#define AMIGO_ROBOT_Y_PROP 14   /**< propellant used [kg] */
#define AMIGO_ROBOT_Y_S 15      /**< stick springs [m], 3 * AMIGO_CONTACT_MAX_POINTS values */
#define AMIGO_ROBOT_NY (15 + 3 * AMIGO_CONTACT_MAX_POINTS) /**< state size (42) */

/** Robot parameters. Programs: amigo_robot_params_default() for the fields the URDF does not carry, then
 *  amigo_urdf_model_fill_robot_params() (urdf_model.h) for the mass properties and geometry; core unit
 *  tests may use the defaults as they are. Validate with amigo_robot_params_validate(). */
typedef struct amigo_robot_params {
    double mass_kg;                                      /**< [kg] total mass, > 0 (URDF: 1.0655) */
    double J_B_kgm2[9];                                  /**< [kg m^2] inertia about the CoM incl. the wheel, B, row-major, SPD */
    double J_wheel_kgm2;                                 /**< [kg m^2] wheel rotor axial inertia, > 0 (2.25e-5) */
    double wheel_axis_B[3];                              /**< [-] unit wheel axis, B (+z) */
    double wheel_torque_max_nm;                          /**< [N m] motor torque limit, > 0 (ASSUMED 1e-3) */
    double wheel_speed_max_radps;                        /**< [rad/s] speed limit, > 0 (5000 rpm) */
    double r_nozzle_B_m[AMIGO_ROBOT_N_NOZZLES][3];       /**< [m] nozzle positions relative to the CoM, B */
    double thrust_axis_B[AMIGO_ROBOT_N_NOZZLES][3];      /**< [-] unit force direction on the robot, B (+z) */
    double thrust_max_n;                                 /**< [N] per-nozzle thrust limit, > 0 (30e-6, NOTES.md) */
    double isp_s;                                        /**< [s] specific impulse, > 0 (ASSUMED 60) */
    amigo_contact_shape contact_shape;                   /**< corners and sphere relative to the CoM, B */
    amigo_contact_params contact;                        /**< regolith parameters */
    int gravity_gradient;                                /**< 1: add the gravity-gradient torque from H (default 1) */
} amigo_robot_params;

/** The world the robot moves in (all pointers borrowed, const). */
typedef struct amigo_robot_world {
    amigo_field gravity;        /**< gravity field evaluated at the CoM (r_BO_A); eval NULL = no gravity */
    const amigo_bvh *terrain;   /**< asteroid mesh for contact; NULL = no contact */
    double omega_AN_A_radps[3]; /**< [rad/s] constant spin of A relative to N, A components (z = pole) */
    double r_CO_A_m[3];         /**< [m] asteroid centre of mass relative to O (the spin axis passes through it) */
} amigo_robot_world;

/** Inputs held constant over a step. */
typedef struct amigo_robot_input {
    double thrust_n[AMIGO_ROBOT_N_NOZZLES]; /**< [N] per-nozzle thrust, 0 <= T_i <= thrust_max_n */
    double wheel_torque_nm;                 /**< [N m] motor torque on the wheel, |.| <= wheel_torque_max_nm */
    double F_extra_A_n[3];                  /**< [N] extra force on the CoM (SRP, ...), A */
    double L_extra_B_nm[3];                 /**< [N m] extra torque about the CoM (SRP offset, ...), B */
} amigo_robot_input;

/** Unpacked state (see the file comment). */
typedef struct amigo_robot_state {
    double r_BO_A_m[3];                                 /**< [m] CoM relative to O, A */
    double v_BO_A_mps[3];                               /**< [m/s] CoM velocity relative to A, A */
    double q_AB[4];                                     /**< [-] attitude B -> A, scalar last */
    double omega_BN_B_radps[3];                         /**< [rad/s] inertial body rate, B */
    double wheel_speed_radps;                           /**< [rad/s] wheel relative to the body */
    double m_prop_used_kg;                              /**< [kg] propellant spent */
    double s_contact_A_m[AMIGO_CONTACT_MAX_POINTS][3];  /**< [m] stick springs, A */
} amigo_robot_state;

/** Forces, torques and contact detail at one state (for diagnostics, tests and publishing). */
typedef struct amigo_robot_output {
    amigo_field_sample gravity;   /**< field at the CoM (zero when no field) */
    double F_gravity_A_n[3];      /**< [N] m g, A */
    double F_thrust_A_n[3];       /**< [N] total thrust, A */
    double L_thrust_B_nm[3];      /**< [N m] thrust torque about the CoM, B */
    double L_gg_B_nm[3];          /**< [N m] gravity-gradient torque, B */
    double F_total_A_n[3];        /**< [N] every force (gravity, thrust, contact, extra), A */
    double L_total_B_nm[3];       /**< [N m] every external torque about the CoM, B */
    double a_BO_A_mps2[3];        /**< [m/s^2] acceleration relative to A (d^2 r / dt^2 in A) */
    double wheel_torque_applied_nm; /**< [N m] motor torque after the wheel speed limit */
    amigo_contact_output contact; /**< contact detail (zeroed without terrain) */
} amigo_robot_output;

/** @return a documented default robot for CORE UNIT TESTS and for the fields the URDF does not carry
 *  (thrust_max_n, isp_s, wheel_torque_max_nm, contact, gravity_gradient). Its mass properties and
 *  geometry are a copy of urdf/amigo.urdf's (cube 0.93 kg, sphere 0.0555 kg, chip 0.02 kg, wheel
 *  0.05 kg, 2 cameras 0.005 kg; nozzles 15/35 mm off the axis on the chip's underside); the Check test
 *  test_urdf_model.c (fill_matches_defaults) fails when the copy drifts from the URDF. Programs do not
 *  rely on the copy: they get the real values from the URDF through amigo_urdf_model_fill_robot_params(). */
amigo_robot_params amigo_robot_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (any field out of range; inertia via
 *  amigo_gyrostat_params_validate; non-unit axes; contact params/shape) */
amigo_status amigo_robot_params_validate(const amigo_robot_params *p);

/** @return an input with every thrust, torque and force zero. */
amigo_robot_input amigo_robot_input_zero(void);

/** Pack a state into y[AMIGO_ROBOT_NY]. @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_robot_state_pack(const amigo_robot_state *s, double *y);
/** Unpack y[AMIGO_ROBOT_NY]. @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_robot_state_unpack(const double *y, amigo_robot_state *s);

/**
 * Time derivative of the packed state.
 * @param p    parameters (validated)
 * @param w    world (gravity, terrain, spin)
 * @param u    inputs
 * @param y    state, AMIGO_ROBOT_NY values
 * @param ydot out: derivative (untouched on failure)
 * @param diag out: forces and contact detail (may be NULL)
 * @return AMIGO_OK; AMIGO_INFO_CONTACT (in contact); AMIGO_INFO_SATURATED (the wheel is at its speed
 *         limit and the motor torque was cut); AMIGO_ERR_NULL; AMIGO_ERR_NONFINITE (y, inputs or world);
 *         AMIGO_ERR_RANGE (a thrust < 0 or > thrust_max_n, |wheel torque| > wheel_torque_max_nm, |q| far
 *         from 1 (more than 1e-3)); a gravity field's own failure status
 */
amigo_status amigo_robot_deriv(const amigo_robot_params *p, const amigo_robot_world *w, const amigo_robot_input *u,
                               const double *y, double *ydot, amigo_robot_output *diag);

/**
 * Projection after an accepted step: normalise q_AB (sign kept), project the stick springs
 * (amigo_contact_project at this state), zero them out of contact.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_robot_project(const amigo_robot_params *p, const amigo_robot_world *w, double *y);

/**
 * Attitude of A relative to N at time t: rotation by |omega_AN_A| t about omega_AN_A (A = N at t = 0).
 * @param q_NA out: maps A into N, scalar last
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_robot_q_NA(const amigo_robot_world *w, double t_s, double q_NA[4]);

/**
 * Angular momentum of the robot about its CoM in INERTIAL (N) components at time t:
 * h_N = R_NA(t) R_AB (J_B omega_BN_B + J_w wheel a).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_robot_momentum_N(const amigo_robot_params *p, const amigo_robot_world *w, double t_s, const double *y,
                                    double h_N_nms[3]);

/**
 * Translational Jacobi integral times the mass,
 *   E = 1/2 m |v|^2 - 1/2 m |w x (r - r_CO)|^2 - m U(r),
 * conserved in pure gravity (no thrust, contact or extra force; the tiny orbit-attitude coupling of
 * the gravity-gradient torque aside). The rotational kinetic energy is amigo_gyrostat_energy() of
 * the inertial rates.
 * @param E_J out: [J]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, a field's failure status
 */
amigo_status amigo_robot_jacobi(const amigo_robot_params *p, const amigo_robot_world *w, const double *y, double *E_J);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_ROBOT_H */
