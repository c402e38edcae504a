/* Up-righting controller, paper eqs 47-48 on the planar model; see upright.h. */
#include "amigo_gnc/upright.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"
#include "amigo_gnc/asmc.h"

amigo_upright_params amigo_upright_params_default(void)
{
    amigo_upright_params p;
    memset(&p, 0, sizeof p);
    /* Tipped rest states are ~0.5-1 rad from upright. The chip's 1.5e-6 N m about the CoM (more about
     * a ground pivot) gives ~6e-5 rad/s^2 on J ~ 0.027 kg m^2: a 1 rad rest-to-rest swing takes
     * ~2 sqrt(1 / 6e-5) ~ 260 s. k1 = 0.02 keeps the surface's braking demand (k1/2 ... here k1 |e|
     * ~ 0.02 rad/s at 1 rad) within reach (w^2 / (2 a) ~ 3 rad of stopping room); tau makes
     * tau |s| reach u_max at |s| ~ 1.5e-4 rad/s (bang-bang outside a small band). */
    p.k1 = 0.02;
    p.tau = 1.0e-2;
    p.sigma = 1.5e-7;
    p.beta = 1.5;
    p.p = 1.0e-6;
    p.k2_0 = 1.0e-2;
    p.k3_0 = 1.0e-6;
    p.k2_max = 2.0e-2;
    p.k3_max = 5.0e-6;
    p.u_levels[0] = 30e-6 * 0.015;
    p.u_levels[1] = 30e-6 * 0.035;
    p.u_levels[2] = 30e-6 * 0.050;
    p.thrust_per_nozzle_n = 30e-6;
    p.x_ref_m = 0.0;
    p.y_c1_ref_m = 0.0;
    p.tol_theta_rad = 0.02;
    p.tol_rate_radps = 2e-4;
    p.lift_tilt_rad = 0.35;
    p.v_lift_mps = 1.5e-3;          /* ~0.4 m of rise over the ~130 s turn at 1e-4 m/s^2 */
    p.v_descent_max_mps = 7e-4;   /* edge-first landing kick (1 + e) m v d / J ~ 4e-3 rad/s: cannot re-tip */
    p.air_height_m = 1e-3;        /* regolith sinkage is micrometres (m g / K) */
    p.lean_gain_radpmps = 30.0;   /* 1 cm/s -> 0.3 rad: the 8-nozzle braking thrust then has 30 % sideways */
    p.lean_max_rad = 0.3;
    p.dt_s = 0.5;
    return p;
}

static int pos(double x) { return isfinite(x) && x > 0.0; }

amigo_status amigo_upright_params_validate(const amigo_upright_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos(p->k1) || !pos(p->tau) || !pos(p->sigma) || !isfinite(p->beta) || !(p->beta > 1.0) || !pos(p->p) ||
        !pos(p->k2_0) || !pos(p->k3_0) || !isfinite(p->k2_max) || !isfinite(p->k3_max) || p->k2_max < p->k2_0 ||
        p->k3_max < p->k3_0)
        return AMIGO_ERR_PARAM;
    if (!pos(p->u_levels[0]) || !isfinite(p->u_levels[1]) || !isfinite(p->u_levels[2]) ||
        !(p->u_levels[0] < p->u_levels[1]) || !(p->u_levels[1] < p->u_levels[2]))
        return AMIGO_ERR_PARAM;
    if (!pos(p->thrust_per_nozzle_n) || !isfinite(p->x_ref_m) || !isfinite(p->y_c1_ref_m) || !pos(p->tol_theta_rad) ||
        !pos(p->tol_rate_radps) || !pos(p->lift_tilt_rad) || !pos(p->v_lift_mps) ||
        !pos(p->v_descent_max_mps) || !pos(p->air_height_m) || !isfinite(p->lean_gain_radpmps) || p->lean_gain_radpmps < 0.0 ||
        !isfinite(p->lean_max_rad) || p->lean_max_rad < 0.0 || p->lean_max_rad >= p->lift_tilt_rad || !pos(p->dt_s))
        return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_upright_init(const amigo_upright_params *p, amigo_upright_state *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_upright_params_validate(p);
    if (st != AMIGO_OK) return st;
    s->k2 = p->k2_0;
    s->k3 = p->k3_0;
    s->n_steps = 0;
    return AMIGO_OK;
}

amigo_status amigo_upright_reset(const amigo_upright_params *p, amigo_upright_state *s) { return amigo_upright_init(p, s); }

amigo_status amigo_upright_step(const amigo_upright_params *p, amigo_upright_state *s, const amigo_upright_input *in,
                                amigo_upright_output *out)
{
    if (p == NULL || s == NULL || in == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(in->x_m) || !isfinite(in->y_c1_m) || !isfinite(in->theta_rad) || !isfinite(in->xdot_mps) ||
        !isfinite(in->ydot_mps) || !isfinite(in->thetadot_radps) || !isfinite(s->k2) || !isfinite(s->k3))
        return AMIGO_ERR_NONFINITE;
    amigo_upright_output o;
    memset(&o, 0, sizeof o);
    /* tilt error wrapped to (-pi, pi] */
    double e_up = remainder(in->theta_rad - 0.5 * AMIGO_PI, 2.0 * AMIGO_PI);
    double lean = p->lean_gain_radpmps * in->xdot_mps;
    if (lean > p->lean_max_rad) lean = p->lean_max_rad;
    if (lean < -p->lean_max_rad) lean = -p->lean_max_rad;
    double e_th = e_up - lean;
    o.theta_ref_rad = 0.5 * AMIGO_PI + lean;
    o.E[0] = in->x_m - p->x_ref_m;                       /* eq 47 */
    o.E[1] = in->y_c1_m - p->y_c1_ref_m;
    o.E[2] = e_up;
    double xi[3] = {in->xdot_mps, in->ydot_mps, in->thetadot_radps};   /* eq 48 */
    double nxi_a = sqrt(amigo_v3_dot(xi, xi) + 1.0);
    double nE = amigo_v3_norm(o.E);
    o.s = in->thetadot_radps + p->k1 * e_th;
    double sg = o.s >= 0.0 ? 1.0 : -1.0;
    o.u_cmd_nm = -p->tau * o.s - p->sigma * sg - p->beta * s->k2 * s->k3 * nxi_a * sg;
    o.done = fabs(e_up) <= p->tol_theta_rad && fabs(e_th) <= p->tol_theta_rad &&
             fabs(in->thetadot_radps) <= p->tol_rate_radps;
    if (o.done) {
        o.u_nm = 0.0;
        o.level = 0;
    } else {
        o.u_nm = amigo_asmc_sat_levels(p->u_levels, o.u_cmd_nm, &o.level);
    }
    o.lift = (!o.done && fabs(e_up) > p->lift_tilt_rad && in->ydot_mps < p->v_lift_mps) ||
             (in->ydot_mps < -p->v_descent_max_mps && in->y_c1_m > p->air_height_m);
    int m = o.level < 0 ? -o.level : o.level;
    o.n_nozzles = m == 3 ? 2 : (m > 0 ? 1 : 0);
    o.thrust_n = o.n_nozzles * p->thrust_per_nozzle_n;
    /* eqs 14-15 with ||E||, explicit Euler over dt, clamped */
    double k2 = s->k2 + p->dt_s * p->beta * s->k2 * s->k2 * s->k2 * s->k3 * nxi_a * nE;
    double k3 = s->k3 + p->dt_s * p->p * nxi_a * nE;
    s->k2 = k2 > p->k2_max ? p->k2_max : k2;
    s->k3 = k3 > p->k3_max ? p->k3_max : k3;
    s->n_steps++;
    *out = o;
    return o.u_nm != o.u_cmd_nm ? AMIGO_INFO_SATURATED : AMIGO_OK;
}

amigo_status amigo_upright_input_from_3d(const double q_AB[4], const double omega_BA_B[3], const double n_A[3], int axis,
                                         amigo_upright_input *in)
{
    if (q_AB == NULL || omega_BA_B == NULL || n_A == NULL || in == NULL) return AMIGO_ERR_NULL;
    for (int i = 0; i < 4; ++i)
        if (!isfinite(q_AB[i])) return AMIGO_ERR_NONFINITE;
    if (!amigo_v3_isfinite(omega_BA_B) || !amigo_v3_isfinite(n_A)) return AMIGO_ERR_NONFINITE;
    if (axis != 0 && axis != 1) return AMIGO_ERR_RANGE;
    double q[4], n[3], nB[3];
    memcpy(q, q_AB, sizeof q);
    amigo_v3_copy(n, n_A);
    if (amigo_q_normalize(q) == 0.0 || amigo_v3_normalize(n) == 0.0) return AMIGO_ERR_RANGE;
    amigo_q_rotate_inv(nB, q, n);
    amigo_upright_input r;
    memset(&r, 0, sizeof r);
    if (axis == 0) {
        r.theta_rad = 0.5 * AMIGO_PI + atan2(nB[1], nB[2]);
        r.thetadot_radps = omega_BA_B[0];
    } else {
        r.theta_rad = 0.5 * AMIGO_PI - atan2(nB[0], nB[2]);
        r.thetadot_radps = omega_BA_B[1];
    }
    *in = r;
    return AMIGO_OK;
}
