/* The mothership's swarm tracker: per-robot EKFs, figures of merit. */
#include "amigo_swarm/tracker.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_tracker_params amigo_tracker_params_default(void)
{
    amigo_tracker_params p;
    p.mothership = amigo_tracking_mothership_params_default();
    p.sensor = amigo_tracking_sensor_params_default();
    p.ekf = amigo_track_ekf_params_default();
    return p;
}

amigo_status amigo_tracker_params_validate(const amigo_tracker_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_tracking_mothership_params_validate(&p->mothership);
    if (st != AMIGO_OK) return st;
    if ((st = amigo_tracking_sensor_params_validate(&p->sensor)) != AMIGO_OK) return st;
    return amigo_track_ekf_params_validate(&p->ekf);
}

amigo_status amigo_tracker_init(const amigo_tracker_params *p, size_t n_robots, uint64_t seed, amigo_tracker *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_tracker_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (n_robots == 0 || n_robots > AMIGO_TRACKER_MAX_ROBOTS) return AMIGO_ERR_CAPACITY;
    memset(s, 0, sizeof *s);
    s->n_robots = n_robots;
    s->t_last_s = -INFINITY;
    amigo_swarm_rng_init(&s->rng, seed);
    for (size_t i = 0; i < n_robots; ++i) {
        amigo_track_ekf_reset(&s->ekf[i]);
        amigo_tracking_stats_reset(&s->stats[i]);
    }
    amigo_tracking_stats_reset(&s->total);
    return AMIGO_OK;
}

amigo_status amigo_tracker_step(const amigo_tracker_params *p, amigo_tracker *s, double t_s, const double *r_true_A_m,
                                amigo_tracking_los_fn los, void *los_user, int *visible)
{
    if (p == NULL || s == NULL || r_true_A_m == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_tracker_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (s->n_robots == 0 || s->n_robots > AMIGO_TRACKER_MAX_ROBOTS) return AMIGO_ERR_PARAM;
    if (!(t_s > s->t_last_s)) return AMIGO_ERR_RANGE;
    for (size_t i = 0; i < s->n_robots; ++i)
        if (!amigo_v3_isfinite(&r_true_A_m[3 * i])) return AMIGO_ERR_NONFINITE;
    for (size_t i = 0; i < s->n_robots; ++i) {
        const double *r = &r_true_A_m[3 * i];
        amigo_tracking_measurement m;
        if ((st = amigo_tracking_measure(&p->mothership, &p->sensor, t_s, r, los, los_user, &s->rng, &m)) != AMIGO_OK)
            return st;
        if ((st = amigo_track_ekf_step(&p->ekf, &p->sensor, &s->ekf[i], &m, NULL)) < 0) return st;
        s->last[i] = m;
        int have = s->ekf[i].initialised;
        amigo_tracking_stats_add(&s->stats[i], m.visible, have, s->ekf[i].x, r);
        amigo_tracking_stats_add(&s->total, m.visible, have, s->ekf[i].x, r);
        if (visible) visible[i] = m.visible;
    }
    s->t_last_s = t_s;
    return AMIGO_OK;
}

amigo_status amigo_tracker_estimate(const amigo_tracker *s, size_t i, double x[6], double P[36], int *valid)
{
    if (s == NULL || x == NULL || valid == NULL) return AMIGO_ERR_NULL;
    if (i >= s->n_robots) return AMIGO_ERR_RANGE;
    *valid = s->ekf[i].initialised;
    memcpy(x, s->ekf[i].x, 6 * sizeof(double));
    if (P) memcpy(P, s->ekf[i].P, 36 * sizeof(double));
    return AMIGO_OK;
}

amigo_status amigo_tracker_figures(const amigo_tracker *s, double *rms_position_error_m, double *visible_fraction)
{
    if (s == NULL || rms_position_error_m == NULL || visible_fraction == NULL) return AMIGO_ERR_NULL;
    *rms_position_error_m = amigo_tracking_stats_rms_visible_error_m(&s->total);
    *visible_fraction = amigo_tracking_stats_visible_fraction(&s->total);
    return AMIGO_OK;
}

double amigo_tracker_rms_all_epochs_m(const amigo_tracker *s)
{
    return s ? amigo_tracking_stats_rms_position_error_m(&s->total) : NAN;
}
