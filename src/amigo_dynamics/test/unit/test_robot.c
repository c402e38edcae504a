/* Unit tests of robot.h (full robot dynamics in the rotating frame with contact).
 * Integration: integrator.h fixed-step RK4 with amigo_robot_project after each step.
 * References and tolerances:
 * - wheel spin-up (motor torque, no external torque, spinning asteroid frame): the INERTIAL angular
 *   momentum is conserved (property); RK4 at h = 0.01 s on rates ~0.1 rad/s: error ~1e-12 relative,
 *   tolerance 1e-9 relative. Torque-free: rotational energy too (1e-9).
 * - ballistic flight about a point mass in the rotating frame: Jacobi integral (property), 1e-9 relative.
 * - gravity-gradient torque: closed form 3 mu / r^3 r_hat x J r_hat (point mass), 1e-12 relative.
 * - thrust force/torque: r x F of the nozzle geometry, exact (1e-15).
 * - cube landing flat (4 corners, each carrying m/4): rebound/impact speed = the closed-form restitution
 *   of contact.h for (K_cube, C_cube, m/4): 2e-3 relative (first-touch damping jump at h = 1e-4 s).
 * - rest below the friction angle: 100 s on a 20 deg slope, mu = 0.5: CoM displacement < 1 mm (the
 *   requirement; a regularised-Coulomb model with v_eps = 1e-4 m/s would creep ~7 mm).
 * - sliding above it (30 deg, mu = 0.5): acceleration g (sin a - mu cos a), 1 % relative (the normal
 *   force settles to its static value; the residual oscillation averages out over the 80 s window).
 * - tip-over: landing with a 60 deg tilt ends on its side (tilt > 60 deg, sphere in contact); 10 deg
 *   rights itself (tilt < 0.5 deg, 4 corners down), both at rest (|v| < 1e-5 m/s). The static tipping
 *   angle is atan(0.05 / 0.0876) = 29.7 deg; the side-resting tilt (sphere and one cube edge down) is the
 *   closed form 38.62 deg of side_rest_tilt_deg(), matched to 0.01 deg (the micrometre sinkage moves it
 *   by ~1e-5 deg).
 * - rest on Itokawa (itokawa_1622 mesh, polyhedral gravity at the body's GM, spin 12.132 h about +z
 *   through the CoM): a robot set down upright on a face whose slope to the local effective gravity
 *   (gravity + centrifugal) is 10-25 deg (the largest such face; friction angle 31 deg) stays there for 100 s: CoM displacement relative to A
 *   < 1 mm, attitude relative to the surface frame < 0.01 deg, speed < 1e-6 m/s. Exercises eq 1's
 *   rotating frame with the inertial body rates (a robot at rest in A spins at omega_AN in N).
 * - the cube landing integrated by CVODE BDF and Adams (rtol 1e-10, max step 1 ms) gives the same
 *   restitution (2e-3, the exit sampled every 0.1 ms); the RK4 tip-over run twice is bit-identical.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/rigidbody.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"
#include "robot_sim.h"

/* ---- fields ---- */
static amigo_status pm_field(const void *ctx, const double r[3], amigo_field_sample *out)
{
    double mu = *(const double *)ctx, rn = amigo_v3_norm(r), r3 = rn * rn * rn, r5 = r3 * rn * rn;
    memset(out, 0, sizeof *out);
    out->U_m2ps2 = mu / rn;
    amigo_v3_scale(out->g_A_mps2, -mu / r3, r);
    double H[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) H[3 * i + j] = mu * (3.0 * r[i] * r[j] - (i == j ? rn * rn : 0.0)) / r5;
    out->H_A_ps2[0] = H[0]; out->H_A_ps2[1] = H[1]; out->H_A_ps2[2] = H[2];
    out->H_A_ps2[3] = H[4]; out->H_A_ps2[4] = H[5]; out->H_A_ps2[5] = H[8];
    return AMIGO_OK;
}

typedef robot_sim sim;

static amigo_ode *make_ode(sim *s, double h)
{
    amigo_ode_params op = amigo_ode_params_default();
    op.method = AMIGO_ODE_RK4;
    op.n = AMIGO_ROBOT_NY;
    op.h_s = h;
    op.max_steps = 100000000;
    amigo_ode *o = NULL;
    ck_assert_int_eq(amigo_ode_create(&op, robot_sim_rhs, NULL, robot_sim_project, s, &o), AMIGO_OK);
    return o;
}

static void advance(amigo_ode *o, double t, double *y)
{
    double tr;
    ck_assert_int_eq(amigo_ode_advance(o, t, &tr, y, NULL), AMIGO_OK);
}

static void init_state(double *y, const double r[3], const double q[4])
{
    memset(y, 0, AMIGO_ROBOT_NY * sizeof(double));
    amigo_v3_copy(y + AMIGO_ROBOT_Y_R, r);
    memcpy(y + AMIGO_ROBOT_Y_Q, q, 4 * sizeof(double));
}

static double tilt_deg(const double *y)
{
    double z[3];
    const double ez[3] = {0, 0, 1};
    amigo_q_rotate(z, y + AMIGO_ROBOT_Y_Q, ez);
    return acos(fmax(-1.0, fmin(1.0, z[2]))) * 180.0 / AMIGO_PI;
}

START_TEST(wheel_spinup_conserves_inertial_momentum)
{
    sim s;
    s.p = amigo_robot_params_default();
    ck_assert_int_eq(amigo_robot_params_validate(&s.p), AMIGO_OK);
    memset(&s.w, 0, sizeof s.w);
    s.w.omega_AN_A_radps[2] = 2.0 * AMIGO_PI / (12.132 * 3600.0); /* Itokawa's spin */
    s.u = amigo_robot_input_zero();
    double y[AMIGO_ROBOT_NY];
    double q0[4] = {0.2, -0.2, 0.3, 0.911};
    amigo_q_normalize(q0);
    const double r0[3] = {300.0, 0.0, 0.0};
    init_state(y, r0, q0);
    amigo_v3_set(y + AMIGO_ROBOT_Y_W, 0.075, 0.01, 0.001);
    y[AMIGO_ROBOT_Y_WHEEL] = 10.0;
    amigo_ode *o = make_ode(&s, 0.01);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    double h0[3], h1[3];
    ck_assert_int_eq(amigo_robot_momentum_N(&s.p, &s.w, 0.0, y, h0), AMIGO_OK);
    amigo_gyrostat_params g = amigo_gyrostat_params_default();
    memcpy(g.J_B_kgm2, s.p.J_B_kgm2, sizeof g.J_B_kgm2);
    double E0 = amigo_gyrostat_energy(&g, y + AMIGO_ROBOT_Y_W, y[AMIGO_ROBOT_Y_WHEEL]);
    /* torque-free: energy and momentum */
    advance(o, 50.0, y);
    ck_assert_int_eq(amigo_robot_momentum_N(&s.p, &s.w, 50.0, y, h1), AMIGO_OK);
    double hn = amigo_v3_norm(h0);
    for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(h1[k] - h0[k]) <= 1e-9 * hn, "k=%d %.3e", k, h1[k] - h0[k]);
    double E1 = amigo_gyrostat_energy(&g, y + AMIGO_ROBOT_Y_W, y[AMIGO_ROBOT_Y_WHEEL]);
    ck_assert(fabs(E1 - E0) <= 1e-9 * E0);
    /* spin-up: motor torque for 50 s */
    s.u.wheel_torque_nm = 2e-4;
    double wz0 = y[AMIGO_ROBOT_Y_WHEEL];
    advance(o, 100.0, y);
    ck_assert_int_eq(amigo_robot_momentum_N(&s.p, &s.w, 100.0, y, h1), AMIGO_OK);
    for (int k = 0; k < 3; ++k) ck_assert_msg(fabs(h1[k] - h0[k]) <= 1e-9 * hn, "k=%d %.3e", k, h1[k] - h0[k]);
    /* the wheel did speed up (J_w dW ~ tau t to first order; the body's z rate took the reaction) */
    ck_assert(y[AMIGO_ROBOT_Y_WHEEL] - wz0 > 0.5 * 2e-4 * 50.0 / s.p.J_wheel_kgm2);
    /* the quaternion stays unit */
    const double *q = y + AMIGO_ROBOT_Y_Q;
    ck_assert(fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-14);
    /* and there was no contact: the robot drifts in the rotating frame (centrifugal/Coriolis only) */
    amigo_ode_destroy(o);
}
END_TEST

START_TEST(jacobi_and_gravity_gradient)
{
    sim s;
    s.p = amigo_robot_params_default();
    double mu = 2.1; /* Itokawa-like GM [m^3/s^2] */
    memset(&s.w, 0, sizeof s.w);
    s.w.gravity.eval = pm_field;
    s.w.gravity.ctx = &mu;
    s.w.omega_AN_A_radps[2] = 1.44e-4;
    s.u = amigo_robot_input_zero();
    double y[AMIGO_ROBOT_NY];
    double q0[4] = {0.3, -0.4, 0.3, 0.812};
    amigo_q_normalize(q0);
    const double r0[3] = {400.0, 50.0, 30.0};
    init_state(y, r0, q0);
    amigo_v3_set(y + AMIGO_ROBOT_Y_V, 0.01, 0.05, -0.01);
    amigo_v3_set(y + AMIGO_ROBOT_Y_W, 0.02, 0.02, 0.01);
    /* gravity-gradient torque vs closed form */
    double yd[AMIGO_ROBOT_NY];
    amigo_robot_output d;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    double rB[3], Jr[3], ref[3];
    amigo_q_rotate_inv(rB, q0, r0);
    double rn = amigo_v3_normalize(rB);
    amigo_m33_mul_v3(Jr, s.p.J_B_kgm2, rB);
    amigo_v3_cross(ref, rB, Jr);
    amigo_v3_scale(ref, 3.0 * mu / (rn * rn * rn), ref);
    double refn = amigo_v3_norm(ref);
    ck_assert(refn > 0.0);
    for (int k = 0; k < 3; ++k) ck_assert(fabs(d.L_gg_B_nm[k] - ref[k]) <= 1e-12 * refn);
    for (int k = 0; k < 3; ++k) ck_assert(fabs(d.L_total_B_nm[k] - ref[k]) <= 1e-12 * refn);
    /* off: zero */
    s.p.gravity_gradient = 0;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    ck_assert(d.L_gg_B_nm[0] == 0.0 && d.L_gg_B_nm[1] == 0.0 && d.L_gg_B_nm[2] == 0.0);
    s.p.gravity_gradient = 1;
    /* Jacobi integral over 2000 s of flight */
    double J0, J1;
    ck_assert_int_eq(amigo_robot_jacobi(&s.p, &s.w, y, &J0), AMIGO_OK);
    amigo_ode *o = make_ode(&s, 0.05);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    advance(o, 2000.0, y);
    ck_assert_int_eq(amigo_robot_jacobi(&s.p, &s.w, y, &J1), AMIGO_OK);
    ck_assert_msg(fabs(J1 - J0) <= 1e-9 * fabs(J0), "J0 %.15g J1 %.15g", J0, J1);
    /* it moved: not a trivial pass */
    double dr[3];
    amigo_v3_sub(dr, y + AMIGO_ROBOT_Y_R, r0);
    ck_assert(amigo_v3_norm(dr) > 10.0);
    amigo_ode_destroy(o);
}
END_TEST

START_TEST(thrust_force_torque_and_propellant)
{
    sim s;
    s.p = amigo_robot_params_default();
    memset(&s.w, 0, sizeof s.w);
    s.u = amigo_robot_input_zero();
    double y[AMIGO_ROBOT_NY], yd[AMIGO_ROBOT_NY];
    const double r0[3] = {0, 0, 0};
    double q0[4] = {0, 0, sin(AMIGO_PI / 4), cos(AMIGO_PI / 4)}; /* 90 deg about z */
    init_state(y, r0, q0);
    const double T = 30e-6;
    s.u.thrust_n[1] = T; /* nozzle 1 at (0, 0.035, -0.0886): torque about +x */
    amigo_robot_output d;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    ck_assert_double_eq_tol(d.L_thrust_B_nm[0], 0.035 * T, 1e-20);
    ck_assert_double_eq_tol(d.L_thrust_B_nm[1], 0.0, 1e-20);
    ck_assert_double_eq_tol(d.F_thrust_A_n[2], T, 1e-20);
    ck_assert_double_eq_tol(yd[AMIGO_ROBOT_Y_V + 2], T / s.p.mass_kg, 1e-20);
    ck_assert_double_eq_tol(yd[AMIGO_ROBOT_Y_PROP], T / (s.p.isp_s * AMIGO_ROBOT_G0), 1e-22);
    /* all 8: no torque, 8 T along body z */
    for (int i = 0; i < 8; ++i) s.u.thrust_n[i] = T;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    for (int k = 0; k < 3; ++k) ck_assert_double_eq_tol(d.L_thrust_B_nm[k], 0.0, 1e-20);
    ck_assert_double_eq_tol(d.F_thrust_A_n[2], 8 * T, 1e-20);
    /* body x is A's y here: nozzle 6 (+x side) gives torque about body -y */
    s.u = amigo_robot_input_zero();
    s.u.thrust_n[6] = T;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    ck_assert_double_eq_tol(d.L_thrust_B_nm[1], -0.015 * T, 1e-20);
    /* extra force and torque pass through */
    s.u = amigo_robot_input_zero();
    amigo_v3_set(s.u.F_extra_A_n, 1e-6, 2e-6, 3e-6);
    amigo_v3_set(s.u.L_extra_B_nm, 4e-7, 5e-7, 6e-7);
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    ck_assert_double_eq_tol(yd[AMIGO_ROBOT_Y_V + 1], 2e-6 / s.p.mass_kg, 1e-20);
    ck_assert_double_eq_tol(d.L_total_B_nm[2], 6e-7, 1e-20);
    /* wheel at its speed limit: torque cut, INFO_SATURATED */
    s.u = amigo_robot_input_zero();
    s.u.wheel_torque_nm = 1e-4;
    y[AMIGO_ROBOT_Y_WHEEL] = s.p.wheel_speed_max_radps;
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_INFO_SATURATED);
    ck_assert(d.wheel_torque_applied_nm == 0.0);
    ck_assert_double_eq_tol(yd[AMIGO_ROBOT_Y_WHEEL], 0.0, 1e-15);
    s.u.wheel_torque_nm = -1e-4; /* braking is allowed */
    ck_assert_int_eq(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, &d), AMIGO_OK);
    ck_assert(yd[AMIGO_ROBOT_Y_WHEEL] < 0.0);
}
END_TEST

START_TEST(cube_landing_restitution)
{
    amigo_shape sh;
    sim s;
    robot_sim_on_flat_patch(&s, &sh);
    const double zb = 0.0376290517099 + 0.05; /* CoM height above the cube's bottom face */
    double y[AMIGO_ROBOT_NY];
    double q0[4] = {0, 0, 0, 1};
    const double r0[3] = {1.0, 2.0, zb + 1e-4};
    init_state(y, r0, q0);
    const double v0 = 0.05;
    y[AMIGO_ROBOT_Y_V + 2] = -v0;
    const double h = 1e-4;
    amigo_ode *o = make_ode(&s, h);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    int touched = 0;
    double t = 0.0;
    for (int i = 0; i < 200000; ++i) {
        t += h;
        advance(o, t, y);
        if (y[AMIGO_ROBOT_Y_R + 2] < zb) touched = 1;
        if (touched && y[AMIGO_ROBOT_Y_R + 2] >= zb) break;
    }
    ck_assert(touched && y[AMIGO_ROBOT_Y_R + 2] >= zb);
    double e_ref;
    ck_assert_int_eq(amigo_contact_restitution(s.p.contact.K_cube_npm, s.p.contact.C_cube_nspm, s.p.mass_kg / 4.0, &e_ref),
                     AMIGO_OK);
    double e = y[AMIGO_ROBOT_Y_V + 2] / v0;
    ck_assert_msg(fabs(e - e_ref) <= 2e-3 * e_ref, "e %.6f ref %.6f", e, e_ref);
    /* it stayed level and did not drift sideways */
    ck_assert(tilt_deg(y) < 1e-9);
    ck_assert(fabs(y[AMIGO_ROBOT_Y_R] - 1.0) < 1e-12);
    amigo_ode_destroy(o);
    body_bvh_free((amigo_bvh *)s.w.terrain, &sh);
}
END_TEST

/* upright robot on the flat patch under gravity tilted by `slope` about y (equivalent to a slope) */
static void slope_run(double slope_deg, double mu, double g0, double t_mid, double t_end, double *y_mid, double *y)
{
    amigo_shape sh;
    sim s;
    robot_sim_on_flat_patch(&s, &sh);
    s.p.contact.mu = mu;
    double a = slope_deg * AMIGO_PI / 180.0;
    double g[3] = {g0 * sin(a), 0.0, -g0 * cos(a)};
    s.w.gravity.eval = robot_sim_const_field;
    s.w.gravity.ctx = g;
    const double zb = 0.0376290517099 + 0.05;
    double q0[4] = {0, 0, 0, 1};
    /* start at the static sinkage under the normal load: m g cos a / (4 K) */
    const double r0[3] = {0.0, 0.0, zb - s.p.mass_kg * g0 * cos(a) / (4.0 * s.p.contact.K_cube_npm)};
    init_state(y, r0, q0);
    amigo_ode *o = make_ode(&s, 0.005);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    advance(o, t_mid, y);
    memcpy(y_mid, y, AMIGO_ROBOT_NY * sizeof(double));
    advance(o, t_end, y);
    amigo_ode_destroy(o);
    body_bvh_free((amigo_bvh *)s.w.terrain, &sh);
}

static void landing(double tilt0_deg, double t_end, double *y_end, amigo_robot_output *d_end);

/* the same landing integrated by CVODE (BDF, stiff contact; Adams) instead of RK4: same restitution */
START_TEST(cube_landing_with_cvode)
{
    amigo_shape sh;
    sim s;
    robot_sim_on_flat_patch(&s, &sh);
    const double zb = 0.0376290517099 + 0.05;
    double e_ref;
    ck_assert_int_eq(amigo_contact_restitution(s.p.contact.K_cube_npm, s.p.contact.C_cube_nspm, s.p.mass_kg / 4.0, &e_ref),
                     AMIGO_OK);
    const amigo_ode_method methods[2] = {AMIGO_ODE_CVODE_BDF, AMIGO_ODE_CVODE_ADAMS};
    for (int m = 0; m < 2; ++m) {
        double y[AMIGO_ROBOT_NY];
        double q0[4] = {0, 0, 0, 1};
        const double r0[3] = {1.0, 2.0, zb + 1e-4};
        init_state(y, r0, q0);
        const double v0 = 0.05;
        y[AMIGO_ROBOT_Y_V + 2] = -v0;
        amigo_ode_params op = amigo_ode_params_default();
        op.method = methods[m];
        op.n = AMIGO_ROBOT_NY;
        op.rtol = 1e-10;
        op.atol = 1e-12;
        op.h_s = 1e-3; /* max step: do not step over the contact */
        op.max_steps = 10000000;
        amigo_ode *o = NULL;
        ck_assert_int_eq(amigo_ode_create(&op, robot_sim_rhs, NULL, robot_sim_project, &s, &o), AMIGO_OK);
        ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
        /* sample finely and take the speed at the first exit (z back above zb) */
        int touched = 0;
        double e = -1.0;
        for (int i = 1; i <= 20000 && e < 0.0; ++i) {
            double tr;
            ck_assert_int_eq(amigo_ode_advance(o, 1e-4 * i, &tr, y, NULL), AMIGO_OK);
            if (y[AMIGO_ROBOT_Y_R + 2] < zb) touched = 1;
            if (touched && y[AMIGO_ROBOT_Y_R + 2] >= zb) e = y[AMIGO_ROBOT_Y_V + 2] / v0;
        }
        ck_assert_msg(fabs(e - e_ref) <= 2e-3 * e_ref, "method %d: e %.6f ref %.6f", (int)methods[m], e, e_ref);
        amigo_ode_destroy(o);
    }
    body_bvh_free((amigo_bvh *)s.w.terrain, &sh);
}
END_TEST

/* determinism: the same tip-over twice gives the same bytes */
START_TEST(deterministic)
{
    double y1[AMIGO_ROBOT_NY], y2[AMIGO_ROBOT_NY];
    amigo_robot_output d;
    landing(35.0, 60.0, y1, &d);
    landing(35.0, 60.0, y2, &d);
    ck_assert(memcmp(y1, y2, sizeof y1) == 0);
}
END_TEST

START_TEST(rest_below_friction_angle)
{
    const double gs[2] = {1e-4, 1e-2};
    for (int i = 0; i < 2; ++i) {
        double y[AMIGO_ROBOT_NY], ym[AMIGO_ROBOT_NY];
        slope_run(20.0, 0.5, gs[i], 50.0, 100.0, ym, y);
        double dx = hypot(y[AMIGO_ROBOT_Y_R], y[AMIGO_ROBOT_Y_R + 1]);
        /* no creep: after the elastic settling the position no longer changes (the elastic deflection
         * scale is m g / K_t ~ 1e-6 g-units; creep at even 1 um/s would show as 5e-5 m here) */
        double creep = hypot(y[AMIGO_ROBOT_Y_R] - ym[AMIGO_ROBOT_Y_R], y[AMIGO_ROBOT_Y_R + 1] - ym[AMIGO_ROBOT_Y_R + 1]);
        if (getenv("BODY_DEBUG")) fprintf(stderr, "  creep 50..100 s: %.3e m\n", creep);
        ck_assert_msg(creep < 1e-9, "g=%g creep %.3e m over 50 s", gs[i], creep);
        if (getenv("BODY_DEBUG")) fprintf(stderr, "rest 20 deg mu 0.5 g %g: moved %.3e m in 100 s\n", gs[i], dx);
        ck_assert_msg(dx < 1e-3, "g=%g moved %.3e m", gs[i], dx);
        ck_assert(tilt_deg(y) < 0.1);
    }
}
END_TEST

START_TEST(slide_above_friction_angle)
{
    const double g0 = 1e-2, a = 30.0 * AMIGO_PI / 180.0, mu = 0.5;
    double y[AMIGO_ROBOT_NY], y1[AMIGO_ROBOT_NY], t1 = 20.0;
    slope_run(30.0, mu, g0, t1, 100.0, y1, y);
    double acc = (y[AMIGO_ROBOT_Y_V] - y1[AMIGO_ROBOT_Y_V]) / (100.0 - t1);
    double ref = g0 * (sin(a) - mu * cos(a));
    if (getenv("BODY_DEBUG")) fprintf(stderr, "slide 30 deg mu 0.5: a %.6e ref %.6e\n", acc, ref);
    ck_assert_msg(fabs(acc - ref) <= 0.01 * ref, "a %.6e ref %.6e", acc, ref);
    ck_assert(tilt_deg(y) < 1.0); /* mu < 0.05 / 0.0876: slides without tipping */
}
END_TEST

static void landing(double tilt0_deg, double t_end, double *y_end, amigo_robot_output *d_end)
{
    amigo_shape sh;
    sim s;
    robot_sim_on_flat_patch(&s, &sh);
    double g[3] = {0.0, 0.0, -1e-4};
    s.w.gravity.eval = robot_sim_const_field;
    s.w.gravity.ctx = g;
    double a = tilt0_deg * AMIGO_PI / 180.0;
    double q0[4] = {0.0, sin(0.5 * a), 0.0, cos(0.5 * a)}; /* tilt about y */
    double y[AMIGO_ROBOT_NY];
    /* dropped from rest with its lowest point (corner or sphere bottom) 1 mm above the ground: impact at
     * sqrt(2 g 1 mm) = 0.45 mm/s, a gentle landing in Itokawa-like gravity */
    double zmin = INFINITY, c[3];
    for (int k = 0; k < 8; ++k) {
        amigo_q_rotate(c, q0, s.p.contact_shape.r_corner_B_m[k]);
        if (c[2] < zmin) zmin = c[2];
    }
    amigo_q_rotate(c, q0, s.p.contact_shape.r_sphere_B_m);
    if (c[2] - s.p.contact_shape.sphere_radius_m < zmin) zmin = c[2] - s.p.contact_shape.sphere_radius_m;
    const double r0[3] = {0.0, 0.0, -zmin + 0.001};
    init_state(y, r0, q0);
    amigo_ode *o = make_ode(&s, 0.004);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    advance(o, t_end, y);
    double yd[AMIGO_ROBOT_NY];
    ck_assert(amigo_robot_deriv(&s.p, &s.w, &s.u, y, yd, d_end) >= 0);
    memcpy(y_end, y, sizeof y);
    amigo_ode_destroy(o);
    body_bvh_free((amigo_bvh *)s.w.terrain, &sh);
}

/* resting tilt on the side: the sphere's bottom and the cube's lower edge at the same height,
 * 0.6 cos(t) + 0.05 sin(t) = 0.5 for the default geometry (tilt about body y) */
static double side_rest_tilt_deg(void)
{
    const double zs = 0.51237094829, zc = 0.0376290517099 + 0.05, R = 0.5, hx = 0.05;
    double A = zs + zc, B = hx;
    return (acos(R / hypot(A, B)) + atan2(B, A)) * 180.0 / AMIGO_PI;
}

START_TEST(tip_over_with_large_tilt)
{
    double y[AMIGO_ROBOT_NY];
    amigo_robot_output d;
    const double rest = side_rest_tilt_deg();
    ck_assert(rest > 38.0 && rest < 39.0);
    /* 35 deg: beyond the static tipping angle (29.7 deg), lands on its lower cube edge first and tips
     * over onto the sphere; 60 deg: lands on the sphere first and rolls back over (here past upright,
     * onto the opposite edge), ending on its side too */
    const double tilts[2] = {35.0, 60.0};
    for (int i = 0; i < 2; ++i) {
        landing(tilts[i], 600.0, y, &d);
        double tilt = tilt_deg(y);
        if (getenv("BODY_DEBUG")) {
            fprintf(stderr, "tilt0 %.1f tilt %.3f (rest %.3f) z %.5f v %.3e active:", tilts[i], tilt, rest, y[2],
                    amigo_v3_norm(y + AMIGO_ROBOT_Y_V));
            for (int k = 0; k < 9; ++k) fprintf(stderr, " %d(%.2e)", d.contact.active[k], d.contact.depth_m[k]);
            fprintf(stderr, "\n");
        }
        ck_assert_msg(fabs(tilt - rest) < 0.01, "tilt0 %.1f: tilt %.3f rest %.3f", tilts[i], tilt, rest);
        ck_assert_int_eq(d.contact.active[AMIGO_CONTACT_SPHERE], 1);
        /* resting on one bottom edge of the cube: two bottom corners sharing an x (k & 1) or y (k & 2) side */
        int n = 0, which[8];
        for (int k = 0; k < 8; ++k)
            if (d.contact.active[k]) which[n++] = k;
        ck_assert_int_eq(n, 2);
        ck_assert(!(which[0] & 4) && !(which[1] & 4));
        ck_assert(((which[0] ^ which[1]) == 1) || ((which[0] ^ which[1]) == 2));
        ck_assert_msg(amigo_v3_norm(y + AMIGO_ROBOT_Y_V) < 1e-5, "v %.3e", amigo_v3_norm(y + AMIGO_ROBOT_Y_V));
    }
    /* small tilt: rocks on its bottom edges (little loss per rock: the sphere's inertia, as in Housner's
     * rocking block) and rights itself onto the cube's bottom face within ~1000 s */
    landing(10.0, 1200.0, y, &d);
    double tilt = tilt_deg(y);
    ck_assert_msg(tilt < 0.5, "tilt %.3f", tilt);
    ck_assert_int_eq(d.contact.active[AMIGO_CONTACT_SPHERE], 0);
    int bottom = 0;
    for (int k = 0; k < 4; ++k) bottom += d.contact.active[k];
    ck_assert_int_eq(bottom, 4);
    ck_assert(amigo_v3_norm(y + AMIGO_ROBOT_Y_V) < 1e-5);
}
END_TEST

START_TEST(rest_on_itokawa)
{
    const amigo_body_info *bi = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(bi);
    amigo_shape sh;
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_body_load_shape(bi, NULL, &sh, &eb) >= 0, "%s", eb.msg);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&sh, bi->gm_m3s2, &rho), AMIGO_OK);
    amigo_polygrav *pg = NULL;
    ck_assert_int_eq(amigo_polygrav_create(&sh, rho, &pg), AMIGO_OK);
    amigo_bvh *b = body_bvh_of(&sh);
    sim s;
    s.p = amigo_robot_params_default();
    memset(&s.w, 0, sizeof s.w);
    s.w.gravity = amigo_polygrav_field(pg);
    s.w.terrain = b;
    s.w.omega_AN_A_radps[2] = 2.0 * AMIGO_PI / bi->period_s;
    ck_assert_int_eq(amigo_polygrav_com(pg, s.w.r_CO_A_m), AMIGO_OK);
    s.u = amigo_robot_input_zero();
    /* a large face with a gentle slope to the effective gravity */
    uint32_t best = UINT32_MAX;
    double best_area = 0.0, best_slope = 0.0;
    for (uint32_t f = 0; f < sh.n_faces; ++f) {
        double v[9], n[3], c[3], e1[3], e2[3], cr[3];
        ck_assert_int_eq(amigo_bvh_face(b, f, v, n), AMIGO_OK);
        for (int k = 0; k < 3; ++k) c[k] = (v[k] + v[3 + k] + v[6 + k]) / 3.0;
        amigo_v3_sub(e1, v + 3, v);
        amigo_v3_sub(e2, v + 6, v);
        amigo_v3_cross(cr, e1, e2);
        double area = 0.5 * amigo_v3_norm(cr);
        amigo_field_sample fs;
        ck_assert_int_eq(amigo_field_eval(&s.w.gravity, c, &fs), AMIGO_OK);
        double rc[3], wxr[3], wxwxr[3], geff[3];
        amigo_v3_sub(rc, c, s.w.r_CO_A_m);
        amigo_v3_cross(wxr, s.w.omega_AN_A_radps, rc);
        amigo_v3_cross(wxwxr, s.w.omega_AN_A_radps, wxr);
        amigo_v3_sub(geff, fs.g_A_mps2, wxwxr);
        double slope = acos(-amigo_v3_dot(geff, n) / amigo_v3_norm(geff)) * 180.0 / AMIGO_PI;
        if (slope > 10.0 && slope < 25.0 && area > best_area) { best = f; best_area = area; best_slope = slope; }
    }
    ck_assert_uint_ne(best, UINT32_MAX);
    ck_assert(best_slope > 10.0); /* a real slope: friction (mu = 0.6, 31 deg) must hold it */
    double v[9], n[3], c[3];
    ck_assert_int_eq(amigo_bvh_face(b, best, v, n), AMIGO_OK);
    for (int k = 0; k < 3; ++k) c[k] = (v[k] + v[3 + k] + v[6 + k]) / 3.0;
    double q_AS[4];
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_frame(b, c, q_AS, &sp), AMIGO_OK);
    const double zb = 0.0376290517099 + 0.05;
    double y[AMIGO_ROBOT_NY], r0[3];
    amigo_v3_axpy(r0, c, zb, n);
    init_state(y, r0, q_AS);
    /* at rest in A: inertial body rate = the asteroid's spin, in body axes */
    amigo_q_rotate_inv(y + AMIGO_ROBOT_Y_W, q_AS, s.w.omega_AN_A_radps);
    amigo_ode *o = make_ode(&s, 0.005);
    ck_assert_int_eq(amigo_ode_reset(o, 0.0, y), AMIGO_OK);
    double y50[AMIGO_ROBOT_NY];
    advance(o, 50.0, y50);
    memcpy(y, y50, sizeof y);
    advance(o, 100.0, y);
    double dr[3];
    amigo_v3_sub(dr, y + AMIGO_ROBOT_Y_R, r0);
    /* attitude relative to the surface frame */
    double qc[4], qd[4];
    amigo_q_conj(qc, q_AS);
    amigo_q_mul(qd, qc, y + AMIGO_ROBOT_Y_Q);
    double ang = 2.0 * atan2(sqrt(qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2]), fabs(qd[3])) * 180.0 / AMIGO_PI;
    double creep[3];
    amigo_v3_sub(creep, y + AMIGO_ROBOT_Y_R, y50 + AMIGO_ROBOT_Y_R);
    if (getenv("BODY_DEBUG"))
        fprintf(stderr, "itokawa face %u slope %.2f deg area %.0f m^2: moved %.3e m, creep 50..100 s %.3e m, "
                        "attitude %.3e deg, v %.3e m/s\n",
                best, best_slope, best_area, amigo_v3_norm(dr), amigo_v3_norm(creep), ang,
                amigo_v3_norm(y + AMIGO_ROBOT_Y_V));
    ck_assert_msg(amigo_v3_norm(dr) < 1e-3, "moved %.3e m", amigo_v3_norm(dr));
    ck_assert_msg(amigo_v3_norm(creep) < 1e-6, "creep %.3e m", amigo_v3_norm(creep));
    ck_assert_msg(ang < 0.01, "attitude %.3e deg", ang);
    ck_assert(amigo_v3_norm(y + AMIGO_ROBOT_Y_V) < 1e-6);
    amigo_ode_destroy(o);
    amigo_bvh_destroy(b);
    amigo_polygrav_destroy(pg);
    amigo_shape_free(&sh);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_robot_params p = amigo_robot_params_default();
    ck_assert_int_eq(amigo_robot_params_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_params_validate(&p), AMIGO_OK);
#define BAD(stmt) \
    AMIGO_CHECK_PARAM_REFUSED(amigo_robot_params, amigo_robot_params_default, amigo_robot_params_validate, stmt)
    BAD(q.mass_kg = 0.0);
    BAD(q.mass_kg = NAN);
    BAD(q.J_B_kgm2[1] = 0.01);            /* not symmetric */
    BAD(q.J_B_kgm2[0] = -1.0);            /* not positive definite */
    BAD(q.J_wheel_kgm2 = 0.0);
    BAD(q.wheel_axis_B[2] = 2.0);
    BAD(q.wheel_torque_max_nm = 0.0);
    BAD(q.wheel_speed_max_radps = INFINITY);
    BAD(q.r_nozzle_B_m[3][0] = NAN);
    BAD(q.thrust_axis_B[5][2] = 0.5);
    BAD(q.thrust_max_n = -1.0);
    BAD(q.isp_s = 0.0);
    BAD(q.contact_shape.n_corners = 9);
    BAD(q.contact.mu = -0.1);
    BAD(q.gravity_gradient = 2);
#undef BAD
    amigo_robot_world w;
    memset(&w, 0, sizeof w);
    amigo_robot_input u = amigo_robot_input_zero();
    double y[AMIGO_ROBOT_NY], yd[AMIGO_ROBOT_NY];
    const double r0[3] = {0, 0, 10};
    const double q0[4] = {0, 0, 0, 1};
    init_state(y, r0, q0);
    for (int i = 0; i < AMIGO_ROBOT_NY; ++i) yd[i] = 42.0;
    ck_assert_int_eq(amigo_robot_deriv(NULL, &w, &u, y, yd, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_deriv(&p, NULL, &u, y, yd, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, NULL, y, yd, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, NULL, yd, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, NULL, NULL), AMIGO_ERR_NULL);
    y[AMIGO_ROBOT_Y_S + 5] = NAN;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    y[AMIGO_ROBOT_Y_S + 5] = 0.0;
    u.thrust_n[3] = NAN;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    u.thrust_n[3] = -1e-9;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_RANGE);
    u.thrust_n[3] = 2.0 * p.thrust_max_n;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_RANGE);
    u.thrust_n[3] = 0.0;
    u.wheel_torque_nm = -2.0 * p.wheel_torque_max_nm;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_RANGE);
    u.wheel_torque_nm = 0.0;
    u.F_extra_A_n[1] = INFINITY;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    u.F_extra_A_n[1] = 0.0;
    u.L_extra_B_nm[0] = NAN;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    u.L_extra_B_nm[0] = 0.0;
    w.omega_AN_A_radps[2] = NAN;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    w.omega_AN_A_radps[2] = 0.0;
    w.r_CO_A_m[0] = NAN;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_NONFINITE);
    w.r_CO_A_m[0] = 0.0;
    y[AMIGO_ROBOT_Y_Q + 3] = 1.1;
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_ERR_RANGE);
    y[AMIGO_ROBOT_Y_Q + 3] = 1.0;
    ck_assert(yd[0] == 42.0 && yd[AMIGO_ROBOT_NY - 1] == 42.0); /* untouched */
    ck_assert_int_eq(amigo_robot_deriv(&p, &w, &u, y, yd, NULL), AMIGO_OK);
    /* project */
    ck_assert_int_eq(amigo_robot_project(NULL, &w, y), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_project(&p, NULL, y), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_project(&p, &w, NULL), AMIGO_ERR_NULL);
    y[1] = NAN;
    ck_assert_int_eq(amigo_robot_project(&p, &w, y), AMIGO_ERR_NONFINITE);
    y[1] = 0.0;
    y[AMIGO_ROBOT_Y_Q + 3] = 2.0;
    y[AMIGO_ROBOT_Y_S] = 1.0;
    ck_assert_int_eq(amigo_robot_project(&p, &w, y), AMIGO_OK);
    ck_assert_double_eq_tol(y[AMIGO_ROBOT_Y_Q + 3], 1.0, 1e-15);
    ck_assert(y[AMIGO_ROBOT_Y_S] == 0.0);
    /* helpers */
    double q[4], h[3], E;
    ck_assert_int_eq(amigo_robot_q_NA(NULL, 0.0, q), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_q_NA(&w, 0.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_q_NA(&w, NAN, q), AMIGO_ERR_NONFINITE);
    w.omega_AN_A_radps[2] = 0.5;
    ck_assert_int_eq(amigo_robot_q_NA(&w, AMIGO_PI, q), AMIGO_OK); /* 90 deg about z */
    ck_assert_double_eq_tol(q[2], sin(AMIGO_PI / 4), 1e-15);
    ck_assert_double_eq_tol(q[3], cos(AMIGO_PI / 4), 1e-15);
    ck_assert_int_eq(amigo_robot_momentum_N(NULL, &w, 0.0, y, h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_momentum_N(&p, NULL, 0.0, y, h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_momentum_N(&p, &w, 0.0, NULL, h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_momentum_N(&p, &w, 0.0, y, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_momentum_N(&p, &w, NAN, y, h), AMIGO_ERR_NONFINITE);
    y[AMIGO_ROBOT_Y_W] = NAN;
    ck_assert_int_eq(amigo_robot_momentum_N(&p, &w, 0.0, y, h), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_robot_jacobi(&p, &w, y, &E), AMIGO_ERR_NONFINITE);
    y[AMIGO_ROBOT_Y_W] = 0.0;
    ck_assert_int_eq(amigo_robot_jacobi(NULL, &w, y, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_jacobi(&p, NULL, y, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_jacobi(&p, &w, NULL, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_jacobi(&p, &w, y, NULL), AMIGO_ERR_NULL);
    amigo_robot_state st;
    ck_assert_int_eq(amigo_robot_state_unpack(NULL, &st), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_state_unpack(y, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_state_pack(NULL, y), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_robot_state_pack(&st, NULL), AMIGO_ERR_NULL);
    /* pack/unpack round trip */
    for (int i = 0; i < AMIGO_ROBOT_NY; ++i) y[i] = 0.5 + i;
    double y2[AMIGO_ROBOT_NY];
    ck_assert_int_eq(amigo_robot_state_unpack(y, &st), AMIGO_OK);
    ck_assert(st.wheel_speed_radps == y[AMIGO_ROBOT_Y_WHEEL] && st.s_contact_A_m[8][2] == y[AMIGO_ROBOT_NY - 1]);
    ck_assert_int_eq(amigo_robot_state_pack(&st, y2), AMIGO_OK);
    ck_assert(memcmp(y, y2, sizeof y) == 0);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("robot");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, wheel_spinup_conserves_inertial_momentum);
    tcase_add_test(tc, jacobi_and_gravity_gradient);
    tcase_add_test(tc, thrust_force_torque_and_propellant);
    tcase_add_test(tc, cube_landing_restitution);
    tcase_add_test(tc, cube_landing_with_cvode);
    tcase_add_test(tc, deterministic);
    tcase_add_test(tc, rest_below_friction_angle);
    tcase_add_test(tc, slide_above_friction_angle);
    tcase_add_test(tc, tip_over_with_large_tilt);
    tcase_add_test(tc, rest_on_itokawa);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
