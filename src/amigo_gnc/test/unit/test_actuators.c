/* Unit tests of actuators.h (the actuator bridge core).
 * References: closed forms (torque = r x F with the layout table of actuators.h; level = F r;
 * propellant = F t / (Isp g0); wheel speed = W + tau dt / J), the timing rules documented in
 * actuators.h (watchdog, minimum on-time latch), the default nozzle layout against robot.c's copy of
 * urdf/amigo.urdf (drift-checked there against the URDF), and every negative status. Tolerances: 1e-12
 * relative (+ 1e-24 N m / 1e-18 kg absolute) for quantities computed in a different order; exact
 * comparisons for copies and for counts. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "actuators_bench.h"
#include "amigo_check.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/actuators.h"

static void near(double x, double ref, double atol)
{
    ck_assert_msg(fabs(x - ref) <= 1e-12 * fabs(ref) + atol, "got %.17g want %.17g", x, ref);
}

START_TEST(params_validate_and_levels)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    ck_assert_int_eq(amigo_actuators_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_actuators_params_validate(NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 17; ++c) {
        amigo_actuators_params q = amigo_actuators_params_default();
        switch (c) {
        case 0: q.thrust_n = 0.0; break;
        case 1: q.r_inner_m = 0.0; break;
        case 2: q.r_outer_m = q.r_inner_m; break;
        case 3: q.r_outer_m = 0.06; break;
        case 4: q.chip_z_B_m = NAN; break;
        case 5: q.isp_s = 0.0; break;
        case 6: q.g0_mps2 = -1.0; break;
        case 7: q.propellant_kg = -1e-3; break;
        case 8: q.valve_period_s = 0.0; break;
        case 9: q.min_on_time_s = -0.1; break;
        case 10: q.watchdog_timeout_s = 0.0; break;
        case 11: q.wheel_J_kgm2 = 0.0; break;
        case 12: q.wheel_max_speed_radps = 0.0; break;
        case 13: q.wheel_max_torque_nm = 0.0; break;
        case 14: q.cmd_tolerance_rel = -1.0; break;
        case 15: q.cmd_tolerance_rel = 0.5; break;
        default: q.thrust_n = INFINITY; break;
        }
        ck_assert_msg(amigo_actuators_params_validate(&q) == AMIGO_ERR_PARAM, "case %d accepted", c);
        amigo_actuators_state s;
        double lv[3];
        ck_assert_int_eq(amigo_actuators_init(&q, &s), AMIGO_ERR_PARAM);
        ck_assert_int_eq(amigo_actuators_torque_levels(&q, lv), AMIGO_ERR_PARAM);
    }
    double lv[3];
    ck_assert_int_eq(amigo_actuators_torque_levels(&p, lv), AMIGO_OK);
    near(lv[0], 30e-6 * 0.015, 0.0);
    near(lv[1], 30e-6 * 0.035, 0.0);
    near(lv[2], 30e-6 * 0.050, 0.0);
    ck_assert_int_eq(amigo_actuators_torque_levels(NULL, lv), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_torque_levels(&p, NULL), AMIGO_ERR_NULL);
    double r[3];
    ck_assert_int_eq(amigo_actuators_nozzle_position(&p, 8, r), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_actuators_nozzle_position(NULL, 0, r), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_nozzle_position(&p, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_str_eq(amigo_actuators_nozzle_name(0), "px_inner");
    ck_assert_str_eq(amigo_actuators_nozzle_name(7), "my_outer");
    ck_assert_str_eq(amigo_actuators_nozzle_name(8), "?");
    amigo_actuators_state s;
    ck_assert_int_eq(amigo_actuators_init(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_init(&p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_reset(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_reset(&p, NULL), AMIGO_ERR_NULL);
}
END_TEST

START_TEST(default_layout_is_the_urdf_robots)
{
    /* default nozzle positions (arms and chip plane) = robot.c's copy of urdf/amigo.urdf's nozzle exits
       relative to the CoM (test_urdf_model.c fails when that copy drifts from the URDF); 1e-12 m: the same
       decimal numbers on both sides, only the sign and copy paths differ */
    const amigo_actuators_params p = amigo_actuators_params_default();
    const amigo_robot_params rp = amigo_robot_params_default();
    ck_assert(p.chip_z_B_m == rp.r_nozzle_B_m[0][2]);
    for (unsigned i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        double r[3];
        ck_assert_int_eq(amigo_actuators_nozzle_position(&p, i, r), AMIGO_OK);
        for (int k = 0; k < 3; ++k)
            ck_assert_msg(fabs(r[k] - rp.r_nozzle_B_m[i][k]) <= 1e-12, "nozzle %u axis %d: %.17g vs the robot's %.17g",
                          i, k, r[k], rp.r_nozzle_B_m[i][k]);
    }
    /* below the cube's bottom face (the cube corners' lowest z), as the chip is */
    double zmin = 0.0;
    for (size_t k = 0; k < rp.contact_shape.n_corners; ++k) zmin = fmin(zmin, rp.contact_shape.r_corner_B_m[k][2]);
    ck_assert(p.chip_z_B_m < zmin && p.chip_z_B_m > zmin - 0.002);
}
END_TEST

/* every signed level on x and y gives exactly that torque about that axis (r x F, layout table) */
START_TEST(levels_give_their_torque_and_nozzles)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    const int expect_open[2][3][2] = {{{0, -1}, {1, -1}, {0, 1}}, {{4, -1}, {5, -1}, {4, 5}}};
    for (int ax = 0; ax < 2; ++ax)
        for (int k = 0; k < 3; ++k)
            for (int sg = -1; sg <= 1; sg += 2) {
                double u[2] = {0, 0};
                u[ax] = sg * lv[k];
                double t = (double)s.n_steps * p.valve_period_s + 100.0; /* past any min on-time latch */
                amigo_actuators_command c = act_cmd(t, AMIGO_ACTUATORS_MODE_ATTITUDE, u[0], u[1], 0.0);
                ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_OK);
                memset(s.open_s, 0, sizeof s.open_s);
                amigo_actuators_input in = {t, 0.0};
                amigo_actuators_output o;
                ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, &o), AMIGO_OK);
                for (int i = 0; i < 3; ++i) near(o.torque_B_nm[i], i == ax ? sg * lv[k] : 0.0, 1e-24);
                ck_assert_int_eq(o.level_xy[ax], sg * (k + 1));
                int n_open = 0;
                for (int i = 0; i < 8; ++i) n_open += o.valve_cmd[i];
                int base = (sg < 0) ? 2 : 0;
                ck_assert_int_eq(n_open, k == 2 ? 2 : 1);
                ck_assert(o.valve_cmd[expect_open[ax][k][0] + base]);
                if (expect_open[ax][k][1] >= 0) ck_assert(o.valve_cmd[expect_open[ax][k][1] + base]);
                near(o.force_B_n[2], n_open * p.thrust_n, 1e-20);
                ck_assert(o.force_B_n[0] == 0.0 && o.force_B_n[1] == 0.0);
            }
}
END_TEST

START_TEST(hop_burn_fires_all_nozzles_and_propellant_by_isp)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    act_start(&p, &s, NULL);
    const amigo_actuators_command c = act_cmd(0.0, AMIGO_ACTUATORS_MODE_HOP_BURN, 0, 0, 0);
    amigo_actuators_input in = {0.0, 0.0};
    amigo_actuators_output o;
    ck_assert_int_eq(act_fire(&p, &s, c, &in, &o), AMIGO_OK);
    for (int i = 0; i < 8; ++i) {
        ck_assert(o.valve_cmd[i] == 1);
        near(o.on_time_s[i], p.valve_period_s, 0.0);
        near(o.thrust_n[i], p.thrust_n, 0.0);
    }
    near(o.force_B_n[2], 8 * p.thrust_n, 0.0);
    for (int i = 0; i < 3; ++i) ck_assert(fabs(o.torque_B_nm[i]) <= 1e-22);
    double m_ref = 8 * p.thrust_n * p.valve_period_s / (p.isp_s * p.g0_mps2);
    near(o.propellant_used_kg, m_ref, 1e-20);
    near(s.propellant_kg, p.propellant_kg - m_ref, 1e-18);
    /* an emptying tank: the last period is scaled, then nothing */
    p.propellant_kg = 1.5 * m_ref;
    act_start(&p, &s, NULL);
    ck_assert_int_eq(act_fire(&p, &s, c, &in, &o), AMIGO_OK);
    ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, &o), AMIGO_INFO_SATURATED);
    ck_assert(o.propellant_empty);
    near(o.propellant_used_kg, 0.5 * m_ref, 1e-20);
    near(o.force_B_n[2], 0.5 * 8 * p.thrust_n, 1e-20);
    ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, &o), AMIGO_INFO_SATURATED);
    ck_assert(o.force_B_n[2] == 0.0);
    ck_assert(s.propellant_kg >= 0.0 && s.propellant_kg <= 1e-18);
    near(s.propellant_used_kg, 1.5 * m_ref, 1e-18);
}
END_TEST

START_TEST(lift_mode_balanced_pairs)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    amigo_actuators_input in = {0.0, 0.0};
    amigo_actuators_output o;
    /* y at -u_max, x at 0: the 4 x nozzles (balanced) + my_inner + my_outer */
    act_fire(&p, &s, act_cmd(0.0, AMIGO_ACTUATORS_MODE_LIFT, 0.0, -lv[2], 0.0), &in, &o);
    const int want[8] = {1, 1, 1, 1, 0, 0, 1, 1};
    for (int i = 0; i < 8; ++i) ck_assert_int_eq(o.valve_cmd[i], want[i]);
    near(o.torque_B_nm[0], 0.0, 1e-24);
    near(o.torque_B_nm[1], -lv[2], 1e-24);
    near(o.force_B_n[2], 6 * p.thrust_n, 1e-20);
    /* both axes at 0: all 8 (the hop burn) */
    act_fire(&p, &s, act_cmd(0.5, AMIGO_ACTUATORS_MODE_LIFT, 0.0, 0.0, 0.0), &in, &o);
    near(o.force_B_n[2], 8 * p.thrust_n, 1e-20);
    /* both axes torqued: only the torque nozzles */
    act_fire(&p, &s, act_cmd(1.0, AMIGO_ACTUATORS_MODE_LIFT, lv[0], lv[1], 0.0), &in, &o);
    near(o.force_B_n[2], 2 * p.thrust_n, 1e-20);
    near(o.torque_B_nm[0], lv[0], 1e-24);
    near(o.torque_B_nm[1], lv[1], 1e-24);
}
END_TEST

START_TEST(refusal_counting_and_quantisation)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    amigo_actuators_command good = act_cmd(0.0, AMIGO_ACTUATORS_MODE_ATTITUDE, lv[1], 0, 0);
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &good), AMIGO_OK);
    amigo_actuators_command c = good;
    c.u_B_nm[0] = NAN;
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_ERR_NONFINITE);
    c = good;
    c.t_s = INFINITY;
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_ERR_NONFINITE);
    c = good;
    c.u_B_nm[1] = -2.0 * lv[2];
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_ERR_RANGE);
    c = good;
    c.u_B_nm[2] = 2.0 * p.wheel_max_torque_nm;
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_ERR_RANGE);
    c = good;
    c.mode = (amigo_actuators_mode)7;
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_actuators_submit(NULL, &s, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_submit(&p, NULL, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(s.n_refused_nonfinite, 2);
    ck_assert_int_eq(s.n_refused_range, 3);
    ck_assert_int_eq(s.n_accepted, 1);
    /* the refused commands left the good one in force */
    amigo_actuators_input in = {0.1, 0.0};
    amigo_actuators_output o;
    amigo_actuators_step(&p, &s, &in, &o);
    near(o.torque_B_nm[0], lv[1], 1e-24);
    /* a torque that is not a level is quantised down by eq 8 */
    c = act_cmd(0.2, AMIGO_ACTUATORS_MODE_ATTITUDE, 1.2e-6, -0.5e-6, 0.0);
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_INFO_CLAMPED);
    ck_assert(s.cmd.u_B_nm[0] == lv[1] && s.cmd.u_B_nm[1] == -lv[0]);
    ck_assert_int_eq(s.n_quantised, 1);
    /* exactly at u_max (within the tolerance) is accepted as the level */
    c = act_cmd(0.3, AMIGO_ACTUATORS_MODE_ATTITUDE, lv[2] * (1 + 0.5e-6), 0, 0);
    ck_assert_int_eq(amigo_actuators_submit(&p, &s, &c), AMIGO_OK);
    ck_assert(s.cmd.u_B_nm[0] == lv[2]);
}
END_TEST

START_TEST(watchdog_turns_everything_off)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    amigo_actuators_input in = {0.0, 10.0};
    amigo_actuators_output o;
    /* no command yet: off */
    amigo_actuators_step(&p, &s, &in, &o);
    ck_assert(o.watchdog_off && o.force_B_n[2] == 0.0 && o.wheel_torque_nm == 0.0);
    amigo_actuators_command c = act_cmd(1.0, AMIGO_ACTUATORS_MODE_ATTITUDE, lv[2], -lv[2], 5e-5);
    amigo_actuators_submit(&p, &s, &c);
    in.t_s = 1.0 + p.watchdog_timeout_s; /* exactly at the timeout: still fresh */
    amigo_actuators_step(&p, &s, &in, &o);
    ck_assert(!o.watchdog_off);
    near(o.torque_B_nm[0], lv[2], 1e-24);
    near(o.wheel_torque_nm, -5e-5, 1e-20);
    in.t_s = 1.0 + p.watchdog_timeout_s + 0.01; /* stale */
    amigo_actuators_step(&p, &s, &in, &o);
    ck_assert(o.watchdog_off);
    for (int i = 0; i < 8; ++i) ck_assert(o.valve_cmd[i] == 0 && o.on_time_s[i] == 0.0);
    ck_assert(o.force_B_n[2] == 0.0 && o.torque_B_nm[0] == 0.0 && o.wheel_torque_nm == 0.0);
    ck_assert_int_eq(s.n_watchdog_trips, 1);
    amigo_actuators_step(&p, &s, &in, &o); /* still off: one trip, not two */
    ck_assert_int_eq(s.n_watchdog_trips, 1);
    c.t_s = in.t_s;
    act_fire(&p, &s, c, &in, &o);
    ck_assert(!o.watchdog_off);
    /* reset forgets the command */
    ck_assert_int_eq(amigo_actuators_reset(&p, &s), AMIGO_OK);
    amigo_actuators_step(&p, &s, &in, &o);
    ck_assert(o.watchdog_off);
}
END_TEST

START_TEST(minimum_on_time_latch)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    p.valve_period_s = 0.01;
    p.min_on_time_s = 0.035;
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    amigo_actuators_command on = act_cmd(0.0, AMIGO_ACTUATORS_MODE_ATTITUDE, lv[0], 0, 0);
    amigo_actuators_command off = act_cmd(0.0, AMIGO_ACTUATORS_MODE_ATTITUDE, 0, 0, 0);
    amigo_actuators_output o;
    amigo_actuators_input in = {0.0, 0.0};
    act_fire(&p, &s, on, &in, &o);
    near(o.on_time_s[0], 0.01, 0.0);
    double total = o.on_time_s[0];
    for (int k = 1; k < 8; ++k) {
        off.t_s = 0.01 * k;
        act_fire(&p, &s, off, &in, &o);
        total += o.on_time_s[0];
        if (k <= 3) ck_assert(o.valve_cmd[0] == 1); /* held open by the latch */
        else ck_assert(o.valve_cmd[0] == 0 && o.on_time_s[0] == 0.0);
    }
    near(total, p.min_on_time_s, 1e-15); /* exactly the minimum impulse bit's on-time */
    near(s.total_on_s[0], p.min_on_time_s, 1e-15);
}
END_TEST

START_TEST(stuck_closed_nozzle)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    double lv[3];
    act_start(&p, &s, lv);
    ck_assert_int_eq(amigo_actuators_set_stuck_closed(&p, &s, 1, 1), AMIGO_OK); /* px_outer */
    ck_assert_int_eq(amigo_actuators_set_stuck_closed(&p, &s, 8, 1), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_actuators_set_stuck_closed(NULL, &s, 1, 1), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_set_stuck_closed(&p, NULL, 1, 1), AMIGO_ERR_NULL);
    amigo_actuators_input in = {0.0, 0.0};
    amigo_actuators_output o;
    act_fire(&p, &s, act_cmd(0.0, AMIGO_ACTUATORS_MODE_ATTITUDE, lv[2], 0, 0), &in, &o);
    ck_assert(o.valve_cmd[1] == 1 && o.on_time_s[1] == 0.0 && o.thrust_n[1] == 0.0);
    near(o.torque_B_nm[0], lv[0], 1e-24); /* only the inner nozzle works */
    amigo_actuators_set_stuck_closed(&p, &s, 1, 0);
    amigo_actuators_step(&p, &s, &in, &o);
    near(o.torque_B_nm[0], lv[2], 1e-24);
}
END_TEST

START_TEST(wheel_torque_and_speed_limits)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    act_start(&p, &s, NULL);
    amigo_actuators_output o;
    /* body torque +u_z -> motor torque -u_z, wheel decelerates */
    amigo_actuators_command c = act_cmd(0.0, AMIGO_ACTUATORS_MODE_ATTITUDE, 0, 0, 4e-5);
    amigo_actuators_input in = {0.0, 100.0};
    ck_assert_int_eq(act_fire(&p, &s, c, &in, &o), AMIGO_OK);
    near(o.wheel_torque_nm, -4e-5, 1e-20);
    near(o.wheel_speed_cmd_radps, 100.0 - 4e-5 * p.valve_period_s / p.wheel_J_kgm2, 1e-12);
    /* near the speed limit: torque reduced so the command lands on the limit */
    c.u_B_nm[2] = -p.wheel_max_torque_nm;
    in.wheel_speed_radps = p.wheel_max_speed_radps - 0.5;
    ck_assert_int_eq(act_fire(&p, &s, c, &in, &o), AMIGO_INFO_SATURATED);
    ck_assert(o.wheel_limited);
    near(o.wheel_speed_cmd_radps, p.wheel_max_speed_radps, 1e-12);
    near(o.wheel_torque_nm, 0.5 * p.wheel_J_kgm2 / p.valve_period_s, 1e-20);
    /* at the limit: no more torque in that direction, full torque the other way */
    in.wheel_speed_radps = p.wheel_max_speed_radps;
    amigo_actuators_step(&p, &s, &in, &o);
    ck_assert(fabs(o.wheel_torque_nm) <= 1e-20 && o.wheel_speed_cmd_radps <= p.wheel_max_speed_radps);
    c.u_B_nm[2] = p.wheel_max_torque_nm;
    ck_assert_int_eq(act_fire(&p, &s, c, &in, &o), AMIGO_OK);
    near(o.wheel_torque_nm, -p.wheel_max_torque_nm, 1e-20);
    /* random commands and speeds: never beyond the limits */
    unsigned seed = 7u;
    for (int k = 0; k < 2000; ++k) {
        seed = seed * 1103515245u + 12345u;
        double r1 = ((seed >> 8) & 0xffff) / 32768.0 - 1.0;
        seed = seed * 1103515245u + 12345u;
        double r2 = ((seed >> 8) & 0xffff) / 32768.0 - 1.0;
        c.u_B_nm[2] = r1 * p.wheel_max_torque_nm;
        in.wheel_speed_radps = r2 * p.wheel_max_speed_radps;
        act_fire(&p, &s, c, &in, &o);
        ck_assert(fabs(o.wheel_torque_nm) <= p.wheel_max_torque_nm);
        ck_assert(fabs(o.wheel_speed_cmd_radps) <= p.wheel_max_speed_radps * (1 + 1e-15));
    }
}
END_TEST

START_TEST(step_negative_statuses)
{
    amigo_actuators_params p = amigo_actuators_params_default();
    amigo_actuators_state s;
    act_start(&p, &s, NULL);
    amigo_actuators_input in = {0.0, 0.0};
    amigo_actuators_output o, ref;
    memset(&o, 0x3c, sizeof o);
    ref = o;
    amigo_actuators_state s0 = s;
    ck_assert_int_eq(amigo_actuators_step(NULL, &s, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_step(&p, NULL, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_step(&p, &s, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, NULL), AMIGO_ERR_NULL);
    in.t_s = NAN;
    ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, &o), AMIGO_ERR_NONFINITE);
    in.t_s = 0.0;
    in.wheel_speed_radps = INFINITY;
    ck_assert_int_eq(amigo_actuators_step(&p, &s, &in, &o), AMIGO_ERR_NONFINITE);
    in.wheel_speed_radps = 0.0;
    amigo_actuators_params bad = p;
    bad.thrust_n = -1.0;
    ck_assert_int_eq(amigo_actuators_step(&bad, &s, &in, &o), AMIGO_ERR_PARAM);
    amigo_actuators_command c = act_cmd(0.0, AMIGO_ACTUATORS_MODE_OFF, 0, 0, 0);
    ck_assert_int_eq(amigo_actuators_submit(&bad, &s, &c), AMIGO_ERR_PARAM);
    ck_assert(memcmp(&o, &ref, sizeof o) == 0);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("actuators");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, params_validate_and_levels);
    tcase_add_test(tc, default_layout_is_the_urdf_robots);
    tcase_add_test(tc, levels_give_their_torque_and_nozzles);
    tcase_add_test(tc, hop_burn_fires_all_nozzles_and_propellant_by_isp);
    tcase_add_test(tc, lift_mode_balanced_pairs);
    tcase_add_test(tc, refusal_counting_and_quantisation);
    tcase_add_test(tc, watchdog_turns_everything_off);
    tcase_add_test(tc, minimum_on_time_latch);
    tcase_add_test(tc, stuck_closed_nozzle);
    tcase_add_test(tc, wheel_torque_and_speed_limits);
    tcase_add_test(tc, step_negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
