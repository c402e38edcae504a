/* Unit tests of asmc_yaml.h (ASMC gains from a YAML file, libyaml).
 * References: files written by the test with known decimal values, and config/asmc.yaml, whose values
 * are written out below from the file's text. Before the hand-written parser of amigo_attitude was
 * removed, both readers were run on config/asmc.yaml onto the same poisoned struct and gave
 * byte-identical results (the old reader's key set lacks u_levels_xy, which that file does not set), so
 * the literals here are also what the old parser read. Tolerance: exact equality. Both sides are the
 * correctly rounded double of the same decimal text (strtod and the C compiler), so this is a
 * determinism-style bit comparison, not a numerical one.
 * Every error kind of the documented format has a test: unknown key, duplicated key, missing value
 * (scalar and list), wrong type (word, quoted number, list for a number, number for a list, mapping,
 * short list, a word in a list), non-finite and overflowing numbers, top level not a mapping, empty
 * file, two documents, YAML syntax; each checks the status, the "<path>:<line>: <key>:" of the message
 * and that the output is untouched. Also NULL arguments, a missing file and a directory (I/O), and
 * values that fail amigo_asmc_params_validate (PARAM). */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amigo_check.h"
#include "amigo_gnc/asmc_yaml.h"

#ifndef AMIGO_CONFIG_DIR
#error "AMIGO_CONFIG_DIR (the repository's config/ directory) must be defined by the build"
#endif

static char g_dir[64];

/* Write text to <tmpdir>/name; the path is returned in a static buffer per call slot. */
static const char *write_file(const char *name, const char *text)
{
    static char path[4][128];
    static int slot = 0;
    slot = (slot + 1) % 4;
    if (g_dir[0] == '\0') {
        snprintf(g_dir, sizeof g_dir, "/tmp/amigo_test_asmc_yaml_XXXXXX");
        ck_assert_ptr_nonnull(mkdtemp(g_dir));
    }
    snprintf(path[slot], sizeof path[slot], "%s/%s", g_dir, name);
    FILE *f = fopen(path[slot], "w");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_ge(fputs(text, f), 0);
    ck_assert_int_eq(fclose(f), 0);
    return path[slot];
}

static void remove_file(const char *path)
{
    unlink(path);
    rmdir(g_dir);
    g_dir[0] = '\0';
}

/* A struct with every field set to a value no test file uses (and valid, so a partial file validates). */
static amigo_asmc_params sentinel(void)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    p.k1 = 0.0123;
    p.beta = 1.75;
    p.dt_s = 0.25;
    return p;
}

START_TEST(good_file_every_key_flow_and_block_lists)
{
    const char *path = write_file("good.yaml",
                                  "# every key, flow and block lists, comments, blank lines\n"
                                  "k1: 0.03   # [1/s]\n"
                                  "tau: [2.0e-2, 3.0e-2, 4.0e-3]\n"
                                  "sigma:\n"
                                  "  - 1.0e-7\n"
                                  "  - 2.0e-7\n"
                                  "  - 3.0e-8\n"
                                  "\n"
                                  "beta: 2.5\n"
                                  "p: 3e-6\n"
                                  "k2_0: 0.5e-2\n"
                                  "k3_0: 2.0e-6\n"
                                  "k2_max: 4.0e-2\n"
                                  "k3_max: 8.0e-6\n"
                                  "adapt_deadzone: 0\n"
                                  "omega_slew_max: 0.02\n"
                                  "u_levels_xy: [1.0e-7, 2.0e-7, 3.0e-7]\n"
                                  "u_max_z: 2.0e-4\n"
                                  "dt_s: 0.25\n");
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_asmc_params_load_yaml(path, &p, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert(p.k1 == 0.03);
    ck_assert(p.tau[0] == 2.0e-2 && p.tau[1] == 3.0e-2 && p.tau[2] == 4.0e-3);
    ck_assert(p.sigma[0] == 1.0e-7 && p.sigma[1] == 2.0e-7 && p.sigma[2] == 3.0e-8);
    ck_assert(p.beta == 2.5);
    ck_assert(p.p == 3e-6);
    ck_assert(p.k2_0 == 0.5e-2 && p.k3_0 == 2.0e-6 && p.k2_max == 4.0e-2 && p.k3_max == 8.0e-6);
    ck_assert(p.adapt_deadzone == 0.0 && p.omega_slew_max == 0.02);
    ck_assert(p.u_levels_xy[0] == 1.0e-7 && p.u_levels_xy[1] == 2.0e-7 && p.u_levels_xy[2] == 3.0e-7);
    ck_assert(p.u_max_z == 2.0e-4 && p.dt_s == 0.25);
    ck_assert_int_eq(amigo_asmc_params_validate(&p), AMIGO_OK);
    /* err may be NULL */
    amigo_asmc_params q = amigo_asmc_params_default();
    ck_assert_int_eq(amigo_asmc_params_load_yaml(path, &q, NULL), AMIGO_OK);
    ck_assert(memcmp(&p, &q, sizeof p) == 0);
    remove_file(path);
}
END_TEST

START_TEST(partial_file_keeps_the_callers_values)
{
    const char *path = write_file("partial.yaml", "k1: 0.04\nsigma: [1.0e-7, 1.0e-7, 1.0e-8]\n");
    const amigo_asmc_params s = sentinel();
    amigo_asmc_params p = s;
    ck_assert_int_eq(amigo_asmc_params_load_yaml(path, &p, NULL), AMIGO_OK);
    amigo_asmc_params want = s;
    want.k1 = 0.04;
    want.sigma[0] = 1.0e-7;
    want.sigma[1] = 1.0e-7;
    want.sigma[2] = 1.0e-8;
    ck_assert(memcmp(&p, &want, sizeof p) == 0);
    remove_file(path);
}
END_TEST

START_TEST(config_asmc_yaml_reads_as_the_old_parser_did)
{
    /* onto a struct whose every field differs from the file: each of the file's 13 keys must land */
    amigo_asmc_params p = sentinel();
    p.tau[0] = p.tau[1] = p.tau[2] = 7.0;
    p.sigma[0] = p.sigma[1] = p.sigma[2] = 7e-7;
    p.p = p.k2_0 = p.k3_0 = 7e-9;
    p.k2_max = p.k3_max = 7.0;
    p.adapt_deadzone = p.omega_slew_max = 7.0;
    p.u_max_z = 7e-3;
    const double lv[3] = {p.u_levels_xy[0], p.u_levels_xy[1], p.u_levels_xy[2]};
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_asmc_params_load_yaml(AMIGO_CONFIG_DIR "/asmc.yaml", &p, &eb) == AMIGO_OK, "%s", eb.msg);
    /* the numbers as config/asmc.yaml writes them */
    ck_assert(p.k1 == 0.02);
    ck_assert(p.omega_slew_max == 0.01);
    ck_assert(p.tau[0] == 1.0e-2 && p.tau[1] == 1.0e-2 && p.tau[2] == 2.0e-3);
    ck_assert(p.sigma[0] == 1.5e-7 && p.sigma[1] == 1.5e-7 && p.sigma[2] == 2.0e-8);
    ck_assert(p.beta == 1.5);
    ck_assert(p.p == 1.0e-6);
    ck_assert(p.k2_0 == 1.0e-2 && p.k3_0 == 1.0e-6);
    ck_assert(p.k2_max == 2.0e-2 && p.k3_max == 5.0e-6);
    ck_assert(p.adapt_deadzone == 2.0e-4);
    ck_assert(p.u_max_z == 1.0e-4);
    ck_assert(p.dt_s == 0.5);
    /* the file does not set the torque levels (they follow the actuator model) */
    ck_assert(p.u_levels_xy[0] == lv[0] && p.u_levels_xy[1] == lv[1] && p.u_levels_xy[2] == lv[2]);
    /* the file states that it holds amigo_asmc_params_default()'s numbers */
    amigo_asmc_params d = amigo_asmc_params_default();
    ck_assert(memcmp(&p, &d, sizeof p) == 0);
}
END_TEST

/* One malformed file: status, "<path>:<line>: <key>:" in the message, a word of the problem, output untouched. */
typedef struct bad_case {
    const char *text;
    amigo_status status;
    int line;
    const char *key;
    const char *problem;
} bad_case;

static const bad_case BAD[] = {
    {"k1: 0.02\ntua: [1, 2, 3]\n", AMIGO_ERR_PARSE, 2, "tua", "unknown key"},
    {"k1: 0.02\nbeta: 1.5\nk1: 0.03\n", AMIGO_ERR_PARSE, 3, "k1", "duplicate key"},
    {"beta: 1.5\nk1:\n", AMIGO_ERR_PARSE, 2, "k1", "missing value"},
    {"k1: ~\n", AMIGO_ERR_PARSE, 1, "k1", "missing value"},
    {"k1: null\n", AMIGO_ERR_PARSE, 1, "k1", "missing value"},
    {"k1: 0.02\ntau:\nbeta: 1.5\n", AMIGO_ERR_PARSE, 2, "tau", "missing value"},
    {"k1: abc\n", AMIGO_ERR_PARSE, 1, "k1", "expected a number, got 'abc'"},
    {"k1: 0.02x\n", AMIGO_ERR_PARSE, 1, "k1", "expected a number"},
    {"k1: \"0.02\"\n", AMIGO_ERR_PARSE, 1, "k1", "quoted"},
    {"k1: [0.02, 0.03, 0.04]\n", AMIGO_ERR_PARSE, 1, "k1", "expected a number"},
    {"k1: {a: 1}\n", AMIGO_ERR_PARSE, 1, "k1", "expected a number"},
    {"tau: 0.01\n", AMIGO_ERR_PARSE, 1, "tau", "expected a list of 3 numbers"},
    {"k1: 0.02\ntau: [1.0e-2, 1.0e-2]\n", AMIGO_ERR_PARSE, 2, "tau", "got 2 items"},
    {"tau: [1.0e-2, 1.0e-2, 2.0e-3, 1.0]\n", AMIGO_ERR_PARSE, 1, "tau", "got 4 items"},
    {"sigma:\n  - 1.5e-7\n  - x\n  - 2.0e-8\n", AMIGO_ERR_PARSE, 3, "sigma", "expected a number, got 'x'"},
    {"sigma: [1.5e-7, ~, 2.0e-8]\n", AMIGO_ERR_PARSE, 1, "sigma", "missing value"},
    {"k1: inf\n", AMIGO_ERR_PARSE, 1, "k1", "finite"},
    {"k1: nan\n", AMIGO_ERR_PARSE, 1, "k1", "finite"},
    {"k1: .inf\n", AMIGO_ERR_PARSE, 1, "k1", "expected a number"},
    {"k1: 1e999\n", AMIGO_ERR_PARSE, 1, "k1", "out of the range"},
    {"k1: 1e-400\n", AMIGO_ERR_PARSE, 1, "k1", "out of the range"},
    {"? [a, b]\n: 1\n", AMIGO_ERR_PARSE, 1, "(key)", "expected a gain name"},
    {"- k1\n- 0.02\n", AMIGO_ERR_PARSE, 1, "(top level)", "expected a mapping"},
    {"0.02\n", AMIGO_ERR_PARSE, 1, "(top level)", "expected a mapping"},
    {"# only a comment\n", AMIGO_ERR_PARSE, 1, "(top level)", "empty file"},
    {"", AMIGO_ERR_PARSE, 1, "(top level)", "empty file"},
    {"k1: 0.02\n---\nk1: 0.03\n", AMIGO_ERR_PARSE, 3, "(top level)", "more than one YAML document"},
    {"k1: 0.02\ntau: [1.0e-2, 1.0e-2\nbeta: 1.5\n", AMIGO_ERR_PARSE, 0, "(syntax)", ""},
    {"k1: 0.02\n  beta: 1.5\n", AMIGO_ERR_PARSE, 2, "(syntax)", ""},
    /* values that parse but fail amigo_asmc_params_validate */
    {"beta: 0.5\n", AMIGO_ERR_PARAM, 0, NULL, "amigo_asmc_params_validate"},
    {"k2_max: 1.0e-3\n", AMIGO_ERR_PARAM, 0, NULL, "amigo_asmc_params_validate"},
    {"tau: [1.0e-2, -1.0e-2, 2.0e-3]\n", AMIGO_ERR_PARAM, 0, NULL, "amigo_asmc_params_validate"},
    {"u_levels_xy: [3.0e-7, 2.0e-7, 1.0e-7]\n", AMIGO_ERR_PARAM, 0, NULL, "amigo_asmc_params_validate"},
    {"dt_s: 0\n", AMIGO_ERR_PARAM, 0, NULL, "amigo_asmc_params_validate"},
};

START_TEST(each_error_kind_names_file_line_key)
{
    const bad_case *c = &BAD[_i];
    const char *path = write_file("bad.yaml", c->text);
    const amigo_asmc_params s = sentinel();
    amigo_asmc_params p = s;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_asmc_params_load_yaml(path, &p, &eb);
    ck_assert_msg(st == c->status, "case %d: status %d (%s), want %d", _i, (int)st, eb.msg, (int)c->status);
    ck_assert_msg(memcmp(&p, &s, sizeof p) == 0, "case %d: output changed on failure", _i);
    char want[256];
    if (c->key == NULL) snprintf(want, sizeof want, "%s: ", path); /* validation: no single line */
    else if (c->line == 0) snprintf(want, sizeof want, "%s:", path); /* syntax: libyaml's line, checked below */
    else snprintf(want, sizeof want, "%s:%d: %s: ", path, c->line, c->key);
    ck_assert_msg(strncmp(eb.msg, want, strlen(want)) == 0, "case %d: message '%s' does not start with '%s'", _i,
                  eb.msg, want);
    if (c->key != NULL && c->line == 0) {
        /* syntax errors: some line of the file, then "(syntax)" */
        int ln = 0;
        char tag[16] = {0};
        ck_assert_msg(sscanf(eb.msg + strlen(want), "%d: %15s", &ln, tag) == 2, "case %d: '%s'", _i, eb.msg);
        ck_assert_msg(ln >= 2 && ln <= 4 && strcmp(tag, "(syntax):") == 0, "case %d: '%s'", _i, eb.msg);
    }
    ck_assert_msg(strstr(eb.msg, c->problem) != NULL, "case %d: message '%s' lacks '%s'", _i, eb.msg, c->problem);
    remove_file(path);
}
END_TEST

START_TEST(null_io_and_untouched)
{
    const amigo_asmc_params s = sentinel();
    amigo_asmc_params p = s;
    amigo_errbuf eb = {{0}};
    ck_assert_int_eq(amigo_asmc_params_load_yaml(NULL, &p, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_params_load_yaml(AMIGO_CONFIG_DIR "/asmc.yaml", NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_params_load_yaml(NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_params_load_yaml("/nonexistent/asmc.yaml", &p, &eb), AMIGO_ERR_IO);
    ck_assert_msg(strstr(eb.msg, "/nonexistent/asmc.yaml: cannot open") == eb.msg, "%s", eb.msg);
    /* a directory opens but cannot be read */
    ck_assert_int_eq(amigo_asmc_params_load_yaml(AMIGO_CONFIG_DIR, &p, &eb), AMIGO_ERR_IO);
    ck_assert_int_eq(amigo_asmc_params_load_yaml("/nonexistent/asmc.yaml", &p, NULL), AMIGO_ERR_IO);
    ck_assert(memcmp(&p, &s, sizeof p) == 0);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("asmc_yaml");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, good_file_every_key_flow_and_block_lists);
    tcase_add_test(tc, partial_file_keeps_the_callers_values);
    tcase_add_test(tc, config_asmc_yaml_reads_as_the_old_parser_did);
    tcase_add_loop_test(tc, each_error_kind_names_file_line_key, 0, (int)(sizeof BAD / sizeof BAD[0]));
    tcase_add_test(tc, null_io_and_untouched);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
