/**
 * @file planar.h
 * @brief Planar up-righting model (paper eqs 32-46), derived afresh by Lagrange's equations from the
 *        paper's energies and contact kinematics (eqs 33-43); eqs 45-46 as printed mix sin/cos and drop
 *        the friction torque, eq 49 is garbled (NOTES.md), so they are not used.
 *
 * Generalised coordinates g = (x, y, theta): centre of mass in the plane (ground y = 0, gravity -y)
 * and the body angle (the body's "up" axis, its +z, points along (cos theta, sin theta): upright is
 * theta = pi/2, the paper's goal). Two point contacts i = 1 (cube corner) and 2 (inflatable sphere),
 * with positions (x_ci, y_ci)(g) and their theta-derivatives, from one of two geometries:
 *  - AMIGO_PLANAR_GEOM_PAPER, eqs 40-43 literally:
 *      x_c1 = x - r_c1 cos(theta), y_c1 = y - r_c1 sin(theta), x_c2 = x + r_c2 cos(theta), y_c2 = y - r_c2 sin(theta)
 *    (note that point 2 is then not a material point of a rigid body: it mirrors point 1's angle);
 *  - AMIGO_PLANAR_GEOM_RIGID, a rigid body: point 1 a body-fixed corner at body coordinates
 *    (lateral, up) = corner_B_m, point 2 the lowest point of a circle of radius sphere_radius_m
 *    centred at the body point sphere_B_m. A body point (l, h) sits at (x, y) + l (sin th, -cos th)
 *    + h (cos th, sin th); a material point's velocity is (xdot - thdot rho_y, ydot + thdot rho_x).
 *    This is the planar section of the 3D robot (robot.h) tilting about its body y axis (3D body x =
 *    lateral, body z = up, rotation about -y_A by theta - pi/2), used to validate the 3D contact.
 *
 * Energies (eqs 33-36), only for a point in contact (y_ci < 0), damping only while it moves inward:
 *   T = 1/2 m (xdot^2 + ydot^2) + 1/2 J thdot^2,  V = m g y + sum 1/2 K_i y_ci^2,
 *   D = sum 1/2 C_i ydot_ci^2 [ydot_ci < 0].
 * Virtual work (eqs 37-39): control torque u on theta, friction F_fi on x_ci with
 *   F_fi = -mu_d F_ni sat(xdot_ci / v_eps) (v_eps = 0: -mu_d F_ni sign(xdot_ci), sign(0) = 0),
 *   F_ni = -K_i y_ci + C_i max(-ydot_ci, 0) >= 0 (the normal force).
 * Lagrange (eq 32) then gives, with J_xi = d x_ci / d theta and J_yi = d y_ci / d theta:
 *   m xddot = F_f1 + F_f2
 *   m yddot = -m g + F_n1 + F_n2
 *   J thddot = u + sum_i (F_ni J_yi + F_fi J_xi)
 * and the power balance dE/dt = u thdot + sum_i (F_fi xdot_ci - C_i ydot_ci^2 [inward]) for
 * E = T + V (amigo_planar_energy()).
 */
#ifndef AMIGO_DYNAMICS_PLANAR_H
#define AMIGO_DYNAMICS_PLANAR_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** State size: x, y, theta, xdot, ydot, thetadot. */
#define AMIGO_PLANAR_NS 6

/** Contact geometry (see the file comment). */
typedef enum amigo_planar_geometry {
    AMIGO_PLANAR_GEOM_PAPER = 0, /**< eqs 40-43 as printed */
    AMIGO_PLANAR_GEOM_RIGID = 1  /**< body-fixed corner + sphere (the planar section of the 3D robot) */
} amigo_planar_geometry;

/** Parameters. Start from amigo_planar_params_default(); validate with amigo_planar_params_validate(). */
typedef struct amigo_planar_params {
    double mass_kg;              /**< [kg] m > 0 (default: the AMIGO robot, 1.0655) */
    double J_kgm2;               /**< [kg m^2] polar moment about the CoM, > 0 (default: J_yy of the robot, 0.03736) */
    double g_mps2;               /**< [m/s^2] local surface gravity g_ast >= 0 (default 1e-4, Itokawa-like) */
    double K_npm[2];             /**< [N/m] stiffness of contact 1 (corner) and 2 (sphere), > 0 (default 400: one cube edge = 2 corners of contact.h; 50) */
    double C_nspm[2];            /**< [N s/m] damping, >= 0, inward only (default 17, 8.5) */
    double mu_d;                 /**< [-] dynamic friction coefficient >= 0 (default 0.6) */
    double v_eps_mps;            /**< [m/s] friction regularisation speed >= 0 (0: sign; default 1e-4); it acts as a viscous
                                      coefficient mu F_n / v_eps, so fixed-step integration needs h << m v_eps / (mu F_n) */
    amigo_planar_geometry geometry; /**< default AMIGO_PLANAR_GEOM_RIGID */
    double r_c1_m;               /**< [m] PAPER: CoM to cube corner, > 0 (default 0.1009 = |(0.05, 0.0876)|) */
    double r_c2_m;               /**< [m] PAPER: CoM to the inflatable's contact point, > 0 (default 0.5) */
    double corner_B_m[2];        /**< [m] RIGID: corner (lateral, up) from the CoM (default (0.05, -0.0876)) */
    double sphere_B_m[2];        /**< [m] RIGID: sphere centre (lateral, up) from the CoM (default (0, 0.5124)) */
    double sphere_radius_m;      /**< [m] RIGID: sphere radius > 0 (default 0.5) */
} amigo_planar_params;

/** Contact detail at one state. */
typedef struct amigo_planar_output {
    double x_c_m[2], y_c_m[2];   /**< [m] contact point positions */
    double xdot_c_mps[2], ydot_c_mps[2]; /**< [m/s] their velocities */
    double Fn_n[2];              /**< [N] normal forces (0 out of contact) */
    double Ff_n[2];              /**< [N] friction forces along x */
    int active[2];               /**< 1 while y_ci < 0 */
    double power_nc_w;           /**< [W] non-conservative power u thdot + sum(F_fi xdot_ci - C_i ydot_ci^2 [inward]) */
} amigo_planar_output;

/** @return AMIGO defaults (see the field comments; K/C chosen to match contact.h's defaults). */
amigo_planar_params amigo_planar_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_planar_params_validate(const amigo_planar_params *p);

/**
 * Equations of motion (file comment).
 * @param p      parameters (validated)
 * @param s      state [x y theta xdot ydot thetadot] (m, m, rad, m/s, m/s, rad/s)
 * @param u_nm   [N m] control torque on theta
 * @param ds     out: ds/dt (untouched on failure)
 * @param out    out: contact detail (may be NULL)
 * @return AMIGO_OK (no contact), AMIGO_INFO_CONTACT, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_planar_deriv(const amigo_planar_params *p, const double s[AMIGO_PLANAR_NS], double u_nm,
                                double ds[AMIGO_PLANAR_NS], amigo_planar_output *out);

/**
 * Mechanical energy E = T + V (eqs 33-35) [J].
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_planar_energy(const amigo_planar_params *p, const double s[AMIGO_PLANAR_NS], double *E_J);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_PLANAR_H */
