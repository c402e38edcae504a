/* Unit tests of scenario.h (the YAML scenario parser).
 * Reference: the scenario files written by each test (their values are read back exactly: a YAML
 * number is parsed by strtod, so the doubles must be == to the same literal parsed by strtod), and
 * for every bad-scenario case the message must name the file, the line and the key (substring
 * checks on the exact "<file>:<line>: <key>: <problem>" form). No tolerance is involved. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amigo_swarm/scenario.h"
#include "tmp_files.h"

static char g_dir[256];
static amigo_scenario SC;

static const char *write_file(const char *name, const char *text) { return tmp_write_file(g_dir, name, text); }

static void setup(void)
{
    tmp_dir_make(g_dir, sizeof g_dir, "scenario");
    /* a tiny shape file the scenario can reference */
    write_file("cube.obj", "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
                           "f 4 1 5\nf 4 5 8\n");
}

static void teardown(void) { tmp_dir_remove(g_dir); }

#define BODY "body:\n  name: cube\n  shape: cube.obj\n  units: m\n  gm_m3s2: 1.5\n  period_s: 3600\n"
#define ROBOT "robots:\n  - name: r1\n    start_m: [0, 0, 1]\n    sites_m: [[1, 0, 0], [0, 1, 0]]\n"

/* load text, expect failure status st, and a message containing every needle */
static void expect_fail(const char *text, amigo_status st, const char *n1, const char *n2, const char *n3)
{
    const char *p = write_file("bad.yaml", text);
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    amigo_status got = amigo_scenario_load(p, g_dir, &SC, &eb);
    ck_assert_msg(got == st, "status %d (%s), expected %d; msg: %s", got, amigo_status_str(got), st, eb.msg);
    ck_assert_msg(strstr(eb.msg, p) != NULL, "message does not name the file: %s", eb.msg);
    if (n1) ck_assert_msg(strstr(eb.msg, n1) != NULL, "'%s' not in: %s", n1, eb.msg);
    if (n2) ck_assert_msg(strstr(eb.msg, n2) != NULL, "'%s' not in: %s", n2, eb.msg);
    if (n3) ck_assert_msg(strstr(eb.msg, n3) != NULL, "'%s' not in: %s", n3, eb.msg);
}

START_TEST(good_scenario_round_trip)
{
    const char *p = write_file("good.yaml", "scenario: test_one\nseed: 42\n" BODY ROBOT
                                            "params:\n  mu: 0.35\n  dt_s: 0.25\n  h_flight_s: 0.25\n  max_correction_hops: 3\n"
                                            "dispersions:\n  inertia_frac: 0.2\n  nozzle_fail_prob: 0.5\n");
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_str_eq(SC.name, "test_one");
    ck_assert_uint_eq(SC.seed, 42);
    ck_assert_str_eq(SC.body.name, "cube");
    ck_assert_int_eq(SC.body.units, AMIGO_SHAPE_UNITS_M);
    ck_assert(SC.body.gm_m3s2 == 1.5);
    ck_assert(SC.body.period_s == 3600.0);
    ck_assert(strstr(SC.body.shape_path, "cube.obj") != NULL);
    ck_assert_uint_eq(SC.n_robots, 1);
    ck_assert_str_eq(SC.robots[0].name, "r1");
    ck_assert(SC.robots[0].start_A_m[2] == 1.0);
    ck_assert_uint_eq(SC.robots[0].n_sites, 2);
    ck_assert(SC.robots[0].sites_A_m[1][1] == 1.0);
    ck_assert_int_eq(SC.robots[0].site_line[0], 12);
    ck_assert(SC.params.mu == 0.35);
    ck_assert(SC.params.dt_s == 0.25);
    ck_assert_int_eq(SC.params.max_correction_hops, 3);
    ck_assert(SC.disp.inertia_frac == 0.2);
    ck_assert(SC.disp.nozzle_fail_prob == 0.5);
    ck_assert(SC.asmc.dt_s == 0.25); /* the controller runs at the lockstep period */
    /* defaults kept where the file is silent */
    amigo_scenario_params d = amigo_scenario_params_default();
    ck_assert(SC.params.dwell_s == d.dwell_s);
    ck_assert(SC.params.thrust_n == d.thrust_n);
    ck_assert(d.upright_ok_rad == 0.35 && SC.params.upright_ok_rad == d.upright_ok_rad); /* scenario.h default */
}
END_TEST

START_TEST(default_name_is_stem)
{
    const char *p = write_file("my_mission.yaml", BODY ROBOT);
    ck_assert_int_eq(amigo_scenario_load(p, g_dir, &SC, NULL), AMIGO_OK);
    ck_assert_str_eq(SC.name, "my_mission");
    ck_assert_uint_eq(SC.seed, 1);
}
END_TEST

START_TEST(unknown_top_level_key)
{
    expect_fail(BODY ROBOT "bogus: 3\n", AMIGO_ERR_PARSE, ":11: bogus", "unknown key", NULL);
}
END_TEST

START_TEST(unknown_param_key)
{
    expect_fail(BODY ROBOT "params:\n  mu: 0.3\n  stiffnes: 5\n", AMIGO_ERR_PARSE, ":13: params.stiffnes", "unknown key", NULL);
}
END_TEST

START_TEST(unknown_robot_key)
{
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 0, 1]\n    colour: red\n    sites_m: [[1, 0, 0]]\n",
                AMIGO_ERR_PARSE, ":10: robots[0].colour", "unknown key", NULL);
}
END_TEST

START_TEST(unknown_body_key)
{
    expect_fail("body:\n  name: cube\n  shape: cube.obj\n  mass: 3\n  gm_m3s2: 1\n  period_s: 1\n" ROBOT,
                AMIGO_ERR_PARSE, ":4: body.mass", "unknown key", NULL);
}
END_TEST

START_TEST(missing_value)
{
    expect_fail(BODY ROBOT "params:\n  mu:\n", AMIGO_ERR_PARSE, ":12: params.mu", "missing value", NULL);
}
END_TEST

START_TEST(missing_required_key)
{
    expect_fail("body:\n  name: cube\n  shape: cube.obj\n  period_s: 3600\n" ROBOT, AMIGO_ERR_PARSE, ":2: body.gm_m3s2",
                "missing (required)", NULL);
    expect_fail(BODY "robots:\n  - name: r1\n    sites_m: [[1, 0, 0]]\n", AMIGO_ERR_PARSE, "robots[0].start_m",
                "missing (required)", NULL);
    expect_fail(ROBOT, AMIGO_ERR_PARSE, "body", "missing (required)", NULL);
}
END_TEST

START_TEST(wrong_type_number)
{
    expect_fail(BODY ROBOT "params:\n  dwell_s: ten\n", AMIGO_ERR_PARSE, ":12: params.dwell_s", "expected a number", "'ten'");
    expect_fail(BODY ROBOT "params:\n  dwell_s: \"10\"\n", AMIGO_ERR_PARSE, ":12: params.dwell_s", "quoted", NULL);
    expect_fail(BODY ROBOT "params:\n  max_correction_hops: 1.5\n", AMIGO_ERR_PARSE, "params.max_correction_hops",
                "integer", NULL);
}
END_TEST

START_TEST(wrong_type_vector)
{
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 1]\n    sites_m: [[1, 0, 0]]\n", AMIGO_ERR_PARSE,
                ":9: robots[0].start_m", "3 numbers", NULL);
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 1, 2]\n    sites_m: 5\n", AMIGO_ERR_PARSE,
                ":10: robots[0].sites_m", "list", NULL);
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 1, 2]\n    sites_m: [[1, x, 0]]\n", AMIGO_ERR_PARSE,
                "robots[0].sites_m", "'x'", NULL);
    expect_fail(BODY "robots: 3\n", AMIGO_ERR_PARSE, ":7: robots", "list of robots", NULL);
    expect_fail("body:\n  name: cube\n  shape: cube.obj\n  units: furlong\n  gm_m3s2: 1\n  period_s: 1\n" ROBOT,
                AMIGO_ERR_PARSE, ":4: body.units", "km or m", NULL);
    expect_fail("body:\n  name: cube\n  shape: cube.obj\n  zero_based: maybe\n  gm_m3s2: 1\n  period_s: 1\n" ROBOT,
                AMIGO_ERR_PARSE, ":4: body.zero_based", "true or false", NULL);
}
END_TEST

START_TEST(out_of_range)
{
    expect_fail(BODY ROBOT "params:\n  dt_s: -1\n", AMIGO_ERR_PARAM, "params: dt_s", "> 0", NULL);
    expect_fail(BODY ROBOT "params:\n  h_contact_s: 1.0\n", AMIGO_ERR_PARAM, "h_contact_s", NULL, NULL);
    expect_fail(BODY ROBOT "dispersions:\n  inertia_frac: 1.5\n", AMIGO_ERR_PARAM, "dispersions: inertia_frac", NULL, NULL);
    expect_fail(BODY ROBOT "params:\n  cone_rad: 2\n", AMIGO_ERR_PARAM, "cone_rad", NULL, NULL);
    expect_fail(BODY ROBOT "params:\n  upright_mode: 2\n", AMIGO_ERR_PARAM, "upright_mode", "0 or 1", NULL);
    expect_fail(BODY ROBOT "params:\n  upright_ok_rad: 0.7\n", AMIGO_ERR_PARAM, "upright_ok_rad",
                "(0, upright_tilt_rad]", NULL); /* above the default upright_tilt_rad 0.6 */
    expect_fail(BODY ROBOT "params:\n  upright_ok_rad: 0\n", AMIGO_ERR_PARAM, "upright_ok_rad", NULL, NULL);
    expect_fail("body:\n  name: cube\n  shape: cube.obj\n  gm_m3s2: -1\n  period_s: 3600\n" ROBOT, AMIGO_ERR_PARAM,
                "body.gm_m3s2", "> 0", NULL);
}
END_TEST

START_TEST(navigation_and_assignment_cost_keys)
{
    /* defaults: truth navigation, distance cost */
    const char *p = write_file("nav.yaml", BODY ROBOT);
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_int_eq(SC.params.navigation, AMIGO_SCENARIO_NAV_TRUTH);
    ck_assert_int_eq(SC.params.assignment_cost, AMIGO_SCENARIO_COST_DISTANCE);
    ck_assert_int_eq(amigo_scenario_params_default().navigation, AMIGO_SCENARIO_NAV_TRUTH);
    /* the words read back */
    p = write_file("nav.yaml", BODY ROBOT "params:\n  navigation: tracking\n  assignment_cost: hop\n");
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_int_eq(SC.params.navigation, AMIGO_SCENARIO_NAV_TRACKING);
    ck_assert_int_eq(SC.params.assignment_cost, AMIGO_SCENARIO_COST_HOP);
    p = write_file("nav.yaml", BODY ROBOT "params:\n  navigation: truth\n  assignment_cost: distance\n");
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_int_eq(SC.params.navigation, AMIGO_SCENARIO_NAV_TRUTH);
    ck_assert_int_eq(SC.params.assignment_cost, AMIGO_SCENARIO_COST_DISTANCE);
    /* bad words: file, line, key, the accepted words */
    expect_fail(BODY ROBOT "params:\n  navigation: gps\n", AMIGO_ERR_PARSE, ":12: params.navigation",
                "truth or tracking", "'gps'");
    expect_fail(BODY ROBOT "params:\n  navigation: [truth]\n", AMIGO_ERR_PARSE, ":12: params.navigation",
                "truth or tracking", NULL);
    expect_fail(BODY ROBOT "params:\n  navigation:\n", AMIGO_ERR_PARSE, ":12: params.navigation", NULL, NULL);
    expect_fail(BODY ROBOT "params:\n  dwell_s: 10\n  assignment_cost: propellant\n", AMIGO_ERR_PARSE,
                ":13: params.assignment_cost", "distance or hop", NULL);
    /* validate() rejects out-of-range values set in code */
    amigo_scenario_default(&SC);
    SC.params.navigation = (amigo_scenario_navigation)2;
    ck_assert_int_eq(amigo_scenario_validate(&SC, &eb), AMIGO_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(eb.msg, "navigation"));
    amigo_scenario_default(&SC);
    SC.params.assignment_cost = (amigo_scenario_assignment_cost)-1;
    ck_assert_int_eq(amigo_scenario_validate(&SC, &eb), AMIGO_ERR_PARAM);
    ck_assert_ptr_nonnull(strstr(eb.msg, "assignment_cost"));
}
END_TEST

START_TEST(missing_shape_file)
{
    expect_fail("body:\n  name: cube\n  shape: nowhere.obj\n  gm_m3s2: 1\n  period_s: 1\n" ROBOT, AMIGO_ERR_IO,
                ":3: body.shape", "nowhere.obj", "not found");
}
END_TEST

START_TEST(yaml_syntax_error)
{
    expect_fail(BODY ROBOT "params: [1, 2\n", AMIGO_ERR_PARSE, "(syntax)", NULL, NULL);
}
END_TEST

START_TEST(sites_rules)
{
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 0, 1]\n", AMIGO_ERR_PARSE, "robots", "no sites", NULL);
    expect_fail(BODY ROBOT "site_pool_m: [[1, 1, 1]]\n", AMIGO_ERR_PARSE, "site_pool_m", "not both", NULL);
    expect_fail(BODY "robots:\n  - name: r1\n    start_m: [0, 0, 1]\n    sites_m: [[1, 0, 0]]\n"
                     "  - name: r1\n    start_m: [0, 0, -1]\n",
                AMIGO_ERR_PARSE, "robots[1].name", "duplicate", NULL);
    expect_fail(BODY "robots: []\n", AMIGO_ERR_PARSE, "robots", "at least one", NULL);
}
END_TEST

START_TEST(site_pool_ok)
{
    const char *p = write_file("pool.yaml", BODY "robots:\n  - name: a\n    start_m: [0, 0, 1]\n  - name: b\n"
                                                 "    start_m: [0, 0, -1]\nsite_pool_m:\n  - [1, 0, 0]\n  - [0, 1, 0]\n  - [0, -1, 0]\n");
    amigo_errbuf eb;
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_uint_eq(SC.n_pool, 3);
    ck_assert_int_eq(SC.pool_line[2], 15);
    ck_assert(SC.pool_A_m[2][1] == -1.0);
}
END_TEST

START_TEST(gains_file)
{
    write_file("gains.yaml", "# test gains\nk1: 0.03\ntau: [1.0e-2, 1.0e-2, 3.0e-3]\n");
    const char *p = write_file("g.yaml", BODY ROBOT "params:\n  gains_file: gains.yaml\n");
    amigo_errbuf eb;
    ck_assert_msg(amigo_scenario_load(p, g_dir, &SC, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert(SC.asmc.k1 == 0.03);
    ck_assert(SC.asmc.tau[2] == 3.0e-3);
    ck_assert(SC.asmc.beta == amigo_asmc_params_default().beta);
    write_file("gains.yaml", "k1: 0.03\nkappa: 2\n");
    amigo_asmc_params a = amigo_asmc_params_default();
    char gp[512];
    snprintf(gp, sizeof gp, "%s/gains.yaml", g_dir);
    ck_assert_int_eq(amigo_scenario_load_gains(gp, &a, &eb), AMIGO_ERR_PARSE);
    ck_assert(strstr(eb.msg, ":2: kappa: unknown key") != NULL);
    write_file("gains.yaml", "k1: -1\n");
    ck_assert_int_eq(amigo_scenario_load_gains(gp, &a, &eb), AMIGO_ERR_PARAM);
    ck_assert(a.k1 == amigo_asmc_params_default().k1); /* untouched on failure */
    ck_assert_int_eq(amigo_scenario_load_gains("/nonexistent/gains.yaml", &a, &eb), AMIGO_ERR_IO);
    ck_assert_int_eq(amigo_scenario_load_gains(NULL, &a, &eb), AMIGO_ERR_NULL);
    expect_fail(BODY ROBOT "params:\n  gains_file: missing_gains.yaml\n", AMIGO_ERR_IO, "params.gains_file", "not found", NULL);
}
END_TEST

START_TEST(null_and_validate)
{
    amigo_errbuf eb;
    ck_assert_int_eq(amigo_scenario_load(NULL, NULL, &SC, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_scenario_load("x.yaml", NULL, NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_scenario_load("/nonexistent/x.yaml", NULL, &SC, &eb), AMIGO_ERR_IO);
    ck_assert(strstr(eb.msg, "/nonexistent/x.yaml") != NULL);
    ck_assert_int_eq(amigo_scenario_default(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_scenario_validate(NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_scenario_default(&SC), AMIGO_OK);
    ck_assert_int_eq(amigo_scenario_validate(&SC, &eb), AMIGO_OK);
    SC.params.mu = NAN;
    ck_assert_int_eq(amigo_scenario_validate(&SC, &eb), AMIGO_ERR_PARAM);
    amigo_scenario_default(&SC);
    SC.disp.nozzle_fail_prob = 2;
    ck_assert_int_eq(amigo_scenario_validate(&SC, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "nozzle_fail_prob") != NULL);
}
END_TEST

START_TEST(bundled_scenarios_load)
{
    /* every scenario shipped in scenarios/ parses and validates */
    const char *names[] = { "default_swarm.yaml", "bennu_single_hop.yaml", "itokawa_figure9.yaml" };
    for (size_t i = 0; i < 3; ++i) {
        char p[512];
        snprintf(p, sizeof p, "%s/../../../scenarios/%s", AMIGO_DATA_DIR, names[i]);
        amigo_errbuf eb;
        eb.msg[0] = '\0';
        ck_assert_msg(amigo_scenario_load(p, NULL, &SC, &eb) == AMIGO_OK, "%s: %s", names[i], eb.msg);
        ck_assert_uint_ge(SC.n_robots, 1);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scenario");
    TCase *tc = tcase_create("core");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, good_scenario_round_trip);
    tcase_add_test(tc, default_name_is_stem);
    tcase_add_test(tc, unknown_top_level_key);
    tcase_add_test(tc, unknown_param_key);
    tcase_add_test(tc, unknown_robot_key);
    tcase_add_test(tc, unknown_body_key);
    tcase_add_test(tc, missing_value);
    tcase_add_test(tc, missing_required_key);
    tcase_add_test(tc, wrong_type_number);
    tcase_add_test(tc, wrong_type_vector);
    tcase_add_test(tc, out_of_range);
    tcase_add_test(tc, navigation_and_assignment_cost_keys);
    tcase_add_test(tc, missing_shape_file);
    tcase_add_test(tc, yaml_syntax_error);
    tcase_add_test(tc, sites_rules);
    tcase_add_test(tc, site_pool_ok);
    tcase_add_test(tc, gains_file);
    tcase_add_test(tc, null_and_validate);
    tcase_add_test(tc, bundled_scenarios_load);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
