/* The on-board hop executive (hopexec.h): one robot's mission logic around the sequencer. Extracted from
 * the batch runner (amigo_swarm mission.c) so that the ROS sequencer node flies the same logic; the
 * design choices (pop-up, two-stage braking, up-righting pop-up) are documented where they are made and
 * in amigo_swarm/mission.h. */
#include "amigo_gnc/hopexec.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

/* ================================================================== linearised field */

/* The executive's and the planner's linearised field: the core Taylor cache (field_cache.h), re-anchored
 * (one exact evaluation) when the point moved more than refresh_m (0: every update). fallback_factor 1e6
 * keeps the Taylor model on every stage of a step however far the step goes. */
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

amigo_status amigo_hopexec_field_cache_init(const amigo_polygrav *grav, double refresh_m, amigo_field_cache *c)
{
    if (!grav || !c) return AMIGO_ERR_NULL;
    if (!isfinite(refresh_m)) return AMIGO_ERR_NONFINITE;
    if (refresh_m < 0) return AMIGO_ERR_RANGE;
    return gcache_init(c, grav, refresh_m);
}

/* effective gravity (gravity + centrifugal) at r, exact */
static amigo_status g_eff_at(const amigo_hopexec_world *w, const double r[3], double geff[3], double *U)
{
    amigo_field_sample s;
    amigo_status st = amigo_polygrav_eval(w->grav, r, &s);
    if (st < 0) return st;
    double rho[3], wr[3], wwr[3];
    amigo_v3_sub(rho, r, w->r_CO_A_m);
    amigo_v3_cross(wr, w->omega_AN_A_radps, rho);
    amigo_v3_cross(wwr, w->omega_AN_A_radps, wr);
    amigo_v3_sub(geff, s.g_A_mps2, wwr);
    if (U) *U = s.U_m2ps2;
    return AMIGO_OK;
}

amigo_status amigo_hopexec_g_eff(const amigo_hopexec_world *w, const double r_A_m[3], double g_eff_A_mps2[3],
                                 double *U_m2ps2)
{
    if (!w || !w->grav || !r_A_m || !g_eff_A_mps2) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_A_m) || !amigo_v3_isfinite(w->omega_AN_A_radps) || !amigo_v3_isfinite(w->r_CO_A_m))
        return AMIGO_ERR_NONFINITE;
    double g[3], U;
    amigo_status st = g_eff_at(w, r_A_m, g, &U);
    if (st < 0) return st;
    amigo_v3_copy(g_eff_A_mps2, g);
    if (U_m2ps2) *U_m2ps2 = U;
    return AMIGO_OK;
}

static int world_ok(const amigo_hopexec_world *w)
{
    return w && w->grav && amigo_v3_isfinite(w->omega_AN_A_radps) && amigo_v3_isfinite(w->r_CO_A_m);
}

/* ================================================================== burn planner */

struct amigo_hopexec_planner {
    amigo_hopexec_world w;
    amigo_orbit_params op;
    amigo_field_cache gc;
    amigo_ode *ode;
    double a_T;
    double dir[3];
    int burning;
};

static amigo_status plan_extra(void *user, double t_s, const double r[3], const double v[3], double a[3])
{
    (void)t_s; (void)r; (void)v;
    const amigo_hopexec_planner *c = (const amigo_hopexec_planner *)user;
    if (c->burning) amigo_v3_scale(a, c->a_T, c->dir);
    else amigo_v3_set(a, 0, 0, 0);
    return AMIGO_OK;
}

/* fly burn w then coast tof with the STM of the coast; y out: final 42-state */
static amigo_status plan_fly(amigo_hopexec_planner *c, double h, const double r0[3], const double v0[3],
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
        amigo_status st = amigo_ode_reset(c->ode, t, y);
        if (st < 0) return st;
        while (t < t_end) {
            st = gcache_update(&c->gc, y);
            if (st < 0) return st;
            double tn = fmin(t + h, t_end);
            if (t_end - tn < 1e-9 * (1.0 + fabs(t_end))) tn = t_end;
            st = amigo_ode_reset(c->ode, t, y); /* a new linearisation is a (tiny) discontinuity */
            if (st >= 0) st = amigo_ode_advance(c->ode, tn, &tr, y, NULL);
            if (st < 0) return st;
            t = tn;
        }
    }
    return AMIGO_OK;
}

amigo_status amigo_hopexec_planner_create(const amigo_hopexec_world *world, double h_s, double refresh_m,
                                          amigo_hopexec_planner **out)
{
    if (!world || !out) return AMIGO_ERR_NULL;
    if (!world_ok(world)) return world->grav ? AMIGO_ERR_NONFINITE : AMIGO_ERR_NULL;
    if (!isfinite(h_s) || !isfinite(refresh_m)) return AMIGO_ERR_NONFINITE;
    if (!(h_s > 0) || refresh_m < 0) return AMIGO_ERR_RANGE;
    amigo_hopexec_planner *c = calloc(1, sizeof *c);
    if (!c) return AMIGO_ERR_NOMEM;
    c->w = *world;
    amigo_status st = gcache_init(&c->gc, world->grav, refresh_m);
    if (st < 0) { free(c); return st; }
    c->op = amigo_orbit_params_default();
    c->op.field = amigo_field_cache_field(&c->gc);
    amigo_v3_copy(c->op.omega_AN_A_radps, world->omega_AN_A_radps);
    amigo_v3_copy(c->op.r_CO_A_m, world->r_CO_A_m);
    c->op.extra = plan_extra;
    c->op.extra_user = c;
    amigo_ode_params p = amigo_ode_params_default();
    p.method = AMIGO_ODE_RK4;
    p.n = AMIGO_ORBIT_N_STM;
    p.h_s = h_s;
    p.max_steps = 100000000L;
    st = amigo_ode_create(&p, amigo_orbit_rhs_stm, NULL, NULL, &c->op, &c->ode);
    if (st < 0) { free(c); return st; }
    *out = c;
    return AMIGO_OK;
}

void amigo_hopexec_planner_destroy(amigo_hopexec_planner *pl)
{
    if (!pl) return;
    amigo_ode_destroy(pl->ode);
    free(pl);
}

static amigo_status plan_burn_impl(amigo_hopexec_planner *c, const double r0[3], const double v0[3],
                                   const double aim[3], double a_T, double tof, double h, double tol_m,
                                   int max_iter, amigo_hopexec_burn_plan *out)
{
    c->a_T = a_T;
    amigo_field_cache_reset(&c->gc); /* every plan starts from a fresh linearisation: results independent of history */
    /* initial guess: constant effective gravity at r0 */
    double geff[3], U;
    amigo_status st = g_eff_at(&c->w, r0, geff, &U);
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
        st = plan_fly(c, h, r0, v0, wv, tof, y);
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

amigo_status amigo_hopexec_plan_burn(amigo_hopexec_planner *pl, const double r0_A_m[3], const double v0_A_mps[3],
                                     const double aim_A_m[3], double a_T_mps2, double tof_s, double h_s,
                                     double tol_m, int max_iter, amigo_hopexec_burn_plan *out)
{
    if (!pl || !r0_A_m || !v0_A_mps || !aim_A_m || !out) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r0_A_m) || !amigo_v3_isfinite(v0_A_mps) || !amigo_v3_isfinite(aim_A_m) ||
        !isfinite(a_T_mps2) || !isfinite(tof_s) || !isfinite(h_s) || !isfinite(tol_m))
        return AMIGO_ERR_NONFINITE;
    if (!(a_T_mps2 > 0) || !(tof_s > 0) || !(h_s > 0) || !(tol_m > 0) || max_iter < 1) return AMIGO_ERR_RANGE;
    amigo_hopexec_burn_plan res;
    amigo_status st = plan_burn_impl(pl, r0_A_m, v0_A_mps, aim_A_m, a_T_mps2, tof_s, h_s, tol_m, max_iter, &res);
    if (st < 0) return st;
    *out = res;
    return AMIGO_OK;
}

/* ================================================================== the executive */

struct amigo_hopexec {
    amigo_hopexec_params p;
    amigo_hopexec_world w;
    amigo_field_cache own_gc;
    amigo_field_cache *gc;
    amigo_hopexec_planner *pl;
    amigo_hopexec_event_fn ev;
    void *ev_user;
    amigo_seq_state sq;
    amigo_seq_output so;
    amigo_upright_state ups[2];
    /* route */
    size_t n_sites, k;
    double site[AMIGO_HOPEXEC_MAX_SITES][3];
    int corrections, aborts;
    /* current leg */
    int leg_valid, leg_is_site;
    double leg_target[3], aim[3], q_site[4], q_launch[4], burn_dir[3], tof_nom;
    int plan_ready, plan_failed;
    double burn_s, burn_t0;
    int liftoff_active, liftoffs;
    double liftoff_t0, liftoff_end_t, liftoff_dur, n_launch[3], q_AS_launch[4], t_replan;
    int touched, braking;
    double v_n;
    int land_stage, brake_events, trims;
    int up_phase, up_burning;  /* up-righting pop-up: 0 lift-off, 1 cancel (turn + pulsed burn), 2 landing */
    int up_reaims;             /* cancel re-aims so far */
    double up_rest_t0;         /* [s] since when the robot has been at rest in UPRIGHT (NAN: not) */
    double up_h[3];            /* [-] horizontal direction of the velocity the tipped lift-off left */
    /* sensed this step */
    double t, y_r[3], y_nav[3], y_v[3], y_q[4], y_w[3];
    int in_contact;
    double altitude_m, att_err, speed, rate, tilt, n_ground[3];
    int landed;
    amigo_hopexec_stats st;
};

static void emit(amigo_hopexec *x, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void emit(amigo_hopexec *x, const char *fmt, ...)
{
    if (!x->ev) return;
    char buf[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    x->ev(x->ev_user, x->t, buf);
}

amigo_hopexec_params amigo_hopexec_params_default(void)
{
    amigo_hopexec_params p;
    memset(&p, 0, sizeof p);
    p.seq = amigo_seq_params_default();
    p.upright = amigo_upright_params_default();
    p.dt_s = 0.5;
    p.h_rest_m = 0.0;
    p.a_T_mps2 = 0.0;
    p.max_hop_m = 80.0;
    p.cone_rad = 0.7;
    p.escape_fraction = 0.7;
    p.tof_factor = 2.0;
    p.popup_apex_s = 300.0;
    p.site_tolerance_m = 5.0;
    p.max_correction_hops = 2;
    p.upright_mode = 0;
    p.gravity_refresh_m = 0.5;
    p.hover_height_m = 10.0;
    p.aim_at_hover = 0;
    p.replan_near_s = 30.0;
    p.upright_flight_s = 350.0;
    p.upright_liftoff_max_s = 250.0;
    p.upright_cancel_rad = 50.0 * AMIGO_PI / 180.0;
    p.upright_align_rad = 0.1;
    p.upright_cancel_mps = 1e-3;
    p.upright_cancel_reaims = 0;
    p.upright_cancel_track_rad = 3.0 * AMIGO_PI / 180.0;
    p.touchdown_attitude_off = 1;
    return p;
}

amigo_status amigo_hopexec_params_validate(const amigo_hopexec_params *p)
{
    if (!p) return AMIGO_ERR_NULL;
    const double v[] = { p->dt_s, p->h_rest_m, p->a_T_mps2, p->max_hop_m, p->cone_rad, p->escape_fraction,
                         p->tof_factor, p->popup_apex_s, p->site_tolerance_m, p->gravity_refresh_m,
                         p->hover_height_m, p->replan_near_s, p->upright_flight_s, p->upright_liftoff_max_s,
                         p->upright_cancel_rad, p->upright_align_rad, p->upright_cancel_mps,
                         p->upright_cancel_track_rad };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
        if (!isfinite(v[i])) return AMIGO_ERR_NONFINITE;
    if (!(p->replan_near_s > 0)) return AMIGO_ERR_PARAM;
    if (!(p->upright_flight_s > 0) || !(p->upright_liftoff_max_s >= 10.0) || !(p->upright_cancel_rad > 0) ||
        !(p->upright_cancel_rad < 0.5 * AMIGO_PI) || !(p->upright_align_rad > 0) || !(p->upright_cancel_mps > 0) ||
        p->upright_cancel_reaims < 0 || !(p->upright_cancel_track_rad >= 0) || (p->touchdown_attitude_off != 0 && p->touchdown_attitude_off != 1))
        return AMIGO_ERR_PARAM;
    if (!(p->dt_s > 0) || !(p->h_rest_m > 0) || !(p->a_T_mps2 > 0) || !(p->max_hop_m > 0)) return AMIGO_ERR_PARAM;
    if (!(p->cone_rad > 0 && p->cone_rad <= 0.5 * AMIGO_PI)) return AMIGO_ERR_PARAM;
    if (!(p->escape_fraction > 0 && p->escape_fraction <= 1.0)) return AMIGO_ERR_PARAM;
    if (!(p->tof_factor > 0) || !(p->popup_apex_s > 0) || !(p->site_tolerance_m > 0)) return AMIGO_ERR_PARAM;
    if (p->max_correction_hops < 0 || (p->upright_mode != 0 && p->upright_mode != 1)) return AMIGO_ERR_PARAM;
    if (p->gravity_refresh_m < 0 || !(p->hover_height_m >= 0) || (p->aim_at_hover != 0 && p->aim_at_hover != 1))
        return AMIGO_ERR_PARAM;
    amigo_status st = amigo_seq_params_validate(&p->seq);
    if (st < 0) return st;
    return amigo_upright_params_validate(&p->upright);
}

amigo_status amigo_hopexec_create(const amigo_hopexec_params *p, const amigo_hopexec_world *world, size_t n_sites,
                                  const double sites_A_m[][3], amigo_hopexec **out)
{
    if (!p || !world || !out || (n_sites > 0 && !sites_A_m)) return AMIGO_ERR_NULL;
    if (!world->grav || !world->bvh) return AMIGO_ERR_NULL;
    if (!world_ok(world)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_hopexec_params_validate(p);
    if (st < 0) return st;
    if (n_sites > AMIGO_HOPEXEC_MAX_SITES) return AMIGO_ERR_RANGE;
    for (size_t k = 0; k < n_sites; ++k)
        if (!amigo_v3_isfinite(sites_A_m[k])) return AMIGO_ERR_NONFINITE;
    amigo_hopexec *x = calloc(1, sizeof *x);
    if (!x) return AMIGO_ERR_NOMEM;
    x->p = *p;
    x->w = *world;
    if (world->field_cache) x->gc = world->field_cache;
    else {
        st = gcache_init(&x->own_gc, world->grav, p->gravity_refresh_m);
        if (st < 0) { free(x); return st; }
        x->gc = &x->own_gc;
    }
    /* the planner: RK4 at 10 s (the plans pass their own step), its own linearised field re-anchored
     * every 2 m (a plan re-anchors from scratch: independent of history) */
    st = amigo_hopexec_planner_create(world, 10.0, 2.0, &x->pl);
    if (st < 0) { free(x); return st; }
    st = amigo_seq_init(&x->p.seq, &x->sq);
    if (st >= 0) st = amigo_upright_init(&x->p.upright, &x->ups[0]);
    if (st >= 0) st = amigo_upright_init(&x->p.upright, &x->ups[1]);
    if (st < 0) { amigo_hopexec_destroy(x); return st; }
    x->so.state = AMIGO_SEQ_IDLE;
    x->n_sites = n_sites;
    for (size_t k = 0; k < n_sites; ++k) {
        amigo_surface_point sp;
        st = amigo_surface_closest(world->bvh, sites_A_m[k], &sp);
        if (st < 0) { amigo_hopexec_destroy(x); return st; }
        amigo_v3_copy(x->site[k], sp.p_PO_A_m);
    }
    x->st.sites_planned = n_sites;
    x->liftoff_end_t = -INFINITY;
    x->t_replan = -INFINITY;
    x->up_rest_t0 = NAN;
    *out = x;
    return AMIGO_OK;
}

void amigo_hopexec_destroy(amigo_hopexec *x)
{
    if (!x) return;
    amigo_hopexec_planner_destroy(x->pl);
    free(x);
}

amigo_status amigo_hopexec_set_event_callback(amigo_hopexec *x, amigo_hopexec_event_fn fn, void *user)
{
    if (!x) return AMIGO_ERR_NULL;
    x->ev = fn;
    x->ev_user = user;
    return AMIGO_OK;
}

int amigo_hopexec_wants_plan(const amigo_hopexec *x)
{
    return x && x->sq.id == AMIGO_SEQ_PLAN && !x->plan_ready && !x->plan_failed;
}

/* ------------------------------------------------------------------ geometry helpers */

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

/* the current target attitude (NULL without one) */
static const double *target_q(const amigo_hopexec *x)
{
    if (x->leg_valid && x->so.target == AMIGO_SEQ_TGT_LAUNCH) return x->q_launch;
    if (x->leg_valid && x->so.target == AMIGO_SEQ_TGT_SITE) return x->q_site;
    return NULL;
}

/* sense: altitude, normal, speed, rate, tilt, attitude error to the current target */
static amigo_status sense(amigo_hopexec *x, const amigo_hopexec_input *in)
{
    amigo_surface_point sp;
    amigo_status st = amigo_surface_closest(x->w.bvh, in->r_BO_A_m, &sp);
    if (st < 0) return st;
    x->t = in->t_s;
    amigo_v3_copy(x->y_r, in->r_BO_A_m);
    amigo_v3_copy(x->y_nav, in->r_nav_A_m);
    amigo_v3_copy(x->y_v, in->v_BO_A_mps);
    memcpy(x->y_q, in->q_AB, sizeof x->y_q);
    amigo_v3_copy(x->y_w, in->omega_BA_B_radps);
    x->in_contact = in->in_contact != 0;
    x->altitude_m = sp.signed_distance_m;
    amigo_v3_copy(x->n_ground, sp.n_A);
    x->speed = amigo_v3_norm(x->y_v);
    x->rate = amigo_v3_norm(x->y_w);
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, x->y_q, zB);
    x->tilt = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(zA, sp.n_A))));
    const double *qt = target_q(x);
    x->att_err = qt ? att_error(qt, x->y_q) : 0.0;
    return AMIGO_OK;
}

/* local vertical (up = -effective gravity, unit) at the robot from the linearised field */
static int local_up(amigo_hopexec *x, double up[3], double *g_mag)
{
    amigo_field_sample fs;
    if (gcache_update(x->gc, x->y_r) < 0 || amigo_field_cache_eval(x->gc, x->y_r, &fs) < 0) return -1;
    double rho[3], wr[3], wwr[3];
    amigo_v3_sub(rho, x->y_r, x->w.r_CO_A_m);
    amigo_v3_cross(wr, x->w.omega_AN_A_radps, rho);
    amigo_v3_cross(wwr, x->w.omega_AN_A_radps, wr);
    amigo_v3_sub(up, wwr, fs.g_A_mps2);
    double g = amigo_v3_normalize(up);
    if (g_mag) *g_mag = g;
    return g > 0 ? 0 : -1;
}

/* [deg] slope under the robot: the local surface normal to the local vertical (telemetry) */
static double slope_deg(amigo_hopexec *x)
{
    double up[3];
    if (local_up(x, up, NULL) != 0) return NAN;
    return acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(up, x->n_ground)))) * 180.0 / AMIGO_PI;
}

/* ------------------------------------------------------------------ planning */

/* plan the next leg from the robot's rest position (its navigation belief) toward site k */
static void plan_leg(amigo_hopexec *x)
{
    const amigo_hopexec_params *P = &x->p;
    const double *xr = x->y_nav;
    amigo_surface_point cur, tgt;
    x->plan_ready = x->plan_failed = 0;
    if (amigo_surface_closest(x->w.bvh, xr, &cur) < 0) { x->plan_failed = 1; return; }
    const double *site = x->site[x->k];
    double d[3];
    amigo_v3_sub(d, site, cur.p_PO_A_m);
    double D = amigo_v3_norm(d);
    double goal[3];
    x->leg_is_site = 1;
    if (D > P->max_hop_m) {
        double nh = ceil(D / P->max_hop_m);
        amigo_v3_axpy(goal, cur.p_PO_A_m, 1.0 / nh, d);
        x->leg_is_site = 0;
    } else {
        amigo_v3_copy(goal, site);
    }
    double q_AS[4];
    if (amigo_surface_frame(x->w.bvh, goal, q_AS, &tgt) < 0) { x->plan_failed = 1; return; }
    amigo_v3_copy(x->leg_target, tgt.p_PO_A_m);
    memcpy(x->q_site, q_AS, sizeof q_AS);
    /* aim point: the rest point over the site, raised by the hover height when aim_at_hover (the
     * stage-0 braking stops the robot at the hover height: an arc aimed at the ground is cut there, short
     * of the site by the horizontal distance it would still have flown, metres on a shallow arc) */
    amigo_v3_axpy(x->aim, tgt.p_PO_A_m, P->h_rest_m, tgt.n_A);
    if (P->aim_at_hover && P->hover_height_m > 0) {
        /* the hover point is over the rest point along the local vertical (-effective gravity there), not
         * the facet normal: the final descent follows the vertical, and on a 20-30 deg facet a point 10 m
         * out along the normal is 3.5-5 m off the vertical through the site */
        double ge[3];
        if (g_eff_at(&x->w, x->aim, ge, NULL) < 0 || !(amigo_v3_normalize(ge) > 0)) { x->plan_failed = 1; return; }
        amigo_v3_axpy(x->aim, x->aim, -P->hover_height_m, ge);
    }
    amigo_v3_sub(d, x->aim, xr);
    D = amigo_v3_norm(d);
    double geff[3];
    if (g_eff_at(&x->w, xr, geff, NULL) < 0) { x->plan_failed = 1; return; }
    double g = amigo_v3_norm(geff);
    /* pop-up: lift-off burn along the resting body +z (~ the normal) sized so that the apex comes
     * popup_apex_s after the start: t_l a_T / g_n = popup_apex_s */
    double g_n = fmax(-amigo_v3_dot(geff, cur.n_A), 0.2 * g);
    x->liftoff_dur = fmin(fmax(P->popup_apex_s * g_n / P->a_T_mps2, 10.0), 600.0);
    double a_net = P->a_T_mps2 - g_n, v_l = a_net * x->liftoff_dur;
    double h_apex = 0.5 * a_net * x->liftoff_dur * x->liftoff_dur + v_l * v_l / (2.0 * g_n);
    amigo_v3_copy(x->n_launch, cur.n_A);
    double x_apex[3];
    amigo_v3_axpy(x_apex, xr, h_apex, cur.n_A);
    xr = x_apex;
    amigo_v3_sub(d, x->aim, xr);
    D = amigo_v3_norm(d);
    double f = P->tof_factor;
    /* nominal plan from rest at the predicted apex; the cone is checked on it, a steeper (longer) arc
     * tried when it is violated */
    double v0[3] = { 0, 0, 0 };
    for (int attempt = 0; attempt < 4; ++attempt, f *= 1.25) {
        double tof = f * sqrt(2.0 * fmax(D, 0.5) / g);
        amigo_hopexec_burn_plan bp;
        amigo_status st = plan_burn_impl(x->pl, xr, v0, x->aim, P->a_T_mps2, tof, 10.0, 0.25, 8, &bp);
        if (st < 0) {
            emit(x, "plan: leg to [%.2f, %.2f, %.2f] failed (%s), tof %.0f s", x->aim[0], x->aim[1], x->aim[2],
                 amigo_status_str(st), tof);
            continue;
        }
        double cone = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(bp.burn_dir_A, cur.n_A))));
        if (cone > P->cone_rad) continue;
        if (bp.speed_ratio > P->escape_fraction) {
            emit(x, "plan: refused, burn-end speed %.3f of the escape speed", bp.speed_ratio);
            break;
        }
        double q_AS0[4];
        amigo_surface_point sp0;
        if (amigo_surface_frame(x->w.bvh, xr, q_AS0, &sp0) < 0) break;
        launch_attitude(q_AS0, sp0.n_A, bp.burn_dir_A, x->q_launch);
        memcpy(x->q_AS_launch, q_AS0, sizeof q_AS0);
        amigo_v3_copy(x->burn_dir, bp.burn_dir_A);
        x->tof_nom = tof;
        x->leg_valid = 1;
        x->plan_ready = 1;
        emit(x, "plan: %s leg %.1f m to [%.2f, %.2f, %.2f], lift-off %.0f s to a %.1f m apex, nominal burn "
             "%.1f s at %.1f deg from the normal, coast %.0f s", x->leg_is_site ? "site" : "intermediate", D,
             x->leg_target[0], x->leg_target[1], x->leg_target[2], x->liftoff_dur, h_apex, bp.burn_s,
             cone * 180.0 / AMIGO_PI, tof);
        return;
    }
    x->plan_failed = 1;
}

/* during ORIENT after the lift-off: re-plan for the state predicted (ballistic) at the expected burn start,
 * tau = 10 s + attitude error / 2e-3 rad/s from now (the ASMC's mean slew rate), and move the launch
 * attitude there. As the robot turns, tau shrinks and the prediction converges on the actual burn state. */
static void replan_orient(amigo_hopexec *x)
{
    x->t_replan = x->t;
    double tau = 10.0 + x->att_err / 2e-3;
    double y[AMIGO_ORBIT_N_STM], zero[3] = { 0, 0, 0 };
    x->pl->a_T = x->p.a_T_mps2;
    amigo_field_cache_reset(&x->pl->gc);
    if (plan_fly(x->pl, 10.0, x->y_nav, x->y_v, zero, tau, y) < 0) return;
    amigo_hopexec_burn_plan bp;
    amigo_status st = plan_burn_impl(x->pl, y, y + 3, x->aim, x->p.a_T_mps2, x->tof_nom, 10.0, 0.25, 8, &bp);
    if (st < 0) return;
    double qn[4];
    launch_attitude(x->q_AS_launch, x->n_launch, bp.burn_dir_A, qn);
    /* hysteresis: move the target only when it changed by more than 0.5 deg */
    if (att_error(qn, x->q_launch) > 0.0087) memcpy(x->q_launch, qn, sizeof qn);
    amigo_v3_copy(x->burn_dir, bp.burn_dir_A);
}

/* at BURN entry: re-target from the actual state; the burn is flown along the actual body +z */
static void start_burn(amigo_hopexec *x)
{
    const double *v = x->y_v;
    amigo_hopexec_burn_plan bp;
    amigo_status st = plan_burn_impl(x->pl, x->y_nav, v, x->aim, x->p.a_T_mps2, x->tof_nom, 5.0, 0.05, 12, &bp);
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, x->y_q, zB);
    x->burn_t0 = x->t;
    x->st.hops++;
    if (st < 0) {
        emit(x, "burn: re-targeting failed (%s): no burn", amigo_status_str(st));
        x->burn_s = 0.0;
        return;
    }
    /* landing attitude (stage 0): site frame tilted toward -v_arrival (<= 25 deg) */
    {
        double q_AS[4];
        amigo_surface_point sp;
        if (amigo_surface_frame(x->w.bvh, x->leg_target, q_AS, &sp) >= 0)
            tilted_frame(q_AS, sp.n_A, bp.landing_v_A_mps, 25.0 * AMIGO_PI / 180.0, x->q_site);
    }
    double along = amigo_v3_dot(bp.dv_A_mps, zA);
    x->burn_s = fmax(0.0, along) / x->p.a_T_mps2;
    double off = acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(bp.burn_dir_A, zA))));
    emit(x, "hop %zu launched: burn %.1f s (dv %.4f m/s), body z %.2f deg off the re-targeted direction, "
         "altitude %.2f m, coast %.0f s", x->st.hops, x->burn_s, amigo_v3_norm(bp.dv_A_mps), off * 180.0 / AMIGO_PI,
         x->altitude_m, bp.tof_s);
}

/* ------------------------------------------------------------------ landing */

/* Landing in two braking stages (documented choice, see amigo_swarm/mission.h). Stage 0: the attitude is
 * the site frame tilted toward -v (the arrival direction); all nozzles fire when the robot is within the
 * braking distance of a hover height above the ground, until its speed is below 3 mm/s (this cancels
 * the horizontal velocity too). Stage 1: the target becomes the upright local surface frame; the robot
 * falls while it turns, then brakes again along the normal to touch down at ~6 mm/s on its four corners. */
static int brake_now(amigo_hopexec *x)
{
    const int stage1 = x->land_stage == 1;
    const double v_td = stage1 ? 0.001 : 0.003, h_stop = stage1 ? 0.0 : x->p.hover_height_m;
    const double a_T = x->p.a_T_mps2, dt = x->p.dt_s, h_rest = x->p.h_rest_m;
    double zB[3] = { 0, 0, 1 }, zA[3];
    amigo_q_rotate(zA, x->y_q, zB);
    /* stage 1 descends along the local vertical (thrust collinear with gravity: no drift on a slope) */
    double up[3], gmag = 0;
    const double *n = x->n_ground;
    if (stage1 && local_up(x, up, &gmag) == 0) n = up;
    x->v_n = amigo_v3_dot(x->y_v, n);
    double cosz = amigo_v3_dot(zA, n);
    if (!stage1) {
        /* stage 0: the thrust must oppose the velocity (within 35 deg, 50 deg on a trim); the vertical
         * distance covered while braking |v|^2 / (2 a) along v is compared with the height above hover;
         * a running stage-0 burn continues while the velocity has a component against the thrust */
        if (x->braking) return amigo_v3_dot(x->y_v, zA) < -v_td && x->speed > v_td;
        double sp = x->speed;
        if (!(sp > v_td)) return 0;
        double vhat[3];
        amigo_v3_scale(vhat, 1.0 / sp, x->y_v);
        double c_opp = -amigo_v3_dot(zA, vhat);
        if (c_opp < (x->trims > 0 ? 0.64 : 0.82)) return 0;
        if (!x->braking && x->trims > 0 && x->att_err > 0.05) return 0; /* trim: aligned first */
        if (!(x->v_n < -v_td)) return 0;
        amigo_field_sample fs0;
        if (gcache_update(x->gc, x->y_r) < 0 || amigo_field_cache_eval(x->gc, x->y_r, &fs0) < 0) return 0;
        double a_eff = a_T * c_opp - fmax(0.0, amigo_v3_dot(fs0.g_A_mps2, vhat));
        if (!(a_eff > 1e-6)) return 0;
        double d_vert = (sp * sp - v_td * v_td) / (2.0 * a_eff) * (-x->v_n / sp);
        double h0 = x->altitude_m - h_rest - h_stop;
        return h0 <= d_vert + 0.05 + fabs(x->v_n) * dt;
    }
    if (cosz < (x->altitude_m < 1.5 ? 0.94 : 0.866)) return 0;
    if (!(x->v_n < -v_td)) return 0;
    /* effective gravity from the linearised field (no polyhedron evaluation per step) */
    amigo_field_sample fs;
    if (gcache_update(x->gc, x->y_r) < 0 || amigo_field_cache_eval(x->gc, x->y_r, &fs) < 0) return 0;
    double rho[3], wr[3], wwr[3], geff[3];
    amigo_v3_sub(rho, x->y_r, x->w.r_CO_A_m);
    amigo_v3_cross(wr, x->w.omega_AN_A_radps, rho);
    amigo_v3_cross(wwr, x->w.omega_AN_A_radps, wr);
    amigo_v3_sub(geff, fs.g_A_mps2, wwr);
    double g_n = -amigo_v3_dot(geff, n);
    double a_net = a_T * cosz - g_n;
    if (!(a_net > 1e-6)) return 0;
    double h = x->altitude_m - h_rest - h_stop;
    double d_brake = (x->v_n * x->v_n - v_td * v_td) / (2.0 * a_net);
    return h <= d_brake + 0.05 + fabs(x->v_n) * dt;
}

/* Up-righting pop-up (upright_mode 0), a documented choice in three phases (amigo_swarm/mission.h):
 * - lift-off: all nozzles along the tipped body +z (the chip cannot turn the robot in contact: its
 *   1.5e-6 N m is below the gravity moment about a cube edge), sized by up_liftoff_size() for a ballistic
 *   flight of upright_flight_s after it, the time the ASMC needs to turn the robot (~1.2 rad at
 *   ~3e-3 rad/s);
 * - cancel (up_phase 1): a tipped lift-off also throws the robot sideways, a_T t_l sin(theta) (2-4 cm/s
 *   at theta ~ 40 deg, the rest on a cube edge and the sphere), mostly horizontal: the hop's stage-0
 *   brake (thrust within 35 deg of -v, descending) never fires on it and the robot came down sliding
 *   at 1.6-3 cm/s and tipped again. The target is the local vertical tilted by upright_cancel_rad
 *   against that horizontal velocity, fixed for the flight; all nozzles fire whenever the attitude is
 *   within upright_align_rad of it (1.5 x while firing; the ASMC re-aligns between pulses), until the
 *   horizontal velocity along its direction is below upright_cancel_mps; the direction follows the
 *   horizontal velocity (hysteresis upright_cancel_track_rad) while that is above 3 upright_cancel_mps:
 *   with a fixed direction 3.6-4.8 mm/s were left across it in the Monte Carlo, and a touchdown sliding
 *   at 3.9 mm/s tipped the robot again (its rate grew to 7e-3 rad/s about the leading edge). What is left across it
 *   (Coriolis, 2 omega v ~ 1e-5 m/s^2 over the flight, turns the velocity: up to 1 cm/s in the plant of
 *   test_hopexec) gets a new cancel attitude against it when above 3 upright_cancel_mps, at most
 *   upright_cancel_reaims times (default 0: in the full dynamics the chip's +z thrust while the ASMC turns
 *   the tilted robot to a new azimuth adds ~1 cm/s sideways, more than a 5 mm/s residual; default_swarm's
 *   amigo2 went 5 -> 13 -> 27 mm/s with 2 re-aims). The burn climbs too (a_T cos(angle) > g): more time for the landing;
 * - landing (up_phase 2): the hop's two-stage landing (brake_now) with the upright local-vertical
 *   attitude, to touchdown at ~1 mm/s. */
static double up_liftoff_size(amigo_hopexec *x)
{
    const amigo_hopexec_params *P = &x->p;
    double up[3], g = 0, zB[3] = { 0, 0, 1 }, zA[3];
    if (local_up(x, up, &g) != 0) return fmin(60.0, P->upright_liftoff_max_s);
    amigo_q_rotate(zA, x->y_q, zB);
    /* vertical net acceleration a_v of the lift-off; after t_l the CoM has v = a_v t_l and h = a_v t_l^2 / 2
     * and falls back in (v + sqrt(v^2 + 2 g h)) / g = k t_l (flat ground) */
    const double a_v = P->a_T_mps2 * amigo_v3_dot(zA, up) - g;
    if (!(a_v > 0.1 * g)) return P->upright_liftoff_max_s; /* hardly rises: the longest push */
    const double k = (a_v + sqrt(a_v * a_v + g * a_v)) / g;
    return fmin(fmax(P->upright_flight_s / k, 10.0), P->upright_liftoff_max_s);
}

/* the pop-up's targets (cancel and upright): the smallest rotation of the CURRENT attitude that puts body
 * +z along d (amigo_seq_launch_attitude): the yaw is left as it is, so the chip turns only body z (a
 * target with the surface frame's yaw asked for up to 180 deg more, about z); 0 on success */
static int up_target(amigo_hopexec *x, const double d[3])
{
    double q[4];
    if (amigo_seq_launch_attitude(x->y_q, d, q) < 0) return -1;
    memcpy(x->q_site, q, sizeof q);
    return 0;
}

/* the cancel attitude against the current horizontal velocity when it is above thr [m/s] (phase 1),
 * else the landing (phase 2) */
static void up_cancel_aim(amigo_hopexec *x, double thr)
{
    const amigo_hopexec_params *P = &x->p;
    double up[3], h[3];
    x->up_burning = 0;
    if (local_up(x, up, NULL) != 0) { x->up_phase = 2; return; }
    amigo_v3_axpy(h, x->y_v, -amigo_v3_dot(x->y_v, up), up);
    const double vh = amigo_v3_normalize(h);
    if (vh > thr) {
        double d[3];
        const double a = P->upright_cancel_rad;
        for (int k = 0; k < 3; ++k) d[k] = cos(a) * up[k] - sin(a) * h[k];
        amigo_v3_normalize(d);
        if (up_target(x, d) == 0) {
            amigo_v3_copy(x->up_h, h);
            x->up_phase = 1;
            emit(x, "up-righting pop-up: %.4f m/s horizontal to cancel, turning %.1f deg against it%s", vh,
                 a * 180.0 / AMIGO_PI, x->up_reaims > 0 ? " (re-aimed)" : "");
            return;
        }
    }
    x->up_phase = 2;
    (void)up_target(x, up); /* upright along the local vertical (failure: the target stays) */
    emit(x, "up-righting pop-up: %.4f m/s horizontal left, %.2f m altitude, turning upright for the landing", vh,
         x->altitude_m);
}

/* the pop-up's flight starts (end of its lift-off, or an attempt entered airborne) */
static void up_fall_start(amigo_hopexec *x)
{
    x->land_stage = 0; x->braking = 0; x->brake_events = 0; x->trims = 0;
    x->up_reaims = 0;
    up_cancel_aim(x, x->p.upright_cancel_mps);
}

/* the cancel phase, one step (airborne): 1 when all nozzles fire this step */
static int up_cancel_step(amigo_hopexec *x, int *asmc_reset)
{
    const amigo_hopexec_params *P = &x->p;
    double up[3], h[3];
    if (local_up(x, up, NULL) != 0) return 0;
    amigo_v3_axpy(h, x->y_v, -amigo_v3_dot(x->y_v, up), up);
    const double vh = amigo_v3_norm(h);
    if (P->upright_cancel_track_rad > 0 && vh > 3.0 * P->upright_cancel_mps) {
        /* follow the horizontal velocity's direction (what builds up across the burn: Coriolis, the
         * attitude's azimuth error) while it is above 3 upright_cancel_mps, with a hysteresis of
         * upright_cancel_track_rad; below that the direction is frozen (no flip as it goes to zero) */
        double hn[3], d[3];
        amigo_v3_scale(hn, 1.0 / vh, h);
        if (acos(fmax(-1.0, fmin(1.0, amigo_v3_dot(hn, x->up_h)))) > P->upright_cancel_track_rad) {
            const double a = P->upright_cancel_rad;
            for (int k = 0; k < 3; ++k) d[k] = cos(a) * up[k] - sin(a) * hn[k];
            amigo_v3_normalize(d);
            if (up_target(x, d) == 0) amigo_v3_copy(x->up_h, hn);
        }
    }
    const double along = amigo_v3_dot(h, x->up_h);
    if (along <= P->upright_cancel_mps) {
        /* cancelled along its direction: re-aim against what is left across it, or land */
        *asmc_reset = 1;
        const double thr = x->up_reaims < P->upright_cancel_reaims ? 3.0 * P->upright_cancel_mps : INFINITY;
        x->up_reaims++;
        up_cancel_aim(x, thr);
        return 0;
    }
    const double err = att_error(x->q_site, x->y_q);
    const double lim = x->up_burning ? 1.5 * P->upright_align_rad : P->upright_align_rad;
    const int fire = err <= lim;
    if (!fire && x->up_burning) *asmc_reset = 1; /* the ASMC resumes after a pulse */
    x->up_burning = fire;
    return fire;
}

/* the landing is final: landing error, site bookkeeping */
static void on_landed(amigo_hopexec *x)
{
    if (!x->leg_valid) return;
    amigo_surface_point sp;
    if (amigo_surface_closest(x->w.bvh, x->y_r, &sp) < 0) return;
    double d[3];
    amigo_v3_sub(d, sp.p_PO_A_m, x->leg_target);
    double e = amigo_v3_norm(d);
    if (x->st.n_landing < AMIGO_HOPEXEC_MAX_HOPS) x->st.landing_errors_m[x->st.n_landing++] = e;
    x->leg_valid = 0;
    x->landed = 1;
    double ds[3];
    amigo_v3_sub(ds, sp.p_PO_A_m, x->site[x->k]);
    double es = amigo_v3_norm(ds);
    if (es <= x->p.site_tolerance_m) {
        x->st.sites_reached++;
        emit(x, "site %zu reached: at rest %.2f m from it (landing error of the hop %.2f m)", x->k + 1, es, e);
        x->k++;
        x->corrections = 0;
        x->aborts = 0;
    } else if (!x->leg_is_site) {
        emit(x, "intermediate landing %.2f m from its aim point, %.1f m to go to site %zu", e, es, x->k + 1);
    } else if (x->corrections < x->p.max_correction_hops) {
        x->corrections++;
        emit(x, "site %zu missed by %.2f m: correction hop %d", x->k + 1, es, x->corrections);
    } else {
        emit(x, "site %zu missed by %.2f m after %d corrections: moving on", x->k + 1, es, x->corrections);
        x->k++;
        x->corrections = 0;
    }
}

/* ------------------------------------------------------------------ the step */

static int input_ok(const amigo_hopexec_input *in)
{
    if (!isfinite(in->t_s) || !isfinite(in->propellant_kg)) return 0;
    if (!amigo_v3_isfinite(in->r_BO_A_m) || !amigo_v3_isfinite(in->r_nav_A_m) || !amigo_v3_isfinite(in->v_BO_A_mps) ||
        !amigo_v3_isfinite(in->omega_BA_B_radps))
        return 0;
    for (int k = 0; k < 4; ++k)
        if (!isfinite(in->q_AB[k])) return 0;
    return 1;
}

amigo_status amigo_hopexec_step(amigo_hopexec *x, const amigo_hopexec_input *in, amigo_hopexec_output *out)
{
    if (!x || !in || !out) return AMIGO_ERR_NULL;
    if (!input_ok(in)) return AMIGO_ERR_NONFINITE;
    amigo_status st = sense(x, in);
    if (st < 0) return st;
    const amigo_hopexec_params *P = &x->p;
    const double t = in->t_s;
    amigo_hopexec_output o;
    memset(&o, 0, sizeof o);
    x->landed = 0;
    /* sequencer */
    if (amigo_hopexec_wants_plan(x)) plan_leg(x);
    amigo_seq_input si;
    memset(&si, 0, sizeof si);
    si.t_s = t;
    si.have_target = x->k < x->n_sites;
    si.plan_ready = x->plan_ready;
    si.plan_failed = x->plan_failed;
    si.att_error_rad = x->att_err;
    /* no launch during the lift-off burn */
    if (x->sq.id == AMIGO_SEQ_ORIENT && x->liftoff_active) si.att_error_rad = AMIGO_PI;
    si.rate_radps = x->rate;
    si.burn_done = x->sq.id == AMIGO_SEQ_BURN && (t - x->burn_t0) >= x->burn_s - 1e-9;
    si.in_contact = x->in_contact || in->contact_seen;
    si.speed_mps = x->speed;
    si.tilt_rad = x->tilt;
    si.propellant_kg = in->propellant_kg;
    amigo_seq_state_id prev = x->sq.id;
    st = amigo_seq_step(&P->seq, &x->sq, &si, &x->so);
    if (st < 0) return st;
    if (st == AMIGO_INFO_EVENT) {
        const amigo_seq_event *e = &x->so.event;
        o.event = 1;
        o.seq_event = *e;
        emit(x, "%s -> %s (%s)", amigo_seq_state_name(e->from), amigo_seq_state_name(e->to), amigo_seq_reason_name(e->reason));
        switch (e->to) {
        case AMIGO_SEQ_PLAN: x->plan_ready = x->plan_failed = 0; break;
        case AMIGO_SEQ_ORIENT:
            x->touched = 0;
            x->land_stage = 0;
            x->t_replan = -INFINITY;
            x->liftoff_active = 1;
            x->liftoff_t0 = t;
            x->liftoffs = 0;
            o.asmc_reset = 1;
            break;
        case AMIGO_SEQ_BURN: start_burn(x); x->touched = 0; x->land_stage = 0; x->brake_events = 0; x->trims = 0; break;
        case AMIGO_SEQ_TOUCHDOWN:
            if (!x->touched) emit(x, "touchdown at %.4f m/s, %.1f deg from the local normal (slope %.1f deg)", x->speed,
                                  x->tilt * 180.0 / AMIGO_PI, slope_deg(x));
            x->touched = 1;
            break;
        case AMIGO_SEQ_COAST: o.asmc_reset = 1; break;
        case AMIGO_SEQ_UPRIGHT:
            if (P->upright_mode == 1) { amigo_upright_reset(&P->upright, &x->ups[0]); amigo_upright_reset(&P->upright, &x->ups[1]); }
            x->touched = 0;
            x->st.uprighting_events++;
            emit(x, "up-righting %zu: tilt %.1f deg, %s", x->st.uprighting_events, x->tilt * 180.0 / AMIGO_PI,
                 x->in_contact ? "in contact" : "airborne");
            x->liftoff_active = x->in_contact; /* a retry while still airborne fires no new lift-off */
            x->liftoff_t0 = t;
            x->liftoffs = x->in_contact ? 0 : 1;
            x->land_stage = 0; x->braking = 0; x->brake_events = 0; x->trims = 0;
            x->up_phase = 0; x->up_burning = 0;
            if (P->upright_mode == 0) {
                if (x->in_contact) {
                    x->liftoff_dur = up_liftoff_size(x);
                    emit(x, "up-righting lift-off %.0f s along the tipped body z", x->liftoff_dur);
                } else {
                    up_fall_start(x);
                }
            }
            o.asmc_reset = 1;
            break;
        case AMIGO_SEQ_SCIENCE: on_landed(x); break;
        case AMIGO_SEQ_IDLE:
            if (prev == AMIGO_SEQ_PLAN) {
                emit(x, "site %zu dropped: no feasible plan", x->k + 1);
                x->k++;
            } else if (prev == AMIGO_SEQ_ORIENT) {
                if (++x->aborts > 2) { emit(x, "site %zu dropped after %d aborted launches", x->k + 1, x->aborts); x->k++; x->aborts = 0; }
            }
            break;
        case AMIGO_SEQ_DONE: x->st.done = 1; break;
        case AMIGO_SEQ_FAULT: x->st.failed = 1; break;
        default: break;
        }
        if (e->from == AMIGO_SEQ_TOUCHDOWN && e->to == AMIGO_SEQ_COAST) x->st.bounces++;
    }
    /* actuation */
    o.mode = AMIGO_ACTUATORS_MODE_OFF;
    int want_att = 0;
    const double *q_tgt = NULL;
    switch (x->so.actuation) {
    case AMIGO_SEQ_ACT_HOP_BURN:
        if (t - x->burn_t0 < x->burn_s - 1e-9) o.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
        break;
    case AMIGO_SEQ_ACT_ATTITUDE:
    case AMIGO_SEQ_ACT_UPRIGHT:
        if (x->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 1) {
            x->liftoff_active = 0;
            if (x->in_contact) { /* eq 47 controller per chip axis (upright.h), in contact */
                amigo_surface_point sp;
                if (amigo_surface_closest(x->w.bvh, x->y_r, &sp) >= 0) {
                    o.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
                    o.torque_direct = 1;
                    for (int ax = 0; ax < 2; ++ax) {
                        amigo_upright_input ui;
                        amigo_upright_output uo;
                        if (amigo_upright_input_from_3d(x->y_q, x->y_w, sp.n_A, ax, &ui) >= 0 &&
                            amigo_upright_step(&P->upright, &x->ups[ax], &ui, &uo) >= 0)
                            o.u_B_nm[ax] = uo.u_nm;
                    }
                }
                break;
            }
        }
        if (x->so.state == AMIGO_SEQ_ORIENT || (x->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 0)) {
            /* lift-off sub-phase (see amigo_swarm/mission.h); again when the robot came back down. In UPRIGHT
             * only from a rest held settle_hold_s (sequencer rest thresholds): a robot that lands upright
             * rocks and spins for minutes (up to 8e-3 rad/s) and its tilt swings past tilt_ok_rad; a
             * lift-off then, at 20 deg, threw it over (default_swarm Monte Carlo) */
            const int up_still = x->in_contact && x->speed <= P->seq.rest_speed_mps && x->rate <= P->seq.rest_rate_radps;
            if (x->so.state != AMIGO_SEQ_UPRIGHT || !up_still) x->up_rest_t0 = NAN;
            else if (isnan(x->up_rest_t0)) x->up_rest_t0 = t;
            const int up_rested = !isnan(x->up_rest_t0) && t - x->up_rest_t0 >= P->seq.settle_hold_s - 1e-9;
            if (!x->liftoff_active && x->in_contact && x->speed < 5e-3 && t - x->liftoff_end_t > 30.0 &&
                x->liftoffs < 4 &&
                (x->so.state == AMIGO_SEQ_ORIENT || (x->tilt > P->seq.tilt_ok_rad && up_rested))) {
                x->liftoff_active = 1;
                x->liftoff_t0 = t;
                x->touched = 0; x->land_stage = 0; x->braking = 0; x->brake_events = 0; x->trims = 0;
                x->up_phase = 0; x->up_burning = 0;
                if (x->so.state == AMIGO_SEQ_UPRIGHT) x->liftoff_dur = up_liftoff_size(x);
                emit(x, "down again before the %s: lift-off %d (tilt %.1f deg)",
                     x->so.state == AMIGO_SEQ_ORIENT ? "launch turn" : "up-righting", x->liftoffs + 1,
                     x->tilt * 180.0 / AMIGO_PI);
            }
            if (x->liftoff_active && t - x->liftoff_t0 >= x->liftoff_dur - 1e-9) {
                x->liftoff_active = 0;
                x->liftoff_end_t = t;
                x->liftoffs++;
                if (x->so.state == AMIGO_SEQ_UPRIGHT) { up_fall_start(x); o.asmc_reset = 1; }
            }
            if (x->liftoff_active) { o.mode = AMIGO_ACTUATORS_MODE_HOP_BURN; break; }
            /* re-plan every 30 s while turning, every replan_near_s once the attitude is within twice
             * the orient tolerance (the burn is then at most the hold away: a 30 s old prediction of a
             * rising pop-up is off by mm/s, degrees of the burn direction) */
            const double per = x->att_err < 2.0 * P->seq.orient_tol_rad ? P->replan_near_s : 30.0;
            if (x->so.state == AMIGO_SEQ_ORIENT && !x->in_contact && t - x->t_replan >= per - 1e-9) replan_orient(x);
        }
        /* up-righting pop-up (mode 0) after its lift-off (up_liftoff_size above): the cancel phase, then
         * the hop's landing (brake_now: stage 0 against the velocity, stage 1 the vertical descent to
         * ~1 mm/s). Once down the chip stays quiet (touched), as after a hop's touchdown; the sequencer's
         * attempt clock runs from that contact (sequencer.h). */
        const int up_fall = x->so.state == AMIGO_SEQ_UPRIGHT && P->upright_mode == 0 && !x->liftoff_active && x->liftoffs > 0;
        /* down = in contact now or a contact since the previous step (a bounce shorter than a step, as the
         * sequencer's touchdown): a pop-up bouncing between samples otherwise kept the ASMC, and the chip's
         * +z thrust near the weight held it hopping for 4000 s (itokawa_figure9, wheel on) */
        const int up_down = x->in_contact || in->contact_seen;
        if (up_fall && up_down && !x->touched)
            emit(x, "up-righting pop-up down at %.4f m/s, %.1f deg from the local normal (slope %.1f deg)", x->speed,
                 x->tilt * 180.0 / AMIGO_PI, slope_deg(x));
        if (up_fall && up_down) x->touched = 1;
        if (up_fall && !x->touched && x->up_phase == 1) {
            int rs = 0;
            const int fire = up_cancel_step(x, &rs);
            if (rs) o.asmc_reset = 1;
            if (fire) { o.mode = AMIGO_ACTUATORS_MODE_HOP_BURN; break; }
        }
        const int landing = (x->so.state == AMIGO_SEQ_COAST && x->leg_valid) || (up_fall && x->up_phase == 2);
        if (landing && !x->touched && brake_now(x)) {
            o.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
            if (!x->braking && x->brake_events < 2 * (x->land_stage + 1))
                emit(x, "braking stage %d from %.2f m altitude, descending at %.4f m/s, speed %.4f m/s", x->land_stage,
                     x->altitude_m, -x->v_n, x->speed);
            if (!x->braking) x->brake_events++;
            x->braking = 1;
            break;
        }
        if (x->braking && (x->so.state == AMIGO_SEQ_COAST || (up_fall && x->up_phase == 2))) {
            x->braking = 0;
            amigo_surface_point sp;
            double q_loc[4];
            if (x->land_stage == 0 && x->speed > 0.006 && x->trims < 2 && x->altitude_m > 6.0 &&
                amigo_surface_frame(x->w.bvh, x->y_r, q_loc, &sp) >= 0) {
                /* velocity left across the thrust: re-aim against it (up to 45 deg) and brake again */
                tilted_frame(q_loc, sp.n_A, x->y_v, 45.0 * AMIGO_PI / 180.0, x->q_site);
                x->trims++;
                o.asmc_reset = 1;
                emit(x, "braking trim %d: %.4f m/s left at %.2f m, re-aiming", x->trims, x->speed, x->altitude_m);
            } else if (x->land_stage == 0) {
                if (amigo_surface_frame(x->w.bvh, x->y_r, q_loc, &sp) >= 0) memcpy(x->q_site, q_loc, sizeof q_loc);
                x->land_stage = 1;
                o.asmc_reset = 1;
                double dh[3];
                amigo_v3_sub(dh, sp.p_PO_A_m, x->leg_target);
                emit(x, "hover at %.2f m, speed %.4f m/s, %.2f m from the landing target: turning upright for the final "
                     "descent", x->altitude_m, x->speed, amigo_v3_norm(dh));
            }
        }
        if (landing && !x->touched && x->land_stage == 1) {
            amigo_surface_point sp;
            double q_loc[4];
            double up[3];
            if (amigo_surface_frame(x->w.bvh, x->y_r, q_loc, &sp) >= 0 && local_up(x, up, NULL) == 0) {
                double q_vert[4];
                launch_attitude(q_loc, sp.n_A, up, q_vert); /* upright = along the local vertical */
                tilted_frame(q_vert, up, x->y_v, (x->altitude_m > 3.0 ? 15.0 : 3.0) * AMIGO_PI / 180.0, x->q_site);
            }
        }
        want_att = 1;
        if (x->so.target == AMIGO_SEQ_TGT_LAUNCH) q_tgt = x->q_launch;
        else q_tgt = x->q_site;
        if (x->so.state == AMIGO_SEQ_UPRIGHT && !(up_fall && !x->touched)) {
            amigo_surface_point sp;
            double q_loc[4];
            if (amigo_surface_frame(x->w.bvh, x->y_r, q_loc, &sp) >= 0) memcpy(x->q_site, q_loc, sizeof q_loc);
            q_tgt = x->q_site;
        }
        break;
    default: break;
    }
    /* ORIENT near the ground (came down before the launch turn): chip quiet, let it settle and lift off
     * again (firing in and out of contact only tumbles the robot along the ground) */
    if (want_att && x->so.state == AMIGO_SEQ_ORIENT && !x->liftoff_active && x->altitude_m < P->h_rest_m + 0.25) want_att = 0;
    if (q_tgt) {
        memcpy(o.q_AT, q_tgt, sizeof o.q_AT);
        o.have_target = 1;
    }
    /* after the first touchdown of a landing (hop or up-righting pop-up) no attitude control at all when
     * touchdown_attitude_off (default): the reaction wheel stores up to ~6e-5 N m s in flight (2.6 rad/s),
     * and the ASMC, fighting the contact's rates in the bounces, dumped it into the body at up to 1.1e-5
     * N m (7x the chip's torque) while the robot sat on an edge: itokawa_figure9's second hop touched down
     * at 1.5 mm/s, 9.5 deg from the normal, and rolled over onto its sphere in 300 s (body rate growing
     * at 1e-4 rad/s^2); default_swarm's amigo2 likewise. Without it neither tips (0 up-rightings). */
    if (want_att && x->touched && P->touchdown_attitude_off) want_att = 0;
    if (want_att && q_tgt && !x->in_contact) {
        o.attitude_active = 1;
        o.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
        /* after the first touchdown of a hop the chip stays quiet (touchdown_attitude_off 0: the wheel keeps
         * working): its +z thrust (up to 60 uN) is close to the robot's weight (40-90 uN) and would
         * prolong the bounces */
        o.xy_quiet = x->touched;
    }
    o.state = x->so.state;
    o.landed = x->landed;
    *out = o;
    return o.event ? AMIGO_INFO_EVENT : AMIGO_OK;
}

amigo_status amigo_hopexec_stats_get(const amigo_hopexec *x, amigo_hopexec_stats *out)
{
    if (!x || !out) return AMIGO_ERR_NULL;
    *out = x->st;
    return AMIGO_OK;
}

amigo_status amigo_hopexec_status_get(const amigo_hopexec *x, amigo_hopexec_status *out)
{
    if (!x || !out) return AMIGO_ERR_NULL;
    amigo_hopexec_status s;
    memset(&s, 0, sizeof s);
    s.state = x->sq.id;
    s.altitude_m = x->altitude_m;
    s.speed_mps = x->speed;
    s.rate_radps = x->rate;
    s.tilt_rad = x->tilt;
    s.att_error_rad = x->att_err;
    const double *qt = target_q(x);
    s.have_target = qt != NULL;
    if (qt) memcpy(s.q_AT, qt, sizeof s.q_AT);
    else amigo_q_identity(s.q_AT);
    s.site_index = x->k;
    s.braking = x->braking;
    s.land_stage = x->land_stage;
    *out = s;
    return AMIGO_OK;
}

amigo_status amigo_hopexec_route(const amigo_hopexec *x, size_t *n_sites, double sites_A_m[][3])
{
    if (!x || !n_sites || !sites_A_m) return AMIGO_ERR_NULL;
    *n_sites = x->n_sites;
    for (size_t k = 0; k < x->n_sites; ++k) amigo_v3_copy(sites_A_m[k], x->site[k]);
    return AMIGO_OK;
}
