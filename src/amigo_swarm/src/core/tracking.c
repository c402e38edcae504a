/* Mothership tracking: motion, bearing + range measurement model, visibility, figures of merit. */
#include "amigo_swarm/tracking.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

amigo_tracking_mothership_params amigo_tracking_mothership_params_default(void)
{
    amigo_tracking_mothership_params p;
    memset(&p, 0, sizeof p);
    p.mode = AMIGO_TRACKING_STATION;
    p.frame = AMIGO_TRACKING_FRAME_INERTIAL;
    p.r_station_m[0] = 2000.0;
    p.orbit_radius_m = 2000.0;
    p.orbit_inclination_rad = 0.0;
    p.orbit_raan_rad = 0.0;
    p.orbit_phase0_rad = 0.0;
    p.orbit_rate_rads = 0.0;
    /* Itokawa's sidereal spin period 12.132 h (NOTES.md / bodies.h) */
    p.spin_rate_rads = 2.0 * AMIGO_PI / (12.132 * 3600.0);
    return p;
}

amigo_status amigo_tracking_mothership_params_validate(const amigo_tracking_mothership_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (p->mode != AMIGO_TRACKING_STATION && p->mode != AMIGO_TRACKING_ORBIT) return AMIGO_ERR_PARAM;
    if (p->frame != AMIGO_TRACKING_FRAME_INERTIAL && p->frame != AMIGO_TRACKING_FRAME_FIXED) return AMIGO_ERR_PARAM;
    if (!isfinite(p->spin_rate_rads)) return AMIGO_ERR_PARAM;
    if (p->mode == AMIGO_TRACKING_STATION) {
        if (!amigo_v3_isfinite(p->r_station_m) || !(amigo_v3_norm(p->r_station_m) > 0.0)) return AMIGO_ERR_PARAM;
    } else {
        if (!(isfinite(p->orbit_radius_m) && p->orbit_radius_m > 0.0)) return AMIGO_ERR_PARAM;
        if (!(p->orbit_inclination_rad >= 0.0 && p->orbit_inclination_rad <= AMIGO_PI)) return AMIGO_ERR_PARAM;
        if (!isfinite(p->orbit_raan_rad) || !isfinite(p->orbit_phase0_rad) || !isfinite(p->orbit_rate_rads))
            return AMIGO_ERR_PARAM;
    }
    return AMIGO_OK;
}

amigo_status amigo_tracking_mothership_state(const amigo_tracking_mothership_params *p, double t_s,
                                             double r_MA_A_m[3], double v_MA_A_mps[3])
{
    if (p == NULL || r_MA_A_m == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_tracking_mothership_params_validate(p);
    if (st != AMIGO_OK) return st;
    double r_F[3], v_F[3];
    if (p->mode == AMIGO_TRACKING_STATION) {
        amigo_v3_copy(r_F, p->r_station_m);
        amigo_v3_set(v_F, 0.0, 0.0, 0.0);
    } else {
        double u = p->orbit_phase0_rad + p->orbit_rate_rads * t_s;
        double R = p->orbit_radius_m, n = p->orbit_rate_rads;
        double ci = cos(p->orbit_inclination_rad), si = sin(p->orbit_inclination_rad);
        double cO = cos(p->orbit_raan_rad), sO = sin(p->orbit_raan_rad);
        /* r = Rz(raan) Rx(inc) [R cos u, R sin u, 0] */
        double x = R * cos(u), y = R * sin(u);
        double vx = -R * n * sin(u), vy = R * n * cos(u);
        r_F[0] = cO * x - sO * ci * y; r_F[1] = sO * x + cO * ci * y; r_F[2] = si * y;
        v_F[0] = cO * vx - sO * ci * vy; v_F[1] = sO * vx + cO * ci * vy; v_F[2] = si * vy;
    }
    if (p->frame == AMIGO_TRACKING_FRAME_FIXED) {
        amigo_v3_copy(r_MA_A_m, r_F);
        if (v_MA_A_mps != NULL) amigo_v3_copy(v_MA_A_mps, v_F);
        return AMIGO_OK;
    }
    /* inertial: r_A = Rz(-w t) r_N; v_A = Rz(-w t) (v_N - w x r_N) */
    double w = p->spin_rate_rads, th = w * t_s, c = cos(th), s = sin(th);
    double vr[3] = {v_F[0] + w * r_F[1], v_F[1] - w * r_F[0], v_F[2]};
    r_MA_A_m[0] = c * r_F[0] + s * r_F[1];
    r_MA_A_m[1] = -s * r_F[0] + c * r_F[1];
    r_MA_A_m[2] = r_F[2];
    if (v_MA_A_mps != NULL) {
        v_MA_A_mps[0] = c * vr[0] + s * vr[1];
        v_MA_A_mps[1] = -s * vr[0] + c * vr[1];
        v_MA_A_mps[2] = vr[2];
    }
    return AMIGO_OK;
}

amigo_tracking_sensor_params amigo_tracking_sensor_params_default(void)
{
    amigo_tracking_sensor_params p;
    p.sigma_az_rad = 1e-4;
    p.sigma_el_rad = 1e-4;
    p.sigma_range_m = 0.5;
    p.fov_half_angle_rad = 30.0 * AMIGO_PI / 180.0;
    p.min_range_m = 10.0;
    p.max_range_m = 20000.0;
    p.los_margin_m = 0.5;
    return p;
}

amigo_status amigo_tracking_sensor_params_validate(const amigo_tracking_sensor_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(p->sigma_az_rad > 0.0 && isfinite(p->sigma_az_rad))) return AMIGO_ERR_PARAM;
    if (!(p->sigma_el_rad > 0.0 && isfinite(p->sigma_el_rad))) return AMIGO_ERR_PARAM;
    if (!(p->sigma_range_m > 0.0 && isfinite(p->sigma_range_m))) return AMIGO_ERR_PARAM;
    if (!(p->fov_half_angle_rad > 0.0 && p->fov_half_angle_rad < 0.5 * AMIGO_PI)) return AMIGO_ERR_PARAM;
    if (!(p->min_range_m >= 0.0 && isfinite(p->min_range_m))) return AMIGO_ERR_PARAM;
    if (!(p->max_range_m > p->min_range_m && isfinite(p->max_range_m))) return AMIGO_ERR_PARAM;
    if (!(p->los_margin_m >= 0.0 && isfinite(p->los_margin_m))) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_tracking_sensor_frame(const double r_MA_A_m[3], double dcm_SA[9])
{
    if (r_MA_A_m == NULL || dcm_SA == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_MA_A_m)) return AMIGO_ERR_NONFINITE;
    double x[3];
    amigo_v3_scale(x, -1.0, r_MA_A_m);
    if (!(amigo_v3_normalize(x) > 0.0)) return AMIGO_ERR_RANGE;
    double ref[3] = {0.0, 0.0, 1.0};
    if (fabs(x[2]) > 0.999999) amigo_v3_set(ref, 1.0, 0.0, 0.0);
    double z[3], y[3];
    amigo_v3_axpy(z, ref, -amigo_v3_dot(ref, x), x);
    amigo_v3_normalize(z);
    amigo_v3_cross(y, z, x);
    for (int j = 0; j < 3; ++j) {
        dcm_SA[j] = x[j];
        dcm_SA[3 + j] = y[j];
        dcm_SA[6 + j] = z[j];
    }
    return AMIGO_OK;
}

static int m9_isfinite(const double m[9])
{
    for (int i = 0; i < 9; ++i)
        if (!isfinite(m[i])) return 0;
    return 1;
}

amigo_status amigo_tracking_h(const double r_MA_A_m[3], const double dcm_SA[9], const double r_RA_A_m[3],
                              double z[3], double H[18])
{
    if (r_MA_A_m == NULL || dcm_SA == NULL || r_RA_A_m == NULL || z == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_MA_A_m) || !amigo_v3_isfinite(r_RA_A_m) || !m9_isfinite(dcm_SA))
        return AMIGO_ERR_NONFINITE;
    double dA[3], d[3];
    amigo_v3_sub(dA, r_RA_A_m, r_MA_A_m);
    amigo_m33_mul_v3(d, dcm_SA, dA);
    double rho2 = amigo_v3_dot(d, d), h2 = d[0] * d[0] + d[1] * d[1];
    if (!(h2 > 0.0)) return AMIGO_ERR_RANGE;
    double rho = sqrt(rho2), h = sqrt(h2);
    z[0] = atan2(d[1], d[0]);
    z[1] = atan2(d[2], h); /* = asin(d_z / rho), better conditioned */
    z[2] = rho;
    if (H != NULL) {
        /* rows of dz/dd_S */
        double J[9] = {-d[1] / h2, d[0] / h2, 0.0,
                       -d[0] * d[2] / (rho2 * h), -d[1] * d[2] / (rho2 * h), h / rho2,
                       d[0] / rho, d[1] / rho, d[2] / rho};
        double JA[9];
        amigo_m33_mul(JA, J, dcm_SA); /* dz/dr_A = J dcm_SA */
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 6; ++j) H[6 * i + j] = j < 3 ? JA[3 * i + j] : 0.0;
    }
    return AMIGO_OK;
}

amigo_status amigo_tracking_h_inverse(const double r_MA_A_m[3], const double dcm_SA[9], const double z[3],
                                      double r_RA_A_m[3], double G[9])
{
    if (r_MA_A_m == NULL || dcm_SA == NULL || z == NULL || r_RA_A_m == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_MA_A_m) || !amigo_v3_isfinite(z) || !m9_isfinite(dcm_SA)) return AMIGO_ERR_NONFINITE;
    double ca = cos(z[0]), sa = sin(z[0]), ce = cos(z[1]), se = sin(z[1]), rho = z[2];
    double u[3] = {ce * ca, ce * sa, se};
    double dS[3];
    amigo_v3_scale(dS, rho, u);
    double dA[3];
    amigo_m33t_mul_v3(dA, dcm_SA, dS);
    amigo_v3_add(r_RA_A_m, r_MA_A_m, dA);
    if (G != NULL) {
        /* dd_S/d(az, el, rho) columns */
        double K[9] = {-rho * ce * sa, -rho * se * ca, ce * ca,
                       rho * ce * ca, -rho * se * sa, ce * sa,
                       0.0, rho * ce, se};
        /* G = dcm_SA^T K */
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                G[3 * i + j] = dcm_SA[i] * K[j] + dcm_SA[3 + i] * K[3 + j] + dcm_SA[6 + i] * K[6 + j];
    }
    return AMIGO_OK;
}

amigo_status amigo_tracking_ellipsoid_los(void *user, const double origin_A_m[3], const double dir_A[3],
                                          double t_max_m, int *hit)
{
    const amigo_tracking_ellipsoid *e = (const amigo_tracking_ellipsoid *)user;
    if (e == NULL || origin_A_m == NULL || dir_A == NULL || hit == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(origin_A_m) || !amigo_v3_isfinite(dir_A) || !isfinite(t_max_m)) return AMIGO_ERR_NONFINITE;
    double o[3], d[3];
    for (int i = 0; i < 3; ++i) {
        if (!(e->semi_axes_m[i] > 0.0 && isfinite(e->semi_axes_m[i]))) return AMIGO_ERR_PARAM;
        o[i] = origin_A_m[i] / e->semi_axes_m[i];
        d[i] = dir_A[i] / e->semi_axes_m[i];
    }
    double A = amigo_v3_dot(d, d), B = amigo_v3_dot(o, d), C = amigo_v3_dot(o, o) - 1.0;
    if (C <= 0.0) { *hit = 1; return AMIGO_OK; } /* origin inside or on the body */
    double disc = B * B - A * C;
    if (!(A > 0.0) || disc < 0.0) { *hit = 0; return AMIGO_OK; }
    double t1 = (-B - sqrt(disc)) / A; /* nearer root; both roots share a sign since C > 0 */
    *hit = (t1 >= 0.0 && t1 <= t_max_m) ? 1 : 0;
    return AMIGO_OK;
}

amigo_status amigo_tracking_mesh_los(void *user, const double origin_A_m[3], const double dir_A[3],
                                     double t_max_m, int *hit)
{
    return amigo_surface_raycast((const amigo_bvh *)user, origin_A_m, dir_A, t_max_m, hit, NULL, NULL);
}

amigo_status amigo_tracking_visible(const amigo_tracking_sensor_params *sp, const double r_MA_A_m[3],
                                    const double r_RA_A_m[3], amigo_tracking_los_fn los, void *los_user,
                                    int *visible)
{
    if (sp == NULL || r_MA_A_m == NULL || r_RA_A_m == NULL || visible == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_MA_A_m) || !amigo_v3_isfinite(r_RA_A_m)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_tracking_sensor_params_validate(sp);
    if (st != AMIGO_OK) return st;
    double d[3], b[3];
    amigo_v3_sub(d, r_RA_A_m, r_MA_A_m);
    double rho = amigo_v3_norm(d);
    amigo_v3_scale(b, -1.0, r_MA_A_m);
    double rm = amigo_v3_normalize(b);
    if (!(rho >= sp->min_range_m && rho <= sp->max_range_m) || !(rm > 0.0) || !(rho > 0.0)) {
        *visible = 0;
        return AMIGO_OK;
    }
    if (amigo_v3_dot(d, b) / rho < cos(sp->fov_half_angle_rad)) {
        *visible = 0;
        return AMIGO_OK;
    }
    int hit = 0;
    double t_max = rho - sp->los_margin_m;
    if (los != NULL && t_max > 0.0) {
        double u[3];
        amigo_v3_scale(u, 1.0 / rho, d);
        st = los(los_user, r_MA_A_m, u, t_max, &hit);
        if (st < 0) return st;
    }
    *visible = hit ? 0 : 1;
    return AMIGO_OK;
}

amigo_status amigo_tracking_measure(const amigo_tracking_mothership_params *mp, const amigo_tracking_sensor_params *sp,
                                    double t_s, const double r_RA_A_m[3], amigo_tracking_los_fn los, void *los_user,
                                    amigo_swarm_rng *rng, amigo_tracking_measurement *out)
{
    if (mp == NULL || sp == NULL || r_RA_A_m == NULL || rng == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s) || !amigo_v3_isfinite(r_RA_A_m)) return AMIGO_ERR_NONFINITE;
    amigo_tracking_measurement m;
    memset(&m, 0, sizeof m);
    m.t_s = t_s;
    amigo_status st = amigo_tracking_mothership_state(mp, t_s, m.r_MA_A_m, NULL);
    if (st != AMIGO_OK) return st;
    if ((st = amigo_tracking_sensor_frame(m.r_MA_A_m, m.dcm_SA)) != AMIGO_OK) return st;
    if ((st = amigo_tracking_visible(sp, m.r_MA_A_m, r_RA_A_m, los, los_user, &m.visible)) < 0) return st;
    if (m.visible) {
        if ((st = amigo_tracking_h(m.r_MA_A_m, m.dcm_SA, r_RA_A_m, m.z, NULL)) != AMIGO_OK) return st;
        m.z[0] += sp->sigma_az_rad * amigo_swarm_rng_normal(rng);
        m.z[1] += sp->sigma_el_rad * amigo_swarm_rng_normal(rng);
        m.z[2] += sp->sigma_range_m * amigo_swarm_rng_normal(rng);
    }
    *out = m;
    return AMIGO_OK;
}

amigo_status amigo_tracking_stats_reset(amigo_tracking_stats *s)
{
    if (s == NULL) return AMIGO_ERR_NULL;
    memset(s, 0, sizeof *s);
    return AMIGO_OK;
}

amigo_status amigo_tracking_stats_add(amigo_tracking_stats *s, int visible, int have_estimate,
                                      const double r_est_A_m[3], const double r_true_A_m[3])
{
    if (s == NULL) return AMIGO_ERR_NULL;
    double e2 = 0.0;
    if (have_estimate) {
        if (r_est_A_m == NULL || r_true_A_m == NULL) return AMIGO_ERR_NULL;
        if (!amigo_v3_isfinite(r_est_A_m) || !amigo_v3_isfinite(r_true_A_m)) return AMIGO_ERR_NONFINITE;
        double e[3];
        amigo_v3_sub(e, r_est_A_m, r_true_A_m);
        e2 = amigo_v3_dot(e, e);
    }
    s->n_epochs++;
    if (visible) s->n_visible++;
    if (have_estimate) {
        s->n_estimates++;
        s->sum_sq_pos_err_m2 += e2;
        if (visible) {
            s->n_vis_estimates++;
            s->sum_sq_vis_err_m2 += e2;
        }
    }
    return AMIGO_OK;
}

double amigo_tracking_stats_rms_position_error_m(const amigo_tracking_stats *s)
{
    if (s == NULL || s->n_estimates == 0) return NAN;
    return sqrt(s->sum_sq_pos_err_m2 / (double)s->n_estimates);
}

double amigo_tracking_stats_rms_visible_error_m(const amigo_tracking_stats *s)
{
    if (s == NULL || s->n_vis_estimates == 0) return NAN;
    return sqrt(s->sum_sq_vis_err_m2 / (double)s->n_vis_estimates);
}

double amigo_tracking_stats_visible_fraction(const amigo_tracking_stats *s)
{
    if (s == NULL || s->n_epochs == 0) return NAN;
    return (double)s->n_visible / (double)s->n_epochs;
}
