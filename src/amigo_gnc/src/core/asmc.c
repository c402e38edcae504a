/* Adaptive sliding-mode attitude controller, paper eqs 8-15; see asmc.h. */
#include "amigo_gnc/asmc.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_asmc_params amigo_asmc_params_default(void)
{
    /* Same numbers as config/asmc.yaml (the reasoning is written there). */
    amigo_asmc_params p;
    memset(&p, 0, sizeof p);
    p.k1 = 0.02;
    p.tau[0] = 1.0e-2; p.tau[1] = 1.0e-2; p.tau[2] = 2.0e-3;
    p.sigma[0] = 1.5e-7; p.sigma[1] = 1.5e-7; p.sigma[2] = 2.0e-8;
    p.beta = 1.5;
    p.p = 1.0e-6;
    p.k2_0 = 1.0e-2;
    p.k3_0 = 1.0e-6;
    p.k2_max = 2.0e-2;
    p.k3_max = 5.0e-6;
    p.adapt_deadzone = 2.0e-4;
    p.omega_slew_max = 0.01;
    /* 30 uN at 15 mm, 35 mm, both (config/actuators.yaml) */
    p.u_levels_xy[0] = 30e-6 * 0.015;
    p.u_levels_xy[1] = 30e-6 * 0.035;
    p.u_levels_xy[2] = 30e-6 * 0.050;
    p.u_max_z = 1.0e-4;
    p.dt_s = 0.5;
    return p;
}

static int pos_finite(double x) { return isfinite(x) && x > 0.0; }

amigo_status amigo_asmc_params_validate(const amigo_asmc_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos_finite(p->k1) || !isfinite(p->beta) || !(p->beta > 1.0) || !pos_finite(p->p)) return AMIGO_ERR_PARAM;
    for (int i = 0; i < 3; ++i)
        if (!pos_finite(p->tau[i]) || !pos_finite(p->sigma[i])) return AMIGO_ERR_PARAM;
    if (!pos_finite(p->k2_0) || !pos_finite(p->k3_0) || !isfinite(p->k2_max) || !isfinite(p->k3_max) ||
        p->k2_max < p->k2_0 || p->k3_max < p->k3_0)
        return AMIGO_ERR_PARAM;
    if (!isfinite(p->adapt_deadzone) || p->adapt_deadzone < 0.0) return AMIGO_ERR_PARAM;
    if (!isfinite(p->omega_slew_max) || p->omega_slew_max < 0.0) return AMIGO_ERR_PARAM;
    if (!pos_finite(p->u_levels_xy[0]) || !isfinite(p->u_levels_xy[1]) || !isfinite(p->u_levels_xy[2]) ||
        !(p->u_levels_xy[0] < p->u_levels_xy[1]) || !(p->u_levels_xy[1] < p->u_levels_xy[2]))
        return AMIGO_ERR_PARAM;
    if (!pos_finite(p->u_max_z) || !pos_finite(p->dt_s)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_asmc_init(const amigo_asmc_params *p, amigo_asmc_state *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_asmc_params_validate(p);
    if (st != AMIGO_OK) return st;
    s->k2 = p->k2_0;
    s->k3 = p->k3_0;
    s->n_steps = 0;
    return AMIGO_OK;
}

amigo_status amigo_asmc_reset(const amigo_asmc_params *p, amigo_asmc_state *s) { return amigo_asmc_init(p, s); }

double amigo_asmc_sat_levels(const double levels[3], double u, int *level)
{
    double a = fabs(u);
    int idx = 0;
    double m = 0.0;
    if (a >= levels[2]) { idx = 3; m = levels[2]; }
    else if (a >= levels[1]) { idx = 2; m = levels[1]; }
    else if (a >= levels[0]) { idx = 1; m = levels[0]; }
    if (u < 0.0) { idx = -idx; m = -m; }
    if (level != NULL) *level = idx;
    return m;
}

static int q_finite(const double q[4]) { return isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) && isfinite(q[3]); }

amigo_status amigo_asmc_step(const amigo_asmc_params *p, amigo_asmc_state *s, const amigo_asmc_input *in,
                             amigo_asmc_output *out)
{
    if (p == NULL || s == NULL || in == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!q_finite(in->q_RB) || !q_finite(in->q_RT) || !amigo_v3_isfinite(in->omega_BR_B) || !isfinite(s->k2) ||
        !isfinite(s->k3))
        return AMIGO_ERR_NONFINITE;
    double qb[4], qt[4];
    memcpy(qb, in->q_RB, sizeof qb);
    memcpy(qt, in->q_RT, sizeof qt);
    double nb = amigo_q_normalize(qb), nt = amigo_q_normalize(qt);
    if (!(nb >= 0.5 && nb <= 2.0) || !(nt >= 0.5 && nt <= 2.0)) return AMIGO_ERR_RANGE;

    /* error q_TB = q_RT^* (x) q_RB, shortest path */
    double qtc[4], e[4];
    amigo_q_conj(qtc, qt);
    amigo_q_mul(e, qtc, qb);
    if (e[3] < 0.0) { e[0] = -e[0]; e[1] = -e[1]; e[2] = -e[2]; e[3] = -e[3]; }

    const double *w = in->omega_BR_B;
    double S[3], u[3], ua[3] = {0.0, 0.0, 0.0}, usat[3];
    /* eq 10; optional cap of the rate demand k1 ||qv|| at omega_slew_max (0 = the paper's surface) */
    double kq = p->k1, nq = amigo_v3_norm(e);
    if (p->omega_slew_max > 0.0 && p->k1 * nq > p->omega_slew_max) kq = p->omega_slew_max / nq;
    for (int i = 0; i < 3; ++i) S[i] = w[i] + kq * e[i];
    double nS = amigo_v3_norm(S);
    double nxi = sqrt(amigo_v3_dot(e, e) + amigo_v3_dot(w, w) + 1.0);     /* eq 13 */
    if (nS > 0.0)                                                          /* eq 12, S/||S||, guarded */
        for (int i = 0; i < 3; ++i) ua[i] = p->beta * s->k2 * s->k3 * nxi * S[i] / nS;
    for (int i = 0; i < 3; ++i)                                            /* eqs 9, 11 */
        u[i] = -p->tau[i] * S[i] - p->sigma[i] * (S[i] >= 0.0 ? 1.0 : -1.0) - ua[i];
    if (!amigo_v3_isfinite(u)) return AMIGO_ERR_NONFINITE;

    int lev[2];
    usat[0] = amigo_asmc_sat_levels(p->u_levels_xy, u[0], &lev[0]);        /* eq 8 */
    usat[1] = amigo_asmc_sat_levels(p->u_levels_xy, u[1], &lev[1]);
    usat[2] = u[2] > p->u_max_z ? p->u_max_z : (u[2] < -p->u_max_z ? -p->u_max_z : u[2]);
    int saturated = usat[0] != u[0] || usat[1] != u[1] || usat[2] != u[2];

    /* outputs */
    memcpy(out->u_cmd_B, u, sizeof u);
    memcpy(out->u_B, usat, sizeof usat);
    memcpy(out->S, S, sizeof S);
    memcpy(out->q_TB, e, sizeof e);
    memcpy(out->u_a_B, ua, sizeof ua);
    out->k2 = s->k2;
    out->k3 = s->k3;
    out->level_xy[0] = lev[0];
    out->level_xy[1] = lev[1];

    /* eqs 14-15, explicit Euler over one control period, dead zone, clamps */
    if (nS > p->adapt_deadzone) {
        double k2 = s->k2, k3 = s->k3;
        double dk2 = p->beta * k2 * k2 * k2 * k3 * nxi * nS;
        double dk3 = p->p * nxi * nS;
        k2 += p->dt_s * dk2;
        k3 += p->dt_s * dk3;
        s->k2 = k2 > p->k2_max ? p->k2_max : k2;
        s->k3 = k3 > p->k3_max ? p->k3_max : k3;
    }
    s->n_steps++;
    return saturated ? AMIGO_INFO_SATURATED : AMIGO_OK;
}
