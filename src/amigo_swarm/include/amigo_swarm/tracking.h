/**
 * @file tracking.h
 * @brief Mothership tracking of the robots' inflatables (paper: concept of operations -- the
 *        mothership tracks each robot's inflatable and relays through it): the mothership's
 *        motion, the bearing (azimuth/elevation) + range measurement model with its Jacobian, the
 *        visibility test (field of view, range window, line of sight clear of the asteroid) and
 *        the tracking figures of merit (RMS position error, visible fraction).
 *
 * Frames: everything is expressed in `asteroid_fixed` (A), which rotates about its +z axis at
 * spin_rate_rads relative to `asteroid_inertial` (N); the two coincide at t = 0.
 *
 * Sensor frame S (the paper is silent; our choice): x_S points from the mothership to the
 * asteroid's centre of mass (the boresight), z_S is A's +z made perpendicular to x_S (A's +x when
 * the boresight is along the pole), y_S = z_S x x_S. Azimuth and elevation are measured in S, so
 * their singularities (|el| = 90 deg) lie 90 deg off the boresight, outside any valid field of view.
 *
 * Measurement (az, el, rho) of the robot's inflatable centre R seen from the mothership M:
 *   d_S = dcm_SA (r_RA_A - r_MA_A), rho = |d_S|, az = atan2(d_S,y, d_S,x), el = asin(d_S,z / rho),
 * each with additive white Gaussian noise of standard deviation sigma_az, sigma_el, sigma_range.
 */
#ifndef AMIGO_SWARM_TRACKING_H
#define AMIGO_SWARM_TRACKING_H

#include "amigo_dynamics/status.h"
#include "amigo_swarm/swarm_rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How the mothership moves. */
typedef enum amigo_tracking_mothership_mode {
    AMIGO_TRACKING_STATION = 0, /**< station-keeping at a fixed point of the chosen frame */
    AMIGO_TRACKING_ORBIT = 1    /**< circular path of constant rate in the chosen frame */
} amigo_tracking_mothership_mode;

/** Frame in which the mothership's station point or circle is fixed. */
typedef enum amigo_tracking_frame {
    AMIGO_TRACKING_FRAME_INERTIAL = 0, /**< asteroid_inertial (the asteroid turns beneath) */
    AMIGO_TRACKING_FRAME_FIXED = 1     /**< asteroid_fixed (hovering over one longitude) */
} amigo_tracking_frame;

/** Mothership motion. Validate with amigo_tracking_mothership_params_validate(). */
typedef struct amigo_tracking_mothership_params {
    amigo_tracking_mothership_mode mode; /**< station point or circle */
    amigo_tracking_frame frame;          /**< frame the point / circle is fixed in */
    double r_station_m[3];       /**< [m] station point, components of `frame`, |r| > 0 (STATION) */
    double orbit_radius_m;       /**< [m] circle radius, > 0 (ORBIT) */
    double orbit_inclination_rad;/**< [rad] circle's inclination to the frame's xy plane, [0, pi] */
    double orbit_raan_rad;       /**< [rad] longitude of the ascending node in the frame */
    double orbit_phase0_rad;     /**< [rad] argument of latitude at t = 0 */
    double orbit_rate_rads;      /**< [rad/s] angular rate along the circle (sign = direction), finite */
    double spin_rate_rads;       /**< [rad/s] asteroid spin about A's +z relative to N, finite */
} amigo_tracking_mothership_params;

/** Sensor noise and field of view. Validate with amigo_tracking_sensor_params_validate(). */
typedef struct amigo_tracking_sensor_params {
    double sigma_az_rad;         /**< [rad] azimuth noise 1-sigma, > 0 */
    double sigma_el_rad;         /**< [rad] elevation noise 1-sigma, > 0 */
    double sigma_range_m;        /**< [m] range noise 1-sigma, > 0 */
    double fov_half_angle_rad;   /**< [rad] field-of-view cone half angle about the boresight, (0, pi/2) */
    double min_range_m;          /**< [m] closest range the sensor works at, >= 0 */
    double max_range_m;          /**< [m] farthest range the sensor works at, > min_range_m */
    double los_margin_m;         /**< [m] the line-of-sight ray stops this short of the target (the
                                      inflatable's radius: the terrain under the robot does not occlude), >= 0 */
} amigo_tracking_sensor_params;

/** One measurement epoch of one robot. */
typedef struct amigo_tracking_measurement {
    int visible;          /**< [-] 1 when in view and the line of sight is clear; z is valid only then */
    double t_s;           /**< [s] measurement time */
    double z[3];          /**< [rad, rad, m] measured azimuth, elevation, range (noisy) */
    double r_MA_A_m[3];   /**< [m] mothership position at t_s, asteroid_fixed */
    double dcm_SA[9];     /**< [-] sensor frame attitude at t_s, maps A -> S components (row-major) */
} amigo_tracking_measurement;

/**
 * Line-of-sight occlusion query: does the segment origin + t dir, 0 <= t <= t_max, hit the body?
 * Same semantics as amigo_surface_raycast() of amigo_dynamics/surface.h (a BVH adapter is a
 * three-line function); amigo_tracking_ellipsoid_los() is a built-in occluder.
 * @param user     caller's occluder (mesh BVH, ellipsoid, ...)
 * @param origin_A_m [m] ray origin, asteroid_fixed
 * @param dir_A    [-] unit direction, asteroid_fixed
 * @param t_max_m  [m] segment length
 * @param hit      out: 1 when the segment hits the body
 * @return AMIGO_OK or a negative status (propagated by the caller).
 */
typedef amigo_status (*amigo_tracking_los_fn)(void *user, const double origin_A_m[3], const double dir_A[3],
                                              double t_max_m, int *hit);

/** Axis-aligned ellipsoid occluder centred at the origin of asteroid_fixed. */
typedef struct amigo_tracking_ellipsoid {
    double semi_axes_m[3]; /**< [m] semi-axes along A's x, y, z, each > 0 */
} amigo_tracking_ellipsoid;

/**
 * amigo_tracking_los_fn for an amigo_tracking_ellipsoid (exact ray/quadric intersection).
 * @return AMIGO_OK; AMIGO_ERR_NULL; AMIGO_ERR_NONFINITE; AMIGO_ERR_PARAM for a non-positive semi-axis.
 */
amigo_status amigo_tracking_ellipsoid_los(void *user, const double origin_A_m[3], const double dir_A[3],
                                          double t_max_m, int *hit);

/**
 * amigo_tracking_los_fn on the shape mesh: @p user is a `const amigo_bvh *` (amigo_dynamics/bvh.h),
 * the query is amigo_surface_raycast() (the BODY team's exact Moller-Trumbore ray cast).
 * @return AMIGO_OK, or amigo_surface_raycast()'s negative status (AMIGO_ERR_NULL, _NONFINITE, _RANGE).
 */
amigo_status amigo_tracking_mesh_los(void *user, const double origin_A_m[3], const double dir_A[3],
                                     double t_max_m, int *hit);

/** @return defaults: station point 2 km over A's +x in asteroid_inertial, Itokawa's spin (12.132 h). */
amigo_tracking_mothership_params amigo_tracking_mothership_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (a field outside its documented range). */
amigo_status amigo_tracking_mothership_params_validate(const amigo_tracking_mothership_params *p);

/**
 * Mothership position and velocity at time @p t_s in asteroid_fixed.
 * @param p        mothership parameters
 * @param t_s      [s] time since the frames coincided
 * @param r_MA_A_m out: [m] position, asteroid_fixed
 * @param v_MA_A_mps out (may be NULL): [m/s] velocity relative to asteroid_fixed, A components
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM.
 */
amigo_status amigo_tracking_mothership_state(const amigo_tracking_mothership_params *p, double t_s,
                                             double r_MA_A_m[3], double v_MA_A_mps[3]);

/** @return defaults: 0.1 mrad angles, 0.5 m range, 30 deg half cone, 10 m .. 20 km, 0.5 m margin. */
amigo_tracking_sensor_params amigo_tracking_sensor_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_tracking_sensor_params_validate(const amigo_tracking_sensor_params *p);

/**
 * Sensor frame (see the file comment) of a mothership at @p r_MA_A_m.
 * @param r_MA_A_m [m] mothership position, asteroid_fixed, non-zero
 * @param dcm_SA   out: row-major, maps A components into S
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (mothership at the origin).
 */
amigo_status amigo_tracking_sensor_frame(const double r_MA_A_m[3], double dcm_SA[9]);

/**
 * Noise-free measurement h(x) and its Jacobian with respect to the EKF state x = (r_RA_A, v_RA_A).
 * @param r_MA_A_m [m] mothership position, asteroid_fixed
 * @param dcm_SA   [-] sensor frame (amigo_tracking_sensor_frame())
 * @param r_RA_A_m [m] robot inflatable centre, asteroid_fixed
 * @param z        out: [rad, rad, m] azimuth, elevation, range
 * @param H        out (may be NULL): 3x6 row-major dz/dx (velocity columns are zero)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (target on the S z axis
 *         or at the mothership: azimuth undefined).
 */
amigo_status amigo_tracking_h(const double r_MA_A_m[3], const double dcm_SA[9], const double r_RA_A_m[3],
                              double z[3], double H[18]);

/**
 * Inverse of the measurement: the robot position of a measurement and dr/dz (3x3 row-major), used to
 * initialise a track from its first measurement.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE.
 */
amigo_status amigo_tracking_h_inverse(const double r_MA_A_m[3], const double dcm_SA[9], const double z[3],
                                      double r_RA_A_m[3], double G[9]);

/**
 * Visibility of the robot from the mothership: range in [min, max], angle off the boresight within
 * the half cone, and the segment from the mothership to (rho - los_margin) along the line of sight
 * clear of the body according to @p los (NULL = no occluder).
 * @param visible out: 1 visible, 0 not
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, or @p los's negative status.
 */
amigo_status amigo_tracking_visible(const amigo_tracking_sensor_params *sp, const double r_MA_A_m[3],
                                    const double r_RA_A_m[3], amigo_tracking_los_fn los, void *los_user,
                                    int *visible);

/**
 * One measurement epoch: the mothership's position at @p t_s, visibility, and when visible the
 * noisy (az, el, rho) (three normal deviates drawn from @p rng, only when visible).
 * @param r_RA_A_m [m] true robot inflatable centre, asteroid_fixed
 * @param out      out: the measurement (out->visible = 0 when not visible)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE, or @p los's status.
 */
amigo_status amigo_tracking_measure(const amigo_tracking_mothership_params *mp, const amigo_tracking_sensor_params *sp,
                                    double t_s, const double r_RA_A_m[3], amigo_tracking_los_fn los, void *los_user,
                                    amigo_swarm_rng *rng, amigo_tracking_measurement *out);

/** Accumulated tracking figures of merit (issue 8 item 6). */
typedef struct amigo_tracking_stats {
    double sum_sq_pos_err_m2;  /**< [m^2] sum of squared position errors of the estimates added */
    unsigned long n_estimates; /**< [-] estimates added */
    unsigned long n_epochs;    /**< [-] measurement epochs added */
    unsigned long n_visible;   /**< [-] epochs at which the robot was visible */
    double sum_sq_vis_err_m2;  /**< [m^2] sum of squared position errors at visible epochs with an estimate */
    unsigned long n_vis_estimates; /**< [-] visible epochs with an estimate */
} amigo_tracking_stats;

/** Zero the accumulators. @return AMIGO_OK, AMIGO_ERR_NULL. */
amigo_status amigo_tracking_stats_reset(amigo_tracking_stats *s);
/**
 * Add one epoch: its visibility and (when @p have_estimate) the estimate's position error.
 * @param r_est_A_m [m] estimated position, asteroid_fixed (ignored when !have_estimate, may be NULL then)
 * @param r_true_A_m [m] true position, asteroid_fixed (idem)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE.
 */
amigo_status amigo_tracking_stats_add(amigo_tracking_stats *s, int visible, int have_estimate,
                                      const double r_est_A_m[3], const double r_true_A_m[3]);
/** @return [m] RMS position error over every epoch with an estimate, coasting through occultations
 *  included (NaN when none): summary.json "tracking.rms_position_error_m". */
double amigo_tracking_stats_rms_position_error_m(const amigo_tracking_stats *s);
/** @return [m] RMS position error over the visible epochs only (the sensor-limited accuracy; NaN when none). */
double amigo_tracking_stats_rms_visible_error_m(const amigo_tracking_stats *s);
/** @return [-] visible epochs / epochs (NaN when none): summary.json "tracking.visible_fraction". */
double amigo_tracking_stats_visible_fraction(const amigo_tracking_stats *s);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_TRACKING_H */
