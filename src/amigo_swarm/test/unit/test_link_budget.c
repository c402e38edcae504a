/* Unit tests of link_budget.h.
 * References: the bucket's closed form (a saturating sender gets burst + rate * T bytes over T
 * seconds, rate = budget/8 - burst/window), the window guarantee checked by an independent
 * brute-force scan over every window of a random admitted stream (O(n^2)), and exact counters.
 * Tolerances: byte counts are sums of integers in doubles (exact); the closed form allows one
 * sample of slack (the sender asks in whole samples). */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "amigo_swarm/link_budget.h"
#include "amigo_swarm/swarm_rng.h"

static amigo_link_budget B;

START_TEST(saturating_sender_gets_the_budget)
{
    amigo_link_budget_params p = amigo_link_budget_params_default();
    ck_assert_int_eq(amigo_link_budget_init(&p, &B), AMIGO_OK);
    const double sample = 400.0, dt = 0.001, T = 10.0;
    int adm;
    for (double t = 0.0; t < T; t += dt) {
        ck_assert_int_eq(amigo_link_budget_request(&p, &B, t, sample, &adm), AMIGO_OK);
    }
    double rate = p.budget_bps / 8.0 - p.burst_bytes / p.window_s;
    double expect = p.burst_bytes + rate * T;
    ck_assert_msg(fabs(B.bytes_sent - expect) <= sample, "sent %g expected %g", B.bytes_sent, expect);
    ck_assert(B.n_refused > 0);
    /* enforced: never more than budget/8 bytes in any window */
    ck_assert(amigo_link_budget_max_bytes_per_s(&p, &B) <= p.budget_bps / 8.0);
    /* and close to it (the bucket is not needlessly strict): within one burst */
    ck_assert(amigo_link_budget_max_bytes_per_s(&p, &B) >= p.budget_bps / 8.0 - p.burst_bytes - sample);
}
END_TEST

START_TEST(meter_matches_brute_force_windows)
{
    amigo_link_budget_params p = amigo_link_budget_params_default();
    amigo_link_budget_init(&p, &B);
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 3);
    enum { N = 3000 };
    static double ts[N], bs[N];
    size_t n = 0;
    double t = 0.0;
    for (int k = 0; k < N; ++k) {
        t += 0.02 * amigo_swarm_rng_uniform(&rng);
        double b = 50.0 + floor(900.0 * amigo_swarm_rng_uniform(&rng));
        int adm;
        ck_assert_int_eq(amigo_link_budget_request(&p, &B, t, b, &adm), AMIGO_OK);
        if (adm) { ts[n] = t; bs[n] = b; ++n; }
    }
    ck_assert_uint_eq(n, B.n_sent);
    double mx = 0.0;
    for (size_t i = 0; i < n; ++i) { /* windows (t_i - 1, t_i] */
        double sum = 0.0;
        for (size_t j = 0; j <= i; ++j)
            if (ts[j] > ts[i] - p.window_s) sum += bs[j];
        if (sum > mx) mx = sum;
    }
    ck_assert_double_eq(B.max_window_bytes, mx);
    ck_assert(mx <= p.budget_bps / 8.0 * p.window_s);
}
END_TEST

START_TEST(errors)
{
    amigo_link_budget_params p = amigo_link_budget_params_default(), b;
    int adm;
    ck_assert_int_eq(amigo_link_budget_params_validate(NULL), AMIGO_ERR_NULL);
    b = p; b.budget_bps = 0; ck_assert_int_eq(amigo_link_budget_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.window_s = NAN; ck_assert_int_eq(amigo_link_budget_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.burst_bytes = 40000; ck_assert_int_eq(amigo_link_budget_params_validate(&b), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_budget_init(&b, &B), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_budget_init(NULL, &B), AMIGO_ERR_NULL);
    amigo_link_budget_init(&p, &B);
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, 0.0, 3000.0, &adm), AMIGO_ERR_RANGE); /* > burst */
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, 0.0, 0.0, &adm), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, NAN, 10.0, &adm), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, 0.0, 10.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_budget_request(&b, &B, 0.0, 10.0, &adm), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, 1.0, 10.0, &adm), AMIGO_OK);
    ck_assert_int_eq(amigo_link_budget_request(&p, &B, 0.5, 10.0, &adm), AMIGO_ERR_RANGE); /* backwards */
    /* ring capacity: a huge budget with tiny samples overflows the ring within one window */
    b = p; b.budget_bps = 1e9; b.burst_bytes = 1e6;
    amigo_link_budget_init(&b, &B);
    amigo_status st = AMIGO_OK;
    for (int k = 0; k <= AMIGO_LINK_BUDGET_RING && st == AMIGO_OK; ++k) st = amigo_link_budget_request(&b, &B, 1e-6 * k, 1.0, &adm);
    ck_assert_int_eq(st, AMIGO_ERR_CAPACITY);
    ck_assert(isnan(amigo_link_budget_max_bytes_per_s(NULL, &B)));
}
END_TEST

START_TEST(figures)
{
    amigo_link_budget_params p = amigo_link_budget_params_default();
    static amigo_link_budget b[2];
    amigo_link_budget_init(&p, &b[0]);
    amigo_link_budget_init(&p, &b[1]);
    int adm;
    /* 3 samples of 500 B in 0.5 s on link 0, 1 of 100 B on link 1: max window 1500 B/s */
    for (int k = 0; k < 3; ++k) amigo_link_budget_request(&p, &b[0], 0.25 * k, 500.0, &adm);
    amigo_link_budget_request(&p, &b[1], 0.0, 100.0, &adm);
    unsigned long sent[2] = {10, 7}, rx[2] = {10, 5};
    amigo_link_figures f;
    ck_assert_int_eq(amigo_link_figures_compute(&p, b, 2, sent, rx, 2, &f), AMIGO_OK);
    ck_assert_double_eq(f.max_bytes_per_s_per_robot, 1500.0);
    ck_assert_uint_eq(f.lost_commands, 2);
    rx[0] = 11;
    ck_assert_int_eq(amigo_link_figures_compute(&p, b, 2, sent, rx, 2, &f), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_figures_compute(&p, NULL, 2, sent, rx, 2, &f), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_figures_compute(&p, b, 2, NULL, rx, 2, &f), AMIGO_ERR_NULL);
    amigo_link_budget_params bp = p;
    bp.window_s = 0;
    ck_assert_int_eq(amigo_link_figures_compute(&bp, b, 2, sent, rx, 0, &f), AMIGO_ERR_PARAM);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("link_budget");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, saturating_sender_gets_the_budget);
    tcase_add_test(tc, meter_matches_brute_force_windows);
    tcase_add_test(tc, errors);
    tcase_add_test(tc, figures);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
