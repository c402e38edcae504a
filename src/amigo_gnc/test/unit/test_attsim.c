/* Tests of attsim.h: the closed loop gyrostat + ASMC + actuator bridge.
 * References:
 * - Figures 11 and 12 of the paper (initial conditions from NOTES.md, normalised): the robot must
 *   settle at the target (|q_v| <= 0.01, |w| <= 2e-4 rad/s until t_end) within 2x the bang-bang
 *   bound (issue 6's aim), with x/y torques only at the chip's levels and the wheel within its limits.
 *   The figures (settle time, bound, overshoot, propellant) are printed for the report.
 * - Robustness: plant inertia +-20 % (the controller does not use J), the URDF robot's inertia
 *   (robot.h default, +39 % on x/y from the cameras), each nozzle stuck closed,
 *   SRP + gravity-gradient disturbances: settle before t_end (no tighter claim: these are properties).
 * - Closed forms: the double-integrator minimum time (x0 = 1, v0 = 0, a = 1 -> 2 s; x0 = 0, v0 = 1 ->
 *   1 + sqrt 2 s), the default robot's mass properties (thin shell + cube + parallel axis) to 1e-12.
 * - Properties: rest at the target stays there with zero propellant; determinism (run twice, bytes).
 * - Convergence order: RK4's error ratio ~16 per halving of h (rk4_fourth_order).
 * Runs: each closed loop of 8000 s at h = 0.25 s is ~30 ms; the file stays well under the 60 s budget. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/attsim.h"

static const double Q11[4] = {0.2, -0.2, 0.3, 0.911}, W11[3] = {0.075, 0.01, 0.001};
static const double Q12[4] = {0.3, -0.4, 0.3, 0.812}, W12[3] = {0.02, 0.02, 0.01};

static double bound_of(const amigo_attsim_params *p, const double q[4], const double w[3])
{
    double ub[3] = {p->asmc.u_levels_xy[2], p->asmc.u_levels_xy[2], p->act.wheel_max_torque_nm}, tb, ta[3];
    ck_assert_int_eq(amigo_attsim_bangbang_bound(p->body.J_B_kgm2, ub, q, w, p->q_RT, ta, &tb), AMIGO_OK);
    return tb;
}

typedef struct levels_check {
    double lv[3];
    long n, bad_level, bad_wheel;
    double wheel_max_speed, wheel_max_torque;
} levels_check;

static int check_sample(const amigo_attsim_sample *s, void *user)
{
    levels_check *c = (levels_check *)user;
    c->n++;
    for (int ax = 0; ax < 2; ++ax) {
        double a = fabs(s->u_B_nm[ax]);
        if (!(a == 0.0 || a == c->lv[0] || a == c->lv[1] || a == c->lv[2])) c->bad_level++;
        /* the torque the chip applied is a level too (no faults in these runs) */
        double b = fabs(s->torque_thr_B_nm[ax]);
        int ok = b <= 1e-24;
        for (int k = 0; k < 3; ++k) ok = ok || fabs(b - c->lv[k]) <= 1e-12 * c->lv[k];
        if (!ok) c->bad_level++;
    }
    if (fabs(s->wheel_speed_radps) > c->wheel_max_speed || fabs(s->wheel_torque_nm) > c->wheel_max_torque)
        c->bad_wheel++;
    return 0;
}

static void run_figure(const char *name, const double q[4], const double w[3])
{
    amigo_attsim_params p = amigo_attsim_params_default();
    p.t_end_s = 8000.0;
    levels_check lc;
    memset(&lc, 0, sizeof lc);
    memcpy(lc.lv, p.asmc.u_levels_xy, sizeof lc.lv);
    lc.wheel_max_speed = p.act.wheel_max_speed_radps;
    lc.wheel_max_torque = p.act.wheel_max_torque_nm;
    amigo_attsim_result r;
    ck_assert_int_eq(amigo_attsim_run(&p, q, w, NULL, NULL, check_sample, &lc, &r), AMIGO_OK);
    double tb = bound_of(&p, q, w);
    printf("%s: thrust %.3g N/nozzle: settle %.1f s, bang-bang bound %.1f s (ratio %.2f), overshoot %.4f rad, "
           "propellant %.3e kg, max wheel %.1f rpm\n",
           name, p.act.thrust_n, r.settle_s, tb, r.settle_s / tb, r.overshoot_rad, r.propellant_kg,
           r.max_wheel_speed_radps * 60 / (2 * AMIGO_PI));
    ck_assert(r.settled);
    ck_assert(r.settle_s <= 2.0 * tb);
    ck_assert(r.overshoot_rad <= 2.0 * asin(p.tol_qv) + 1e-12); /* never leaves the band once in the box */
    ck_assert(r.propellant_kg > 0.0 && r.propellant_kg < p.act.propellant_kg);
    ck_assert_int_eq(lc.bad_level, 0);
    ck_assert_int_eq(r.n_offlevel_xy, 0);
    ck_assert_int_eq(lc.bad_wheel, 0);
    ck_assert(r.max_wheel_speed_radps <= p.act.wheel_max_speed_radps);
    ck_assert(r.max_wheel_torque_nm <= p.act.wheel_max_torque_nm);
    ck_assert_int_eq(lc.n, r.n_control_steps);
    /* final state inside the band */
    ck_assert(amigo_v3_norm(r.omega_BR_B) <= p.tol_omega_radps);
    ck_assert(fabs(r.q_RB[3]) >= cos(asin(p.tol_qv)));
}

START_TEST(figure_11_settles_within_2x_bound) { run_figure("Figure 11", Q11, W11); }
END_TEST
START_TEST(figure_12_settles_within_2x_bound) { run_figure("Figure 12", Q12, W12); }
END_TEST

START_TEST(robust_to_inertia_error)
{
    const double *qs[2] = {Q11, Q12}, *ws[2] = {W11, W12};
    for (int f = 0; f < 2; ++f)
        for (int sg = -1; sg <= 1; sg += 2) {
            amigo_attsim_params p = amigo_attsim_params_default();
            p.t_end_s = 8000.0;
            for (int i = 0; i < 9; ++i) p.body.J_B_kgm2[i] *= 1.0 + 0.2 * sg;
            amigo_attsim_result r;
            ck_assert_int_eq(amigo_attsim_run(&p, qs[f], ws[f], NULL, NULL, NULL, NULL, &r), AMIGO_OK);
            double tb = bound_of(&p, qs[f], ws[f]);
            printf("Figure %d, inertia %+d %%: settle %.1f s (bound %.1f s), propellant %.3e kg\n", 11 + f, 20 * sg,
                   r.settle_s, tb, r.propellant_kg);
            ck_assert(r.settled);
            ck_assert(r.settle_s <= 2.0 * tb);
        }
}
END_TEST

/* the URDF robot of robot.h (cube, sphere, chip, wheel and 10 g of cameras on top of the sphere:
 * Jxx, Jyy ~0.0374, +39 % over the cube + sphere default) as the plant */
START_TEST(urdf_robot_plant)
{
    const double *qs[2] = {Q11, Q12}, *ws[2] = {W11, W12};
    amigo_robot_params rp = amigo_robot_params_default();
    for (int f = 0; f < 2; ++f) {
        amigo_attsim_params p = amigo_attsim_params_default();
        p.t_end_s = 8000.0;
        memcpy(p.body.J_B_kgm2, rp.J_B_kgm2, sizeof p.body.J_B_kgm2);
        amigo_attsim_result r;
        ck_assert_int_eq(amigo_attsim_run(&p, qs[f], ws[f], NULL, NULL, NULL, NULL, &r), AMIGO_OK);
        double tb = bound_of(&p, qs[f], ws[f]);
        printf("Figure %d, URDF robot inertia (%.4f %.4f %.4f): settle %.1f s (bound %.1f s, ratio %.2f), "
               "propellant %.3e kg\n", 11 + f, rp.J_B_kgm2[0], rp.J_B_kgm2[4], rp.J_B_kgm2[8], r.settle_s, tb,
               r.settle_s / tb, r.propellant_kg);
        ck_assert(r.settled);
        ck_assert(r.settle_s <= 2.0 * tb);
    }
}
END_TEST

START_TEST(robust_to_one_nozzle_stuck_closed)
{
    const double *qs[2] = {Q11, Q12}, *ws[2] = {W11, W12};
    for (int f = 0; f < 2; ++f)
        for (unsigned i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
            amigo_attsim_params p = amigo_attsim_params_default();
            p.t_end_s = 8000.0;
            p.stuck_closed_mask = 1u << i;
            amigo_attsim_result r;
            ck_assert_int_eq(amigo_attsim_run(&p, qs[f], ws[f], NULL, NULL, NULL, NULL, &r), AMIGO_OK);
            printf("Figure %d, nozzle %u (%s) stuck closed: settle %.1f s, propellant %.3e kg\n", 11 + f, i,
                   amigo_actuators_nozzle_name(i), r.settle_s, r.propellant_kg);
            ck_assert_msg(r.settled, "figure %d nozzle %u", 11 + f, i);
            ck_assert_int_eq(r.n_offlevel_xy, 0);
        }
}
END_TEST

START_TEST(rejects_srp_and_gravity_gradient)
{
    /* Bennu-like: GM 4.892 m^3/s^2, robot 300 m from the CoM; 1.12 AU; Sun 45 deg from the target z:
     * SRP torque ~ 1.05 * 4.56e-6 / 1.12^2 * 0.785 * 0.521 * sin 45 = 1.1e-6 N m, 0.75 u_max. */
    amigo_attsim_params p = amigo_attsim_params_default();
    p.t_end_s = 8000.0;
    amigo_attsim_env env;
    memset(&env, 0, sizeof env);
    env.gm_m3s2 = 4.892;
    amigo_v3_set(env.r_BA_R_m, 300.0, 0.0, 0.0);
    memcpy(env.J_B_kgm2, p.body.J_B_kgm2, sizeof env.J_B_kgm2);
    amigo_v3_set(env.sun_dir_R, sqrt(0.5), 0.0, sqrt(0.5));
    env.p_srp_npm2 = 4.56e-6 / (1.12 * 1.12);
    env.area_m2 = AMIGO_PI * 0.25;
    env.c_r = 1.05;
    double m, zc;
    amigo_attsim_robot_inertia(env.J_B_kgm2, &m, &zc);
    amigo_v3_set(env.r_cp_B_m, 0.0, 0.0, 0.55 - zc);
    double L[3], qi[4] = {0, 0, 0, 1}, w0[3] = {0, 0, 0};
    ck_assert_int_eq(amigo_attsim_env_disturbance(0.0, qi, w0, L, &env), 0);
    double Lref = env.c_r * env.p_srp_npm2 * env.area_m2 * (0.55 - zc) * sqrt(0.5); /* about -y: z x (-x) */
    ck_assert(fabs(L[1] + Lref) <= 1e-9 * Lref + 1e-15); /* GG is 0 at identity with r along x, J diagonal */
    ck_assert(fabs(L[0]) <= 1e-20 && fabs(L[2]) <= 1e-20);
    ck_assert_int_eq(amigo_attsim_env_disturbance(0.0, qi, w0, L, NULL), -1);
    const double *qs[2] = {Q11, Q12}, *ws[2] = {W11, W12};
    for (int f = 0; f < 2; ++f) {
        amigo_attsim_result r;
        ck_assert_int_eq(amigo_attsim_run(&p, qs[f], ws[f], amigo_attsim_env_disturbance, &env, NULL, NULL, &r),
                         AMIGO_OK);
        printf("Figure %d with SRP (%.2e N m at the target) + gravity gradient: settle %.1f s, propellant %.3e kg\n",
               11 + f, Lref, r.settle_s, r.propellant_kg);
        ck_assert(r.settled);
    }
}
END_TEST

START_TEST(rest_at_target_stays_without_propellant)
{
    amigo_attsim_params p = amigo_attsim_params_default();
    p.t_end_s = 500.0;
    double q[4] = {0, 0, 0, 1}, w[3] = {0, 0, 0};
    amigo_attsim_result r;
    ck_assert_int_eq(amigo_attsim_run(&p, q, w, NULL, NULL, NULL, NULL, &r), AMIGO_OK);
    ck_assert(r.settled && r.settle_s == 0.0);
    ck_assert(r.propellant_kg == 0.0);
    ck_assert(amigo_v3_norm(r.omega_BR_B) <= 1e-6); /* only the wheel's z chatter sigma_z dt / Jzz */
    /* a non-identity target (the landing site frame): start there, stay there */
    double qt[4] = {0.1, -0.3, 0.2, 0.0};
    qt[3] = sqrt(1.0 - 0.01 - 0.09 - 0.04);
    memcpy(p.q_RT, qt, sizeof qt);
    ck_assert_int_eq(amigo_attsim_run(&p, qt, w, NULL, NULL, NULL, NULL, &r), AMIGO_OK);
    ck_assert(r.settled && r.propellant_kg == 0.0);
    /* and from Figure 12's state toward that target */
    p.t_end_s = 8000.0;
    ck_assert_int_eq(amigo_attsim_run(&p, Q12, W12, NULL, NULL, NULL, NULL, &r), AMIGO_OK);
    ck_assert(r.settled);
    double e[4], qtc[4];
    amigo_q_conj(qtc, qt);
    amigo_q_mul(e, qtc, r.q_RB);
    ck_assert(fabs(e[3]) >= cos(asin(0.01)));
}
END_TEST

START_TEST(double_integrator_closed_forms_and_bound)
{
    ck_assert(fabs(amigo_attsim_double_integrator_time(1.0, 0.0, 1.0) - 2.0) <= 1e-15);
    ck_assert(fabs(amigo_attsim_double_integrator_time(-1.0, 0.0, 1.0) - 2.0) <= 1e-15);
    ck_assert(fabs(amigo_attsim_double_integrator_time(0.0, 1.0, 1.0) - (1.0 + sqrt(2.0))) <= 1e-15);
    ck_assert(fabs(amigo_attsim_double_integrator_time(-0.5, 1.0, 1.0) - 1.0) <= 1e-15); /* on the curve */
    ck_assert(fabs(amigo_attsim_double_integrator_time(0.0, 0.0, 1.0)) <= 0.0);
    ck_assert(isnan(amigo_attsim_double_integrator_time(1.0, 0.0, 0.0)));
    ck_assert(isnan(amigo_attsim_double_integrator_time(NAN, 0.0, 1.0)));
    /* bound: pure rate about x (q at target): the time to null it, w / a, is at least the stop time */
    double J[9] = {2, 0, 0, 0, 3, 0, 0, 0, 4}, u[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1}, w[3] = {0.5, 0, 0};
    double ta[3], tb;
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u, q, w, q, ta, &tb), AMIGO_OK);
    ck_assert(tb >= 0.5 / 0.5 - 1e-12);
    ck_assert(fabs(ta[1]) <= 0.0 && fabs(ta[2]) <= 0.0);
    /* pure rotation of 0.4 rad about y at rest: 2 sqrt(theta / a) */
    double qy[4] = {0, sin(0.2), 0, cos(0.2)}, wz[3] = {0, 0, 0};
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u, qy, wz, q, ta, &tb), AMIGO_OK);
    ck_assert(fabs(tb - 2.0 * sqrt(0.4 / (1.0 / 3.0))) <= 1e-12);
    /* a fast spin finishes its turns: the bound ~ w / a, not the reversal time */
    double wf[3] = {0.0, 0.0, 10.0};
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u, q, wf, q, ta, &tb), AMIGO_OK);
    ck_assert(tb >= 40.0 && tb <= 40.0 + 2.0 * sqrt(AMIGO_PI * 4.0) + 1e-9);
    /* negative statuses */
    ck_assert_int_eq(amigo_attsim_bangbang_bound(NULL, u, q, w, q, ta, &tb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u, q, w, q, ta, NULL), AMIGO_ERR_NULL);
    double wn[3] = {NAN, 0, 0};
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u, q, wn, q, ta, &tb), AMIGO_ERR_NONFINITE);
    double u0[3] = {1, 0, 1};
    ck_assert_int_eq(amigo_attsim_bangbang_bound(J, u0, q, w, q, ta, &tb), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(robot_inertia_closed_form)
{
    double J[9], m, z;
    amigo_attsim_robot_inertia(J, &m, &z);
    double ms = AMIGO_PI * 1.27e-5 * 1390.0; /* 4 pi (0.5)^2 t rho */
    ck_assert(fabs(m - (1.0 + ms)) <= 1e-12);
    ck_assert(fabs(z - ms * 0.55 / (1.0 + ms)) <= 1e-12);
    double jzz = 0.01 / 6.0 + 2.0 / 3.0 * ms * 0.25;
    double jxx = jzz + 1.0 * z * z + ms * (0.55 - z) * (0.55 - z);
    ck_assert(fabs(J[8] - jzz) <= 1e-12 * jzz);
    ck_assert(fabs(J[0] - jxx) <= 1e-12 * jxx && fabs(J[4] - jxx) <= 1e-12 * jxx);
    ck_assert(J[1] == 0.0 && J[2] == 0.0 && J[5] == 0.0);
    /* the documented numbers (attsim.h amigo_attsim_robot_inertia(), src/amigo_gnc/CONTROL.md) */
    ck_assert(fabs(J[0] - 0.026804) <= 5e-7 && fabs(J[8] - 0.010910) <= 5e-7 && fabs(m - 1.055459) <= 5e-7);
    amigo_attsim_robot_inertia(J, NULL, NULL);
}
END_TEST

static int stop_at_10(const amigo_attsim_sample *s, void *user)
{
    (void)user;
    return s->t_s >= 10.0 - 1e-9;
}
static int failing_hook(double t, const double q[4], const double w[3], double L[3], void *user)
{
    (void)q; (void)w; (void)user;
    L[0] = L[1] = L[2] = 0.0;
    return t > 5.0;
}

START_TEST(determinism_callback_stop_and_negative_statuses)
{
    amigo_attsim_params p = amigo_attsim_params_default();
    p.t_end_s = 1000.0;
    amigo_attsim_result r1, r2;
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_OK);
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, W11, NULL, NULL, NULL, NULL, &r2), AMIGO_OK);
    ck_assert(memcmp(&r1, &r2, sizeof r1) == 0);
    ck_assert(!r1.settled && isnan(r1.settle_s)); /* 1000 s is shorter than Figure 11's rate null alone */
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, W11, NULL, NULL, stop_at_10, NULL, &r1), AMIGO_OK);
    ck_assert(fabs(r1.t_end_s - 10.0) <= 1e-9);
    amigo_attsim_result ref;
    memset(&ref, 0x77, sizeof ref);
    r1 = ref;
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, W11, failing_hook, NULL, NULL, NULL, &r1), AMIGO_ERR_INTEGRATOR);
    ck_assert_int_eq(amigo_attsim_run(NULL, Q11, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_attsim_run(&p, NULL, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, NULL, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, W11, NULL, NULL, NULL, NULL, NULL), AMIGO_ERR_NULL);
    double qn[4] = {NAN, 0, 0, 1}, qs[4] = {0.01, 0, 0, 0.1}, wn[3] = {0, INFINITY, 0};
    ck_assert_int_eq(amigo_attsim_run(&p, qn, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_attsim_run(&p, Q11, wn, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_attsim_run(&p, qs, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_RANGE);
    ck_assert(memcmp(&r1, &ref, sizeof r1) == 0);
    /* invalid parameters */
    ck_assert_int_eq(amigo_attsim_params_validate(NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 12; ++c) {
        amigo_attsim_params q = amigo_attsim_params_default();
        switch (c) {
        case 0: q.act.valve_period_s = 0.25; break;          /* != control period */
        case 1: q.h_s = 0.0; break;
        case 2: q.h_s = 2.0 * q.asmc.dt_s; break;
        case 3: q.t_end_s = 0.0; break;
        case 4: q.tol_qv = 0.0; break;
        case 5: q.tol_omega_radps = NAN; break;
        case 6: q.q_RT[3] = 0.5; break;                      /* not unit */
        case 7: q.L_const_B_nm[0] = NAN; break;
        case 8: q.stuck_closed_mask = 1u << 8; break;
        case 9: q.wheel_speed0_radps = 2.0 * q.act.wheel_max_speed_radps; break;
        case 10: q.body.J_B_kgm2[0] = -1.0; break;
        default: q.asmc.k1 = 0.0; break;
        }
        ck_assert_msg(amigo_attsim_params_validate(&q) == AMIGO_ERR_PARAM, "case %d", c);
        ck_assert_int_eq(amigo_attsim_run(&q, Q11, W11, NULL, NULL, NULL, NULL, &r1), AMIGO_ERR_PARAM);
    }
}
END_TEST

/* RK4 order: over 40 s from Figure 12's state (the controller's levels are identical in every run, so
 * the plant sees the same piecewise-constant torque), the error against h = 1/64 s falls by ~2^4 per
 * halving of h. Accepted ratio band [10, 22] (the asymptotic 16 with the h^5 terms still present). */
START_TEST(rk4_fourth_order)
{
    const double hs[4] = {0.5, 0.25, 0.125, 1.0 / 64.0};
    double fin[4][7];
    for (int k = 0; k < 4; ++k) {
        amigo_attsim_params p = amigo_attsim_params_default();
        p.t_end_s = 40.0;
        p.h_s = hs[k];
        amigo_attsim_result r;
        ck_assert_int_eq(amigo_attsim_run(&p, Q12, W12, NULL, NULL, NULL, NULL, &r), AMIGO_OK);
        memcpy(fin[k], r.q_RB, 4 * sizeof(double));
        memcpy(fin[k] + 4, r.omega_BR_B, 3 * sizeof(double));
    }
    double e[3];
    for (int k = 0; k < 3; ++k) {
        e[k] = 0.0;
        for (int i = 0; i < 4; ++i) e[k] = fmax(e[k], fabs(fin[k][i] - fin[3][i]));
    }
    printf("RK4 errors at 40 s: h 0.5 %.3e, 0.25 %.3e, 0.125 %.3e (ratios %.1f, %.1f)\n", e[0], e[1], e[2],
           e[0] / e[1], e[1] / e[2]);
    ck_assert(e[0] > 0.0 && e[0] < 1e-6);
    ck_assert(e[0] / e[1] >= 10.0 && e[0] / e[1] <= 22.0);
    ck_assert(e[1] / e[2] >= 10.0 && e[1] / e[2] <= 22.0);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("attsim");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, figure_11_settles_within_2x_bound);
    tcase_add_test(tc, figure_12_settles_within_2x_bound);
    tcase_add_test(tc, robust_to_inertia_error);
    tcase_add_test(tc, urdf_robot_plant);
    tcase_add_test(tc, robust_to_one_nozzle_stuck_closed);
    tcase_add_test(tc, rejects_srp_and_gravity_gradient);
    tcase_add_test(tc, rest_at_target_stays_without_propellant);
    tcase_add_test(tc, double_integrator_closed_forms_and_bound);
    tcase_add_test(tc, robot_inertia_closed_form);
    tcase_add_test(tc, rk4_fourth_order);
    tcase_add_test(tc, determinism_callback_stop_and_negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
