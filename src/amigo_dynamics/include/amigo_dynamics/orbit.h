/**
 * @file orbit.h
 * @brief Point-mass motion in the rotating asteroid-fixed frame (paper eq 1), the Jacobi integral,
 *        the variational equations (6x6 state transition matrix) and a propagator with impact
 *        detection: the hop planner's building blocks.
 *
 * Frames and conventions: A = asteroid_fixed (the shape file's frame), rotating at the constant rate
 * omega_AN (paper: d omega/dt = 0) about an axis through the asteroid's centre of mass C, which sits
 * at r_CO_A from the file origin O (amigo_shape_massprops_compute). Positions r = r_PO_A (point P
 * relative to O, A components), velocities v = d r / dt as seen in A. The field gives U > 0,
 * g = +grad U, H = grad grad U at r_PO_A (field.h).
 *
 * Equation of motion (eq 1 with d omega/dt = 0, the centrifugal term about the axis through C):
 *   a = g(r) + a_extra - 2 omega x v - omega x (omega x (r - r_C))
 * with a_extra = d + u (disturbances, control) from an optional callback.
 * Jacobi integral (conserved when a_extra = 0):
 *   C_J = 1/2 |v|^2 - 1/2 |omega x (r - r_C)|^2 - U(r)
 * Variational equations, x = [r; v], dPhi/dt = A Phi, Phi(t0) = I:
 *   A = [[0, I], [H(r) + |omega|^2 I - omega omega^T, -2 [omega x]]]
 * (since -omega x (omega x rho) has Jacobian -[omega x]^2 = |omega|^2 I - omega omega^T). H is the
 * field's exact tensor: no finite differences. a_extra is taken as independent of the state in A
 * (true for thrust and SRP along a fixed Sun line); a state-dependent disturbance that should enter
 * the STM belongs in the field.
 *
 * State vectors for integrator.h: 6 values [r_PO_A (m), v (m/s)] (amigo_orbit_rhs), or 42 values:
 * the 6 followed by Phi row-major (y[6 + 6 i + j] = Phi_ij) (amigo_orbit_rhs_stm).
 */
#ifndef AMIGO_DYNAMICS_ORBIT_H
#define AMIGO_DYNAMICS_ORBIT_H

#include "amigo_dynamics/field.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Size of the state with the STM: 6 + 36. */
#define AMIGO_ORBIT_N_STM 42

/**
 * Extra acceleration a_extra = d + u (disturbances and control), asteroid_fixed.
 * @param user  the params' extra_user
 * @param t_s   [s] time
 * @param r_PO_A_m [m] position; @param v_A_mps [m/s] velocity in A
 * @param a_A_mps2 out [m/s^2]
 * @return AMIGO_OK or a negative status (propagation stops with AMIGO_ERR_INTEGRATOR)
 */
typedef amigo_status (*amigo_orbit_extra_fn)(void *user, double t_s, const double r_PO_A_m[3],
                                             const double v_A_mps[3], double a_A_mps2[3]);

/** Rotating-frame dynamics. Start from amigo_orbit_params_default(), set field (and spin). */
typedef struct amigo_orbit_params {
    amigo_field field;               /**< gravity field evaluated at r_PO_A (required) */
    double omega_AN_A_radps[3];      /**< [rad/s] constant spin of A relative to inertial, A components
                                          (asteroids: {0, 0, 2 pi / P}, z = spin pole) */
    double r_CO_A_m[3];              /**< [m] centre of mass (point on the spin axis) relative to the file origin, A */
    amigo_orbit_extra_fn extra;      /**< optional a_extra callback (NULL = none) */
    void *extra_user;                /**< passed to extra */
} amigo_orbit_params;

/** @return field unset (must be set), omega 0, r_CO 0, no extra acceleration. */
amigo_orbit_params amigo_orbit_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL (p or field.eval NULL), AMIGO_ERR_PARAM (non-finite omega or r_CO) */
amigo_status amigo_orbit_params_validate(const amigo_orbit_params *p);

/** Spin vector {0, 0, 2 pi / period} of a body rotating about +z. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (period not finite > 0) */
amigo_status amigo_orbit_spin_from_period(double period_s, double omega_AN_A_radps[3]);

/**
 * Acceleration in A (eq 1).
 * @param p        validated params
 * @param t_s      [s] time (passed to the extra callback)
 * @param r_PO_A_m [m] position; @param v_A_mps [m/s] velocity relative to A
 * @param a_A_mps2 out [m/s^2] d v / dt in A
 * @param sample   out (may be NULL): the field sample at r
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, or the field's / extra callback's failure
 */
amigo_status amigo_orbit_accel(const amigo_orbit_params *p, double t_s, const double r_PO_A_m[3],
                               const double v_A_mps[3], double a_A_mps2[3], amigo_field_sample *sample);

/**
 * Jacobi integral C_J = 1/2 |v|^2 - 1/2 |omega x (r - r_C)|^2 - U(r) [m^2/s^2].
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, or the field's failure
 */
amigo_status amigo_orbit_jacobi(const amigo_orbit_params *p, const double r_PO_A_m[3], const double v_A_mps[3],
                                double *jacobi_m2ps2);

/**
 * The 6x6 matrix A of the variational equations (row-major) from the field tensor at r.
 * @param H_A_ps2 [1/s^2] grad grad U packed xx xy xz yy yz zz
 * @param A_out   out, 36 values row-major, units [1/s] / [1/s^2] blocks
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_orbit_variational_matrix(const amigo_orbit_params *p, const double H_A_ps2[6], double A_out[36]);

/**
 * integrator.h right-hand side of the 6-state [r; v]. @p user is a const amigo_orbit_params *.
 * @return 0 ok, -1 on any failure (NaN state, field failure)
 */
int amigo_orbit_rhs(double t, const double *y, double *ydot, void *user);

/**
 * integrator.h right-hand side of the 42-state [r; v; Phi row-major], dPhi/dt = A Phi.
 * @p user is a const amigo_orbit_params *. @return 0 ok, -1 on failure
 */
int amigo_orbit_rhs_stm(double t, const double *y, double *ydot, void *user);

/**
 * Altitude of a point above the surface: continuous, > 0 outside, < 0 inside (e.g. a wrapper around
 * amigo_surface_closest()'s signed distance). Used as the impact root function.
 * @return AMIGO_OK or a failure (propagation stops with AMIGO_ERR_INTEGRATOR)
 */
typedef amigo_status (*amigo_orbit_altitude_fn)(const void *ctx, const double r_PO_A_m[3], double *altitude_m);

/**
 * A sphere as a stand-in surface: ctx is const double[4] = {cx, cy, cz, radius} [m]; altitude = |r - c| - radius.
 * (The field's Laplacian or an inside test tells inside from outside but is not continuous, so it
 * cannot serve as a root function; without a BVH use this, e.g. the body's bounding or mean sphere.)
 */
amigo_status amigo_orbit_altitude_sphere(const void *ctx, const double r_PO_A_m[3], double *altitude_m);

/** Propagator options. Start from amigo_orbit_prop_opts_default(). */
typedef struct amigo_orbit_prop_opts {
    amigo_ode_method method;          /**< default CVODE Adams (non-stiff flight) */
    double rtol, atol;                /**< CVODE tolerances (default 1e-10; atol in m and m/s) */
    double h_s;                       /**< [s] RK4 step / CVODE max step (0 = none; default 0) */
    long max_steps;                   /**< per advance (default 1000000) */
    int with_stm;                     /**< 1: integrate the STM too (42 states) */
    amigo_orbit_altitude_fn altitude; /**< impact detection (NULL = none) */
    const void *altitude_ctx;         /**< passed to altitude */
    double impact_altitude_m;         /**< [m] impact when altitude - this crosses 0 downwards (default 0) */
} amigo_orbit_prop_opts;

/** @return the defaults listed in amigo_orbit_prop_opts. */
amigo_orbit_prop_opts amigo_orbit_prop_opts_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (integrator parameters invalid, impact_altitude not finite) */
amigo_status amigo_orbit_prop_opts_validate(const amigo_orbit_prop_opts *o);

/** Opaque propagator (owns an amigo_ode). */
typedef struct amigo_orbit_prop amigo_orbit_prop;

/**
 * Create a propagator (allocates; keep @p p alive and unchanged while it is used: it is referenced).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM, AMIGO_ERR_NOMEM, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_orbit_prop_create(const amigo_orbit_params *p, const amigo_orbit_prop_opts *o,
                                     amigo_orbit_prop **out);

/**
 * Restart from (t0, r0, v0) with Phi = I (no allocation).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_orbit_prop_reset(amigo_orbit_prop *pr, double t0_s, const double r_PO_A_m[3], const double v_A_mps[3]);

/**
 * Propagate to t_out, or to the first downward crossing of altitude = impact_altitude (upward
 * crossings, e.g. a start slightly below the surface, are passed over).
 * @param t_s out [s] time reached; @param r_PO_A_m out [m]; @param v_A_mps out [m/s]
 * @param Phi out (NULL allowed; requires with_stm otherwise AMIGO_ERR_STATE): 36 values row-major
 * @return AMIGO_OK (t_out reached), AMIGO_INFO_EVENT (impact), AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE,
 *         AMIGO_ERR_STATE (no reset / direction changed / Phi without STM), AMIGO_ERR_CAPACITY, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_orbit_prop_advance(amigo_orbit_prop *pr, double t_out_s, double *t_s, double r_PO_A_m[3],
                                      double v_A_mps[3], double Phi[36]);

/** Release (NULL-safe). */
void amigo_orbit_prop_destroy(amigo_orbit_prop *pr);

/**
 * One-shot convenience (allocates and frees a propagator: not for use inside a control step):
 * propagate from (t0, r0, v0) until t_end or the surface crossing.
 * @param impacted out (may be NULL): 1 when it stopped at the surface
 * @return as amigo_orbit_prop_advance() plus create's failures
 */
amigo_status amigo_orbit_propagate(const amigo_orbit_params *p, const amigo_orbit_prop_opts *o, double t0_s,
                                   const double r0_PO_A_m[3], const double v0_A_mps[3], double t_end_s,
                                   double *t_s, double r_PO_A_m[3], double v_A_mps[3], double Phi[36],
                                   int *impacted);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_ORBIT_H */
