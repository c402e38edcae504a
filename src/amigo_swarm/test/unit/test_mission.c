/* Unit tests of mission.h (the batch mission runner's core).
 * References and tolerances:
 * - Geometric scenario checks: the messages must name the file, the line and the key (substring
 *   checks); a site pushed 30 m into Itokawa must be "inside the body", one 30 m above it "not on the
 *   surface", a single 500 m hop (max_hop_m raised) "unreachable" (its flat-ground launch speed, ~0.2 m/s,
 *   is above 0.7 x the ~0.17 m/s escape speed sqrt(2U) of Itokawa).
 * - Burn re-targeting: an INDEPENDENT re-propagation of the planned burn and coast with orbit.h
 *   (amigo_orbit_propagate, CVODE Adams at rtol 1e-10 on the exact polyhedron, the thrust as the extra
 *   acceleration) must land within 0.3 m of the aim: the plan is flown on the gravity linearised about
 *   points <= 2 m apart (its O(d^2) error over a ~20 m, ~1000 s arc is centimetres) with RK4 at 5 s, and
 *   Newton stops at 0.02 m; 0.3 m is a 10x margin on those and still 1/17 of site_tolerance_m.
 * - Determinism: the same scenario and seed twice, every sample compared bit for bit (memcmp).
 * - End to end: one robot of the default swarm flies its first hop on the Gaskell Itokawa model and
 *   must come to rest upright within site_tolerance_m (5 m) of its site.
 * - Every negative status of the public functions (NULL, NaN, range). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_swarm/mission.h"
#include "amigo_swarm/scenario.h"
#include "tmp_files.h"

static amigo_scenario SC;
static char g_dir[256];

/* a nominal run of the scenario with the default robot model */
#define NAV_CREATE(w, sc, m, eb)                                                                                      \
    do {                                                                                                              \
        amigo_robot_params rp_ = amigo_robot_params_default();                                                        \
        ck_assert_msg(amigo_mission_create((w), (sc), &rp_, 0, 0, (m), (eb)) == AMIGO_OK, "%s", (eb)->msg);            \
    } while (0)

static const char *write_file(const char *name, const char *text) { return tmp_write_file(g_dir, name, text); }

static void setup(void)
{
    tmp_dir_make(g_dir, sizeof g_dir, "mission");
}

static void teardown(void) { tmp_dir_remove(g_dir); }

/* coarse Itokawa for the geometric checks (fast) */
#define BODY_COARSE                                                                                                   \
    "body:\n  name: itokawa\n  shape: shapes/itokawa_geodesynets_813v_1622f_km.obj\n  gm_m3s2: 2.34268\n"            \
    "  period_s: 43675.2\n"

static amigo_status world_from(const char *text, amigo_errbuf *eb, const char **path_out)
{
    const char *p = write_file("w.yaml", text);
    if (path_out) *path_out = p;
    eb->msg[0] = '\0';
    amigo_status st = amigo_scenario_load(p, NULL, &SC, eb);
    ck_assert_msg(st == AMIGO_OK, "scenario: %s", eb->msg);
    amigo_mission_world *w = NULL;
    st = amigo_mission_world_create(&SC, &w, eb);
    amigo_mission_world_destroy(w);
    return st;
}

/* a point on the coarse mesh: the surface point below +z at the given direction */
static void surface_point(const amigo_bvh *b, double lon_deg, double lat_deg, double out[3])
{
    double L = lon_deg * AMIGO_PI / 180.0, B = lat_deg * AMIGO_PI / 180.0;
    double d[3] = { -cos(B) * cos(L), -cos(B) * sin(L), -sin(B) }, o[3] = { -1000 * d[0], -1000 * d[1], -1000 * d[2] };
    int hit = 0;
    double t = 0;
    ck_assert_int_eq(amigo_surface_raycast(b, o, d, 2000.0, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    for (int k = 0; k < 3; ++k) out[k] = o[k] + t * d[k];
}

START_TEST(site_inside_above_unreachable)
{
    amigo_errbuf eb;
    const char *p = NULL;
    /* valid: start and site on the surface */
    ck_assert_msg(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                         "    sites_m: [[-18.21, 103.25, 73.41]]\n", &eb, &p) == AMIGO_OK, "%s", eb.msg);
    /* 30 m inside */
    ck_assert_int_eq(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                            "    sites_m: [[0.0, 81.56, 44.41]]\n", &eb, &p), AMIGO_ERR_RANGE);
    ck_assert_msg(strstr(eb.msg, p) && strstr(eb.msg, ":9: robots[0].sites_m[0]") && strstr(eb.msg, "inside the body"),
                  "%s", eb.msg);
    /* 30 m above */
    ck_assert_int_eq(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 141.56, 74.41]\n"
                                            "    sites_m: [[-18.21, 103.25, 73.41]]\n", &eb, &p), AMIGO_ERR_RANGE);
    ck_assert_msg(strstr(eb.msg, ":8: robots[0].start_m") && strstr(eb.msg, "not on the surface"), "%s", eb.msg);
    /* 500 m in one hop: unreachable */
    ck_assert_int_eq(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                            "    sites_m: [[0.00, -107.95, 62.33]]\nparams:\n  max_hop_m: 1000\n", &eb, &p),
                     AMIGO_ERR_UNREACHABLE);
    ck_assert_msg(strstr(eb.msg, ":9: robots[0].sites_m[0]") && strstr(eb.msg, "unreachable") && strstr(eb.msg, "escape"),
                  "%s", eb.msg);
    /* the same leg split into 80 m hops is reachable */
    ck_assert_msg(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                         "    sites_m: [[0.00, -107.95, 62.33]]\n", &eb, &p) == AMIGO_OK, "%s", eb.msg);
    /* pool site inside */
    ck_assert_int_eq(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                            "site_pool_m:\n  - [-18.21, 103.25, 73.41]\n  - [0, 0, 0]\n", &eb, &p),
                     AMIGO_ERR_RANGE);
    ck_assert_msg(strstr(eb.msg, ":11: site_pool_m[1]") && strstr(eb.msg, "inside the body"), "%s", eb.msg);
}
END_TEST

/* orbit.h extra acceleration: constant thrust for t < T */
typedef struct { double a[3]; double T; } thrust_ctx;
static amigo_status thrust_extra(void *user, double t, const double r[3], const double v[3], double a[3])
{
    (void)r; (void)v;
    const thrust_ctx *c = user;
    if (t < c->T) amigo_v3_copy(a, c->a);
    else amigo_v3_set(a, 0, 0, 0);
    return AMIGO_OK;
}

START_TEST(burn_retarget_vs_independent_propagation)
{
    amigo_errbuf eb;
    const char *p = NULL;
    ck_assert_msg(world_from(BODY_COARSE "robots:\n  - name: r1\n    start_m: [0.00, 111.56, 64.41]\n"
                                         "    sites_m: [[-18.21, 103.25, 73.41]]\n", &eb, &p) == AMIGO_OK, "%s", eb.msg);
    amigo_mission_world *w = NULL;
    ck_assert_int_eq(amigo_mission_world_create(&SC, &w, &eb), AMIGO_OK);
    const amigo_bvh *b = amigo_mission_world_bvh(w);
    double r0[3], rt[3];
    surface_point(b, 90, 30, r0);
    surface_point(b, 100, 35, rt);
    amigo_surface_point s0, st_;
    amigo_surface_closest(b, r0, &s0);
    amigo_surface_closest(b, rt, &st_);
    double start[3], aim[3], v0[3] = { 0.001, -0.002, 0.003 };
    amigo_v3_axpy(start, s0.p_PO_A_m, 3.0, s0.n_A); /* a pop-up state 3 m above the ground, moving */
    amigo_v3_axpy(aim, st_.p_PO_A_m, 0.09, st_.n_A);
    const double a_T = 8 * 30e-6 / 1.0654585351138, tof = 1200.0;
    amigo_mission_burn_plan bp;
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, a_T, tof, 5.0, 2.0, &bp), AMIGO_OK);
    ck_assert(bp.burn_s > 10 && bp.burn_s < 1000);
    ck_assert(bp.miss_m <= 0.05);
    /* independent check: exact polyhedron, CVODE */
    amigo_shape s;
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    ck_assert_int_eq(amigo_shape_load(SC.body.shape_path, &o, &s, &eb), AMIGO_OK);
    double rho;
    amigo_polygrav *g = NULL;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, SC.body.gm_m3s2, &rho), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_create(&s, rho, &g), AMIGO_OK);
    amigo_shape_free(&s);
    thrust_ctx tc;
    amigo_v3_scale(tc.a, a_T, bp.burn_dir_A);
    tc.T = bp.burn_s;
    amigo_orbit_params op = amigo_orbit_params_default();
    op.field = amigo_polygrav_field(g);
    amigo_orbit_spin_from_period(SC.body.period_s, op.omega_AN_A_radps);
    amigo_polygrav_com(g, op.r_CO_A_m);
    op.extra = thrust_extra;
    op.extra_user = &tc;
    amigo_orbit_prop_opts po = amigo_orbit_prop_opts_default();
    po.h_s = 5.0; /* keep CVODE from stepping over the burn cut-off */
    double t1, r1[3], v1[3], t2, r2[3], v2[3];
    ck_assert_int_eq(amigo_orbit_propagate(&op, &po, 0.0, start, v0, bp.burn_s, &t1, r1, v1, NULL, NULL), AMIGO_OK);
    po.h_s = 0.0;
    ck_assert_int_eq(amigo_orbit_propagate(&op, &po, bp.burn_s, r1, v1, bp.burn_s + tof, &t2, r2, v2, NULL, NULL), AMIGO_OK);
    double d[3];
    amigo_v3_sub(d, r2, aim);
    ck_assert_msg(amigo_v3_norm(d) <= 0.3, "independent landing miss %.3f m (plan says %.3f m)", amigo_v3_norm(d), bp.miss_m);
    amigo_polygrav_destroy(g);
    /* negative statuses */
    double nan3[3] = { NAN, 0, 0 };
    ck_assert_int_eq(amigo_mission_plan_burn(NULL, start, v0, aim, a_T, tof, 5, 2, &bp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, a_T, tof, 5, 2, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_plan_burn(w, nan3, v0, aim, a_T, tof, 5, 2, &bp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, NAN, tof, 5, 2, &bp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, -1.0, tof, 5, 2, &bp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, a_T, 0.0, 5, 2, &bp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, a_T, tof, 0.0, 2, &bp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_plan_burn(w, start, v0, aim, a_T, tof, 5, -1, &bp), AMIGO_ERR_RANGE);
    amigo_mission_world_destroy(w);
}
END_TEST

/* ---------------------------------------------------------------- runs */

#define MAX_SAMPLES 20000
typedef struct rec {
    size_t n;
    amigo_mission_sample s[MAX_SAMPLES];
    size_t n_events;
} rec;
static rec R1, R2;

static void rec_sample(void *user, size_t robot, const amigo_mission_sample *s)
{
    (void)robot;
    rec *r = user;
    if (r->n < MAX_SAMPLES) r->s[r->n++] = *s;
}
static void rec_event(void *user, double t, size_t robot, const char *text)
{
    (void)t; (void)robot; (void)text;
    ((rec *)user)->n_events++;
}

/* amigo3 of the default swarm, first site only, on the Gaskell model (as scenarios/default_swarm.yaml) */
#define BODY_FULL                                                                                                     \
    "body:\n  name: itokawa\n  shape: shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj\n"                       \
    "  gravity_shape: shapes/itokawa_geodesynets_8112v_16220f_km.obj\n  gm_m3s2: 2.34268\n  period_s: 43675.2\n"
#define ONE_HOP                                                                                                       \
    BODY_FULL "robots:\n  - name: amigo3\n    start_m: [-65.56, 0.00, 113.56]\n    sites_m: [[-64.03, -11.29, 112.61]]\n" \
              "params:\n  gains_file: config/asmc.yaml\n  dwell_s: 60\n  t_max_s: %s\n"

static void run_once(const char *t_max, rec *r, amigo_mission_robot_stats *stats)
{
    char text[2048];
    snprintf(text, sizeof text, ONE_HOP, t_max);
    const char *p = write_file("run.yaml", text);
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    ck_assert_msg(amigo_scenario_load(p, NULL, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    amigo_mission_world *w = NULL;
    ck_assert_msg(amigo_mission_world_create(&SC, &w, &eb) == AMIGO_OK, "%s", eb.msg);
    amigo_mission *m = NULL;
    /* the robot model comes from the caller (programs: the URDF); a missing or invalid one is refused */
    amigo_robot_params rp = amigo_robot_params_default();
    ck_assert_int_eq(amigo_mission_create(w, &SC, NULL, 0, 0, &m, &eb), AMIGO_ERR_NULL);
    amigo_robot_params bad = rp;
    bad.mass_kg = 0.0;
    ck_assert_int_eq(amigo_mission_create(w, &SC, &bad, 0, 0, &m, &eb), AMIGO_ERR_PARAM);
    bad = rp;
    bad.J_B_kgm2[0] = NAN;
    ck_assert_int_lt(amigo_mission_create(w, &SC, &bad, 0, 0, &m, &eb), 0);
    ck_assert_ptr_null(m);
    ck_assert_msg(amigo_mission_create(w, &SC, &rp, 0, 0, &m, &eb) == AMIGO_OK, "%s", eb.msg);
    memset(r, 0, sizeof *r);
    ck_assert_int_eq(amigo_mission_set_callbacks(m, rec_event, rec_sample, r), AMIGO_OK);
    ck_assert_int_eq(amigo_mission_run(m), AMIGO_INFO_EVENT);
    ck_assert(amigo_mission_finished(m));
    ck_assert_int_eq(amigo_mission_step(m), AMIGO_INFO_EVENT); /* finished stays finished */
    if (stats) ck_assert_int_eq(amigo_mission_robot_stats_get(m, 0, stats), AMIGO_OK);
    /* tracking and link figures (issue 8 item 6): a fraction, an error, a byte rate below the budget */
    double rms = NAN, vis = NAN, mb = NAN;
    unsigned long lost = 99;
    ck_assert_int_eq(amigo_mission_tracking_figures(m, &rms, &vis), AMIGO_OK);
    ck_assert(vis >= 0.0 && vis <= 1.0);
    ck_assert(!(rms < 0.0));
    ck_assert_int_eq(amigo_mission_link_figures(m, &mb, &lost), AMIGO_OK);
    ck_assert(mb >= AMIGO_MISSION_TELEMETRY_BYTES && mb <= 256000.0 / 8.0);
    ck_assert_uint_eq(lost, 0);
    ck_assert_int_eq(amigo_mission_tracking_figures(NULL, &rms, &vis), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_tracking_figures(m, NULL, &vis), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_link_figures(NULL, &mb, &lost), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_link_figures(m, &mb, NULL), AMIGO_ERR_NULL);
    /* negative statuses of the accessors */
    amigo_mission_sample s;
    ck_assert_int_eq(amigo_mission_robot_sample_get(m, 0, &s), AMIGO_OK);
    ck_assert_int_eq(amigo_mission_robot_sample_get(m, 1, &s), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_robot_sample_get(NULL, 0, &s), AMIGO_ERR_NULL);
    amigo_mission_robot_stats st;
    ck_assert_int_eq(amigo_mission_robot_stats_get(m, 3, &st), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_robot_stats_get(m, 0, NULL), AMIGO_ERR_NULL);
    size_t ns;
    double sites[AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL][3];
    ck_assert_int_eq(amigo_mission_robot_route(m, 0, &ns, sites), AMIGO_OK);
    ck_assert_uint_eq(ns, 1);
    ck_assert_int_eq(amigo_mission_robot_route(m, 2, &ns, sites), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_mission_robot_route(m, 0, NULL, sites), AMIGO_ERR_NULL);
    amigo_mission_destroy(m);
    amigo_mission_world_destroy(w);
}

START_TEST(determinism_same_seed_same_bits)
{
    run_once("1500", &R1, NULL);
    run_once("1500", &R2, NULL);
    ck_assert_uint_gt(R1.n, 100);
    ck_assert_uint_eq(R1.n, R2.n);
    ck_assert_uint_eq(R1.n_events, R2.n_events);
    ck_assert_int_eq(memcmp(R1.s, R2.s, R1.n * sizeof R1.s[0]), 0);
    /* the run did something: the robot left the ground */
    double hmax = 0;
    for (size_t k = 0; k < R1.n; ++k) hmax = fmax(hmax, R1.s[k].altitude_m);
    ck_assert(hmax > 1.0);
}
END_TEST

START_TEST(end_to_end_one_robot_reaches_its_site)
{
    amigo_mission_robot_stats st;
    run_once("8000", &R1, &st);
    ck_assert_uint_eq(st.sites_planned, 1);
    ck_assert_msg(st.sites_reached == 1, "sites reached %zu, hops %zu, failed %d", st.sites_reached, st.hops, st.failed);
    ck_assert(st.done && !st.failed);
    ck_assert_uint_ge(st.hops, 1);
    ck_assert_uint_ge(st.n_landing, 1);
    ck_assert(st.landing_errors_m[st.n_landing - 1] <= SC.params.site_tolerance_m);
    ck_assert(st.propellant_kg > 0 && st.propellant_kg < SC.params.propellant_kg);
    /* the final sample rests upright on the surface near the site */
    const amigo_mission_sample *last = &R1.s[R1.n - 1];
    ck_assert(last->altitude_m > 0.05 && last->altitude_m < 0.2);
    double d[3], site[3] = { -64.03, -11.29, 112.61 };
    amigo_v3_sub(d, last->r_BO_A_m, site);
    ck_assert(amigo_v3_norm(d) <= SC.params.site_tolerance_m + 0.2);
}
END_TEST

/* ---------------------------------------------------------------- navigation (issue 8 item 1) */

/* amigo1 of the default swarm, first site only: on +x of Itokawa, so the mothership (station over +x of
 * asteroid_inertial) sees it at t = 0 and the first hop can be planned from the track */
#define NAV_HOP                                                                                                       \
    BODY_FULL "robots:\n  - name: amigo1\n    start_m: [62.38, 17.89, 112.40]\n    sites_m: [[54.35, 19.78, 113.51]]\n" \
              "params:\n  gains_file: config/asmc.yaml\n  dwell_s: 60\n  t_max_s: 8000\n  navigation: %s\n"

static void nav_run(const char *nav, amigo_mission_robot_stats *st, amigo_mission_nav_info *ni)
{
    char text[2048];
    snprintf(text, sizeof text, NAV_HOP, nav);
    const char *p = write_file("nav.yaml", text);
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    ck_assert_msg(amigo_scenario_load(p, NULL, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    amigo_mission_world *w = NULL;
    ck_assert_msg(amigo_mission_world_create(&SC, &w, &eb) == AMIGO_OK, "%s", eb.msg);
    amigo_mission *m = NULL;
    NAV_CREATE(w, &SC, &m, &eb);
    amigo_mission_nav_info n0;
    ck_assert_int_eq(amigo_mission_robot_nav_get(m, 0, &n0), AMIGO_OK);
    ck_assert_int_eq(n0.source, AMIGO_MISSION_NAV_NONE);
    ck_assert_int_eq(amigo_mission_run(m), AMIGO_INFO_EVENT);
    ck_assert_int_eq(amigo_mission_robot_stats_get(m, 0, st), AMIGO_OK);
    ck_assert_int_eq(amigo_mission_robot_nav_get(m, 0, ni), AMIGO_OK);
    ck_assert_int_eq(amigo_mission_robot_nav_get(NULL, 0, ni), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_robot_nav_get(m, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_robot_nav_get(m, 1, ni), AMIGO_ERR_RANGE);
    amigo_mission_destroy(m);
    amigo_mission_world_destroy(w);
}

START_TEST(navigation_tracking_vs_truth)
{
    amigo_mission_robot_stats st_t, st_k;
    amigo_mission_nav_info nt, nk;
    /* truth: the planned launch point IS the true one, bit for bit */
    nav_run("truth", &st_t, &nt);
    ck_assert_int_eq(nt.source, AMIGO_MISSION_NAV_TRUTH);
    ck_assert_uint_ge(nt.n_truth, 1);
    ck_assert_uint_eq(nt.n_tracking + nt.n_fallback + nt.n_dead_reckoning, 0);
    ck_assert_int_eq(memcmp(nt.planned_launch_A_m, nt.true_launch_A_m, sizeof nt.true_launch_A_m), 0);
    ck_assert_msg(st_t.sites_reached == 1 && st_t.done, "truth: sites %zu done %d", st_t.sites_reached, st_t.done);
    /* tracking: every plan from a fresh track, the site still reached */
    nav_run("tracking", &st_k, &nk);
    ck_assert_msg(st_k.sites_reached == 1 && st_k.done && !st_k.failed, "tracking: sites %zu hops %zu done %d",
                  st_k.sites_reached, st_k.hops, st_k.done);
    ck_assert_int_eq(nk.source, AMIGO_MISSION_NAV_TRACKING);
    ck_assert_uint_ge(nk.n_tracking, 1);
    ck_assert_uint_eq(nk.n_truth + nk.n_fallback, 0);
    ck_assert(isfinite(nk.sigma_m) && nk.sigma_m > 0);
    double d[3];
    amigo_v3_sub(d, nk.planned_launch_A_m, nk.true_launch_A_m);
    double e = amigo_v3_norm(d);
    /* the estimate agrees with its covariance: |error| <= 4 sigma_3D (3-dof chi-square, P(> 16) = 0.1 %) */
    ck_assert_msg(nk.estimate_error_m <= 4.0 * nk.sigma_m, "estimate error %.3f m, sigma %.3f m", nk.estimate_error_m,
                  nk.sigma_m);
    /* the planned launch point is the estimate's projection: it differs from the truth (a noisy estimate is
     * never exact) by the estimate's error at most, + 5 cm for the projection across facet edges of the
     * Gaskell mesh (the projection is 1-Lipschitz on a plane) */
    ck_assert_msg(e > 1e-6 && e <= nk.estimate_error_m + 0.05, "launch point %.4f m from truth, estimate error %.4f m", e,
                  nk.estimate_error_m);
    /* the flown path changed: the navigation error enters the landing error */
    ck_assert_uint_ge(st_k.n_landing, 1);
    ck_assert(st_k.landing_errors_m[0] != st_t.landing_errors_m[0]);
    ck_assert(st_k.landing_errors_m[st_k.n_landing - 1] <= SC.params.site_tolerance_m);
}
END_TEST

/* site pool by the planner's hop delta-v (params.assignment_cost = hop): two robots, two pool sites
 * listed in the "wrong" order (the first is amigo3's, 10 m from it, 130 m from amigo1); the optimal
 * assignment gives each robot its near site (the far pairs are > max_hop_m and cost several hops) */
#define POOL_HOP                                                                                                      \
    BODY_FULL "robots:\n  - name: amigo1\n    start_m: [62.38, 17.89, 112.40]\n"                                    \
              "  - name: amigo3\n    start_m: [-75.13, 27.35, 110.05]\n"                                              \
              "site_pool_m: [[-70.04, 20.08, 112.20], [54.35, 19.78, 113.51]]\n"                                       \
              "params:\n  gains_file: config/asmc.yaml\n  assignment_cost: %s\n"

START_TEST(site_pool_by_hop_cost)
{
    const char *costs[2] = { "distance", "hop" };
    for (int c = 0; c < 2; ++c) {
        char text[2048];
        snprintf(text, sizeof text, POOL_HOP, costs[c]);
        const char *p = write_file("pool.yaml", text);
        amigo_errbuf eb;
        eb.msg[0] = '\0';
        ck_assert_msg(amigo_scenario_load(p, NULL, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
        ck_assert_int_eq(SC.params.assignment_cost, c == 0 ? AMIGO_SCENARIO_COST_DISTANCE : AMIGO_SCENARIO_COST_HOP);
        amigo_mission_world *w = NULL;
        ck_assert_msg(amigo_mission_world_create(&SC, &w, &eb) == AMIGO_OK, "%s", eb.msg);
        amigo_mission *m = NULL;
        NAV_CREATE(w, &SC, &m, &eb);
        const double near[2][3] = { { 54.35, 19.78, 113.51 }, { -70.04, 20.08, 112.20 } };
        for (size_t i = 0; i < 2; ++i) {
            size_t ns = 0;
            double sites[AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL][3];
            ck_assert_int_eq(amigo_mission_robot_route(m, i, &ns, sites), AMIGO_OK);
            ck_assert_msg(ns == 1, "%s: robot %zu has %zu sites", costs[c], i, ns);
            double d[3];
            amigo_v3_sub(d, sites[0], near[i]);
            /* the route holds the site projected onto the surface: within site_surface_tol_m of the input */
            ck_assert_msg(amigo_v3_norm(d) <= SC.params.site_surface_tol_m, "%s: robot %zu got a site %.1f m from its near one",
                          costs[c], i, amigo_v3_norm(d));
            amigo_mission_robot_stats st;
            ck_assert_int_eq(amigo_mission_robot_stats_get(m, i, &st), AMIGO_OK);
            ck_assert_uint_eq(st.sites_planned, 1);
        }
        amigo_mission_destroy(m);
        amigo_mission_world_destroy(w);
    }
}
END_TEST

START_TEST(null_arguments)
{
    amigo_errbuf eb;
    amigo_mission_world *w = NULL;
    amigo_mission *m = NULL;
    ck_assert_int_eq(amigo_mission_world_create(NULL, &w, &eb), AMIGO_ERR_NULL);
    amigo_scenario_default(&SC);
    ck_assert_int_eq(amigo_mission_world_create(&SC, NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_world_create(&SC, &w, &eb), AMIGO_ERR_PARAM); /* no robots */
    SC.params.dt_s = -1;
    ck_assert_int_eq(amigo_mission_world_create(&SC, &w, &eb), AMIGO_ERR_PARAM);
    amigo_robot_params rp = amigo_robot_params_default();
    ck_assert_int_eq(amigo_mission_create(NULL, &SC, &rp, 0, 0, &m, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_step(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_run(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_mission_set_callbacks(NULL, NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert(isnan(amigo_mission_time(NULL)));
    ck_assert_uint_eq(amigo_mission_n_robots(NULL), 0);
    ck_assert_uint_eq(amigo_mission_n_active(NULL), 0);
    ck_assert_uint_eq(amigo_mission_hops_done(NULL), 0);
    ck_assert_int_eq(amigo_mission_finished(NULL), 0);
    ck_assert_ptr_null(amigo_mission_world_bvh(NULL));
    amigo_mission_destroy(NULL);
    amigo_mission_world_destroy(NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mission");
    TCase *tc = tcase_create("core");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, site_inside_above_unreachable);
    tcase_add_test(tc, burn_retarget_vs_independent_propagation);
    tcase_add_test(tc, determinism_same_seed_same_bits);
    tcase_add_test(tc, end_to_end_one_robot_reaches_its_site);
    tcase_add_test(tc, navigation_tracking_vs_truth);
    tcase_add_test(tc, site_pool_by_hop_cost);
    tcase_add_test(tc, null_arguments);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
