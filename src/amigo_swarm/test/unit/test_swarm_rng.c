/* Unit tests of swarm_rng.h. References: the xoshiro256** reference algorithm (a hand-computed
 * first output from the state {1,2,3,4}: rotl(2*5, 7) * 9 = 11520), determinism (same seed, same
 * sequence), and the moments of 1e5 deviates: pass within 4 standard errors (sigma/sqrt(N) for the
 * mean, sqrt(2/N) for the normal variance, 1/sqrt(12 N) for the uniform mean) -- a correct generator
 * fails this with probability ~6e-5 (and the seed is fixed, so the outcome is deterministic). */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "amigo_swarm/swarm_rng.h"

START_TEST(reference_output_and_determinism)
{
    amigo_swarm_rng r;
    r.s[0] = 1; r.s[1] = 2; r.s[2] = 3; r.s[3] = 4;
    r.has_spare = 0;
    ck_assert_uint_eq(amigo_swarm_rng_next(&r), 11520u);
    amigo_swarm_rng a, b;
    ck_assert_int_eq(amigo_swarm_rng_init(&a, 42), AMIGO_OK);
    ck_assert_int_eq(amigo_swarm_rng_init(&b, 42), AMIGO_OK);
    for (int i = 0; i < 1000; ++i) {
        double x = amigo_swarm_rng_normal(&a), y = amigo_swarm_rng_normal(&b);
        ck_assert(x == y); /* determinism: bit-identical */
    }
    amigo_swarm_rng c;
    amigo_swarm_rng_init(&c, 43);
    amigo_swarm_rng_init(&a, 42);
    ck_assert_uint_ne(amigo_swarm_rng_next(&a), amigo_swarm_rng_next(&c));
    amigo_swarm_rng z;
    ck_assert_int_eq(amigo_swarm_rng_init(&z, 0), AMIGO_OK);
    ck_assert(z.s[0] | z.s[1] | z.s[2] | z.s[3]);
}
END_TEST

START_TEST(moments)
{
    amigo_swarm_rng r;
    amigo_swarm_rng_init(&r, 7);
    const int n = 100000;
    double su = 0, sn = 0, sn2 = 0;
    for (int i = 0; i < n; ++i) {
        double u = amigo_swarm_rng_uniform(&r);
        ck_assert(u >= 0.0 && u < 1.0);
        su += u;
        double g = amigo_swarm_rng_normal(&r);
        ck_assert(isfinite(g));
        sn += g;
        sn2 += g * g;
    }
    double mu = su / n, mn = sn / n, vn = sn2 / n - mn * mn;
    ck_assert_double_eq_tol(mu, 0.5, 4.0 / sqrt(12.0 * n));
    ck_assert_double_eq_tol(mn, 0.0, 4.0 / sqrt((double)n));
    ck_assert_double_eq_tol(vn, 1.0, 4.0 * sqrt(2.0 / n));
}
END_TEST

START_TEST(null_state)
{
    ck_assert_int_eq(amigo_swarm_rng_init(NULL, 1), AMIGO_ERR_NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("swarm_rng");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, reference_output_and_determinism);
    tcase_add_test(tc, moments);
    tcase_add_test(tc, null_state);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
