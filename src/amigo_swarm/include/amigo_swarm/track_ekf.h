/**
 * @file track_ekf.h
 * @brief Per-robot extended Kalman filter of the mothership (paper: concept of operations -- the
 *        mothership tracks each robot's inflatable and sends the estimate back): position and
 *        velocity of the inflatable centre in asteroid_fixed with their 6x6 covariance, updated
 *        with the bearing + range measurements of tracking.h.
 *
 * Process model (the paper is silent; our choice, documented): near-constant velocity in the
 * rotating frame A driven by white acceleration noise of power spectral density q [m^2/s^3] per
 * axis, discretised exactly:
 *   F = [I, dt I; 0, I],  Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
 * This is exact for a robot at rest on the surface (v = 0 in A, gravity balanced by contact) and a
 * random-acceleration approximation during hops, where the unmodelled accelerations (gravity
 * ~1e-5 m/s^2 at Itokawa, Coriolis 2 w x v, centrifugal, thrust) are absorbed by q. Keep q a
 * parameter: raise it for thrusting phases.
 *
 * Measurement update: standard EKF with the Jacobian of amigo_tracking_h(), azimuth innovation
 * wrapped to (-pi, pi], Joseph-form covariance update (stays symmetric positive definite), optional
 * NIS gate (chi-square, 3 dof).
 */
#ifndef AMIGO_SWARM_TRACK_EKF_H
#define AMIGO_SWARM_TRACK_EKF_H

#include "amigo_dynamics/status.h"
#include "amigo_swarm/tracking.h"

#ifdef __cplusplus
extern "C" {
#endif

/** EKF tuning. Validate with amigo_track_ekf_params_validate(). */
typedef struct amigo_track_ekf_params {
    double q_accel_m2s3;  /**< [m^2/s^3] white-acceleration PSD per axis, >= 0 */
    double gate_nis;      /**< [-] reject a measurement whose NIS exceeds this (chi-square 3 dof); 0 = no gate */
    double sigma_v0_mps;  /**< [m/s] initial velocity 1-sigma per axis when a track starts from a measurement, > 0 */
    double reacquire_gap_s; /**< [s] amigo_track_ekf_step() restarts the track from the measurement when the
                                 robot reappears after a gap longer than this (a robot may hop unseen while
                                 occulted: one EKF update linearised hundreds of metres off is poor); 0 = never, >= 0 */
} amigo_track_ekf_params;

/** Filter state of one robot's track. */
typedef struct amigo_track_ekf_state {
    int initialised;            /**< [-] 1 once the track holds an estimate */
    double t_s;                 /**< [s] time of the estimate */
    double x[6];                /**< [m, m/s] r_RA_A then v_RA_A (velocity relative to asteroid_fixed) */
    double P[36];               /**< [m^2, m^2/s, m^2/s^2] covariance of x, row-major 6x6 */
    double last_nis;            /**< [-] normalised innovation squared of the last update (NaN before) */
    double last_measurement_s;  /**< [s] time of the last accepted measurement (NaN before) */
    unsigned long n_updates;    /**< [-] accepted measurement updates */
    unsigned long n_rejected;   /**< [-] measurements rejected by the NIS gate */
} amigo_track_ekf_state;

/** @return defaults: q = 1e-8 m^2/s^3, no gate, sigma_v0 = 0.1 m/s, re-acquire after 600 s unseen. */
amigo_track_ekf_params amigo_track_ekf_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_track_ekf_params_validate(const amigo_track_ekf_params *p);

/** Forget the track (initialised = 0). @return AMIGO_OK, AMIGO_ERR_NULL. */
amigo_status amigo_track_ekf_reset(amigo_track_ekf_state *s);

/**
 * Start a track from a state and covariance.
 * @param t_s [s] time of x0; @param x0 [m, m/s] asteroid_fixed; @param P0 6x6 row-major, symmetric positive definite
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (P0 not SPD).
 */
amigo_status amigo_track_ekf_init(const amigo_track_ekf_params *p, amigo_track_ekf_state *s, double t_s,
                                  const double x0[6], const double P0[36]);

/**
 * Start a track from a visible measurement: position from the inverse measurement, its covariance
 * G R G^T (G = dr/dz), zero velocity with sigma_v0^2.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_STATE (not visible).
 */
amigo_status amigo_track_ekf_init_from_measurement(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                                   amigo_track_ekf_state *s, const amigo_tracking_measurement *m);

/**
 * Discrete process model over @p dt_s (see the file comment).
 * @param F out: 6x6 row-major transition; @param Q out: 6x6 row-major process noise covariance
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (dt < 0), AMIGO_ERR_PARAM.
 */
amigo_status amigo_track_ekf_process(const amigo_track_ekf_params *p, double dt_s, double F[36], double Q[36]);

/**
 * Propagate the estimate to @p t_s.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_STATE (no track),
 *         AMIGO_ERR_RANGE (t_s earlier than the estimate).
 */
amigo_status amigo_track_ekf_predict(const amigo_track_ekf_params *p, amigo_track_ekf_state *s, double t_s);

/**
 * Propagate to the measurement's time and fuse it (not-visible measurements only propagate).
 * @param nis      out (may be NULL): [-] normalised innovation squared (NaN when not fused)
 * @param accepted out (may be NULL): 1 when fused, 0 when not visible or gated out
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_STATE (no track),
 *         AMIGO_ERR_RANGE (measurement older than the estimate, or geometry singular). State untouched on failure.
 */
amigo_status amigo_track_ekf_update(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                    amigo_track_ekf_state *s, const amigo_tracking_measurement *m,
                                    double *nis, int *accepted);

/**
 * One epoch: start the track at the first visible measurement (and restart it when the robot
 * reappears after more than reacquire_gap_s unseen), otherwise predict + update.
 * @return as amigo_track_ekf_update(); AMIGO_OK (nothing done) while no track and not visible.
 */
amigo_status amigo_track_ekf_step(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                  amigo_track_ekf_state *s, const amigo_tracking_measurement *m, int *accepted);

/**
 * Normalised estimation error squared (x - x_true)^T P^-1 (x - x_true).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_STATE (no track), AMIGO_ERR_RANGE (P not SPD).
 */
amigo_status amigo_track_ekf_nees(const amigo_track_ekf_state *s, const double x_true[6], double *nees);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_TRACK_EKF_H */
