/**
 * @file planner.h
 * @brief Hop planner (paper "Ballistic hopping", eq 1, Figure 9): single hops between surface points
 *        of a polyhedral asteroid in the rotating frame by Newton shooting on the state transition
 *        matrix, with the launch flown as a FINITE burn, the time of flight chosen for least
 *        propellant, and routes through waypoints split into hops no longer than a maximum length.
 *
 * Frames and units: A = asteroid_fixed (the shape file's frame, rotating at omega_AN about +z through
 * the centre of mass C), positions r_PO_A [m] from the file origin O, velocities relative to A [m/s].
 * Dynamics: amigo_dynamics/orbit.h (eq 1 with d omega/dt = 0), gravity: the exact constant-density
 * polyhedron (polygrav.h), surface queries: surface.h.
 *
 * ## Single impulsive hop (amigo_planner_ballistic)
 * From r0 (on the surface) with velocity v0, reach r_t at time tof: F(v0) = r(tof; v0) - r_t = 0.
 * Newton: dF/dv0 = Phi_rv(tof), the upper-right 3x3 block of the 6x6 STM from the variational
 * equations dPhi/dt = A Phi, A = [[0, I], [H + |w|^2 I - w w^T, -2 [w x]]] with the exact gravity
 * gradient H of the polyhedron (no finite differences). Steps are limited to max_step_frac |v0|.
 *
 * ## Finite burn (amigo_planner_hop_plan) — what is flown
 * The robot starts AT REST in A on the surface at r0. All 8 nozzles fire at full thrust
 * thrust_N (= 8 x 30 uN) along body +z. The attitude controller aligns body +z with the burn
 * direction u BEFORE the burn (not modelled: the robot sits on the surface meanwhile) and holds it
 * CONSTANT IN asteroid_fixed during the burn (a body rate equal to the asteroid's spin, 1.4e-4 rad/s
 * on Itokawa, which the ASMC holds). Thrust acceleration a_T(t) = thrust_N / m(t) u, with
 * m(t) = mass_kg - mdot t, mdot = thrust_N / (isp_s g0) (mass_flow = 1) or m = mass_kg (mass_flow = 0).
 * The burn arc is integrated (no impulse approximation), then the coast arc, to the landing: the first
 * downward crossing of the surface (signed distance root, surface.h).
 * Unknowns w = burn_s u (3 values: direction and duration), coast time t_c fixed: the three landing
 * conditions r(burn_s + t_c) = r_t are solved by Newton with the Jacobian
 *   dr_f/du = Phi_c S_u (rows r),  dr_f/dburn_s = Phi_c f_burn(x_b) (rows r),
 *   dr_f/dw = dr_f/du (I - u u^T) / burn_s + dr_f/dburn_s u^T,
 * where S_u (6x3) integrates the burn-arc sensitivity equations S' = A S + [0; |a_T| I] with the same
 * exact A, and Phi_c is the coast STM (both carried as 4 sensitivity columns through one integration
 * per arc; the burn arc is integrated in normalised time tau = t / burn_s so that d/dburn_s is a column
 * too). The initial guess is the impulsive solution (on the static surrogate below) for the impulsive
 * tof: u = v0/|v0|, burn_s = |v0| m / thrust_N, t_c = tof - burn_s / 2.
 *
 * ## Gravity model inside the Newton iterations (fast mode, `fast = 1`, default)
 * One exact polyhedron evaluation of the 49152-face Itokawa model costs ~3 ms, a propagation with
 * the STM ~200 of them: Newton directly on the exact field takes seconds. In fast mode the shooting
 * runs on the exact field LINEARISED ABOUT A REFERENCE PATH ("tube"):
 *   g(r, t) = g_pm(r) + dg(t) + dH(t) (r - r_ref(t)),  H(r, t) = H_pm(r) + dH(t),
 * g_pm/H_pm a point mass GM at C softened (Plummer, length 0.3 x the volume-equivalent radius, so
 * that trial paths crossing the body stay finite), dg = g_exact - g_pm and dH = H_exact - H_pm sampled by a batched
 * exact evaluation (amigo_polygrav_eval_batch) at nodes along the reference path (Chebyshev-clustered
 * in time on the burn and on the coast), dg interpolated in time by cubic Hermite (derivative
 * dH v_ref), dH and r_ref piecewise (linear / cubic Hermite). After each Newton solve the nodes are
 * re-sampled on the new path and Newton is re-run (within a trust region of 30 % of the unknowns per
 * pass: the tube is accurate only near its path), until the landing on the re-sampled model moves
 * less than tube_tol_m; if it does not settle in max_tube_iter passes, Newton runs on the exact field
 * from the initial guess (slow, robust). The first pass runs on a static surrogate (below). At the
 * fixed point the model equals the exact field (and its exact gradient) along the flown path. The
 * plan is then CHECKED with the exact field (verify = 1): the burn arc and the coast arc are
 * re-propagated by amigo_dynamics' orbit propagator (amigo_orbit_prop_*, exact field, rtol/atol, impact
 * root on the signed distance: the code `./amigo propagate --stop-on-impact` runs), advanced in steps
 * of terrain_sample_s for the terrain test,
 * and the landing point, error and terrain clearance reported come from that exact propagation; when
 * its landing error exceeds land_tol_m, a Newton correction with the tube Jacobian is applied and the
 * plan re-checked (at most max_polish times). fast = 0 runs Newton on the exact field directly.
 *
 * ## Constraints and refusals
 * - Cone: the launch velocity (impulsive) / the burn direction (finite) within cone_half_angle_rad
 *   of the outward surface normal at r0; and the thrust must lift the robot off: a_T.n > -g_eff.n.
 *   Violated -> AMIGO_ERR_UNREACHABLE.
 * - Escape guard (documented choice). A converged plan lands by construction; the guard refuses
 *   plans flown so fast that a small dispersion could leave the body. The state after the burn
 *   (impulsive: at launch) must satisfy |v_N| <= escape_speed_frac sqrt(2 U(r)) with the INERTIAL
 *   velocity v_N = v + w x (r - r_C): the local two-body escape speed, with margin (default 0.9,
 *   i.e. inertial two-body energy 1/2 v_N^2 - U <= -0.19 U < 0). Using the inertial speed makes
 *   the guard direction-aware (prograde hops at Bennu's equator start with w x r = 0.11 m/s).
 *   Optional stricter test (jacobi_guard = 1): in the rotating frame the Jacobi integral
 *   C_J = 1/2 |v|^2 - 1/2 |w x (r - r_C)|^2 - U is conserved after the burn, and a robot with C_J below
 *   the value C_crit of the zero-velocity surface through the body's lowest saddle (equilibrium)
 *   point cannot leave the region around the body. C_crit is computed once in amigo_planner_create()
 *   (only when jacobi_guard = 1: it costs ~240 exact evaluations, 0.15-0.4 s on the 49152-face model)
 *   as min over azimuths (n_crit_azimuths rays from C in the equatorial plane z = z_C) of the max
 *   along the ray of V_eff = -U - 1/2 |w x (r - r_C)|^2 (exact polyhedron, parabolic refinement), and
 *   the local Jacobi escape speed is v_esc_J(r) = sqrt(2 (C_crit + U(r) + 1/2 |w x (r - r_C)|^2));
 *   jacobi_guard = 1 also requires |v| <= escape_speed_frac v_esc_J. (Itokawa's surface lies below
 *   C_crit; much of Bennu's surface is already above it at rest — C_crit -0.0243 m^2/s^2 against
 *   ~-0.0225 at rest at mid latitudes — so there the test refuses every hop and is off by default.)
 *   Violations -> AMIGO_ERR_ESCAPE.
 * - Terrain: the flown (exact) path sampled every terrain_sample_s seconds: every sample except those
 *   within terrain_end_m of launch or landing must be above the surface by terrain_clearance_m, and
 *   no chord between consecutive samples may hit the mesh (ray cast); the first surface crossing must
 *   be the target (a crossing more than terrain_end_m from it, before the planned coast time, is a
 *   hit): AMIGO_ERR_TERRAIN. The burn arc is checked the same way (and must not cross the surface).
 *   Without verify the same test runs on the Newton model's path sampled at the tube nodes.
 * - Actuators: burn_s <= burn_max_s and propellant <= propellant_kg, else AMIGO_ERR_UNREACHABLE.
 * - Newton not converged in max_iter -> AMIGO_ERR_CONVERGENCE.
 *
 * ## Time of flight (amigo_planner_hop with tof_s = 0, amigo_planner_dv_trade)
 * The impulsive Delta-v |v0| as a function of tof is computed on a STATIC surrogate (the exact
 * field's affine expansions g(p) + H(p) (r - p) about the launch and target points p lifted 1 m along
 * their normals, blended linearly by the position along the chord: two exact evaluations per hop,
 * then cheap; it is also the model of the first tube pass) for n_tof_scan log-spaced tofs in [tof_min_frac, tof_max_frac] x sqrt(2 d / g)
 * (d the hop length, g the local gravity), constraints (cone, escape) checked per tof; the feasible
 * minimum is refined by golden-section search. When the plan at that tof fails a check of the flown
 * path (terrain, cone/actuators of the finite burn, convergence), up to AMIGO_PLANNER_TOF_FALLBACKS
 * other feasible scan tofs are tried by increasing Delta-v (e.g. a higher lob over a ridge); the first
 * failure is returned when none passes. The chosen tof is then flown with the finite burn
 * (which needs the impulsive Delta-v plus a gravity loss, ~15-20 % for these minute-long burns,
 * reported as dv_mps = integral of |a_T|). The least-propellant tof is thus the least-IMPULSIVE-Delta-v
 * tof on the surrogate (a documented approximation: the curve is flat near its minimum).
 *
 * ## Routes (amigo_planner_route)
 * Points [start, via..., goal] are projected onto the surface (closest point, reported); each
 * segment longer than max_hop_m is split into ceil(d / max_hop_m) hops at points of the chord
 * projected onto the surface; every hop is planned as above, starting at rest where the previous one
 * was aimed (the target, not the predicted landing).
 *
 * All functions return amigo_status; outputs are untouched on failure. The planner context
 * allocates only in amigo_planner_create(); it is not thread-safe (one planner per thread).
 */
#ifndef AMIGO_GNC_PLANNER_H
#define AMIGO_GNC_PLANNER_H

#include <stddef.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/status.h"
#include "amigo_dynamics/surface.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Standard gravity for Isp [m/s^2]. */
#define AMIGO_PLANNER_G0 9.80665
/** Other scan tofs tried (by increasing Delta-v) when the least-propellant one fails a check. */
#define AMIGO_PLANNER_TOF_FALLBACKS 4
/** Largest number of tube nodes (burn + coast). */
#define AMIGO_PLANNER_MAX_NODES 256

/** Planner parameters (SI). Start from amigo_planner_params_default(), set period_s; validate. */
typedef struct amigo_planner_params {
    /* body */
    double period_s;             /**< [s] spin period about +z of A, > 0 (no silent default: 0 must be set) */
    /* robot (assumed values, NOTES.md "The robot"; programs set mass_kg from urdf/amigo.urdf, e.g. amigo_hop) */
    double thrust_N;             /**< [N] total burn thrust, 8 nozzles x 30 uN = 2.4e-4, > 0 */
    double mass_kg;              /**< [kg] robot mass at the start of the burn, > 0 (default: the URDF robot's 1.06546,
                                       amigo_robot_params_default().mass_kg) */
    double isp_s;                /**< [s] specific impulse (assumed 60, sublimate cold gas), > 0 */
    int mass_flow;               /**< [-] 1: m(t) = m0 - mdot t during the burn; 0: constant mass */
    double propellant_kg;        /**< [kg] propellant available per hop, > 0 (assumed 0.010) */
    double burn_max_s;           /**< [s] longest burn allowed, > 0 (default 3600) */
    /* constraints */
    double cone_half_angle_rad;  /**< [rad] launch/burn direction within this of the normal, (0, pi/2) (default 60 deg) */
    double escape_speed_frac;    /**< [-] inertial speed <= this x sqrt(2U) (and, with jacobi_guard, speed <= this x v_esc_J), (0, 1] (default 0.9) */
    int jacobi_guard;            /**< [-] 1: also apply the Jacobi test (see file comment); default 0 */
    double terrain_clearance_m;  /**< [m] minimum altitude along the path away from the ends, >= 0 (default 0.05) */
    double terrain_end_m;        /**< [m] samples within this of launch or landing are exempt, >= 0 (default 2) */
    double terrain_sample_s;     /**< [s] sampling of the exact path for the terrain test, > 0 (default 10) */
    /* numerics */
    double land_tol_m;           /**< [m] accepted landing error of the exact check, > 0 (default 0.05) */
    double newton_tol_m;         /**< [m] Newton miss tolerance on the model, > 0 (default 1e-4) */
    int max_iter;                /**< [-] Newton iterations per solve, >= 1 (default 30) */
    double max_step_frac;        /**< [-] Newton step limit relative to the unknowns, > 0 (default 0.5) */
    double rtol;                 /**< [-] CVODE rtol of the planner's arcs and the exact check (default 1e-10) */
    double atol;                 /**< [m, m/s] CVODE atol (default 1e-10) */
    int fast;                    /**< [-] 1: tube model in Newton (see file comment); 0: exact field */
    int n_nodes_burn;            /**< [-] tube nodes on the burn, >= 2 (default 12) */
    int n_nodes_coast;           /**< [-] tube nodes on the coast, >= 2 (default 48) */
    double tube_tol_m;           /**< [m] tube fixed-point tolerance on the landing, > 0 (default 2e-3) */
    int max_tube_iter;           /**< [-] tube re-samplings, >= 1 (default 16) */
    int verify;                  /**< [-] 1: exact re-propagation check of every plan (default 1) */
    int max_polish;              /**< [-] exact-check corrections, >= 0 (default 2) */
    /* time of flight */
    double tof_min_frac;         /**< [-] tof scan lower bound / sqrt(2 d / g), > 0 (default 0.35) */
    double tof_max_frac;         /**< [-] tof scan upper bound / sqrt(2 d / g), > tof_min_frac (default 2.5) */
    int n_tof_scan;              /**< [-] scan points, >= 3 (default 12) */
    /* routes */
    double max_hop_m;            /**< [m] longest single hop (chord length), > 0 (default 150) */
    int n_crit_azimuths;         /**< [-] rays for C_crit, >= 4 (default 24) */
} amigo_planner_params;

/** @return the defaults listed in amigo_planner_params (period_s = 0: must be set). */
amigo_planner_params amigo_planner_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (any field out of its documented range or not finite) */
amigo_status amigo_planner_params_validate(const amigo_planner_params *p);

/** The planner: references the gravity model and the surface tree (they must outlive it), CVODE workspaces. */
typedef struct amigo_planner amigo_planner;

/**
 * Create a planner (allocates; with jacobi_guard = 1 computes C_crit with the exact field, see the file
 * comment).
 * @param p   validated parameters (copied)
 * @param g   exact gravity of the mesh (density set for the body's GM)
 * @param b   surface tree of the same mesh
 * @param out new planner (written only on success)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM, AMIGO_ERR_NOMEM, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_create(const amigo_planner_params *p, const amigo_polygrav *g, const amigo_bvh *b,
                                  amigo_planner **out);

/** Release (NULL-safe). */
void amigo_planner_destroy(amigo_planner *pl);

/** @return [m^2/s^2] C_crit, the Jacobi value of the lowest saddle (NAN for NULL or when the planner
 *  was created with jacobi_guard = 0). */
double amigo_planner_jacobi_crit(const amigo_planner *pl);

/**
 * Local Jacobi escape speed v_esc_J(r) = sqrt(2 (C_crit + U + 1/2 |w x (r - r_C)|^2)) (0 when negative).
 * @param r_PO_A_m [m] point, A; @param v_mps out [m/s]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_STATE (created with jacobi_guard = 0)
 */
amigo_status amigo_planner_escape_speed(const amigo_planner *pl, const double r_PO_A_m[3], double *v_mps);

/**
 * Project a point onto the surface (closest point).
 * @param r_PO_A_m [m] any point, A; @param out closest surface point with normal
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_planner_project(const amigo_planner *pl, const double r_PO_A_m[3], amigo_surface_point *out);

/** An impulsive (ballistic) single hop. */
typedef struct amigo_planner_ballistic_result {
    double launch_A_m[3];     /**< [m] launch point on the surface, A */
    double target_A_m[3];     /**< [m] target point on the surface, A */
    double v0_A_mps[3];       /**< [m/s] launch velocity relative to A */
    double tof_s;             /**< [s] time of flight */
    double dv_mps;            /**< [m/s] |v0| */
    double cone_angle_rad;    /**< [rad] angle between v0 and the launch normal */
    double escape_ratio;      /**< [-] |v0 + w x (r0 - r_C)| / sqrt(2 U(r0)) */
    double miss_m;            /**< [m] |r(tof) - target| on the Newton model */
    int iterations;           /**< [-] Newton iterations (summed over tube passes) */
} amigo_planner_ballistic_result;

/**
 * Impulsive single hop for a given time of flight (deliverable 1: the Lambert-type shooting problem).
 * The points are projected onto the surface first. The result is on the Newton model (fast: the
 * tube about the converged path; see file comment); no exact check.
 * @param r0_PO_A_m [m] launch (projected), A; @param rt_PO_A_m [m] target (projected), A
 * @param tof_s [s] > 0
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (tof <= 0, coincident points),
 *         AMIGO_ERR_CONVERGENCE, AMIGO_ERR_UNREACHABLE (cone), AMIGO_ERR_ESCAPE, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_ballistic(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                     double tof_s, amigo_planner_ballistic_result *out);

/** A planned finite-burn hop (one leg of a route). */
typedef struct amigo_planner_hop {
    double launch_A_m[3];           /**< [m] launch point on the surface (robot at rest), A */
    double launch_n_A[3];           /**< [-] outward normal at the launch point, A */
    double target_A_m[3];           /**< [m] target point on the surface, A */
    double burn_dir_A[3];           /**< [-] unit thrust direction, constant in A during the burn */
    double burn_s;                  /**< [s] burn duration at full thrust */
    double burn_end_r_A_m[3];       /**< [m] position at burn end (exact burn propagation when verify), A */
    double burn_end_v_A_mps[3];     /**< [m/s] velocity relative to A at burn end */
    double tof_s;                   /**< [s] coast time from burn end to landing (first surface crossing) */
    double landing_A_m[3];          /**< [m] landing point (exact propagation when verify; else model), A */
    double landing_error_m;         /**< [m] |landing - target| */
    double dv_mps;                  /**< [m/s] integral of |a_T| over the burn (rocket equation with mass flow) */
    double propellant_kg;           /**< [kg] thrust_N burn_s / (isp_s g0) */
    double impulsive_dv_mps;        /**< [m/s] Delta-v of the impulsive solution (initial guess) */
    double impulsive_tof_s;         /**< [s] its time of flight */
    double jacobi_m2ps2;            /**< [m^2/s^2] C_J after the burn */
    double escape_ratio;            /**< [-] inertial speed / sqrt(2U) at burn end */
    double min_clearance_m;         /**< [m] smallest altitude of the checked samples (NAN when none) */
    int verified;                   /**< [-] 1 when landing comes from the exact propagation */
    int iterations;                 /**< [-] Newton iterations in all */
} amigo_planner_hop;

/**
 * Plan a finite-burn hop from rest at r0 (projected onto the surface) to rt (projected).
 * @param tof_s [s] impulsive time of flight to use (> 0), or 0: chosen for least propellant
 * @param out   the plan
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (tof < 0, coincident points),
 *         AMIGO_ERR_CONVERGENCE, AMIGO_ERR_UNREACHABLE (cone, lift-off, burn or propellant limit, no
 *         feasible tof), AMIGO_ERR_ESCAPE, AMIGO_ERR_TERRAIN, AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_hop_plan(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                    double tof_s, amigo_planner_hop *out);

/** One point of the Delta-v against time-of-flight trade. */
typedef struct amigo_planner_trade_point {
    double tof_s;     /**< [s] impulsive time of flight */
    double dv_mps;    /**< [m/s] impulsive Delta-v (NAN when that tof has no solution) */
    amigo_status status; /**< AMIGO_OK, or why this tof is infeasible (UNREACHABLE cone, ESCAPE, CONVERGENCE) */
} amigo_planner_trade_point;

/**
 * Delta-v against tof on the static surrogate (see file comment) for n log-spaced tofs in
 * [tof_min_s, tof_max_s] (both 0: the default scan range of the hop).
 * @param n   number of points, >= 2 (capacity of @p out)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (n < 2, bad bounds, coincident points),
 *         AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_dv_trade(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                    double tof_min_s, double tof_max_s, size_t n, amigo_planner_trade_point *out);

/**
 * Plan a route through points[0] (start), points[1..n_points-2] (waypoints), points[n_points-1]
 * (goal), splitting segments longer than max_hop_m.
 * @param n_points     >= 2
 * @param points_A_m   [m] 3 n_points coordinates, A (any points: projected)
 * @param tof_s        [s] impulsive tof for every hop, or 0 (least propellant per hop)
 * @param projected_A_m out [m] 3 n_points: the projections of the points (may be NULL)
 * @param max_legs     capacity of @p legs
 * @param legs         out: the hops in order
 * @param n_legs       out: number of hops
 * @param failed_leg   out (may be NULL): index of the hop that failed (when the status is < 0), else -1
 * On a planning failure legs[0 .. failed_leg-1] hold the hops planned before it (n_legs untouched).
 * @return as amigo_planner_hop_plan(), plus AMIGO_ERR_CAPACITY (more hops than max_legs; checked
 *         before planning), AMIGO_ERR_RANGE (n_points < 2, tof < 0, consecutive points projecting onto
 *         the same surface point)
 */
amigo_status amigo_planner_route(amigo_planner *pl, size_t n_points, const double *points_A_m, double tof_s,
                                 double *projected_A_m, size_t max_legs, amigo_planner_hop *legs, size_t *n_legs,
                                 int *failed_leg);

/**
 * Predicted path of a planned hop (burn then coast, exact field), n samples evenly spaced in time from
 * launch to landing (for nav_msgs/Path).
 * @param n       >= 2; @param t_s out [s] n times from launch; @param r_A_m out [m] 3n positions, A
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (n < 2), AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_hop_path(amigo_planner *pl, const amigo_planner_hop *hop, size_t n, double *t_s,
                                    double *r_A_m);

/**
 * Exact re-propagation of a planned hop's burn from rest (the thrust as in the file comment) with
 * amigo_orbit_propagate: the burn-end state.
 * @param r0_PO_A_m [m] start (at rest), A; @param burn_dir_A [-] direction (normalised here), A
 * @param burn_s [s] > 0; @param r_A_m out [m]; @param v_A_mps out [m/s] relative to A
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (zero direction, burn_s <= 0),
 *         AMIGO_ERR_TERRAIN (the burn arc crosses the surface downwards), AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_planner_fly_burn(amigo_planner *pl, const double r0_PO_A_m[3], const double burn_dir_A[3],
                                    double burn_s, double r_A_m[3], double v_A_mps[3]);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_PLANNER_H */
