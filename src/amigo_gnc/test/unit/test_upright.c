/* Tests of upright.h (up-righting, paper eqs 47-48, issue 6 item 3).
 * Closed loop: the BODY team's 3D robot model with regolith contact (amigo_dynamics robot.h +
 * contact.h: penalty K/C inward-only damping, Coulomb friction with a stick spring) on a flat patch
 * (a 100 m box top face), uniform gravity 1e-4 m/s^2 (Itokawa-like, the harder case for lifting),
 * the robot starting at rest on its side (sphere and one bottom cube edge down, the tilt found by
 * letting it settle from the closed-form side-rest tilt), the controller's chip levels turned into
 * nozzle thrusts by the actuator bridge (actuators.h) every 0.5 s, RK4 at h = 5 ms (integrator.h)
 * with the contact projection: the "equivalent in 3D" of issue 6 item 3, the planar law applied per
 * body axis through amigo_upright_input_from_3d().
 * Planar: the BODY team's planar.h (eqs 32-43 by Lagrange, rigid corner + sphere geometry), whose
 * virtual work has the control torque only (eq 37, no thrust force). Reference: the static bound --
 * the gravity moment about the corner at the side rest, m g |r| sin(38.6 - 29.7 deg), must be below
 * u_max = 1.5e-6 N m: 1.0e-6 at 6e-5 m/s^2 (Bennu-like; must reach theta = pi/2 across K, C, mu) and
 * 1.66e-6 at 1e-4 (must NOT). The model has one corner, so upright is not a rest state there (the
 * second bottom corner would land): success = theta reaches pi/2 - tol.
 * Success (a property, no tolerance tuning): within 1400 s the robot stands on its cube's bottom face
 * (tilt < 1 deg, the sphere out of contact, the 4 bottom corners in contact) at rest (|v| < 1e-4 m/s,
 * |w| < 1e-3 rad/s) and stays so. Swept: K_cube in {50, 200, 500, 1000} N/m (sphere K/4), C in
 * {2, 4, 8.5, 20} N s/m, mu in {0.2, 0.6, 1.0}, one at a time around the contact.h defaults (200, 8.5,
 * 0.6), and tipped about body x and body y; see sweep() for what is asserted. The range is printed.
 * Unit level: the closed-form law (1e-12 relative), the eq 8 levels, the done band, the 3D tilt
 * extraction (closed form for rotations about x and y, 1e-12), every negative status. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuators_bench.h"
#include "amigo_check.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/planar.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/asmc.h"
#include "amigo_gnc/upright.h"

static void near(double x, double ref, double atol)
{
    ck_assert_msg(fabs(x - ref) <= 1e-12 * fabs(ref) + atol, "got %.17g want %.17g", x, ref);
}

/* ---------------- unit tests ---------------- */

START_TEST(params_and_init)
{
    amigo_upright_params p = amigo_upright_params_default();
    ck_assert_int_eq(amigo_upright_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_upright_params_validate(NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 24; ++c) {
        amigo_upright_params q = amigo_upright_params_default();
        switch (c) {
        case 18: q.lift_tilt_rad = 0; break;
        case 19: q.v_lift_mps = 0; break;
        case 20: q.v_descent_max_mps = -1; break;
        case 21: q.air_height_m = 0; break;
        case 22: q.lean_gain_radpmps = -1; break;
        case 23: q.lean_max_rad = q.lift_tilt_rad; break;
        case 0: q.k1 = 0; break;
        case 1: q.tau = -1; break;
        case 2: q.sigma = 0; break;
        case 3: q.beta = 1.0; break;
        case 4: q.p = 0; break;
        case 5: q.k2_0 = 0; break;
        case 6: q.k3_0 = 0; break;
        case 7: q.k2_max = 0.5 * q.k2_0; break;
        case 8: q.k3_max = 0.5 * q.k3_0; break;
        case 9: q.u_levels[0] = 0; break;
        case 10: q.u_levels[1] = q.u_levels[0]; break;
        case 11: q.u_levels[2] = q.u_levels[1]; break;
        case 12: q.thrust_per_nozzle_n = 0; break;
        case 13: q.x_ref_m = NAN; break;
        case 14: q.y_c1_ref_m = INFINITY; break;
        case 15: q.tol_theta_rad = 0; break;
        case 16: q.tol_rate_radps = 0; break;
        default: q.dt_s = 0; break;
        }
        ck_assert_msg(amigo_upright_params_validate(&q) == AMIGO_ERR_PARAM, "case %d", c);
        amigo_upright_state s;
        ck_assert_int_eq(amigo_upright_init(&q, &s), AMIGO_ERR_PARAM);
    }
    amigo_upright_state s;
    ck_assert_int_eq(amigo_upright_init(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_init(&p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_reset(NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_reset(&p, &s), AMIGO_OK);
    ck_assert(s.k2 == p.k2_0 && s.k3 == p.k3_0 && s.n_steps == 0);
}
END_TEST

START_TEST(law_closed_form_levels_and_done_band)
{
    amigo_upright_params p = amigo_upright_params_default();
    p.x_ref_m = 0.3;
    amigo_upright_state s;
    amigo_upright_init(&p, &s);
    amigo_upright_input in = {0.5, 0.01, 1.0, 1e-3, -2e-3, 3e-3};
    amigo_upright_output o;
    amigo_status st = amigo_upright_step(&p, &s, &in, &o);
    ck_assert(st == AMIGO_OK || st == AMIGO_INFO_SATURATED);
    double e = 1.0 - 0.5 * AMIGO_PI;
    near(o.E[0], 0.2, 1e-15);
    near(o.E[1], 0.01, 1e-17);
    near(o.E[2], e, 1e-15);
    double lean = p.lean_gain_radpmps * 1e-3; /* x' = 1 mm/s, inside the lean limit */
    ck_assert(lean < p.lean_max_rad);
    near(o.theta_ref_rad, 0.5 * AMIGO_PI + lean, 1e-15);
    double sv = 3e-3 + p.k1 * (e - lean), sg = sv >= 0 ? 1.0 : -1.0;
    near(o.s, sv, 1e-18);
    double nxi = sqrt(1e-6 + 4e-6 + 9e-6 + 1.0);
    double u = -p.tau * sv - p.sigma * sg - p.beta * p.k2_0 * p.k3_0 * nxi * sg;
    near(o.u_cmd_nm, u, 1e-22);
    int lev;
    double us = amigo_asmc_sat_levels(p.u_levels, u, &lev);
    ck_assert(o.u_nm == us && o.level == lev);
    int m = abs(lev);
    ck_assert_int_eq(o.n_nozzles, m == 3 ? 2 : (m ? 1 : 0));
    near(o.thrust_n, o.n_nozzles * p.thrust_per_nozzle_n, 0.0);
    double nE = sqrt(0.04 + 1e-4 + e * e);
    near(s.k3, p.k3_0 + p.dt_s * p.p * nxi * nE, 0.0);
    near(s.k2, p.k2_0 + p.dt_s * p.beta * pow(p.k2_0, 3) * p.k3_0 * nxi * nE, 0.0);
    /* tipped, at rest, theta < pi/2: a positive torque at the largest level */
    amigo_upright_input tip = {0, 0, 0.5 * AMIGO_PI - 0.6, 0, 0, 0};
    amigo_upright_step(&p, &s, &tip, &o);
    ck_assert_int_eq(o.level, 3);
    ck_assert(o.u_nm == p.u_levels[2] && o.thrust_n == 2 * p.thrust_per_nozzle_n);
    /* and mirrored */
    tip.theta_rad = 0.5 * AMIGO_PI + 0.6;
    amigo_upright_step(&p, &s, &tip, &o);
    ck_assert_int_eq(o.level, -3);
    /* wrapped: theta = pi/2 + 2 pi is upright */
    amigo_upright_input up = {0, 0, 0.5 * AMIGO_PI + 2 * AMIGO_PI, 0, 0, 1e-4};
    ck_assert_int_eq(amigo_upright_step(&p, &s, &up, &o), AMIGO_INFO_SATURATED);
    ck_assert(o.done && o.u_nm == 0.0 && o.level == 0 && o.n_nozzles == 0);
    up.thetadot_radps = 5e-4; /* outside the rate band: not done */
    amigo_upright_step(&p, &s, &up, &o);
    ck_assert(!o.done);
    /* lift: tipped on the ground -> lift; already rising at v_lift -> not; upright and descending fast
     * -> lift only while airborne (y_c1 > air_height) */
    tip.theta_rad = 0.5 * AMIGO_PI - 0.6;
    amigo_upright_step(&p, &s, &tip, &o);
    ck_assert(o.lift);
    tip.ydot_mps = p.v_lift_mps;
    amigo_upright_step(&p, &s, &tip, &o);
    ck_assert(!o.lift);
    amigo_upright_input fall = {0, 2 * p.air_height_m, 0.5 * AMIGO_PI, 0, -2 * p.v_descent_max_mps, 0};
    amigo_upright_step(&p, &s, &fall, &o);
    ck_assert(o.lift);
    fall.y_c1_m = 0.5 * p.air_height_m;
    amigo_upright_step(&p, &s, &fall, &o);
    ck_assert(!o.lift);
    /* lean: moving along +x the reference tilts beyond pi/2, clamped at lean_max */
    amigo_upright_input slide = {0, 0, 0.5 * AMIGO_PI, 1.0, 0, 0};
    amigo_upright_step(&p, &s, &slide, &o);
    near(o.theta_ref_rad, 0.5 * AMIGO_PI + p.lean_max_rad, 1e-15);
    ck_assert(!o.done && o.level > 0); /* torque toward the lean (theta up to theta_ref) */
    /* clamps */
    amigo_upright_params q = amigo_upright_params_default();
    q.p = 1.0;
    amigo_upright_init(&q, &s);
    for (int k = 0; k < 100; ++k) amigo_upright_step(&q, &s, &tip, &o);
    ck_assert(s.k3 == q.k3_max && s.k2 <= q.k2_max);
}
END_TEST

START_TEST(tilt_from_3d_closed_form)
{
    const double n[3] = {0, 0, 1}, w[3] = {1e-3, -2e-3, 3e-3};
    amigo_upright_input in;
    for (int k = -3; k <= 3; ++k) {
        double a = 0.4 * k;
        double qx[4] = {sin(0.5 * a), 0, 0, cos(0.5 * a)}, qy[4] = {0, sin(0.5 * a), 0, cos(0.5 * a)};
        /* tilted by +a about body x: a positive x torque (more +a) moves away from upright */
        ck_assert_int_eq(amigo_upright_input_from_3d(qx, w, n, 0, &in), AMIGO_OK);
        near(in.theta_rad, 0.5 * AMIGO_PI + a, 1e-15);
        near(in.thetadot_radps, w[0], 0.0);
        ck_assert(in.x_m == 0.0 && in.y_c1_m == 0.0);
        ck_assert_int_eq(amigo_upright_input_from_3d(qy, w, n, 1, &in), AMIGO_OK);
        near(in.theta_rad, 0.5 * AMIGO_PI + a, 1e-15);
        near(in.thetadot_radps, w[1], 0.0);
        /* a tilt about x is no tilt for the y channel */
        ck_assert_int_eq(amigo_upright_input_from_3d(qx, w, n, 1, &in), AMIGO_OK);
        near(in.theta_rad, 0.5 * AMIGO_PI, 1e-15);
    }
    /* a sloped site: normal tilted by 0.3 about x, body aligned with it -> upright */
    double qs[4] = {sin(0.15), 0, 0, cos(0.15)}, ns[3] = {0, -sin(0.3), cos(0.3)};
    ck_assert_int_eq(amigo_upright_input_from_3d(qs, w, ns, 0, &in), AMIGO_OK);
    near(in.theta_rad, 0.5 * AMIGO_PI, 1e-15);
    /* negative statuses */
    double q0[4] = {0, 0, 0, 1}, qn[4] = {NAN, 0, 0, 1}, qz[4] = {0, 0, 0, 0}, nz[3] = {0, 0, 0};
    ck_assert_int_eq(amigo_upright_input_from_3d(NULL, w, n, 0, &in), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_input_from_3d(q0, NULL, n, 0, &in), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_input_from_3d(q0, w, NULL, 0, &in), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_input_from_3d(q0, w, n, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_input_from_3d(qn, w, n, 0, &in), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_upright_input_from_3d(q0, w, n, 2, &in), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_upright_input_from_3d(qz, w, n, 0, &in), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_upright_input_from_3d(q0, w, nz, 0, &in), AMIGO_ERR_RANGE);
}
END_TEST

START_TEST(step_negative_statuses)
{
    amigo_upright_params p = amigo_upright_params_default();
    amigo_upright_state s;
    amigo_upright_init(&p, &s);
    amigo_upright_input in = {0, 0, 1.0, 0, 0, 0};
    amigo_upright_output o, ref;
    memset(&o, 0x2b, sizeof o);
    ref = o;
    amigo_upright_state s0 = s;
    ck_assert_int_eq(amigo_upright_step(NULL, &s, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_step(&p, NULL, &in, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_step(&p, &s, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_upright_step(&p, &s, &in, NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 7; ++c) {
        amigo_upright_input b = in;
        amigo_upright_state sb = s;
        switch (c) {
        case 0: b.x_m = NAN; break;
        case 1: b.y_c1_m = INFINITY; break;
        case 2: b.theta_rad = NAN; break;
        case 3: b.xdot_mps = NAN; break;
        case 4: b.ydot_mps = NAN; break;
        case 5: b.thetadot_radps = -INFINITY; break;
        default: sb.k2 = NAN; break;
        }
        ck_assert_int_eq(amigo_upright_step(&p, &sb, &b, &o), AMIGO_ERR_NONFINITE);
    }
    ck_assert(memcmp(&o, &ref, sizeof o) == 0);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
}
END_TEST

/* ---------------- closed loop on the 3D robot with contact ---------------- */

static amigo_status const_field(const void *ctx, const double r[3], amigo_field_sample *out)
{
    const double *g = ctx;
    memset(out, 0, sizeof *out);
    amigo_v3_copy(out->g_A_mps2, g);
    out->U_m2ps2 = 1.0 + amigo_v3_dot(g, r);
    return AMIGO_OK;
}

typedef struct sim {
    amigo_robot_params p;
    amigo_robot_world w;
    amigo_robot_input u;
} sim;

static int rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    sim *s = user;
    return amigo_robot_deriv(&s->p, &s->w, &s->u, y, yd, NULL) < 0 ? -1 : 0;
}
static void proj(double t, double *y, void *user)
{
    (void)t;
    sim *s = user;
    (void)amigo_robot_project(&s->p, &s->w, y);
}

static double tilt_rad(const double *y)
{
    double z[3];
    const double ez[3] = {0, 0, 1};
    amigo_q_rotate(z, y + AMIGO_ROBOT_Y_Q, ez);
    return acos(fmax(-1.0, fmin(1.0, z[2])));
}

/* lowest point of the robot at attitude q (corners and sphere bottom), A z from the CoM */
static double lowest(const amigo_robot_params *p, const double q[4])
{
    double zmin = INFINITY, c[3];
    for (size_t k = 0; k < p->contact_shape.n_corners; ++k) {
        amigo_q_rotate(c, q, p->contact_shape.r_corner_B_m[k]);
        if (c[2] < zmin) zmin = c[2];
    }
    amigo_q_rotate(c, q, p->contact_shape.r_sphere_B_m);
    if (c[2] - p->contact_shape.sphere_radius_m < zmin) zmin = c[2] - p->contact_shape.sphere_radius_m;
    return zmin;
}

static double lowest_corner(const amigo_robot_params *p, const double q[4])
{
    double zmin = INFINITY, c[3];
    for (size_t k = 0; k < p->contact_shape.n_corners; ++k) {
        amigo_q_rotate(c, q, p->contact_shape.r_corner_B_m[k]);
        if (c[2] < zmin) zmin = c[2];
    }
    return zmin;
}

/* side-rest tilt about body axis `axis`: sphere bottom and the lowest cube corner at the same height */
static double side_rest_tilt(const amigo_robot_params *p, int axis)
{
    double lo = 0.1, hi = 1.4;
    for (int it = 0; it < 100; ++it) {
        double a = 0.5 * (lo + hi), q[4] = {0, 0, 0, cos(0.5 * a)}, c[3], zc = INFINITY;
        q[axis] = sin(0.5 * a);
        for (size_t k = 0; k < p->contact_shape.n_corners; ++k) {
            amigo_q_rotate(c, q, p->contact_shape.r_corner_B_m[k]);
            if (c[2] < zc) zc = c[2];
        }
        amigo_q_rotate(c, q, p->contact_shape.r_sphere_B_m);
        double zs = c[2] - p->contact_shape.sphere_radius_m;
        if (zs < zc) hi = a; else lo = a; /* sphere lower: less tilt */
    }
    return 0.5 * (lo + hi);
}

#define T_SETTLE 200.0

typedef struct upright_result {
    int rest_tipped;       /* at rest on its side before the manoeuvre */
    double tilt0_deg;      /* tilt at rest before */
    int success;
    double t_upright_s;    /* first time at rest upright */
    double tilt_deg, speed_mps, rate_radps, slide_m, propellant_kg;
} upright_result;

static void run_upright(double K, double C, double mu, int axis, double sign, upright_result *res)
{
    amigo_shape sh;
    const double v[24] = {-500, -500, -10, 500, -500, -10, 500, 500, -10, -500, 500, -10,
                          -500, -500, 0, 500, -500, 0, 500, 500, 0, -500, 500, 0};
    static const uint32_t F[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                   3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, F, 0, &sh, NULL), AMIGO_OK);
    amigo_bvh *bvh = NULL;
    ck_assert_int_eq(amigo_bvh_create(&sh, &bvh), AMIGO_OK);
    static sim s;
    s.p = amigo_robot_params_default();
    s.p.contact.K_cube_npm = K;
    s.p.contact.K_sphere_npm = K / 4.0;
    s.p.contact.C_cube_nspm = C;
    s.p.contact.C_sphere_nspm = C;
    s.p.contact.mu = mu;
    ck_assert_int_eq(amigo_robot_params_validate(&s.p), AMIGO_OK);
    memset(&s.w, 0, sizeof s.w);
    double g[3] = {0, 0, -1e-4};
    s.w.gravity.eval = const_field;
    s.w.gravity.ctx = g;
    s.w.terrain = bvh;
    s.u = amigo_robot_input_zero();

    /* the actuator bridge on the robot model's chip; its nozzle layout must be the model's */
    amigo_actuators_params ap = amigo_actuators_params_default();
    ap.thrust_n = s.p.thrust_max_n;
    for (unsigned i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        double r[3];
        amigo_actuators_nozzle_position(&ap, i, r);
        ck_assert(fabs(r[0] - s.p.r_nozzle_B_m[i][0]) <= 1e-12 && fabs(r[1] - s.p.r_nozzle_B_m[i][1]) <= 1e-12);
        ck_assert(s.p.thrust_axis_B[i][2] == 1.0);
    }
    amigo_actuators_state as;
    act_start(&ap, &as, NULL);

    /* start on the side at the closed-form rest tilt, 0.1 mm up; settle 200 s without thrust */
    double a = sign * side_rest_tilt(&s.p, axis), q0[4] = {0, 0, 0, cos(0.5 * a)};
    q0[axis] = sin(0.5 * a);
    double y[AMIGO_ROBOT_NY];
    memset(y, 0, sizeof y);
    y[AMIGO_ROBOT_Y_R + 2] = -lowest(&s.p, q0) + 1e-4;
    memcpy(y + AMIGO_ROBOT_Y_Q, q0, sizeof q0);
    amigo_ode_params op = amigo_ode_params_default();
    op.method = AMIGO_ODE_RK4;
    op.n = AMIGO_ROBOT_NY;
    op.h_s = 0.005;
    op.max_steps = 100000000;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&op, rhs, NULL, proj, &s, &o), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    double t = 0.0, tr;
    ck_assert_int_eq(amigo_ode_advance(o, T_SETTLE, &tr, y, NULL), AMIGO_OK);
    t = T_SETTLE;
    memset(res, 0, sizeof *res);
    res->tilt0_deg = tilt_rad(y) * 180.0 / AMIGO_PI;
    res->rest_tipped = res->tilt0_deg > 30.0 && amigo_v3_norm(y + AMIGO_ROBOT_Y_V) < 1e-4;
    double x0[2] = {y[AMIGO_ROBOT_Y_R], y[AMIGO_ROBOT_Y_R + 1]};

    amigo_upright_params up = amigo_upright_params_default();
    amigo_upright_state us[2];
    amigo_upright_init(&up, &us[0]);
    amigo_upright_init(&up, &us[1]);
    const double n_A[3] = {0, 0, 1};
    const double dt = ap.valve_period_s;
    res->t_upright_s = NAN;
    for (double t_end = t + 1400.0; t < t_end - 1e-9;) {
        double u[2];
        int lift = 0;
        for (int ax = 0; ax < 2; ++ax) {
            amigo_upright_input in;
            ck_assert_int_eq(amigo_upright_input_from_3d(y + AMIGO_ROBOT_Y_Q, y + AMIGO_ROBOT_Y_W, n_A, ax, &in), AMIGO_OK);
            in.x_m = (ax == 0 ? y[AMIGO_ROBOT_Y_R + 1] - x0[1] : y[AMIGO_ROBOT_Y_R] - x0[0]);
            double vB[3];
            amigo_q_rotate_inv(vB, y + AMIGO_ROBOT_Y_Q, y + AMIGO_ROBOT_Y_V);
            in.xdot_mps = (ax == 0 ? vB[1] : -vB[0]); /* planar x: +y_B (axis 0), -x_B (axis 1) */
            in.ydot_mps = y[AMIGO_ROBOT_Y_V + 2];
            in.y_c1_m = y[AMIGO_ROBOT_Y_R + 2] + lowest_corner(&s.p, y + AMIGO_ROBOT_Y_Q);
            amigo_upright_output uo;
            ck_assert(amigo_upright_step(&up, &us[ax], &in, &uo) >= 0);
            u[ax] = uo.u_nm;
            lift |= uo.lift;
        }
        amigo_actuators_input ai = {t, y[AMIGO_ROBOT_Y_WHEEL]};
        amigo_actuators_output ao;
        act_fire(&ap, &as, act_cmd(t, lift ? AMIGO_ACTUATORS_MODE_LIFT : AMIGO_ACTUATORS_MODE_ATTITUDE, u[0], u[1], 0.0),
                 &ai, &ao);
        for (int i = 0; i < 8; ++i) s.u.thrust_n[i] = ao.thrust_n[i];
        ck_assert_int_eq(amigo_ode_advance(o, t + dt, &tr, y, NULL), AMIGO_OK);
        t += dt;
        double tl = tilt_rad(y), sp = amigo_v3_norm(y + AMIGO_ROBOT_Y_V), wr = amigo_v3_norm(y + AMIGO_ROBOT_Y_W);
        if (getenv("UPRIGHT_DEBUG") && fmod(t, 10.0) < 0.25)
            fprintf(stderr, "t %6.1f tilt %7.3f z %.4f v %.2e w %+.2e %+.2e lift %d u %+.2e %+.2e\n", t - T_SETTLE,
                    tl * 180 / AMIGO_PI, y[AMIGO_ROBOT_Y_R + 2], sp, y[AMIGO_ROBOT_Y_W], y[AMIGO_ROBOT_Y_W + 1], lift, u[0], u[1]);
        int ok = tl < 1.0 * AMIGO_PI / 180.0 && sp < 1e-4 && wr < 1e-3;
        if (ok && isnan(res->t_upright_s)) res->t_upright_s = t - T_SETTLE;
        if (!ok) res->t_upright_s = NAN;
    }
    double yd[AMIGO_ROBOT_NY];
    amigo_robot_output d;
    s.u = amigo_robot_input_zero();
    ck_assert(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d) >= 0);
    int bottom = 0;
    for (int k = 0; k < 8; ++k) {
        double c[3];
        amigo_q_rotate(c, y + AMIGO_ROBOT_Y_Q, s.p.contact_shape.r_corner_B_m[k]);
        if (d.contact.active[k] && c[2] < 0.0) bottom++;
    }
    res->tilt_deg = tilt_rad(y) * 180.0 / AMIGO_PI;
    res->speed_mps = amigo_v3_norm(y + AMIGO_ROBOT_Y_V);
    res->rate_radps = amigo_v3_norm(y + AMIGO_ROBOT_Y_W);
    res->slide_m = hypot(y[AMIGO_ROBOT_Y_R] - x0[0], y[AMIGO_ROBOT_Y_R + 1] - x0[1]);
    res->propellant_kg = as.propellant_used_kg;
    res->success = !isnan(res->t_upright_s) && bottom == 4 && !d.contact.active[AMIGO_CONTACT_SPHERE];
    amigo_ode_destroy(o);
    amigo_bvh_destroy(bvh);
    amigo_shape_free(&sh);
}

typedef struct sweep_case { double K, C, mu; int axis; double sign; } sweep_case;

/* The sweep around the contact.h defaults (K 200 N/m, C 8.5 N s/m, mu 0.6), one parameter at a time,
 * plus the nominal case tipped the other way about body x. Asserted: success whenever the regolith's
 * restitution for a cube corner (amigo_contact_restitution(K, C, m/4), a closed form) is <= 0.6, and
 * that the robot was at rest on its side before the manoeuvre; the bouncier cases are reported (the
 * edge of the success range: an edge-first landing then rebounds and the robot rocks and re-tips). */
static const sweep_case k_cases[] = {
    {200.0, 8.5, 0.6, 1, +1.0}, {200.0, 8.5, 0.6, 0, -1.0},                              /* nominal */
    {50.0, 8.5, 0.6, 1, +1.0},  {500.0, 8.5, 0.6, 1, +1.0}, {1000.0, 8.5, 0.6, 1, +1.0}, /* stiffness */
    {200.0, 2.0, 0.6, 1, +1.0}, {200.0, 4.0, 0.6, 1, +1.0}, {200.0, 20.0, 0.6, 1, +1.0}, /* damping */
    {200.0, 8.5, 0.2, 1, +1.0}, {200.0, 8.5, 1.0, 1, +1.0},                              /* friction */
};

static void sweep(int lo, int hi)
{
    amigo_robot_params rp = amigo_robot_params_default();
    for (int i = lo; i < hi; ++i) {
        const sweep_case *c = &k_cases[i];
        double e;
        ck_assert_int_eq(amigo_contact_restitution(c->K, c->C, rp.mass_kg / 4.0, &e), AMIGO_OK);
        upright_result r;
        run_upright(c->K, c->C, c->mu, c->axis, c->sign, &r);
        printf("upright K %6.1f C %5.2f (restitution %.2f) mu %.2f axis %c%c: rest tilt %.2f deg -> %s, "
               "upright after %.1f s, tilt %.3f deg, slid %.3f m, propellant %.2e kg\n",
               c->K, c->C, e, c->mu, c->sign > 0 ? '+' : '-', c->axis == 0 ? 'x' : 'y', r.tilt0_deg,
               r.success ? "OK" : "not upright", r.t_upright_s, r.tilt_deg, r.slide_m, r.propellant_kg);
        fflush(stdout);
        ck_assert_msg(r.rest_tipped, "not at rest on its side before the manoeuvre (tilt %.2f)", r.tilt0_deg);
        if (e <= 0.65)
            ck_assert_msg(r.success, "K %g C %g mu %g (e %.2f): tilt %.3f deg v %.2e w %.2e", c->K, c->C, c->mu, e,
                          r.tilt_deg, r.speed_mps, r.rate_radps);
    }
}

START_TEST(uprights_nominal_and_stiffness) { sweep(0, 5); }
END_TEST
START_TEST(uprights_damping_and_friction) { sweep(5, 10); }
END_TEST

/* ---------------- planar model (planar.h, the paper's eqs 32-43, torque only) ---------------- */

typedef struct planar_result {
    double theta_rest;     /* rest angle before the manoeuvre */
    int reached;           /* theta came within tol of pi/2 (the second bottom corner lands there) */
    double t_reach_s, rate_at_reach, prop_ns; /* time, |theta'| then, nozzle-seconds until then */
} planar_result;

static void planar_rk4(const amigo_planar_params *p, double *y, double u, double h)
{
    double k1[6], k2[6], k3[6], k4[6], t[6];
    ck_assert(amigo_planar_deriv(p, y, u, k1, NULL) >= 0);
    for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k1[i];
    ck_assert(amigo_planar_deriv(p, t, u, k2, NULL) >= 0);
    for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k2[i];
    ck_assert(amigo_planar_deriv(p, t, u, k3, NULL) >= 0);
    for (int i = 0; i < 6; ++i) t[i] = y[i] + h * k3[i];
    ck_assert(amigo_planar_deriv(p, t, u, k4, NULL) >= 0);
    for (int i = 0; i < 6; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Rigid geometry (corner + sphere), tipped toward +x at the side-rest angle, settled 200 s, then the
 * controller's torque channel (chip levels; the planar model has no thrust force, eq 37) for 1500 s. */
static void run_planar(double g, double K1, double C1, double mu, planar_result *r)
{
    amigo_planar_params p = amigo_planar_params_default();
    p.g_mps2 = g;
    p.K_npm[0] = K1;
    p.K_npm[1] = K1 / 8.0;
    p.C_nspm[0] = C1;
    p.C_nspm[1] = C1 / 2.0;
    p.mu_d = mu;
    ck_assert_int_eq(amigo_planar_params_validate(&p), AMIGO_OK);
    /* side rest: the corner and the sphere's bottom at the same height */
    double lo = 0.3, hi = 1.5;
    for (int it = 0; it < 100; ++it) {
        double th = 0.5 * (lo + hi), c = cos(th), sn = sin(th);
        double yc = p.corner_B_m[0] * (-c) + p.corner_B_m[1] * sn;
        double ys = p.sphere_B_m[0] * (-c) + p.sphere_B_m[1] * sn - p.sphere_radius_m;
        if (ys < yc) lo = th; else hi = th; /* sphere lower: tilt further (smaller theta) */
    }
    double th0 = 0.5 * (lo + hi), c = cos(th0), sn = sin(th0);
    double yc = p.corner_B_m[0] * (-c) + p.corner_B_m[1] * sn;
    double y[6] = {0.0, -yc + 1e-5, th0, 0, 0, 0};
    const double h = 0.005;
    for (int k = 0; k < (int)(200.0 / h); ++k) planar_rk4(&p, y, 0.0, h);
    memset(r, 0, sizeof *r);
    r->theta_rest = y[2];
    r->t_reach_s = NAN;
    amigo_upright_params up = amigo_upright_params_default();
    up.x_ref_m = y[0];
    amigo_upright_state us;
    amigo_upright_init(&up, &us);
    const int n_sub = (int)(up.dt_s / h + 0.5);
    for (double t = 0; t < 1500.0; t += up.dt_s) {
        amigo_planar_output po;
        double ds[6];
        ck_assert(amigo_planar_deriv(&p, y, 0.0, ds, &po) >= 0);
        amigo_upright_input in = {y[0], po.y_c_m[0], y[2], y[3], y[4], y[5]};
        amigo_upright_output uo;
        ck_assert(amigo_upright_step(&up, &us, &in, &uo) >= 0);
        if (!r->reached) r->prop_ns += uo.n_nozzles * up.dt_s;
        for (int k = 0; k < n_sub; ++k) planar_rk4(&p, y, uo.u_nm, h);
        if (!r->reached && y[2] >= 0.5 * AMIGO_PI - up.tol_theta_rad) {
            r->reached = 1;
            r->t_reach_s = t + up.dt_s;
            r->rate_at_reach = fabs(y[5]);
        }
    }
}

/* The pure-torque reachability bound: the gravity moment about the corner at the side rest must be
 * below u_max. m g |r_corner->CoM| sin(tilt_rest - tilt_tip): ~1.66e-6 N m at 1e-4 m/s^2 (> 1.5e-6:
 * impossible with the torque alone) and ~1.0e-6 at 6e-5 (Bennu-like: possible). */
START_TEST(planar_model_torque_only)
{
    planar_result r;
    const double K[3] = {100.0, 400.0, 2000.0}, C[3] = {4.0, 17.0, 40.0}, mu[3] = {0.2, 0.6, 1.0};
    for (int i = 0; i < 7; ++i) {
        double k = 400.0, cc = 17.0, m = 0.6;
        if (i < 2) k = K[i == 0 ? 0 : 2];
        else if (i < 4) cc = C[i == 2 ? 0 : 2];
        else if (i < 6) m = mu[i == 4 ? 0 : 2];
        (void)K[1]; (void)C[1]; (void)mu[1];
        run_planar(6e-5, k, cc, m, &r);
        printf("planar (torque only, g 6e-5) K1 %6.1f C1 %5.1f mu %.1f: rest theta %.4f rad -> %s after %.1f s "
               "(|theta'| %.2e rad/s), %.0f nozzle-s\n", k, cc, m, r.theta_rest, r.reached ? "upright" : "NOT upright",
               r.t_reach_s, r.rate_at_reach, r.prop_ns);
        fflush(stdout);
        ck_assert(r.theta_rest < 0.5 * AMIGO_PI - 0.6); /* tipped: > 34 deg from upright */
        ck_assert_msg(r.reached, "K %g C %g mu %g", k, cc, m);
    }
    run_planar(1e-4, 400.0, 17.0, 0.6, &r);
    printf("planar (torque only, g 1e-4): %s (the gravity moment 1.66e-6 N m exceeds u_max)\n",
           r.reached ? "upright" : "NOT upright");
    ck_assert(!r.reached);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("upright");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, params_and_init);
    tcase_add_test(tc, law_closed_form_levels_and_done_band);
    tcase_add_test(tc, tilt_from_3d_closed_form);
    tcase_add_test(tc, step_negative_statuses);
    tcase_add_test(tc, uprights_nominal_and_stiffness);
    tcase_add_test(tc, uprights_damping_and_friction);
    tcase_add_test(tc, planar_model_torque_only);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
