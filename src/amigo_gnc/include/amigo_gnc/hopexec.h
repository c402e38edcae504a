/**
 * @file hopexec.h
 * @brief The robot's on-board hop executive: one robot's mission logic from sensed state to actuator
 *        command, shared by the batch runner (amigo_swarm mission.c) and the ROS sequencer node.
 *
 * Around the sequencer state machine (sequencer.h: IDLE -> PLAN -> ORIENT -> BURN -> COAST ->
 * TOUCHDOWN/bounces -> SETTLE -> UPRIGHT -> SCIENCE -> next site) the executive adds what flies a hop
 * on an irregular body (the paper's concept of operations; the choices are documented where they are
 * made in hopexec.c and in amigo_swarm/mission.h "Landing" / "Up-righting"):
 *  - PLAN: a leg toward the next site of the route (split at max_hop_m), aim point at the rest height
 *    over the site, a pop-up lift-off burn along the resting body +z to clear the ground, the nominal
 *    finite burn from the predicted apex by Newton shooting in the exact polyhedral field with the
 *    coast's state-transition matrix (amigo_hopexec_planner), steeper arcs when the launch would leave
 *    the cone, refused above escape_fraction of the local escape speed;
 *  - ORIENT: lift-off, then the turn to the launch attitude, re-planned every 30 s for the predicted
 *    burn-start state; BURN: re-targeted from the actual state at its start, flown along body +z;
 *  - landing in two braking stages (stage 0 against the arrival velocity down to a hover height,
 *    stage 1 along the local vertical to touchdown at ~1 mm/s), braking trims;
 *  - up-righting: mode 0 = pop-up (a lift-off burn from the tipped rest, a pulsed burn cancelling the
 *    horizontal velocity it left, then the stage-0/1 landing of the fall), mode 1 = the paper's eq 47 controller per chip axis in contact (upright.h);
 *  - site bookkeeping: landing errors, sites reached, correction hops, dropped sites.
 *
 * What it does not do: sensing (the caller gives position, velocity, attitude, rates and the contact
 * flag: truth in the batch runner, odometry and contact state in the ROS graph), the ASMC step (the
 * output names the target and whether the controller runs; the batch runner calls asmc.h in process,
 * the graph's attitude controller node does), the valves (actuators.h / the actuator bridge) and the
 * dynamics. The shape model (BVH) and the gravity model are the robot's on-board maps.
 *
 * Frames: A = asteroid_fixed (rotating at omega_AN_A about the centre of mass r_CO_A), B = body,
 * T = the target attitude frame. Quaternions scalar-last [x y z w], q_AB maps B -> A.
 *
 * Allocation only in amigo_hopexec_create (the planner's integrator); amigo_hopexec_step does not
 * allocate. Not thread-safe per object; distinct objects are independent (a shared world is read-only
 * except an optional shared field cache, see amigo_hopexec_world).
 */
#ifndef AMIGO_GNC_HOPEXEC_H
#define AMIGO_GNC_HOPEXEC_H

#include <stddef.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/field_cache.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/status.h"
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/sequencer.h"
#include "amigo_gnc/upright.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Capacity of a route (sites). */
#define AMIGO_HOPEXEC_MAX_SITES 80
/** Capacity of the landing-error list. */
#define AMIGO_HOPEXEC_MAX_HOPS 64

/** The robot's maps of its world (not owned; must outlive the executive). */
typedef struct amigo_hopexec_world {
    const amigo_polygrav *grav;   /**< exact polyhedral gravity (planning, local vertical) */
    const amigo_bvh *bvh;         /**< shape model: surface frames, altitude, normals */
    double omega_AN_A_radps[3];   /**< [rad/s] body spin, asteroid_fixed */
    double r_CO_A_m[3];           /**< [m] centre of mass, asteroid_fixed */
    /** optional linearised field shared with the caller's dynamics (the batch runner shares its robot's
     *  cache so that executive and dynamics see the same linearisation); NULL = the executive's own,
     *  re-anchored every gravity_refresh_m */
    amigo_field_cache *field_cache;
} amigo_hopexec_world;

/** Parameters (plain struct; amigo_hopexec_params_default, then override). */
typedef struct amigo_hopexec_params {
    amigo_seq_params seq;          /**< the state machine's thresholds and timers */
    amigo_upright_params upright;  /**< eq 47 controller (upright_mode 1) */
    double dt_s;                   /**< [s] step period (control = valve period), > 0 */
    double h_rest_m;               /**< [m] CoM height above the ground resting upright (-min corner z), > 0 */
    double a_T_mps2;               /**< [m/s^2] burn acceleration of the robot (all nozzles; the symmetric
                                        6-nozzle set with a failed nozzle), > 0 */
    double max_hop_m;              /**< [m] legs longer than this are split into equal hops, > 0 */
    double cone_rad;               /**< [rad] max angle of the burn from the launch normal, (0, pi/2] */
    double escape_fraction;        /**< [-] burn-end speed limit as a fraction of sqrt(2 U), (0, 1] */
    double tof_factor;             /**< [-] nominal coast f sqrt(2 D / g), > 0 */
    double popup_apex_s;           /**< [s] lift-off sized so that its apex comes this long after the start, > 0 */
    double site_tolerance_m;       /**< [m] a site is reached when the robot rests within this, > 0 */
    int max_correction_hops;       /**< [-] correction hops per site before moving on, >= 0 */
    int upright_mode;              /**< 0 = pop-up (lift-off + braked fall), 1 = eq 47 in contact */
    double gravity_refresh_m;      /**< [m] re-anchoring distance of the executive's own field cache, >= 0 */
    double hover_height_m;         /**< [m] stage-0 braking ends this high above the rest height, >= 0
                                        (default 10 m: the attitude turns upright while the robot falls) */
    double replan_near_s;          /**< [s] ORIENT re-plan period once the attitude error is below twice the
                                        orient tolerance (30 s before), > 0; default 30 s (2 s lets a
                                        converged attitude follow the rising pop-up's prediction) */
    int aim_at_hover;              /**< [-] 1 = the ballistic arc aims at the hover point over the site
                                        along the local vertical (the braking stops the robot there; in
                                        the ideal-attitude plant of test_hopexec this takes the landing
                                        error from ~6 m to < 2.5 m), 0 = at the rest point (default: with
                                        the full contact dynamics and the ASMC the default swarm reaches
                                        12/12 sites this way and only 5/12 with 1 as tuned today - open) */
    /* up-righting pop-up (upright_mode 0; hopexec.c "Up-righting pop-up"): lift-off along the tipped body
     * +z, a pulsed burn that cancels the horizontal velocity the tipped lift-off left, the hop's landing */
    double upright_flight_s;       /**< [s] the up-righting lift-off is sized for this ballistic flight after
                                        it (flat-ground estimate from the vertical component of the tipped
                                        thrust), > 0; default 350 s (the ASMC turns ~1.5 rad in ~320 s, and
                                        the chip's +z thrust while it turns lengthens the flight) */
    double upright_liftoff_max_s;  /**< [s] longest up-righting lift-off (also when the tipped thrust can
                                        hardly lift the robot), >= 10; default 250 s (a tipped lift-off of
                                        t_l throws the robot a_T t_l sin(tilt) sideways: 3.6 cm/s at 250 s) */
    double upright_cancel_rad;     /**< [rad] cancel attitude: the local vertical tilted by this against the
                                        horizontal velocity, in (0, pi/2); default 50 deg (0.8727 rad): a
                                        larger tilt brakes faster (a_T sin) and climbs less (a_T cos - g > 0
                                        still with 6 nozzles on Itokawa); the turn grows only as its sqrt
                                        (30 deg: 0.037 m/s took 410 s and climbed 10 m) */
    double upright_align_rad;      /**< [rad] the cancel burn fires while the attitude error is below this
                                        (1.5 x once firing), > 0; default 0.1 rad */
    double upright_cancel_mps;     /**< [m/s] the cancel burn ends when the horizontal velocity along its
                                        initial direction is below this (none below it), > 0; default 1e-3 */
    double upright_cancel_track_rad; /**< [rad] the cancel direction follows the horizontal velocity while it is
                                        above 3 upright_cancel_mps, moved when it turned by more than this,
                                        >= 0 (0 = fixed at the start); default 3 deg (0.0524 rad) */
    int upright_cancel_reaims;     /**< [-] new cancel attitudes against the horizontal velocity left across
                                        the first one when above 3 upright_cancel_mps, >= 0; default 0 (the
                                        chip's thrust during the new turn adds ~1 cm/s: 2 re-aims took a
                                        5 mm/s residual to 27 mm/s in default_swarm) */
    int touchdown_attitude_off;    /**< [-] 1 = no attitude control at all (chip and wheel) after the first
                                        touchdown of a landing until the next lift-off (default): the wheel's
                                        flight momentum (~6e-5 N m s), dumped by the ASMC at up to 1.1e-5 N m
                                        into a robot resting on an edge, rolled it over (itokawa_figure9:
                                        2 up-rightings -> 0, default_swarm amigo2: 1 -> 0); 0 = the chip's
                                        x/y quiet, the wheel working (the former behaviour) */
} amigo_hopexec_params;

/** What the robot senses at the start of a step (SI, frames as named). */
typedef struct amigo_hopexec_input {
    double t_s;                    /**< [s] time */
    double r_BO_A_m[3];            /**< [m] CoM position, asteroid_fixed (sensed: truth or odometry) */
    double r_nav_A_m[3];           /**< [m] CoM position the planning uses (navigation belief: the
                                        mothership's track, or r_BO_A_m) */
    double v_BO_A_mps[3];          /**< [m/s] CoM velocity relative to A, asteroid_fixed */
    double q_AB[4];                /**< [-] attitude, body -> asteroid_fixed */
    double omega_BA_B_radps[3];    /**< [rad/s] body rate relative to A, body frame */
    int in_contact;                /**< [-] in contact with the ground now */
    int contact_seen;              /**< [-] any contact since the previous step (bounces shorter than a step) */
    double propellant_kg;          /**< [kg] propellant left */
} amigo_hopexec_input;

/** Command of one step. The caller runs the ASMC when attitude_active (after an amigo_asmc_reset when
 *  asmc_reset), with q_AT as the target, and zeroes its x/y torque when xy_quiet. */
typedef struct amigo_hopexec_output {
    amigo_actuators_mode mode;     /**< OFF, HOP_BURN (all nozzles: burns, lift-offs, braking), or ATTITUDE
                                        (when attitude_active or torque_direct) */
    int attitude_active;           /**< [-] run the ASMC toward q_AT this step (never in contact) */
    double q_AT[4];                /**< [-] target attitude (valid when have_target) */
    int have_target;               /**< [-] q_AT is set (also for display when the controller is off) */
    int asmc_reset;                /**< [-] restart the ASMC's adaptation before this step */
    int xy_quiet;                  /**< [-] x/y chip torque to zero (after a touchdown), the wheel still works */
    int torque_direct;             /**< [-] u_B_nm is the command (upright_mode 1, eq 47 in contact) */
    double u_B_nm[3];              /**< [N m] direct torque command, body frame */
    amigo_seq_state_id state;      /**< [-] sequencer state after the step */
    int event;                     /**< [-] a transition happened (seq_event valid) */
    amigo_seq_event seq_event;     /**< the transition */
    int landed;                    /**< [-] a landing was booked this step (the robot is at rest after a hop) */
} amigo_hopexec_output;

/** Bookkeeping of the robot's route. */
typedef struct amigo_hopexec_stats {
    size_t sites_planned;          /**< [-] sites in the route */
    size_t sites_reached;          /**< [-] sites where it came to rest within site_tolerance_m */
    size_t hops;                   /**< [-] hops launched (incl. corrections) */
    size_t n_landing;              /**< [-] entries in landing_errors_m */
    double landing_errors_m[AMIGO_HOPEXEC_MAX_HOPS]; /**< [m] rest point to the hop's aim point */
    size_t uprighting_events;      /**< [-] up-righting manoeuvres started */
    size_t bounces;                /**< [-] bounces over all landings */
    int done;                      /**< [-] route finished */
    int failed;                    /**< [-] the sequencer faulted */
} amigo_hopexec_stats;

/** What the executive sensed and targets (for telemetry, plots and the caller's stepping choices). */
typedef struct amigo_hopexec_status {
    amigo_seq_state_id state;      /**< [-] sequencer state */
    double altitude_m;             /**< [m] CoM signed distance to the surface */
    double speed_mps;              /**< [m/s] |v| relative to A */
    double rate_radps;             /**< [rad/s] |omega_BA| */
    double tilt_rad;               /**< [rad] body +z to the local surface normal */
    double att_error_rad;          /**< [rad] attitude error to the current target (0 without one) */
    int have_target;               /**< [-] q_AT valid */
    double q_AT[4];                /**< [-] current target attitude */
    size_t site_index;             /**< [-] next site of the route (== n_sites when done) */
    int braking;                   /**< [-] a braking burn is running */
    int land_stage;                /**< [-] 0 = against the arrival velocity, 1 = final vertical descent */
} amigo_hopexec_status;

/** Event text callback (one line, no newline). */
typedef void (*amigo_hopexec_event_fn)(void *user, double t_s, const char *text);

/** Opaque executive. */
typedef struct amigo_hopexec amigo_hopexec;

/** Defaults (the batch runner's scenario defaults, amigo_swarm scenario.h): sequencer/upright defaults,
 *  dt 0.5 s, max hop 80 m, cone 0.7 rad, escape fraction 0.7, tof factor 2, pop-up apex 300 s, site
 *  tolerance 5 m, 2 corrections, pop-up up-righting, refresh 0.5 m, hover 10 m (arc aimed at the rest point), ORIENT re-plan every 30 s, up-righting pop-up flight 350 s
 *  (lift-off <= 250 s), cancel tilt 50 deg, alignment 0.1 rad, cancelled below 1 mm/s (direction tracked, 3 deg hysteresis; no re-aim), attitude control off after a touchdown; h_rest_m and a_T_mps2 must be set
 *  by the caller (0 here: invalid). */
amigo_hopexec_params amigo_hopexec_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE or AMIGO_ERR_PARAM (a field out of its range). */
amigo_status amigo_hopexec_params_validate(const amigo_hopexec_params *p);

/**
 * Create an executive for one robot with its route.
 * @param p       parameters (copied; validated)
 * @param world   maps (copied; the pointed-to models must outlive the executive)
 * @param n_sites number of sites, <= AMIGO_HOPEXEC_MAX_SITES (0: the sequencer goes to DONE)
 * @param sites_A_m [m] sites on the surface, asteroid_fixed (projected onto the mesh here)
 * @param out     the executive
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (too many sites),
 *         AMIGO_ERR_NOMEM, or the surface / integrator error.
 */
amigo_status amigo_hopexec_create(const amigo_hopexec_params *p, const amigo_hopexec_world *world, size_t n_sites,
                                  const double sites_A_m[][3], amigo_hopexec **out);

/** Free (NULL is a no-op). */
void amigo_hopexec_destroy(amigo_hopexec *x);

/** Event text callback (NULL = none). @return AMIGO_OK or AMIGO_ERR_NULL (x). */
amigo_status amigo_hopexec_set_event_callback(amigo_hopexec *x, amigo_hopexec_event_fn fn, void *user);

/** 1 when the next step will plan a leg (the caller can refresh its navigation belief first). */
int amigo_hopexec_wants_plan(const amigo_hopexec *x);

/**
 * One step: sense, plan when due, the sequencer, the hop/landing/up-righting logic, the command.
 * @return AMIGO_OK, AMIGO_INFO_EVENT (a transition; out->seq_event), AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 *         (an input field), or a surface-query error (outputs untouched on error).
 */
amigo_status amigo_hopexec_step(amigo_hopexec *x, const amigo_hopexec_input *in, amigo_hopexec_output *out);

/** @return AMIGO_OK or AMIGO_ERR_NULL. */
amigo_status amigo_hopexec_stats_get(const amigo_hopexec *x, amigo_hopexec_stats *out);
/** @return AMIGO_OK or AMIGO_ERR_NULL. */
amigo_status amigo_hopexec_status_get(const amigo_hopexec *x, amigo_hopexec_status *out);
/** Route after projection. @return AMIGO_OK or AMIGO_ERR_NULL. */
amigo_status amigo_hopexec_route(const amigo_hopexec *x, size_t *n_sites, double sites_A_m[][3]);

/* ------------------------------------------------------------------ field helpers */

/**
 * The executive's linearised field on @p grav (field_cache.h Taylor cache re-anchored when the point
 * moved more than @p refresh_m, 0 = at every update; fallback factor 1e6: the Taylor model holds over a
 * whole step however far it goes). The batch runner's robot dynamics use the same cache.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (refresh_m < 0), or
 *         amigo_field_cache_init's error
 */
amigo_status amigo_hopexec_field_cache_init(const amigo_polygrav *grav, double refresh_m, amigo_field_cache *c);

/**
 * Effective gravity (polyhedral gravity + centrifugal of the spin) at @p r_A_m, exact.
 * @param U_m2ps2 [m^2/s^2] optional: the gravitational potential there (NULL = not wanted)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, or amigo_polygrav_eval's error
 */
amigo_status amigo_hopexec_g_eff(const amigo_hopexec_world *w, const double r_A_m[3], double g_eff_A_mps2[3],
                                 double *U_m2ps2);

/* ------------------------------------------------------------------ burn planner */

/** Result of a burn re-targeting. */
typedef struct amigo_hopexec_burn_plan {
    double burn_dir_A[3];      /**< [-] unit thrust direction, asteroid_fixed */
    double burn_s;             /**< [s] burn duration at full thrust */
    double dv_A_mps[3];        /**< [m/s] burn vector a_T burn_s burn_dir */
    double tof_s;              /**< [s] coast time after the burn */
    double landing_A_m[3];     /**< [m] predicted CoM position at burn_s + tof_s */
    double landing_v_A_mps[3]; /**< [m/s] predicted velocity relative to A there */
    double miss_m;             /**< [m] |landing - aim| of the last propagation */
    double speed_ratio;        /**< [-] burn-end speed / sqrt(2 U) at the start */
    int iterations;            /**< [-] Newton iterations */
} amigo_hopexec_burn_plan;

/** Finite-burn shooting planner (opaque; owns an RK4 integrator of the 42-state orbit + STM). */
typedef struct amigo_hopexec_planner amigo_hopexec_planner;

/**
 * @param world  the field (grav, omega, centre of mass; bvh and field_cache unused)
 * @param h_s    [s] RK4 step of the planning propagation, > 0
 * @param refresh_m [m] re-anchoring distance of the planner's linearised field, >= 0
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE, AMIGO_ERR_NOMEM
 */
amigo_status amigo_hopexec_planner_create(const amigo_hopexec_world *world, double h_s, double refresh_m,
                                          amigo_hopexec_planner **out);
void amigo_hopexec_planner_destroy(amigo_hopexec_planner *pl);

/**
 * Burn re-targeting: from (r0, v0) the burn vector w (a_T along w/|w| for |w|/a_T s) so that the CoM
 * reaches @p aim_A_m a coast of @p tof_s after the burn; Newton on the coast STM (exact H), seeded with
 * the constant-gravity solution, steps limited to half |w|.
 * @param h_s [s] propagation step; @param tol_m [m] convergence; @param max_iter Newton iterations
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE, AMIGO_ERR_CONVERGENCE (miss
 *         above 50 tol_m), AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_hopexec_plan_burn(amigo_hopexec_planner *pl, const double r0_A_m[3], const double v0_A_mps[3],
                                     const double aim_A_m[3], double a_T_mps2, double tof_s, double h_s,
                                     double tol_m, int max_iter, amigo_hopexec_burn_plan *out);

#ifdef __cplusplus
}
#endif

#endif
