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
#include "amigo_gnc/hopexec.h"
#include "amigo_gnc/sequencer.h"
#include "amigo_gnc/upright.h"
#include "amigo_swarm/coord.h"
#include "amigo_swarm/link_budget.h"
#include "amigo_swarm/tracker.h"
#include "amigo_swarm/tracking.h"
#include "amigo_swarm/swarm_rng.h"

/* ================================================================== gravity cache */

/* The robots' linearised field: the executive's (amigo_hopexec_field_cache_init: the core Taylor cache,
 * re-anchored when the robot moved more than gravity_refresh_m), shared by the robot's dynamics and its
 * executive. */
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

/* the executive's view of the world (gc: a field cache shared with the robot's dynamics, or NULL) */
static amigo_hopexec_world world_of(const amigo_mission_world *w, amigo_field_cache *gc)
{
    amigo_hopexec_world hw;
    memset(&hw, 0, sizeof hw);
    hw.grav = w->grav;
    hw.bvh = w->bvh;
    amigo_v3_copy(hw.omega_AN_A_radps, w->omega_AN_A);
    amigo_v3_copy(hw.r_CO_A_m, w->com_A_m);
    hw.field_cache = gc;
    return hw;
}

void amigo_mission_world_destroy(amigo_mission_world *w)
{
    if (!w) return;
    amigo_bvh_destroy(w->bvh);
    amigo_polygrav_destroy(w->grav);
    free(w);
}

/* effective gravity (gravity + centrifugal) at r: the executive's */
static amigo_status g_eff_at(const amigo_mission_world *w, const double r[3], double geff[3], double *U)
{
    amigo_hopexec_world hw = world_of(w, NULL);
    return amigo_hopexec_g_eff(&hw, r, geff, U);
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

/* the runner's burn re-targeting is the executive's (amigo_gnc hopexec.h) */
amigo_status amigo_mission_plan_burn(const amigo_mission_world *w, const double r0[3], const double v0[3],
                                     const double aim[3], double a_T, double tof_s, double h_s, double refresh_m,
                                     amigo_mission_burn_plan *out)
{
    if (!w || !r0 || !v0 || !aim || !out) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r0) || !amigo_v3_isfinite(v0) || !amigo_v3_isfinite(aim) || !isfinite(a_T) ||
        !isfinite(tof_s) || !isfinite(h_s) || !isfinite(refresh_m))
        return AMIGO_ERR_NONFINITE;
    if (!(a_T > 0) || !(tof_s > 0) || !(h_s > 0) || refresh_m < 0) return AMIGO_ERR_RANGE;
    amigo_hopexec_world hw = world_of(w, NULL);
    amigo_hopexec_planner *pl = NULL;
    amigo_status st = amigo_hopexec_planner_create(&hw, h_s, refresh_m, &pl);
    amigo_hopexec_burn_plan res;
    if (st >= 0) st = amigo_hopexec_plan_burn(pl, r0, v0, aim, a_T, tof_s, h_s, 0.02, 12, &res);
    amigo_hopexec_planner_destroy(pl);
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
    amigo_upright_params upp;
    amigo_hopexec *x;          /* the robot's on-board executive (amigo_gnc hopexec.h) */
    amigo_hopexec_output xo;   /* its last command */
    double y[AMIGO_ROBOT_NY];
    amigo_ode *fine, *coarse;
    /* route as given (scenario sites or assigned pool sites; the executive projects them onto the mesh) */
    size_t n_sites;
    double site[AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL][3];
    /* sensing */
    int in_contact, contact_seen;
    double a_T;    /* [m/s^2] burn acceleration of this robot (6 nozzles with a failed one: symmetric set) */
    int stuck;     /* nozzle stuck closed (dispersion), -1 none */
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
    amigo_hopexec_planner *plan; /* site-pool costs */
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

/* the executive's event texts, as the runner's events of this robot */
static void exec_event(void *user, double t_s, const char *text)
{
    const mrobot *r = (const mrobot *)user;
    if (r->m->ev) r->m->ev(r->m->user, t_s, r->index, text);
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

static void omega_BA(const mrobot *r, double w_BA_B[3])
{
    double wA_B[3];
    amigo_q_rotate_inv(wA_B, r->y + AMIGO_ROBOT_Y_Q, r->rw.omega_AN_A_radps);
    amigo_v3_sub(w_BA_B, r->y + AMIGO_ROBOT_Y_W, wA_B);
}

/* sense: the contact flag (the executive senses the rest itself from the state) */
static amigo_status sense(amigo_mission *m, mrobot *r)
{
    const double *y = r->y;
    /* contact: evaluate with the terrain */
    amigo_robot_world rw = r->rw;
    rw.terrain = m->w->bvh;
    (void)gcache_update(&r->gc, y + AMIGO_ROBOT_Y_R);
    double ydot[AMIGO_ROBOT_NY];
    amigo_robot_output diag;
    amigo_robot_input u0 = amigo_robot_input_zero();
    amigo_status st = amigo_robot_deriv(&r->p, &rw, &u0, y, ydot, &diag);
    if (st < 0) return st;
    r->in_contact = diag.contact.n_active > 0;
    return AMIGO_OK;
}

static double robot_altitude(const mrobot *r)
{
    amigo_hopexec_status xs;
    return r->x && amigo_hopexec_status_get(r->x, &xs) >= 0 ? xs.altitude_m : 0.0;
}

/* minimum clearance of the corners and the sphere to the terrain */
static double clearance(const amigo_mission *m, const mrobot *r)
{
    double best = INFINITY;
    /* far from the ground: the CoM altitude minus the robot's bounding radius is a lower bound */
    const amigo_contact_shape *gb = &r->p.contact_shape;
    double rb = amigo_v3_norm(gb->r_sphere_B_m) + gb->sphere_radius_m;
    for (size_t k = 0; k < gb->n_corners; ++k) rb = fmax(rb, amigo_v3_norm(gb->r_corner_B_m[k]));
    const double alt = robot_altitude(r);
    if (alt - rb > 0.5) return alt - rb;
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
    amigo_hopexec_status xs;
    memset(&xs, 0, sizeof xs);
    if (r->x) (void)amigo_hopexec_status_get(r->x, &xs);
    s->t_s = t;
    amigo_v3_copy(s->r_BO_A_m, r->y + AMIGO_ROBOT_Y_R);
    amigo_v3_copy(s->v_BO_A_mps, r->y + AMIGO_ROBOT_Y_V);
    memcpy(s->q_AB, r->y + AMIGO_ROBOT_Y_Q, sizeof s->q_AB);
    omega_BA(r, s->omega_BA_B_radps);
    amigo_v3_copy(s->u_B_nm, r->u_cmd);
    s->wheel_speed_radps = r->y[AMIGO_ROBOT_Y_WHEEL];
    s->propellant_used_kg = r->as.propellant_used_kg;
    s->att_error_rad = xs.att_error_rad;
    amigo_q_identity(s->q_TB);
    if (xs.have_target) {
        double qc[4];
        amigo_q_conj(qc, xs.q_AT);
        amigo_q_mul(s->q_TB, qc, r->y + AMIGO_ROBOT_Y_Q);
        if (s->q_TB[3] < 0) for (int k = 0; k < 4; ++k) s->q_TB[k] = -s->q_TB[k];
    }
    s->altitude_m = xs.altitude_m;
    s->mode = (int)xs.state;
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

/* the executive's bookkeeping into the runner's statistics */
static void stats_sync(mrobot *r)
{
    amigo_hopexec_stats xs;
    if (amigo_hopexec_stats_get(r->x, &xs) < 0) return;
    r->st.sites_reached = xs.sites_reached;
    r->st.hops = xs.hops;
    r->st.n_landing = xs.n_landing < AMIGO_MISSION_MAX_HOPS ? xs.n_landing : AMIGO_MISSION_MAX_HOPS;
    for (size_t k = 0; k < r->st.n_landing; ++k) r->st.landing_errors_m[k] = xs.landing_errors_m[k];
    r->st.uprighting_events = xs.uprighting_events;
    r->st.bounces = xs.bounces;
    r->st.done = xs.done;
    r->st.failed = r->st.failed || xs.failed;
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
    /* the on-board executive: navigation belief refreshed before it plans */
    if (amigo_hopexec_wants_plan(r->x)) navigation_fix(m, r);
    amigo_hopexec_input xin;
    memset(&xin, 0, sizeof xin);
    xin.t_s = t;
    amigo_v3_copy(xin.r_BO_A_m, r->y + AMIGO_ROBOT_Y_R);
    double xbuf[3];
    amigo_v3_copy(xin.r_nav_A_m, belief_r(r, xbuf));
    amigo_v3_copy(xin.v_BO_A_mps, r->y + AMIGO_ROBOT_Y_V);
    memcpy(xin.q_AB, r->y + AMIGO_ROBOT_Y_Q, sizeof xin.q_AB);
    omega_BA(r, xin.omega_BA_B_radps);
    xin.in_contact = r->in_contact;
    xin.contact_seen = r->contact_seen;
    r->contact_seen = 0;
    xin.propellant_kg = r->as.propellant_kg;
    amigo_hopexec_output *xo = &r->xo;
    st = amigo_hopexec_step(r->x, &xin, xo);
    if (st < 0) return st;
    stats_sync(r);
    if (xo->event) {
        r->sleeping = 0;
        if (xo->seq_event.to == AMIGO_SEQ_ORIENT) {
            int adm = 0;
            m->cmd_sent[r->index]++;
            if (amigo_link_budget_request(&m->lbp, &m->lb[2 * r->index + 1], t, AMIGO_MISSION_COMMAND_BYTES, &adm) >= 0 && adm)
                m->cmd_recv[r->index]++;
        }
    }
    if (xo->landed) r->nav_rest_t = t;
    /* actuation: the executive's command, the ASMC in process */
    amigo_actuators_command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.t_s = t;
    cmd.mode = xo->attitude_active ? AMIGO_ACTUATORS_MODE_OFF : xo->mode;
    amigo_v3_set(r->u_cmd, 0, 0, 0);
    if (xo->asmc_reset) amigo_asmc_reset(&r->cp, &r->cs);
    if (xo->torque_direct) {
        cmd.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
        amigo_v3_copy(cmd.u_B_nm, xo->u_B_nm);
        amigo_v3_copy(r->u_cmd, cmd.u_B_nm);
    } else if (xo->attitude_active) {
        amigo_asmc_input ai;
        memcpy(ai.q_RB, r->y + AMIGO_ROBOT_Y_Q, sizeof ai.q_RB);
        omega_BA(r, ai.omega_BR_B);
        memcpy(ai.q_RT, xo->q_AT, sizeof ai.q_RT);
        amigo_asmc_output ao;
        if (amigo_asmc_step(&r->cp, &r->cs, &ai, &ao) >= 0) {
            cmd.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
            amigo_v3_copy(cmd.u_B_nm, ao.u_B);
            if (xo->xy_quiet) cmd.u_B_nm[0] = cmd.u_B_nm[1] = 0.0;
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
    amigo_hopexec_status xs;
    st = amigo_hopexec_status_get(r->x, &xs);
    if (st < 0) return st;
    const amigo_seq_state_id sid = xo->state;
    int restful = (sid == AMIGO_SEQ_SCIENCE || sid == AMIGO_SEQ_IDLE || sid == AMIGO_SEQ_PLAN || sid == AMIGO_SEQ_DONE ||
                   sid == AMIGO_SEQ_FAULT);
    if (restful && !firing && aout.wheel_torque_nm == 0.0 && r->in_contact && xs.speed_mps < 1e-4 && xs.rate_radps < 1e-4)
        r->sleeping = 1;
    if (firing || aout.wheel_torque_nm != 0.0) r->sleeping = 0;
    if (r->sleeping) return AMIGO_OK;

    /* integrate one outer step */
    double c = clearance(m, r);
    double vmax = xs.speed_mps + xs.rate_radps * 1.2;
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
    amigo_hopexec_status xs;
    int mode = r->x && amigo_hopexec_status_get(r->x, &xs) >= 0 ? (int)xs.state : -1;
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
        if (amigo_hopexec_plan_burn(m->plan, x, v0, aim, r->a_T, tof, 10.0, 0.25, 8, &bp) < 0) continue;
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
            amigo_v3_copy(r->site[r->n_sites++], sc->pool_A_m[pl->route[i][j]]); /* the executive projects them */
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
    {
        amigo_hopexec_world hw = world_of(w, NULL);
        st = amigo_hopexec_planner_create(&hw, 10.0, 2.0, &m->plan);
    }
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
        r->sqp = amigo_seq_params_default();
        r->sqp.science_dwell_s = P->dwell_s;
        r->sqp.tilt_max_rad = P->upright_tilt_rad;
        r->sqp.tilt_ok_rad = P->upright_ok_rad; /* scenario.h: 0.35 rad by default (was min(0.1, tilt_max)) */
        /* gravity and world */
        st = amigo_hopexec_field_cache_init(w->grav, P->gravity_refresh_m, &r->gc);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: robot %s gravity cache", sr->name); }
        r->rw.gravity = P->gravity_refresh_m > 0 ? amigo_field_cache_field(&r->gc) : r->gc.exact;
        r->rw.terrain = w->bvh;
        amigo_v3_copy(r->rw.omega_AN_A_radps, w->omega_AN_A);
        amigo_v3_copy(r->rw.r_CO_A_m, w->com_A_m);
        /* route */
        if (sc->n_pool == 0) {
            r->n_sites = sr->n_sites;
            for (size_t k = 0; k < sr->n_sites; ++k) amigo_v3_copy(r->site[k], sr->sites_A_m[k]); /* the executive projects them */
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
        r->nav_fix_t = -INFINITY;
        r->nav_rest_t = 0.0;
    }
    /* site pool: assigned once the robots exist (the hop cost needs their burn acceleration and rest height) */
    if (sc->n_pool > 0) {
        st = plan_pool(w, m);
        if (st < 0) { amigo_mission_destroy(m); return amigo_errbuf_set(err, st, "mission: site assignment failed"); }
        for (size_t i = 0; i < m->n; ++i) m->r[i].st.sites_planned = m->r[i].n_sites;
    }
    /* the robots' on-board executives (amigo_gnc hopexec.h) with their routes; each shares its robot's
     * linearised field with the dynamics */
    for (size_t i = 0; i < m->n; ++i) {
        mrobot *r = &m->r[i];
        amigo_hopexec_params xp = amigo_hopexec_params_default();
        xp.seq = r->sqp;
        xp.upright = r->upp;
        xp.dt_s = P->dt_s;
        xp.h_rest_m = m->h_rest;
        xp.a_T_mps2 = r->a_T;
        xp.max_hop_m = P->max_hop_m;
        xp.cone_rad = P->cone_rad;
        xp.escape_fraction = P->escape_fraction;
        xp.tof_factor = P->tof_factor;
        xp.popup_apex_s = P->popup_apex_s;
        xp.site_tolerance_m = P->site_tolerance_m;
        xp.max_correction_hops = P->max_correction_hops;
        xp.upright_mode = P->upright_mode;
        xp.gravity_refresh_m = P->gravity_refresh_m;
        amigo_hopexec_world hw = world_of(w, &r->gc);
        st = amigo_hopexec_create(&xp, &hw, r->n_sites, (const double(*)[3])r->site, &r->x);
        if (st < 0) {
            amigo_mission_destroy(m);
            return amigo_errbuf_set(err, st, "mission: robot %s executive (%s)", sc->robots[i].name, amigo_status_str(st));
        }
        amigo_hopexec_set_event_callback(r->x, exec_event, r);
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
        amigo_hopexec_destroy(m->r[i].x);
    }
    amigo_hopexec_planner_destroy(m->plan);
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
            if (!r->st.done && !r->st.failed) { amigo_hopexec_status xs; amigo_seq_state_id sid = amigo_hopexec_status_get(r->x, &xs) >= 0 ? xs.state : AMIGO_SEQ_IDLE;
                emit(m, i, "time limit reached in state %s", amigo_seq_state_name(sid)); }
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
    return amigo_hopexec_route(m->r[i].x, n_sites, sites_A_m);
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
