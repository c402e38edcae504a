/* Unit tests of rigidbody.h (gyrostat: rigid body + reaction wheel, paper eqs 3-6 extended).
 * Integration: integrator.h fixed-step RK4 with quaternion renormalisation.
 * References and tolerances:
 * - torque-free asymmetric body: kinetic energy and inertial angular momentum conserved (properties);
 *   RK4 at h = 0.01 s with |omega| h ~ 1e-3: error ~1e-13, tolerance 1e-10 relative.
 * - torque-free axisymmetric body (with and without a spinning wheel): body-frame precession of the
 *   transverse rate at lambda = ((I3 - I) w3 + J_w Omega) / I, closed form; tolerance 1e-9 rad/s-relative.
 * - RK4 convergence: halving the step divides the precession error by 16 (ratio in [12, 20]).
 * - wheel spin-up from rest (motor torque tau, no external torque): closed forms
 *   w3 = -tau t / (I3 - J_w), Omega = tau I3 t / (J_w (I3 - J_w)); h_z = 0; tolerance 1e-12 relative
 *   (the solution is linear in t: RK4 is exact up to rounding). Spin-up while tumbling: inertial
 *   momentum conserved to 1e-10 of the momentum exchanged between wheel and body.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/rigidbody.h"
#include "amigo_dynamics/vec.h"

typedef struct ctx {
    amigo_gyrostat_params p;
    double tau;
} ctx;

/* y = q_NB[4], omega_BN_B[3], Omega */
static int rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    const ctx *c = user;
    const double L[3] = {0.0, 0.0, 0.0};
    return amigo_gyrostat_deriv(&c->p, y, y + 4, y[7], c->tau, L, yd, yd + 4, yd + 7) == AMIGO_OK ? 0 : -1;
}
static void proj(double t, double *y, void *user)
{
    (void)t;
    (void)user;
    amigo_q_normalize(y);
}

static void integrate(ctx *c, double *y, double h, double t_end)
{
    amigo_ode_params op = amigo_ode_params_default();
    op.method = AMIGO_ODE_RK4;
    op.n = 8;
    op.h_s = h;
    op.max_steps = 100000000;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&op, rhs, NULL, proj, c, &o), AMIGO_OK);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    double tr;
    ck_assert_int_eq(amigo_ode_advance(o, t_end, &tr, y, NULL), AMIGO_OK);
    ck_assert(fabs(tr - t_end) < 1e-9);
    amigo_ode_destroy(o);
}

static void h_inertial(const amigo_gyrostat_params *p, const double *y, double h_N[3])
{
    double h_B[3];
    ck_assert_int_eq(amigo_gyrostat_momentum(p, y + 4, y[7], h_B), AMIGO_OK);
    amigo_q_rotate(h_N, y, h_B);
}

START_TEST(torque_free_conserves_energy_and_momentum)
{
    ctx c;
    c.p = amigo_gyrostat_params_default();
    const double J[9] = {0.037, 0.001, -0.0005, 0.001, 0.030, 0.0008, -0.0005, 0.0008, 0.011};
    memcpy(c.p.J_B_kgm2, J, sizeof J);
    ck_assert_int_eq(amigo_gyrostat_params_validate(&c.p), AMIGO_OK);
    c.tau = 0.0;
    const double Om[2] = {0.0, 300.0}; /* without and with a spinning wheel */
    for (int w = 0; w < 2; ++w) {
        double y[8] = {0.2, -0.2, 0.3, 0.911, 0.075, 0.01, 0.001, Om[w]};
        amigo_q_normalize(y);
        double h0[3], h1[3];
        h_inertial(&c.p, y, h0);
        double E0 = amigo_gyrostat_energy(&c.p, y + 4, y[7]);
        double w0[3] = {y[4], y[5], y[6]};
        integrate(&c, y, 0.01, 500.0);
        h_inertial(&c.p, y, h1);
        double E1 = amigo_gyrostat_energy(&c.p, y + 4, y[7]);
        double hn = amigo_v3_norm(h0);
        for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(h1[k] - h0[k]) <= 1e-10 * hn, "w=%d k=%d %.3e", w, k, h1[k] - h0[k]);
        ck_assert_msg(fabs(E1 - E0) <= 1e-10 * E0, "w=%d dE %.3e", w, E1 - E0);
        /* the body did tumble: not a trivial pass */
        double dw[3];
        amigo_v3_sub(dw, y + 4, w0);
        ck_assert(amigo_v3_norm(dw) > 1e-3);
        /* without motor torque the wheel's absolute axial rate a.(omega) + Omega is constant */
    }
}
END_TEST

static double precession_error(double h, double Omega, double T)
{
    ctx c;
    c.p = amigo_gyrostat_params_default();
    const double I = 0.0374, I3 = 0.0109;
    const double J[9] = {I, 0, 0, 0, I, 0, 0, 0, I3};
    memcpy(c.p.J_B_kgm2, J, sizeof J);
    c.tau = 0.0;
    const double wp = 0.05, w3 = 0.2;
    double y[8] = {0, 0, 0, 1, wp, 0.0, w3, Omega};
    integrate(&c, y, h, T);
    double lambda = ((I3 - I) * w3 + c.p.J_wheel_kgm2 * Omega) / I;
    double ref[3] = {wp * cos(lambda * T), wp * sin(lambda * T), w3};
    double err = 0.0;
    for (int k = 0; k < 3; ++k) err = fmax(err, fabs(y[4 + k] - ref[k]));
    ck_assert(fabs(y[7] - Omega) <= 1e-12 * (1.0 + fabs(Omega)));
    return err;
}

START_TEST(axisymmetric_precession_closed_form)
{
    const double Om[3] = {0.0, 200.0, -400.0};
    for (int i = 0; i < 3; ++i) {
        double e = precession_error(0.01, Om[i], 300.0);
        ck_assert_msg(e <= 1e-9 * 0.2, "Omega=%g err %.3e", Om[i], e);
    }
    /* 4th order: error ratio ~16 when the step halves (steps large enough to stay above rounding) */
    double e1 = precession_error(0.8, 200.0, 400.0), e2 = precession_error(0.4, 200.0, 400.0);
    double ratio = e1 / e2;
    ck_assert_msg(ratio > 12.0 && ratio < 20.0, "ratio %.3f (e1 %.3e e2 %.3e)", ratio, e1, e2);
}
END_TEST

START_TEST(wheel_spinup_closed_form)
{
    ctx c;
    c.p = amigo_gyrostat_params_default();
    const double I = 0.0374, I3 = 0.0109;
    const double J[9] = {I, 0, 0, 0, I, 0, 0, 0, I3};
    memcpy(c.p.J_B_kgm2, J, sizeof J);
    c.tau = 1e-4;
    double y[8] = {0, 0, 0, 1, 0, 0, 0, 0};
    const double T = 20.0;
    integrate(&c, y, 0.01, T);
    const double Jw = c.p.J_wheel_kgm2;
    double w3 = -c.tau * T / (I3 - Jw), Om = c.tau * I3 * T / (Jw * (I3 - Jw));
    ck_assert_msg(fabs(y[6] - w3) <= 1e-12 * fabs(w3), "w3 %.15g ref %.15g", y[6], w3);
    ck_assert_msg(fabs(y[7] - Om) <= 1e-12 * fabs(Om), "Om %.15g ref %.15g", y[7], Om);
    double hB[3];
    ck_assert_int_eq(amigo_gyrostat_momentum(&c.p, y + 4, y[7], hB), AMIGO_OK);
    ck_assert(fabs(hB[2]) <= 1e-12 * Jw * fabs(Om));
    /* the body turned about z by w3 T^2 / 2 (q = [0 0 sin(phi/2) cos(phi/2)]) */
    double phi = 0.5 * w3 * T;
    ck_assert(fabs(y[2] - sin(0.5 * phi)) < 1e-10 && fabs(y[3] - cos(0.5 * phi)) < 1e-10);
    /* spin-up while tumbling: inertial momentum conserved */
    const double J2[9] = {0.037, 0.001, 0, 0.001, 0.030, 0, 0, 0, 0.011};
    memcpy(c.p.J_B_kgm2, J2, sizeof J2);
    double y2[8] = {0.1, 0.2, -0.1, 0.97, 0.02, -0.03, 0.05, 50.0};
    amigo_q_normalize(y2);
    double h0[3], h1[3];
    h_inertial(&c.p, y2, h0);
    integrate(&c, y2, 0.01, 100.0);
    h_inertial(&c.p, y2, h1);
    /* the scale is the momentum exchanged between wheel and body (J_w Omega ~ 0.02 N m s at the end),
     * ten times the net |h| here */
    double hn = fmax(amigo_v3_norm(h0), Jw * fabs(y2[7]));
    for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(h1[k] - h0[k]) <= 1e-10 * hn, "k=%d dh %.3e hn %.3e w %.3g %.3g %.3g", k, h1[k] - h0[k], hn, y2[4], y2[5], y2[6]);
    ck_assert(y2[7] > 50.0 + 0.5 * c.tau * 100.0 / Jw); /* it did spin up */
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_gyrostat_params p = amigo_gyrostat_params_default();
    ck_assert_int_eq(amigo_gyrostat_params_validate(NULL), AMIGO_ERR_NULL);
    /* the default leaves J to the caller: zero inertia is invalid */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&p), AMIGO_ERR_PARAM);
    const double J[9] = {0.037, 0, 0, 0, 0.037, 0, 0, 0, 0.011};
    memcpy(p.J_B_kgm2, J, sizeof J);
    ck_assert_int_eq(amigo_gyrostat_params_validate(&p), AMIGO_OK);
    amigo_gyrostat_params b = p;
    b.J_B_kgm2[1] = 0.001; /* not symmetric */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.J_B_kgm2[4] = -0.037; /* not positive definite */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.J_B_kgm2[1] = b.J_B_kgm2[3] = 0.05; /* symmetric, indefinite */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.J_B_kgm2[8] = NAN;
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.J_wheel_kgm2 = 0.0;
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b.J_wheel_kgm2 = INFINITY;
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.J_wheel_kgm2 = 0.02; /* more than I3: J - J_w a a^T not positive definite */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b = p;
    b.wheel_axis_B[2] = 0.9; /* not unit */
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);
    b.wheel_axis_B[2] = NAN;
    ck_assert_int_eq(amigo_gyrostat_params_validate(&b), AMIGO_ERR_PARAM);

    double q[4] = {0, 0, 0, 1}, w[3] = {0.1, 0, 0}, L[3] = {0, 0, 0}, dq[4], dw[3] = {7, 7, 7}, dW = 7;
    ck_assert_int_eq(amigo_gyrostat_deriv(NULL, q, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, NULL, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, NULL, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, NULL, dq, dw, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, NULL, dw, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, NULL, &dW), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, dw, NULL), AMIGO_ERR_NULL);
    q[1] = NAN;
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NONFINITE);
    q[1] = 0;
    w[2] = INFINITY;
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NONFINITE);
    w[2] = 0;
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, NAN, 0, L, dq, dw, &dW), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, NAN, L, dq, dw, &dW), AMIGO_ERR_NONFINITE);
    L[0] = NAN;
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_NONFINITE);
    L[0] = 0;
    ck_assert(dw[0] == 7 && dW == 7); /* untouched */
    /* a singular J - J_w a a^T reaching deriv without validation */
    b = p;
    b.J_wheel_kgm2 = 0.011;
    ck_assert_int_eq(amigo_gyrostat_deriv(&b, q, w, 0, 0, L, dq, dw, &dW), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_gyrostat_deriv(&p, q, w, 0, 0, L, dq, dw, &dW), AMIGO_OK);
    double h[3];
    ck_assert_int_eq(amigo_gyrostat_momentum(NULL, w, 0, h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_momentum(&p, NULL, 0, h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_gyrostat_momentum(&p, w, 0, NULL), AMIGO_ERR_NULL);
    /* energy: 1/2 w.Jw + wheel term, closed form */
    ck_assert_double_eq_tol(amigo_gyrostat_energy(&p, w, 10.0), 0.5 * 0.037 * 0.01 + 0.5 * p.J_wheel_kgm2 * 100.0, 1e-17);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("rigidbody");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, torque_free_conserves_energy_and_momentum);
    tcase_add_test(tc, axisymmetric_precession_closed_form);
    tcase_add_test(tc, wheel_spinup_closed_form);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
