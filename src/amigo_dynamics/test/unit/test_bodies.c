/* Unit tests of bodies.h.
 *
 * References: data/oracles/body_constants.csv (GM, spin period, derived densities) and
 * data/PROVENANCE.md (vertex/face counts). Values are copied constants, so GM and period compare
 * exactly (to the last digit printed, 1e-12 relative); the GM-consistent densities of the csv are
 * printed with 5 digits (1973.5, 1190.9), so 0.05 kg/m^3; the Itokawa surface-gravity range of the csv
 * (6.11e-5 .. 8.58e-5 m/s^2 at the face centroids of the 16220-face mesh with GM 2.34268, printed with
 * 3 digits) is reproduced to half a unit of the last digit (0.005e-5 m/s^2).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/vec.h"

START_TEST(table_and_shapes)
{
    struct { const char *name; size_t nv, nf; double gm, period_h; } ref[] = {
        { "itokawa", 24578, 49152, 2.34268, 12.132 },
        { "itokawa_16220", 8112, 16220, 2.34268, 12.132 },
        { "itokawa_1622", 813, 1622, 2.34268, 12.132 },
        { "bennu", 7374, 14744, 4.892, 4.296057 },
        { "bennu_1474", 739, 1474, 4.892, 4.296057 },
        { "eros", 856, 1708, 4.46275472004e5, 5.27 },
        { "eros_7790", 3897, 7790, 4.46275472004e5, 5.27 },
    };
    ck_assert_uint_eq(amigo_body_count(), sizeof ref / sizeof ref[0]);
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; ++i) {
        const amigo_body_info *b = amigo_body_find(ref[i].name);
        ck_assert_ptr_nonnull(b);
        ck_assert_ptr_eq(b, amigo_body_at(i));
        ck_assert_str_eq(b->name, ref[i].name);
        ck_assert_double_eq_tol(b->gm_m3s2, ref[i].gm, 1e-12 * ref[i].gm);
        ck_assert_double_eq_tol(b->period_s, ref[i].period_h * 3600.0, 1e-12 * ref[i].period_h * 3600.0);
        ck_assert_ptr_nonnull(b->provenance);
        ck_assert(strlen(b->provenance) > 40);
        ck_assert_ptr_nonnull(strstr(b->shape_file, "shapes/"));
        amigo_shape s;
        amigo_errbuf eb = { { 0 } };
        ck_assert_msg(amigo_body_load_shape(b, NULL, &s, &eb) == AMIGO_OK, "%s: %s", b->name, eb.msg);
        ck_assert_uint_eq(s.n_vertices, ref[i].nv);
        ck_assert_uint_eq(s.n_faces, ref[i].nf);
        amigo_shape_free(&s);
    }
    ck_assert_ptr_null(amigo_body_find("ceres"));
    ck_assert_ptr_null(amigo_body_find("Itokawa"));
    ck_assert_ptr_null(amigo_body_find(NULL));
    ck_assert_ptr_null(amigo_body_at(amigo_body_count()));
    ck_assert_str_eq(amigo_body_data_dir(), AMIGO_DATA_DIR);
}
END_TEST

START_TEST(gm_consistent_densities)
{
    struct { const char *name; double rho; } ref[] = { { "itokawa", 1973.5 }, { "bennu", 1190.9 } };
    for (int i = 0; i < 2; ++i) {
        const amigo_body_info *b = amigo_body_find(ref[i].name);
        amigo_shape s;
        ck_assert_int_eq(amigo_body_load_shape(b, NULL, &s, NULL), AMIGO_OK);
        double rho;
        ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, b->gm_m3s2, &rho), AMIGO_OK);
        ck_assert_double_eq_tol(rho, ref[i].rho, 0.05);
        amigo_shape_free(&s);
    }
}
END_TEST

START_TEST(itokawa_surface_gravity_range)
{
    const amigo_body_info *b = amigo_body_find("itokawa_16220");
    amigo_shape s;
    ck_assert_int_eq(amigo_body_load_shape(b, NULL, &s, NULL), AMIGO_OK);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, b->gm_m3s2, &rho), AMIGO_OK);
    amigo_polygrav *g;
    ck_assert_int_eq(amigo_polygrav_create(&s, rho, &g), AMIGO_OK);
    ck_assert_double_eq_tol(amigo_polygrav_gm(g), b->gm_m3s2, 1e-12 * b->gm_m3s2);
    amigo_field_sample *f = malloc(s.n_faces * sizeof *f);
    double *c = malloc(3 * s.n_faces * sizeof *c);
    for (size_t k = 0; k < s.n_faces; ++k)
        for (int j = 0; j < 3; ++j)
            c[3 * k + j] = (s.v_PO_A_m[3 * s.faces[3 * k] + j] + s.v_PO_A_m[3 * s.faces[3 * k + 1] + j] +
                            s.v_PO_A_m[3 * s.faces[3 * k + 2] + j]) / 3.0;
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, s.n_faces, c, f, 0), AMIGO_OK);
    double gmin = INFINITY, gmax = 0.0;
    for (size_t i = 0; i < s.n_faces; ++i) {
        double gn = amigo_v3_norm(f[i].g_A_mps2);
        ck_assert(isfinite(gn));
        gmin = fmin(gmin, gn);
        gmax = fmax(gmax, gn);
    }
    ck_assert_double_eq_tol(gmin, 6.11e-5, 0.005e-5);
    ck_assert_double_eq_tol(gmax, 8.58e-5, 0.005e-5);
    free(c);
    free(f);
    amigo_polygrav_destroy(g);
    amigo_shape_free(&s);
}
END_TEST

START_TEST(negative_statuses)
{
    const amigo_body_info *b = amigo_body_find("bennu");
    char buf[16];
    memcpy(buf, "untouched", 10);
    ck_assert_int_eq(amigo_body_shape_path(NULL, NULL, buf, sizeof buf), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_body_shape_path(b, NULL, NULL, sizeof buf), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_body_shape_path(b, NULL, buf, 0), AMIGO_ERR_CAPACITY);
    ck_assert_str_eq(buf, "untouched");
    ck_assert_int_eq(amigo_body_shape_path(b, NULL, buf, sizeof buf), AMIGO_ERR_CAPACITY);
    char big[4096];
    ck_assert_int_eq(amigo_body_shape_path(b, "/some/dir", big, sizeof big), AMIGO_OK);
    ck_assert_str_eq(big, "/some/dir/shapes/bennu_osirisrex_geodesynets_7374v_14744f_km.obj");
    amigo_shape s;
    amigo_errbuf eb = { { 0 } };
    ck_assert_int_eq(amigo_body_load_shape(NULL, NULL, &s, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_body_load_shape(b, NULL, NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_body_load_shape(b, "/nonexistent_amigo_dir", &s, &eb), AMIGO_ERR_IO);
    ck_assert_ptr_nonnull(strstr(eb.msg, "/nonexistent_amigo_dir/shapes/bennu"));
    char longdir[5000];
    memset(longdir, 'a', sizeof longdir - 1);
    longdir[sizeof longdir - 1] = '\0';
    ck_assert_int_eq(amigo_body_load_shape(b, longdir, &s, &eb), AMIGO_ERR_CAPACITY);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("bodies");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, table_and_shapes);
    tcase_add_test(tc, gm_consistent_densities);
    tcase_add_test(tc, itokawa_surface_gravity_range);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
