/* Unit tests of integrator.h (CVODE Adams/BDF and fixed-step RK4).
 *
 * References and tolerances:
 * - Kepler orbit (mu = 1, a = 1, e = 0.5, period 2 pi) against the closed form from Kepler's
 *   equation (solved by Newton to 1e-15). CVODE at rtol = atol = 1e-11: CVODE controls the local
 *   error only; on a Kepler orbit the along-track (phase) error grows secularly, and the two
 *   periapsis passages of an e = 0.5 orbit dominate it, so the global error is ~1e4 local
 *   tolerances (measured: Adams 8.6e-8, BDF 1.1e-7). Bound 1e-6 (absolute, O(1) values), plus
 *   tolerance proportionality: 100x tighter rtol must shrink the error by >= 10x (a method that
 *   ignores its tolerance fails). RK4 at h = T/4000: global error C h^4 (measured 5.8e-10); bound 1e-8.
 * - Convergence order of RK4: errors at T/800, T/1600, T/3200 after one period (measured ratios 16.75, 16.4); the ratio of
 *   successive errors approaches 2^4 = 16 as h -> 0, with a relative correction O(h) from the next
 *   term of the error expansion; at these steps the correction is under 5 %, so the band is
 *   [14, 18] (a 3rd-order or 5th-order method gives 8 or 32 and fails).
 * - Events: x'' = -x from x = 1: x crosses 0 at pi/2 (decreasing) and 3 pi/2 (increasing). Located
 *   times within 1e-9 (the state error of both methods at these settings is ~1e-10; the root time
 *   error equals the state error divided by |x'| = 1).
 * - Reset after a discontinuity of the right-hand side: y' = +1 then y' = -1 from the event time:
 *   piecewise linear, which every method integrates exactly up to rounding (1e-12).
 * - Projection: quaternion kinematics under constant rate; with the projection the norm stays 1 to
 *   1e-14 while RK4 alone drifts measurably (> 1e-10 at h = 0.5 s over 2000 s).
 * Every negative status of every public function is exercised.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/vec.h"

/* ---- problems ---- */

static int kepler_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    double r = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]), r3 = r * r * r;
    yd[0] = y[3];
    yd[1] = y[4];
    yd[2] = y[5];
    yd[3] = -y[0] / r3;
    yd[4] = -y[1] / r3;
    yd[5] = -y[2] / r3;
    return 0;
}

static const double KE = 0.5;

static void kepler_exact(double t, double y[6])
{
    double M = t, E = M;
    for (int i = 0; i < 50; ++i) {
        double dE = (E - KE * sin(E) - M) / (1.0 - KE * cos(E));
        E -= dE;
        if (fabs(dE) < 1e-16) break;
    }
    double s = sqrt(1.0 - KE * KE), den = 1.0 - KE * cos(E);
    y[0] = cos(E) - KE;
    y[1] = s * sin(E);
    y[2] = 0.0;
    y[3] = -sin(E) / den;
    y[4] = s * cos(E) / den;
    y[5] = 0.0;
}

static double kepler_err(amigo_ode_method m, double h, double rtol, double t_end)
{
    amigo_ode_params p = amigo_ode_params_default();
    p.method = m;
    p.n = 6;
    p.h_s = h;
    p.rtol = rtol;
    p.atol = rtol;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&p, kepler_rhs, NULL, NULL, NULL, &o), AMIGO_OK);
    double y0[6], y[6], ye[6], tr;
    kepler_exact(0.0, y0);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y0), AMIGO_OK);
    double err = 0.0;
    for (int k = 1; k <= 8; ++k) {
        double tk = t_end * k / 8.0;
        ck_assert_int_eq(amigo_ode_advance(o, tk, &tr, y, NULL), AMIGO_OK);
        ck_assert(tr == tk);
        kepler_exact(tk, ye);
        for (int i = 0; i < 6; ++i) err = fmax(err, fabs(y[i] - ye[i]));
    }
    amigo_ode_destroy(o);
    return err;
}

START_TEST(kepler_closed_form_all_methods)
{
    double T = 2.0 * AMIGO_PI;
    double ea = kepler_err(AMIGO_ODE_CVODE_ADAMS, 0.0, 1e-11, 2 * T);
    double eb = kepler_err(AMIGO_ODE_CVODE_BDF, 0.0, 1e-11, 2 * T);
    double er = kepler_err(AMIGO_ODE_RK4, T / 4000.0, 1e-9, 2 * T);
    ck_assert_msg(ea <= 1e-6, "Adams error %g", ea);
    ck_assert_msg(eb <= 1e-6, "BDF error %g", eb);
    ck_assert_msg(er <= 1e-8, "RK4 error %g", er);
    double ea9 = kepler_err(AMIGO_ODE_CVODE_ADAMS, 0.0, 1e-9, 2 * T);
    double eb9 = kepler_err(AMIGO_ODE_CVODE_BDF, 0.0, 1e-9, 2 * T);
    ck_assert_msg(ea9 >= 10.0 * ea, "Adams: rtol 1e-9 error %g vs 1e-11 error %g", ea9, ea);
    ck_assert_msg(eb9 >= 10.0 * eb, "BDF: rtol 1e-9 error %g vs 1e-11 error %g", eb9, eb);
}
END_TEST

START_TEST(rk4_fourth_order)
{
    double T = 2.0 * AMIGO_PI;
    double e1 = kepler_err(AMIGO_ODE_RK4, T / 800.0, 1e-9, T);
    double e2 = kepler_err(AMIGO_ODE_RK4, T / 1600.0, 1e-9, T);
    double e3 = kepler_err(AMIGO_ODE_RK4, T / 3200.0, 1e-9, T);
    double r1 = e1 / e2, r2 = e2 / e3;
    ck_assert_msg(r1 >= 14.0 && r1 <= 18.0, "ratio %g (errors %g %g)", r1, e1, e2);
    ck_assert_msg(r2 >= 14.0 && r2 <= 18.0, "ratio %g (errors %g %g)", r2, e2, e3);
}
END_TEST

/* ---- events ---- */

static int osc_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    yd[0] = y[1];
    yd[1] = -y[0];
    return 0;
}
static int osc_root(double t, const double *y, double *g, void *u)
{
    (void)u;
    g[0] = y[0];
    g[1] = t - 10.0; /* never reached in the test window */
    return 0;
}

static void check_events(amigo_ode_method m)
{
    amigo_ode_params p = amigo_ode_params_default();
    p.method = m;
    p.n = 2;
    p.n_roots = 2;
    p.rtol = 1e-12;
    p.atol = 1e-12;
    p.h_s = 0.01;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&p, osc_rhs, osc_root, NULL, NULL, &o), AMIGO_OK);
    double y0[2] = {1.0, 0.0}, y[2], tr;
    int roots[2] = {7, 7};
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y0), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_advance(o, 6.0, &tr, y, roots), AMIGO_INFO_EVENT);
    ck_assert_double_eq_tol(tr, 0.5 * AMIGO_PI, 1e-9);
    ck_assert_int_eq(roots[0], -1);
    ck_assert_int_eq(roots[1], 0);
    ck_assert_double_eq_tol(y[0], 0.0, 1e-9);
    ck_assert_double_eq_tol(y[1], -1.0, 1e-9);
    ck_assert_int_eq(amigo_ode_advance(o, 6.0, &tr, y, roots), AMIGO_INFO_EVENT);
    ck_assert_double_eq_tol(tr, 1.5 * AMIGO_PI, 1e-9);
    ck_assert_int_eq(roots[0], 1);
    ck_assert_int_eq(amigo_ode_advance(o, 6.0, &tr, y, roots), AMIGO_OK);
    ck_assert(tr == 6.0);
    ck_assert_int_eq(roots[0], 0);
    ck_assert_double_eq_tol(y[0], cos(6.0), 1e-9);
    amigo_ode_stats s;
    ck_assert_int_eq(amigo_ode_get_stats(o, &s), AMIGO_OK);
    ck_assert(s.n_steps > 0 && s.n_rhs >= s.n_steps && s.n_root_evals > 0);
    ck_assert(s.t_s == 6.0);
    amigo_ode_destroy(o);
}

START_TEST(events_cvode_adams) { check_events(AMIGO_ODE_CVODE_ADAMS); }
END_TEST
START_TEST(events_cvode_bdf) { check_events(AMIGO_ODE_CVODE_BDF); }
END_TEST
START_TEST(events_rk4) { check_events(AMIGO_ODE_RK4); }
END_TEST

/* an event function with cancellation: CVODE sees it exactly 0 at the root and just after */
static int cancel_root(double t, const double *y, double *g, void *u)
{
    (void)t;
    (void)u;
    g[0] = (1e4 + y[0]) - 1e4;
    return 0;
}

START_TEST(event_with_cancellation_continues)
{
    for (int m = 0; m < 3; ++m) {
        amigo_ode_params p = amigo_ode_params_default();
        p.method = (amigo_ode_method)m;
        p.n = 2;
        p.n_roots = 1;
        p.rtol = 1e-12;
        p.atol = 1e-12;
        p.h_s = 0.01;
        amigo_ode *o = NULL;
        ck_assert_int_eq(amigo_ode_create(&p, osc_rhs, cancel_root, NULL, NULL, &o), AMIGO_OK);
        double y0[2] = {1.0, 0.0}, y[2], tr;
        int roots[1], n_ev = 0;
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, y0), AMIGO_OK);
        amigo_status st;
        while ((st = amigo_ode_advance(o, 6.0, &tr, y, roots)) == AMIGO_INFO_EVENT) {
            ck_assert_double_eq_tol(tr, (n_ev + 0.5) * AMIGO_PI, 1e-9);
            ++n_ev;
            ck_assert_int_le(n_ev, 2);
        }
        ck_assert_int_eq(st, AMIGO_OK);
        ck_assert_int_eq(n_ev, 2);
        ck_assert(tr == 6.0);
        ck_assert_double_eq_tol(y[0], cos(6.0), 1e-9);
        amigo_ode_destroy(o);
    }
}
END_TEST

/* ---- reset after a discontinuity ---- */

typedef struct { double slope; double t_switch; } pw_ctx;
static int pw_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)y;
    yd[0] = ((pw_ctx *)u)->slope;
    return 0;
}
static int pw_root(double t, const double *y, double *g, void *u)
{
    (void)y;
    g[0] = t - ((pw_ctx *)u)->t_switch;
    return 0;
}

static void check_reset(amigo_ode_method m)
{
    pw_ctx c = {1.0, 2.5};
    amigo_ode_params p = amigo_ode_params_default();
    p.method = m;
    p.n = 1;
    p.n_roots = 1;
    p.h_s = 0.3;
    p.rtol = 1e-10;
    p.atol = 1e-12;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&p, pw_rhs, pw_root, NULL, &c, &o), AMIGO_OK);
    double y0 = 0.0, y, tr;
    int roots[1];
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, &y0), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_advance(o, 10.0, &tr, &y, roots), AMIGO_INFO_EVENT);
    ck_assert_double_eq_tol(tr, 2.5, 1e-12);
    ck_assert_double_eq_tol(y, tr, 1e-12);
    ck_assert_int_eq(roots[0], 1);
    /* the discontinuity: new slope, restart (CVodeReInit) from the event state */
    c.slope = -1.0;
    c.t_switch = 100.0;
    ck_assert_int_eq(amigo_ode_reset(o, tr, &y), AMIGO_OK);
    double ts = tr, ys = y;
    ck_assert_int_eq(amigo_ode_advance(o, 10.0, &tr, &y, roots), AMIGO_OK);
    ck_assert(tr == 10.0);
    ck_assert_double_eq_tol(y, ys - (10.0 - ts), 1e-10);
    /* a reset also allows the opposite direction */
    ck_assert_int_eq(amigo_ode_reset(o, 10.0, &y), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_advance(o, 5.0, &tr, &y, roots), AMIGO_OK);
    ck_assert_double_eq_tol(y, ys - (10.0 - ts) + 5.0, 1e-10);
    amigo_ode_destroy(o);
}

START_TEST(reset_after_discontinuity)
{
    check_reset(AMIGO_ODE_RK4);
    check_reset(AMIGO_ODE_CVODE_ADAMS);
    check_reset(AMIGO_ODE_CVODE_BDF);
}
END_TEST

/* ---- projection ---- */

static int quat_rhs(double t, const double *y, double *yd, void *u)
{
    (void)t;
    (void)u;
    const double w[3] = {0.03, -0.02, 0.05};
    amigo_q_deriv(yd, y, w);
    return 0;
}
static void quat_proj(double t, double *y, void *u)
{
    (void)t;
    (void)u;
    amigo_q_normalize(y);
}

static double quat_norm_err(amigo_ode_project_fn proj)
{
    amigo_ode_params p = amigo_ode_params_default();
    p.method = AMIGO_ODE_RK4;
    p.n = 4;
    p.h_s = 0.5;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&p, quat_rhs, NULL, proj, NULL, &o), AMIGO_OK);
    double q0[4] = {0.2, -0.2, 0.3, 0.911}, q[4], tr;
    amigo_q_normalize(q0);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, q0), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_advance(o, 2000.0, &tr, q, NULL), AMIGO_OK);
    amigo_ode_destroy(o);
    return fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0);
}

START_TEST(projection_keeps_quaternion_unit)
{
    double with = quat_norm_err(quat_proj), without = quat_norm_err(NULL);
    ck_assert_msg(with <= 1e-14, "projected norm error %g", with);
    ck_assert_msg(without > 1e-10, "unprojected drift %g (the test needs a visible drift)", without);
}
END_TEST

/* ---- negative statuses ---- */

static int fail_rhs(double t, const double *y, double *yd, void *u)
{
    (void)y;
    (void)u;
    yd[0] = 1.0;
    return t > 1.0 ? -1 : 0;
}
static int fail_root(double t, const double *y, double *g, void *u)
{
    (void)y;
    (void)u;
    g[0] = 1.0;
    return t > 1.0 ? -1 : 0;
}
static int nan_rhs(double t, const double *y, double *yd, void *u)
{
    (void)y;
    (void)u;
    yd[0] = t > 1.0 ? NAN : 1.0;
    return 0;
}

START_TEST(params_validate_negatives)
{
    ck_assert_int_eq(amigo_ode_params_validate(NULL), AMIGO_ERR_NULL);
    amigo_ode_params d = amigo_ode_params_default(), p;
    ck_assert_int_eq(amigo_ode_params_validate(&d), AMIGO_ERR_PARAM); /* n = 0 by default */
    d.n = 3;
    ck_assert_int_eq(amigo_ode_params_validate(&d), AMIGO_OK);
    p = d; p.method = (amigo_ode_method)7;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.rtol = 0.0;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.rtol = NAN;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.rtol = 1.0;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.atol = -1e-9;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.atol = INFINITY;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.h_s = -1.0;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.h_s = NAN;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.method = AMIGO_ODE_RK4; p.h_s = 0.0;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
    p = d; p.max_steps = 0;
    ck_assert_int_eq(amigo_ode_params_validate(&p), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(create_reset_advance_negatives)
{
    amigo_ode_params p = amigo_ode_params_default();
    p.n = 1;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(NULL, fail_rhs, NULL, NULL, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_ode_create(&p, NULL, NULL, NULL, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_ode_create(&p, fail_rhs, NULL, NULL, NULL, NULL), AMIGO_ERR_NULL);
    amigo_ode_params q = p;
    q.n_roots = 1;
    ck_assert_int_eq(amigo_ode_create(&q, fail_rhs, NULL, NULL, NULL, &o), AMIGO_ERR_NULL);
    q = p;
    q.rtol = -1.0;
    ck_assert_int_eq(amigo_ode_create(&q, fail_rhs, NULL, NULL, NULL, &o), AMIGO_ERR_PARAM);
    ck_assert(o == NULL);
    amigo_ode_destroy(NULL);
    ck_assert_str_eq(amigo_ode_last_error(NULL), "");

    for (int m = 0; m < 3; ++m) {
        p.method = (amigo_ode_method)m;
        p.h_s = 0.1;
        ck_assert_int_eq(amigo_ode_create(&p, fail_rhs, NULL, NULL, NULL, &o), AMIGO_OK);
        double y = 0.0, yo = 42.0, tr = 42.0, bad = NAN;
        amigo_ode_stats s;
        ck_assert_int_eq(amigo_ode_get_stats(o, &s), AMIGO_ERR_STATE);
        ck_assert_int_eq(amigo_ode_get_stats(NULL, &s), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_get_stats(o, NULL), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_advance(o, 0.5, &tr, &yo, NULL), AMIGO_ERR_STATE);
        ck_assert_int_eq(amigo_ode_reset(NULL, 0.0, &y), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, NULL), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_reset(o, NAN, &y), AMIGO_ERR_NONFINITE);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, &bad), AMIGO_ERR_NONFINITE);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, &y), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_advance(NULL, 0.5, &tr, &yo, NULL), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_advance(o, 0.5, NULL, &yo, NULL), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_advance(o, 0.5, &tr, NULL, NULL), AMIGO_ERR_NULL);
        ck_assert_int_eq(amigo_ode_advance(o, NAN, &tr, &yo, NULL), AMIGO_ERR_NONFINITE);
        ck_assert(yo == 42.0 && tr == 42.0);
        ck_assert_int_eq(amigo_ode_advance(o, 0.0, &tr, &yo, NULL), AMIGO_OK); /* no motion */
        ck_assert(tr == 0.0 && yo == 0.0);
        ck_assert_int_eq(amigo_ode_advance(o, 0.5, &tr, &yo, NULL), AMIGO_OK);
        ck_assert_double_eq_tol(yo, 0.5, 1e-9);
        /* direction change without reset */
        ck_assert_int_eq(amigo_ode_advance(o, 0.2, &tr, &yo, NULL), AMIGO_ERR_STATE);
        /* the rhs fails after t = 1 */
        yo = 42.0;
        ck_assert_int_eq(amigo_ode_advance(o, 3.0, &tr, &yo, NULL), AMIGO_ERR_INTEGRATOR);
        ck_assert(yo == 42.0);
        if (m != 0) ck_assert(strlen(amigo_ode_last_error(o)) > 0);
        amigo_ode_destroy(o);

        /* non-finite derivative */
        ck_assert_int_eq(amigo_ode_create(&p, nan_rhs, NULL, NULL, NULL, &o), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, &y), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_advance(o, 3.0, &tr, &yo, NULL), AMIGO_ERR_INTEGRATOR);
        amigo_ode_destroy(o);

        /* failing root function */
        q = p;
        q.n_roots = 1;
        ck_assert_int_eq(amigo_ode_create(&q, pw_rhs, fail_root, NULL, &(pw_ctx){1.0, 0.0}, &o), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, &y), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_advance(o, 3.0, &tr, &yo, NULL), AMIGO_ERR_INTEGRATOR);
        /* RK4 evaluates the event functions at reset (CVODE does so on its first step) */
        if (m == 0) ck_assert_int_eq(amigo_ode_reset(o, 2.0, &y), AMIGO_ERR_INTEGRATOR);
        amigo_ode_destroy(o);

        /* too many steps */
        q = p;
        q.max_steps = 5;
        q.h_s = m == 0 ? 0.1 : 0.01;
        ck_assert_int_eq(amigo_ode_create(&q, pw_rhs, NULL, NULL, &(pw_ctx){1.0, 0.0}, &o), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, &y), AMIGO_OK);
        yo = 42.0;
        ck_assert_int_eq(amigo_ode_advance(o, 100.0, &tr, &yo, NULL), AMIGO_ERR_CAPACITY);
        ck_assert(yo == 42.0);
        amigo_ode_destroy(o);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("integrator");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, kepler_closed_form_all_methods);
    tcase_add_test(tc, rk4_fourth_order);
    tcase_add_test(tc, events_cvode_adams);
    tcase_add_test(tc, events_cvode_bdf);
    tcase_add_test(tc, events_rk4);
    tcase_add_test(tc, event_with_cancellation_continues);
    tcase_add_test(tc, reset_after_discontinuity);
    tcase_add_test(tc, projection_keeps_quaternion_unit);
    tcase_add_test(tc, params_validate_negatives);
    tcase_add_test(tc, create_reset_advance_negatives);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
