/* The actuator bridge (amigo_gnc/actuators.h) on the test bench, as the cases of test_actuators and
 * test_upright use it: start it (state initialised, torque levels; both asserted), write a command, and
 * run one valve period (command submitted and accepted, then one step). Test-only helper. */
#ifndef AMIGO_GNC_TEST_ACTUATORS_BENCH_H
#define AMIGO_GNC_TEST_ACTUATORS_BENCH_H

#include <check.h>

#include "amigo_gnc/actuators.h"

/* amigo_actuators_init(p, s) and, when lv is not NULL, amigo_actuators_torque_levels(p, lv) [N m]: both
 * asserted AMIGO_OK. */
static inline void act_start(const amigo_actuators_params *p, amigo_actuators_state *s, double lv[3])
{
    ck_assert_int_eq(amigo_actuators_init(p, s), AMIGO_OK);
    if (lv != NULL) ck_assert_int_eq(amigo_actuators_torque_levels(p, lv), AMIGO_OK);
}

/* A command at t [s] in mode m, body torque (ux, uy, uz) [N m]. */
static inline amigo_actuators_command act_cmd(double t, amigo_actuators_mode m, double ux, double uy, double uz)
{
    amigo_actuators_command c;
    c.t_s = t;
    c.mode = m;
    c.u_B_nm[0] = ux;
    c.u_B_nm[1] = uy;
    c.u_B_nm[2] = uz;
    return c;
}

/* One valve period at the command's time: submit c (asserted AMIGO_OK: accepted as it is, not quantised),
 * in->t_s = c.t_s, step (asserted not failed).
 * @return the step's status (AMIGO_OK or AMIGO_INFO_SATURATED) */
static inline amigo_status act_fire(const amigo_actuators_params *p, amigo_actuators_state *s, amigo_actuators_command c,
                                    amigo_actuators_input *in, amigo_actuators_output *o)
{
    ck_assert_int_eq(amigo_actuators_submit(p, s, &c), AMIGO_OK);
    in->t_s = c.t_s;
    amigo_status st = amigo_actuators_step(p, s, in, o);
    ck_assert_msg(st >= 0, "step failed: %d", (int)st);
    return st;
}

#endif /* AMIGO_GNC_TEST_ACTUATORS_BENCH_H */
