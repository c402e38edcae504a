/* Unit tests of env.h.
 *
 * References and tolerances:
 * - Fields (point mass, degree 2): g against central differences of U and H against central
 *   differences of g, step h = 1e-4 r: truncation (h/r)^2 ~ 1e-8 relative, rounding eps U / (h g)
 *   ~ 1e-12; bound 1e-7 of the magnitude of the compared quantity. Closed forms on the axes
 *   (U on the pole GM/r + GM R^2 C20 / r^3, on the x axis GM/r + GM R^2 (3 C22 - C20/2) / r^3) at 1e-14
 *   relative (a few ulp). trace H = 0 (harmonic) at 1e-12 of |H|.
 * - Paper eq 18 against the degree-2 field with C21 = S21 = S22 = 0 in rotated principal axes: the
 *   same function, 1e-13 relative. Corrected eq 31 against central differences of eq 18: 1e-7 as
 *   above; the printed eq 31 (and eq 28) are shown to disagree with the derivative by > 10 %.
 * - SRP at 1 AU: (1 + 0.05) (pi 0.25 / 1.06) 4.56e-6 = 3.5477e-6 m/s^2 (hand value), 1/d^2 scaling,
 *   torque r_cp x F: closed forms, 1e-12 relative.
 * - Gravity-gradient torque: the inertia form against the brute-force sum over a cloud of point
 *   masses of m rho x (H rho) (the same quantity, rounding only: 1e-12 relative), and against the full
 *   field sum m rho x g(r + rho) (exact torque; differs by the next multipole term, O(rho/r) = 1e-4
 *   relative here: bound 1e-3).
 * - Degree-2 model of the Eros mesh (coefficients from amigo_shape_degree2_compute) against the exact
 *   polyhedron far away: the residual U_poly - U_deg2 is the degree >= 3 part, so it must fall at
 *   least as r^-4 (ratio >= 12 between 10 and 20 body radii; 16 for pure degree 3, 32 for degree 4;
 *   wrong degree-2 coefficients leave an r^-3 residual: ratio 8), and at 20 radii it must be below
 *   5 % of the size of the degree-2 part (its largest value over the test directions).
 * - Sun direction: rotation by -theta about z, closed form at 1e-15.
 * Every negative status is exercised.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "amigo_check.h"
#include "amigo_dynamics/env.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"

static double maxabs3(const double a[3]) { return fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2]))); }

/* g vs FD(U), H vs FD(g) for any field */
static void check_field_fd(const amigo_field *f, const double r[3])
{
    amigo_field_sample s0;
    ck_assert_int_eq(amigo_field_eval(f, r, &s0), AMIGO_OK);
    double h = 1e-4 * amigo_v3_norm(r), Hm[9];
    amigo_sym6_to_m33(Hm, s0.H_A_ps2);
    double gmax = maxabs3(s0.g_A_mps2), Hmax = 0.0;
    for (int i = 0; i < 9; ++i) Hmax = fmax(Hmax, fabs(Hm[i]));
    for (int j = 0; j < 3; ++j) {
        double rp[3], rm[3];
        amigo_field_sample sp, sm;
        amigo_v3_copy(rp, r);
        amigo_v3_copy(rm, r);
        rp[j] += h;
        rm[j] -= h;
        ck_assert_int_eq(amigo_field_eval(f, rp, &sp), AMIGO_OK);
        ck_assert_int_eq(amigo_field_eval(f, rm, &sm), AMIGO_OK);
        double dU = (sp.U_m2ps2 - sm.U_m2ps2) / (2 * h);
        ck_assert_msg(fabs(dU - s0.g_A_mps2[j]) <= 1e-7 * gmax, "g[%d] %g vs fd %g", j, s0.g_A_mps2[j], dU);
        for (int i = 0; i < 3; ++i) {
            double dg = (sp.g_A_mps2[i] - sm.g_A_mps2[i]) / (2 * h);
            ck_assert_msg(fabs(dg - Hm[3 * i + j]) <= 1e-7 * Hmax, "H[%d][%d] %g vs fd %g", i, j, Hm[3 * i + j], dg);
        }
    }
    double tr = s0.H_A_ps2[0] + s0.H_A_ps2[3] + s0.H_A_ps2[5];
    ck_assert_msg(fabs(tr) <= 1e-12 * Hmax, "trace H %g", tr);
    ck_assert(s0.laplacian_ps2 == 0.0);
}

START_TEST(pointmass_field)
{
    amigo_env_pointmass pm = amigo_env_pointmass_default();
    pm.gm_m3s2 = 4.46e5;
    amigo_v3_set(pm.r_CO_A_m, 100.0, -50.0, 20.0);
    amigo_field f = amigo_env_pointmass_field(&pm);
    double r[3] = {2e4, 7e3, -3e3};
    check_field_fd(&f, r);
    amigo_field_sample s;
    double x[3] = {pm.r_CO_A_m[0] + 1e4, pm.r_CO_A_m[1], pm.r_CO_A_m[2]};
    ck_assert_int_eq(amigo_field_eval(&f, x, &s), AMIGO_OK);
    ck_assert_double_eq_tol(s.U_m2ps2, 4.46e5 / 1e4, 1e-14 * 44.6);
    ck_assert_double_eq_tol(s.g_A_mps2[0], -4.46e5 / 1e8, 1e-14 * 4.46e-3);
}
END_TEST

START_TEST(deg2_field_fd_and_closed_forms)
{
    amigo_env_deg2 d = amigo_env_deg2_default();
    d.gm_m3s2 = 4.46e5;
    d.r_ref_m = 16e3;
    d.C20 = -0.0525;
    d.C21 = 0.003;
    d.S21 = -0.002;
    d.C22 = 0.0824;
    d.S22 = -0.0275;
    amigo_v3_set(d.r_CO_A_m, 10.0, 20.0, 30.0);
    amigo_field f = amigo_env_deg2_field(&d);
    double pts[3][3] = {{2.5e4, 7e3, -3e3}, {-1e4, 1.8e4, 1.2e4}, {3e3, -2e3, 2.2e4}};
    for (int k = 0; k < 3; ++k) check_field_fd(&f, pts[k]);
    d.include_central = 0;
    for (int k = 0; k < 3; ++k) check_field_fd(&f, pts[k]);
    d.include_central = 1;
    /* closed forms on the axes (only C20, C22) */
    amigo_env_deg2 e = d;
    e.C21 = e.S21 = e.S22 = 0.0;
    amigo_field fe = amigo_env_deg2_field(&e);
    double r = 3e4, R2 = e.r_ref_m * e.r_ref_m, gm = e.gm_m3s2;
    double pz[3] = {e.r_CO_A_m[0], e.r_CO_A_m[1], e.r_CO_A_m[2] + r};
    double px[3] = {e.r_CO_A_m[0] + r, e.r_CO_A_m[1], e.r_CO_A_m[2]};
    amigo_field_sample s;
    ck_assert_int_eq(amigo_field_eval(&fe, pz, &s), AMIGO_OK);
    double Uz = gm / r + gm * R2 * e.C20 / (r * r * r);
    ck_assert_double_eq_tol(s.U_m2ps2, Uz, 1e-14 * Uz);
    double gz = -gm / (r * r) - 3.0 * gm * R2 * e.C20 / (r * r * r * r);
    ck_assert_double_eq_tol(s.g_A_mps2[2], gz, 1e-14 * fabs(gz));
    ck_assert_int_eq(amigo_field_eval(&fe, px, &s), AMIGO_OK);
    double Ux = gm / r + gm * R2 * (3.0 * e.C22 - 0.5 * e.C20) / (r * r * r);
    ck_assert_double_eq_tol(s.U_m2ps2, Ux, 1e-14 * Ux);
}
END_TEST

/* ---------------- paper eqs 18 / 31 ---------------- */

static amigo_env_paper_deg2 paper_rotated(void)
{
    amigo_env_paper_deg2 p = amigo_env_paper_deg2_default();
    p.gm_m3s2 = 4.892;       /* Bennu */
    p.r_ref_m = 1e3;         /* the paper's km^2 labels: C r_ref^2 with r_ref = 1 km */
    p.C20 = -0.0175;
    p.C22 = 0.0058;
    /* principal axes rotated from A: 30 deg about z then 20 deg about x */
    double q1[4] = {0, 0, sin(AMIGO_PI / 12), cos(AMIGO_PI / 12)}, q2[4] = {sin(AMIGO_PI / 18), 0, 0, cos(AMIGO_PI / 18)};
    double q[4], ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    amigo_q_mul(q, q1, q2);
    amigo_q_rotate(p.s_A, q, ex);
    amigo_q_rotate(p.q_A, q, ey);
    amigo_q_rotate(p.p_A, q, ez);
    return p;
}

START_TEST(paper_eq18_equals_deg2_field)
{
    amigo_env_paper_deg2 p = paper_rotated();
    amigo_env_deg2 d = amigo_env_deg2_default();
    d.gm_m3s2 = p.gm_m3s2;
    d.r_ref_m = p.r_ref_m;
    d.C20 = p.C20;
    d.C22 = p.C22;
    d.include_central = 0;
    amigo_field f = amigo_env_deg2_field(&d);
    double r_A[3] = {350.0, -120.0, 210.0}, r_P[3], R, a[3];
    /* principal-axis components (s, q, p) = (x, y, z) of the deg2 field */
    r_P[0] = amigo_v3_dot(r_A, p.s_A);
    r_P[1] = amigo_v3_dot(r_A, p.q_A);
    r_P[2] = amigo_v3_dot(r_A, p.p_A);
    amigo_field_sample s;
    ck_assert_int_eq(amigo_field_eval(&f, r_P, &s), AMIGO_OK);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, r_A, &R), AMIGO_OK);
    ck_assert_double_eq_tol(R, s.U_m2ps2, 1e-13 * fabs(R));
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, r_A, a), AMIGO_OK);
    double gA[3];
    for (int i = 0; i < 3; ++i) gA[i] = s.g_A_mps2[0] * p.s_A[i] + s.g_A_mps2[1] * p.q_A[i] + s.g_A_mps2[2] * p.p_A[i];
    for (int i = 0; i < 3; ++i) ck_assert_double_eq_tol(a[i], gA[i], 1e-12 * maxabs3(gA));
}
END_TEST

/* the paper's printed eq 31 (for the record: it is not the gradient of eq 18) */
static void paper_printed_eq31(const amigo_env_paper_deg2 *p, const double r[3], double out[3])
{
    double rn = amigo_v3_norm(r), rh[3];
    amigo_v3_scale(rh, 1.0 / rn, r);
    double c = amigo_v3_dot(rh, p->p_A), a = amigo_v3_dot(rh, p->s_A), b = amigo_v3_dot(rh, p->q_A);
    double k = 3.0 * p->gm_m3s2 * p->r_ref_m * p->r_ref_m / pow(rn, 4);
    for (int i = 0; i < 3; ++i)
        out[i] = k * (p->C20 * ((1 - 3 * c * c) * rh[i] - 2 * c * p->p_A[i]) +
                      p->C22 * (3 * (a * a - b * b) * rh[i] + 2 * a * p->s_A[i] - 2 * b * p->q_A[i]));
}

START_TEST(paper_eq31_corrected_matches_fd_of_eq18)
{
    amigo_env_paper_deg2 p = paper_rotated();
    double pts[4][3] = {{350.0, -120.0, 210.0}, {-90.0, 400.0, -50.0}, {10.0, 20.0, 600.0}, {500.0, 0.0, 0.0}};
    for (int k = 0; k < 4; ++k) {
        double *r = pts[k], a[3], fd[3], pr[3], h = 1e-4 * amigo_v3_norm(r);
        ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, r, a), AMIGO_OK);
        for (int j = 0; j < 3; ++j) {
            double rp[3], rm[3], Rp, Rm;
            amigo_v3_copy(rp, r);
            amigo_v3_copy(rm, r);
            rp[j] += h;
            rm[j] -= h;
            ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, rp, &Rp), AMIGO_OK);
            ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, rm, &Rm), AMIGO_OK);
            fd[j] = (Rp - Rm) / (2 * h);
        }
        double m = maxabs3(fd), dev = 0.0;
        for (int j = 0; j < 3; ++j) ck_assert_msg(fabs(a[j] - fd[j]) <= 1e-7 * m, "eq31[%d] %g vs fd %g", j, a[j], fd[j]);
        paper_printed_eq31(&p, r, pr);
        for (int j = 0; j < 3; ++j) dev = fmax(dev, fabs(pr[j] - fd[j]));
        ck_assert_msg(dev > 0.1 * m, "printed eq 31 unexpectedly agrees (%g of %g)", dev, m);
    }
}
END_TEST

/* ---------------- SRP ---------------- */

START_TEST(srp_magnitude_direction_torque)
{
    amigo_env_srp_params p = amigo_env_srp_params_default();
    ck_assert_int_eq(amigo_env_srp_params_validate(&p), AMIGO_OK);
    double s[3] = {0.6, 0.0, 0.8}, q[4] = {0, 0, 0, 1}, a[3], L[3];
    ck_assert_int_eq(amigo_env_srp(&p, s, p.au_m, 1.0, q, a, L), AMIGO_OK);
    double hand = 1.05 * (AMIGO_PI * 0.25 / 1.06) * 4.56e-6;
    ck_assert_double_eq_tol(hand, 3.5477e-6, 1e-9); /* the hand value in the header */
    ck_assert_double_eq_tol(amigo_v3_norm(a), hand, 1e-12 * hand);
    ck_assert(amigo_v3_dot(a, s) < 0.0); /* away from the Sun */
    for (int i = 0; i < 3; ++i) ck_assert_double_eq_tol(a[i], -hand * s[i], 1e-12 * hand);
    /* torque r_cp x F with identity attitude: r_cp = (0,0,0.52), F = m a */
    double F[3], Lr[3];
    amigo_v3_scale(F, p.mass_kg, a);
    amigo_v3_cross(Lr, p.r_cp_B_m, F);
    for (int i = 0; i < 3; ++i) ck_assert_double_eq_tol(L[i], Lr[i], 1e-12 * maxabs3(Lr));
    /* 90 deg about z: body x = A y; the force in B rotates by -90 deg */
    double qz[4] = {0, 0, sin(AMIGO_PI / 4), cos(AMIGO_PI / 4)}, s2[3] = {0, 1, 0}, L2[3];
    ck_assert_int_eq(amigo_env_srp(&p, s2, p.au_m, 1.0, qz, a, L2), AMIGO_OK);
    /* F_A = -hand m y_A = -hand m x_B; L = (0,0,0.52) x (-F x_B) = (0, -0.52 F, 0) */
    ck_assert_double_eq_tol(L2[0], 0.0, 1e-20);
    ck_assert_double_eq_tol(L2[1], -0.52 * hand * p.mass_kg, 1e-12 * hand);
    ck_assert_double_eq_tol(L2[2], 0.0, 1e-20);
    /* 1/d^2, illumination scaling, no torque output requested */
    ck_assert_int_eq(amigo_env_srp(&p, s, 2.0 * p.au_m, 0.5, q, a, NULL), AMIGO_OK);
    ck_assert_double_eq_tol(amigo_v3_norm(a), hand / 8.0, 1e-12 * hand);
    ck_assert_int_eq(amigo_env_srp(&p, s, p.au_m, 0.0, q, a, L), AMIGO_OK);
    ck_assert(amigo_v3_norm(a) == 0.0 && amigo_v3_norm(L) == 0.0);
}
END_TEST

/* ---------------- gravity gradient ---------------- */

START_TEST(gravity_gradient_vs_brute_force)
{
    /* a cloud of 7 point masses with zero first moment */
    double m[7] = {0.2, 0.1, 0.15, 0.05, 0.3, 0.12, 0.14}, rho[7][3] = {{0.1, 0.02, -0.3}, {-0.2, 0.4, 0.1},
        {0.05, -0.15, 0.25}, {0.5, 0.1, 0.0}, {-0.1, -0.2, -0.05}, {0.0, 0.3, 0.35}, {-0.25, 0.05, 0.2}};
    double M = 0.0, c[3] = {0, 0, 0};
    for (int k = 0; k < 7; ++k) { M += m[k]; amigo_v3_axpy(c, c, m[k], rho[k]); }
    amigo_v3_scale(c, 1.0 / M, c);
    for (int k = 0; k < 7; ++k) amigo_v3_sub(rho[k], rho[k], c);
    /* body-frame inertia J = sum m (|rho|^2 I - rho rho^T), rho in B */
    double J[9] = {0};
    for (int k = 0; k < 7; ++k) {
        double rr = amigo_v3_dot(rho[k], rho[k]);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) J[3 * i + j] += m[k] * ((i == j ? rr : 0.0) - rho[k][i] * rho[k][j]);
    }
    /* field: degree-2 body; robot 5 km away (rho/r ~ 1e-4) */
    amigo_env_deg2 d = amigo_env_deg2_default();
    d.gm_m3s2 = 4.46e5;
    d.r_ref_m = 16e3;
    d.C20 = -0.05;
    d.C22 = 0.08;
    amigo_field f = amigo_env_deg2_field(&d);
    double rc[3] = {3e3, -2e3, 3.5e3};
    amigo_field_sample s;
    ck_assert_int_eq(amigo_field_eval(&f, rc, &s), AMIGO_OK);
    double q[4] = {0.2, -0.2, 0.3, 0.911}, dcm[9], L[3], Lb[3] = {0, 0, 0}, Lf[3] = {0, 0, 0}, Hm[9];
    amigo_q_normalize(q);
    amigo_q_to_dcm(dcm, q);
    amigo_sym6_to_m33(Hm, s.H_A_ps2);
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, s.H_A_ps2, q, L), AMIGO_OK);
    for (int k = 0; k < 7; ++k) {
        double rA[3], Hr[3], t[3], tB[3], rp[3];
        amigo_m33_mul_v3(rA, dcm, rho[k]);
        /* linear: m rho x H rho */
        amigo_m33_mul_v3(Hr, Hm, rA);
        amigo_v3_cross(t, rA, Hr);
        amigo_m33t_mul_v3(tB, dcm, t);
        amigo_v3_axpy(Lb, Lb, m[k], tB);
        /* full field: m rho x g(r + rho) */
        amigo_field_sample sp;
        amigo_v3_add(rp, rc, rA);
        ck_assert_int_eq(amigo_field_eval(&f, rp, &sp), AMIGO_OK);
        amigo_v3_cross(t, rA, sp.g_A_mps2);
        amigo_m33t_mul_v3(tB, dcm, t);
        amigo_v3_axpy(Lf, Lf, m[k], tB);
    }
    double mag = maxabs3(Lb);
    ck_assert(mag > 0.0);
    for (int i = 0; i < 3; ++i) {
        ck_assert_msg(fabs(L[i] - Lb[i]) <= 1e-12 * mag, "L[%d] %g vs brute %g", i, L[i], Lb[i]);
        ck_assert_msg(fabs(L[i] - Lf[i]) <= 1e-3 * mag, "L[%d] %g vs full-field %g", i, L[i], Lf[i]);
    }
    /* point-mass closed form 3 mu/r^3 rh x J rh (identity attitude) */
    amigo_env_pointmass pm = amigo_env_pointmass_default();
    pm.gm_m3s2 = 4.46e5;
    amigo_field fp = amigo_env_pointmass_field(&pm);
    ck_assert_int_eq(amigo_field_eval(&fp, rc, &s), AMIGO_OK);
    double qi[4] = {0, 0, 0, 1}, rn = amigo_v3_norm(rc), rh[3], Jr[3], Lc[3];
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, s.H_A_ps2, qi, L), AMIGO_OK);
    amigo_v3_scale(rh, 1.0 / rn, rc);
    amigo_m33_mul_v3(Jr, J, rh);
    amigo_v3_cross(Lc, rh, Jr);
    amigo_v3_scale(Lc, 3.0 * pm.gm_m3s2 / (rn * rn * rn), Lc);
    for (int i = 0; i < 3; ++i) ck_assert_double_eq_tol(L[i], Lc[i], 1e-12 * maxabs3(Lc));
}
END_TEST

/* ---------------- degree 2 of a mesh vs the polyhedron ---------------- */

START_TEST(deg2_of_mesh_vs_polygrav_far_field)
{
    amigo_shape sh;
    amigo_shape_load_opts lo = amigo_shape_load_opts_default();
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_shape_load(AMIGO_DATA_DIR "/shapes/eros_856v_1708f_km_basilisk.txt", &lo, &sh, &eb) >= 0, "%s", eb.msg);
    const double GM = 4.46275472004e5, Rb = 17e3;
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&sh, GM, &rho), AMIGO_OK);
    amigo_polygrav *g = NULL;
    ck_assert_int_eq(amigo_polygrav_create(&sh, rho, &g), AMIGO_OK);
    amigo_env_deg2 d;
    ck_assert_int_eq(amigo_env_deg2_from_shape(&sh, GM, 16e3, &d), AMIGO_OK);
    ck_assert(d.C22 > 0.0 && d.C20 < 0.0); /* an elongated body spinning about its short axis */
    amigo_field fd = amigo_env_deg2_field(&d), fp = amigo_polygrav_field(g);
    const double dirs[4][3] = {{1, 0, 0}, {0.3, 0.8, 0.52}, {-0.5, 0.5, -0.707}, {0.6, -0.6, 0.529}};
    double res1[4], part2max = 0.0;
    for (int k = 0; k < 4; ++k) {
        double u[3] = {dirs[k][0], dirs[k][1], dirs[k][2]}, res[2], part2[2];
        amigo_v3_normalize(u);
        for (int j = 0; j < 2; ++j) {
            double rr = (j == 0 ? 10.0 : 20.0) * Rb, x[3];
            amigo_v3_axpy(x, d.r_CO_A_m, rr, u);
            amigo_field_sample sp, sd;
            ck_assert_int_eq(amigo_field_eval(&fp, x, &sp), AMIGO_OK);
            ck_assert_int_eq(amigo_field_eval(&fd, x, &sd), AMIGO_OK);
            res[j] = fabs(sp.U_m2ps2 - sd.U_m2ps2);
            part2[j] = fabs(sd.U_m2ps2 - GM / rr);
        }
        double ratio = res[0] / res[1];
        fprintf(stderr, "deg2 vs polygrav dir %d: residual %.3g -> %.3g (ratio %.1f), degree-2 part %.3g\n", k, res[0],
                res[1], ratio, part2[1]);
        ck_assert_msg(ratio >= 12.0, "residual ratio %g (dir %d)", ratio, k);
        res1[k] = res[1];
        part2max = fmax(part2max, part2[1]);
    }
    /* against the size of the degree-2 part (its maximum over the directions: one of them is near a
       node of the degree-2 pattern) */
    for (int k = 0; k < 4; ++k)
        ck_assert_msg(res1[k] <= 0.05 * part2max, "residual %g vs degree-2 part %g (dir %d)", res1[k], part2max, k);
    amigo_env_deg2 bad;
    ck_assert_int_eq(amigo_env_deg2_from_shape(NULL, GM, 1.0, &bad), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_from_shape(&sh, GM, 1.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_from_shape(&sh, -1.0, 1.0, &bad), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_deg2_from_shape(&sh, GM, NAN, &bad), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_deg2_from_shape(&sh, GM, 0.0, &bad), AMIGO_ERR_RANGE);
    amigo_shape empty = {0, 0, NULL, NULL};
    ck_assert_int_lt(amigo_env_deg2_from_shape(&empty, GM, 1.0, &bad), 0); /* the shape functions' failure */
    amigo_polygrav_destroy(g);
    amigo_shape_free(&sh);
}
END_TEST

/* ---------------- Sun ---------------- */

START_TEST(sun_direction_rotates)
{
    amigo_env_sun_params p = amigo_env_sun_params_default();
    p.spin_rate_radps = 2.0 * AMIGO_PI / (5.27 * 3600.0);
    double s[3], d;
    ck_assert_int_eq(amigo_env_sun_direction(&p, 0.0, s, &d), AMIGO_OK);
    ck_assert_double_eq_tol(s[0], 1.0, 1e-15);
    ck_assert_double_eq_tol(d, 1.12 * 1.495978707e11, 1.0);
    /* a quarter turn later the asteroid's -y axis faces the Sun */
    ck_assert_int_eq(amigo_env_sun_direction(&p, 0.25 * 5.27 * 3600.0, s, NULL), AMIGO_OK);
    ck_assert_double_eq_tol(s[0], 0.0, 1e-15);
    ck_assert_double_eq_tol(s[1], -1.0, 1e-15);
    ck_assert_double_eq_tol(s[2], 0.0, 1e-15);
    /* general direction, theta0 */
    amigo_v3_set(p.s_sun_N, 0.6, 0.0, 0.8);
    p.theta0_rad = 0.3;
    ck_assert_int_eq(amigo_env_sun_direction(&p, 100.0, s, NULL), AMIGO_OK);
    double th = 0.3 + p.spin_rate_radps * 100.0;
    ck_assert_double_eq_tol(s[0], 0.6 * cos(th), 1e-15);
    ck_assert_double_eq_tol(s[1], -0.6 * sin(th), 1e-15);
    ck_assert_double_eq_tol(s[2], 0.8, 1e-15);
}
END_TEST

/* ---------------- negatives ---------------- */

START_TEST(negatives)
{
    double r[3] = {1e4, 0, 0}, nanv[3] = {NAN, 0, 0}, a[3], R;
    amigo_field_sample s;
    /* point mass */
    amigo_env_pointmass pm = amigo_env_pointmass_default(), pb;
    ck_assert_int_eq(amigo_env_pointmass_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_pointmass_validate(&pm), AMIGO_OK);
    pb = pm; pb.gm_m3s2 = 0.0;
    ck_assert_int_eq(amigo_env_pointmass_validate(&pb), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_pointmass_eval(&pb, r, &s), AMIGO_ERR_PARAM);
    pb = pm; pb.gm_m3s2 = NAN;
    ck_assert_int_eq(amigo_env_pointmass_validate(&pb), AMIGO_ERR_PARAM);
    pb = pm; pb.r_CO_A_m[1] = NAN;
    ck_assert_int_eq(amigo_env_pointmass_validate(&pb), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_pointmass_eval(NULL, r, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_pointmass_eval(&pm, NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_pointmass_eval(&pm, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_pointmass_eval(&pm, nanv, &s), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_pointmass_eval(&pm, pm.r_CO_A_m, &s), AMIGO_ERR_RANGE);
    amigo_field nf = {NULL, NULL};
    ck_assert_int_eq(amigo_field_eval(&nf, r, &s), AMIGO_ERR_NULL);

    /* degree 2 */
    amigo_env_deg2 d = amigo_env_deg2_default(), db;
    ck_assert_int_eq(amigo_env_deg2_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_validate(&d), AMIGO_OK);
    db = d; db.gm_m3s2 = -1.0;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_deg2_eval(&db, r, &s), AMIGO_ERR_PARAM);
    db = d; db.r_ref_m = 0.0;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    db = d; db.r_ref_m = INFINITY;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    db = d; db.S21 = NAN;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    db = d; db.r_CO_A_m[2] = NAN;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    db = d; db.include_central = 2;
    ck_assert_int_eq(amigo_env_deg2_validate(&db), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_deg2_eval(NULL, r, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_eval(&d, NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_eval(&d, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_deg2_eval(&d, nanv, &s), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_deg2_eval(&d, d.r_CO_A_m, &s), AMIGO_ERR_RANGE);

    /* paper */
    amigo_env_paper_deg2 p = amigo_env_paper_deg2_default(), pp;
    ck_assert_int_eq(amigo_env_paper_deg2_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&p), AMIGO_OK);
    pp = p; pp.gm_m3s2 = 0.0;
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&pp), AMIGO_ERR_PARAM);
    pp = p; pp.r_ref_m = -1.0;
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&pp), AMIGO_ERR_PARAM);
    pp = p; pp.C22 = NAN;
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&pp), AMIGO_ERR_PARAM);
    pp = p; pp.q_A[2] = NAN;
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&pp), AMIGO_ERR_PARAM);
    pp = p; amigo_v3_set(pp.q_A, 0.1, 1.0, 0.0);
    ck_assert_int_eq(amigo_env_paper_deg2_validate(&pp), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&pp, r, &R), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&pp, r, a), AMIGO_ERR_PARAM);
    double zero[3] = {0, 0, 0};
    ck_assert_int_eq(amigo_env_paper_deg2_potential(NULL, r, &R), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, NULL, &R), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, nanv, &R), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_paper_deg2_potential(&p, zero, &R), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(NULL, r, a), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, NULL, a), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, nanv, a), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_paper_deg2_accel(&p, zero, a), AMIGO_ERR_RANGE);

    /* SRP */
    amigo_env_srp_params sp = amigo_env_srp_params_default(), sb;
    double sun[3] = {1, 0, 0}, q[4] = {0, 0, 0, 1}, L[3], qn[4] = {0, 0, 0, 1.1}, qnan[4] = {0, 0, NAN, 1};
    ck_assert_int_eq(amigo_env_srp_params_validate(NULL), AMIGO_ERR_NULL);
    sb = sp; sb.P_1AU_Nm2 = -1;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    sb = sp; sb.au_m = 0;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    sb = sp; sb.area_m2 = NAN;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    sb = sp; sb.mass_kg = 0;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    sb = sp; sb.albedo = 1.5;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    sb = sp; sb.r_cp_B_m[0] = NAN;
    ck_assert_int_eq(amigo_env_srp_params_validate(&sb), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_srp(&sb, sun, 1e11, 1, q, a, L), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_srp(NULL, sun, 1e11, 1, q, a, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_srp(&sp, NULL, 1e11, 1, q, a, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, 1, NULL, a, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, 1, q, NULL, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_srp(&sp, nanv, 1e11, 1, q, a, L), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, NAN, 1, q, a, L), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, NAN, q, a, L), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, 1, qnan, a, L), AMIGO_ERR_NONFINITE);
    double sun2[3] = {2, 0, 0};
    ck_assert_int_eq(amigo_env_srp(&sp, sun2, 1e11, 1, q, a, L), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 0.0, 1, q, a, L), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, 1.5, q, a, L), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, -0.1, q, a, L), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_env_srp(&sp, sun, 1e11, 1, qn, a, L), AMIGO_ERR_RANGE);

    /* gravity gradient */
    double J[9] = {1, 0, 0, 0, 2, 0, 0, 0, 3}, H[6] = {1, 0, 0, 1, 0, -2};
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(NULL, H, q, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, NULL, q, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, NULL, L), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, q, NULL), AMIGO_ERR_NULL);
    J[4] = NAN;
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, q, L), AMIGO_ERR_NONFINITE);
    J[4] = 2;
    H[2] = INFINITY;
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, q, L), AMIGO_ERR_NONFINITE);
    H[2] = 0;
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, qnan, L), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_env_gravity_gradient_torque(J, H, qn, L), AMIGO_ERR_RANGE);

    /* Sun */
    amigo_env_sun_params su = amigo_env_sun_params_default(), sx;
    double sA[3];
    ck_assert_int_eq(amigo_env_sun_params_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_sun_params_validate(&su), AMIGO_OK);
    sx = su; amigo_v3_set(sx.s_sun_N, 1, 1, 0);
    ck_assert_int_eq(amigo_env_sun_params_validate(&sx), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_sun_direction(&sx, 0, sA, NULL), AMIGO_ERR_PARAM);
    sx = su; sx.d_sun_m = 0;
    ck_assert_int_eq(amigo_env_sun_params_validate(&sx), AMIGO_ERR_PARAM);
    sx = su; sx.spin_rate_radps = NAN;
    ck_assert_int_eq(amigo_env_sun_params_validate(&sx), AMIGO_ERR_PARAM);
    sx = su; sx.theta0_rad = INFINITY;
    ck_assert_int_eq(amigo_env_sun_params_validate(&sx), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_env_sun_direction(NULL, 0, sA, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_sun_direction(&su, 0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_env_sun_direction(&su, NAN, sA, NULL), AMIGO_ERR_NONFINITE);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("env");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, pointmass_field);
    tcase_add_test(tc, deg2_field_fd_and_closed_forms);
    tcase_add_test(tc, paper_eq18_equals_deg2_field);
    tcase_add_test(tc, paper_eq31_corrected_matches_fd_of_eq18);
    tcase_add_test(tc, srp_magnitude_direction_torque);
    tcase_add_test(tc, gravity_gradient_vs_brute_force);
    tcase_add_test(tc, deg2_of_mesh_vs_polygrav_far_field);
    tcase_add_test(tc, sun_direction_rotates);
    tcase_add_test(tc, negatives);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
