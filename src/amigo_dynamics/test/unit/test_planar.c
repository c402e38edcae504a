/* Unit tests of planar.h (planar up-righting model, eqs 32-46 derived afresh) and a cross-check of the
 * 3D contact (robot.h + contact.h) against it on a flat patch.
 * Integration: integrator.h fixed-step RK4.
 * References and tolerances:
 * - energy: with friction, damping and torque off, E = T + V is conserved (property of the Lagrangian
 *   derivation). The contact force has a kink at first touch (K y_c is continuous, its slope is not), so
 *   RK4 at h = 1e-4 s keeps E to ~1e-9 relative over a few bounces; tolerance 1e-7 relative.
 * - power balance with everything on: E(T) - E(0) = integral of the non-conservative power
 *   (augmented state), tolerance 1e-6 of the energy exchanged. The friction regularisation is stiff
 *   (mu F_n / v_eps acts as a viscous coefficient) and damping switches on at first touch: measured
 *   relative error 3e-5 / 3e-8 / 3e-9 at h = 1e-4 / 5e-5 / 2.5e-5 s, so h = 2.5e-5 s is used.
 * - rest: the static equilibria (PAPER: upright on two equal legs; RIGID: on its side, cube corner and
 *   sphere, solved by Newton here) have ds/dt = 0 (1e-13 m/s^2 absolute: the rounding of K y_c / m with
 *   K y_c ~ 40 N s/m-scale terms cancelling to m g ~ 1e-4 N) and do not move under zero torque in 100 s
 *   (1e-9 m, 1e-9 rad).
 * - 3D vs planar: the 3D robot tipping over about its body y axis on a flat mesh (frictionless, one
 *   cube edge = two corners, so planar K1 = 2 K_cube, C1 = 2 C_cube) integrates the same ODE as the
 *   planar RIGID model: with the same RK4 step the trajectories agree to rounding; tolerance 1e-7 m and
 *   1e-7 rad over the 150 s tip-over.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/planar.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "robot_sim.h"

typedef struct pctx {
    amigo_planar_params p;
    double u;
} pctx;

/* y = planar state + W (integrated non-conservative work) */
static int prhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    const pctx *c = user;
    amigo_planar_output o;
    if (amigo_planar_deriv(&c->p, y, c->u, yd, &o) < 0) return -1;
    yd[6] = o.power_nc_w;
    return 0;
}

static amigo_ode *pode(pctx *c, double h)
{
    amigo_ode_params op = amigo_ode_params_default();
    op.method = AMIGO_ODE_RK4;
    op.n = 7;
    op.h_s = h;
    op.max_steps = 100000000;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&op, prhs, NULL, NULL, c, &o), AMIGO_OK);
    return o;
}

static void prun(pctx *c, double *y, double h, double t_end)
{
    amigo_ode *o = pode(c, h);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    double tr;
    ck_assert_int_eq(amigo_ode_advance(o, t_end, &tr, y, NULL), AMIGO_OK);
    amigo_ode_destroy(o);
}

START_TEST(energy_conserved_without_dissipation)
{
    for (int geom = 0; geom < 2; ++geom) {
        pctx c;
        c.p = amigo_planar_params_default();
        c.p.geometry = geom ? AMIGO_PLANAR_GEOM_RIGID : AMIGO_PLANAR_GEOM_PAPER;
        c.p.C_nspm[0] = c.p.C_nspm[1] = 0.0;
        c.p.mu_d = 0.0;
        c.p.g_mps2 = 1e-2; /* stronger gravity: several bounces within the run */
        c.u = 0.0;
        if (!geom) { /* PAPER: legs of similar length so that both touch down */
            c.p.r_c1_m = 0.1;
            c.p.r_c2_m = 0.105;
        }
        /* tilted, spinning, falling from just above the ground: both contacts get exercised */
        double y[7] = {0.0, geom ? 0.15 : 0.125, geom ? 0.85 : AMIGO_PI / 2 + 0.2, 0.01, -0.05, 0.02, 0.0};
        double E0, E1;
        ck_assert_int_eq(amigo_planar_energy(&c.p, y, &E0), AMIGO_OK);
        int touched[2] = {0, 0};
        amigo_ode *o = pode(&c, 1e-4);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
        double Emax = 0.0;
        for (int i = 1; i <= 200; ++i) {
            double tr;
            ck_assert_int_eq(amigo_ode_advance(o, 0.1 * i, &tr, y, NULL), AMIGO_OK);
            double yd[6];
            amigo_planar_output out;
            ck_assert(amigo_planar_deriv(&c.p, y, 0.0, yd, &out) >= 0);
            touched[0] |= out.active[0];
            touched[1] |= out.active[1];
            ck_assert_int_eq(amigo_planar_energy(&c.p, y, &E1), AMIGO_OK);
            Emax = fmax(Emax, fabs(E1 - E0));
        }
        amigo_ode_destroy(o);
        double scale = fabs(E0) + 0.5 * c.p.mass_kg * 0.05 * 0.05;
        ck_assert_msg(Emax <= 1e-7 * scale, "geom %d: |dE| %.3e (scale %.3e)", geom, Emax, scale);
        ck_assert_msg(touched[0] && touched[1], "geom %d: contacts %d %d", geom, touched[0], touched[1]);
    }
}
END_TEST

START_TEST(power_balance_with_dissipation_and_torque)
{
    for (int geom = 0; geom < 2; ++geom) {
        pctx c;
        c.p = amigo_planar_params_default();
        c.p.geometry = geom ? AMIGO_PLANAR_GEOM_RIGID : AMIGO_PLANAR_GEOM_PAPER;
        c.p.g_mps2 = 1e-2;
        c.u = 2e-4;
        if (!geom) {
            c.p.r_c1_m = 0.1;
            c.p.r_c2_m = 0.105;
        }
        double y[7] = {0.0, geom ? 0.15 : 0.125, geom ? 0.85 : AMIGO_PI / 2 + 0.2, 0.01, -0.05, 0.02, 0.0};
        double E0, E1;
        ck_assert_int_eq(amigo_planar_energy(&c.p, y, &E0), AMIGO_OK);
        prun(&c, y, 2.5e-5, 20.0);
        ck_assert_int_eq(amigo_planar_energy(&c.p, y, &E1), AMIGO_OK);
        double W = y[6];
        ck_assert(fabs(W) > 1e-5); /* work was done */
        ck_assert_msg(fabs(E1 - E0 - W) <= 1e-6 * fabs(W), "geom %d: E1-E0 %.9e W %.9e", geom, E1 - E0, W);
    }
}
END_TEST

START_TEST(rest_on_flat_ground)
{
    /* PAPER geometry, equal legs, upright at the static sinkage */
    pctx c;
    c.p = amigo_planar_params_default();
    c.p.geometry = AMIGO_PLANAR_GEOM_PAPER;
    c.p.r_c1_m = c.p.r_c2_m = 0.1;
    c.p.K_npm[1] = c.p.K_npm[0];
    c.u = 0.0;
    const double m = c.p.mass_kg, g = c.p.g_mps2;
    double y[7] = {0.3, 0.1 - m * g / (2.0 * c.p.K_npm[0]), AMIGO_PI / 2, 0, 0, 0, 0};
    double yd[6];
    amigo_planar_output o;
    ck_assert_int_eq(amigo_planar_deriv(&c.p, y, 0.0, yd, &o), AMIGO_INFO_CONTACT);
    for (int k = 0; k < 6; ++k) ck_assert_msg(fabs(yd[k]) <= 1e-13, "k=%d %.3e", k, yd[k]);
    ck_assert_double_eq_tol(o.Fn_n[0] + o.Fn_n[1], m * g, 1e-9 * m * g);
    double y0[7];
    memcpy(y0, y, sizeof y);
    prun(&c, y, 0.01, 100.0);
    for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(y[k] - y0[k]) <= 1e-9, "paper k=%d moved %.3e", k, y[k] - y0[k]);

    /* RIGID geometry: on its side (corner + sphere), equilibrium by Newton on (y, theta) */
    c.p = amigo_planar_params_default();
    double s[7] = {0.0, 0.0, AMIGO_PI / 2 - 38.6 * AMIGO_PI / 180.0, 0, 0, 0, 0};
    /* start y with the corner 0.2 mm deep (both contacts active: the Jacobian is then regular) */
    {
        double sn = sin(s[2]), cs = cos(s[2]);
        s[1] = -(-c.p.corner_B_m[0] * cs + c.p.corner_B_m[1] * sn) - 2e-4;
    }
    for (int it = 0; it < 50; ++it) {
        double f[2], Jm[4];
        double base[6];
        ck_assert(amigo_planar_deriv(&c.p, s, 0.0, base, NULL) >= 0);
        f[0] = base[4];
        f[1] = base[5];
        for (int j = 0; j < 2; ++j) {
            double sp[7];
            memcpy(sp, s, sizeof sp);
            double hstep = j == 0 ? 1e-9 : 1e-8;
            sp[1 + j] += hstep;
            double d2[6];
            ck_assert(amigo_planar_deriv(&c.p, sp, 0.0, d2, NULL) >= 0);
            Jm[0 + j] = (d2[4] - base[4]) / hstep;
            Jm[2 + j] = (d2[5] - base[5]) / hstep;
        }
        double det = Jm[0] * Jm[3] - Jm[1] * Jm[2];
        s[1] -= (Jm[3] * f[0] - Jm[1] * f[1]) / det;
        s[2] -= (-Jm[2] * f[0] + Jm[0] * f[1]) / det;
    }
    ck_assert_int_eq(amigo_planar_deriv(&c.p, s, 0.0, yd, &o), AMIGO_INFO_CONTACT);
    ck_assert(o.active[0] && o.active[1]);
    for (int k = 0; k < 6; ++k) ck_assert_msg(fabs(yd[k]) <= 1e-13, "rigid k=%d %.3e", k, yd[k]);
    /* the resting tilt is the geometric one of test_robot (38.62 deg) up to the micrometre sinkage */
    ck_assert(fabs((AMIGO_PI / 2 - s[2]) * 180.0 / AMIGO_PI - 38.618) < 0.01);
    memcpy(y0, s, sizeof s);
    prun(&c, s, 0.01, 100.0);
    for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(s[k] - y0[k]) <= 1e-9, "rigid k=%d moved %.3e", k, s[k] - y0[k]);
}
END_TEST

/* ---- 3D robot vs planar RIGID on a flat patch ---- */
START_TEST(contact_3d_matches_planar_tip_over)
{
    amigo_shape sh;
    robot_sim r;
    robot_sim_on_flat_patch(&r, &sh);
    r.p.contact.mu = 0.0;
    double g[3] = {0.0, 0.0, -1e-4};
    r.w.gravity.eval = robot_sim_const_field;
    r.w.gravity.ctx = g;
    const double phi0 = 35.0 * AMIGO_PI / 180.0;
    double y3[AMIGO_ROBOT_NY];
    memset(y3, 0, sizeof y3);
    double q0[4] = {0.0, sin(0.5 * phi0), 0.0, cos(0.5 * phi0)};
    memcpy(y3 + AMIGO_ROBOT_Y_Q, q0, sizeof q0);
    /* lowest corner (x = +0.05 bottom edge) 1 mm above the ground */
    double c[3];
    amigo_q_rotate(c, q0, r.p.contact_shape.r_corner_B_m[1]);
    y3[AMIGO_ROBOT_Y_R + 2] = -c[2] + 1e-3;
    y3[AMIGO_ROBOT_Y_R + 0] = 0.2;

    pctx pc;
    pc.p = amigo_planar_params_default();
    pc.p.mu_d = 0.0;
    pc.p.K_npm[0] = 2.0 * r.p.contact.K_cube_npm;
    pc.p.C_nspm[0] = 2.0 * r.p.contact.C_cube_nspm;
    pc.p.K_npm[1] = r.p.contact.K_sphere_npm;
    pc.p.C_nspm[1] = r.p.contact.C_sphere_nspm;
    pc.p.J_kgm2 = r.p.J_B_kgm2[4];
    pc.p.mass_kg = r.p.mass_kg;
    pc.p.g_mps2 = 1e-4;
    pc.p.corner_B_m[0] = r.p.contact_shape.r_corner_B_m[1][0];
    pc.p.corner_B_m[1] = r.p.contact_shape.r_corner_B_m[1][2];
    pc.p.sphere_B_m[0] = r.p.contact_shape.r_sphere_B_m[0];
    pc.p.sphere_B_m[1] = r.p.contact_shape.r_sphere_B_m[2];
    pc.p.sphere_radius_m = r.p.contact_shape.sphere_radius_m;
    pc.u = 0.0;
    ck_assert_int_eq(amigo_planar_params_validate(&pc.p), AMIGO_OK);
    double y2[7] = {0.2, y3[AMIGO_ROBOT_Y_R + 2], AMIGO_PI / 2 - phi0, 0, 0, 0, 0};

    const double h = 2e-3;
    amigo_ode_params op = amigo_ode_params_default();
    op.method = AMIGO_ODE_RK4;
    op.n = AMIGO_ROBOT_NY;
    op.h_s = h;
    op.max_steps = 100000000;
    amigo_ode *o3 = NULL;
    ck_assert_int_eq(amigo_ode_create(&op, robot_sim_rhs, NULL, robot_sim_project, &r, &o3), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_reset(o3, 0.0, y3), AMIGO_OK);
    amigo_ode *o2 = pode(&pc, h);
    ck_assert_int_eq(amigo_ode_reset(o2, 0.0, y2), AMIGO_OK);
    double max_dx = 0.0, max_dth = 0.0, tilt_end = 0.0;
    int sphere_touched = 0;
    for (int i = 1; i <= 150; ++i) {
        double tr;
        ck_assert_int_eq(amigo_ode_advance(o3, 1.0 * i, &tr, y3, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_advance(o2, 1.0 * i, &tr, y2, NULL), AMIGO_OK);
        double ez[3] = {0, 0, 1}, z[3];
        amigo_q_rotate(z, y3 + AMIGO_ROBOT_Y_Q, ez);
        double phi = atan2(z[0], z[2]);
        max_dx = fmax(max_dx, fmax(fabs(y3[AMIGO_ROBOT_Y_R] - y2[0]), fabs(y3[AMIGO_ROBOT_Y_R + 2] - y2[1])));
        max_dth = fmax(max_dth, fabs(phi - (AMIGO_PI / 2 - y2[2])));
        ck_assert(fabs(y3[AMIGO_ROBOT_Y_R + 1]) < 1e-12 && fabs(z[1]) < 1e-12); /* stays planar */
        double yd[6];
        amigo_planar_output po;
        ck_assert(amigo_planar_deriv(&pc.p, y2, 0.0, yd, &po) >= 0);
        sphere_touched |= po.active[1];
        tilt_end = phi;
    }
    if (getenv("BODY_DEBUG"))
        fprintf(stderr, "3D vs planar: dx %.3e m, dtheta %.3e rad, final tilt %.4f deg\n", max_dx, max_dth,
                tilt_end * 180.0 / AMIGO_PI);
    ck_assert_msg(max_dx <= 1e-7 && max_dth <= 1e-7, "3D vs planar: dx %.3e m, dtheta %.3e rad", max_dx, max_dth);
    /* and it did tip over onto the sphere */
    ck_assert(sphere_touched);
    ck_assert(tilt_end * 180.0 / AMIGO_PI > 38.0);
    amigo_ode_destroy(o3);
    amigo_ode_destroy(o2);
    body_bvh_free((amigo_bvh *)r.w.terrain, &sh);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_planar_params p = amigo_planar_params_default();
    ck_assert_int_eq(amigo_planar_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_planar_params_validate(NULL), AMIGO_ERR_NULL);
#define BAD(stmt) \
    AMIGO_CHECK_PARAM_REFUSED(amigo_planar_params, amigo_planar_params_default, amigo_planar_params_validate, stmt)
    BAD(q.mass_kg = 0.0);
    BAD(q.J_kgm2 = NAN);
    BAD(q.g_mps2 = -1.0);
    BAD(q.K_npm[1] = 0.0);
    BAD(q.C_nspm[0] = -1.0);
    BAD(q.mu_d = NAN);
    BAD(q.v_eps_mps = -1e-3);
    BAD(q.geometry = (amigo_planar_geometry)7);
    BAD(q.sphere_radius_m = 0.0);
    BAD(q.corner_B_m[1] = INFINITY);
    BAD(q.geometry = AMIGO_PLANAR_GEOM_PAPER; q.r_c1_m = 0.0);
    BAD(q.geometry = AMIGO_PLANAR_GEOM_PAPER; q.r_c2_m = NAN);
#undef BAD
    double s[6] = {0, 1, 1, 0, 0, 0}, ds[6] = {7, 7, 7, 7, 7, 7}, E = 5;
    ck_assert_int_eq(amigo_planar_deriv(NULL, s, 0, ds, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planar_deriv(&p, NULL, 0, ds, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planar_deriv(&p, s, 0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planar_deriv(&p, s, NAN, ds, NULL), AMIGO_ERR_NONFINITE);
    s[4] = INFINITY;
    ck_assert_int_eq(amigo_planar_deriv(&p, s, 0, ds, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planar_energy(&p, s, &E), AMIGO_ERR_NONFINITE);
    s[4] = 0;
    ck_assert(ds[0] == 7 && E == 5);
    ck_assert_int_eq(amigo_planar_energy(NULL, s, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planar_energy(&p, NULL, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planar_energy(&p, s, NULL), AMIGO_ERR_NULL);
    /* in flight: no contact, free fall, no torque */
    ck_assert_int_eq(amigo_planar_deriv(&p, s, 1e-3, ds, NULL), AMIGO_OK);
    ck_assert_double_eq_tol(ds[4], -p.g_mps2, 1e-18);
    ck_assert_double_eq_tol(ds[5], 1e-3 / p.J_kgm2, 1e-15);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("planar");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, energy_conserved_without_dissipation);
    tcase_add_test(tc, power_balance_with_dissipation_and_torque);
    tcase_add_test(tc, rest_on_flat_ground);
    tcase_add_test(tc, contact_3d_matches_planar_tip_over);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
