/* Unit tests of asmc.h (paper eqs 8-15).
 * References: the closed-form law of asmc.h evaluated by hand in the test (eqs 9, 10, 12, 13), eq 8's
 * level table, the explicit Euler update of eqs 14-15, properties (sign symmetry, shortest path,
 * levels only). Tolerances: 1e-12 relative + 1e-22 N m absolute (a few ulp of round-off on 1e-6 N m
 * values computed in a different order); level outputs are compared exactly (they are copies of the
 * level constants). */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/asmc.h"

#define RTOL 1e-12
static void near(double x, double ref, double atol)
{
    ck_assert_msg(fabs(x - ref) <= RTOL * fabs(ref) + atol, "got %.17g want %.17g", x, ref);
}

static amigo_asmc_input make_input(double angle_x, const double w[3])
{
    amigo_asmc_input in;
    memset(&in, 0, sizeof in);
    in.q_RB[0] = sin(angle_x / 2);
    in.q_RB[3] = cos(angle_x / 2);
    memcpy(in.omega_BR_B, w, 3 * sizeof(double));
    amigo_q_identity(in.q_RT);
    return in;
}

START_TEST(defaults_validate_and_invalid_params_rejected)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    ck_assert_int_eq(amigo_asmc_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_asmc_params_validate(NULL), AMIGO_ERR_NULL);
    /* each bound of the struct documentation */
    for (int c = 0; c < 18; ++c) {
        amigo_asmc_params q = amigo_asmc_params_default();
        switch (c) {
        case 0: q.k1 = 0.0; break;
        case 1: q.tau[1] = -1.0; break;
        case 2: q.sigma[2] = 0.0; break;
        case 3: q.beta = 1.0; break;
        case 4: q.p = 0.0; break;
        case 5: q.k2_0 = 0.0; break;
        case 6: q.k3_0 = -1.0; break;
        case 7: q.k2_max = q.k2_0 * 0.5; break;
        case 8: q.k3_max = q.k3_0 * 0.5; break;
        case 9: q.adapt_deadzone = -1e-3; break;
        case 10: q.omega_slew_max = -1.0; break;
        case 11: q.u_levels_xy[0] = 0.0; break;
        case 12: q.u_levels_xy[1] = q.u_levels_xy[0]; break;
        case 13: q.u_levels_xy[2] = q.u_levels_xy[1]; break;
        case 14: q.u_max_z = 0.0; break;
        case 15: q.dt_s = 0.0; break;
        case 16: q.k1 = NAN; break;
        default: q.tau[0] = INFINITY; break;
        }
        ck_assert_msg(amigo_asmc_params_validate(&q) == AMIGO_ERR_PARAM, "case %d accepted", c);
        amigo_asmc_state s;
        ck_assert_int_eq(amigo_asmc_init(&q, &s), AMIGO_ERR_PARAM);
    }
    amigo_asmc_state s;
    ck_assert_int_eq(amigo_asmc_init(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_init(&p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_reset(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_init(&p, &s), AMIGO_OK);
    ck_assert(s.k2 == p.k2_0 && s.k3 == p.k3_0 && s.n_steps == 0);
    s.k2 = 5.0;
    ck_assert_int_eq(amigo_asmc_reset(&p, &s), AMIGO_OK);
    ck_assert(s.k2 == p.k2_0);
}
END_TEST

START_TEST(eq8_levels_table_and_sign_symmetry)
{
    const double L[3] = {4.5e-7, 1.05e-6, 1.5e-6};
    struct { double u, out; int lev; } t[] = {
        {0.0, 0.0, 0}, {4.49e-7, 0.0, 0}, {4.5e-7, 4.5e-7, 1}, {1.0e-6, 4.5e-7, 1}, {1.05e-6, 1.05e-6, 2},
        {1.49e-6, 1.05e-6, 2}, {1.5e-6, 1.5e-6, 3}, {1.0, 1.5e-6, 3}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; ++i) {
        int lev = 99, levn = 99;
        double o = amigo_asmc_sat_levels(L, t[i].u, &lev);
        double on = amigo_asmc_sat_levels(L, -t[i].u, &levn);
        ck_assert(o == t[i].out);
        ck_assert(on == -t[i].out);
        ck_assert_int_eq(lev, t[i].lev);
        ck_assert_int_eq(levn, -t[i].lev);
    }
    ck_assert(amigo_asmc_sat_levels(L, 2e-6, NULL) == 1.5e-6);
}
END_TEST

START_TEST(step_matches_closed_form_law)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s;
    amigo_asmc_init(&p, &s);
    s.k2 = 0.015;
    s.k3 = 3e-6; /* not the initial values: exercises the state */
    const double w[3] = {1e-3, -2e-3, 5e-4};
    amigo_asmc_input in = make_input(0.2, w);
    amigo_asmc_output o;
    amigo_status st = amigo_asmc_step(&p, &s, &in, &o);
    ck_assert(st == AMIGO_OK || st == AMIGO_INFO_SATURATED);
    double qv[3] = {sin(0.1), 0.0, 0.0}; /* k1 ||qv|| = 0.002 < omega_slew_max: eq 10 as printed */
    double S[3], nS, nxi = sqrt(qv[0] * qv[0] + amigo_v3_dot(w, w) + 1.0);
    for (int i = 0; i < 3; ++i) S[i] = w[i] + p.k1 * qv[i];
    nS = amigo_v3_norm(S);
    for (int i = 0; i < 3; ++i) {
        near(o.S[i], S[i], 1e-20);
        double ua = p.beta * 0.015 * 3e-6 * nxi * S[i] / nS;
        near(o.u_a_B[i], ua, 1e-22);
        double u = -p.tau[i] * S[i] - p.sigma[i] * (S[i] >= 0 ? 1.0 : -1.0) - ua;
        near(o.u_cmd_B[i], u, 1e-22);
    }
    ck_assert(o.u_B[0] == amigo_asmc_sat_levels(p.u_levels_xy, o.u_cmd_B[0], NULL));
    ck_assert(o.u_B[1] == amigo_asmc_sat_levels(p.u_levels_xy, o.u_cmd_B[1], NULL));
    near(o.u_B[2], o.u_cmd_B[2], 0.0); /* |u_z| < u_max_z: unsaturated */
    ck_assert(o.k2 == 0.015 && o.k3 == 3e-6);
    /* eqs 14-15, explicit Euler over dt (||S|| > dead zone) */
    near(s.k2, 0.015 + p.dt_s * p.beta * pow(0.015, 3) * 3e-6 * nxi * nS, 0.0);
    near(s.k3, 3e-6 + p.dt_s * p.p * nxi * nS, 0.0);
    ck_assert_int_eq(s.n_steps, 1);
}
END_TEST

START_TEST(target_frame_and_shortest_path)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s1, s2;
    const double w[3] = {2e-3, 1e-3, -1e-3};
    amigo_asmc_input in = make_input(0.7, w);
    /* target = body attitude: the error is the identity, S = omega */
    memcpy(in.q_RT, in.q_RB, sizeof in.q_RT);
    amigo_asmc_output o1, o2;
    amigo_asmc_init(&p, &s1);
    amigo_asmc_step(&p, &s1, &in, &o1);
    for (int i = 0; i < 3; ++i) near(o1.S[i], w[i], 1e-18);
    near(o1.q_TB[3], 1.0, 1e-15);
    /* -q is the same attitude: identical output (shortest path, w >= 0) */
    in = make_input(0.7, w);
    amigo_asmc_init(&p, &s1);
    amigo_asmc_init(&p, &s2);
    amigo_asmc_step(&p, &s1, &in, &o1);
    for (int i = 0; i < 4; ++i) in.q_RB[i] = -in.q_RB[i];
    amigo_asmc_step(&p, &s2, &in, &o2);
    for (int i = 0; i < 3; ++i) ck_assert(o1.u_B[i] == o2.u_B[i]);
    ck_assert(o2.q_TB[3] >= 0.0);
    /* rotated target: q_RT about z by 1 rad, body at the same attitude + 0.1 rad about body x */
    double qt[4] = {0, 0, sin(0.5), cos(0.5)}, qe[4] = {sin(0.05), 0, 0, cos(0.05)}, qb[4];
    amigo_q_mul(qb, qt, qe);
    memcpy(in.q_RT, qt, sizeof qt);
    memcpy(in.q_RB, qb, sizeof qb);
    amigo_asmc_init(&p, &s1);
    amigo_asmc_step(&p, &s1, &in, &o1);
    for (int i = 0; i < 4; ++i) near(o1.q_TB[i], qe[i], 1e-15);
    /* non-unit input quaternions are normalised */
    for (int i = 0; i < 4; ++i) in.q_RB[i] *= 1.0002;
    amigo_asmc_init(&p, &s2);
    amigo_asmc_step(&p, &s2, &in, &o2);
    for (int i = 0; i < 4; ++i) near(o2.q_TB[i], qe[i], 1e-15);
}
END_TEST

START_TEST(zero_surface_guard_and_dead_zone)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s;
    amigo_asmc_init(&p, &s);
    const double w0[3] = {0, 0, 0};
    amigo_asmc_input in = make_input(0.0, w0);
    amigo_asmc_output o;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &in, &o), AMIGO_INFO_SATURATED);
    for (int i = 0; i < 3; ++i) {
        ck_assert(o.u_a_B[i] == 0.0);                 /* S/||S|| guarded at S = 0 */
        near(o.u_cmd_B[i], -p.sigma[i], 0.0);         /* sgn(0) = +1 (eq 11) */
    }
    ck_assert(o.u_B[0] == 0.0 && o.u_B[1] == 0.0);    /* sigma < u_min: no firing at rest */
    ck_assert(s.k2 == p.k2_0 && s.k3 == p.k3_0);      /* no adaptation inside the dead zone */
}
END_TEST

START_TEST(gain_clamps_and_slew_cap)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s;
    amigo_asmc_init(&p, &s);
    const double w[3] = {0.05, -0.05, 0.02};
    amigo_asmc_input in = make_input(2.5, w); /* ||qv|| = sin(1.25) = 0.949, k1 ||qv|| = 0.019 > cap */
    amigo_asmc_output o;
    for (int k = 0; k < 200000 && s.k3 < p.k3_max; ++k) amigo_asmc_step(&p, &s, &in, &o);
    ck_assert(s.k3 == p.k3_max);
    ck_assert(s.k2 <= p.k2_max);
    amigo_asmc_step(&p, &s, &in, &o);
    double nq = sin(1.25);
    near(o.S[0], w[0] + p.omega_slew_max * 1.0, 1e-18); /* qv / ||qv|| = e_x */
    ck_assert(nq * p.k1 > p.omega_slew_max);
    /* cap off: the paper's eq 10 */
    p.omega_slew_max = 0.0;
    amigo_asmc_step(&p, &s, &in, &o);
    near(o.S[0], w[0] + p.k1 * nq, 1e-18);
    /* k2 clamp: huge k3 drives eq 14's k2^3 growth to the clamp in one step */
    amigo_asmc_params q = amigo_asmc_params_default();
    q.k3_0 = 100.0; q.k3_max = 100.0; q.k2_0 = 1.0; q.k2_max = 1.5;
    amigo_asmc_init(&q, &s);
    amigo_asmc_step(&q, &s, &in, &o);
    ck_assert(s.k2 == 1.5);
    ck_assert(isfinite(s.k2));
}
END_TEST

START_TEST(outputs_are_chip_levels_and_wheel_limited)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s;
    amigo_asmc_init(&p, &s);
    unsigned seed = 12345u;
    for (int k = 0; k < 5000; ++k) {
        double r[7];
        for (int i = 0; i < 7; ++i) { seed = seed * 1103515245u + 12345u; r[i] = ((seed >> 8) & 0xffff) / 32768.0 - 1.0; }
        amigo_asmc_input in;
        double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]) + 1e-9;
        for (int i = 0; i < 4; ++i) in.q_RB[i] = r[i] / n;
        for (int i = 0; i < 3; ++i) in.omega_BR_B[i] = 0.1 * r[4 + i];
        amigo_q_identity(in.q_RT);
        amigo_asmc_output o;
        amigo_status st = amigo_asmc_step(&p, &s, &in, &o);
        ck_assert(st == AMIGO_OK || st == AMIGO_INFO_SATURATED);
        for (int ax = 0; ax < 2; ++ax) {
            double a = fabs(o.u_B[ax]);
            ck_assert(a == 0.0 || a == p.u_levels_xy[0] || a == p.u_levels_xy[1] || a == p.u_levels_xy[2]);
            ck_assert(o.u_B[ax] == 0.0 || (o.u_B[ax] > 0) == (o.u_cmd_B[ax] > 0));
        }
        ck_assert(fabs(o.u_B[2]) <= p.u_max_z);
    }
}
END_TEST

START_TEST(step_negative_statuses_leave_outputs_untouched)
{
    amigo_asmc_params p = amigo_asmc_params_default();
    amigo_asmc_state s;
    amigo_asmc_init(&p, &s);
    const double w[3] = {1e-3, 0, 0};
    amigo_asmc_input in = make_input(0.3, w);
    amigo_asmc_output o, ref;
    memset(&o, 0x5a, sizeof o);
    ref = o;
    amigo_asmc_state s0 = s;
    ck_assert_int_eq(amigo_asmc_step(NULL, &s, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_step(&p, NULL, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_step(&p, &s, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &in, NULL), AMIGO_ERR_NULL);
    amigo_asmc_input bad = in;
    bad.q_RB[2] = NAN;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &bad, &o), AMIGO_ERR_NONFINITE);
    bad = in;
    bad.omega_BR_B[1] = INFINITY;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &bad, &o), AMIGO_ERR_NONFINITE);
    bad = in;
    bad.q_RT[3] = NAN;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &bad, &o), AMIGO_ERR_NONFINITE);
    bad = in;
    for (int i = 0; i < 4; ++i) bad.q_RB[i] *= 0.1;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &bad, &o), AMIGO_ERR_RANGE);
    bad = in;
    for (int i = 0; i < 4; ++i) bad.q_RT[i] *= 3.0;
    ck_assert_int_eq(amigo_asmc_step(&p, &s, &bad, &o), AMIGO_ERR_RANGE);
    amigo_asmc_state sn = s;
    sn.k2 = NAN;
    ck_assert_int_eq(amigo_asmc_step(&p, &sn, &in, &o), AMIGO_ERR_NONFINITE);
    ck_assert(memcmp(&o, &ref, sizeof o) == 0);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("asmc");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, defaults_validate_and_invalid_params_rejected);
    tcase_add_test(tc, eq8_levels_table_and_sign_symmetry);
    tcase_add_test(tc, step_matches_closed_form_law);
    tcase_add_test(tc, target_frame_and_shortest_path);
    tcase_add_test(tc, zero_surface_guard_and_dead_zone);
    tcase_add_test(tc, gain_clamps_and_slew_cap);
    tcase_add_test(tc, outputs_are_chip_levels_and_wheel_limited);
    tcase_add_test(tc, step_negative_statuses_leave_outputs_untouched);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
