/**
 * @file mission.h
 * @brief The batch mission runner's core: a scenario (scenario.h) flown through the C cores in one
 *        process, all robots stepped together at a fixed outer step (lockstep), deterministic (same
 *        scenario and seed -> the same numbers, bit for bit).
 *
 * Per robot, the hop sequence is the sequencer's state machine (amigo_gnc/sequencer.h):
 * idle -> plan -> orient -> burn -> coast (ASMC, asmc.h, through the actuator bridge, actuators.h)
 * -> touchdown and bounces -> settle on the regolith contact -> upright if tipped -> science dwell
 * -> next site. The plant is amigo_dynamics/robot.h (translation in the rotating frame, gyrostat
 * attitude with the wheel, 8 nozzles, gravity-gradient torque, penalty contact with stick friction
 * on the mesh through the BVH), integrated by integrator.h RK4 over each outer step with the
 * actuator commands held (zero-order hold, the valve period = the outer step): a coarse step
 * (h_flight_s) when no part of the robot can reach the terrain within the step, a fine one
 * (h_contact_s) otherwise; the integrator is reset at every outer step (every command change is a
 * discontinuity).
 *
 * The robot's mission logic (everything below from "Launch attitude" to "Landing" and the site
 * bookkeeping) is the on-board hop executive amigo_gnc/hopexec.h, one per robot, the same object the
 * ROS sequencer node runs: this runner gives it the true state (or the navigation belief for planning),
 * runs the ASMC it gates and the actuator bridge in process, and integrates the plant. The choices are
 * documented here and implemented in hopexec.c.
 *
 * Choices where the cores leave a gap (documented, parameters):
 * - Launch attitude. The burn fires all 8 nozzles along body +z, so the robot must point +z along the
 *   burn direction first, but a robot resting on its cube cannot turn: the chip's largest torque
 *   (1.5e-6 N m) is below the gravity moment about a cube edge (m g 5 cm ~ 4e-6 N m). The runner
 *   therefore opens ORIENT with a lift-off burn: all nozzles along the resting body +z (~ the normal)
 *   for t_l = popup_apex_s g_n / a_T (apex popup_apex_s after the start, ~2-3 m up), and the ASMC turns
 *   the robot to the launch attitude in that free flight (re-planned every 30 s for the state predicted
 *   at the expected burn start); should it come down first it lifts off again (at most 4 times).
 * - Burn re-targeting. The launch burn therefore starts from a moving state above the surface, not
 *   from rest on it. At the start of BURN the runner solves for the burn vector (direction and
 *   duration at full thrust, flown as a finite burn at constant direction in asteroid_fixed) from the
 *   ACTUAL state by Newton shooting on the 6x6 state transition matrix of orbit.h
 *   (amigo_mission_plan_burn()); the burn is then flown along the robot's actual body +z.
 * - Gravity. Polyhedral gravity (polygrav.h) of the scenario's gravity mesh, linearised with its exact
 *   gradient H about the last evaluation point and re-evaluated whenever the robot moved more than
 *   gravity_refresh_m from it (0 = exact at every right-hand side).
 * - Landing (at the 1e-4 m/s^2 gravity of these bodies a horizontal speed above a few mm/s or a
 *   one-corner impact tips the 10 cm cube under its 1 m sphere over its edge). Coast target: the site's
 *   surface frame tilted toward the predicted arrival velocity (body +z along -v, <= 25 deg). Stage 0:
 *   all nozzles (thrust ~3x the weight) when the robot is within the braking distance of a 10 m hover
 *   height, while the velocity has a component against the thrust; up to two re-aimed trims (<= 45 deg)
 *   cancel what is left across it. Stage 1: the target becomes the LOCAL VERTICAL (thrust collinear
 *   with gravity, no drift on a slope), tilted toward -v by <= 15 deg above 3 m and 3 deg below, and a
 *   final braking burn holds the descent at ~1 mm/s to touchdown. After the first touchdown the chip
 *   stays quiet (its thrust, up to 60 uN, is close to the weight). Up-righting (sequencer UPRIGHT):
 *   params.upright_mode 0 (default) is the runner's glue (amigo_gnc hopexec.c "Up-righting pop-up"): a
 *   lift-off along the tipped body +z sized for a ~350 s ballistic flight, then a pulsed all-nozzle burn
 *   with the attitude at the local vertical tilted 50 deg against the horizontal velocity the tipped
 *   lift-off left (2-4 cm/s; falling back with it tips the robot again) until it is below 1 mm/s, then
 *   the fall landed like a hop (stage 0 against the velocity, stage 1 the vertical descent), settle
 *   again; done when at rest within params.upright_ok_rad (0.35 rad) of the normal; the attempt's clock
 *   runs from the last contact (sequencer.h); 1 uses amigo_gnc/upright.h (eq 47) on
 *   both chip axes while in contact (amigo_upright_input_from_3d), the ASMC in flight.
 * - Sleeping (Box2D style): a robot at rest in SCIENCE or DONE is not integrated (its state is an
 *   equilibrium in asteroid_fixed); it wakes when a burn is commanded.
 *
 * - Mothership tracking and the link (issue 8 item 6, amigo_swarm tracker.h / link_budget.h): every
 *   AMIGO_MISSION_TRACK_PERIOD_S the swarm tracker (default mothership: station 2 km over +x of
 *   asteroid_inertial) measures each robot's inflatable centre with line of sight on the mesh; the link
 *   meters MODELLED traffic per robot: telemetry of AMIGO_MISSION_TELEMETRY_BYTES every second down,
 *   the track estimate (AMIGO_MISSION_ESTIMATE_BYTES) up at every tracking epoch, and one command
 *   (AMIGO_MISSION_COMMAND_BYTES) up per planned hop; a refused command counts as lost.
 *
 * Randomness (Monte Carlo dispersions) comes from the swarm rng (swarm_rng.h) seeded per run.
 * Allocation only in the _create functions.
 */
#ifndef AMIGO_SWARM_MISSION_H
#define AMIGO_SWARM_MISSION_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/status.h"
#include "amigo_gnc/hopexec.h"
#include "amigo_swarm/scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_MISSION_TRACK_PERIOD_S 10.0  /**< [s] mothership tracking epoch period */
#define AMIGO_MISSION_TELEMETRY_BYTES 192.0 /**< [byte] robot -> mothership telemetry sample (1 Hz), incl. overhead */
#define AMIGO_MISSION_ESTIMATE_BYTES 160.0  /**< [byte] mothership -> robot track estimate per epoch */
#define AMIGO_MISSION_COMMAND_BYTES 320.0   /**< [byte] mothership -> robot hop command (plan) */

/** Most hops (including correction and intermediate hops) a robot records. */
#define AMIGO_MISSION_MAX_HOPS 64

/** The asteroid shared by the runs of a campaign (meshes, BVH, gravity; read-only while running). */
typedef struct amigo_mission_world amigo_mission_world;

/**
 * Load the meshes, build the BVH of the surface mesh and the polyhedral gravity of the gravity mesh
 * (density fitted to the body's GM), and check every start point and site against the surface:
 * a point deeper than site_surface_tol_m is "inside the body", higher is "above the surface"; a leg
 * whose hops (legs split at max_hop_m) would need a launch speed above escape_fraction times the
 * local escape speed sqrt(2 U) (flat-ground ballistic estimate at the tof the runner uses) is
 * "unreachable". Messages name the scenario file, the line and the key.
 * @param sc  loaded scenario (amigo_scenario_load)
 * @param out new world (written only on success)
 * @param err optional message
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO, AMIGO_ERR_PARSE, AMIGO_ERR_MESH (mesh files),
 *         AMIGO_ERR_RANGE (a site inside the body / above the surface), AMIGO_ERR_UNREACHABLE, AMIGO_ERR_NOMEM
 */
amigo_status amigo_mission_world_create(const amigo_scenario *sc, amigo_mission_world **out, amigo_errbuf *err);
/** Release (NULL-safe). */
void amigo_mission_world_destroy(amigo_mission_world *w);
/** @return the surface tree (NULL for NULL). */
const amigo_bvh *amigo_mission_world_bvh(const amigo_mission_world *w);

/** One run of the scenario. */
typedef struct amigo_mission amigo_mission;

/** Sequencer-level mode of a robot (values of amigo_seq_state_id, sequencer.h). */
typedef int amigo_mission_mode;

/** A time-history sample of one robot. */
typedef struct amigo_mission_sample {
    double t_s;                 /**< [s] sim time */
    double r_BO_A_m[3];         /**< [m] CoM, asteroid_fixed */
    double v_BO_A_mps[3];       /**< [m/s] velocity relative to A */
    double q_AB[4];             /**< [-] attitude B -> A, scalar last */
    double omega_BA_B_radps[3]; /**< [rad/s] body rate relative to asteroid_fixed, body axes */
    double u_B_nm[3];           /**< [N m] torque commanded to the actuators (x, y chip, z wheel) */
    double wheel_speed_radps;   /**< [rad/s] wheel speed relative to the body */
    double propellant_used_kg;  /**< [kg] cumulative */
    double att_error_rad;       /**< [rad] attitude error to the current target (0 when none) */
    double q_TB[4];             /**< [-] attitude relative to the current target frame T (launch attitude in
                                     orient, landing-site frame in coast; identity when none), shortest path */
    double altitude_m;          /**< [m] signed distance of the CoM to the surface */
    int mode;                   /**< [-] sequencer state (amigo_seq_state_id) */
    int hop;                    /**< [-] hops launched so far */
    int in_contact;             /**< [-] 1 when any contact point is active */
} amigo_mission_sample;

/** Per-robot results. */
typedef struct amigo_mission_robot_stats {
    char name[AMIGO_SCENARIO_NAME_LEN];          /**< robot name */
    size_t sites_planned;                         /**< [-] sites in its route */
    size_t sites_reached;                         /**< [-] sites where it came to rest within site_tolerance_m */
    size_t hops;                                  /**< [-] hops launched (incl. corrections) */
    size_t n_landing;                             /**< [-] entries in landing_errors_m */
    double landing_errors_m[AMIGO_MISSION_MAX_HOPS]; /**< [m] rest point to aim point, per hop */
    double propellant_kg;                         /**< [kg] propellant used */
    size_t uprighting_events;                     /**< [-] up-righting manoeuvres started */
    size_t bounces;                               /**< [-] bounces over all landings */
    int failed;                                   /**< [-] 1 when the sequencer faulted or a plan failed for good */
    int done;                                     /**< [-] 1 when its route is finished */
} amigo_mission_robot_stats;

/** Event callback: @p robot index, @p text a one-line description. */
typedef void (*amigo_mission_event_fn)(void *user, double t_s, size_t robot, const char *text);
/** Sample callback: called every csv_every_s per awake robot and at every mode change. */
typedef void (*amigo_mission_sample_fn)(void *user, size_t robot, const amigo_mission_sample *s);

/**
 * Create a run.
 *
 * The robot's mass properties and geometry come from the caller in @p robot (copied; every robot of the
 * run starts from it): programs fill it from urdf/amigo.urdf with amigo_urdf_model_load_file() and
 * amigo_urdf_model_fill_robot_params() (urdf_model.h, library amigo_urdf; issue 2 item 5), core unit
 * tests may pass amigo_robot_params_default(). Used from it: mass_kg, J_B_kgm2, J_wheel_kgm2,
 * wheel_axis_B, wheel_speed_max_radps, wheel_torque_max_nm, r_nozzle_B_m, thrust_axis_B, contact_shape,
 * gravity_gradient; the scenario's params override thrust_max_n, isp_s and the contact stiffness,
 * damping and friction. The controller's actuator model takes its wheel inertia and its inner / outer
 * nozzle moment arms (|y| of nozzles 0 and 1, NozzleState.msg order) from @p robot as well.
 * @param w         world (must outlive the run)
 * @param sc        scenario (copied)
 * @param robot     robot dynamics parameters (copied), see above
 * @param run_index [-] Monte Carlo run: the rng seed is sc->seed + run_index
 * @param disperse  1: draw the scenario's dispersions; 0: nominal
 * @param out       new run
 * @param err       optional message
 * @return AMIGO_OK, AMIGO_ERR_NULL (w, sc, robot or out NULL), AMIGO_ERR_PARAM (incl. @p robot failing
 *         amigo_robot_params_validate() or an actuator model it implies failing amigo_actuators_params_validate()),
 *         AMIGO_ERR_NOMEM, AMIGO_ERR_INTEGRATOR, a planner-glue failure
 */
amigo_status amigo_mission_create(const amigo_mission_world *w, const amigo_scenario *sc,
                                  const amigo_robot_params *robot, uint64_t run_index, int disperse,
                                  amigo_mission **out, amigo_errbuf *err);
/** Release (NULL-safe). */
void amigo_mission_destroy(amigo_mission *m);
/** Set the callbacks (either may be NULL). @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_mission_set_callbacks(amigo_mission *m, amigo_mission_event_fn ev, amigo_mission_sample_fn smp,
                                         void *user);
/**
 * Advance every robot by one outer step dt_s (lockstep).
 * @return AMIGO_OK (running), AMIGO_INFO_EVENT (finished: every robot done or failed, or t_max_s
 *         reached), AMIGO_ERR_NULL, AMIGO_ERR_INTEGRATOR (a robot's dynamics failed; it is marked failed
 *         and the run continues with the others: then AMIGO_OK is returned, the failure is an event)
 */
amigo_status amigo_mission_step(amigo_mission *m);
/** Run to the end (amigo_mission_step until finished). @return as amigo_mission_step (AMIGO_INFO_EVENT at the end) */
amigo_status amigo_mission_run(amigo_mission *m);
/** @return [s] current sim time (NAN for NULL). */
double amigo_mission_time(const amigo_mission *m);
/** @return number of robots (0 for NULL). */
size_t amigo_mission_n_robots(const amigo_mission *m);
/** @return number of robots still active (neither done nor failed). */
size_t amigo_mission_n_active(const amigo_mission *m);
/** @return total hops launched so far over all robots. */
size_t amigo_mission_hops_done(const amigo_mission *m);
/** @return 1 when the run is finished. */
int amigo_mission_finished(const amigo_mission *m);
/** Statistics of robot @p i. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE */
amigo_status amigo_mission_robot_stats_get(const amigo_mission *m, size_t i, amigo_mission_robot_stats *out);
/** Current sample of robot @p i. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE */
amigo_status amigo_mission_robot_sample_get(const amigo_mission *m, size_t i, amigo_mission_sample *out);
/** The site route of robot @p i (projected surface points). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE */
amigo_status amigo_mission_robot_route(const amigo_mission *m, size_t i, size_t *n_sites, double sites_A_m[][3]);

/**
 * Tracking figures of the swarm so far (tracker.h amigo_tracker_figures).
 * @param rms_position_error_m out [m] (NaN when no estimate yet); @param visible_fraction out [-]
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_STATE (the tracker failed during the run)
 */
amigo_status amigo_mission_tracking_figures(const amigo_mission *m, double *rms_position_error_m,
                                            double *visible_fraction);
/**
 * Link figures so far (link_budget.h amigo_link_figures_compute on the modelled traffic).
 * @param max_bytes_per_s_per_robot out [byte/s]; @param lost_commands out [-]
 * @return AMIGO_OK, AMIGO_ERR_NULL, or amigo_link_figures_compute()'s failure
 */
amigo_status amigo_mission_link_figures(const amigo_mission *m, double *max_bytes_per_s_per_robot,
                                        unsigned long *lost_commands);

/** Result of the burn re-targeting (the executive's, amigo_gnc hopexec.h). */
typedef amigo_hopexec_burn_plan amigo_mission_burn_plan;

/**
 * Burn re-targeting (see the file comment): from the state (r0, v0) find the burn vector w (constant
 * thrust acceleration a_T along w/|w| for |w|/a_T seconds) so that the CoM reaches @p aim_A_m a coast
 * time tof_s after the burn. Newton on r_f(w) - aim with the Jacobian Phi_rr(c) burn_s/2 + Phi_rv(c)
 * of the coast STM (orbit.h amigo_orbit_rhs_stm, the field linearised as in the file comment, RK4
 * through integrator.h), initial guess the constant-gravity ballistic arc.
 * @param w        world (gravity, spin)
 * @param r0_A_m   [m] start position, A; @param v0_A_mps [m/s] start velocity relative to A
 * @param aim_A_m  [m] target CoM position, A
 * @param a_T_mps2 [m/s^2] thrust acceleration, > 0
 * @param tof_s    [s] coast time, > 0
 * @param h_s      [s] RK4 step, > 0
 * @param refresh_m [m] gravity re-evaluation distance, >= 0
 * @param out      the plan (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE, AMIGO_ERR_CONVERGENCE (miss > 0.05 m
 *         after 12 iterations), AMIGO_ERR_INTEGRATOR
 */
amigo_status amigo_mission_plan_burn(const amigo_mission_world *w, const double r0_A_m[3], const double v0_A_mps[3],
                                     const double aim_A_m[3], double a_T_mps2, double tof_s, double h_s,
                                     double refresh_m, amigo_mission_burn_plan *out);

/**
 * Navigation (issue 8 item 1; scenario params.navigation).
 *
 * - `truth` (default): every hop is planned from the true state.
 * - `tracking`: at every tracking epoch the mothership's EKF estimate (tracker.h) of each robot's
 *   inflatable centre is sent up over the modelled link (an estimate the link budget refuses does not
 *   arrive). When a hop is planned the robot takes the last delivered estimate, moves it from the
 *   inflatable centre to its CoM with its own attitude, projects it onto the surface (the robot knows
 *   it rests on the ground) at its own locally sensed height above it: that is its believed launch
 *   point. The offset belief - truth is then held for the whole hop (dead reckoning with perfect
 *   relative sensing: the pop-up, the ORIENT re-plans and the burn re-targeting all start from the
 *   believed position; the flown dynamics stay truth), so the landing error includes the navigation
 *   error. Local sensing (altitude, contact, attitude, speed) stays truth.
 *   - no estimate delivered yet (never seen): the hop is planned from truth, event
 *     "navigation: no track estimate yet ...";
 *   - no measurement since the robot's last landing (hidden since): dead reckoning, the offset of the
 *     last fix is carried (an optimistic model: the uncertainty does not grow), event
 *     "navigation: no mothership fix since the landing ...".
 *   The tracking epoch measures the states at the epoch time before the robots step.
 */
typedef enum amigo_mission_nav_source {
    AMIGO_MISSION_NAV_NONE = 0,           /**< no hop planned yet */
    AMIGO_MISSION_NAV_TRUTH = 1,          /**< navigation: truth */
    AMIGO_MISSION_NAV_TRACKING = 2,       /**< planned from a fresh track estimate */
    AMIGO_MISSION_NAV_FALLBACK = 3,       /**< tracking wanted, no estimate yet: truth */
    AMIGO_MISSION_NAV_DEAD_RECKONING = 4  /**< tracking wanted, no fix since the last landing: offset carried */
} amigo_mission_nav_source;

/** Navigation of a robot's last planned hop, and counts over the run. */
typedef struct amigo_mission_nav_info {
    amigo_mission_nav_source source;   /**< what the last plan used */
    double t_s;                        /**< [s] time of the last plan */
    double planned_launch_A_m[3];      /**< [m] believed launch point (surface), asteroid_fixed */
    double true_launch_A_m[3];         /**< [m] true launch point (surface projection of the true CoM) */
    double estimate_error_m;           /**< [m] |estimate - true inflatable centre| used (NaN unless TRACKING) */
    double sigma_m;                    /**< [m] sqrt(trace P_rr) of that estimate (NaN unless TRACKING) */
    unsigned long n_truth, n_tracking, n_fallback, n_dead_reckoning; /**< [-] plans of each source */
} amigo_mission_nav_info;

/**
 * Navigation of robot @p i (see "Navigation" above).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE
 */
amigo_status amigo_mission_robot_nav_get(const amigo_mission *m, size_t i, amigo_mission_nav_info *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_MISSION_H */
