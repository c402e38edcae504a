/* Free-flight attitude simulation: gyrostat + ASMC + actuator bridge, RK4; see attsim.h. */
#include "amigo_gnc/attsim.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

void amigo_attsim_robot_inertia(double J_B_kgm2[9], double *mass_kg, double *com_above_cube_m)
{
    /* NOTES.md: 1.0 kg 10 cm cube; 1 m Mylar sphere, 1.27e-5 m thick, 1390 kg/m^3, on top of the cube */
    const double m_c = 1.0, a = 0.10;
    const double R = 0.5, t = 1.27e-5, rho = 1390.0;
    const double m_s = 4.0 * AMIGO_PI * R * R * t * rho;   /* thin shell: 0.05546 kg */
    const double z_s = a / 2.0 + R;                        /* sphere centre above the cube centre */
    const double m = m_c + m_s;
    const double z_cm = m_s * z_s / m;                     /* CoM above the cube centre */
    const double Jc = m_c * a * a / 6.0;                   /* cube about its centre, any axis */
    const double Js = 2.0 / 3.0 * m_s * R * R;             /* thin spherical shell about its centre */
    const double Jxx = Jc + m_c * z_cm * z_cm + Js + m_s * (z_s - z_cm) * (z_s - z_cm);
    const double Jzz = Jc + Js;
    memset(J_B_kgm2, 0, 9 * sizeof(double));
    J_B_kgm2[0] = Jxx;
    J_B_kgm2[4] = Jxx;
    J_B_kgm2[8] = Jzz;
    if (mass_kg != NULL) *mass_kg = m;
    if (com_above_cube_m != NULL) *com_above_cube_m = z_cm;
}

amigo_attsim_params amigo_attsim_params_default(void)
{
    amigo_attsim_params p;
    memset(&p, 0, sizeof p);
    p.body = amigo_gyrostat_params_default();
    amigo_attsim_robot_inertia(p.body.J_B_kgm2, NULL, NULL);
    p.asmc = amigo_asmc_params_default();
    p.act = amigo_actuators_params_default();
    amigo_q_identity(p.q_RT);
    p.h_s = 0.25;
    p.t_end_s = 6000.0;
    p.tol_qv = 0.01;
    p.tol_omega_radps = 2e-4;
    return p;
}

amigo_status amigo_attsim_params_validate(const amigo_attsim_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (amigo_gyrostat_params_validate(&p->body) != AMIGO_OK || amigo_asmc_params_validate(&p->asmc) != AMIGO_OK ||
        amigo_actuators_params_validate(&p->act) != AMIGO_OK)
        return AMIGO_ERR_PARAM;
    if (fabs(p->asmc.dt_s - p->act.valve_period_s) > 1e-9 * p->asmc.dt_s) return AMIGO_ERR_PARAM;
    for (int i = 0; i < 4; ++i)
        if (!isfinite(p->q_RT[i])) return AMIGO_ERR_PARAM;
    double n = sqrt(p->q_RT[0] * p->q_RT[0] + p->q_RT[1] * p->q_RT[1] + p->q_RT[2] * p->q_RT[2] + p->q_RT[3] * p->q_RT[3]);
    if (fabs(n - 1.0) > 1e-6) return AMIGO_ERR_PARAM;
    if (!isfinite(p->h_s) || !(p->h_s > 0.0) || p->h_s > p->asmc.dt_s * (1.0 + 1e-12)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->t_end_s) || !(p->t_end_s > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->tol_qv) || !(p->tol_qv > 0.0) || !isfinite(p->tol_omega_radps) || !(p->tol_omega_radps > 0.0))
        return AMIGO_ERR_PARAM;
    if (!amigo_v3_isfinite(p->L_const_B_nm)) return AMIGO_ERR_PARAM;
    if (p->stuck_closed_mask >= (1u << AMIGO_ACTUATORS_N_NOZZLES)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->wheel_speed0_radps) || fabs(p->wheel_speed0_radps) > p->act.wheel_max_speed_radps)
        return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

/* ---------------- bang-bang bound ---------------- */

double amigo_attsim_double_integrator_time(double x0, double v0, double a)
{
    if (!isfinite(x0) || !isfinite(v0) || !isfinite(a) || !(a > 0.0)) return NAN;
    double s = x0 + v0 * fabs(v0) / (2.0 * a); /* > 0: above the switching curve, decelerate with -a first */
    if (s > 0.0) return (v0 + 2.0 * sqrt(0.5 * v0 * v0 + a * x0)) / a;
    if (s < 0.0) return (-v0 + 2.0 * sqrt(0.5 * v0 * v0 - a * x0)) / a;
    return fabs(v0) / a;
}

/* shortest-path error q_TB = q_RT^* (x) q_RB (both normalised copies), w >= 0 */
static void error_quat(double e[4], const double q_RB[4], const double q_RT[4])
{
    double qb[4], qt[4], qtc[4];
    memcpy(qb, q_RB, sizeof qb);
    memcpy(qt, q_RT, sizeof qt);
    amigo_q_normalize(qb);
    amigo_q_normalize(qt);
    amigo_q_conj(qtc, qt);
    amigo_q_mul(e, qtc, qb);
    if (e[3] < 0.0) { e[0] = -e[0]; e[1] = -e[1]; e[2] = -e[2]; e[3] = -e[3]; }
}

amigo_status amigo_attsim_bangbang_bound(const double J_B_kgm2[9], const double u_max_B_nm[3], const double q_RB[4],
                                         const double omega_BR_B[3], const double q_RT[4], double t_axis_s[3],
                                         double *t_bound_s)
{
    if (J_B_kgm2 == NULL || u_max_B_nm == NULL || q_RB == NULL || omega_BR_B == NULL || q_RT == NULL ||
        t_bound_s == NULL)
        return AMIGO_ERR_NULL;
    for (int i = 0; i < 4; ++i)
        if (!isfinite(q_RB[i]) || !isfinite(q_RT[i])) return AMIGO_ERR_NONFINITE;
    if (!amigo_v3_isfinite(omega_BR_B) || !amigo_v3_isfinite(u_max_B_nm)) return AMIGO_ERR_NONFINITE;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(J_B_kgm2[i])) return AMIGO_ERR_NONFINITE;
    for (int i = 0; i < 3; ++i)
        if (!(J_B_kgm2[4 * i] > 0.0) || !(u_max_B_nm[i] > 0.0)) return AMIGO_ERR_PARAM;
    double e[4];
    error_quat(e, q_RB, q_RT);
    double nv = amigo_v3_norm(e);
    double phi = 2.0 * atan2(nv, e[3]);
    double tb = 0.0, ta[3];
    for (int i = 0; i < 3; ++i) {
        double th = nv > 0.0 ? phi * e[i] / nv : 0.0;
        double a = u_max_B_nm[i] / J_B_kgm2[4 * i];
        /* equivalent targets 2 pi k around the point where a full-authority stop would end */
        double x_stop = th + omega_BR_B[i] * fabs(omega_BR_B[i]) / (2.0 * a);
        double kc = floor(x_stop / (2.0 * AMIGO_PI));
        double best = INFINITY;
        for (int k = -2; k <= 3; ++k) {
            double t = amigo_attsim_double_integrator_time(th - 2.0 * AMIGO_PI * (kc + k), omega_BR_B[i], a);
            if (t < best) best = t;
        }
        ta[i] = best;
        if (best > tb) tb = best;
    }
    if (t_axis_s != NULL) memcpy(t_axis_s, ta, sizeof ta);
    *t_bound_s = tb;
    return AMIGO_OK;
}

/* ---------------- disturbance hook ---------------- */

int amigo_attsim_env_disturbance(double t_s, const double q_RB[4], const double omega_BR_B[3], double L_B_nm[3],
                                 void *user)
{
    (void)t_s;
    (void)omega_BR_B;
    const amigo_attsim_env *env = (const amigo_attsim_env *)user;
    if (env == NULL || q_RB == NULL || L_B_nm == NULL) return -1;
    double q[4];
    memcpy(q, q_RB, sizeof q);
    amigo_q_normalize(q);
    double r = amigo_v3_norm(env->r_BA_R_m);
    double L[3] = {0.0, 0.0, 0.0};
    if (r > 0.0 && env->gm_m3s2 > 0.0) {
        double rh_R[3], rh_B[3], Jr[3], c[3];
        amigo_v3_scale(rh_R, 1.0 / r, env->r_BA_R_m);
        amigo_q_rotate_inv(rh_B, q, rh_R);
        amigo_m33_mul_v3(Jr, env->J_B_kgm2, rh_B);
        amigo_v3_cross(c, rh_B, Jr);
        amigo_v3_axpy(L, L, 3.0 * env->gm_m3s2 / (r * r * r), c);
    }
    double s_B[3], F_B[3], tq[3];
    amigo_q_rotate_inv(s_B, q, env->sun_dir_R);
    amigo_v3_scale(F_B, -env->c_r * env->p_srp_npm2 * env->area_m2, s_B);
    amigo_v3_cross(tq, env->r_cp_B_m, F_B);
    amigo_v3_add(L, L, tq);
    amigo_v3_copy(L_B_nm, L);
    return 0;
}

/* ---------------- closed loop ---------------- */

typedef struct rhs_ctx {
    const amigo_gyrostat_params *body;
    double L_thr_B[3];
    double L_const_B[3];
    double tau_m;
    amigo_attsim_disturbance_fn dist;
    void *dist_user;
} rhs_ctx;

/* y = [q(4), omega(3), wheel(1)] */
static int rhs(const rhs_ctx *c, double t, const double y[8], double dy[8])
{
    double L[3], Ld[3] = {0.0, 0.0, 0.0};
    if (c->dist != NULL && c->dist(t, y, y + 4, Ld, c->dist_user) != 0) return -1;
    for (int i = 0; i < 3; ++i) L[i] = c->L_thr_B[i] + c->L_const_B[i] + Ld[i];
    double dw;
    if (amigo_gyrostat_deriv(c->body, y, y + 4, y[7], c->tau_m, L, dy, dy + 4, &dw) != AMIGO_OK) return -1;
    dy[7] = dw;
    return 0;
}

static int rk4(const rhs_ctx *c, double t, double h, double y[8])
{
    double k1[8], k2[8], k3[8], k4[8], yt[8];
    if (rhs(c, t, y, k1)) return -1;
    for (int i = 0; i < 8; ++i) yt[i] = y[i] + 0.5 * h * k1[i];
    if (rhs(c, t + 0.5 * h, yt, k2)) return -1;
    for (int i = 0; i < 8; ++i) yt[i] = y[i] + 0.5 * h * k2[i];
    if (rhs(c, t + 0.5 * h, yt, k3)) return -1;
    for (int i = 0; i < 8; ++i) yt[i] = y[i] + h * k3[i];
    if (rhs(c, t + h, yt, k4)) return -1;
    for (int i = 0; i < 8; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    amigo_q_normalize(y);
    for (int i = 0; i < 8; ++i)
        if (!isfinite(y[i])) return -1;
    return 0;
}

typedef struct settle_track {
    double t_last_out;   /* last time outside the band (-inf: never) */
    int last_out;        /* the latest sample was outside */
    int in_box;          /* entered the approach box */
    double overshoot;
    double t_first_in;   /* first sub-step time after t_last_out */
} settle_track;

static void track(const amigo_attsim_params *p, settle_track *st, double t, const double y[8])
{
    double e[4];
    error_quat(e, y, p->q_RT);
    double nv = amigo_v3_norm(e), nw = amigo_v3_norm(y + 4);
    int inside = nv <= p->tol_qv && nw <= p->tol_omega_radps;
    if (!inside) {
        st->t_last_out = t;
        st->last_out = 1;
    } else if (st->last_out) {
        st->t_first_in = t;
        st->last_out = 0;
    }
    if (!st->in_box && nv <= p->tol_qv && nw <= 10.0 * p->tol_omega_radps) st->in_box = 1;
    if (st->in_box) {
        double ang = 2.0 * atan2(nv, e[3]);
        if (ang > st->overshoot) st->overshoot = ang;
    }
}

static int is_level(const double lv[3], double u, double tol)
{
    double a = fabs(u);
    if (a <= tol) return 1;
    for (int k = 0; k < 3; ++k)
        if (fabs(a - lv[k]) <= tol) return 1;
    return 0;
}

amigo_status amigo_attsim_run(const amigo_attsim_params *p, const double q0_RB[4], const double omega0_BR_B[3],
                              amigo_attsim_disturbance_fn dist, void *dist_user, amigo_attsim_sample_fn cb,
                              void *cb_user, amigo_attsim_result *res)
{
    if (p == NULL || q0_RB == NULL || omega0_BR_B == NULL || res == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_attsim_params_validate(p);
    if (st != AMIGO_OK) return st;
    for (int i = 0; i < 4; ++i)
        if (!isfinite(q0_RB[i])) return AMIGO_ERR_NONFINITE;
    if (!amigo_v3_isfinite(omega0_BR_B)) return AMIGO_ERR_NONFINITE;
    double y[8];
    memcpy(y, q0_RB, 4 * sizeof(double));
    double n = amigo_q_normalize(y);
    if (!(n >= 0.5 && n <= 2.0)) return AMIGO_ERR_RANGE;
    memcpy(y + 4, omega0_BR_B, 3 * sizeof(double));
    y[7] = p->wheel_speed0_radps;

    amigo_asmc_state cs;
    amigo_actuators_state as;
    if (amigo_asmc_init(&p->asmc, &cs) != AMIGO_OK || amigo_actuators_init(&p->act, &as) != AMIGO_OK)
        return AMIGO_ERR_PARAM;
    as.stuck_closed_mask = p->stuck_closed_mask;
    double lv[3];
    amigo_actuators_torque_levels(&p->act, lv);

    rhs_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.body = &p->body;
    amigo_v3_copy(ctx.L_const_B, p->L_const_B_nm);
    ctx.dist = dist;
    ctx.dist_user = dist_user;

    const double dt = p->asmc.dt_s;
    long n_sub = (long)ceil(dt / p->h_s - 1e-9);
    if (n_sub < 1) n_sub = 1;
    const double h = dt / (double)n_sub;
    long n_ctrl = (long)ceil(p->t_end_s / dt - 1e-9);

    amigo_attsim_result r;
    memset(&r, 0, sizeof r);
    settle_track trk = {-INFINITY, 0, 0, 0.0, 0.0};
    track(p, &trk, 0.0, y);
    if (!trk.last_out) trk.t_first_in = 0.0;
    r.max_wheel_speed_radps = fabs(y[7]);

    double t = 0.0;
    int stopped = 0;
    for (long k = 0; k < n_ctrl && !stopped; ++k) {
        t = (double)k * dt;
        amigo_asmc_input ci;
        memcpy(ci.q_RB, y, 4 * sizeof(double));
        memcpy(ci.omega_BR_B, y + 4, 3 * sizeof(double));
        memcpy(ci.q_RT, p->q_RT, sizeof ci.q_RT);
        amigo_asmc_output co;
        amigo_status cst = amigo_asmc_step(&p->asmc, &cs, &ci, &co);
        if (cst < 0) return AMIGO_ERR_INTEGRATOR;
        if (cst == AMIGO_INFO_SATURATED) r.n_saturated++;

        amigo_actuators_command cmd;
        cmd.t_s = t;
        cmd.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
        amigo_v3_copy(cmd.u_B_nm, co.u_B);
        if (amigo_actuators_submit(&p->act, &as, &cmd) < 0) return AMIGO_ERR_INTERNAL;
        amigo_actuators_input ai = {t, y[7]};
        amigo_actuators_output ao;
        if (amigo_actuators_step(&p->act, &as, &ai, &ao) < 0) return AMIGO_ERR_INTEGRATOR;
        if (!is_level(lv, co.u_B[0], 1e-6 * lv[0]) || !is_level(lv, co.u_B[1], 1e-6 * lv[0])) r.n_offlevel_xy++;

        amigo_v3_copy(ctx.L_thr_B, ao.torque_B_nm);
        ctx.tau_m = ao.wheel_torque_nm;
        if (fabs(ao.wheel_torque_nm) > r.max_wheel_torque_nm) r.max_wheel_torque_nm = fabs(ao.wheel_torque_nm);

        if (cb != NULL) {
            amigo_attsim_sample smp;
            smp.t_s = t;
            memcpy(smp.q_RB, y, 4 * sizeof(double));
            memcpy(smp.omega_BR_B, y + 4, 3 * sizeof(double));
            amigo_v3_copy(smp.u_B_nm, co.u_B);
            amigo_v3_copy(smp.torque_thr_B_nm, ao.torque_B_nm);
            smp.wheel_torque_nm = ao.wheel_torque_nm;
            smp.wheel_speed_radps = y[7];
            smp.propellant_used_kg = as.propellant_used_kg;
            smp.qv_norm = amigo_v3_norm(co.q_TB);
            smp.k2 = co.k2;
            smp.k3 = co.k3;
            smp.level_xy[0] = co.level_xy[0];
            smp.level_xy[1] = co.level_xy[1];
            if (cb(&smp, cb_user) != 0) { stopped = 1; break; }
        }

        double t_stop = (double)(k + 1) * dt;
        if (t_stop > p->t_end_s) t_stop = p->t_end_s;
        double ts = t;
        for (long j = 0; j < n_sub && ts < t_stop - 1e-12; ++j) {
            double hh = (ts + h > t_stop) ? t_stop - ts : h;
            if (rk4(&ctx, ts, hh, y) != 0) return AMIGO_ERR_INTEGRATOR;
            ts = (j + 1 == n_sub) ? t_stop : ts + hh;
            track(p, &trk, ts, y);
            if (fabs(y[7]) > r.max_wheel_speed_radps) r.max_wheel_speed_radps = fabs(y[7]);
        }
        t = t_stop;
        r.n_control_steps++;
    }

    r.settled = !trk.last_out;
    r.settle_s = r.settled ? (isfinite(trk.t_last_out) ? trk.t_first_in : 0.0) : NAN;
    r.overshoot_rad = trk.overshoot;
    r.propellant_kg = as.propellant_used_kg;
    r.t_end_s = t;
    memcpy(r.q_RB, y, 4 * sizeof(double));
    memcpy(r.omega_BR_B, y + 4, 3 * sizeof(double));
    r.wheel_speed_radps = y[7];
    *res = r;
    return AMIGO_OK;
}
