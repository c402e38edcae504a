/**
 * @file env.h
 * @brief The asteroid environment apart from the polyhedron (paper eqs 16-31): point-mass and
 *        degree-2 spherical-harmonic gravity fields (as amigo_field), the paper's C20/C22 disturbing
 *        acceleration (eq 18 and a corrected eq 31), solar radiation pressure force and torque
 *        (eqs 16, 17, 22 unit-fixed), the gravity-gradient torque on the robot from the exact tensor
 *        H, and the Sun direction in asteroid_fixed.
 *
 * Frames: A = asteroid_fixed, N = asteroid_inertial (origin at the asteroid CoM, non-rotating),
 * B = robot body. Positions r_PO_A are relative to the shape-file origin O; C is the asteroid's
 * centre of mass at r_CO_A.
 */
#ifndef AMIGO_DYNAMICS_ENV_H
#define AMIGO_DYNAMICS_ENV_H

#include "amigo_dynamics/field.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ======================= point mass ======================= */

/** A point mass GM at C (an amigo_field: U = GM/|r - r_C|, laplacian 0). */
typedef struct amigo_env_pointmass {
    double gm_m3s2;     /**< [m^3/s^2] > 0 */
    double r_CO_A_m[3]; /**< [m] position of the mass relative to the file origin, A */
} amigo_env_pointmass;

/** @return gm 1 m^3/s^2 at the origin (set gm). */
amigo_env_pointmass amigo_env_pointmass_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (gm not finite > 0, position not finite) */
amigo_status amigo_env_pointmass_validate(const amigo_env_pointmass *p);
/**
 * field.h evaluator; ctx is a const amigo_env_pointmass *.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (r at the mass)
 */
amigo_status amigo_env_pointmass_eval(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out);
/** @return the field {amigo_env_pointmass_eval, p} (p must outlive it). */
amigo_field amigo_env_pointmass_field(const amigo_env_pointmass *p);

/* ======================= degree-2 harmonics ======================= */

/**
 * Exterior gravity to degree 2 about the CoM, unnormalised Stokes coefficients in A axes
 * (as amigo_shape_degree2_compute() returns; C1m = 0 since the origin is the CoM):
 *   U = GM/r + GM R^2/r^3 [C20 P20(sin phi) + (C21 cos l + S21 sin l) P21(sin phi) + (C22 cos 2l + S22 sin 2l) P22(sin phi)]
 * with rho = r - r_C = (x, y, z), r = |rho|. In Cartesian form U2 = GM R^2 Q(rho)/r^5 with the
 * traceless quadratic form Q = rho^T M rho,
 *   M = C20 diag(-1/2, -1/2, 1) + 3 C22 diag(1, -1, 0) + [M_xy = 3 S22, M_xz = 3/2 C21, M_yz = 3/2 S21],
 * which gives g and H in closed form (see env.c); the Laplacian of this exterior model is 0.
 */
typedef struct amigo_env_deg2 {
    double gm_m3s2;          /**< [m^3/s^2] > 0 */
    double r_ref_m;          /**< [m] reference radius R the coefficients are scaled with, > 0 */
    double C20, C21, S21, C22, S22; /**< [-] unnormalised coefficients */
    double r_CO_A_m[3];      /**< [m] CoM relative to the file origin, A */
    int include_central;     /**< 1: U includes GM/r (a full field); 0: only the degree-2 part (a disturbance) */
} amigo_env_deg2;

/** @return gm 1, r_ref 1 m, all coefficients 0, CoM at the origin, central term included. */
amigo_env_deg2 amigo_env_deg2_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (gm or r_ref not finite > 0, non-finite coefficient, include_central not 0/1) */
amigo_status amigo_env_deg2_validate(const amigo_env_deg2 *p);
/**
 * field.h evaluator (ctx: const amigo_env_deg2 *): U, g = grad U, H = grad grad U exactly.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (r at the CoM)
 */
amigo_status amigo_env_deg2_eval(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out);
/** @return the field {amigo_env_deg2_eval, p}. */
amigo_field amigo_env_deg2_field(const amigo_env_deg2 *p);

/**
 * The degree-2 model of a constant-density mesh (the polyhedron fixes the coefficients: NOTES.md):
 * coefficients from amigo_shape_degree2_compute(), CoM from amigo_shape_massprops_compute(), the
 * central term included.
 * @param s        validated mesh (metres)
 * @param gm_m3s2  [m^3/s^2] > 0
 * @param r_ref_m  [m] reference radius > 0
 * @param out      the model (written only on success)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (gm or r_ref not finite > 0), the shape functions' failures
 */
amigo_status amigo_env_deg2_from_shape(const amigo_shape *s, double gm_m3s2, double r_ref_m, amigo_env_deg2 *out);

/* ======================= the paper's C20/C22 disturbance (eqs 18-31) ======================= */

/**
 * Paper eq 18 in the asteroid's principal axes: p = maximum-inertia axis, q = intermediate,
 * s = minimum. The paper's C20, C22 are labelled km^2 (NOTES.md); here they are dimensionless with
 * the reference radius r_ref, i.e. the paper's value is C r_ref^2:
 *   R_m = GM r_ref^2 / r^3 { -C20/2 [1 - 3 (rh.p)^2] + 3 C22 [(rh.s)^2 - (rh.q)^2] }.
 * (This is amigo_env_deg2 with C21 = S21 = S22 = 0 in the axes s, q, p.)
 */
typedef struct amigo_env_paper_deg2 {
    double gm_m3s2;      /**< [m^3/s^2] > 0 */
    double r_ref_m;      /**< [m] > 0 */
    double C20, C22;     /**< [-] (Bennu, paper Table 1: -0.0175, 0.0058 with r_ref = 1 km) */
    double p_A[3];       /**< [-] unit maximum-inertia (polar) axis, A */
    double q_A[3];       /**< [-] unit intermediate axis, A */
    double s_A[3];       /**< [-] unit minimum-inertia axis, A (s, q, p orthonormal) */
} amigo_env_paper_deg2;

/** @return gm 1, r_ref 1, C20 = C22 = 0, (s, q, p) = (x, y, z) of A. */
amigo_env_paper_deg2 amigo_env_paper_deg2_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (gm/r_ref, NaN, axes not orthonormal to 1e-9) */
amigo_status amigo_env_paper_deg2_validate(const amigo_env_paper_deg2 *p);
/**
 * Disturbing potential R_m, paper eq 18.
 * @param r_PC_A_m [m] point relative to the asteroid CoM, A
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (r = 0)
 */
amigo_status amigo_env_paper_deg2_potential(const amigo_env_paper_deg2 *p, const double r_PC_A_m[3], double *R_m2ps2);
/**
 * Disturbing acceleration grad R_m: paper eq 31 re-derived. With c = rh.p, a = rh.s, b = rh.q:
 *   a_dm = 3 GM r_ref^2 / r^4 { C20/2 [(1 - 5 c^2) rh + 2 c p] + C22 [-5 (a^2 - b^2) rh + 2 a s - 2 b q] }
 * The paper's eq 27 drops the -(rh.p) rh / r part of grad (rh.p) (grad (rh.p) = (p - (rh.p) rh)/r),
 * so its eqs 28 and 30 have 1 - 3c^2 and +3(a^2 - b^2) where the derivative gives 1 - 5c^2 and
 * -5(a^2 - b^2); and eq 31's common factor 3 mu/r^4 loses eq 28's 1/2 on the C20 term (and its
 * sign). Verified against central differences of eq 18 in test_env.
 * @return as amigo_env_paper_deg2_potential()
 */
amigo_status amigo_env_paper_deg2_accel(const amigo_env_paper_deg2 *p, const double r_PC_A_m[3], double a_A_mps2[3]);

/* ======================= solar radiation pressure (eqs 16, 17, 22) ======================= */

/**
 * Cannonball SRP on the robot's sphere. Eq 17: beta = (1 + rho) (A/m) P_phi; unit-consistent eq 22
 * (NOTES.md): |a| = beta / d^2 with P_phi = P_1AU AU^2, i.e. |a| = (1 + rho) (A/m) P_1AU (AU/d)^2,
 * directed away from the Sun (the paper's sign conventions for d_ast are ambiguous; radiation
 * pushes away from the Sun). Torque about the robot CoM from the force acting at the centre of
 * pressure (the sphere's centre, offset from the CoM: NOTES.md). Shadowing is the caller's
 * (a raycast toward the Sun): pass zero illumination in shadow.
 */
typedef struct amigo_env_srp_params {
    double P_1AU_Nm2;     /**< [N/m^2] solar radiation pressure at 1 AU (default 4.56e-6) */
    double au_m;          /**< [m] astronomical unit (default 1.495978707e11, IAU 2012) */
    double area_m2;       /**< [m^2] cross-section (default pi 0.5^2: the 1 m sphere) */
    double mass_kg;       /**< [kg] robot mass (default 1.06, NOTES.md) */
    double albedo;        /**< [-] rho of eq 17 in [0, 1] (default 0.05, paper Table 1) */
    double r_cp_B_m[3];   /**< [m] centre of pressure (sphere centre) relative to the robot CoM, body axes
                               (default {0, 0, 0.52}: sphere centre 0.55 m above the cube centre,
                               CoM ~0.03 m above it since the membrane is ~0.055 of ~1.06 kg; assumed) */
} amigo_env_srp_params;

/** @return the documented defaults. */
amigo_env_srp_params amigo_env_srp_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_env_srp_params_validate(const amigo_env_srp_params *p);
/**
 * SRP acceleration and torque.
 * @param s_sun_A     [-] unit vector from the robot (asteroid) toward the Sun, A (norm within 1e-9 of 1)
 * @param d_sun_m     [m] heliocentric distance, > 0
 * @param illumination [-] in [0, 1]: 0 in shadow, 1 in full Sun
 * @param q_AB        [-] robot attitude, maps B into A (unit to 1e-9)
 * @param a_A_mps2    out [m/s^2] acceleration of the robot CoM, A
 * @param L_B_Nm      out [N m] torque about the CoM, body axes (may be NULL)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE
 */
amigo_status amigo_env_srp(const amigo_env_srp_params *p, const double s_sun_A[3], double d_sun_m, double illumination,
                           const double q_AB[4], double a_A_mps2[3], double L_B_Nm[3]);

/* ======================= gravity-gradient torque ======================= */

/**
 * Gravity-gradient torque on the robot about its CoM from the exact tensor H at the CoM. For a body
 * of mass elements m at rho from its CoM the torque is L = sum m rho x (H rho) (the uniform part g
 * gives none: sum m rho = 0). With the second moment S = sum m rho rho^T = (tr J / 2) I - J:
 *   L_i = eps_ijk (S H)_jk = -eps_ijk (J H)_jk
 * (the S term proportional to I drops since H is symmetric); for a point mass H = mu/r^3 (3 rh rh^T - I)
 * this is the familiar 3 mu/r^3 rh x J rh. Computed in B with H_B = dcm_AB^T H_A dcm_AB.
 * @param J_B_kgm2 [kg m^2] robot inertia about its CoM, body axes, row-major
 * @param H_A_ps2  [1/s^2] field tensor at the robot CoM, packed, A
 * @param q_AB     [-] robot attitude (B into A), unit to 1e-9
 * @param L_B_Nm   out [N m] torque, body axes
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (q not unit)
 */
amigo_status amigo_env_gravity_gradient_torque(const double J_B_kgm2[9], const double H_A_ps2[6], const double q_AB[4],
                                               double L_B_Nm[3]);

/* ======================= Sun direction ======================= */

/**
 * Sun in asteroid_fixed. N is the asteroid_inertial frame, with z along the spin pole (so that A
 * rotates about the common z axis by theta(t) = theta0 + spin_rate t: r_N = Rz(theta) r_A). The Sun
 * direction in N and the heliocentric distance are taken as constant over a simulation (the orbital
 * motion of the asteroid turns the Sun line by ~1e-7 rad/s: < 0.3 deg in 10 h, documented here and
 * left out).
 */
typedef struct amigo_env_sun_params {
    double s_sun_N[3];       /**< [-] unit vector asteroid -> Sun, asteroid_inertial (default +x) */
    double d_sun_m;          /**< [m] heliocentric distance (default 1.12 AU, paper Table 1) */
    double spin_rate_radps;  /**< [rad/s] asteroid spin about +z (default 0: set it) */
    double theta0_rad;       /**< [rad] rotation angle of A relative to N at t = 0 (default 0) */
} amigo_env_sun_params;

/** @return the documented defaults. */
amigo_env_sun_params amigo_env_sun_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (direction not unit to 1e-9, d not > 0, NaN) */
amigo_status amigo_env_sun_params_validate(const amigo_env_sun_params *p);
/**
 * @param t_s      [s] time
 * @param s_sun_A  out [-] unit vector toward the Sun, A
 * @param d_sun_m  out [m] heliocentric distance (may be NULL)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM
 */
amigo_status amigo_env_sun_direction(const amigo_env_sun_params *p, double t_s, double s_sun_A[3], double *d_sun_m);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_ENV_H */
