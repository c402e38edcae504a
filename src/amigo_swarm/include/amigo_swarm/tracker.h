/**
 * @file tracker.h
 * @brief The mothership's tracker of the whole swarm: one amigo_track_ekf per robot fed by
 *        amigo_tracking_measure() at each epoch, and the tracking figures of merit per robot and
 *        for the swarm (summary.json "tracking":{"rms_position_error_m","visible_fraction"}).
 *
 * One call per measurement epoch (the batch runner calls it every sensor period with the true
 * inflatable centres); the estimates go back to the robots (over the link, or directly in the batch
 * runner) when the scenario says the planner uses them instead of truth. Epochs before a robot's
 * first visible measurement count as not visible and carry no estimate (no error is accumulated
 * then). Noise comes from the rng state inside the tracker, seeded at init.
 */
#ifndef AMIGO_SWARM_TRACKER_H
#define AMIGO_SWARM_TRACKER_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/status.h"
#include "amigo_swarm/swarm_rng.h"
#include "amigo_swarm/track_ekf.h"
#include "amigo_swarm/tracking.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_TRACKER_MAX_ROBOTS 32 /**< robots one tracker follows */

/** Tracker parameters. Validate with amigo_tracker_params_validate(). */
typedef struct amigo_tracker_params {
    amigo_tracking_mothership_params mothership; /**< where the mothership is */
    amigo_tracking_sensor_params sensor;         /**< what it measures */
    amigo_track_ekf_params ekf;                  /**< how it filters */
} amigo_tracker_params;

/** Tracker state (plain struct, fixed size). */
typedef struct amigo_tracker {
    size_t n_robots;                                         /**< robots tracked */
    amigo_swarm_rng rng;                                     /**< measurement noise */
    double t_last_s;                                         /**< [s] last epoch (-inf before the first) */
    amigo_track_ekf_state ekf[AMIGO_TRACKER_MAX_ROBOTS];     /**< one filter per robot */
    amigo_tracking_measurement last[AMIGO_TRACKER_MAX_ROBOTS]; /**< last measurement of each robot */
    amigo_tracking_stats stats[AMIGO_TRACKER_MAX_ROBOTS];    /**< figures per robot */
    amigo_tracking_stats total;                              /**< figures of the swarm (all robots' epochs) */
} amigo_tracker;

/** @return defaults of the three parts (tracking.h, track_ekf.h). */
amigo_tracker_params amigo_tracker_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_tracker_params_validate(const amigo_tracker_params *p);

/**
 * Start tracking @p n_robots robots (no track yet), noise seeded with @p seed.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM, AMIGO_ERR_CAPACITY (n_robots > AMIGO_TRACKER_MAX_ROBOTS or 0).
 */
amigo_status amigo_tracker_init(const amigo_tracker_params *p, size_t n_robots, uint64_t seed, amigo_tracker *s);

/**
 * One measurement epoch for every robot.
 * @param t_s        [s] epoch time, increasing
 * @param r_true_A_m [m] 3 n_robots true inflatable centres, asteroid_fixed
 * @param los        occluder (amigo_tracking_mesh_los with a BVH, amigo_tracking_ellipsoid_los, NULL = none)
 * @param visible    out (may be NULL): n_robots flags of this epoch
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (time not
 *         increasing), or a negative status of the measurement / filter (state untouched only for
 *         argument errors detected before the first robot is processed).
 */
amigo_status amigo_tracker_step(const amigo_tracker_params *p, amigo_tracker *s, double t_s, const double *r_true_A_m,
                                amigo_tracking_los_fn los, void *los_user, int *visible);

/**
 * The current estimate of robot @p i.
 * @param x out: [m, m/s] position and velocity, asteroid_fixed; @param P out (may be NULL): 6x6 covariance
 * @param valid out: 1 when the robot has a track
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (i out of range).
 */
amigo_status amigo_tracker_estimate(const amigo_tracker *s, size_t i, double x[6], double P[36], int *valid);

/**
 * Swarm figures (issue 8 item 6) over all epochs so far.
 * @param rms_position_error_m out: [m] RMS of |r_est - r_true| over the epochs at which the robot is
 *        tracked (visible, estimate updated; NaN when none). The error of a stale estimate coasting
 *        through an occultation (a hidden robot may hop anywhere) is amigo_tracker_rms_all_epochs_m().
 * @param visible_fraction     out: [-] visible robot-epochs / robot-epochs (NaN when none)
 * @return AMIGO_OK, AMIGO_ERR_NULL.
 */
amigo_status amigo_tracker_figures(const amigo_tracker *s, double *rms_position_error_m, double *visible_fraction);

/** @return [m] RMS position error of the swarm over every epoch with a track, occultations included (NaN when none). */
double amigo_tracker_rms_all_epochs_m(const amigo_tracker *s);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_TRACKER_H */
