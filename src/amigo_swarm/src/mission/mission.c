/* The batch mission runner's core (mission.h): lockstep robots through the sequencer, ASMC, actuator
 * bridge, robot dynamics with regolith contact, polyhedral gravity. */
#include "amigo_swarm/mission.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/field_cache.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/asmc.h"
#include "amigo_gnc/sequencer.h"
#include "amigo_gnc/upright.h"
#include "amigo_swarm/coord.h"
#include "amigo_swarm/link_budget.h"
#include "amigo_swarm/tracker.h"
#include "amigo_swarm/tracking.h"
#include "amigo_swarm/swarm_rng.h"

/* ================================================================== gravity cache */

/* The robots' and the burn planner's linearised field: the core Taylor cache (amigo_dynamics/
 * field_cache.h: g = g0 + H0 d, U = U0 + g0.d + d.H0 d / 2, H and Laplacian from the anchor),
 * re-anchored (one exact evaluation) by gcache_update when the point moved more than refresh_m
 * (refresh_m = 0: every update). fallback_factor 1e6 keeps the Taylor model on every stage of a step
 * however far the step goes (the behaviour of the former local cache). */
static amigo_status gcache_init(amigo_field_cache *c, const amigo_polygrav *g, double refresh_m)
{
    amigo_field_cache_params p = amigo_field_cache_params_default();
    p.radius_m = refresh_m > 0 ? refresh_m : 1e-9;
    p.fallback_factor = 1e6;
    amigo_field ex = amigo_polygrav_field(g);
    return amigo_field_cache_init(&p, &ex, c);
}

static amigo_status gcache_update(amigo_field_cache *c, const double r[3])
{
    return amigo_field_cache_update(c, r, NULL);
}

/* ================================================================== world */

struct amigo_mission_world {
    amigo_bvh *bvh;
    amigo_polygrav *grav;
    double com_A_m[3];
    double omega_AN_A[3];
    double gm;
};

const amigo_bvh *amigo_mission_world_bvh(const amigo_mission_world *w) { return w ? w->bvh : NULL; }

void amigo_mission_world_destroy(amigo_mission_world *w)
{
    if (!w) return;
    amigo_bvh_destroy(w->bvh);
    amigo_polygrav_destroy(w->grav);
    free(w);
}

/* effective gravity (gravity + centrifugal) at r */
static amigo_status g_eff_at(const amigo_mission_world *w, const double r[3], double geff[3], double *U)
{
    amigo_field_sample s;
    amigo_status st = amigo_polygrav_eval(w->grav, r, &s);
    if (st < 0) return st;
    double rho[3], wr[3], wwr[3];
    amigo_v3_sub(rho, r, w->com_A_m);
    amigo_v3_cross(wr, w->omega_AN_A, rho);
    amigo_v3_cross(wwr, w->omega_AN_A, wr);
    amigo_v3_sub(geff, s.g_A_mps2, wwr);
    if (U) *U = s.U_m2ps2;
    return AMIGO_OK;
}

/* flat-ground ballistic estimate of the launch speed of a hop of length D at local gravity g with the
 * runner's tof rule tof = f sqrt(2 D / g) */
static double hop_speed_estimate(double D, double g, double f)
{
    double tof = f * sqrt(2.0 * D / g);
    double vx = D / tof, vz = 0.5 * g * tof;
    return sqrt(vx * vx + vz * vz);
}

static amigo_status check_point(const amigo_scenario *sc, const amigo_mission_world *w, const double p[3], int line,
                                const char *key, amigo_surface_point *sp, amigo_errbuf *err)
{
    amigo_status st = amigo_surface_closest(w->bvh, p, sp);
    if (st < 0) return amigo_errbuf_set(err, st, "%s:%d: %s: bad point (%s)", sc->path, line, key, amigo_status_str(st));
    double d = sp->signed_distance_m, tol = sc->params.site_surface_tol_m;
    if (d < -tol)
        return amigo_errbuf_set(err, AMIGO_ERR_RANGE,
                                "%s:%d: %s: [%.2f, %.2f, %.2f] is inside the body (%.2f m below the surface; "
                                "site_surface_tol_m = %.2f)", sc->path, line, key, p[0], p[1], p[2], -d, tol);
    if (d > tol)
        return amigo_errbuf_set(err, AMIGO_ERR_RANGE,
                                "%s:%d: %s: [%.2f, %.2f, %.2f] is not on the surface (%.2f m above it; "
                                "site_surface_tol_m = %.2f)", sc->path, line, key, p[0], p[1], p[2], d, tol);
    return AMIGO_OK;
}

static amigo_status check_leg(const amigo_scenario *sc, const amigo_mission_world *w, const double a[3],
                              const double b[3], int line, const char *key, amigo_errbuf *err)
{
    double d[3];
    amigo_v3_sub(d, b, a);
    double D = amigo_v3_norm(d);
    if (D <= 0) return AMIGO_OK;
    double nh = ceil(D / sc->params.max_hop_m);
    double Dh = D / nh;
    double geff[3], U;
    amigo_status st = g_eff_at(w, a, geff, &U);
    if (st < 0) return amigo_errbuf_set(err, st, "%s:%d: %s: gravity failed", sc->path, line, key);
    double g = amigo_v3_norm(geff);
    double v_esc = sqrt(2.0 * U);
    if (!(g > 0)) return amigo_errbuf_set(err, AMIGO_ERR_UNREACHABLE, "%s:%d: %s: no net gravity at the launch point (robot would escape)", sc->path, line, key);
    double v = hop_speed_estimate(Dh, g, sc->params.tof_factor);
    if (v > sc->params.escape_fraction * v_esc)
        return amigo_errbuf_set(err, AMIGO_ERR_UNREACHABLE,
                                "%s:%d: %s: site unreachable: a %.1f m hop needs ~%.3f m/s, above %.2f x the local escape "
                                "speed %.3f m/s (lower params.max_hop_m or move the site)",
                                sc->path, line, key, Dh, v, sc->params.escape_fraction, v_esc);
    return AMIGO_OK;
}

amigo_status amigo_mission_world_create(const amigo_scenario *sc, amigo_mission_world **out, amigo_errbuf *err)
{
    if (!sc || !out) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "mission world: NULL argument");
    amigo_status st = amigo_scenario_validate(sc, err);
    if (st < 0) return st;
    if (sc->n_robots == 0) return amigo_errbuf_set(err, AMIGO_ERR_PARAM, "%s: no robots", sc->path);
    amigo_mission_world *w = calloc(1, sizeof *w);
    if (!w) return AMIGO_ERR_NOMEM;
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = sc->body.units;
    o.zero_based = sc->body.zero_based;
    amigo_shape s;
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    st = amigo_shape_load(sc->body.shape_path, &o, &s, &eb);
    if (st < 0) {
        free(w);
        return amigo_errbuf_set(err, st, "%s: body.shape: %s", sc->path, eb.msg);
    }
    st = amigo_bvh_create(&s, &w->bvh);
    if (st >= 0 && sc->body.gravity_path[0] == '\0') {
        double rho;
        st = amigo_polygrav_density_for_gm(&s, sc->body.gm_m3s2, &rho);
        if (st >= 0) st = amigo_polygrav_create(&s, rho, &w->grav);
    }
    amigo_shape_free(&s);
    if (st >= 0 && sc->body.gravity_path[0] != '\0') {
        amigo_shape gs;
        st = amigo_shape_load(sc->body.gravity_path, &o, &gs, &eb);
        if (st < 0) {
            amigo_mission_world_destroy(w);
            return amigo_errbuf_set(err, st, "%s: body.gravity_shape: %s", sc->path, eb.msg);
        }
        double rho;
        st = amigo_polygrav_density_for_gm(&gs, sc->body.gm_m3s2, &rho);
        if (st >= 0) st = amigo_polygrav_create(&gs, rho, &w->grav);
        amigo_shape_free(&gs);
    }
    if (st < 0) {
        amigo_mission_world_destroy(w);
        return amigo_errbuf_set(err, st, "%s: body: building the BVH / gravity failed: %s", sc->path, amigo_status_str(st));
    }
    amigo_polygrav_com(w->grav, w->com_A_m);
    amigo_orbit_spin_from_period(sc->body.period_s, w->omega_AN_A);
    w->gm = sc->body.gm_m3s2;

    /* geometric checks, before anything starts */
    for (size_t i = 0; i < sc->n_robots; ++i) {
        const amigo_scenario_robot *r = &sc->robots[i];
        char key[96];
        amigo_surface_point sp;
        snprintf(key, sizeof key, "robots[%zu].start_m", i);
        st = check_point(sc, w, r->start_A_m, r->start_line, key, &sp, err);
        if (st < 0) { amigo_mission_world_destroy(w); return st; }
        double prev[3];
        amigo_v3_copy(prev, sp.p_PO_A_m);
        for (size_t k = 0; k < r->n_sites; ++k) {
            snprintf(key, sizeof key, "robots[%zu].sites_m[%zu]", i, k);
            st = check_point(sc, w, r->sites_A_m[k], r->site_line[k], key, &sp, err);
            if (st >= 0) st = check_leg(sc, w, prev, sp.p_PO_A_m, r->site_line[k], key, err);
            if (st < 0) { amigo_mission_world_destroy(w); return st; }
            amigo_v3_copy(prev, sp.p_PO_A_m);
        }
    }
    for (size_t k = 0; k < sc->n_pool; ++k) {
        char key[64];
        amigo_surface_point sp;
        snprintf(key, sizeof key, "site_pool_m[%zu]", k);
        st = check_point(sc, w, sc->pool_A_m[k], sc->pool_line[k], key, &sp, err);
        if (st < 0) { amigo_mission_world_destroy(w); return st; }
    }
    *out = w;
    return AMIGO_OK;
}

/* ================================================================== burn re-targeting */

typedef struct planctx {
    amigo_orbit_params op;
    amigo_field_cache gc;
    double a_T;
    double dir[3];
    int burning;
} planctx;

static amigo_status plan_extra(void *user, double t_s, const double r[3], const double v[3], double a[3])
{
    (void)t_s; (void)r; (void)v;
    const planctx *c = (const planctx *)user;
    if (c->burning) amigo_v3_scale(a, c->a_T, c->dir);
    else amigo_v3_set(a, 0, 0, 0);
    return AMIGO_OK;
}

/* fly burn w then coast tof with the STM of the coast; y out: final 42-state */
static amigo_status plan_fly(planctx *c, amigo_ode *ode, double h, const double r0[3], const double v0[3],
                             const double wv[3], double tof, double y[AMIGO_ORBIT_N_STM])
{
    double wn = amigo_v3_norm(wv);
    double T = wn / c->a_T;
    if (wn > 0) amigo_v3_scale(c->dir, 1.0 / wn, wv);
    else amigo_v3_set(c->dir, 0, 0, 1);
    memset(y, 0, sizeof(double) * AMIGO_ORBIT_N_STM);
    amigo_v3_copy(y, r0);
    amigo_v3_copy(y + 3, v0);
    for (int i = 0; i < 6; ++i) y[6 + 7 * i] = 1.0;
    double t = 0.0, tr;
    for (int phase = 0; phase < 2; ++phase) {
        double t_end = phase == 0 ? T : T + tof;
        c->burning = phase == 0;
        if (phase == 1) { /* STM of the coast only */
            memset(y + 6, 0, sizeof(double) * 36);
            for (int i = 0; i < 6; ++i) y[6 + 7 * i] = 1.0;
        }
        amigo_status st = amigo_ode_reset(ode, t, y);
        if (st < 0) return st;
        while (t < t_end) {
            st = gcache_update(&c->gc, y);
            if (st < 0) return st;
            double tn = fmin(t + h, t_end);
            if (t_end - tn < 1e-9 * (1.0 + fabs(t_end))) tn = t_end;
            st = amigo_ode_reset(ode, t, y); /* a new linearisation is a (tiny) discontinuity */
            if (st >= 0) st = amigo_ode_advance(ode, tn, &tr, y, NULL);
            if (st < 0) return st;
            t = tn;
        }
    }
    return AMIGO_OK;
}

static amigo_status plan_burn_impl(const amigo_mission_world *w, amigo_ode *ode, planctx *c, const double r0[3],
                                   const double v0[3], const double aim[3], double a_T, double tof, double h,
                                   double tol_m, int max_iter, amigo_mission_burn_plan *out)
{
    c->a_T = a_T;
    amigo_field_cache_reset(&c->gc); /* every plan starts from a fresh linearisation: results independent of history */
    /* initial guess: constant effective gravity at r0 */
    double geff[3], U;
    amigo_status st = g_eff_at(w, r0, geff, &U);
    if (st < 0) return st;
    double d[3], vreq[3], wv[3];
    amigo_v3_sub(d, aim, r0);
    amigo_v3_scale(vreq, 1.0 / tof, d);
    amigo_v3_axpy(vreq, vreq, -0.5 * tof, geff);
    amigo_v3_sub(wv, vreq, v0);
    double y[AMIGO_ORBIT_N_STM], miss[3];
    double mn = INFINITY;
    int it = 0;
    for (; it < max_iter; ++it) {
        st = plan_fly(c, ode, h, r0, v0, wv, tof, y);
        if (st < 0) return AMIGO_ERR_INTEGRATOR;
        amigo_v3_sub(miss, y, aim);
        mn = amigo_v3_norm(miss);
        if (mn <= tol_m) break;
        double T = amigo_v3_norm(wv) / a_T;
        double J[9], Ji[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                J[3 * i + j] = y[6 + 6 * i + j] * 0.5 * T + y[6 + 6 * i + 3 + j];
        if (amigo_m33_inv(Ji, J) == 0.0) return AMIGO_ERR_CONVERGENCE;
        double dw[3];
        amigo_m33_mul_v3(dw, Ji, miss);
        double lim = 0.5 * amigo_v3_norm(wv) + 0.01, dn = amigo_v3_norm(dw);
        if (dn > lim) amigo_v3_scale(dw, lim / dn, dw);
        amigo_v3_sub(wv, wv, dw);
    }
    if (!(mn <= 50.0 * tol_m)) return AMIGO_ERR_CONVERGENCE;
    double wn = amigo_v3_norm(wv);
    if (!(wn > 0)) return AMIGO_ERR_CONVERGENCE;
    amigo_v3_scale(out->burn_dir_A, 1.0 / wn, wv);
    out->burn_s = wn / a_T;
    amigo_v3_copy(out->dv_A_mps, wv);
    out->tof_s = tof;
    amigo_v3_copy(out->landing_A_m, y);
    amigo_v3_copy(out->landing_v_A_mps, y + 3);
    out->miss_m = mn;
    double vend[3];
    amigo_v3_add(vend, v0, wv);
    out->speed_ratio = amigo_v3_norm(vend) / sqrt(2.0 * U);
    out->iterations = it + 1;
    return AMIGO_OK;
}

static amigo_status planctx_init(const amigo_mission_world *w, planctx *c, double h, double refresh, amigo_ode **ode)
{
    memset(c, 0, sizeof *c);
    amigo_status st = gcache_init(&c->gc, w->grav, refresh);
    if (st < 0) return st;
    c->op = amigo_orbit_params_default();
    c->op.field = amigo_field_cache_field(&c->gc);
    amigo_v3_copy(c->op.omega_AN_A_radps, w->omega_AN_A);
    amigo_v3_copy(c->op.r_CO_A_m, w->com_A_m);
    c->op.extra = plan_extra;
    c->op.extra_user = c;
    amigo_ode_params p = amigo_ode_params_default();
    p.method = AMIGO_ODE_RK4;
    p.n = AMIGO_ORBIT_N_STM;
    p.h_s = h;
    p.max_steps = 100000000L;
    return amigo_ode_create(&p, amigo_orbit_rhs_stm, NULL, NULL, &c->op, ode);
}

amigo_status amigo_mission_plan_burn(const amigo_mission_world *w, const double r0[3], const double v0[3],
                                     const double aim[3], double a_T, double tof_s, double h_s, double refresh_m,
                                     amigo_mission_burn_plan *out)
{
    if (!w || !r0 || !v0 || !aim || !out) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r0) || !amigo_v3_isfinite(v0) || !amigo_v3_isfinite(aim) || !isfinite(a_T) ||
        !isfinite(tof_s) || !isfinite(h_s) || !isfinite(refresh_m))
        return AMIGO_ERR_NONFINITE;
    if (!(a_T > 0) || !(tof_s > 0) || !(h_s > 0) || refresh_m < 0) return AMIGO_ERR_RANGE;
    planctx *c = malloc(sizeof *c);
    if (!c) return AMIGO_ERR_NOMEM;
    amigo_ode *ode = NULL;
    amigo_status st = planctx_init(w, c, h_s, refresh_m, &ode);
    amigo_mission_burn_plan res;
    if (st >= 0) st = plan_burn_impl(w, ode, c, r0, v0, aim, a_T, tof_s, h_s, 0.02, 12, &res);
    amigo_ode_destroy(ode);
    free(c);
    if (st < 0) return st;
    *out = res;
    return AMIGO_OK;
}

/* ================================================================== robots */

typedef struct mrobot {
    size_t index;
    amigo_mission *m;
    amigo_robot_params p;
    amigo_robot_world rw;
    amigo_robot_input u;
    amigo_field_cache gc;
    amigo_actuators_params ap;
    amigo_actuators_state as;
    amigo_asmc_params cp;
    amigo_asmc_state cs;
    amigo_seq_params sqp;
    amigo_seq_state sq;
    amigo_seq_output so;
    double y[AMIGO_ROBOT_NY];
    amigo_ode *fine, *coarse;
    /* route */
    size_t n_sites, k;
    double site[AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL][3];
    int corrections, aborts;
    /* current leg */
    int leg_valid, leg_is_site;
    double leg_target[3], aim[3], q_site[4], q_launch[4], burn_dir[3], tof_nom;
    int plan_ready, plan_failed;
    double burn_s, burn_t0;
    int liftoff_active, liftoffs;
    double liftoff_t0, liftoff_end_t, liftoff_dur, n_launch[3], q_AS_launch[4], t_replan;
    /* sensing */
    int in_contact, touched, braking, contact_seen;
    amigo_upright_params upp;
    amigo_upright_state ups[2];
    double a_T;    /* [m/s^2] burn acceleration of this robot (6 nozzles with a failed one: symmetric set) */
    int stuck;     /* nozzle stuck closed (dispersion), -1 none */
    double v_n;
    int land_stage, brake_events, trims;
    double altitude_m, att_err, speed, rate, tilt, n_ground[3];
    double u_cmd[3];
    int sleeping;
    double next_sample_t;
    int last_mode;
    amigo_mission_robot_stats st;
    /* navigation (params.navigation = tracking, see mission.h "Navigation") */
    int nav_have_est;        /* an estimate was delivered over the link */
    double nav_est_A_m[3];   /* [m] last delivered inflatable-centre estimate, asteroid_fixed */
    double nav_sigma_m;      /* [m] sqrt(trace P_rr) of it */
    double nav_fix_t;        /* [s] last delivered estimate that a measurement updated (-inf: none) */
    double nav_rest_t;       /* [s] the robot's last landing (0 at the start) */
    int nav_active;          /* the belief offset applies */
    double nav_off_A_m[3];   /* [m] belief - truth of the CoM position (constant over a hop) */
    amigo_mission_nav_info nav;
} mrobot;

struct amigo_mission {
    const amigo_mission_world *w;
    amigo_scenario sc;
    amigo_swarm_rng rng;
    double t;
    size_t n;
    mrobot *r;
    amigo_ode *plan_ode;
    planctx plan;
    amigo_mission_event_fn ev;
    amigo_mission_sample_fn smp;
    void *user;
    int finished;
    double h_rest;
    double a_T;
    /* mothership tracking and link (modelled traffic) */
    amigo_tracker_params tkp;
    amigo_tracker *tk;
    int track_failed;
    double t_next_track, t_next_tm;
    amigo_link_budget_params lbp;
    amigo_link_budget *lb; /* 2 per robot: [2i] down (robot -> mothership), [2i+1] up */
    unsigned long cmd_sent[AMIGO_SCENARIO_MAX_ROBOTS], cmd_recv[AMIGO_SCENARIO_MAX_ROBOTS];
};

static void emit(amigo_mission *m, size_t i, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void emit(amigo_mission *m, size_t i, const char *fmt, ...)
{
    if (!m->ev) return;
    char buf[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->ev(m->user, m->t, i, buf);
}

static int robot_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    mrobot *r = (mrobot *)user;
    amigo_status st = amigo_robot_deriv(&r->p, &r->rw, &r->u, y, ydot, NULL);
    if (st == AMIGO_INFO_CONTACT) r->contact_seen = 1;
    return st < 0 ? -1 : 0;
}

static void robot_proj(double t, double *y, void *user)
{
    (void)t;
    mrobot *r = (mrobot *)user;
    (void)amigo_robot_project(&r->p, &r->rw, y);
}

/* q_AT with z_T = d, built from the surface frame q_AS by the shortest rotation n -> d */
static void launch_attitude(const double q_AS[4], const double n[3], const double d[3], double q_AT[4])
{
    double ax[3];
    amigo_v3_cross(ax, n, d);
    double s = amigo_v3_norm(ax), c = amigo_v3_dot(n, d);
    double ang = atan2(s, c);
    double qr[4] = { 0, 0, 0, 1 };
    if (s > 1e-12) {
        amigo_v3_scale(ax, sin(0.5 * ang) / s, ax);
        qr[0] = ax[0]; qr[1] = ax[1]; qr[2] = ax[2]; qr[3] = cos(0.5 * ang);
    }
    amigo_q_mul(q_AT, qr, q_AS);
    amigo_q_normalize(q_AT);
}

static double att_error(const double q_AT[4], const double q_AB[4])
{
    double qc[4], e[4];
    amigo_q_conj(qc, q_AT);
    amigo_q_mul(e, qc, q_AB);
    double v = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    return 2.0 * atan2(v, fabs(e[3]));
}

static void omega_BA(const mrobot *r, double w_BA_B[3])
{
    double wA_B[3];
    amigo_q_rotate_inv(wA_B, r->y + AMIGO_ROBOT_Y_Q, r->rw.omega_AN_A_radps);
    amigo_v3_sub(w_BA_B, r->y + AMIGO_ROBOT_Y_W, wA_B);
}

/* sense: contact, altitude, rates, tilt, attitude error to the current target */
static amigo_status sense(amigo_mission *m, mrobot *r)
{
    const double *y = r->y;
    amigo_surface_point sp;
    amigo_status st = amigo_surface_closest(m->w->bvh, y + AMIGO_ROBOT_Y_R, &sp);
    if (st < 0) return st;
    r->altitude_m = sp.signed_distance_m;
    amigo_v3_copy(r->n_ground, sp.n_A);
    r->speed = amigo_v3_norm(y + AMIGO_ROBOT_Y_V);
    double w[3];
    omega_BA(r, w);
    r->rate = amigo_v3_norm(w);
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, y + AMIGO_ROBOT_Y_Q, zB);
    r->tilt = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(zA, sp.n_A))));
    /* contact: evaluate with the terrain */
    amigo_robot_world rw = r->rw;
    rw.terrain = m->w->bvh;
    (void)gcache_update(&r->gc, y + AMIGO_ROBOT_Y_R);
    double ydot[AMIGO_ROBOT_NY];
    amigo_robot_output diag;
    amigo_robot_input u0 = amigo_robot_input_zero();
    st = amigo_robot_deriv(&r->p, &rw, &u0, y, ydot, &diag);
    if (st < 0) return st;
    r->in_contact = diag.contact.n_active > 0;
    int tgt = r->so.target;
    if (tgt == AMIGO_SEQ_TGT_LAUNCH && r->leg_valid) r->att_err = att_error(r->q_launch, y + AMIGO_ROBOT_Y_Q);
    else if (tgt == AMIGO_SEQ_TGT_SITE && r->leg_valid) r->att_err = att_error(r->q_site, y + AMIGO_ROBOT_Y_Q);
    else r->att_err = 0.0;
    return AMIGO_OK;
}

/* minimum clearance of the corners and the sphere to the terrain */
static double clearance(const amigo_mission *m, const mrobot *r)
{
    double best = INFINITY;
    /* far from the ground: the CoM altitude minus the robot's bounding radius is a lower bound */
    const amigo_contact_shape *gb = &r->p.contact_shape;
    double rb = amigo_v3_norm(gb->r_sphere_B_m) + gb->sphere_radius_m;
    for (size_t k = 0; k < gb->n_corners; ++k) rb = fmax(rb, amigo_v3_norm(gb->r_corner_B_m[k]));
    if (r->altitude_m - rb > 0.5) return r->altitude_m - rb;
    const amigo_contact_shape *g = &r->p.contact_shape;
    for (size_t k = 0; k <= g->n_corners; ++k) {
        double pB[3], pA[3], rad = 0.0;
        if (k < g->n_corners) amigo_v3_copy(pB, g->r_corner_B_m[k]);
        else { amigo_v3_copy(pB, g->r_sphere_B_m); rad = g->sphere_radius_m; }
        amigo_q_rotate(pA, r->y + AMIGO_ROBOT_Y_Q, pB);
        amigo_v3_add(pA, pA, r->y + AMIGO_ROBOT_Y_R);
        double d;
        if (amigo_surface_signed_distance(m->w->bvh, pA, &d) < 0) return -1.0;
        best = fmin(best, d - rad);
    }
    return best;
}

static void sample_of(const mrobot *r, double t, amigo_mission_sample *s)
{
    s->t_s = t;
    amigo_v3_copy(s->r_BO_A_m, r->y + AMIGO_ROBOT_Y_R);
    amigo_v3_copy(s->v_BO_A_mps, r->y + AMIGO_ROBOT_Y_V);
    memcpy(s->q_AB, r->y + AMIGO_ROBOT_Y_Q, sizeof s->q_AB);
    omega_BA(r, s->omega_BA_B_radps);
    amigo_v3_copy(s->u_B_nm, r->u_cmd);
    s->wheel_speed_radps = r->y[AMIGO_ROBOT_Y_WHEEL];
    s->propellant_used_kg = r->as.propellant_used_kg;
    s->att_error_rad = r->att_err;
    amigo_q_identity(s->q_TB);
    const double *qt = NULL;
    if (r->leg_valid && r->so.target == AMIGO_SEQ_TGT_LAUNCH) qt = r->q_launch;
    else if (r->leg_valid && r->so.target == AMIGO_SEQ_TGT_SITE) qt = r->q_site;
    if (qt) {
        double qc[4];
        amigo_q_conj(qc, qt);
        amigo_q_mul(s->q_TB, qc, r->y + AMIGO_ROBOT_Y_Q);
        if (s->q_TB[3] < 0) for (int k = 0; k < 4; ++k) s->q_TB[k] = -s->q_TB[k];
    }
    s->altitude_m = r->altitude_m;
    s->mode = (int)r->sq.id;
    s->hop = (int)r->st.hops;
    s->in_contact = r->in_contact;
}

/* the robot's belief of its CoM position: truth, or truth + the navigation offset of this hop */
static const double *belief_r(const mrobot *r, double buf[3])
{
    if (!r->nav_active) return r->y + AMIGO_ROBOT_Y_R;
    amigo_v3_add(buf, r->y + AMIGO_ROBOT_Y_R, r->nav_off_A_m);
    return buf;
}

/* navigation fix at planning time (mission.h "Navigation"): sets nav_active / nav_off_A_m and r->nav */
static void navigation_fix(amigo_mission *m, mrobot *r)
{
    const double *x = r->y + AMIGO_ROBOT_Y_R;
    amigo_surface_point tp;
    amigo_mission_nav_info *ni = &r->nav;
    ni->t_s = m->t;
    ni->sigma_m = NAN;
    ni->estimate_error_m = NAN;
    if (amigo_surface_closest(m->w->bvh, x, &tp) < 0) { r->nav_active = 0; ni->source = AMIGO_MISSION_NAV_TRUTH; return; }
    amigo_v3_copy(ni->true_launch_A_m, tp.p_PO_A_m);
    amigo_v3_copy(ni->planned_launch_A_m, tp.p_PO_A_m);
    if (m->sc.params.navigation != AMIGO_SCENARIO_NAV_TRACKING) {
        r->nav_active = 0;
        ni->source = AMIGO_MISSION_NAV_TRUTH;
        ni->n_truth++;
        return;
    }
    if (!r->nav_have_est) {
        r->nav_active = 0;
        ni->source = AMIGO_MISSION_NAV_FALLBACK;
        ni->n_fallback++;
        emit(m, r->index, "navigation: no track estimate yet (not seen by the mothership): planning from truth");
        return;
    }
    if (r->nav_fix_t < r->nav_rest_t) {
        /* no measurement since the robot came down: dead reckoning, the offset of the last fix carried */
        ni->source = AMIGO_MISSION_NAV_DEAD_RECKONING;
        ni->n_dead_reckoning++;
        double b[3];
        const double *xb = belief_r(r, b);
        amigo_surface_point bp;
        if (amigo_surface_closest(m->w->bvh, xb, &bp) >= 0) amigo_v3_copy(ni->planned_launch_A_m, bp.p_PO_A_m);
        emit(m, r->index, "navigation: no mothership fix since the landing at %.0f s (last fix %.0f s): dead reckoning, "
             "offset %.2f m carried", r->nav_rest_t, isfinite(r->nav_fix_t) ? r->nav_fix_t : -1.0,
             r->nav_active ? amigo_v3_norm(r->nav_off_A_m) : 0.0);
        return;
    }
    /* tracked: the estimate of the inflatable centre -> CoM (own attitude), projected onto the surface,
     * at the robot's own (locally sensed) height above it */
    double c[3], com[3];
    amigo_q_rotate(c, r->y + AMIGO_ROBOT_Y_Q, r->p.contact_shape.r_sphere_B_m);
    amigo_v3_sub(com, r->nav_est_A_m, c);
    amigo_surface_point ep;
    if (amigo_surface_closest(m->w->bvh, com, &ep) < 0) {
        r->nav_active = 0;
        ni->source = AMIGO_MISSION_NAV_FALLBACK;
        ni->n_fallback++;
        emit(m, r->index, "navigation: track estimate not usable (surface projection failed): planning from truth");
        return;
    }
    double xb[3], e[3];
    amigo_v3_axpy(xb, ep.p_PO_A_m, tp.signed_distance_m, ep.n_A);
    amigo_v3_sub(r->nav_off_A_m, xb, x);
    r->nav_active = 1;
    amigo_v3_copy(ni->planned_launch_A_m, ep.p_PO_A_m);
    amigo_v3_add(c, x, c); /* true inflatable centre */
    amigo_v3_sub(e, r->nav_est_A_m, c);
    ni->estimate_error_m = amigo_v3_norm(e);
    ni->sigma_m = r->nav_sigma_m;
    ni->source = AMIGO_MISSION_NAV_TRACKING;
    ni->n_tracking++;
    amigo_v3_sub(e, ep.p_PO_A_m, tp.p_PO_A_m);
    emit(m, r->index, "navigation: planning from the track (fix at %.0f s): launch point %.2f m from the true one, "
         "estimate error %.2f m, sigma %.2f m", r->nav_fix_t, amigo_v3_norm(e), ni->estimate_error_m, ni->sigma_m);
}

/* plan the next leg from the robot's rest position (truth, or its belief: params.navigation) toward site k */
static void plan_leg(amigo_mission *m, mrobot *r)
{
    const amigo_scenario_params *P = &m->sc.params;
    navigation_fix(m, r);
    double xbuf[3];
    const double *x = belief_r(r, xbuf);
    amigo_surface_point cur, tgt;
    r->plan_ready = r->plan_failed = 0;
    if (amigo_surface_closest(m->w->bvh, x, &cur) < 0) { r->plan_failed = 1; return; }
    const double *site = r->site[r->k];
    double d[3];
    amigo_v3_sub(d, site, cur.p_PO_A_m);
    double D = amigo_v3_norm(d);
    double goal[3];
    r->leg_is_site = 1;
    if (D > P->max_hop_m) {
        double nh = ceil(D / P->max_hop_m);
        amigo_v3_axpy(goal, cur.p_PO_A_m, 1.0 / nh, d);
        r->leg_is_site = 0;
    } else {
        amigo_v3_copy(goal, site);
    }
    double q_AS[4];
    if (amigo_surface_frame(m->w->bvh, goal, q_AS, &tgt) < 0) { r->plan_failed = 1; return; }
    amigo_v3_copy(r->leg_target, tgt.p_PO_A_m);
    memcpy(r->q_site, q_AS, sizeof q_AS);
    amigo_v3_axpy(r->aim, tgt.p_PO_A_m, m->h_rest, tgt.n_A);
    amigo_v3_sub(d, r->aim, x);
    D = amigo_v3_norm(d);
    double geff[3];
    if (g_eff_at(m->w, x, geff, NULL) < 0) { r->plan_failed = 1; return; }
    double g = amigo_v3_norm(geff);
    /* pop-up: lift-off burn along the resting body +z (~ the normal) sized so that the apex comes
     * popup_apex_s after the start: t_l a_T / g_n = popup_apex_s */
    double g_n = fmax(-amigo_v3_dot(geff, cur.n_A), 0.2 * g);
    r->liftoff_dur = fmin(fmax(P->popup_apex_s * g_n / r->a_T, 10.0), 600.0);
    double a_net = r->a_T - g_n, v_l = a_net * r->liftoff_dur;
    double h_apex = 0.5 * a_net * r->liftoff_dur * r->liftoff_dur + v_l * v_l / (2.0 * g_n);
    amigo_v3_copy(r->n_launch, cur.n_A);
    double x_apex[3];
    amigo_v3_axpy(x_apex, x, h_apex, cur.n_A);
    x = x_apex;
    amigo_v3_sub(d, r->aim, x);
    D = amigo_v3_norm(d);
    double f = P->tof_factor;
    /* nominal plan from rest at the predicted apex; the cone is checked on it, a steeper (longer) arc
     * tried when it is violated */
    double v0[3] = { 0, 0, 0 };
    for (int attempt = 0; attempt < 4; ++attempt, f *= 1.25) {
        double tof = f * sqrt(2.0 * fmax(D, 0.5) / g);
        amigo_mission_burn_plan bp;
        amigo_status st = plan_burn_impl(m->w, m->plan_ode, &m->plan, x, v0, r->aim, r->a_T, tof, 10.0, 0.25, 8, &bp);
        if (st < 0) {
            emit(m, r->index, "plan: leg to [%.2f, %.2f, %.2f] failed (%s), tof %.0f s", r->aim[0], r->aim[1],
                 r->aim[2], amigo_status_str(st), tof);
            continue;
        }
        double cone = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(bp.burn_dir_A, cur.n_A))));
        if (cone > P->cone_rad) continue;
        if (bp.speed_ratio > P->escape_fraction) {
            emit(m, r->index, "plan: refused, burn-end speed %.3f of the escape speed", bp.speed_ratio);
            break;
        }
        double q_AS0[4];
        amigo_surface_point sp0;
        if (amigo_surface_frame(m->w->bvh, x, q_AS0, &sp0) < 0) break;
        launch_attitude(q_AS0, sp0.n_A, bp.burn_dir_A, r->q_launch);
        memcpy(r->q_AS_launch, q_AS0, sizeof q_AS0);
        amigo_v3_copy(r->burn_dir, bp.burn_dir_A);
        r->tof_nom = tof;
        r->leg_valid = 1;
        r->plan_ready = 1;
        emit(m, r->index, "plan: %s leg %.1f m to [%.2f, %.2f, %.2f], lift-off %.0f s to a %.1f m apex, nominal burn "
             "%.1f s at %.1f deg from the normal, coast %.0f s", r->leg_is_site ? "site" : "intermediate", D,
             r->leg_target[0], r->leg_target[1], r->leg_target[2], r->liftoff_dur, h_apex, bp.burn_s,
             cone * 180.0 / AMIGO_PI, tof);
        return;
    }
    r->plan_failed = 1;
}

/* during ORIENT after the lift-off: re-plan for the state predicted (ballistic) at the expected burn start,
 * tau = 10 s + attitude error / 2e-3 rad/s from now (the ASMC's mean slew rate), and move the launch
 * attitude there. As the robot turns, tau shrinks and the prediction converges on the actual burn state. */
static void replan_orient(amigo_mission *m, mrobot *r)
{
    r->t_replan = m->t;
    double tau = 10.0 + r->att_err / 2e-3;
    double y[AMIGO_ORBIT_N_STM], zero[3] = { 0, 0, 0 };
    m->plan.a_T = r->a_T;
    amigo_field_cache_reset(&m->plan.gc);
    double xbuf[3];
    if (plan_fly(&m->plan, m->plan_ode, 10.0, belief_r(r, xbuf), r->y + AMIGO_ROBOT_Y_V, zero, tau, y) < 0) return;
    amigo_mission_burn_plan bp;
    amigo_status st = plan_burn_impl(m->w, m->plan_ode, &m->plan, y, y + 3, r->aim, r->a_T, r->tof_nom, 10.0, 0.25, 8, &bp);
    if (st < 0) return;
    double qn[4];
    launch_attitude(r->q_AS_launch, r->n_launch, bp.burn_dir_A, qn);
    /* hysteresis: move the target only when it changed by more than 0.5 deg */
    if (att_error(qn, r->q_launch) > 0.0087) memcpy(r->q_launch, qn, sizeof qn);
    amigo_v3_copy(r->burn_dir, bp.burn_dir_A);
}

/* q_AT: the surface frame q_AS (normal n) tilted toward -v by at most lim [rad] */
static void tilted_frame(const double q_AS[4], const double n[3], const double v[3], double lim, double q_AT[4])
{
    double d[3];
    amigo_v3_scale(d, -1.0, v);
    if (!(amigo_v3_normalize(d) > 1e-4) || amigo_v3_dot(d, n) <= 0) { memcpy(q_AT, q_AS, 4 * sizeof(double)); return; }
    double ang = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(d, n))));
    if (ang > lim) {
        double ax[3], t[3];
        amigo_v3_cross(ax, n, d);
        amigo_v3_normalize(ax);
        amigo_v3_cross(t, ax, n);
        for (int k = 0; k < 3; ++k) d[k] = cos(lim) * n[k] + sin(lim) * t[k];
    }
    launch_attitude(q_AS, n, d, q_AT);
}

/* at BURN entry: re-target from the actual state; the burn is flown along the actual body +z */
static void start_burn(amigo_mission *m, mrobot *r)
{
    double xbuf[3];
    const double *x = belief_r(r, xbuf), *v = r->y + AMIGO_ROBOT_Y_V;
    amigo_mission_burn_plan bp;
    amigo_status st = plan_burn_impl(m->w, m->plan_ode, &m->plan, x, v, r->aim, r->a_T, r->tof_nom, 5.0, 0.05, 12, &bp);
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, r->y + AMIGO_ROBOT_Y_Q, zB);
    r->burn_t0 = m->t;
    r->st.hops++;
    if (st < 0) {
        emit(m, r->index, "burn: re-targeting failed (%s): no burn", amigo_status_str(st));
        r->burn_s = 0.0;
        return;
    }
    /* landing attitude (stage 0): site frame tilted toward -v_arrival (<= 25 deg) */
    {
        double q_AS[4];
        amigo_surface_point sp;
        if (amigo_surface_frame(m->w->bvh, r->leg_target, q_AS, &sp) >= 0)
            tilted_frame(q_AS, sp.n_A, bp.landing_v_A_mps, 25.0 * AMIGO_PI / 180.0, r->q_site);
    }
    double along = amigo_v3_dot(bp.dv_A_mps, zA);
    r->burn_s = fmax(0.0, along) / r->a_T;
    double off = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(bp.burn_dir_A, zA))));
    emit(m, r->index, "hop %zu launched: burn %.1f s (dv %.4f m/s), body z %.2f deg off the re-targeted direction, "
         "altitude %.2f m, coast %.0f s", r->st.hops, r->burn_s, amigo_v3_norm(bp.dv_A_mps), off * 180.0 / AMIGO_PI,
         r->altitude_m, bp.tof_s);
}

/* local vertical (up = -effective gravity, unit) at the robot from its linearised field */
static int local_up(const amigo_mission *m, mrobot *r, double up[3], double *g_mag)
{
    amigo_field_sample fs;
    if (gcache_update(&r->gc, r->y + AMIGO_ROBOT_Y_R) < 0 || amigo_field_cache_eval(&r->gc, r->y + AMIGO_ROBOT_Y_R, &fs) < 0) return -1;
    double rho[3], wr[3], wwr[3];
    amigo_v3_sub(rho, r->y + AMIGO_ROBOT_Y_R, m->w->com_A_m);
    amigo_v3_cross(wr, m->w->omega_AN_A, rho);
    amigo_v3_cross(wwr, m->w->omega_AN_A, wr);
    amigo_v3_sub(up, wwr, fs.g_A_mps2);
    double g = amigo_v3_normalize(up);
    if (g_mag) *g_mag = g;
    return g > 0 ? 0 : -1;
}

/* Landing in two braking stages (documented choice, see mission.h). Stage 0: the attitude is the site
 * frame tilted toward -v (the arrival direction); all nozzles fire when the robot is within the braking
 * distance of a hover height above the ground, until its speed is below 3 mm/s (this cancels the
 * horizontal velocity too). Stage 1: the target becomes the upright local surface frame; the robot falls
 * while it turns, then brakes again along the normal to touch down at ~6 mm/s on its four corners. */
#define AMIGO_MISSION_HOVER_M 10.0
static int brake_now(const amigo_mission *m, mrobot *r)
{
    const int stage1 = r->land_stage == 1;
    const double v_td = stage1 ? 0.001 : 0.003, h_stop = stage1 ? 0.0 : AMIGO_MISSION_HOVER_M;
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, r->y + AMIGO_ROBOT_Y_Q, zB);
    /* stage 1 descends along the local vertical (thrust collinear with gravity: no drift on a slope) */
    double up[3], gmag = 0;
    const double *n = r->n_ground;
    if (stage1 && local_up(m, r, up, &gmag) == 0) n = up;
    r->v_n = amigo_v3_dot(r->y + AMIGO_ROBOT_Y_V, n);
    double cosz = amigo_v3_dot(zA, n);
    if (!stage1) {
        /* stage 0: the thrust must oppose the velocity (within 35 deg, 50 deg on a trim); the vertical
         * distance covered while braking |v|^2 / (2 a) along v is compared with the height above hover */
        /* a running stage-0 burn continues while the velocity has a component against the thrust */
        if (r->braking) return amigo_v3_dot(r->y + AMIGO_ROBOT_Y_V, zA) < -v_td && r->speed > v_td;
        double sp = r->speed;
        if (!(sp > v_td)) return 0;
        double vhat[3];
        amigo_v3_scale(vhat, 1.0 / sp, r->y + AMIGO_ROBOT_Y_V);
        double c_opp = -amigo_v3_dot(zA, vhat);
        if (c_opp < (r->trims > 0 ? 0.64 : 0.82)) return 0;
        if (!r->braking && r->trims > 0 && r->att_err > 0.05) return 0; /* trim: aligned first */
        if (!(r->v_n < -v_td)) return 0;
        amigo_field_sample fs0;
        if (gcache_update(&r->gc, r->y + AMIGO_ROBOT_Y_R) < 0 || amigo_field_cache_eval(&r->gc, r->y + AMIGO_ROBOT_Y_R, &fs0) < 0) return 0;
        double a_eff = r->a_T * c_opp - fmax(0.0, amigo_v3_dot(fs0.g_A_mps2, vhat));
        if (!(a_eff > 1e-6)) return 0;
        double d_vert = (sp * sp - v_td * v_td) / (2.0 * a_eff) * (-r->v_n / sp);
        double h0 = r->altitude_m - m->h_rest - h_stop;
        return h0 <= d_vert + 0.05 + fabs(r->v_n) * m->sc.params.dt_s;
    }
    if (cosz < (r->altitude_m < 1.5 ? 0.94 : 0.866)) return 0;
    if (!(r->v_n < -v_td)) return 0;
    /* effective gravity from the robot's linearised field (no polyhedron evaluation per step) */
    amigo_field_sample fs;
    if (gcache_update(&r->gc, r->y + AMIGO_ROBOT_Y_R) < 0 || amigo_field_cache_eval(&r->gc, r->y + AMIGO_ROBOT_Y_R, &fs) < 0) return 0;
    double rho[3], wr[3], wwr[3], geff[3];
    amigo_v3_sub(rho, r->y + AMIGO_ROBOT_Y_R, m->w->com_A_m);
    amigo_v3_cross(wr, m->w->omega_AN_A, rho);
    amigo_v3_cross(wwr, m->w->omega_AN_A, wr);
    amigo_v3_sub(geff, fs.g_A_mps2, wwr);
    double g_n = -amigo_v3_dot(geff, n);
    double a_net = r->a_T * cosz - g_n;
    if (!(a_net > 1e-6)) return 0;
    double h = r->altitude_m - m->h_rest - h_stop;
    double d_brake = (r->v_n * r->v_n - v_td * v_td) / (2.0 * a_net);
    return h <= d_brake + 0.05 + fabs(r->v_n) * m->sc.params.dt_s;
}

/* Up-righting pop-up (mode 0): at the end of its lift-off, the stage-0 braking attitude of the fall, fixed
 * for the flight (as a hop's landing attitude is fixed at its burn): the local vertical tilted by 25 deg
 * (the hop's stage-0 limit) against the horizontal velocity the tipped lift-off left; upright when that
 * is below 1 mm/s. */
static void up_brake_target(const amigo_mission *m, mrobot *r)
{
    amigo_surface_point sp;
    double q_loc[4], up[3], d[3], h[3];
    if (amigo_surface_frame(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, q_loc, &sp) < 0) return;
    memcpy(r->q_site, q_loc, sizeof q_loc);
    if (local_up(m, r, up, NULL) != 0) return;
    const double *v = r->y + AMIGO_ROBOT_Y_V;
    amigo_v3_axpy(h, v, -amigo_v3_dot(v, up), up);
    if (!(amigo_v3_normalize(h) > 1e-3)) amigo_v3_set(h, 0, 0, 0);
    const double a = 25.0 * AMIGO_PI / 180.0;
    for (int k = 0; k < 3; ++k) d[k] = cos(a) * up[k] - sin(a) * h[k];
    amigo_v3_normalize(d);
    launch_attitude(q_loc, sp.n_A, d, r->q_site);
}

/* the landing is final: landing error, site bookkeeping */
static void on_landed(amigo_mission *m, mrobot *r)
{
    if (!r->leg_valid) return;
    amigo_surface_point sp;
    if (amigo_surface_closest(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, &sp) < 0) return;
    double d[3];
    amigo_v3_sub(d, sp.p_PO_A_m, r->leg_target);
    double e = amigo_v3_norm(d);
    if (r->st.n_landing < AMIGO_MISSION_MAX_HOPS) r->st.landing_errors_m[r->st.n_landing++] = e;
    r->leg_valid = 0;
    r->nav_rest_t = m->t;
    double ds[3];
    amigo_v3_sub(ds, sp.p_PO_A_m, r->site[r->k]);
    double es = amigo_v3_norm(ds);
    if (es <= m->sc.params.site_tolerance_m) {
        r->st.sites_reached++;
        emit(m, r->index, "site %zu reached: at rest %.2f m from it (landing error of the hop %.2f m)", r->k + 1, es, e);
        r->k++;
        r->corrections = 0;
        r->aborts = 0;
    } else if (!r->leg_is_site) {
        emit(m, r->index, "intermediate landing %.2f m from its aim point, %.1f m to go to site %zu", e, es, r->k + 1);
    } else if (r->corrections < m->sc.params.max_correction_hops) {
        r->corrections++;
        emit(m, r->index, "site %zu missed by %.2f m: correction hop %d", r->k + 1, es, r->corrections);
    } else {
        emit(m, r->index, "site %zu missed by %.2f m after %d corrections: moving on", r->k + 1, es, r->corrections);
        r->k++;
        r->corrections = 0;
    }
}

static amigo_status robot_step(amigo_mission *m, mrobot *r)
{
    const amigo_scenario_params *P = &m->sc.params;
    const double dt = P->dt_s, t = m->t;
    if (r->st.done || r->st.failed) { r->sleeping = 1; return AMIGO_OK; }
    amigo_status st = AMIGO_OK;
    if (!r->sleeping) {
        st = sense(m, r);
        if (st < 0) return st;
    }
    /* sequencer */
    if (r->sq.id == AMIGO_SEQ_PLAN && !r->plan_ready && !r->plan_failed) plan_leg(m, r);
    amigo_seq_input in;
    memset(&in, 0, sizeof in);
    in.t_s = t;
    in.have_target = r->k < r->n_sites;
    in.plan_ready = r->plan_ready;
    in.plan_failed = r->plan_failed;
    in.att_error_rad = r->att_err;
    /* no launch during the lift-off burn */
    if (r->sq.id == AMIGO_SEQ_ORIENT && r->liftoff_active) in.att_error_rad = AMIGO_PI;
    in.rate_radps = r->rate;
    in.burn_done = r->sq.id == AMIGO_SEQ_BURN && (t - r->burn_t0) >= r->burn_s - 1e-9;
    in.in_contact = r->in_contact || r->contact_seen;
    r->contact_seen = 0;
    in.speed_mps = r->speed;
    in.tilt_rad = r->tilt;
    in.propellant_kg = r->as.propellant_kg;
    amigo_seq_state_id prev = r->sq.id;
    st = amigo_seq_step(&r->sqp, &r->sq, &in, &r->so);
    if (st < 0) return st;
    if (st == AMIGO_INFO_EVENT) {
        const amigo_seq_event *e = &r->so.event;
        emit(m, r->index, "%s -> %s (%s)", amigo_seq_state_name(e->from), amigo_seq_state_name(e->to),
             amigo_seq_reason_name(e->reason));
        r->sleeping = 0;
        switch (e->to) {
        case AMIGO_SEQ_PLAN: r->plan_ready = r->plan_failed = 0; break;
        case AMIGO_SEQ_ORIENT:
            {
                int adm = 0;
                m->cmd_sent[r->index]++;
                if (amigo_link_budget_request(&m->lbp, &m->lb[2 * r->index + 1], t, AMIGO_MISSION_COMMAND_BYTES, &adm) >= 0 && adm)
                    m->cmd_recv[r->index]++;
            }
            r->touched = 0;
            r->land_stage = 0;
            r->t_replan = -INFINITY;
            r->liftoff_active = 1;
            r->liftoff_t0 = t;
            r->liftoffs = 0;
            amigo_asmc_reset(&r->cp, &r->cs);
            break;
        case AMIGO_SEQ_BURN: start_burn(m, r); r->touched = 0; r->land_stage = 0; r->brake_events = 0; r->trims = 0; break;
        case AMIGO_SEQ_TOUCHDOWN:
            if (!r->touched) emit(m, r->index, "touchdown at %.4f m/s, %.1f deg from the local normal", r->speed, r->tilt * 180.0 / AMIGO_PI);
            r->touched = 1;
            break;
        case AMIGO_SEQ_COAST: amigo_asmc_reset(&r->cp, &r->cs); break;
        case AMIGO_SEQ_UPRIGHT:
            if (m->sc.params.upright_mode == 1) { amigo_upright_reset(&r->upp, &r->ups[0]); amigo_upright_reset(&r->upp, &r->ups[1]); }
            r->touched = 0;
            r->st.uprighting_events++;
            if (!(r->liftoff_dur > 0)) r->liftoff_dur = 60.0;
            r->liftoff_active = r->in_contact; /* a retry while still airborne fires no new lift-off */
            r->liftoff_t0 = t;
            r->liftoffs = r->in_contact ? 0 : 1;
            r->land_stage = 0; r->braking = 0; r->brake_events = 0; r->trims = 0;
            amigo_asmc_reset(&r->cp, &r->cs);
            break;
        case AMIGO_SEQ_SCIENCE: on_landed(m, r); break;
        case AMIGO_SEQ_IDLE:
            if (prev == AMIGO_SEQ_PLAN) {
                emit(m, r->index, "site %zu dropped: no feasible plan", r->k + 1);
                r->k++;
            } else if (prev == AMIGO_SEQ_ORIENT) {
                if (++r->aborts > 2) { emit(m, r->index, "site %zu dropped after %d aborted launches", r->k + 1, r->aborts); r->k++; r->aborts = 0; }
            }
            break;
        case AMIGO_SEQ_DONE: r->st.done = 1; break;
        case AMIGO_SEQ_FAULT: r->st.failed = 1; break;
        default: break;
        }
        if (e->from == AMIGO_SEQ_TOUCHDOWN && e->to == AMIGO_SEQ_COAST) r->st.bounces++;
    }
    /* actuation */
    amigo_actuators_command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.t_s = t;
    cmd.mode = AMIGO_ACTUATORS_MODE_OFF;
    amigo_v3_set(r->u_cmd, 0, 0, 0);
    int want_att = 0;
    const double *q_tgt = NULL;
    switch (r->so.actuation) {
    case AMIGO_SEQ_ACT_HOP_BURN:
        if (t - r->burn_t0 < r->burn_s - 1e-9) cmd.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
        break;
    case AMIGO_SEQ_ACT_ATTITUDE:
    case AMIGO_SEQ_ACT_UPRIGHT:
        if (r->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 1) {
            r->liftoff_active = 0;
            if (r->in_contact) { /* eq 47 controller per chip axis (upright.h), in contact */
                amigo_surface_point sp;
                double w[3];
                omega_BA(r, w);
                if (amigo_surface_closest(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, &sp) >= 0) {
                    cmd.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
                    for (int ax = 0; ax < 2; ++ax) {
                        amigo_upright_input ui;
                        amigo_upright_output uo;
                        if (amigo_upright_input_from_3d(r->y + AMIGO_ROBOT_Y_Q, w, sp.n_A, ax, &ui) >= 0 &&
                            amigo_upright_step(&r->upp, &r->ups[ax], &ui, &uo) >= 0)
                            cmd.u_B_nm[ax] = uo.u_nm;
                    }
                    amigo_v3_copy(r->u_cmd, cmd.u_B_nm);
                }
                break;
            }
        }
        if (r->so.state == AMIGO_SEQ_ORIENT || (r->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 0)) {
            /* lift-off sub-phase (see mission.h); again when the robot came back down */
            if (!r->liftoff_active && r->in_contact && r->speed < 5e-3 && t - r->liftoff_end_t > 30.0 &&
                r->liftoffs < 4 && (r->so.state == AMIGO_SEQ_ORIENT || r->tilt > r->sqp.tilt_ok_rad)) {
                r->liftoff_active = 1;
                r->liftoff_t0 = t;
                r->touched = 0; r->land_stage = 0; r->braking = 0; r->brake_events = 0; r->trims = 0;
                emit(m, r->index, "down again before the %s: lift-off %d",
                     r->so.state == AMIGO_SEQ_ORIENT ? "launch turn" : "up-righting", r->liftoffs + 1);
            }
            if (r->liftoff_active && t - r->liftoff_t0 >= r->liftoff_dur - 1e-9) {
                r->liftoff_active = 0;
                r->liftoff_end_t = t;
                r->liftoffs++;
                if (r->so.state == AMIGO_SEQ_UPRIGHT) up_brake_target(m, r);
            }
            if (r->liftoff_active) { cmd.mode = AMIGO_ACTUATORS_MODE_HOP_BURN; break; }
            if (r->so.state == AMIGO_SEQ_ORIENT && !r->in_contact && m->t - r->t_replan >= 30.0) replan_orient(m, r);
        }
        /* up-righting pop-up (mode 0) after its lift-off: the tipped lift-off leaves a horizontal velocity
         * (a_T t_l sin(tilt)), and a robot falling back with it tips again. Its descent is the hop's landing
         * (below, brake_now): stage 0 brakes the velocity once the robot falls, with the attitude fixed at
         * the lift-off's end (up_brake_target: 25 deg against the horizontal velocity; a target chased
         * step by step keeps the chip firing, and its +z thrust, close to the weight, holds the robot up),
         * then stage 1, the vertical descent along the local vertical to touchdown at ~1 mm/s. Once down
         * the chip stays quiet (touched), as after a hop's touchdown; the sequencer's attempt clock runs
         * from that contact (sequencer.h). */
        const int up_fall = r->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 0 && !r->liftoff_active && r->liftoffs > 0;
        if (up_fall && r->in_contact) r->touched = 1;
        const int landing = (r->so.state == AMIGO_SEQ_COAST && r->leg_valid) || up_fall;
        if (landing && !r->touched && brake_now(m, r)) {
            cmd.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
            if (!r->braking && r->brake_events < 2 * (r->land_stage + 1))
                emit(m, r->index, "braking stage %d from %.2f m altitude, descending at %.4f m/s, speed %.4f m/s", r->land_stage,
                     r->altitude_m, -r->v_n, r->speed);
            if (!r->braking) r->brake_events++;
            r->braking = 1;
            break;
        }
        if (r->braking && (r->so.state == AMIGO_SEQ_COAST || up_fall)) {
            r->braking = 0;
            amigo_surface_point sp;
            double q_loc[4];
            if (r->land_stage == 0 && r->speed > 0.006 && r->trims < 2 && r->altitude_m > 6.0 &&
                amigo_surface_frame(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, q_loc, &sp) >= 0) {
                /* velocity left across the thrust: re-aim against it (up to 45 deg) and brake again */
                tilted_frame(q_loc, sp.n_A, r->y + AMIGO_ROBOT_Y_V, 45.0 * AMIGO_PI / 180.0, r->q_site);
                r->trims++;
                amigo_asmc_reset(&r->cp, &r->cs);
                emit(m, r->index, "braking trim %d: %.4f m/s left at %.2f m, re-aiming", r->trims, r->speed, r->altitude_m);
            } else if (r->land_stage == 0) {
                if (amigo_surface_frame(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, q_loc, &sp) >= 0) memcpy(r->q_site, q_loc, sizeof q_loc);
                r->land_stage = 1;
                amigo_asmc_reset(&r->cp, &r->cs);
                emit(m, r->index, "hover at %.2f m, speed %.4f m/s: turning upright for the final descent", r->altitude_m, r->speed);
            }
        }
        if (landing && !r->touched && r->land_stage == 1) {
            amigo_surface_point sp;
            double q_loc[4];
            double up[3];
            if (amigo_surface_frame(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, q_loc, &sp) >= 0 && local_up(m, r, up, NULL) == 0) {
                double q_vert[4];
                launch_attitude(q_loc, sp.n_A, up, q_vert); /* upright = along the local vertical */
                tilted_frame(q_vert, up, r->y + AMIGO_ROBOT_Y_V, (r->altitude_m > 3.0 ? 15.0 : 3.0) * AMIGO_PI / 180.0, r->q_site);
            }
        }
        want_att = 1;
        if (r->so.target == AMIGO_SEQ_TGT_LAUNCH) q_tgt = r->q_launch;
        else q_tgt = r->q_site;
        if (r->so.state == AMIGO_SEQ_UPRIGHT && !(up_fall && !r->touched)) {
            amigo_surface_point sp;
            double q_loc[4];
            if (amigo_surface_frame(m->w->bvh, r->y + AMIGO_ROBOT_Y_R, q_loc, &sp) >= 0) memcpy(r->q_site, q_loc, sizeof q_loc);
            q_tgt = r->q_site;
        }
        break;
    default: break;
    }
    /* ORIENT near the ground (came down before the launch turn): chip quiet, let it settle and lift off
     * again (firing in and out of contact only tumbles the robot along the ground) */
    if (want_att && r->so.state == AMIGO_SEQ_ORIENT && !r->liftoff_active && r->altitude_m < m->h_rest + 0.25) want_att = 0;
    if (want_att && q_tgt && !r->in_contact) {
        amigo_asmc_input ai;
        memcpy(ai.q_RB, r->y + AMIGO_ROBOT_Y_Q, sizeof ai.q_RB);
        omega_BA(r, ai.omega_BR_B);
        memcpy(ai.q_RT, q_tgt, sizeof ai.q_RT);
        amigo_asmc_output ao;
        if (amigo_asmc_step(&r->cp, &r->cs, &ai, &ao) >= 0) {
            cmd.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
            amigo_v3_copy(cmd.u_B_nm, ao.u_B);
            /* after the first touchdown of a hop the chip stays quiet unless the robot risks landing
             * tipped: its +z thrust (up to 60 uN) is close to the robot's weight (40-90 uN) and would
             * prolong the bounces; the wheel keeps working */
            if (r->touched) cmd.u_B_nm[0] = cmd.u_B_nm[1] = 0.0;
            amigo_v3_copy(r->u_cmd, cmd.u_B_nm);
        }
    }
    (void)amigo_actuators_submit(&r->ap, &r->as, &cmd);
    const int pair = r->stuck >= 0 && cmd.mode == AMIGO_ACTUATORS_MODE_HOP_BURN ? (r->stuck ^ 2) : -1;
    if (pair >= 0) amigo_actuators_set_stuck_closed(&r->ap, &r->as, (unsigned)pair, 1);
    amigo_actuators_input ain;
    ain.t_s = t;
    ain.wheel_speed_radps = r->y[AMIGO_ROBOT_Y_WHEEL];
    amigo_actuators_output aout;
    st = amigo_actuators_step(&r->ap, &r->as, &ain, &aout);
    if (pair >= 0) amigo_actuators_set_stuck_closed(&r->ap, &r->as, (unsigned)pair, 0);
    if (st < 0) return st;
    int firing = 0;
    for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) {
        r->u.thrust_n[i] = fmin(aout.thrust_n[i], r->p.thrust_max_n);
        firing |= aout.thrust_n[i] > 0;
    }
    r->u.wheel_torque_nm = aout.wheel_torque_nm;
    r->st.propellant_kg = r->as.propellant_used_kg;

    /* sleeping: at rest in science / idle / plan with nothing firing */
    int restful = (r->so.state == AMIGO_SEQ_SCIENCE || r->so.state == AMIGO_SEQ_IDLE || r->so.state == AMIGO_SEQ_PLAN ||
                   r->so.state == AMIGO_SEQ_DONE || r->so.state == AMIGO_SEQ_FAULT);
    if (restful && !firing && aout.wheel_torque_nm == 0.0 && r->in_contact && r->speed < 1e-4 && r->rate < 1e-4)
        r->sleeping = 1;
    if (firing || aout.wheel_torque_nm != 0.0) r->sleeping = 0;
    if (r->sleeping) return AMIGO_OK;

    /* integrate one outer step */
    double c = clearance(m, r);
    double vmax = r->speed + r->rate * 1.2;
    int near = c < vmax * dt + 0.05;
    r->rw.terrain = near ? m->w->bvh : NULL;
    amigo_ode *ode = near ? r->fine : r->coarse;
    st = gcache_update(&r->gc, r->y + AMIGO_ROBOT_Y_R);
    if (st < 0) return st;
    double tr;
    st = amigo_ode_reset(ode, t, r->y);
    if (st >= 0) st = amigo_ode_advance(ode, t + dt, &tr, r->y, NULL);
    if (st < 0) return AMIGO_ERR_INTEGRATOR;
    return AMIGO_OK;
}

static void robot_sample(amigo_mission *m, mrobot *r, double t)
{
    int mode = (int)r->sq.id;
    if (!m->smp) return;
    if (t + 1e-9 >= r->next_sample_t || mode != r->last_mode) {
        amigo_mission_sample s;
        sample_of(r, t, &s);
        m->smp(m->user, r->index, &s);
        if (t + 1e-9 >= r->next_sample_t) r->next_sample_t += m->sc.params.csv_every_s;
        r->last_mode = mode;
    }
}

/* ================================================================== create / step */

static double urand(amigo_swarm_rng *g, double f) { return 1.0 + f * (2.0 * amigo_swarm_rng_uniform(g) - 1.0); }

static void random_unit(amigo_swarm_rng *g, double v[3])
{
    do {
        v[0] = amigo_swarm_rng_normal(g);
        v[1] = amigo_swarm_rng_normal(g);
        v[2] = amigo_swarm_rng_normal(g);
    } while (amigo_v3_normalize(v) < 1e-6);
}

static amigo_status ode_for(mrobot *r, double h, amigo_ode **out)
{
    amigo_ode_params p = amigo_ode_params_default();
    p.method = AMIGO_ODE_RK4;
    p.n = AMIGO_ROBOT_NY;
    p.h_s = h;
    p.max_steps = 100000000L;
    return amigo_ode_create(&p, robot_rhs, NULL, robot_proj, r, out);
}

/* params.assignment_cost = hop: the cost of a leg from -> to (both surface points) for robot i is the
 * delta-v [m/s] of the runner's own burn planner (plan_burn_impl, as plan_leg: from rest at the rest height
 * over `from` to the rest height over the first hop's end, coast f sqrt(2 D / g), steeper arcs tried when
 * the launch leaves the cone), times the number of hops the leg is split into (max_hop_m; every sub-hop
 * is costed as the first). +INFINITY when no arc within the cone and the escape fraction exists. The
 * pop-up (the same for every hop) is not included. */
static amigo_status hop_cost_dv(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3], double *cost)
{
    amigo_mission *m = (amigo_mission *)user;
    if (!m || !from_A_m || !to_A_m || !cost) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(from_A_m) || !amigo_v3_isfinite(to_A_m)) return AMIGO_ERR_NONFINITE;
    if (robot >= m->n) return AMIGO_ERR_RANGE;
    const amigo_scenario_params *P = &m->sc.params;
    double d[3];
    amigo_v3_sub(d, to_A_m, from_A_m);
    double D = amigo_v3_norm(d);
    if (D <= 0) { *cost = 0.0; return AMIGO_OK; }
    double nh = ceil(D / P->max_hop_m);
    double goal[3];
    amigo_v3_axpy(goal, from_A_m, 1.0 / nh, d);
    amigo_surface_point a, b;
    amigo_status st = amigo_surface_closest(m->w->bvh, from_A_m, &a);
    if (st >= 0) st = amigo_surface_closest(m->w->bvh, goal, &b);
    if (st < 0) return st;
    double x[3], aim[3], geff[3], U;
    amigo_v3_axpy(x, a.p_PO_A_m, m->h_rest, a.n_A);
    amigo_v3_axpy(aim, b.p_PO_A_m, m->h_rest, b.n_A);
    st = g_eff_at(m->w, x, geff, &U);
    if (st < 0) return st;
    double g = amigo_v3_norm(geff), v0[3] = { 0, 0, 0 };
    amigo_v3_sub(d, aim, x);
    double Dh = amigo_v3_norm(d), f = P->tof_factor;
    *cost = INFINITY;
    const mrobot *r = &m->r[robot];
    for (int attempt = 0; attempt < 4 && g > 0; ++attempt, f *= 1.25) {
        double tof = f * sqrt(2.0 * fmax(Dh, 0.5) / g);
        amigo_mission_burn_plan bp;
        if (plan_burn_impl(m->w, m->plan_ode, &m->plan, x, v0, aim, r->a_T, tof, 10.0, 0.25, 8, &bp) < 0) continue;
        double cone = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(bp.burn_dir_A, a.n_A))));
        if (cone > P->cone_rad) continue;
        if (bp.speed_ratio > P->escape_fraction) break;
        *cost = nh * amigo_v3_norm(bp.dv_A_mps);
        break;
    }
    return AMIGO_OK;
}

static amigo_status plan_pool(const amigo_mission_world *w, amigo_mission *m)
{
    const amigo_scenario *sc = &m->sc;
    amigo_coord_params cp = amigo_coord_params_default();
    amigo_coord_work *wk = malloc(sizeof *wk);
    amigo_coord_plan *pl = malloc(sizeof *pl);
    double *rr = malloc(sizeof(double) * 3 * sc->n_robots);
    double *ss = malloc(sizeof(double) * 3 * sc->n_pool);
    amigo_status st = (wk && pl && rr && ss) ? AMIGO_OK : AMIGO_ERR_NOMEM;
    for (size_t i = 0; st >= 0 && i < sc->n_robots; ++i) amigo_v3_copy(rr + 3 * i, sc->robots[i].start_A_m);
    for (size_t k = 0; st >= 0 && k < sc->n_pool; ++k) {
        amigo_surface_point sp;
        st = amigo_surface_closest(w->bvh, sc->pool_A_m[k], &sp);
        amigo_v3_copy(ss + 3 * k, sp.p_PO_A_m);
    }
    if (st >= 0)
        st = sc->params.assignment_cost == AMIGO_SCENARIO_COST_HOP
                 ? amigo_coord_plan_routes(&cp, sc->n_robots, rr, NULL, sc->n_pool, ss, NULL, hop_cost_dv, m, wk, pl)
                 : amigo_coord_plan_routes(&cp, sc->n_robots, rr, NULL, sc->n_pool, ss, NULL, amigo_coord_euclidean_cost,
                                           NULL, wk, pl);
    for (size_t i = 0; st >= 0 && i < sc->n_robots; ++i) {
        mrobot *r = &m->r[i];
        r->n_sites = 0;
        for (size_t j = 0; j < pl->route_len[i] && r->n_sites < AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL; ++j)
            amigo_v3_copy(r->site[r->n_sites++], ss + 3 * pl->route[i][j]);
    }
    free(wk);
    free(pl);
    free(rr);
    free(ss);
    return st;
}

amigo_status amigo_mission_create(const amigo_mission_world *w, const amigo_scenario *sc,
                                  const amigo_robot_params *robot, uint64_t run_index, int disperse,
                                  amigo_mission **out, amigo_errbuf *err)
{
    if (!w || !sc || !robot || !out) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "mission: NULL argument");
    amigo_status st = amigo_scenario_validate(sc, err);
    if (st < 0) return st;
    /* the caller's robot model (programs: from the URDF) must be valid before anything is allocated */
    st = amigo_robot_params_validate(robot);
    if (st < 0) return amigo_errbuf_set(err, st, "mission: robot parameters invalid (%s)", amigo_status_str(st));
    amigo_mission *m = calloc(1, sizeof *m);
    if (!m) return AMIGO_ERR_NOMEM;
    m->w = w;
    m->sc = *sc;
    m->n = sc->n_robots;
    m->r = calloc(m->n, sizeof *m->r);
    if (!m->r) { free(m); return AMIGO_ERR_NOMEM; }
    amigo_swarm_rng_init(&m->rng, sc->seed + run_index);
    const amigo_scenario_params *P = &m->sc.params;
    st = planctx_init(w, &m->plan, 10.0, 2.0, &m->plan_ode);
    if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: planner integrator"); }
    /* regolith, shared by the robots of a run */
    double fK = 1, fC = 1, fmu = 1;
    if (disperse && sc->disp.regolith_frac > 0) {
        fK = urand(&m->rng, sc->disp.regolith_frac);
        fC = urand(&m->rng, sc->disp.regolith_frac);
        fmu = urand(&m->rng, sc->disp.regolith_frac);
    }
    m->tkp = amigo_tracker_params_default();
    m->tkp.mothership.spin_rate_rads = 2.0 * AMIGO_PI / sc->body.period_s;
    m->tk = malloc(sizeof *m->tk);
    m->lbp = amigo_link_budget_params_default();
    m->lb = calloc(2 * m->n, sizeof *m->lb);
    if (!m->tk || !m->lb) { amigo_mission_destroy(m); return AMIGO_ERR_NOMEM; }
    if (amigo_tracker_init(&m->tkp, m->n, sc->seed + run_index + 0x9e3779b97f4a7c15ULL, m->tk) < 0) m->track_failed = 1;
    for (size_t i = 0; i < 2 * m->n; ++i) amigo_link_budget_init(&m->lbp, &m->lb[i]);
    for (size_t i = 0; i < m->n; ++i) {
        mrobot *r = &m->r[i];
        const amigo_scenario_robot *sr = &sc->robots[i];
        r->index = i;
        r->m = m;
        snprintf(r->st.name, sizeof r->st.name, "%s", sr->name);
        r->p = *robot; /* mass properties and geometry from the caller (programs: urdf/amigo.urdf) */
        r->p.thrust_max_n = P->thrust_n;
        r->p.isp_s = P->isp_s;
        r->p.contact.K_cube_npm = P->K_cube_npm * fK;
        r->p.contact.C_cube_nspm = P->C_cube_nspm * fC;
        r->p.contact.K_sphere_npm = P->K_sphere_npm * fK;
        r->p.contact.C_sphere_nspm = P->C_sphere_nspm * fC;
        r->p.contact.mu = P->mu * fmu;
        r->ap = amigo_actuators_params_default();
        r->ap.thrust_n = P->thrust_n;
        r->ap.isp_s = P->isp_s;
        /* the controller's actuator model follows the same robot: wheel inertia and speed limit, the inner
           and outer moment arms (|y| of nozzles 0 and 1, relative to the CoM) and the chip plane */
        r->ap.wheel_J_kgm2 = robot->J_wheel_kgm2;
        r->ap.wheel_max_speed_radps = robot->wheel_speed_max_radps;
        r->ap.r_inner_m = fabs(robot->r_nozzle_B_m[0][1]);
        r->ap.r_outer_m = fabs(robot->r_nozzle_B_m[1][1]);
        r->ap.chip_z_B_m = robot->r_nozzle_B_m[0][2];
        r->ap.propellant_kg = P->propellant_kg;
        r->ap.valve_period_s = P->dt_s;
        r->ap.watchdog_timeout_s = fmax(r->ap.watchdog_timeout_s, 2.0 * P->dt_s);
        r->cp = sc->asmc;
        r->cp.dt_s = P->dt_s;
        amigo_actuators_torque_levels(&r->ap, r->cp.u_levels_xy);
        r->cp.u_max_z = r->ap.wheel_max_torque_nm;
        double q_err[4] = { 0, 0, 0, 1 };
        unsigned stuck = 0xffu;
        if (disperse) {
            double ax[3];
            random_unit(&m->rng, ax);
            double ang = sc->disp.attitude_rad * amigo_swarm_rng_normal(&m->rng);
            q_err[0] = ax[0] * sin(0.5 * ang); q_err[1] = ax[1] * sin(0.5 * ang); q_err[2] = ax[2] * sin(0.5 * ang);
            q_err[3] = cos(0.5 * ang);
            for (int a = 0; a < 3; ++a) r->p.J_B_kgm2[4 * a] *= urand(&m->rng, sc->disp.inertia_frac);
            for (int k = 0; k < AMIGO_ROBOT_N_NOZZLES; ++k) {
                double phi = 2.0 * AMIGO_PI * amigo_swarm_rng_uniform(&m->rng);
                double a = sc->disp.misalign_rad * amigo_swarm_rng_normal(&m->rng);
                amigo_v3_set(r->p.thrust_axis_B[k], sin(a) * cos(phi), sin(a) * sin(phi), cos(a));
            }
            if (amigo_swarm_rng_uniform(&m->rng) < sc->disp.nozzle_fail_prob)
                stuck = (unsigned)(amigo_swarm_rng_next(&m->rng) % AMIGO_ROBOT_N_NOZZLES);
        }
        st = amigo_robot_params_validate(&r->p);
        if (st >= 0) st = amigo_actuators_params_validate(&r->ap);
        if (st >= 0) st = amigo_asmc_params_validate(&r->cp);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: robot %s parameters invalid", sr->name); }
        amigo_actuators_init(&r->ap, &r->as);
        r->stuck = -1;
        if (stuck != 0xffu) {
            amigo_actuators_set_stuck_closed(&r->ap, &r->as, stuck, 1);
            r->stuck = (int)stuck;
        }
        amigo_asmc_init(&r->cp, &r->cs);
        r->upp = amigo_upright_params_default();
        amigo_actuators_torque_levels(&r->ap, r->upp.u_levels);
        r->upp.thrust_per_nozzle_n = P->thrust_n;
        r->upp.dt_s = P->dt_s;
        if (amigo_upright_params_validate(&r->upp) < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, AMIGO_ERR_PARAM, "mission: up-righting parameters invalid"); }
        amigo_upright_init(&r->upp, &r->ups[0]);
        amigo_upright_init(&r->upp, &r->ups[1]);
        r->sqp = amigo_seq_params_default();
        r->sqp.science_dwell_s = P->dwell_s;
        r->sqp.tilt_max_rad = P->upright_tilt_rad;
        r->sqp.tilt_ok_rad = fmin(r->sqp.tilt_ok_rad, P->upright_tilt_rad);
        amigo_seq_init(&r->sqp, &r->sq);
        r->so.state = AMIGO_SEQ_IDLE;
        /* gravity and world */
        st = gcache_init(&r->gc, w->grav, P->gravity_refresh_m);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: robot %s gravity cache", sr->name); }
        r->rw.gravity = P->gravity_refresh_m > 0 ? amigo_field_cache_field(&r->gc) : r->gc.exact;
        r->rw.terrain = w->bvh;
        amigo_v3_copy(r->rw.omega_AN_A_radps, w->omega_AN_A);
        amigo_v3_copy(r->rw.r_CO_A_m, w->com_A_m);
        /* route */
        if (sc->n_pool == 0) {
            r->n_sites = sr->n_sites;
            for (size_t k = 0; k < sr->n_sites; ++k) {
                amigo_surface_point sp;
                amigo_surface_closest(w->bvh, sr->sites_A_m[k], &sp);
                amigo_v3_copy(r->site[k], sp.p_PO_A_m);
            }
        }
        r->st.sites_planned = r->n_sites;
        /* initial state: resting attitude on the start point (surface frame), 5 mm above the ground */
        if (i == 0) {
            double zmin = 0;
            for (size_t k = 0; k < r->p.contact_shape.n_corners; ++k) zmin = fmin(zmin, r->p.contact_shape.r_corner_B_m[k][2]);
            m->h_rest = -zmin;
            double Ftot = 0;
            for (int k = 0; k < AMIGO_ROBOT_N_NOZZLES; ++k) Ftot += P->thrust_n;
            m->a_T = Ftot / r->p.mass_kg;
        }
        /* a failed nozzle: burns use the symmetric set (its opposite closed too), 6 of 8 nozzles, so
         * that the burn makes no torque (the chip has no x/y authority while all nozzles fire) */
        r->a_T = r->stuck >= 0 ? m->a_T * 6.0 / 8.0 : m->a_T;
        if (r->stuck >= 0)
            emit(m, i, "dispersion: nozzle %d (%s) stuck closed; burns use 6 nozzles", r->stuck,
                 amigo_actuators_nozzle_name((unsigned)r->stuck));
        amigo_surface_point sp;
        double q_AS[4];
        amigo_surface_frame(w->bvh, sr->start_A_m, q_AS, &sp);
        amigo_robot_state s0;
        memset(&s0, 0, sizeof s0);
        amigo_v3_axpy(s0.r_BO_A_m, sp.p_PO_A_m, m->h_rest + 0.005, sp.n_A);
        amigo_q_mul(s0.q_AB, q_AS, q_err);
        amigo_q_normalize(s0.q_AB);
        amigo_q_rotate_inv(s0.omega_BN_B_radps, s0.q_AB, w->omega_AN_A);
        amigo_robot_state_pack(&s0, r->y);
        st = ode_for(r, P->h_contact_s, &r->fine);
        if (st >= 0) st = ode_for(r, P->h_flight_s, &r->coarse);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: integrator"); }
        r->next_sample_t = 0.0;
        r->last_mode = -1;
        r->liftoff_end_t = -INFINITY;
        r->nav_fix_t = -INFINITY;
        r->nav_rest_t = 0.0;
    }
    /* site pool: assigned once the robots exist (the hop cost needs their burn acceleration and rest height) */
    if (sc->n_pool > 0) {
        st = plan_pool(w, m);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: site assignment failed"); }
        for (size_t i = 0; i < m->n; ++i) m->r[i].st.sites_planned = m->r[i].n_sites;
    }
    *out = m;
    return AMIGO_OK;
}

void amigo_mission_destroy(amigo_mission *m)
{
    if (!m) return;
    for (size_t i = 0; m->r && i < m->n; ++i) {
        amigo_ode_destroy(m->r[i].fine);
        amigo_ode_destroy(m->r[i].coarse);
    }
    amigo_ode_destroy(m->plan_ode);
    free(m->tk);
    free(m->lb);
    free(m->r);
    free(m);
}

amigo_status amigo_mission_set_callbacks(amigo_mission *m, amigo_mission_event_fn ev, amigo_mission_sample_fn smp,
                                         void *user)
{
    if (!m) return AMIGO_ERR_NULL;
    m->ev = ev;
    m->smp = smp;
    m->user = user;
    return AMIGO_OK;
}

amigo_status amigo_mission_step(amigo_mission *m)
{
    if (!m) return AMIGO_ERR_NULL;
    if (m->finished) return AMIGO_INFO_EVENT;
    /* mothership tracking epoch on the states at m->t (before the robots step to m->t + dt), the estimates
     * delivered over the modelled link (an estimate the budget refuses does not arrive) */
    if (!m->track_failed && m->t + 1e-9 >= m->t_next_track) {
        double rt[3 * AMIGO_SCENARIO_MAX_ROBOTS];
        int vis[AMIGO_SCENARIO_MAX_ROBOTS];
        for (size_t i = 0; i < m->n; ++i) {
            double c[3];
            amigo_q_rotate(c, m->r[i].y + AMIGO_ROBOT_Y_Q, m->r[i].p.contact_shape.r_sphere_B_m);
            amigo_v3_add(rt + 3 * i, m->r[i].y + AMIGO_ROBOT_Y_R, c);
            vis[i] = 0;
        }
        amigo_status ts = amigo_tracker_step(&m->tkp, m->tk, m->t, rt, amigo_tracking_mesh_los, (void *)m->w->bvh, vis);
        if (ts < 0) {
            m->track_failed = 1;
            emit(m, 0, "mothership tracker failed: %s (tracking figures unavailable)", amigo_status_str(ts));
        }
        for (size_t i = 0; i < m->n; ++i) {
            int adm = 0;
            amigo_status ls = amigo_link_budget_request(&m->lbp, &m->lb[2 * i + 1], m->t, AMIGO_MISSION_ESTIMATE_BYTES, &adm);
            double xe[6], Pe[36];
            int valid = 0;
            if (ts >= 0 && ls >= 0 && adm && amigo_tracker_estimate(m->tk, i, xe, Pe, &valid) >= 0 && valid) {
                mrobot *r = &m->r[i];
                r->nav_have_est = 1;
                amigo_v3_copy(r->nav_est_A_m, xe);
                r->nav_sigma_m = sqrt(fmax(0.0, Pe[0] + Pe[7] + Pe[14]));
                if (vis[i]) r->nav_fix_t = m->t;
            }
        }
        m->t_next_track += AMIGO_MISSION_TRACK_PERIOD_S;
    }
    for (size_t i = 0; i < m->n; ++i) {
        mrobot *r = &m->r[i];
        robot_sample(m, r, m->t);
        if (r->st.done || r->st.failed) continue;
        amigo_status st = robot_step(m, r);
        if (st < 0) {
            r->st.failed = 1;
            emit(m, i, "robot failed: %s", amigo_status_str(st));
        }
    }
    /* modelled link traffic and mothership tracking */
    if (m->t + 1e-9 >= m->t_next_tm) {
        for (size_t i = 0; i < m->n; ++i) {
            int adm = 0;
            (void)amigo_link_budget_request(&m->lbp, &m->lb[2 * i], m->t, AMIGO_MISSION_TELEMETRY_BYTES, &adm);
        }
        m->t_next_tm += 1.0;
    }
    m->t += m->sc.params.dt_s;
    size_t active = amigo_mission_n_active(m);
    if (active == 0 || m->t >= m->sc.params.t_max_s - 1e-9) {
        m->finished = 1;
        for (size_t i = 0; i < m->n; ++i) {
            mrobot *r = &m->r[i];
            if (!r->st.done && !r->st.failed) emit(m, i, "time limit reached in state %s", amigo_seq_state_name(r->sq.id));
            if (m->smp) {
                amigo_mission_sample s;
                sample_of(r, m->t, &s);
                m->smp(m->user, i, &s);
            }
        }
        return AMIGO_INFO_EVENT;
    }
    return AMIGO_OK;
}

amigo_status amigo_mission_run(amigo_mission *m)
{
    if (!m) return AMIGO_ERR_NULL;
    amigo_status st;
    while ((st = amigo_mission_step(m)) == AMIGO_OK) {}
    return st;
}

double amigo_mission_time(const amigo_mission *m) { return m ? m->t : NAN; }
size_t amigo_mission_n_robots(const amigo_mission *m) { return m ? m->n : 0; }
int amigo_mission_finished(const amigo_mission *m) { return m ? m->finished : 0; }

size_t amigo_mission_n_active(const amigo_mission *m)
{
    size_t a = 0;
    for (size_t i = 0; m && i < m->n; ++i) a += !m->r[i].st.done && !m->r[i].st.failed;
    return a;
}

size_t amigo_mission_hops_done(const amigo_mission *m)
{
    size_t h = 0;
    for (size_t i = 0; m && i < m->n; ++i) h += m->r[i].st.hops;
    return h;
}

amigo_status amigo_mission_robot_stats_get(const amigo_mission *m, size_t i, amigo_mission_robot_stats *out)
{
    if (!m || !out) return AMIGO_ERR_NULL;
    if (i >= m->n) return AMIGO_ERR_RANGE;
    *out = m->r[i].st;
    return AMIGO_OK;
}

amigo_status amigo_mission_robot_sample_get(const amigo_mission *m, size_t i, amigo_mission_sample *out)
{
    if (!m || !out) return AMIGO_ERR_NULL;
    if (i >= m->n) return AMIGO_ERR_RANGE;
    sample_of(&m->r[i], m->t, out);
    return AMIGO_OK;
}

amigo_status amigo_mission_robot_route(const amigo_mission *m, size_t i, size_t *n_sites, double sites_A_m[][3])
{
    if (!m || !n_sites || !sites_A_m) return AMIGO_ERR_NULL;
    if (i >= m->n) return AMIGO_ERR_RANGE;
    *n_sites = m->r[i].n_sites;
    for (size_t k = 0; k < m->r[i].n_sites; ++k) amigo_v3_copy(sites_A_m[k], m->r[i].site[k]);
    return AMIGO_OK;
}

amigo_status amigo_mission_tracking_figures(const amigo_mission *m, double *rms_position_error_m, double *visible_fraction)
{
    if (!m || !rms_position_error_m || !visible_fraction) return AMIGO_ERR_NULL;
    if (m->track_failed) return AMIGO_ERR_STATE;
    return amigo_tracker_figures(m->tk, rms_position_error_m, visible_fraction);
}

amigo_status amigo_mission_link_figures(const amigo_mission *m, double *max_bytes_per_s_per_robot, unsigned long *lost_commands)
{
    if (!m || !max_bytes_per_s_per_robot || !lost_commands) return AMIGO_ERR_NULL;
    amigo_link_figures f;
    amigo_status st = amigo_link_figures_compute(&m->lbp, m->lb, 2 * m->n, m->cmd_sent, m->cmd_recv, m->n, &f);
    if (st < 0) return st;
    *max_bytes_per_s_per_robot = f.max_bytes_per_s_per_robot;
    *lost_commands = f.lost_commands;
    return AMIGO_OK;
}

amigo_status amigo_mission_robot_nav_get(const amigo_mission *m, size_t i, amigo_mission_nav_info *out)
{
    if (!m || !out) return AMIGO_ERR_NULL;
    if (i >= m->n) return AMIGO_ERR_RANGE;
    *out = m->r[i].nav;
    return AMIGO_OK;
}
