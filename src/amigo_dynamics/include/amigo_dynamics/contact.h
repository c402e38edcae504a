/**
 * @file contact.h
 * @brief Robot-regolith contact against the asteroid mesh (paper eqs 34-39 carried to 3D): penalty
 *        normal force, Coulomb friction with a stick model, forces and torques about the robot CoM.
 *
 * Geometry: the robot touches the terrain with its cube's corners and its inflatable sphere
 * (AMIGO_CONTACT_MAX_POINTS slots: 0..7 corners, 8 the sphere).
 * - Corner k: a point. Penetration delta = -d, d = signed distance of the corner to the mesh
 *   (surface.h); normal n = the mesh's outward pseudo-normal at the closest point. Contact point = the
 *   corner. A cube face or edge resting on the ground is carried by its 4 or 2 corners. Not handled:
 *   a terrain vertex or ridge poking into a cube face or edge between its corners (terrain features
 *   are metres across on the shape models, the cube 10 cm).
 * - Sphere: penetration delta = R - d with d the signed distance of its centre; normal n = unit vector
 *   from the closest surface point to the centre (so a sphere on a ridge is pushed away from the ridge
 *   line), or the pseudo-normal when the centre is on/inside the surface. Contact point = the closest
 *   surface point. One contact per sphere: the nearest face (a crease sharper than the sphere is seen
 *   through its nearest side only).
 *
 * Normal force per point (paper eqs 35-36: stiffness only while penetrating, damping only while
 * penetrating AND moving inward, so the regolith never pulls):
 *   F_n = K delta + C max(ddelta/dt, 0),   ddelta/dt = -v_c . n,   delta > 0.
 * For this spring-dashpot the coefficient of restitution of a point mass m is a closed form of
 * zeta = C / (2 sqrt(K m)) alone: amigo_contact_restitution().
 *
 * Friction per point: Coulomb with one coefficient mu (static = kinetic) and an elastic-plastic stick
 * spring (Cundall & Strack 1979, in the rate form of Dupont et al. 2002): each point carries a
 * tangential displacement s (asteroid_fixed, part of the ODE state):
 *   F_t,trial = -K_t s_t - C_t v_t            (s_t, v_t: tangential parts, v_t = contact-point velocity)
 *   F_t = F_t,trial, capped to |F_t| <= mu F_n (sliding when capped)
 *   ds/dt = v_t, minus its component along s once K_t |s| >= mu F_n (the spring stops stretching
 *           and the point slides);  ds/dt = -s / tau_release out of contact.
 * Below the cap the spring is elastic and reversible, so a robot at rest on a slope below the friction
 * angle holds there with a static deflection (mu F_n / K_t at most) and no creep; above it the point
 * slides with |F_t| = mu F_n. amigo_contact_project() (after each accepted step) keeps s tangential and
 * within the cap and zeroes it for points out of contact.
 *
 * Broad phase: one signed-distance query at the CoM; when it exceeds the largest distance from the CoM
 * to any contact point, no point can touch and the nine point queries are skipped.
 *
 * Velocities are relative to the terrain (the asteroid_fixed frame A). The paper gives no K, C, mu:
 * the defaults below are stated assumptions (amigo_contact_params_default()).
 */
#ifndef AMIGO_DYNAMICS_CONTACT_H
#define AMIGO_DYNAMICS_CONTACT_H

#include <stddef.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of contact slots: 8 cube corners (0..7) and the sphere (8). */
#define AMIGO_CONTACT_MAX_POINTS 9
/** Slot of the sphere. */
#define AMIGO_CONTACT_SPHERE 8

/** Contact parameters (per contact point). Start from amigo_contact_params_default(). */
typedef struct amigo_contact_params {
    double K_cube_npm;      /**< [N/m] normal stiffness at each cube corner, > 0 (default 200) */
    double C_cube_nspm;     /**< [N s/m] normal damping at each cube corner, >= 0, inward only (default 8.5) */
    double K_sphere_npm;    /**< [N/m] normal stiffness of the sphere, > 0 (default 50: 60 mm at 0.4 m/s, NOTES.md) */
    double C_sphere_nspm;   /**< [N s/m] normal damping of the sphere, >= 0, inward only (default 8.5) */
    double mu;              /**< [-] Coulomb friction coefficient, >= 0 (default 0.6, friction angle 31 deg) */
    double kt_over_k;       /**< [-] stick spring K_t = kt_over_k K, > 0 (default 1) */
    double ct_over_c;       /**< [-] stick damping C_t = ct_over_c C, >= 0 (default 1) */
    double tau_release_s;   /**< [s] decay time of s out of contact, > 0 (default 0.05) */
} amigo_contact_params;

/** Contact geometry of the robot, body (B) axes, relative to the robot's centre of mass. */
typedef struct amigo_contact_shape {
    size_t n_corners;                    /**< [-] corners in use, 0..8 (AMIGO: 8) */
    double r_corner_B_m[8][3];           /**< [m] cube corners relative to the CoM, B axes */
    double r_sphere_B_m[3];              /**< [m] sphere centre relative to the CoM, B axes */
    double sphere_radius_m;              /**< [m] sphere radius, >= 0 (0: no sphere contact) */
} amigo_contact_shape;

/** Pose and velocity of the robot relative to the terrain. */
typedef struct amigo_contact_pose {
    double r_BO_A_m[3];        /**< [m] robot CoM relative to the shape-file origin, asteroid_fixed */
    double q_AB[4];            /**< [-] attitude, maps body components into asteroid_fixed, scalar last (unit) */
    double v_BO_A_mps[3];      /**< [m/s] CoM velocity relative to asteroid_fixed, A components */
    double omega_BA_B_radps[3];/**< [rad/s] body rate relative to asteroid_fixed, B components */
} amigo_contact_pose;

/** Per-point and total contact result. */
typedef struct amigo_contact_output {
    double F_A_n[3];                                  /**< [N] total contact force on the robot, A */
    double L_B_nm[3];                                 /**< [N m] total contact torque about the CoM, B */
    double L_A_nm[3];                                 /**< [N m] the same torque in A components */
    double ds_A_mps[AMIGO_CONTACT_MAX_POINTS][3];     /**< [m/s] d s / dt of each stick spring, A */
    int active[AMIGO_CONTACT_MAX_POINTS];             /**< 1 while the point penetrates */
    int sliding[AMIGO_CONTACT_MAX_POINTS];            /**< 1 when the friction force is at the Coulomb cap */
    double depth_m[AMIGO_CONTACT_MAX_POINTS];         /**< [m] penetration (> 0 in contact; <= 0: minus the distance to go;
                                                           when the whole robot is far from the surface, a common bound
                                                           |depth| >= that is reported for every point and p_A_m, n_A are 0;
                                                           -INFINITY for unused slots) */
    double Fn_n[AMIGO_CONTACT_MAX_POINTS];            /**< [N] normal force magnitude (0 out of contact) */
    double Ft_A_n[AMIGO_CONTACT_MAX_POINTS][3];       /**< [N] friction force, A */
    double p_A_m[AMIGO_CONTACT_MAX_POINTS][3];        /**< [m] contact point (corner / closest surface point), A */
    double n_A[AMIGO_CONTACT_MAX_POINTS][3];          /**< [-] contact normal (outward of the terrain), A */
    size_t n_active;                                  /**< [-] number of active points */
    int broad_phase;                                  /**< 1 when the robot was far and the point queries were skipped
                                                           (depth_m then holds a common lower bound on the clearance,
                                                           CoM altitude minus the robot's reach from its CoM, ~1.01 m) */
} amigo_contact_output;

/** @return the stated defaults (see the field comments; restitution ~0.5 for both sphere and a flat cube landing). */
amigo_contact_params amigo_contact_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (a value non-finite or out of its range) */
amigo_status amigo_contact_params_validate(const amigo_contact_params *p);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (n_corners > 8, negative radius, non-finite) */
amigo_status amigo_contact_shape_validate(const amigo_contact_shape *g);

/**
 * Coefficient of restitution of a point mass @p m_kg on the linear spring-dashpot above (damping on
 * the compression phase only): with zeta = C / (2 sqrt(K m)),
 *   e = exp(-zeta / sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta))      zeta < 1
 *   e = exp(-1)                                                          zeta = 1
 *   e = exp(-zeta / sqrt(zeta^2 - 1) atanh(sqrt(zeta^2 - 1) / zeta))     zeta > 1
 * (compression: damped oscillator from 0 to the maximum depth; restitution: undamped spring back,
 * so e = omega_n delta_max / v_in.) Independent of the impact speed.
 * @param K_npm  [N/m] > 0
 * @param C_nspm [N s/m] >= 0
 * @param m_kg   [kg] > 0
 * @param e      out: [-] restitution in (0, 1]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE
 */
amigo_status amigo_contact_restitution(double K_npm, double C_nspm, double m_kg, double *e);

/**
 * Damping that gives restitution @p e for stiffness @p K_npm and mass @p m_kg (inverse of
 * amigo_contact_restitution(), by bisection on zeta to 1e-12).
 * @param e      [-] in (0, 1]
 * @param C_nspm out: [N s/m]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (e outside (0,1], K or m <= 0)
 */
amigo_status amigo_contact_damping_for_restitution(double K_npm, double m_kg, double e, double *C_nspm);

/**
 * Contact forces and torques on the robot and the stick-spring rates.
 * @param p        parameters (validated)
 * @param g        geometry (validated)
 * @param terrain  the asteroid mesh's BVH
 * @param pose     pose and velocity relative to the terrain
 * @param s_A_m    [m] stick-spring displacements, AMIGO_CONTACT_MAX_POINTS x 3, A (the state)
 * @param out      result (untouched on failure)
 * @return AMIGO_OK (no point in contact), AMIGO_INFO_CONTACT (at least one), AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_contact_eval(const amigo_contact_params *p, const amigo_contact_shape *g, const amigo_bvh *terrain,
                                const amigo_contact_pose *pose, const double s_A_m[AMIGO_CONTACT_MAX_POINTS][3],
                                amigo_contact_output *out);

/**
 * Projection after an accepted step: s := its tangential part, |s| <= mu F_n / K_t, and s = 0 for
 * points out of contact. @p out must come from amigo_contact_eval() at the same state.
 * @param s_A_m [m] stick-spring displacements, updated in place
 * @return AMIGO_OK, AMIGO_ERR_NULL
 */
amigo_status amigo_contact_project(const amigo_contact_params *p, const amigo_contact_output *out,
                                   double s_A_m[AMIGO_CONTACT_MAX_POINTS][3]);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_CONTACT_H */
