/**
 * @file sequencer.h
 * @brief The per-robot hop sequencer (issue 6 item 4): a pure state machine driven by inputs
 *        (plan ready, burn done, contact, rates, tilt), reporting every transition.
 *
 * States and transitions (reason codes in amigo_seq_reason):
 *
 *   IDLE     --have_target-->                               PLAN
 *   IDLE     --no target and hops_done > 0-->               DONE
 *   PLAN     --plan_ready-->                                ORIENT
 *   PLAN     --plan_failed or plan_timeout_s-->             IDLE     (target dropped)
 *   ORIENT   --att. error <= orient_tol_rad and |w| <= orient_rate_tol_radps for orient_hold_s--> BURN
 *   ORIENT   --orient_timeout_s-->                          IDLE     (abort)
 *   BURN     --burn_done-->                                 COAST
 *   BURN     --burn_timeout_s-->                            COAST    (reason BURN_TIMEOUT)
 *   COAST    --in_contact-->                                TOUCHDOWN
 *   COAST    --coast_timeout_s-->                           TOUCHDOWN (reason COAST_TIMEOUT; the caller
 *                                                           should not see this on a planned hop)
 *   TOUCHDOWN --!in_contact (a bounce)-->                   COAST    (bounces++)
 *   TOUCHDOWN --in contact, speed <= rest_speed_mps and |w| <= rest_rate_radps--> SETTLE
 *   SETTLE   --motion again (speed or rate above 2x the rest thresholds, or contact lost)--> TOUCHDOWN
 *   SETTLE   --at rest for settle_hold_s, tilt <= tilt_max_rad-->  SCIENCE
 *   SETTLE   --at rest for settle_hold_s, tilt >  tilt_max_rad-->  UPRIGHT (attempts++)
 *   UPRIGHT  --tilt <= tilt_ok_rad and at rest-->           SETTLE
 *   UPRIGHT  --upright_timeout_s-->                         UPRIGHT again (attempts++) while attempts <
 *                                                           upright_max_attempts, else FAULT; the attempt's
 *                                                           clock runs from the entry or from the last step
 *                                                           out of contact, whichever is later (a pop-up
 *                                                           still airborne never times out), or
 *                                                           after upright_airborne_max_s out of contact
 *   SCIENCE  --science_dwell_s-->                           IDLE     (hops_done++)
 *   any active state --propellant_kg < propellant_reserve_kg before a burn (PLAN/ORIENT)--> FAULT
 *   FAULT, DONE: terminal until amigo_seq_reset().
 *
 * Outputs per state (what the shim or the batch runner drives): the actuator mode (off / attitude
 * hold / hop burn / up-righting) and the attitude target (none / launch attitude / landing-site frame).
 * Time: every timer is measured from the state's entry time on the input clock t_s (UPRIGHT's from the
 * later of the entry and the last step out of contact).
 */
#ifndef AMIGO_GNC_SEQUENCER_H
#define AMIGO_GNC_SEQUENCER_H

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Sequencer states. */
typedef enum amigo_seq_state_id {
    AMIGO_SEQ_IDLE = 0,      /**< waiting for a target */
    AMIGO_SEQ_PLAN = 1,      /**< hop planner working */
    AMIGO_SEQ_ORIENT = 2,    /**< ASMC turning to the launch attitude */
    AMIGO_SEQ_BURN = 3,      /**< all nozzles firing (launch burn) */
    AMIGO_SEQ_COAST = 4,     /**< ballistic flight, ASMC to the landing-site frame */
    AMIGO_SEQ_TOUCHDOWN = 5, /**< in contact, bouncing */
    AMIGO_SEQ_SETTLE = 6,    /**< at rest, waiting to confirm */
    AMIGO_SEQ_UPRIGHT = 7,   /**< up-righting manoeuvre (eq 47) */
    AMIGO_SEQ_SCIENCE = 8,   /**< science dwell */
    AMIGO_SEQ_DONE = 9,      /**< no more targets (terminal) */
    AMIGO_SEQ_FAULT = 10     /**< gave up (terminal) */
} amigo_seq_state_id;

/** Why a transition happened. */
typedef enum amigo_seq_reason {
    AMIGO_SEQ_R_NONE = 0, AMIGO_SEQ_R_TARGET, AMIGO_SEQ_R_NO_TARGET, AMIGO_SEQ_R_PLAN_READY,
    AMIGO_SEQ_R_PLAN_FAILED, AMIGO_SEQ_R_PLAN_TIMEOUT, AMIGO_SEQ_R_ORIENTED, AMIGO_SEQ_R_ORIENT_TIMEOUT,
    AMIGO_SEQ_R_BURN_DONE, AMIGO_SEQ_R_BURN_TIMEOUT, AMIGO_SEQ_R_CONTACT, AMIGO_SEQ_R_COAST_TIMEOUT,
    AMIGO_SEQ_R_BOUNCE, AMIGO_SEQ_R_AT_REST, AMIGO_SEQ_R_MOVING, AMIGO_SEQ_R_UPRIGHT_OK,
    AMIGO_SEQ_R_TIPPED, AMIGO_SEQ_R_UPRIGHT_DONE, AMIGO_SEQ_R_UPRIGHT_RETRY, AMIGO_SEQ_R_UPRIGHT_FAILED,
    AMIGO_SEQ_R_DWELL_DONE, AMIGO_SEQ_R_LOW_PROPELLANT
} amigo_seq_reason;

/** What the actuators should do in the current state. */
typedef enum amigo_seq_actuation {
    AMIGO_SEQ_ACT_OFF = 0,      /**< valves closed, wheel idle */
    AMIGO_SEQ_ACT_ATTITUDE = 1, /**< ASMC through the chip and the wheel */
    AMIGO_SEQ_ACT_HOP_BURN = 2, /**< all 8 nozzles (amigo_actuators MODE_HOP_BURN) */
    AMIGO_SEQ_ACT_UPRIGHT = 3   /**< up-righting controller (upright.h) */
} amigo_seq_actuation;

/** Which attitude target the ASMC should use. */
typedef enum amigo_seq_target {
    AMIGO_SEQ_TGT_NONE = 0,     /**< none */
    AMIGO_SEQ_TGT_LAUNCH = 1,   /**< launch attitude (thrust along the planned launch velocity) */
    AMIGO_SEQ_TGT_SITE = 2      /**< landing-site surface frame (q_AS) (the launch attitude in COAST /
                                     TOUCHDOWN when coast_hold_launch: AMIGO_SEQ_TGT_LAUNCH is output then) */
} amigo_seq_target;

/** Thresholds and timers. Validate with amigo_seq_params_validate(). */
typedef struct amigo_seq_params {
    double plan_timeout_s;        /**< [s] > 0 */
    double orient_tol_rad;        /**< [rad] attitude error to start the burn, > 0 */
    double orient_rate_tol_radps; /**< [rad/s] rate to start the burn, > 0 */
    double orient_hold_s;         /**< [s] both held this long, >= 0 */
    double orient_timeout_s;      /**< [s] > 0 */
    double burn_timeout_s;        /**< [s] > 0 */
    double coast_timeout_s;       /**< [s] > 0 */
    double rest_speed_mps;        /**< [m/s] speed below which the robot is at rest, > 0 */
    double rest_rate_radps;       /**< [rad/s] body rate below which the robot is at rest, > 0 */
    double settle_hold_s;         /**< [s] rest confirmed after this, >= 0 */
    double tilt_max_rad;          /**< [rad] tilt above which the robot uprights, in (0, pi] */
    double tilt_ok_rad;           /**< [rad] tilt that ends an up-righting, in (0, tilt_max_rad] */
    double upright_timeout_s;     /**< [s] per attempt, counted from the entry or the last step out of contact,
                                       whichever is later, > 0 */
    double upright_airborne_max_s; /**< [s] an attempt also ends when the robot has been out of contact this
                                       long (a pop-up that does not come back down), > 0. Default 3600 s
                                       (a pop-up with a braked descent flies ~3000 s on Itokawa) */
    int upright_max_attempts;     /**< [-] >= 1 */
    double science_dwell_s;       /**< [s] >= 0 */
    double propellant_reserve_kg; /**< [kg] below this no new hop starts, >= 0 */
    double liftoff_burn_s;        /**< [s] lift-off burn (all nozzles along the current body +z) that opens
                                       ORIENT when the robot is in contact and not yet oriented, and UPRIGHT
                                       when it is in contact and tilted beyond tilt_ok_rad; re-armed whenever
                                       it is in contact again in those states. A robot resting on its cube cannot turn
                                       (the chip's 1.5e-6 N m is below the gravity moment about a cube edge,
                                       ~3e-6 N m on Itokawa): it turns in the free flight after the lift-off.
                                       0 = no lift-off (the original machine), >= 0. Default 0. */
    int quiet_after_touchdown;    /**< [-] 1: actuation OFF in TOUCHDOWN and in COAST after a bounce (the
                                       chip's torque nozzles also push along body +z with 30-60 uN, close to
                                       the robot's weight on Itokawa: firing them while bouncing makes the robot
                                       skip away); 0: ATTITUDE there (the original machine). Default 0. */
    int coast_hold_launch;        /**< [-] 1: the attitude target of COAST and TOUCHDOWN is the launch attitude
                                       (hold: the chip stays in its dead band) instead of the landing-site frame;
                                       every turn in flight fires single nozzles whose 30-60 uN along body +z
                                       is 30-60 % of the weight on Itokawa and lengthens the hop. The robot then
                                       lands tilted by the launch cone angle. 0: SITE (the original). Default 0. */
} amigo_seq_params;

/** Inputs of one step (the latest values; booleans 0/1). */
typedef struct amigo_seq_input {
    double t_s;                   /**< [s] clock */
    int have_target;              /**< [-] a next target exists */
    int plan_ready;               /**< [-] the planner returned a plan for the current target */
    int plan_failed;              /**< [-] the planner gave up on it */
    double att_error_rad;         /**< [rad] error to the current attitude target (ORIENT / COAST) */
    double rate_radps;            /**< [rad/s] |omega| relative to the surface */
    int burn_done;                /**< [-] the launch delta-v is delivered */
    int in_contact;               /**< [-] any contact point active */
    double speed_mps;             /**< [m/s] CoM speed relative to the surface */
    double tilt_rad;              /**< [rad] angle between body +z and the local surface normal */
    double propellant_kg;         /**< [kg] left in the tank */
} amigo_seq_input;

/** One transition. */
typedef struct amigo_seq_event {
    double t_s;                   /**< [s] when */
    amigo_seq_state_id from, to;  /**< states */
    amigo_seq_reason reason;      /**< why */
} amigo_seq_event;

/** Sequencer state. */
typedef struct amigo_seq_state {
    amigo_seq_state_id id;        /**< current state */
    double t_entry_s;             /**< [s] entry time of the current state */
    double t_cond_s;              /**< [s] since when the current hold condition has been true (NAN: not);
                                       in UPRIGHT: the last step out of contact (NAN: none since the entry) */
    int started;                  /**< [-] first step seen (t_entry set) */
    double t_last_s;              /**< [s] time of the last step */
    int bounces;                  /**< [-] bounces of the current landing */
    int upright_attempts;         /**< [-] attempts at the current site */
    long hops_done;               /**< [-] completed hops (science dwell finished) */
    long n_transitions;           /**< [-] transitions so far */
    double t_liftoff_end_s;       /**< [s] end of the running lift-off burn (NAN: none) */
    double t_contact_s;           /**< [s] last step in contact (UPRIGHT), set at every transition */
    long liftoffs;                /**< [-] lift-off burns started so far */
} amigo_seq_state;

/** Step output. */
typedef struct amigo_seq_output {
    amigo_seq_state_id state;     /**< state after the step */
    amigo_seq_actuation actuation;/**< what to drive */
    amigo_seq_target target;      /**< which attitude target */
    int transitioned;             /**< [-] 1 when @p event is a new transition */
    amigo_seq_event event;        /**< the transition of this step (valid when transitioned) */
} amigo_seq_output;

/** Defaults (stated assumptions): orient 0.05 rad / 5e-4 rad/s held 10 s, rest 1 mm/s and 1e-3 rad/s
 *  held 30 s, tilt 0.35 rad (20 deg) to upright and 0.1 rad to stop, 3 attempts of 600 s, dwell 600 s,
 *  timeouts: plan 60 s, orient 3000 s, burn 900 s, coast 20000 s; reserve 0.5 g. */
amigo_seq_params amigo_seq_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_seq_params_validate(const amigo_seq_params *p);

/** Start in IDLE. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_seq_init(const amigo_seq_params *p, amigo_seq_state *s);

/** Back to IDLE (clears counters). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM */
amigo_status amigo_seq_reset(const amigo_seq_params *p, amigo_seq_state *s);

/**
 * One step: at most one transition.
 * @return AMIGO_OK (no transition), AMIGO_INFO_EVENT (a transition, in out->event), AMIGO_ERR_NULL,
 *         AMIGO_ERR_NONFINITE (a NaN/Inf input), AMIGO_ERR_RANGE (time going backwards, negative
 *         speed/rate/tilt/propellant); on failure state and output are untouched.
 */
amigo_status amigo_seq_step(const amigo_seq_params *p, amigo_seq_state *s, const amigo_seq_input *in,
                            amigo_seq_output *out);

/**
 * Launch attitude: the smallest rotation of the current attitude that puts body +z along the burn
 * direction (the hop burn fires all nozzles along body +z): q_AT = q_rot q_AB with q_rot the shortest
 * arc from R_AB e_z to dir_A (for dir_A antiparallel to body +z: a half turn about body +x).
 * @param q_AB   [-] current attitude, body -> asteroid_fixed, scalar last (normalised here)
 * @param dir_A  [-] burn direction in asteroid_fixed (normalised here, non-zero)
 * @param q_AT   [-] target attitude T -> asteroid_fixed, unit, scalar last
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (zero quaternion or direction)
 */
amigo_status amigo_seq_launch_attitude(const double q_AB[4], const double dir_A[3], double q_AT[4]);

/**
 * Attitude error: the rotation angle of q_TB = q_AT^* q_AB, in [0, pi] (shortest way, sign of q ignored).
 * @param q_AB [-] attitude, @param q_AT [-] target (both normalised here)
 * @param err_rad [rad] output
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (zero quaternion)
 */
amigo_status amigo_seq_attitude_error(const double q_AB[4], const double q_AT[4], double *err_rad);

/**
 * Tilt: the angle between body +z (R_AB e_z) and the outward surface normal n_A, in [0, pi].
 * @param q_AB [-] attitude (normalised here), @param n_A [-] normal in asteroid_fixed (normalised here)
 * @param tilt_rad [rad] output
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (zero quaternion or normal)
 */
amigo_status amigo_seq_tilt(const double q_AB[4], const double n_A[3], double *tilt_rad);

/** @return the state's name ("idle", ...), "?" when unknown. */
const char *amigo_seq_state_name(amigo_seq_state_id id);
/** @return the reason's name ("plan_ready", ...), "?" when unknown. */
const char *amigo_seq_reason_name(amigo_seq_reason r);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_SEQUENCER_H */
