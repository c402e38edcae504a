/* The Check runner every package's unit tests end with (test/unit/test_*.c of amigo_dynamics, amigo_gnc,
 * amigo_swarm): amigo_add_unit_tests (cmake/amigo_common.cmake) puts this directory on the include path of
 * every test program it registers. Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_AMIGO_CHECK_H
#define AMIGO_DYNAMICS_TEST_AMIGO_CHECK_H

#include <check.h>
#include <stdlib.h>

#include "amigo_dynamics/status.h"

/* Run every test of su (CK_NORMAL report on stdout), free the runner and the suite.
 * @return EXIT_SUCCESS when no test failed or errored, EXIT_FAILURE otherwise (main's exit status). */
static inline int amigo_check_run(Suite *su)
{
    SRunner *sr = srunner_create(su);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* Assert that one change makes a parameter validator refuse: a fresh q = dflt() of type T, then stmt (which
 * names it q), then validate(&q) must return AMIGO_ERR_PARAM. A test file wraps it for its module, e.g.
 *   #define BAD(stmt) AMIGO_CHECK_PARAM_REFUSED(amigo_robot_params, amigo_robot_params_default, \
 *                                               amigo_robot_params_validate, stmt)
 *   BAD(q.mass_kg = 0.0); */
#define AMIGO_CHECK_PARAM_REFUSED(T, dflt, validate, stmt)       \
    do {                                                         \
        T q = dflt();                                            \
        stmt;                                                    \
        ck_assert_int_eq(validate(&q), AMIGO_ERR_PARAM);         \
    } while (0)

#endif /* AMIGO_DYNAMICS_TEST_AMIGO_CHECK_H */
