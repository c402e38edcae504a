/* Unit tests of contact.h.
 * References:
 * - restitution: the closed form's limits (zeta = 0 -> 1, zeta = 1 -> exp(-1)) and its inverse
 *   (round trip to 1e-9); a sphere-only point mass dropped on a flat patch, integrated here with RK4 at
 *   h = 1e-5 s (contact time ~0.3 s), rebounds with the closed-form restitution: tolerance 1e-3 relative
 *   (the damping force jumps at first touch, so the step error is O(h C v / m) ~ 1e-5 relative, and the
 *   exit crossing is located to one step, ~1e-4).
 * - static forces: F_n = K delta exactly (1e-12 relative), damping only inward, never pulling,
 *   friction capped at mu F_n, torque = r x F about the CoM (1e-12).
 * - stick spring: ds/dt = v_t below the cap, the outward component removed at the cap; projection.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/vec.h"
#include "body_fixtures.h"

static amigo_contact_pose pose_at(double x, double y, double z)
{
    amigo_contact_pose p;
    memset(&p, 0, sizeof p);
    amigo_v3_set(p.r_BO_A_m, x, y, z);
    amigo_q_identity(p.q_AB);
    return p;
}

START_TEST(restitution_closed_form)
{
    double e = 0.0;
    ck_assert_int_eq(amigo_contact_restitution(100.0, 0.0, 2.0, &e), AMIGO_OK);
    ck_assert(fabs(e - 1.0) <= 1e-15);
    /* critical damping: C = 2 sqrt(K m) -> exp(-1) */
    ck_assert_int_eq(amigo_contact_restitution(100.0, 2.0 * sqrt(200.0), 2.0, &e), AMIGO_OK);
    ck_assert_double_eq_tol(e, exp(-1.0), 1e-9);
    /* continuity across zeta = 1 */
    double e1, e2;
    ck_assert_int_eq(amigo_contact_restitution(100.0, 2.0 * sqrt(200.0) * (1.0 - 1e-6), 2.0, &e1), AMIGO_OK);
    ck_assert_int_eq(amigo_contact_restitution(100.0, 2.0 * sqrt(200.0) * (1.0 + 1e-6), 2.0, &e2), AMIGO_OK);
    ck_assert(fabs(e1 - exp(-1.0)) < 1e-6 && fabs(e2 - exp(-1.0)) < 1e-6 && e1 > e2);
    /* round trips, under- and over-damped */
    const double es[4] = {0.9, 0.5, 0.3, 0.1};
    for (int i = 0; i < 4; ++i) {
        double C, eb;
        ck_assert_int_eq(amigo_contact_damping_for_restitution(50.0, 1.0655, es[i], &C), AMIGO_OK);
        ck_assert_int_eq(amigo_contact_restitution(50.0, C, 1.0655, &eb), AMIGO_OK);
        ck_assert_double_eq_tol(eb, es[i], 1e-9);
    }
    double C = -1;
    ck_assert_int_eq(amigo_contact_damping_for_restitution(50.0, 1.0, 1.0, &C), AMIGO_OK);
    ck_assert(C == 0.0);
    /* the defaults give ~0.5 for the sphere with the robot's mass and for a corner with a quarter */
    amigo_contact_params p = amigo_contact_params_default();
    ck_assert_int_eq(amigo_contact_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_contact_restitution(p.K_sphere_npm, p.C_sphere_nspm, 1.0654585351138, &e), AMIGO_OK);
    ck_assert(fabs(e - 0.5) < 0.02);
    ck_assert_int_eq(amigo_contact_restitution(p.K_cube_npm, p.C_cube_nspm, 1.0654585351138 / 4.0, &e), AMIGO_OK);
    ck_assert(fabs(e - 0.5) < 0.02);
    /* negatives */
    ck_assert_int_eq(amigo_contact_restitution(1, 1, 1, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_restitution(NAN, 1, 1, &e), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_contact_restitution(1, INFINITY, 1, &e), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_contact_restitution(1, 1, NAN, &e), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_contact_restitution(0, 1, 1, &e), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_restitution(1, -1, 1, &e), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_restitution(1, 1, 0, &e), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 1, 0.5, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(NAN, 1, 0.5, &C), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 1, NAN, &C), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(-1, 1, 0.5, &C), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 0, 0.5, &C), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 1, 0.0, &C), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 1, 1.5, &C), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_contact_damping_for_restitution(1, 1, 1e-300, &C), AMIGO_ERR_RANGE);
}
END_TEST

/* sphere-only point mass (no rotation) dropped vertically: rebound speed / impact speed */
static double bounce(const amigo_contact_params *p, const amigo_bvh *b, double m, double v0, double h)
{
    amigo_contact_shape g;
    memset(&g, 0, sizeof g);
    g.sphere_radius_m = 0.5;
    double s[AMIGO_CONTACT_MAX_POINTS][3];
    memset(s, 0, sizeof s);
    double z = 0.5 + 1e-3, vz = -v0;
    int touched = 0;
    for (long i = 0; i < 10000000; ++i) {
        /* RK4 on (z, vz) */
        double kz[4], kv[4], zz = z, vv = vz;
        for (int st = 0; st < 4; ++st) {
            amigo_contact_pose pose = pose_at(0.0, 0.0, zz);
            pose.v_BO_A_mps[2] = vv;
            amigo_contact_output o;
            amigo_status r = amigo_contact_eval(p, &g, b, &pose, (const double(*)[3])s, &o);
            ck_assert(r == AMIGO_OK || r == AMIGO_INFO_CONTACT);
            kz[st] = vv;
            kv[st] = o.F_A_n[2] / m;
            double c = (st == 2) ? h : 0.5 * h;
            zz = z + c * kz[st];
            vv = vz + c * kv[st];
        }
        z += h / 6.0 * (kz[0] + 2 * kz[1] + 2 * kz[2] + kz[3]);
        vz += h / 6.0 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
        if (z < 0.5) touched = 1;
        if (touched && z >= 0.5) return vz / v0;
    }
    ck_abort_msg("no rebound");
    return 0.0;
}

START_TEST(sphere_bounce_matches_restitution)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_flat_patch(&s);
    amigo_contact_params p = amigo_contact_params_default();
    const double m = 1.0654585351138;
    const double Cs[3] = {0.0, 8.5, 20.0};
    for (int i = 0; i < 3; ++i) {
        p.C_sphere_nspm = Cs[i];
        double e_ref;
        ck_assert_int_eq(amigo_contact_restitution(p.K_sphere_npm, p.C_sphere_nspm, m, &e_ref), AMIGO_OK);
        double e = bounce(&p, b, m, 0.1, 1e-5);
        ck_assert_msg(fabs(e - e_ref) <= 1e-3 * e_ref, "C=%g e=%.6f ref %.6f", Cs[i], e, e_ref);
        /* independent of the impact speed */
        double e2 = bounce(&p, b, m, 0.02, 1e-5);
        ck_assert_msg(fabs(e2 - e_ref) <= 1e-3 * e_ref, "C=%g e=%.6f ref %.6f", Cs[i], e2, e_ref);
    }
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(static_forces)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_flat_patch(&s);
    amigo_contact_params p = amigo_contact_params_default();
    amigo_contact_shape g;
    memset(&g, 0, sizeof g);
    g.n_corners = 1;
    amigo_v3_set(g.r_corner_B_m[0], 0.3, 0.0, -0.1);
    g.sphere_radius_m = 0.5;
    amigo_v3_set(g.r_sphere_B_m, 0.0, 0.0, 1.0); /* well above: not in contact */
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_OK);
    double st[AMIGO_CONTACT_MAX_POINTS][3];
    memset(st, 0, sizeof st);
    /* corner 2 mm deep, at rest */
    amigo_contact_pose pose = pose_at(1.0, 2.0, 0.1 - 0.002);
    amigo_contact_output o;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_uint_eq(o.n_active, 1);
    ck_assert_int_eq(o.active[0], 1);
    ck_assert_int_eq(o.active[AMIGO_CONTACT_SPHERE], 0);
    ck_assert_double_eq_tol(o.depth_m[0], 0.002, 1e-15);
    ck_assert_double_eq_tol(o.Fn_n[0], p.K_cube_npm * 0.002, 1e-12 * p.K_cube_npm * 0.002);
    ck_assert_double_eq_tol(o.F_A_n[2], p.K_cube_npm * 0.002, 1e-12 * p.K_cube_npm * 0.002);
    ck_assert_double_eq_tol(o.F_A_n[0], 0.0, 1e-18);
    /* torque about the CoM: r x F with r = (0.3, 0, -0.1), F = (0, 0, Fz) -> (0, -0.3 Fz, 0) */
    ck_assert_double_eq_tol(o.L_B_nm[1], -0.3 * o.F_A_n[2], 1e-15);
    ck_assert_double_eq_tol(o.L_B_nm[0], 0.0, 1e-18);
    /* moving inward: damping adds; moving outward: no damping (never more than K delta, never pulling) */
    pose.v_BO_A_mps[2] = -0.01;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.Fn_n[0], p.K_cube_npm * 0.002 + p.C_cube_nspm * 0.01, 1e-12);
    pose.v_BO_A_mps[2] = +1.0;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.Fn_n[0], p.K_cube_npm * 0.002, 1e-12);
    ck_assert(o.F_A_n[2] > 0.0);
    /* rotation contributes to the contact-point velocity: omega_y = +0.1 gives v_c = w x r = (0.1 * -0.1, 0, -0.1*0.3) */
    pose.v_BO_A_mps[2] = 0.0;
    amigo_v3_set(pose.omega_BA_B_radps, 0.0, 0.1, 0.0);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.Fn_n[0], p.K_cube_npm * 0.002 + p.C_cube_nspm * 0.03, 1e-12);
    ck_assert_double_eq_tol(o.ds_A_mps[0][0], -0.01, 1e-15); /* tangential velocity */
    ck_assert_double_eq_tol(o.ds_A_mps[0][2], 0.0, 1e-15);
    /* friction: stick spring below the cap */
    amigo_v3_set(pose.omega_BA_B_radps, 0.0, 0.0, 0.0);
    double Fn = p.K_cube_npm * 0.002, Kt = p.kt_over_k * p.K_cube_npm;
    st[0][0] = 0.5 * p.mu * Fn / Kt;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_int_eq(o.sliding[0], 0);
    ck_assert_double_eq_tol(o.Ft_A_n[0][0], -0.5 * p.mu * Fn, 1e-15);
    /* at the cap, moving outward: capped force, the spring stops stretching */
    st[0][0] = 2.0 * p.mu * Fn / Kt;
    pose.v_BO_A_mps[0] = 0.01;
    pose.v_BO_A_mps[1] = 0.02;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_int_eq(o.sliding[0], 1);
    ck_assert_double_eq_tol(amigo_v3_norm(o.Ft_A_n[0]), p.mu * Fn, 1e-15);
    ck_assert_double_eq_tol(o.ds_A_mps[0][0], 0.0, 1e-18); /* outward part removed */
    ck_assert_double_eq_tol(o.ds_A_mps[0][1], 0.02, 1e-18); /* sideways part kept */
    /* moving back inward at the cap: the spring unloads elastically */
    pose.v_BO_A_mps[0] = -0.01;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.ds_A_mps[0][0], -0.01, 1e-18);
    /* projection clamps to the cap, keeps it tangential, zeroes points out of contact */
    st[0][2] = 0.1;
    st[AMIGO_CONTACT_SPHERE][0] = 1.0;
    ck_assert_int_eq(amigo_contact_project(&p, &o, st), AMIGO_OK);
    ck_assert_double_eq_tol(st[0][2], 0.0, 1e-18);
    ck_assert_double_eq_tol(st[0][0], p.mu * o.Fn_n[0] / Kt, 1e-15);
    ck_assert(st[AMIGO_CONTACT_SPHERE][0] == 0.0);
    /* out of contact: the spring relaxes with tau_release */
    pose = pose_at(0.0, 0.0, 1.0);
    st[0][0] = 0.001;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_OK);
    ck_assert_uint_eq(o.n_active, 0);
    ck_assert_double_eq_tol(o.ds_A_mps[0][0], -0.001 / p.tau_release_s, 1e-15);
    ck_assert(o.F_A_n[2] == 0.0);
    /* broad phase: far away, one bound for every point; the bound is tight (a corner straight below the
     * CoM at exactly its distance still touches) */
    pose = pose_at(0.0, 0.0, 3.0);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_OK);
    double bound = fmax(amigo_v3_norm(g.r_corner_B_m[0]), amigo_v3_norm(g.r_sphere_B_m) + g.sphere_radius_m);
    ck_assert_int_eq(o.broad_phase, 1);
    ck_assert_double_eq_tol(o.depth_m[0], bound - 3.0, 1e-12);
    ck_assert_double_eq_tol(o.depth_m[AMIGO_CONTACT_SPHERE], bound - 3.0, 1e-12);
    ck_assert_double_eq_tol(o.ds_A_mps[0][0], -0.001 / p.tau_release_s, 1e-15);
    amigo_contact_shape g1;
    memset(&g1, 0, sizeof g1);
    g1.n_corners = 1;
    amigo_v3_set(g1.r_corner_B_m[0], 0.0, 0.0, -0.1);
    pose = pose_at(0.0, 0.0, 0.1 - 1e-6);
    ck_assert_int_eq(amigo_contact_eval(&p, &g1, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.depth_m[0], 1e-6, 1e-15);
    ck_assert_int_eq(o.broad_phase, 0);
    ck_assert(isinf(o.depth_m[AMIGO_CONTACT_SPHERE])); /* unused slot */
    pose = pose_at(0.0, 0.0, 0.1 + 1e-6);
    ck_assert_int_eq(amigo_contact_eval(&p, &g1, b, &pose, (const double(*)[3])st, &o), AMIGO_OK);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(sphere_on_edge_normal)
{
    /* a sphere next to a box's top edge is pushed away from the edge line, not along a face normal */
    amigo_shape s;
    const double lo[3] = {-1.0, -1.0, -1.0}, hi[3] = {1.0, 1.0, 0.0};
    amigo_bvh *b = body_bvh_box(&s, lo, hi);
    amigo_contact_params p = amigo_contact_params_default();
    amigo_contact_shape g;
    memset(&g, 0, sizeof g);
    g.sphere_radius_m = 0.5;
    double st[AMIGO_CONTACT_MAX_POINTS][3];
    memset(st, 0, sizeof st);
    double d = 0.49 / sqrt(2.0);
    amigo_contact_pose pose = pose_at(1.0 + d, 0.0, d);
    amigo_contact_output o;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_double_eq_tol(o.depth_m[AMIGO_CONTACT_SPHERE], 0.01, 1e-12);
    ck_assert_double_eq_tol(o.n_A[AMIGO_CONTACT_SPHERE][0], 1.0 / sqrt(2.0), 1e-12);
    ck_assert_double_eq_tol(o.n_A[AMIGO_CONTACT_SPHERE][2], 1.0 / sqrt(2.0), 1e-12);
    ck_assert_double_eq_tol(o.F_A_n[0], o.F_A_n[2], 1e-12);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_flat_patch(&s);
    amigo_contact_params p = amigo_contact_params_default();
    ck_assert_int_eq(amigo_contact_params_validate(NULL), AMIGO_ERR_NULL);
    double *fields[8] = {&p.K_cube_npm, &p.C_cube_nspm, &p.K_sphere_npm, &p.C_sphere_nspm,
                         &p.mu,         &p.kt_over_k,   &p.ct_over_c,    &p.tau_release_s};
    const int may_be_zero[8] = {0, 1, 0, 1, 1, 0, 1, 0};
    for (int i = 0; i < 8; ++i) {
        double keep = *fields[i];
        *fields[i] = NAN;
        ck_assert_int_eq(amigo_contact_params_validate(&p), AMIGO_ERR_PARAM);
        *fields[i] = -1.0;
        ck_assert_int_eq(amigo_contact_params_validate(&p), AMIGO_ERR_PARAM);
        *fields[i] = 0.0;
        ck_assert_int_eq(amigo_contact_params_validate(&p), may_be_zero[i] ? AMIGO_OK : AMIGO_ERR_PARAM);
        *fields[i] = keep;
    }
    ck_assert_int_eq(amigo_contact_params_validate(&p), AMIGO_OK);
    amigo_contact_shape g;
    memset(&g, 0, sizeof g);
    ck_assert_int_eq(amigo_contact_shape_validate(NULL), AMIGO_ERR_NULL);
    g.n_corners = 9;
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_ERR_PARAM);
    g.n_corners = 1;
    g.r_corner_B_m[0][1] = NAN;
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_ERR_PARAM);
    g.r_corner_B_m[0][1] = 0.0;
    g.sphere_radius_m = -1.0;
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_ERR_PARAM);
    g.sphere_radius_m = 0.5;
    g.r_sphere_B_m[2] = INFINITY;
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_ERR_PARAM);
    g.r_sphere_B_m[2] = 0.0;
    ck_assert_int_eq(amigo_contact_shape_validate(&g), AMIGO_OK);

    double st[AMIGO_CONTACT_MAX_POINTS][3];
    memset(st, 0, sizeof st);
    amigo_contact_pose pose = pose_at(0, 0, 0.4);
    amigo_contact_output o;
    o.n_active = 77;
    ck_assert_int_eq(amigo_contact_eval(NULL, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_eval(&p, NULL, b, &pose, (const double(*)[3])st, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, NULL, &pose, (const double(*)[3])st, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, NULL, (const double(*)[3])st, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, NULL, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, NULL), AMIGO_ERR_NULL);
    amigo_contact_pose bad = pose;
    bad.r_BO_A_m[0] = NAN;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &bad, (const double(*)[3])st, &o), AMIGO_ERR_NONFINITE);
    bad = pose;
    bad.q_AB[3] = INFINITY;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &bad, (const double(*)[3])st, &o), AMIGO_ERR_NONFINITE);
    bad = pose;
    bad.v_BO_A_mps[1] = NAN;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &bad, (const double(*)[3])st, &o), AMIGO_ERR_NONFINITE);
    bad = pose;
    bad.omega_BA_B_radps[2] = NAN;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &bad, (const double(*)[3])st, &o), AMIGO_ERR_NONFINITE);
    st[4][1] = NAN;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_ERR_NONFINITE);
    st[4][1] = 0.0;
    g.n_corners = 9;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_ERR_PARAM);
    ck_assert_uint_eq(o.n_active, 77);
    g.n_corners = 1;
    ck_assert_int_eq(amigo_contact_eval(&p, &g, b, &pose, (const double(*)[3])st, &o), AMIGO_INFO_CONTACT);
    ck_assert_int_eq(amigo_contact_project(NULL, &o, st), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_project(&p, NULL, st), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_contact_project(&p, &o, NULL), AMIGO_ERR_NULL);
    body_bvh_free(b, &s);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("contact");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, restitution_closed_form);
    tcase_add_test(tc, sphere_bounce_matches_restitution);
    tcase_add_test(tc, static_forces);
    tcase_add_test(tc, sphere_on_edge_normal);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
