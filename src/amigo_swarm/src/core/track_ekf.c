/* Mothership EKF per robot: near-constant velocity in asteroid_fixed, bearing + range updates. */
#include "amigo_swarm/track_ekf.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_track_ekf_params amigo_track_ekf_params_default(void)
{
    amigo_track_ekf_params p;
    p.q_accel_m2s3 = 1e-8;
    p.gate_nis = 0.0;
    p.sigma_v0_mps = 0.1;
    p.reacquire_gap_s = 600.0;
    return p;
}

amigo_status amigo_track_ekf_params_validate(const amigo_track_ekf_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(p->q_accel_m2s3 >= 0.0 && isfinite(p->q_accel_m2s3))) return AMIGO_ERR_PARAM;
    if (!(p->gate_nis >= 0.0 && isfinite(p->gate_nis))) return AMIGO_ERR_PARAM;
    if (!(p->sigma_v0_mps > 0.0 && isfinite(p->sigma_v0_mps))) return AMIGO_ERR_PARAM;
    if (!(p->reacquire_gap_s >= 0.0 && isfinite(p->reacquire_gap_s))) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_track_ekf_reset(amigo_track_ekf_state *s)
{
    if (s == NULL) return AMIGO_ERR_NULL;
    memset(s, 0, sizeof *s);
    s->last_nis = NAN;
    s->last_measurement_s = NAN;
    return AMIGO_OK;
}

/* Cholesky of an n x n SPD matrix (n <= 6): L lower, row-major. @return 0 ok, -1 not SPD. */
static int chol(int n, const double *A, double *L)
{
    for (int i = 0; i < n * n; ++i) L[i] = 0.0;
    for (int j = 0; j < n; ++j) {
        double d = A[n * j + j];
        for (int k = 0; k < j; ++k) d -= L[n * j + k] * L[n * j + k];
        if (!(d > 0.0) || !isfinite(d)) return -1;
        L[n * j + j] = sqrt(d);
        for (int i = j + 1; i < n; ++i) {
            double v = A[n * i + j];
            for (int k = 0; k < j; ++k) v -= L[n * i + k] * L[n * j + k];
            L[n * i + j] = v / L[n * j + j];
        }
    }
    return 0;
}

/* b^T A^-1 b with A = L L^T */
static double chol_quad(int n, const double *L, const double *b)
{
    double y[6], q = 0.0;
    for (int i = 0; i < n; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) v -= L[n * i + k] * y[k];
        y[i] = v / L[n * i + i];
        q += y[i] * y[i];
    }
    return q;
}

static int all_finite(const double *a, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(a[i])) return 0;
    return 1;
}

static void symmetrise6(double *P)
{
    for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) {
            double v = 0.5 * (P[6 * i + j] + P[6 * j + i]);
            P[6 * i + j] = v;
            P[6 * j + i] = v;
        }
}

amigo_status amigo_track_ekf_init(const amigo_track_ekf_params *p, amigo_track_ekf_state *s, double t_s,
                                  const double x0[6], const double P0[36])
{
    if (p == NULL || s == NULL || x0 == NULL || P0 == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s) || !all_finite(x0, 6) || !all_finite(P0, 36)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_track_ekf_params_validate(p);
    if (st != AMIGO_OK) return st;
    double L[36];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < i; ++j)
            if (fabs(P0[6 * i + j] - P0[6 * j + i]) > 1e-9 * (fabs(P0[6 * i + j]) + fabs(P0[6 * j + i])) + 1e-300)
                return AMIGO_ERR_RANGE;
    if (chol(6, P0, L) != 0) return AMIGO_ERR_RANGE;
    amigo_track_ekf_reset(s);
    s->initialised = 1;
    s->t_s = t_s;
    memcpy(s->x, x0, sizeof s->x);
    memcpy(s->P, P0, sizeof s->P);
    return AMIGO_OK;
}

amigo_status amigo_track_ekf_init_from_measurement(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                                   amigo_track_ekf_state *s, const amigo_tracking_measurement *m)
{
    if (p == NULL || sp == NULL || s == NULL || m == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_track_ekf_params_validate(p);
    if (st != AMIGO_OK) return st;
    if ((st = amigo_tracking_sensor_params_validate(sp)) != AMIGO_OK) return st;
    if (!m->visible) return AMIGO_ERR_STATE;
    if (!isfinite(m->t_s)) return AMIGO_ERR_NONFINITE;
    double r[3], G[9];
    if ((st = amigo_tracking_h_inverse(m->r_MA_A_m, m->dcm_SA, m->z, r, G)) != AMIGO_OK) return st;
    double Rd[3] = {sp->sigma_az_rad * sp->sigma_az_rad, sp->sigma_el_rad * sp->sigma_el_rad,
                    sp->sigma_range_m * sp->sigma_range_m};
    double x0[6] = {r[0], r[1], r[2], 0.0, 0.0, 0.0}, P0[36];
    memset(P0, 0, sizeof P0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double v = 0.0;
            for (int k = 0; k < 3; ++k) v += G[3 * i + k] * Rd[k] * G[3 * j + k];
            P0[6 * i + j] = v;
        }
    for (int i = 3; i < 6; ++i) P0[6 * i + i] = p->sigma_v0_mps * p->sigma_v0_mps;
    symmetrise6(P0);
    if ((st = amigo_track_ekf_init(p, s, m->t_s, x0, P0)) != AMIGO_OK) return st;
    s->last_measurement_s = m->t_s;
    return AMIGO_OK;
}

amigo_status amigo_track_ekf_process(const amigo_track_ekf_params *p, double dt_s, double F[36], double Q[36])
{
    if (p == NULL || F == NULL || Q == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(dt_s)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_track_ekf_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (dt_s < 0.0) return AMIGO_ERR_RANGE;
    memset(F, 0, 36 * sizeof(double));
    memset(Q, 0, 36 * sizeof(double));
    double q = p->q_accel_m2s3, dt = dt_s;
    for (int i = 0; i < 6; ++i) F[6 * i + i] = 1.0;
    for (int i = 0; i < 3; ++i) {
        F[6 * i + i + 3] = dt;
        Q[6 * i + i] = q * dt * dt * dt / 3.0;
        Q[6 * i + i + 3] = q * dt * dt / 2.0;
        Q[6 * (i + 3) + i] = q * dt * dt / 2.0;
        Q[6 * (i + 3) + i + 3] = q * dt;
    }
    return AMIGO_OK;
}

/* x, P propagated by dt into xo, Po */
static void propagate(const double F[36], const double Q[36], const double x[6], const double P[36], double xo[6],
                      double Po[36])
{
    double FP[36];
    for (int i = 0; i < 6; ++i) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) v += F[6 * i + k] * x[k];
        xo[i] = v;
    }
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) v += F[6 * i + k] * P[6 * k + j];
            FP[6 * i + j] = v;
        }
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double v = Q[6 * i + j];
            for (int k = 0; k < 6; ++k) v += FP[6 * i + k] * F[6 * j + k];
            Po[6 * i + j] = v;
        }
    symmetrise6(Po);
}

amigo_status amigo_track_ekf_predict(const amigo_track_ekf_params *p, amigo_track_ekf_state *s, double t_s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_track_ekf_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (!s->initialised) return AMIGO_ERR_STATE;
    if (t_s < s->t_s) return AMIGO_ERR_RANGE;
    double F[36], Q[36], x[6], P[36];
    if ((st = amigo_track_ekf_process(p, t_s - s->t_s, F, Q)) != AMIGO_OK) return st;
    propagate(F, Q, s->x, s->P, x, P);
    memcpy(s->x, x, sizeof x);
    memcpy(s->P, P, sizeof P);
    s->t_s = t_s;
    return AMIGO_OK;
}

amigo_status amigo_track_ekf_update(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                    amigo_track_ekf_state *s, const amigo_tracking_measurement *m,
                                    double *nis, int *accepted)
{
    if (p == NULL || sp == NULL || s == NULL || m == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_track_ekf_params_validate(p);
    if (st != AMIGO_OK) return st;
    if ((st = amigo_tracking_sensor_params_validate(sp)) != AMIGO_OK) return st;
    if (!isfinite(m->t_s) || (m->visible && (!amigo_v3_isfinite(m->z) || !amigo_v3_isfinite(m->r_MA_A_m) ||
                                             !all_finite(m->dcm_SA, 9))))
        return AMIGO_ERR_NONFINITE;
    if (!s->initialised) return AMIGO_ERR_STATE;
    if (m->t_s < s->t_s) return AMIGO_ERR_RANGE;
    double F[36], Q[36], x[6], P[36];
    if ((st = amigo_track_ekf_process(p, m->t_s - s->t_s, F, Q)) != AMIGO_OK) return st;
    propagate(F, Q, s->x, s->P, x, P);
    if (!m->visible) {
        memcpy(s->x, x, sizeof x);
        memcpy(s->P, P, sizeof P);
        s->t_s = m->t_s;
        if (nis) *nis = NAN;
        if (accepted) *accepted = 0;
        return AMIGO_OK;
    }
    double zp[3], H[18];
    if ((st = amigo_tracking_h(m->r_MA_A_m, m->dcm_SA, x, zp, H)) != AMIGO_OK) return st;
    double y[3] = {m->z[0] - zp[0], m->z[1] - zp[1], m->z[2] - zp[2]};
    y[0] = remainder(y[0], 2.0 * AMIGO_PI);
    double Rd[3] = {sp->sigma_az_rad * sp->sigma_az_rad, sp->sigma_el_rad * sp->sigma_el_rad,
                    sp->sigma_range_m * sp->sigma_range_m};
    double PHt[18], S[9], Si[9];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 3; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) v += P[6 * i + k] * H[6 * j + k];
            PHt[3 * i + j] = v;
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double v = (i == j) ? Rd[i] : 0.0;
            for (int k = 0; k < 6; ++k) v += H[6 * i + k] * PHt[3 * k + j];
            S[3 * i + j] = v;
        }
    if (amigo_m33_inv(Si, S) == 0.0 || !all_finite(Si, 9)) return AMIGO_ERR_RANGE;
    double Siy[3];
    amigo_m33_mul_v3(Siy, Si, y);
    double q = amigo_v3_dot(y, Siy);
    if (nis) *nis = q;
    if (p->gate_nis > 0.0 && q > p->gate_nis) {
        memcpy(s->x, x, sizeof x);
        memcpy(s->P, P, sizeof P);
        s->t_s = m->t_s;
        s->n_rejected++;
        if (accepted) *accepted = 0;
        return AMIGO_OK;
    }
    double K[18];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 3; ++j)
            K[3 * i + j] = PHt[3 * i] * Si[j] + PHt[3 * i + 1] * Si[3 + j] + PHt[3 * i + 2] * Si[6 + j];
    for (int i = 0; i < 6; ++i) x[i] += K[3 * i] * y[0] + K[3 * i + 1] * y[1] + K[3 * i + 2] * y[2];
    /* Joseph form: P = (I - K H) P (I - K H)^T + K R K^T */
    double IKH[36], T[36], Pn[36];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            IKH[6 * i + j] = (i == j ? 1.0 : 0.0) - (K[3 * i] * H[j] + K[3 * i + 1] * H[6 + j] + K[3 * i + 2] * H[12 + j]);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) v += IKH[6 * i + k] * P[6 * k + j];
            T[6 * i + j] = v;
        }
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double v = K[3 * i] * Rd[0] * K[3 * j] + K[3 * i + 1] * Rd[1] * K[3 * j + 1] + K[3 * i + 2] * Rd[2] * K[3 * j + 2];
            for (int k = 0; k < 6; ++k) v += T[6 * i + k] * IKH[6 * j + k];
            Pn[6 * i + j] = v;
        }
    symmetrise6(Pn);
    if (!all_finite(x, 6) || !all_finite(Pn, 36)) return AMIGO_ERR_RANGE;
    memcpy(s->x, x, sizeof x);
    memcpy(s->P, Pn, sizeof Pn);
    s->t_s = m->t_s;
    s->last_nis = q;
    s->last_measurement_s = m->t_s;
    s->n_updates++;
    if (accepted) *accepted = 1;
    return AMIGO_OK;
}

amigo_status amigo_track_ekf_step(const amigo_track_ekf_params *p, const amigo_tracking_sensor_params *sp,
                                  amigo_track_ekf_state *s, const amigo_tracking_measurement *m, int *accepted)
{
    if (p == NULL || sp == NULL || s == NULL || m == NULL) return AMIGO_ERR_NULL;
    int reacquire = s->initialised && m->visible && p->reacquire_gap_s > 0.0 && isfinite(m->t_s) &&
                    m->t_s >= s->t_s && m->t_s - s->last_measurement_s > p->reacquire_gap_s;
    if (!s->initialised || reacquire) {
        if (accepted) *accepted = 0;
        if (!m->visible) return amigo_track_ekf_params_validate(p);
        amigo_status st = amigo_track_ekf_init_from_measurement(p, sp, s, m);
        if (st == AMIGO_OK && accepted) *accepted = 1;
        return st;
    }
    return amigo_track_ekf_update(p, sp, s, m, NULL, accepted);
}

amigo_status amigo_track_ekf_nees(const amigo_track_ekf_state *s, const double x_true[6], double *nees)
{
    if (s == NULL || x_true == NULL || nees == NULL) return AMIGO_ERR_NULL;
    if (!all_finite(x_true, 6)) return AMIGO_ERR_NONFINITE;
    if (!s->initialised) return AMIGO_ERR_STATE;
    double L[36], e[6];
    if (chol(6, s->P, L) != 0) return AMIGO_ERR_RANGE;
    for (int i = 0; i < 6; ++i) e[i] = s->x[i] - x_true[i];
    *nees = chol_quad(6, L, e);
    return AMIGO_OK;
}
