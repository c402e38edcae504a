/* Unit tests of link_watchdog.h. Reference: the documented state machine, event by event (SAFE
 * until first heard, SAFE after timeout_s of silence, NOMINAL on the next heartbeat, safe time and
 * longest gap as exact differences of the given times), and set semantics for sequence numbers. */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "amigo_swarm/link_watchdog.h"

START_TEST(watchdog_state_machine)
{
    amigo_link_watchdog_params p = amigo_link_watchdog_params_default();
    amigo_link_watchdog w;
    amigo_link_mode m;
    ck_assert_int_eq(amigo_link_watchdog_init(&p, &w), AMIGO_OK);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 0.5, &m), AMIGO_OK);
    ck_assert_int_eq(m, AMIGO_LINK_SAFE); /* nothing heard yet */
    ck_assert_int_eq(amigo_link_watchdog_heartbeat(&p, &w, 1.0), AMIGO_OK);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 1.0, &m), AMIGO_INFO_EVENT);
    ck_assert_int_eq(m, AMIGO_LINK_NOMINAL);
    ck_assert_uint_eq(w.safe_events, 0);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 2.0, &m), AMIGO_OK); /* exactly timeout: still fresh */
    ck_assert_int_eq(m, AMIGO_LINK_NOMINAL);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 2.5, &m), AMIGO_INFO_EVENT);
    ck_assert_int_eq(m, AMIGO_LINK_SAFE);
    ck_assert_uint_eq(w.safe_events, 1);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 5.0, &m), AMIGO_OK);
    ck_assert_int_eq(amigo_link_watchdog_heartbeat(&p, &w, 7.0), AMIGO_OK);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 7.25, &m), AMIGO_INFO_EVENT);
    ck_assert_int_eq(m, AMIGO_LINK_NOMINAL);
    ck_assert_double_eq(w.safe_time_s, 7.25 - 2.5);
    ck_assert_double_eq(w.max_gap_s, 6.0);
    /* errors */
    ck_assert_int_eq(amigo_link_watchdog_heartbeat(&p, &w, 6.0), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, 6.0, &m), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_watchdog_step(&p, &w, NAN, &m), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_link_watchdog_heartbeat(&p, &w, NAN), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_link_watchdog_step(NULL, &w, 8, &m), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_watchdog_heartbeat(&p, NULL, 8), AMIGO_ERR_NULL);
    amigo_link_watchdog_params b = {0.0};
    ck_assert_int_eq(amigo_link_watchdog_params_validate(&b), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_watchdog_params_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_watchdog_init(&b, &w), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_watchdog_step(&b, &w, 9, &m), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(sequence_set)
{
    static amigo_link_seqset s;
    int nw;
    ck_assert_int_eq(amigo_link_seqset_init(&s), AMIGO_OK);
    ck_assert_int_eq(amigo_link_seqset_add(&s, 2, &nw), AMIGO_OK);
    ck_assert_int_eq(nw, 1);
    ck_assert_uint_eq(s.last_contiguous, 0); /* 1 missing */
    ck_assert_int_eq(amigo_link_seqset_add(&s, 1, &nw), AMIGO_OK);
    ck_assert_uint_eq(s.last_contiguous, 2);
    ck_assert_int_eq(amigo_link_seqset_add(&s, 2, &nw), AMIGO_OK);
    ck_assert_int_eq(nw, 0);
    ck_assert_uint_eq(s.duplicates, 1);
    ck_assert_int_eq(amigo_link_seqset_add(&s, 5, NULL), AMIGO_OK);
    ck_assert_uint_eq(s.received, 3);
    ck_assert_uint_eq(s.max_seq, 5);
    ck_assert_uint_eq(s.last_contiguous, 2);
    ck_assert_int_eq(amigo_link_seqset_add(&s, 0, &nw), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_seqset_add(&s, AMIGO_LINK_SEQ_MAX, &nw), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_link_seqset_add(NULL, 1, &nw), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_seqset_init(NULL), AMIGO_ERR_NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("link_watchdog");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, watchdog_state_machine);
    tcase_add_test(tc, sequence_set);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
