/* Unit tests of hopexec.h (the on-board hop executive).
 *
 * References:
 * - Closed loop against an independent, deliberately simple plant written here: translational motion
 *   of the CoM in the rotating asteroid frame (eq 1: exact polyhedral gravity of the coarse 1622-face
 *   Itokawa, Coriolis and centrifugal terms), semi-implicit Euler at 0.05 s; thrust a_T along body +z
 *   whenever the command is HOP_BURN; an attitude loop that turns the body toward the commanded
 *   target at 2e-3 rad/s (the ASMC's mean slew rate, which the executive assumes) whenever the
 *   executive runs the attitude controller; a fully inelastic ground
 *   (below the rest height the CoM is put back on it, the velocity zeroed, the contact flag set, and
 *   the cube comes to rest flat on the facet: the smallest rotation of body +z onto its normal). In
 *   that plant the executive must fly IDLE -> PLAN -> ORIENT -> BURN -> COAST -> TOUCHDOWN -> SETTLE ->
 *   SCIENCE -> ... -> DONE over a two-site route and book both sites with one hop each. Tolerance: the
 *   landing error must be below 2.5 m (the site tolerance, 5 m, is the mission's pass criterion): the
 *   burn is re-targeted from the actual state to 0.05 m and flown within 0.3 deg (tight launch
 *   tolerance: this plant's attitude converges exactly), the arc is aimed at the hover point over the
 *   site, and the last ~650 s fall from the 10 m hover height drifts under the Coriolis acceleration
 *   2 omega v (omega 1.44e-4 rad/s, v <= 3 cm/s): 0.5 (8.6e-6) 650^2 = 1.8 m at most (the stage-1
 *   target tilt against the velocity takes some of it back); 2.5 m adds the re-targeting and hover
 *   residuals. A sign error in the braking, the burn direction or the hover geometry misses by metres
 *   to tens of metres (the former aim at the rest point, cut by the hover stop, missed by 6 m here).
 * - Up-righting pop-up (upright_mode 0) in the same plant with a tipping ground: the first touchdown comes to
 *   rest tipped (body +z 40 deg from the facet normal, the rest on a cube edge and the sphere), and any
 *   touchdown of the up-righting sliding faster than 1 cm/s across the ground also rests tipped (in the
 *   full dynamics a cube landing at 1.6-3 cm/s sideways tipped over again; the rule is not applied to
 *   hop landings, which this test does not judge: with the pop-up's drift the correction hop is short
 *   and its 10 m hover braking in this plant sometimes leaves 2 cm/s). The executive must right the robot with
 *   ONE pop-up (no second tipped rest: the lift-off along the tipped body +z throws the robot sideways at
 *   3-4 cm/s, which the pop-up must cancel before touchdown) and still reach the site (correction hops
 *   allowed). The plant's attitude loop turns at 4.5e-3 rad/s here, the ASMC's mean rate measured in
 *   the full dynamics on this manoeuvre (1.36 rad in 300 s, itokawa_figure9); the pop-up is sized for a
 *   700 s flight because this plant has no chip thrust while turning (in the full dynamics the chip's +z
 *   thrust lengthens the flight: the 350 s default). The former pop-up (no cancel) came down at
 *   1.6 cm/s sideways and tipped again.
 * - touchdown_attitude_off: the plant bounces the first touchdown off along the normal at 2 mm/s; in that
 *   flight the attitude controller must be off (default) or, with 0, on with the chip's x/y quiet on every
 *   step but the bounce's first and last (exact property of the output, no tolerance).
 * - Negative statuses of every public function (NULL, NaN, out-of-range parameters, too many sites).
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/hopexec.h"

typedef struct world {
    amigo_shape s;
    amigo_polygrav *g;
    amigo_bvh *b;
    amigo_hopexec_world hw;
} world;

static void world_load(world *w)
{
    memset(w, 0, sizeof *w);
    const amigo_body_info *bi = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(bi);
    ck_assert_int_eq(amigo_body_load_shape(bi, NULL, &w->s, NULL), AMIGO_OK);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&w->s, bi->gm_m3s2, &rho), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_create(&w->s, rho, &w->g), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_create(&w->s, &w->b), AMIGO_OK);
    w->hw.grav = w->g;
    w->hw.bvh = w->b;
    amigo_v3_set(w->hw.omega_AN_A_radps, 0, 0, 2.0 * AMIGO_PI / bi->period_s);
    amigo_v3_set(w->hw.r_CO_A_m, 0, 0, 0);
    w->hw.field_cache = NULL;
}

static void world_free(world *w)
{
    amigo_bvh_destroy(w->b);
    amigo_polygrav_destroy(w->g);
    amigo_shape_free(&w->s);
}

static amigo_hopexec_params test_params(void)
{
    amigo_hopexec_params p = amigo_hopexec_params_default();
    p.h_rest_m = 0.15;                  /* URDF: lowest cube corner 0.15 m below the CoM (about) */
    p.a_T_mps2 = 8.0 * 30e-6 / 1.065;   /* 8 nozzles of 30 uN on the 1.065 kg robot */
    p.seq.science_dwell_s = 20.0;
    p.seq.tilt_max_rad = 0.6;           /* the scenarios' upright_tilt_rad */
    /* the plant's attitude converges exactly: a tight launch tolerance (the default 0.05 rad suits the
     * ASMC's 0.02 rad limit band; 2.9 deg of burn direction error miss by metres over a 1000 s coast) */
    p.seq.orient_tol_rad = 0.005;
    return p;
}

static int n_events;
static void on_event(void *user, double t_s, const char *text)
{
    ck_assert_ptr_nonnull(text);
    ck_assert_uint_gt(strlen(text), 0);
    ++*(int *)user;
    if (getenv("HOPEXEC_TEST_VERBOSE")) fprintf(stderr, "%8.1f %s\n", t_s, text);
}

/* the attitude loop of the plant: the body turns toward the target at the ASMC's mean slew rate (the
 * rate the executive assumes when it predicts the burn start, hopexec.c replan_orient) */
#define SLEW_RATE_RADPS 2e-3
static void slew(double q[4], const double q_T[4], double max_angle)
{
    double qc[4], e[4];
    amigo_q_conj(qc, q);
    amigo_q_mul(e, qc, q_T); /* body -> target, body frame */
    if (e[3] < 0) for (int k = 0; k < 4; ++k) e[k] = -e[k];
    double sv = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double ang = 2.0 * atan2(sv, e[3]);
    if (ang <= max_angle || !(sv > 1e-15)) { memcpy(q, q_T, 4 * sizeof(double)); return; }
    double a = 0.5 * max_angle, dq[4] = { e[0] / sv * sin(a), e[1] / sv * sin(a), e[2] / sv * sin(a), cos(a) }, qn[4];
    amigo_q_mul(qn, q, dq);
    amigo_q_normalize(qn);
    memcpy(q, qn, sizeof qn);
}

/* a cube coming to rest on a facet lies flat on it: the smallest rotation taking body +z onto n */
static void settle_flat(double q[4], const double n[3])
{
    double zB[3] = { 0, 0, 1 }, z[3], ax[3];
    amigo_q_rotate(z, q, zB);
    amigo_v3_cross(ax, z, n);
    double s = amigo_v3_norm(ax), c = amigo_v3_dot(z, n);
    if (!(s > 1e-12)) return;
    double ang = atan2(s, c), qr[4], qn[4];
    amigo_v3_scale(ax, sin(0.5 * ang) / s, ax);
    qr[0] = ax[0]; qr[1] = ax[1]; qr[2] = ax[2]; qr[3] = cos(0.5 * ang);
    amigo_q_mul(qn, qr, q);
    amigo_q_normalize(qn);
    memcpy(q, qn, sizeof qn);
}

/* options and records of the plant (file header) */
typedef struct plant {
    double slew_radps;     /* [rad/s] attitude loop rate */
    int tip_landing;       /* [-] the touchdown (1-based) that comes to rest tipped, 0: none */
    double tip_rad;        /* [rad] tipped rest: body +z this far from the facet normal */
    double tip_speed_mps;  /* [m/s] an up-righting touchdown sliding faster than this also rests tipped, 0: never */
    int touchdowns;        /* out: touchdowns (contact 0 -> 1) */
    int tipped_rests;      /* out: touchdowns that came to rest tipped */
    double max_vt_mps;     /* out: [m/s] tangential speed of the first touchdown after the first tipped rest */
    double bounce_mps;     /* [m/s] the first touchdown of the route bounces off along the normal at this, 0: none */
    int bouncing;          /* state: in that bounce's flight */
    int bounce_steps;      /* out: steps flown in it */
    int bounce_att_steps;  /* out: ... with the attitude controller commanded on */
    int bounce_xy_loud;    /* out: ... with it on and the chip's x/y not quiet */
} plant;

/* a tipped rest: body +z turned (in the plane of z and n) to lie ang from n */
static void settle_tipped(double q[4], const double n[3], double ang)
{
    double zB[3] = { 0, 0, 1 }, z[3], ax[3], t[3], zt[3];
    amigo_q_rotate(z, q, zB);
    amigo_v3_cross(ax, n, z);
    if (!(amigo_v3_normalize(ax) > 1e-6)) {
        double ex[3] = { 1, 0, 0 };
        amigo_v3_cross(ax, n, ex);
        amigo_v3_normalize(ax);
    }
    amigo_v3_cross(t, ax, n); /* unit, along z's tangential part */
    for (int k = 0; k < 3; ++k) zt[k] = cos(ang) * n[k] + sin(ang) * t[k];
    double c[3];
    amigo_v3_cross(c, z, zt);
    double s = amigo_v3_norm(c), cc = amigo_v3_dot(z, zt);
    if (!(s > 1e-12)) return;
    double a = atan2(s, cc), qr[4], qn[4];
    amigo_v3_scale(c, sin(0.5 * a) / s, c);
    qr[0] = c[0]; qr[1] = c[1]; qr[2] = c[2]; qr[3] = cos(0.5 * a);
    amigo_q_mul(qn, qr, q);
    amigo_q_normalize(qn);
    memcpy(q, qn, sizeof qn);
}

static amigo_seq_state_id fly_plant(const world *w, const amigo_hopexec_params *p, size_t n_sites, double sites[][3],
                                    const double start[3], double t_max, amigo_hopexec_stats *stats, plant *pl);

/* the simple plant described in the file header (flat rests, the executive's slew rate); the final state */
static amigo_seq_state_id fly(const world *w, const amigo_hopexec_params *p, size_t n_sites, double sites[][3],
                              const double start[3], double t_max, amigo_hopexec_stats *stats)
{
    plant pl;
    memset(&pl, 0, sizeof pl);
    pl.slew_radps = SLEW_RATE_RADPS;
    return fly_plant(w, p, n_sites, sites, start, t_max, stats, &pl);
}

static amigo_seq_state_id fly_plant(const world *w, const amigo_hopexec_params *p, size_t n_sites, double sites[][3],
                                    const double start[3], double t_max, amigo_hopexec_stats *stats, plant *pl)
{
    int tipped = 0;
    amigo_hopexec *x = NULL;
    ck_assert_int_eq(amigo_hopexec_create(p, &w->hw, n_sites, (const double(*)[3])sites, &x), AMIGO_OK);
    n_events = 0;
    ck_assert_int_eq(amigo_hopexec_set_event_callback(x, on_event, &n_events), AMIGO_OK);
    amigo_surface_point sp;
    double q[4];
    ck_assert_int_eq(amigo_surface_frame(w->b, start, q, &sp), AMIGO_OK);
    double r[3], v[3] = { 0, 0, 0 };
    amigo_v3_axpy(r, sp.p_PO_A_m, p->h_rest_m, sp.n_A);
    int contact = 1, seen = 0;
    double propellant = 0.01;
    const double *om = w->hw.omega_AN_A_radps;
    amigo_hopexec_output o;
    amigo_seq_state_id state = AMIGO_SEQ_IDLE;
    for (double t = 0.0; t < t_max; t += p->dt_s) {
        amigo_hopexec_input in;
        memset(&in, 0, sizeof in);
        in.t_s = t;
        amigo_v3_copy(in.r_BO_A_m, r);
        amigo_v3_copy(in.r_nav_A_m, r);
        amigo_v3_copy(in.v_BO_A_mps, v);
        memcpy(in.q_AB, q, sizeof q);
        in.in_contact = contact;
        in.contact_seen = seen;
        in.propellant_kg = propellant;
        amigo_status st = amigo_hopexec_step(x, &in, &o);
        if (st < 0 && getenv("HOPEXEC_TEST_VERBOSE")) fprintf(stderr, "FAIL t %.1f st %d prop %g r %g %g %g\n", t, st, propellant, r[0], r[1], r[2]);
        ck_assert_int_ge(st, AMIGO_OK);
        ck_assert_int_eq(st == AMIGO_INFO_EVENT, o.event);
        state = o.state;
        if (getenv("HOPEXEC_TEST_VERBOSE") && o.event && (o.seq_event.to == AMIGO_SEQ_COAST || o.seq_event.to == AMIGO_SEQ_TOUCHDOWN)) fprintf(stderr, "  r %.2f %.2f %.2f v %.4f %.4f %.4f\n", r[0], r[1], r[2], v[0], v[1], v[2]);
        if (getenv("HOPEXEC_TEST_VERBOSE") && fmod(t, 100.0) == 0.0) { amigo_hopexec_status xs; amigo_hopexec_status_get(x, &xs); fprintf(stderr, "  t %.0f state %d mode %d att %d alt %.2f v %.4f prop %.5f contact %d err %.3f\n", t, o.state, o.mode, o.attitude_active, xs.altitude_m, amigo_v3_norm(v), propellant, contact, xs.att_error_rad); }
        if (state == AMIGO_SEQ_DONE || state == AMIGO_SEQ_FAULT) break;
        if (pl->bouncing) {
            pl->bounce_steps++;
            if (o.attitude_active) pl->bounce_att_steps++;
            if (o.attitude_active && !o.xy_quiet) pl->bounce_xy_loud++;
        }
        if (o.attitude_active) {
            ck_assert(o.have_target);
            slew(q, o.q_AT, pl->slew_radps * p->dt_s); /* rate-limited ideal attitude loop */
        }
        seen = 0;
        const int burn = o.mode == AMIGO_ACTUATORS_MODE_HOP_BURN;
        double zB[3] = { 0, 0, 1 }, zA[3];
        amigo_q_rotate(zA, q, zB);
        for (int k = 0; k < 10; ++k) { /* 10 x 0.05 s */
            const double h = p->dt_s / 10.0;
            amigo_field_sample fs;
            ck_assert_int_eq(amigo_polygrav_eval(w->g, r, &fs), AMIGO_OK);
            double a[3], wv[3], wr[3], wwr[3];
            amigo_v3_cross(wv, om, v);
            amigo_v3_cross(wr, om, r);
            amigo_v3_cross(wwr, om, wr);
            for (int i = 0; i < 3; ++i) a[i] = fs.g_A_mps2[i] - 2.0 * wv[i] - wwr[i] + (burn ? p->a_T_mps2 * zA[i] : 0.0);
            amigo_v3_axpy(v, v, h, a);
            amigo_v3_axpy(r, r, h, v);
            if (burn) propellant -= 8.0 * 30e-6 / (60.0 * 9.80665) * h;
            ck_assert_int_eq(amigo_surface_closest(w->b, r, &sp), AMIGO_OK);
            if (sp.signed_distance_m <= p->h_rest_m) {
                if (!contact) { /* touchdown: tipped rest when forced or sliding too fast */
                    double vt[3];
                    amigo_v3_axpy(vt, v, -amigo_v3_dot(v, sp.n_A), sp.n_A);
                    const double vtn = amigo_v3_norm(vt);
                    pl->touchdowns++;
                    if (pl->tipped_rests == 1 && pl->max_vt_mps < 0) pl->max_vt_mps = vtn;
                    tipped = pl->touchdowns == pl->tip_landing ||
                             (pl->tip_speed_mps > 0 && vtn > pl->tip_speed_mps && state == AMIGO_SEQ_UPRIGHT);
                    if (tipped) pl->tipped_rests++;
                    if (getenv("HOPEXEC_TEST_VERBOSE")) fprintf(stderr, "  touchdown %d at %.1f s: tangential %.4f m/s%s\n", pl->touchdowns, t, vtn, tipped ? ", tipped" : "");
                }
                const int bounce = !contact && pl->bounce_mps > 0 && pl->touchdowns == 1 && !pl->bouncing;
                if (!contact && pl->bouncing) pl->bouncing = 0; /* down again after the bounce */
                amigo_v3_axpy(r, sp.p_PO_A_m, p->h_rest_m, sp.n_A);
                if (amigo_v3_dot(v, sp.n_A) < 0 || !burn) amigo_v3_set(v, 0, 0, 0);
                if (bounce) { /* off again along the normal, a step's contact seen */
                    amigo_v3_scale(v, pl->bounce_mps, sp.n_A);
                    amigo_v3_axpy(r, r, 1e-3, sp.n_A);
                    pl->bouncing = 1;
                    seen = 1;
                    contact = 0;
                    continue;
                }
                if (!burn) {
                    if (tipped) settle_tipped(q, sp.n_A, pl->tip_rad);
                    else settle_flat(q, sp.n_A);
                }
                contact = 1;
                seen = 1;
            } else {
                contact = 0;
            }
        }
    }
    ck_assert_int_eq(amigo_hopexec_stats_get(x, stats), AMIGO_OK);
    ck_assert_int_gt(n_events, 10);
    amigo_hopexec_destroy(x);
    return state;
}

static void project(const world *w, size_t n, double sites[][3])
{
    for (size_t k = 0; k < n; ++k) {
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_closest(w->b, sites[k], &sp), AMIGO_OK);
        amigo_v3_copy(sites[k], sp.p_PO_A_m);
    }
}

START_TEST(test_two_site_route_hover_aim)
{
    /* arc aimed at the hover point over the site (aim_at_hover): one hop per site, < 2.5 m (header) */
    world w;
    world_load(&w);
    amigo_hopexec_params p = test_params();
    p.aim_at_hover = 1;
    p.replan_near_s = 2.0;
    double start[3] = { 60.0, 20.0, 200.0 }, sites[2][3] = { { 80.0, 25.0, 200.0 }, { 95.0, 10.0, 200.0 } };
    project(&w, 2, sites);
    amigo_hopexec_stats st;
    amigo_seq_state_id s = fly(&w, &p, 2, sites, start, 40000.0, &st);
    ck_assert_int_eq(s, AMIGO_SEQ_DONE);
    ck_assert_uint_eq(st.sites_planned, 2);
    ck_assert_uint_eq(st.sites_reached, 2);
    ck_assert_uint_eq(st.hops, 2);
    ck_assert_uint_eq(st.n_landing, 2);
    for (size_t k = 0; k < st.n_landing; ++k) ck_assert_double_le(st.landing_errors_m[k], 2.5);
    ck_assert(st.done);
    ck_assert(!st.failed);
    world_free(&w);
}
END_TEST

START_TEST(test_two_site_route_default)
{
    /* the default (arc aimed at the rest point, the batch runner's tuned choice): both sites reached
     * within the 5 m site tolerance, correction hops (2 per site) allowed */
    world w;
    world_load(&w);
    amigo_hopexec_params p = test_params();
    double start[3] = { 60.0, 20.0, 200.0 }, sites[2][3] = { { 80.0, 25.0, 200.0 }, { 95.0, 10.0, 200.0 } };
    project(&w, 2, sites);
    amigo_hopexec_stats st;
    amigo_seq_state_id s = fly(&w, &p, 2, sites, start, 60000.0, &st);
    ck_assert_int_eq(s, AMIGO_SEQ_DONE);
    ck_assert_uint_eq(st.sites_reached, 2);
    ck_assert_uint_le(st.hops, 2 + 2 * (size_t)p.max_correction_hops);
    ck_assert_uint_ge(st.n_landing, 2);
    ck_assert_double_le(st.landing_errors_m[st.n_landing - 1], p.site_tolerance_m);
    world_free(&w);
}
END_TEST

START_TEST(test_long_leg_is_split)
{
    /* a 50 m leg with max_hop_m 30: an intermediate landing first, then the site */
    world w;
    world_load(&w);
    amigo_hopexec_params p = test_params();
    p.max_hop_m = 30.0;
    p.aim_at_hover = 1;
    p.replan_near_s = 2.0;
    double start[3] = { 60.0, 20.0, 200.0 }, site[1][3] = { { 105.0, 5.0, 200.0 } };
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_closest(w.b, site[0], &sp), AMIGO_OK);
    amigo_v3_copy(site[0], sp.p_PO_A_m);
    amigo_hopexec_stats st;
    amigo_seq_state_id s = fly(&w, &p, 1, site, start, 40000.0, &st);
    ck_assert_int_eq(s, AMIGO_SEQ_DONE);
    ck_assert_uint_eq(st.sites_reached, 1);
    ck_assert_uint_ge(st.hops, 2);
    world_free(&w);
}
END_TEST

START_TEST(test_upright_popup_tipped_landing)
{
    /* the first landing rests tipped, sliding touchdowns (> 1 cm/s) tip again: one pop-up must right
     * the robot (no second tipped rest) and the site must still be reached (header) */
    world w;
    world_load(&w);
    amigo_hopexec_params p = test_params();
    p.seq.tilt_ok_rad = 0.35;   /* the scenarios' upright_ok_rad */
    p.upright_flight_s = 700.0; /* no chip thrust in this plant while turning (header) */
    double start[3] = { 60.0, 20.0, 200.0 }, site[1][3] = { { 80.0, 25.0, 200.0 } };
    project(&w, 1, site);
    plant pl;
    memset(&pl, 0, sizeof pl);
    pl.slew_radps = 4.5e-3;
    pl.tip_landing = 1;
    pl.tip_rad = 40.0 * AMIGO_PI / 180.0;
    pl.tip_speed_mps = 1e-2;
    pl.max_vt_mps = -1.0;
    amigo_hopexec_stats st;
    amigo_seq_state_id s = fly_plant(&w, &p, 1, site, start, 60000.0, &st, &pl);
    ck_assert_int_eq(pl.tipped_rests, 1);          /* the forced one only */
    ck_assert_int_ge(pl.touchdowns, 2);             /* the pop-up came down */
    /* ... and slowly: the pop-up cancels its 2 cm/s sideways throw to < 5 mm/s (1.9 mm/s today) */
    ck_assert_double_ge(pl.max_vt_mps, 0.0);
    ck_assert_double_le(pl.max_vt_mps, 5e-3);
    ck_assert_uint_eq(st.uprighting_events, 1);
    ck_assert_int_eq(s, AMIGO_SEQ_DONE);
    ck_assert_uint_eq(st.sites_reached, 1);
    ck_assert(!st.failed);
    world_free(&w);
}
END_TEST

START_TEST(test_attitude_off_after_touchdown)
{
    /* a landing's first touchdown bounces (2 mm/s along the normal, ~50 s of flight): with
     * touchdown_attitude_off (default) the attitude controller stays off in the bounce, with 0 it runs
     * with the chip's x/y quiet (the wheel only), the former behaviour */
    world w;
    world_load(&w);
    double start[3] = { 60.0, 20.0, 200.0 }, site[1][3] = { { 80.0, 25.0, 200.0 } };
    project(&w, 1, site);
    for (int off = 1; off >= 0; --off) {
        amigo_hopexec_params p = test_params();
        ck_assert_int_eq(p.touchdown_attitude_off, 1);
        p.touchdown_attitude_off = off;
        plant pl;
        memset(&pl, 0, sizeof pl);
        pl.slew_radps = SLEW_RATE_RADPS;
        pl.bounce_mps = 2e-3;
        amigo_hopexec_stats st;
        amigo_seq_state_id s = fly_plant(&w, &p, 1, site, start, 40000.0, &st, &pl);
        ck_assert_int_eq(s, AMIGO_SEQ_DONE);
        ck_assert_uint_eq(st.bounces, 1);
        ck_assert_int_gt(pl.bounce_steps, 20);
        if (off) ck_assert_int_eq(pl.bounce_att_steps, 0);
        else ck_assert_int_ge(pl.bounce_att_steps, pl.bounce_steps - 2);
        ck_assert_int_eq(pl.bounce_xy_loud, 0);
    }
    world_free(&w);
}
END_TEST

START_TEST(test_params_validate)
{
    ck_assert_int_eq(amigo_hopexec_params_validate(NULL), AMIGO_ERR_NULL);
    amigo_hopexec_params d = amigo_hopexec_params_default();
    ck_assert_int_eq(amigo_hopexec_params_validate(&d), AMIGO_ERR_PARAM); /* h_rest, a_T unset */
    amigo_hopexec_params p = test_params();
    ck_assert_int_eq(amigo_hopexec_params_validate(&p), AMIGO_OK);
    amigo_hopexec_params q = p;
    q.dt_s = NAN;
    ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_NONFINITE);
    q = p; q.dt_s = 0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.cone_rad = 2.0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.escape_fraction = 1.5; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.max_correction_hops = -1; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_mode = 2; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.gravity_refresh_m = -1; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.site_tolerance_m = 0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.seq.orient_tol_rad = -1; ck_assert_int_lt(amigo_hopexec_params_validate(&q), 0);
    q = p; q.upright_flight_s = NAN; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_NONFINITE);
    q = p; q.upright_flight_s = 0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_liftoff_max_s = 5.0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_rad = 0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_rad = 0.5 * AMIGO_PI; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_align_rad = 0; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_mps = -1e-3; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_track_rad = -0.1; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.touchdown_attitude_off = 2; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_reaims = -1; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.upright_cancel_mps = INFINITY; ck_assert_int_eq(amigo_hopexec_params_validate(&q), AMIGO_ERR_NONFINITE);
}
END_TEST

START_TEST(test_errors)
{
    world w;
    world_load(&w);
    amigo_hopexec_params p = test_params();
    double sites[1][3] = { { 80.0, 25.0, 200.0 } };
    amigo_hopexec *x = NULL;
    ck_assert_int_eq(amigo_hopexec_create(NULL, &w.hw, 1, (const double(*)[3])sites, &x), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_create(&p, NULL, 1, (const double(*)[3])sites, &x), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_create(&p, &w.hw, 1, NULL, &x), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_create(&p, &w.hw, 1, (const double(*)[3])sites, NULL), AMIGO_ERR_NULL);
    amigo_hopexec_world bw = w.hw;
    bw.bvh = NULL;
    ck_assert_int_eq(amigo_hopexec_create(&p, &bw, 1, (const double(*)[3])sites, &x), AMIGO_ERR_NULL);
    bw = w.hw;
    bw.omega_AN_A_radps[2] = NAN;
    ck_assert_int_eq(amigo_hopexec_create(&p, &bw, 1, (const double(*)[3])sites, &x), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_hopexec_create(&p, &w.hw, AMIGO_HOPEXEC_MAX_SITES + 1, (const double(*)[3])sites, &x), AMIGO_ERR_RANGE);
    double nsite[1][3] = { { NAN, 0, 0 } };
    ck_assert_int_eq(amigo_hopexec_create(&p, &w.hw, 1, (const double(*)[3])nsite, &x), AMIGO_ERR_NONFINITE);
    amigo_hopexec_params bp = p;
    bp.a_T_mps2 = -1;
    ck_assert_int_eq(amigo_hopexec_create(&bp, &w.hw, 1, (const double(*)[3])sites, &x), AMIGO_ERR_PARAM);
    ck_assert_ptr_null(x);
    ck_assert_int_eq(amigo_hopexec_create(&p, &w.hw, 1, (const double(*)[3])sites, &x), AMIGO_OK);
    ck_assert_int_eq(amigo_hopexec_set_event_callback(NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_wants_plan(NULL), 0);
    ck_assert_int_eq(amigo_hopexec_wants_plan(x), 0); /* IDLE */
    amigo_hopexec_input in;
    memset(&in, 0, sizeof in);
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_closest(w.b, sites[0], &sp), AMIGO_OK);
    amigo_v3_copy(in.r_BO_A_m, sp.p_PO_A_m);
    amigo_v3_copy(in.r_nav_A_m, sp.p_PO_A_m);
    in.q_AB[3] = 1.0;
    in.in_contact = 1;
    in.propellant_kg = 0.01;
    amigo_hopexec_output o;
    memset(&o, 0x5a, sizeof o);
    amigo_hopexec_output o0 = o;
    ck_assert_int_eq(amigo_hopexec_step(NULL, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_step(x, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_step(x, &in, NULL), AMIGO_ERR_NULL);
    amigo_hopexec_input bad = in;
    bad.v_BO_A_mps[1] = NAN;
    ck_assert_int_eq(amigo_hopexec_step(x, &bad, &o), AMIGO_ERR_NONFINITE);
    bad = in;
    bad.q_AB[0] = INFINITY;
    ck_assert_int_eq(amigo_hopexec_step(x, &bad, &o), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(memcmp(&o, &o0, sizeof o), 0); /* untouched on error */
    /* first good step: IDLE -> PLAN, and the next step plans */
    ck_assert_int_eq(amigo_hopexec_step(x, &in, &o), AMIGO_INFO_EVENT);
    ck_assert_int_eq(o.state, AMIGO_SEQ_PLAN);
    ck_assert_int_eq(amigo_hopexec_wants_plan(x), 1);
    amigo_hopexec_stats st;
    amigo_hopexec_status xs;
    ck_assert_int_eq(amigo_hopexec_stats_get(NULL, &st), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_stats_get(x, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_status_get(NULL, &xs), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_status_get(x, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_status_get(x, &xs), AMIGO_OK);
    ck_assert_double_le(fabs(xs.altitude_m), 1e-9); /* CoM put on the surface point itself */
    size_t n;
    double route[AMIGO_HOPEXEC_MAX_SITES][3];
    ck_assert_int_eq(amigo_hopexec_route(NULL, &n, route), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_route(x, NULL, route), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_route(x, &n, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_route(x, &n, route), AMIGO_OK);
    ck_assert_uint_eq(n, 1);
    ck_assert_double_le(fabs(route[0][0] - sp.p_PO_A_m[0]), 1e-9);
    amigo_hopexec_destroy(x);
    amigo_hopexec_destroy(NULL);
    world_free(&w);
}
END_TEST

START_TEST(test_planner_errors)
{
    world w;
    world_load(&w);
    amigo_hopexec_planner *pl = NULL;
    ck_assert_int_eq(amigo_hopexec_planner_create(NULL, 10, 2, &pl), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_planner_create(&w.hw, 10, 2, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_planner_create(&w.hw, NAN, 2, &pl), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_hopexec_planner_create(&w.hw, 0, 2, &pl), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_hopexec_planner_create(&w.hw, 10, -1, &pl), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_hopexec_planner_create(&w.hw, 10, 2, &pl), AMIGO_OK);
    double r0[3] = { 60, 20, 200 }, v0[3] = { 0, 0, 0 }, aim[3] = { 80, 25, 200 };
    amigo_surface_point a, b;
    ck_assert_int_eq(amigo_surface_closest(w.b, r0, &a), AMIGO_OK);
    ck_assert_int_eq(amigo_surface_closest(w.b, aim, &b), AMIGO_OK);
    amigo_v3_axpy(r0, a.p_PO_A_m, 5.0, a.n_A);
    amigo_v3_axpy(aim, b.p_PO_A_m, 0.15, b.n_A);
    amigo_hopexec_burn_plan bp;
    const double aT = 2.25e-4;
    ck_assert_int_eq(amigo_hopexec_plan_burn(NULL, r0, v0, aim, aT, 600, 5, 0.05, 12, &bp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_plan_burn(pl, r0, v0, aim, aT, 600, 5, 0.05, 12, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_plan_burn(pl, r0, v0, aim, NAN, 600, 5, 0.05, 12, &bp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_hopexec_plan_burn(pl, r0, v0, aim, aT, -1, 5, 0.05, 12, &bp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_hopexec_plan_burn(pl, r0, v0, aim, aT, 600, 5, 0.05, 0, &bp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_hopexec_plan_burn(pl, r0, v0, aim, aT, 600, 5, 0.05, 12, &bp), AMIGO_OK);
    /* converged: the predicted landing is the aim point to the tolerance */
    double d[3];
    amigo_v3_sub(d, bp.landing_A_m, aim);
    ck_assert_double_le(amigo_v3_norm(d), 0.05);
    ck_assert_double_le(fabs(bp.miss_m - amigo_v3_norm(d)), 1e-12);
    ck_assert_double_le(fabs(bp.burn_s * aT - amigo_v3_norm(bp.dv_A_mps)), 1e-12);
    amigo_hopexec_planner_destroy(pl);
    amigo_hopexec_planner_destroy(NULL);
    /* field helpers: g_eff = g - omega x (omega x r) (exact polyhedron, here recomputed independently) */
    double ge[3], U = 0, nanv[3] = { NAN, 0, 0 };
    ck_assert_int_eq(amigo_hopexec_g_eff(NULL, r0, ge, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_g_eff(&w.hw, NULL, ge, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_g_eff(&w.hw, r0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_g_eff(&w.hw, nanv, ge, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_hopexec_g_eff(&w.hw, r0, ge, &U), AMIGO_OK);
    amigo_field_sample fs;
    ck_assert_int_eq(amigo_polygrav_eval(w.g, r0, &fs), AMIGO_OK);
    const double om = w.hw.omega_AN_A_radps[2];
    const double ref[3] = { fs.g_A_mps2[0] + om * om * r0[0], fs.g_A_mps2[1] + om * om * r0[1], fs.g_A_mps2[2] };
    for (int k = 0; k < 3; ++k) ck_assert_double_le(fabs(ge[k] - ref[k]), 1e-15 + 1e-12 * amigo_v3_norm(ref));
    ck_assert_double_eq(U, fs.U_m2ps2);
    amigo_field_cache fc;
    ck_assert_int_eq(amigo_hopexec_field_cache_init(NULL, 0.5, &fc), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_field_cache_init(w.g, 0.5, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_hopexec_field_cache_init(w.g, NAN, &fc), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_hopexec_field_cache_init(w.g, -1.0, &fc), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_hopexec_field_cache_init(w.g, 0.5, &fc), AMIGO_OK);
    amigo_field_sample fc_s;
    ck_assert_int_eq(amigo_field_cache_update(&fc, r0, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_field_cache_eval(&fc, r0, &fc_s), AMIGO_OK);
    for (int k = 0; k < 3; ++k) ck_assert_double_le(fabs(fc_s.g_A_mps2[k] - fs.g_A_mps2[k]), 1e-15); /* at the anchor */
    world_free(&w);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("hopexec");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_params_validate);
    tcase_add_test(tc, test_errors);
    tcase_add_test(tc, test_planner_errors);
    tcase_add_test(tc, test_two_site_route_hover_aim);
    tcase_add_test(tc, test_two_site_route_default);
    tcase_add_test(tc, test_long_leg_is_split);
    tcase_add_test(tc, test_upright_popup_tipped_landing);
    tcase_add_test(tc, test_attitude_off_after_touchdown);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
