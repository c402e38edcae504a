/* Unit tests of orbit.h (rotating-frame point mass, Jacobi integral, STM, propagator).
 *
 * References and tolerances:
 * - Rotating vs inertial: the same orbit integrated in the inertial frame (no Coriolis or centrifugal
 *   terms; gravity g_A evaluated at the rotated point and rotated back) with RK4 at a small step, then
 *   rotated into A. Independent formulation and method; both errors are ~1e-9 relative at these
 *   settings, so positions must agree to 1e-7 relative of the orbit radius (a sign slip in either
 *   apparent force gives O(1) differences within one spin period).
 * - Jacobi integral: conserved exactly by eq 1 without extra accelerations; CVODE Adams at
 *   rtol 1e-12 keeps the drift below 1e-10 relative over a 10 h arc (issue 4 requirement).
 * - Variational matrix A against central differences of amigo_orbit_accel (step 1e-3 m / 1e-6 m/s
 *   on a km-scale orbit: truncation ~1e-12 relative, rounding ~1e-10): 1e-7 relative of max|A| block.
 * - STM from the 42-state variational equations against central differences of the flow (perturb
 *   each initial component, integrate at rtol 1e-12): FD truncation ~(delta/L)^2 ~ 1e-8, integration
 *   noise ~ rtol/delta; bound 1e-5 relative to the largest Phi entry of each column block.
 * - Impact: radial free fall onto a sphere in a non-rotating point-mass field, closed-form fall time
 *   t = sqrt(r0^3/(2 GM)) [sqrt(x (1 - x)) + acos(sqrt(x))], x = R/r0; the root is located to
 *   <= 1e-6 s by CVODE (rtol 1e-12) and RK4 (h = 1 s: error ~h^4 * derivatives, 1e-8 s).
 * Negative statuses of every public function are exercised.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/env.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

/* An Eros-like point mass (GM of the 856-vertex model's body) with a CoM offset from the file origin. */
static const double GM = 4.46275472004e5;
static const double PERIOD = 5.27 * 3600.0;

static amigo_env_pointmass pm_default(void)
{
    amigo_env_pointmass pm = amigo_env_pointmass_default();
    pm.gm_m3s2 = GM;
    amigo_v3_set(pm.r_CO_A_m, 120.0, -80.0, 40.0);
    return pm;
}

static amigo_orbit_params orbit_params(const amigo_env_pointmass *pm)
{
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_env_pointmass_field(pm);
    ck_assert_int_eq(amigo_orbit_spin_from_period(PERIOD, p.omega_AN_A_radps), AMIGO_OK);
    amigo_v3_copy(p.r_CO_A_m, pm->r_CO_A_m);
    return p;
}

/* ---------------- inertial reference integration ---------------- */

typedef struct { const amigo_orbit_params *p; } inertial_ctx;

/* inertial state x_N (relative to C), N coincides with A at t = 0 and A turns by w t about z */
static void inertial_rhs(const amigo_orbit_params *p, double t, const double y[6], double yd[6])
{
    double th = p->omega_AN_A_radps[2] * t, c = cos(th), s = sin(th);
    double rA[3] = {c * y[0] + s * y[1] + p->r_CO_A_m[0], -s * y[0] + c * y[1] + p->r_CO_A_m[1], y[2] + p->r_CO_A_m[2]};
    amigo_field_sample smp;
    ck_assert_int_eq(amigo_field_eval(&p->field, rA, &smp), AMIGO_OK);
    const double *g = smp.g_A_mps2;
    yd[0] = y[3];
    yd[1] = y[4];
    yd[2] = y[5];
    yd[3] = c * g[0] - s * g[1];
    yd[4] = s * g[0] + c * g[1];
    yd[5] = g[2];
}

static void inertial_rk4(const amigo_orbit_params *p, double y[6], double t0, double t1, double h)
{
    int n = (int)ceil((t1 - t0) / h - 1e-9);
    double hh = (t1 - t0) / n, t = t0;
    for (int k = 0; k < n; ++k) {
        double k1[6], k2[6], k3[6], k4[6], yt[6];
        inertial_rhs(p, t, y, k1);
        for (int i = 0; i < 6; ++i) yt[i] = y[i] + 0.5 * hh * k1[i];
        inertial_rhs(p, t + 0.5 * hh, yt, k2);
        for (int i = 0; i < 6; ++i) yt[i] = y[i] + 0.5 * hh * k2[i];
        inertial_rhs(p, t + 0.5 * hh, yt, k3);
        for (int i = 0; i < 6; ++i) yt[i] = y[i] + hh * k3[i];
        inertial_rhs(p, t + hh, yt, k4);
        for (int i = 0; i < 6; ++i) y[i] += hh / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        t += hh;
    }
}

/* A state -> N state (relative to C) at time t, and back */
static void a_to_n(const amigo_orbit_params *p, double t, const double r[3], const double v[3], double y[6])
{
    double rho[3], wxr[3], vi[3];
    amigo_v3_sub(rho, r, p->r_CO_A_m);
    amigo_v3_cross(wxr, p->omega_AN_A_radps, rho);
    amigo_v3_add(vi, v, wxr);
    double th = p->omega_AN_A_radps[2] * t, c = cos(th), s = sin(th);
    y[0] = c * rho[0] - s * rho[1];
    y[1] = s * rho[0] + c * rho[1];
    y[2] = rho[2];
    y[3] = c * vi[0] - s * vi[1];
    y[4] = s * vi[0] + c * vi[1];
    y[5] = vi[2];
}

/* Compare the rotating-frame propagation of (r0, v0) over t_end with the inertial RK4 one. */
static double rotating_vs_inertial(const amigo_orbit_params *p, const double r0[3], const double v0[3], double t_end,
                                   double h_inertial, int n_check)
{
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.rtol = 1e-12;
    o.atol = 1e-9;
    amigo_orbit_prop *pr = NULL;
    ck_assert_int_eq(amigo_orbit_prop_create(p, &o, &pr), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0.0, r0, v0), AMIGO_OK);
    double yN[6], t = 0.0, worst = 0.0;
    a_to_n(p, 0.0, r0, v0, yN);
    double scale = amigo_v3_norm(yN);
    for (int k = 1; k <= n_check; ++k) {
        double tk = t_end * k / n_check, r[3], v[3], tr, yA[6];
        ck_assert_int_eq(amigo_orbit_prop_advance(pr, tk, &tr, r, v, NULL), AMIGO_OK);
        inertial_rk4(p, yN, t, tk, h_inertial);
        t = tk;
        a_to_n(p, tk, r, v, yA);
        for (int i = 0; i < 3; ++i) worst = fmax(worst, fabs(yA[i] - yN[i]) / scale);
    }
    amigo_orbit_prop_destroy(pr);
    return worst;
}

START_TEST(rotating_frame_matches_inertial_point_mass)
{
    amigo_env_pointmass pm = pm_default();
    amigo_orbit_params p = orbit_params(&pm);
    /* eccentric, inclined orbit about the CoM, seen from the rotating frame */
    double r0[3] = {pm.r_CO_A_m[0] + 35e3, pm.r_CO_A_m[1], pm.r_CO_A_m[2] + 5e3};
    double vc = sqrt(GM / 35.4e3) * 1.1, vi[3] = {0.0, vc * 0.95, vc * 0.3}, rho[3], wxr[3], v0[3];
    amigo_v3_sub(rho, r0, pm.r_CO_A_m);
    amigo_v3_cross(wxr, p.omega_AN_A_radps, rho);
    amigo_v3_sub(v0, vi, wxr);
    double err = rotating_vs_inertial(&p, r0, v0, 2.0 * 86400.0, 20.0, 24);
    fprintf(stderr, "rotating vs inertial (point mass, 2 d): %.3g relative\n", err);
    ck_assert_msg(err <= 1e-7, "rotating vs inertial: %g relative", err);
}
END_TEST

START_TEST(jacobi_drift_point_mass_10h)
{
    amigo_env_pointmass pm = pm_default();
    amigo_orbit_params p = orbit_params(&pm);
    double r0[3] = {pm.r_CO_A_m[0] + 20e3, pm.r_CO_A_m[1] + 3e3, pm.r_CO_A_m[2] + 1e3}, v0[3] = {0.5, 1.2, 0.3};
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.rtol = 1e-12;
    o.atol = 1e-12;
    amigo_orbit_prop *pr = NULL;
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &o, &pr), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0.0, r0, v0), AMIGO_OK);
    double C0, C, worst = 0.0;
    ck_assert_int_eq(amigo_orbit_jacobi(&p, r0, v0, &C0), AMIGO_OK);
    for (int k = 1; k <= 100; ++k) {
        double r[3], v[3], t;
        ck_assert_int_eq(amigo_orbit_prop_advance(pr, 360.0 * k, &t, r, v, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_orbit_jacobi(&p, r, v, &C), AMIGO_OK);
        worst = fmax(worst, fabs(C - C0));
    }
    amigo_orbit_prop_destroy(pr);
    fprintf(stderr, "Jacobi drift (point mass, 10 h, rtol 1e-12): %.3g relative\n", worst / fabs(C0));
    ck_assert_msg(worst <= 1e-10 * fabs(C0), "Jacobi drift %g of %g", worst, C0);
}
END_TEST

START_TEST(variational_matrix_matches_fd_of_accel)
{
    amigo_env_deg2 d2 = amigo_env_deg2_default();
    d2.gm_m3s2 = GM;
    d2.r_ref_m = 16e3;
    d2.C20 = -0.05;
    d2.C22 = 0.03;
    d2.S21 = 0.004;
    amigo_v3_set(d2.r_CO_A_m, 10.0, 20.0, -5.0);
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_env_deg2_field(&d2);
    amigo_v3_set(p.omega_AN_A_radps, 1e-4, -2e-4, 3.3e-4); /* general axis: the formula is general */
    amigo_v3_copy(p.r_CO_A_m, d2.r_CO_A_m);
    double r[3] = {21e3, -9e3, 6e3}, v[3] = {1.0, -2.0, 0.5}, A[36], a[3];
    amigo_field_sample smp;
    ck_assert_int_eq(amigo_orbit_accel(&p, 0.0, r, v, a, &smp), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_variational_matrix(&p, smp.H_A_ps2, A), AMIGO_OK);
    for (int j = 0; j < 6; ++j) {
        double del = j < 3 ? 1e-3 : 1e-6, rp[3], vp[3], rm[3], vm[3], ap[3], am[3];
        amigo_v3_copy(rp, r); amigo_v3_copy(rm, r); amigo_v3_copy(vp, v); amigo_v3_copy(vm, v);
        if (j < 3) { rp[j] += del; rm[j] -= del; } else { vp[j - 3] += del; vm[j - 3] -= del; }
        ck_assert_int_eq(amigo_orbit_accel(&p, 0.0, rp, vp, ap, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_orbit_accel(&p, 0.0, rm, vm, am, NULL), AMIGO_OK);
        double blk = 0.0;
        for (int i = 0; i < 3; ++i) blk = fmax(blk, fabs(A[6 * (3 + i) + (j < 3 ? 0 : 3) + i]));
        for (int i = 0; i < 3; ++i) blk = fmax(blk, fabs(A[6 * (3 + i) + j]));
        for (int i = 0; i < 3; ++i) {
            double fd = (ap[i] - am[i]) / (2.0 * del);
            ck_assert_msg(fabs(fd - A[6 * (3 + i) + j]) <= 1e-7 * blk + 1e-20, "A[%d][%d] %g vs fd %g", 3 + i, j,
                          A[6 * (3 + i) + j], fd);
            /* upper rows: dr/dt = v */
            ck_assert(A[6 * i + j] == (j == 3 + i ? 1.0 : 0.0));
        }
    }
}
END_TEST

START_TEST(stm_matches_fd_of_flow)
{
    amigo_env_deg2 d2 = amigo_env_deg2_default();
    d2.gm_m3s2 = GM;
    d2.r_ref_m = 16e3;
    d2.C20 = -0.05;
    d2.C22 = 0.03;
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_env_deg2_field(&d2);
    ck_assert_int_eq(amigo_orbit_spin_from_period(PERIOD, p.omega_AN_A_radps), AMIGO_OK);
    double r0[3] = {30e3, 2e3, 4e3}, v0[3] = {-0.3, 0.9, 0.2}, T = 4.0 * 3600.0;
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.rtol = 1e-12;
    o.atol = 1e-10;
    o.with_stm = 1;
    double t, r[3], v[3], Phi[36];
    int imp = -1;
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, r0, v0, T, &t, r, v, Phi, &imp), AMIGO_OK);
    ck_assert_int_eq(imp, 0);
    o.with_stm = 0;
    for (int j = 0; j < 6; ++j) {
        double del = j < 3 ? 1.0 : 1e-4, col[6], blk[2] = {0.0, 0.0};
        double rp[3], vp[3], rm[3], vm[3], yp[6], ym[6];
        amigo_v3_copy(rp, r0); amigo_v3_copy(rm, r0); amigo_v3_copy(vp, v0); amigo_v3_copy(vm, v0);
        if (j < 3) { rp[j] += del; rm[j] -= del; } else { vp[j - 3] += del; vm[j - 3] -= del; }
        ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, rp, vp, T, &t, yp, yp + 3, NULL, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, rm, vm, T, &t, ym, ym + 3, NULL, NULL), AMIGO_OK);
        for (int i = 0; i < 6; ++i) {
            col[i] = (yp[i] - ym[i]) / (2.0 * del);
            blk[i / 3] = fmax(blk[i / 3], fabs(Phi[6 * i + j]));
        }
        for (int i = 0; i < 6; ++i)
            ck_assert_msg(fabs(col[i] - Phi[6 * i + j]) <= 1e-5 * blk[i / 3], "Phi[%d][%d] %g vs fd %g", i, j,
                          Phi[6 * i + j], col[i]);
    }
}
END_TEST

/* ---------------- Eros: polyhedral gravity ---------------- */

typedef struct {
    amigo_shape s;
    amigo_polygrav *g;
    amigo_shape_massprops mp;
} eros_model;

static void eros_load(eros_model *e)
{
    amigo_shape_load_opts lo = amigo_shape_load_opts_default(); /* km, one-based */
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_load(AMIGO_DATA_DIR "/shapes/eros_856v_1708f_km_basilisk.txt", &lo, &e->s, &eb);
    ck_assert_msg(st >= 0, "eros: %s", eb.msg);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&e->s, GM, &rho), AMIGO_OK);
    ck_assert_int_eq(amigo_shape_massprops_compute(&e->s, rho, &e->mp), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_create(&e->s, rho, &e->g), AMIGO_OK);
}
static void eros_free(eros_model *e)
{
    amigo_polygrav_destroy(e->g);
    amigo_shape_free(&e->s);
}
static amigo_orbit_params eros_params(const eros_model *e)
{
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_polygrav_field(e->g);
    ck_assert_int_eq(amigo_orbit_spin_from_period(PERIOD, p.omega_AN_A_radps), AMIGO_OK);
    amigo_v3_copy(p.r_CO_A_m, e->mp.com_PO_A_m);
    return p;
}

/* Eros (856 vertices, 1708 faces, GM 4.46275472004e5, P 5.27 h): a 30 km near-circular, inclined
 * orbit integrated in the rotating frame (CVODE Adams, rtol 1e-12) against the inertial RK4
 * integration at h = 10 s (orbital period ~13.6 h: (n h)^4 ~ 2e-12, so RK4's global error is ~1e-9
 * relative after a day). Bound 1e-7 of the radius = 3 mm at 30 km: a missing or wrong apparent force,
 * a wrong spin axis point (CoM vs file origin) or a wrong rotation sense gives km. */
START_TEST(rotating_frame_orbit_about_eros)
{
    eros_model e;
    eros_load(&e);
    amigo_orbit_params p = eros_params(&e);
    const double *c = e.mp.com_PO_A_m;
    double r0[3] = {c[0] + 3e4, c[1], c[2] + 2e3}, vc = sqrt(GM / 3e4), vi[3] = {0.0, vc * 0.97, vc * 0.2};
    double rho[3], wxr[3], v0[3];
    amigo_v3_sub(rho, r0, c);
    amigo_v3_cross(wxr, p.omega_AN_A_radps, rho);
    amigo_v3_sub(v0, vi, wxr);
    double err = rotating_vs_inertial(&p, r0, v0, 86400.0, 10.0, 12);
    fprintf(stderr, "Eros rotating vs inertial (1 d): %.3g relative\n", err);
    ck_assert_msg(err <= 1e-7, "Eros rotating vs inertial: %g relative", err);
    eros_free(&e);
}
END_TEST

/* Jacobi integral over a 10 h ballistic arc in the polyhedral field of Eros (issue 4: <= 1e-10
 * relative at tight tolerance). On this strongly perturbed retrograde arc at ~20-25 km CVODE Adams
 * measured 6.5e-9 (rtol 1e-10), 2.0e-9 (1e-11), 9.3e-11 (1e-12), 9.7e-11 (1e-13), 8.9e-12 (1e-14):
 * at 1e-12 the drift sits at the bound, too close for a robust test, so CVODE runs at rtol 1e-14
 * (still above its roundoff floor). RK4, the paper's method, at h = 5 s measured 6.3e-12.
 * Both must stay <= 1e-10. */
static double eros_jacobi_drift(const amigo_orbit_params *p, const double *c, amigo_ode_method m, double tol_or_h)
{
    double r0[3] = {c[0] + 5e3, c[1] + 2.4e4, c[2] + 3e3}, vi[3] = {4.0, -0.84, 0.4}, rho[3], wxr[3], v0[3];
    amigo_v3_sub(rho, r0, c);
    amigo_v3_cross(wxr, p->omega_AN_A_radps, rho);
    amigo_v3_sub(v0, vi, wxr);
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.method = m;
    if (m == AMIGO_ODE_RK4) o.h_s = tol_or_h;
    else o.rtol = tol_or_h;
    o.atol = 1e-12;
    amigo_orbit_prop *pr = NULL;
    ck_assert_int_eq(amigo_orbit_prop_create(p, &o, &pr), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0.0, r0, v0), AMIGO_OK);
    double C0, C, worst = 0.0, rmin = 1e30;
    ck_assert_int_eq(amigo_orbit_jacobi(p, r0, v0, &C0), AMIGO_OK);
    for (int k = 1; k <= 60; ++k) {
        double r[3], v[3], t, d[3];
        ck_assert_int_eq(amigo_orbit_prop_advance(pr, 600.0 * k, &t, r, v, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_orbit_jacobi(p, r, v, &C), AMIGO_OK);
        worst = fmax(worst, fabs(C - C0));
        amigo_v3_sub(d, r, c);
        rmin = fmin(rmin, amigo_v3_norm(d));
    }
    amigo_orbit_prop_destroy(pr);
    ck_assert(rmin > 1.8e4); /* the arc stays clear of the body (Eros' long semi-axis ~17 km) */
    return worst / fabs(C0);
}

START_TEST(jacobi_drift_eros_polyhedron_10h)
{
    eros_model e;
    eros_load(&e);
    amigo_orbit_params p = eros_params(&e);
    double da = eros_jacobi_drift(&p, e.mp.com_PO_A_m, AMIGO_ODE_CVODE_ADAMS, 1e-14);
    double dr = eros_jacobi_drift(&p, e.mp.com_PO_A_m, AMIGO_ODE_RK4, 5.0);
    fprintf(stderr, "Jacobi drift (Eros polyhedron, 10 h): Adams rtol 1e-14 %.3g, RK4 h 5 s %.3g relative\n", da, dr);
    ck_assert_msg(da <= 1e-10, "Adams Jacobi drift %g", da);
    ck_assert_msg(dr <= 1e-10, "RK4 Jacobi drift %g", dr);
    eros_free(&e);
}
END_TEST

/* Jacobi integral over a 10 h hop-like arc near Itokawa (coarse 1622-face mesh, GM 2.34268,
 * P 12.132 h): polar, 450 m over the pole at 0.072 m/s, CVODE Adams at rtol 1e-12 with the BVH
 * altitude as impact root (the arc must not touch the surface). Measured 1.6e-11; bound 1e-10. */
static amigo_status bvh_altitude(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

START_TEST(jacobi_drift_itokawa_coarse_10h_rtol_1e12)
{
    const amigo_body_info *b = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(b);
    amigo_shape sh;
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_body_load_shape(b, NULL, &sh, &eb) >= 0, "%s", eb.msg);
    double rho;
    amigo_shape_massprops mp;
    amigo_polygrav *g = NULL;
    amigo_bvh *bvh = NULL;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&sh, b->gm_m3s2, &rho), AMIGO_OK);
    ck_assert_int_eq(amigo_shape_massprops_compute(&sh, rho, &mp), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_create(&sh, rho, &g), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_create(&sh, &bvh), AMIGO_OK);
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_polygrav_field(g);
    ck_assert_int_eq(amigo_orbit_spin_from_period(b->period_s, p.omega_AN_A_radps), AMIGO_OK);
    amigo_v3_copy(p.r_CO_A_m, mp.com_PO_A_m);
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.rtol = 1e-12;
    o.atol = 1e-14;
    o.altitude = bvh_altitude;
    o.altitude_ctx = bvh;
    amigo_orbit_prop *pr = NULL;
    double r0[3] = {0.0, 0.0, 450.0}, v0[3] = {0.072, 0.0, 0.0}, C0, C, worst = 0.0;
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &o, &pr), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0.0, r0, v0), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, r0, v0, &C0), AMIGO_OK);
    for (int k = 1; k <= 60; ++k) {
        double r[3], v[3], t;
        ck_assert_int_eq(amigo_orbit_prop_advance(pr, 600.0 * k, &t, r, v, NULL), AMIGO_OK); /* no impact */
        ck_assert_int_eq(amigo_orbit_jacobi(&p, r, v, &C), AMIGO_OK);
        worst = fmax(worst, fabs(C - C0));
    }
    fprintf(stderr, "Jacobi drift (Itokawa 1622 faces, 10 h, rtol 1e-12): %.3g relative\n", worst / fabs(C0));
    ck_assert_msg(worst <= 1e-10 * fabs(C0), "Jacobi drift %g of %g", worst, C0);
    amigo_orbit_prop_destroy(pr);
    amigo_bvh_destroy(bvh);
    amigo_polygrav_destroy(g);
    amigo_shape_free(&sh);
}
END_TEST

static amigo_status eros_altitude(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

/* Impact on the Eros mesh (signed distance from the BVH as the root function): released at rest in
 * the rotating frame 2 km above the surface. Both methods stop on the surface (|altitude| <= 1e-6 m,
 * the root located to a few ulp of time), moving inward, and agree on the impact time to 1e-3 s
 * (RK4 h = 1 s over a ~1 h fall: global error ~1e-8 relative). */
START_TEST(impact_on_eros_mesh)
{
    eros_model e;
    eros_load(&e);
    amigo_orbit_params p = eros_params(&e);
    amigo_bvh *b = NULL;
    ck_assert_int_eq(amigo_bvh_create(&e.s, &b), AMIGO_OK);
    amigo_surface_point sp;
    double probe[3] = {0.0, 0.0, 3e4};
    ck_assert_int_eq(amigo_surface_closest(b, probe, &sp), AMIGO_OK);
    double r0[3], v0[3] = {0, 0, 0}, t[2], r[3], v[3];
    amigo_v3_axpy(r0, sp.p_PO_A_m, 2e3, sp.n_A);
    for (int m = 0; m < 2; ++m) {
        amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
        o.method = m == 0 ? AMIGO_ODE_CVODE_ADAMS : AMIGO_ODE_RK4;
        o.h_s = m == 0 ? 0.0 : 1.0;
        o.rtol = 1e-12;
        o.atol = 1e-12;
        o.altitude = eros_altitude;
        o.altitude_ctx = b;
        int imp = 0;
        ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, r0, v0, 1e6, &t[m], r, v, NULL, &imp), AMIGO_INFO_EVENT);
        ck_assert_int_eq(imp, 1);
        amigo_surface_point q;
        ck_assert_int_eq(amigo_surface_closest(b, r, &q), AMIGO_OK);
        ck_assert_msg(fabs(q.signed_distance_m) <= 1e-6, "altitude at impact %g", q.signed_distance_m);
        ck_assert(amigo_v3_dot(v, q.n_A) < 0.0);
    }
    fprintf(stderr, "Eros impact time: CVODE %.9f s, RK4 %.9f s\n", t[0], t[1]);
    ck_assert_double_eq_tol(t[0], t[1], 1e-3);
    amigo_bvh_destroy(b);
    eros_free(&e);
}
END_TEST

/* ---------------- impact ---------------- */

static void check_fall(amigo_ode_method m, double h)
{
    amigo_env_pointmass pm = amigo_env_pointmass_default();
    pm.gm_m3s2 = GM;
    amigo_orbit_params p = amigo_orbit_params_default();
    p.field = amigo_env_pointmass_field(&pm);
    const double R = 8e3, r0v = 12e3, sphere[4] = {0.0, 0.0, 0.0, R};
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.method = m;
    o.h_s = h;
    o.rtol = 1e-12;
    o.atol = 1e-9;
    o.altitude = amigo_orbit_altitude_sphere;
    o.altitude_ctx = sphere;
    double r0[3] = {r0v / sqrt(3.0), r0v / sqrt(3.0), r0v / sqrt(3.0)}, v0[3] = {0, 0, 0}, t, r[3], v[3];
    int imp = 0;
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, r0, v0, 1e6, &t, r, v, NULL, &imp), AMIGO_INFO_EVENT);
    ck_assert_int_eq(imp, 1);
    double x = R / r0v, tf = sqrt(r0v * r0v * r0v / (2.0 * GM)) * (sqrt(x * (1.0 - x)) + acos(sqrt(x)));
    fprintf(stderr, "fall time error (method %d): %.3g s of %.6g s\n", (int)m, t - tf, tf);
    ck_assert_msg(fabs(t - tf) <= 1e-6, "fall time %.12g vs %.12g", t, tf);
    ck_assert_double_eq_tol(amigo_v3_norm(r), R, 1e-6);
    double vimp = sqrt(2.0 * GM * (1.0 / R - 1.0 / r0v));
    ck_assert_double_eq_tol(amigo_v3_norm(v), vimp, 1e-9 * vimp + 1e-9);
    /* starting below the surface, the upward crossing is passed over; the orbit never comes back down
       within t_end, so it ends at t_end */
    double rin[3] = {R - 1.0, 0.0, 0.0}, vout[3] = {5.0, 0.0, 0.0};
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0.0, rin, vout, 100.0, &t, r, v, NULL, &imp), AMIGO_OK);
    ck_assert_int_eq(imp, 0);
    ck_assert(t == 100.0);
}

START_TEST(impact_on_sphere_closed_form)
{
    check_fall(AMIGO_ODE_CVODE_ADAMS, 0.0);
    check_fall(AMIGO_ODE_RK4, 1.0);
}
END_TEST

/* ---------------- negatives ---------------- */

static amigo_status bad_extra(void *u, double t, const double r[3], const double v[3], double a[3])
{
    (void)u; (void)t; (void)r; (void)v;
    a[0] = a[1] = a[2] = 0.0;
    return AMIGO_ERR_RANGE;
}
static amigo_status nan_extra(void *u, double t, const double r[3], const double v[3], double a[3])
{
    (void)u; (void)t; (void)r; (void)v;
    a[0] = NAN; a[1] = a[2] = 0.0;
    return AMIGO_OK;
}
static amigo_status const_extra(void *u, double t, const double r[3], const double v[3], double a[3])
{
    (void)t; (void)r; (void)v;
    amigo_v3_copy(a, (const double *)u);
    return AMIGO_OK;
}
/* the point-mass field, failing beyond y = 5 km (ctx: the point mass) */
static amigo_status failing_field(const void *ctx, const double r[3], amigo_field_sample *out)
{
    if (r[1] > 5e3) return AMIGO_ERR_RANGE;
    return amigo_env_pointmass_eval(ctx, r, out);
}
static amigo_status bad_alt(const void *c, const double r[3], double *h)
{
    (void)c; (void)r; (void)h;
    return AMIGO_ERR_RANGE;
}

START_TEST(negatives)
{
    amigo_env_pointmass pm = pm_default();
    amigo_orbit_params p = orbit_params(&pm), q;
    double r[3] = {30e3, 0, 0}, v[3] = {0, 1, 0}, a[3] = {7, 7, 7}, C = 7, A[36], H[6] = {0}, nanv[3] = {NAN, 0, 0};
    double w[3];
    ck_assert_int_eq(amigo_orbit_params_validate(NULL), AMIGO_ERR_NULL);
    q = amigo_orbit_params_default();
    ck_assert_int_eq(amigo_orbit_params_validate(&q), AMIGO_ERR_NULL);
    q = p; q.omega_AN_A_radps[1] = NAN;
    ck_assert_int_eq(amigo_orbit_params_validate(&q), AMIGO_ERR_PARAM);
    q = p; q.r_CO_A_m[0] = INFINITY;
    ck_assert_int_eq(amigo_orbit_params_validate(&q), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_orbit_spin_from_period(0.0, w), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_orbit_spin_from_period(NAN, w), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_orbit_spin_from_period(10.0, NULL), AMIGO_ERR_NULL);

    ck_assert_int_eq(amigo_orbit_accel(NULL, 0, r, v, a, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, NULL, v, a, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, r, NULL, a, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, r, v, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_accel(&p, NAN, r, v, a, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, nanv, v, a, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, r, nanv, a, NULL), AMIGO_ERR_NONFINITE);
    q = p; q.omega_AN_A_radps[0] = NAN;
    ck_assert_int_eq(amigo_orbit_accel(&q, 0, r, v, a, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, pm.r_CO_A_m, v, a, NULL), AMIGO_ERR_RANGE); /* field failure */
    q = p; q.extra = bad_extra;
    ck_assert_int_eq(amigo_orbit_accel(&q, 0, r, v, a, NULL), AMIGO_ERR_RANGE);
    q = p; q.extra = nan_extra;
    ck_assert_int_eq(amigo_orbit_accel(&q, 0, r, v, a, NULL), AMIGO_ERR_NONFINITE);
    ck_assert(a[0] == 7 && a[1] == 7 && a[2] == 7);
    /* extra adds */
    double a0[3], a1[3], ex[3] = {1e-6, -2e-6, 3e-6};
    q = p; q.extra = const_extra; q.extra_user = ex;
    ck_assert_int_eq(amigo_orbit_accel(&p, 0, r, v, a0, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_accel(&q, 0, r, v, a1, NULL), AMIGO_OK);
    for (int i = 0; i < 3; ++i) ck_assert_double_eq_tol(a1[i] - a0[i], ex[i], 1e-18);

    ck_assert_int_eq(amigo_orbit_jacobi(NULL, r, v, &C), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, NULL, v, &C), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, r, NULL, &C), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, r, v, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, nanv, v, &C), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, r, nanv, &C), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_jacobi(&p, pm.r_CO_A_m, v, &C), AMIGO_ERR_RANGE);
    q = p; q.r_CO_A_m[2] = NAN;
    ck_assert_int_eq(amigo_orbit_jacobi(&q, r, v, &C), AMIGO_ERR_PARAM);
    ck_assert(C == 7);

    ck_assert_int_eq(amigo_orbit_variational_matrix(NULL, H, A), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_variational_matrix(&p, NULL, A), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_variational_matrix(&p, H, NULL), AMIGO_ERR_NULL);
    H[3] = NAN;
    ck_assert_int_eq(amigo_orbit_variational_matrix(&p, H, A), AMIGO_ERR_NONFINITE);
    H[3] = 0.0;
    q = p; q.omega_AN_A_radps[2] = NAN;
    ck_assert_int_eq(amigo_orbit_variational_matrix(&q, H, A), AMIGO_ERR_NONFINITE);

    double y[AMIGO_ORBIT_N_STM] = {0}, yd[AMIGO_ORBIT_N_STM];
    amigo_v3_copy(y, r);
    ck_assert_int_eq(amigo_orbit_rhs(0, y, yd, NULL), -1);
    ck_assert_int_eq(amigo_orbit_rhs(0, NULL, yd, &p), -1);
    ck_assert_int_eq(amigo_orbit_rhs(0, y, NULL, &p), -1);
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, y, yd, NULL), -1);
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, NULL, yd, &p), -1);
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, y, NULL, &p), -1);
    ck_assert_int_eq(amigo_orbit_rhs(0, y, yd, &p), 0);
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, y, yd, &p), 0);
    y[40] = NAN;
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, y, yd, &p), -1);
    y[1] = NAN;
    ck_assert_int_eq(amigo_orbit_rhs(0, y, yd, &p), -1);
    amigo_v3_copy(y, pm.r_CO_A_m);
    y[40] = 0.0;
    ck_assert_int_eq(amigo_orbit_rhs(0, y, yd, &p), -1);
    ck_assert_int_eq(amigo_orbit_rhs_stm(0, y, yd, &p), -1);

    double sph[4] = {0, 0, 0, 1}, h;
    ck_assert_int_eq(amigo_orbit_altitude_sphere(NULL, r, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_altitude_sphere(sph, NULL, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_altitude_sphere(sph, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_altitude_sphere(sph, nanv, &h), AMIGO_ERR_NONFINITE);

    /* options and propagator */
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default(), oo;
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(&o), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(NULL), AMIGO_ERR_NULL);
    oo = o; oo.rtol = 0.0;
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(&oo), AMIGO_ERR_PARAM);
    oo = o; oo.impact_altitude_m = NAN;
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(&oo), AMIGO_ERR_PARAM);
    oo = o; oo.with_stm = 2;
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(&oo), AMIGO_ERR_PARAM);
    oo = o; oo.method = AMIGO_ODE_RK4; oo.h_s = 0.0;
    ck_assert_int_eq(amigo_orbit_prop_opts_validate(&oo), AMIGO_ERR_PARAM);

    amigo_orbit_prop *pr = NULL;
    ck_assert_int_eq(amigo_orbit_prop_create(NULL, &o, &pr), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_create(&p, NULL, &pr), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &o, NULL), AMIGO_ERR_NULL);
    q = amigo_orbit_params_default();
    ck_assert_int_eq(amigo_orbit_prop_create(&q, &o, &pr), AMIGO_ERR_NULL);
    oo = o; oo.atol = -1;
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &oo, &pr), AMIGO_ERR_PARAM);
    ck_assert(pr == NULL);
    amigo_orbit_prop_destroy(NULL);
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &o, &pr), AMIGO_OK);
    double t = 7, rr[3], vv[3], F[36];
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, rr, vv, NULL), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_orbit_prop_reset(NULL, 0, r, v), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, NULL, v), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, NAN, r, v), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, nanv, v), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, r, nanv), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, r, v), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_advance(NULL, 10.0, &t, rr, vv, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, NULL, rr, vv, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, NULL, vv, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, rr, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, NAN, &t, rr, vv, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, rr, vv, F), AMIGO_ERR_STATE); /* no STM */
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, rr, vv, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 5.0, &t, rr, vv, NULL), AMIGO_ERR_STATE); /* direction */
    ck_assert(t == 10.0);
    amigo_orbit_prop_destroy(pr);
    /* a field that fails on the way makes the propagation fail */
    q = p;
    q.field.eval = failing_field;
    ck_assert_int_eq(amigo_orbit_propagate(&q, &o, 0.0, r, v, 1e5, &t, rr, vv, NULL, NULL), AMIGO_ERR_INTEGRATOR);
    /* too much work */
    oo = o; oo.max_steps = 3;
    ck_assert_int_eq(amigo_orbit_propagate(&p, &oo, 0.0, r, v, 1e6, &t, rr, vv, NULL, NULL), AMIGO_ERR_CAPACITY);
    /* altitude callback failure */
    oo = o; oo.altitude = bad_alt;
    ck_assert_int_eq(amigo_orbit_propagate(&p, &oo, 0.0, r, v, 1e3, &t, rr, vv, NULL, NULL), AMIGO_ERR_INTEGRATOR);
    /* RK4 evaluates the altitude at reset: a failing callback fails the reset */
    oo = o; oo.altitude = bad_alt; oo.method = AMIGO_ODE_RK4; oo.h_s = 1.0;
    ck_assert_int_eq(amigo_orbit_prop_create(&p, &oo, &pr), AMIGO_OK);
    ck_assert_int_eq(amigo_orbit_prop_reset(pr, 0, r, v), AMIGO_ERR_INTEGRATOR);
    ck_assert_int_eq(amigo_orbit_prop_advance(pr, 10.0, &t, rr, vv, NULL), AMIGO_ERR_STATE);
    amigo_orbit_prop_destroy(pr);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &oo, 0.0, r, v, 1e3, &t, rr, vv, NULL, NULL), AMIGO_ERR_INTEGRATOR);
    /* propagate argument checks */
    ck_assert_int_eq(amigo_orbit_propagate(NULL, &o, 0, r, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, NULL, 0, r, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, NULL, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, NULL, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, v, 1, NULL, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, v, 1, &t, NULL, vv, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, v, 1, &t, rr, NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, NAN, r, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, v, NAN, &t, rr, vv, NULL, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, nanv, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, nanv, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_orbit_propagate(&p, &o, 0, r, v, 1, &t, rr, vv, F, NULL), AMIGO_ERR_STATE);
    q = amigo_orbit_params_default();
    ck_assert_int_eq(amigo_orbit_propagate(&q, &o, 0, r, v, 1, &t, rr, vv, NULL, NULL), AMIGO_ERR_NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("orbit");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, rotating_frame_matches_inertial_point_mass);
    tcase_add_test(tc, jacobi_drift_point_mass_10h);
    tcase_add_test(tc, variational_matrix_matches_fd_of_accel);
    tcase_add_test(tc, stm_matches_fd_of_flow);
    tcase_add_test(tc, impact_on_sphere_closed_form);
    tcase_add_test(tc, rotating_frame_orbit_about_eros);
    tcase_add_test(tc, jacobi_drift_eros_polyhedron_10h);
    tcase_add_test(tc, jacobi_drift_itokawa_coarse_10h_rtol_1e12);
    tcase_add_test(tc, impact_on_eros_mesh);
    tcase_add_test(tc, negatives);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
