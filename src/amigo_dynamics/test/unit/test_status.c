/* Unit tests of status.h / vec.h. Reference: closed forms (rotation of basis vectors,
 * quaternion product identities); tolerance 1e-15 absolute on O(1) values (a few ulp). */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/status.h"
#include "amigo_dynamics/vec.h"

START_TEST(status_strings_are_distinct)
{
    ck_assert_str_eq(amigo_status_str(AMIGO_OK), "ok");
    ck_assert_str_ne(amigo_status_str(AMIGO_ERR_PARSE), amigo_status_str(AMIGO_ERR_MESH));
    ck_assert_str_eq(amigo_status_str((amigo_status)12345), "unknown status");
    amigo_errbuf eb = {{0}};
    ck_assert_int_eq(amigo_errbuf_set(&eb, AMIGO_ERR_PARSE, "%s:%d: bad", "f.obj", 7), AMIGO_ERR_PARSE);
    ck_assert_str_eq(eb.msg, "f.obj:7: bad");
    ck_assert_int_eq(amigo_errbuf_set(NULL, AMIGO_ERR_IO, "x"), AMIGO_ERR_IO);
}
END_TEST

START_TEST(quaternion_rotation_matches_dcm)
{
    /* 90 deg about z: x_B -> y_A */
    double q[4] = {0.0, 0.0, sin(AMIGO_PI / 4), cos(AMIGO_PI / 4)};
    double x[3] = {1, 0, 0}, out[3];
    amigo_q_rotate(out, q, x);
    ck_assert_double_eq_tol(out[0], 0.0, 1e-15);
    ck_assert_double_eq_tol(out[1], 1.0, 1e-15);
    double d[9], q2[4];
    amigo_q_to_dcm(d, q);
    amigo_dcm_to_q(q2, d);
    for (int i = 0; i < 4; ++i) ck_assert_double_eq_tol(q2[i], q[i], 1e-15);
    /* composition: two 90 deg z rotations = 180 deg */
    double qq[4];
    amigo_q_mul(qq, q, q);
    ck_assert_double_eq_tol(qq[2], 1.0, 1e-15);
    ck_assert_double_eq_tol(qq[3], 0.0, 1e-15);
    double m[9] = {2, 1, 0, 1, 3, 1, 0, 1, 4}, mi[9], p[9];
    ck_assert(fabs(amigo_m33_inv(mi, m) - 18.0) < 1e-12);
    amigo_m33_mul(p, m, mi);
    for (int i = 0; i < 9; ++i) ck_assert_double_eq_tol(p[i], (i % 4 == 0) ? 1.0 : 0.0, 1e-15);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("status_vec");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, status_strings_are_distinct);
    tcase_add_test(tc, quaternion_rotation_matches_dcm);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
