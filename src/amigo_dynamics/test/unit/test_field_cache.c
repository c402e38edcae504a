/* Unit tests of field_cache.h (Taylor cache of an exact gravity field about an anchor).
 *
 * References and why the tolerances are what they are:
 *  - Point mass (closed form U = GM/r, g = -GM r/r^3, H = GM (3 r r^T/r^5 - I/r^3)), k = 1: the Taylor
 *    remainder of g is bounded by 1/2 max_seg |d3U| d^2 = 3 GM d^2 / (r - d)^4 (max over the segment
 *    of the exact third derivative), i.e. E(d) (r / (r - d))^4: that is the tolerance (rtol 0); for a
 *    radial offset the error is >= E(d) to leading order, so the test also requires err >= 0.9 E(d) (the
 *    bound is tight: a model without the H0 d term, or with a wrong sign, fails). U within
 *    1/6 |d3U| d^3 (r/(r-d))^4 plus 4 ulp of U (the sum U0 + g0.d + ... rounds), H within |T|_F d.
 *    (This is the substance of the former test/ros/test_gravity_cache.cpp.)
 *  - Exact polyhedron, itokawa_1622 (bodies.h), default parameters (k = 20): at 41 face centroids and
 *    altitudes 0.05 .. 1000 m along the normal, for offsets 0.25, 0.5, 1 and 2 radii and fixed 1, 3 cm
 *    (only those below half the altitude, so the offset stays outside the body; points whose exact
 *    Laplacian is not ~0, i.e. inside the body through a concavity, are skipped) in 9 directions.
 *    At altitudes >= 5 m: |g_model - g| <= E(d), the documented bound, everywhere (measured worst
 *    0.09 E), and within the radius |dg| <= rel_accel_tol |g0| (E(radius) = eps |g0| by construction,
 *    checked to 1e-12 relative). Below 5 m the header documents that E(d) is an estimate, exceeded
 *    near sharp mesh edges: at most 1 % of the pairs may exceed it (measured 9 of 5868, worst 1.07 E).
 *    To show the first-order term matters, the constant model g0 must exceed E(d) at the radius for
 *    >= 90 % of the points.
 *  - Re-anchoring: exactly at the radius (0.999 / 1.001 radius) for fixed and automatic radii, forced
 *    anchor, reset; counters. Fallback beyond fallback_factor * radius: bit-identical to the exact field.
 *  - Determinism: two caches fed the same sequence give bit-identical samples (== on doubles on purpose);
 *    the const view never changes the cache's bytes; the stateless amigo_field_cache_taylor() gives the
 *    view's sample bit for bit.
 *  - Every negative status of every public function (NULL, NaN, invalid params, no anchor, a failing
 *    exact field).
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/field_cache.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/vec.h"

static const double GM = 2.34268; /* [m^3/s^2] Itokawa */

static amigo_status point_mass(const void *ctx, const double r[3], amigo_field_sample *out)
{
    long *calls = (long *)(uintptr_t)ctx; /* test-only counter behind the const context */
    if (calls) ++*calls;
    double n2 = amigo_v3_dot(r, r), n = sqrt(n2), n3 = n2 * n, n5 = n3 * n2;
    out->U_m2ps2 = GM / n;
    for (int i = 0; i < 3; ++i) out->g_A_mps2[i] = -GM * r[i] / n3;
    static const int ij[6][2] = { { 0, 0 }, { 0, 1 }, { 0, 2 }, { 1, 1 }, { 1, 2 }, { 2, 2 } };
    for (int k = 0; k < 6; ++k) {
        int i = ij[k][0], j = ij[k][1];
        out->H_A_ps2[k] = GM * (3.0 * r[i] * r[j] / n5 - (i == j ? 1.0 / n3 : 0.0));
    }
    out->laplacian_ps2 = 0.0;
    return AMIGO_OK;
}

static amigo_status failing_field(const void *ctx, const double r[3], amigo_field_sample *out)
{
    (void)ctx; (void)r; (void)out;
    return AMIGO_ERR_RANGE;
}

static double vdiff(const double *a, const double *b, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s);
}

START_TEST(point_mass_second_order_bound_is_tight)
{
    long calls = 0;
    amigo_field ex = { point_mass, (const void *)&calls };
    amigo_field_cache_params p = amigo_field_cache_params_default();
    p.d3u_factor = 1.0;
    p.radius_m = 1.0;
    p.fallback_factor = 1e6;
    amigo_field_cache c;
    ck_assert_int_eq(amigo_field_cache_init(&p, &ex, &c), AMIGO_OK);
    const double R = 150.0, r0[3] = { R, 0.0, 0.0 };
    ck_assert_int_eq(amigo_field_cache_anchor(&c, r0), AMIGO_OK);
    ck_assert_int_eq(calls, 1);
    const double ds[] = { 0.01, 0.04, 0.5, 5.0 };
    for (size_t id = 0; id < sizeof ds / sizeof ds[0]; ++id) {
        double d = ds[id];
        const double dirs[4][3] = { { -1, 0, 0 }, { 1, 0, 0 }, { 0.6, 0.8, 0 }, { 0, 0, 1 } };
        for (int k = 0; k < 4; ++k) {
            double r[3];
            amigo_v3_axpy(r, r0, d, dirs[k]);
            amigo_field_sample s, e;
            long before = calls;
            ck_assert_int_eq(amigo_field_cache_eval(&c, r, &s), AMIGO_OK);
            ck_assert_int_eq(calls, before); /* no exact evaluation inside the radius */
            ck_assert_int_eq(point_mass(NULL, r, &e), AMIGO_OK);
            double E, x = R / (R - d), seg = x * x * x * x;
            ck_assert_int_eq(amigo_field_cache_error_bound(&c, d, &E), AMIGO_OK);
            double d3u = 6.0 * GM / pow(R - d, 4);
            double eg = vdiff(s.g_A_mps2, e.g_A_mps2, 3);
            ck_assert_msg(eg <= E * seg, "d %g dir %d: |dg| %.3e > %.3e", d, k, eg, E * seg);
            if (k < 2) ck_assert_msg(eg >= 0.9 * E, "radial d %g: |dg| %.3e < 0.9 E %.3e", d, eg, E);
            ck_assert_msg(fabs(s.U_m2ps2 - e.U_m2ps2) <= d3u * d * d * d / 6.0 + 4.0 * 2.2e-16 * e.U_m2ps2,
                          "U d %g: %.3e", d, fabs(s.U_m2ps2 - e.U_m2ps2));
            /* |dH|_F <= |T|_F d, |T|_F = sqrt(90) GM / rho^4 for GM/rho (packed: off-diagonals once, so <=) */
            ck_assert(vdiff(s.H_A_ps2, e.H_A_ps2, 6) <= sqrt(90.0) / 6.0 * d3u * d);
            ck_assert(s.laplacian_ps2 == 0.0);
        }
    }
    /* far-field automatic radius: r sqrt(eps / (3 k)) (field_cache.h), here k = 1 */
    p = amigo_field_cache_params_default();
    p.d3u_factor = 1.0;
    ck_assert_int_eq(amigo_field_cache_init(&p, &ex, &c), AMIGO_OK);
    ck_assert_int_eq(amigo_field_cache_anchor(&c, r0), AMIGO_OK);
    double expect = R * sqrt(p.rel_accel_tol / 3.0);
    ck_assert_double_eq_tol(c.radius_now_m, expect, 1e-12 * expect);
}
END_TEST

typedef struct itok {
    amigo_shape sh;
    amigo_polygrav *g;
    amigo_field ex;
    double grho;
} itok;

static void itok_load(itok *t)
{
    const amigo_body_info *b = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(b);
    amigo_errbuf eb = { { 0 } };
    ck_assert_msg(amigo_body_load_shape(b, NULL, &t->sh, &eb) >= 0, "%s", eb.msg);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&t->sh, b->gm_m3s2, &rho), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_create(&t->sh, rho, &t->g), AMIGO_OK);
    t->ex = amigo_polygrav_field(t->g);
    t->grho = AMIGO_G_SI * rho;
}

static void itok_free(itok *t)
{
    amigo_polygrav_destroy(t->g);
    amigo_shape_free(&t->sh);
}

/* point at altitude h above the centroid of face f, along its outward normal */
static void above_face(const amigo_shape *s, size_t f, double h, double r[3])
{
    const double *a = s->v_PO_A_m + 3 * s->faces[3 * f], *b = s->v_PO_A_m + 3 * s->faces[3 * f + 1],
                 *c = s->v_PO_A_m + 3 * s->faces[3 * f + 2];
    double e1[3], e2[3], n[3], cen[3];
    amigo_v3_sub(e1, b, a);
    amigo_v3_sub(e2, c, a);
    amigo_v3_cross(n, e1, e2);
    amigo_v3_normalize(n);
    for (int k = 0; k < 3; ++k) cen[k] = (a[k] + b[k] + c[k]) / 3.0;
    amigo_v3_axpy(r, cen, h, n);
}

START_TEST(itokawa_error_within_documented_bound)
{
    itok t;
    itok_load(&t);
    const amigo_field_cache_params p = amigo_field_cache_params_default();
    const double hs[] = { 0.05, 0.2, 1.0, 5.0, 30.0, 200.0, 1000.0 };
    const double rfac[] = { 0.25, 0.5, 1.0, 2.0 };
    const double dfix[] = { 0.01, 0.03 };
    const double s3 = 1.0 / sqrt(3.0);
    const double dirs[9][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
                                { 0, 0, -1 }, { s3, s3, s3 }, { -s3, s3, -s3 }, { s3, -s3, -s3 } };
    const double lap_out = 1e-6 * 4.0 * AMIGO_PI * t.grho; /* exact Laplacian outside: 0 up to rounding */
    int n_checked = 0, n_const_fails = 0, n_const = 0, n_near = 0, n_near_over = 0;
    double worst_far = 0.0, worst_near = 0.0;
    for (size_t f = 7; f < t.sh.n_faces; f += t.sh.n_faces / 40) {
        for (size_t ih = 0; ih < sizeof hs / sizeof hs[0]; ++ih) {
            double r0[3];
            above_face(&t.sh, f, hs[ih], r0);
            amigo_field_sample e0;
            ck_assert_int_eq(amigo_field_eval(&t.ex, r0, &e0), AMIGO_OK);
            if (fabs(e0.laplacian_ps2) > lap_out) continue; /* inside through a concavity */
            amigo_field_cache c;
            ck_assert_int_eq(amigo_field_cache_init(&p, &t.ex, &c), AMIGO_OK);
            int re = -1;
            ck_assert_int_eq(amigo_field_cache_update(&c, r0, &re), AMIGO_OK);
            ck_assert_int_eq(re, 1);
            const double rad = c.radius_now_m;
            ck_assert(rad > 0.0 && rad <= p.radius_max_m);
            double Erad;
            ck_assert_int_eq(amigo_field_cache_error_bound(&c, rad, &Erad), AMIGO_OK);
            double g0n = amigo_v3_norm(e0.g_A_mps2);
            if (rad < p.radius_max_m) /* E(radius) = eps |g0| by construction */
                ck_assert_double_eq_tol(Erad, p.rel_accel_tol * g0n, 1e-12 * p.rel_accel_tol * g0n);
            for (size_t id = 0; id < 6; ++id) {
                double d = id < 4 ? rfac[id] * rad : dfix[id - 4];
                if (!(d <= 0.5 * hs[ih])) continue;
                double E;
                ck_assert_int_eq(amigo_field_cache_error_bound(&c, d, &E), AMIGO_OK);
                for (int k = 0; k < 9; ++k) {
                    double r[3];
                    amigo_v3_axpy(r, r0, d, dirs[k]);
                    amigo_field_sample s, e;
                    ck_assert_int_eq(amigo_field_eval(&t.ex, r, &e), AMIGO_OK);
                    if (fabs(e.laplacian_ps2) > lap_out) continue;
                    ck_assert_int_eq(amigo_field_cache_eval(&c, r, &s), AMIGO_OK);
                    double eg = vdiff(s.g_A_mps2, e.g_A_mps2, 3);
                    if (hs[ih] >= 5.0) {
                        ck_assert_msg(eg <= E, "face %zu h %g d %g dir %d: |dg| %.3e > E %.3e", f, hs[ih], d, k, eg, E);
                        if (eg / E > worst_far) worst_far = eg / E;
                        if (d <= rad) ck_assert_msg(eg <= p.rel_accel_tol * g0n, "within radius: |dg|/|g0| %.3e", eg / g0n);
                    } else {
                        ++n_near;
                        if (eg > E) ++n_near_over;
                        if (eg / E > worst_near) worst_near = eg / E;
                    }
                    if (id == 2) {
                        ++n_const;
                        if (vdiff(e0.g_A_mps2, e.g_A_mps2, 3) > E) ++n_const_fails;
                    }
                    ++n_checked;
                }
            }
            ck_assert_int_eq(c.n_exact, 1); /* the queries above never re-anchor (eval is const) */
        }
    }
    ck_assert_int_ge(n_checked, 1000);
    ck_assert(worst_far > 0.0 && worst_far <= 1.0);
    fprintf(stderr, "itokawa_1622: far (h >= 5 m) worst |dg|/E %.3f; near: %d of %d over E, worst %.2f\n", worst_far,
            n_near_over, n_near, worst_near);
    ck_assert_int_ge(n_near, 500);
    ck_assert_msg(n_near_over <= 0.01 * n_near, "near the surface %d of %d over E", n_near_over, n_near);
    /* the H0 d term is what makes the bound hold: a constant g0 fails it at the radius almost everywhere */
    ck_assert_msg(n_const_fails >= 0.9 * n_const, "constant model failed only %d of %d", n_const_fails, n_const);
    itok_free(&t);
}
END_TEST

START_TEST(reanchor_at_radius_fallback_and_reset)
{
    itok t;
    itok_load(&t);
    double r0[3], u[3] = { 0.6, 0.0, 0.8 }, r[3];
    above_face(&t.sh, 100, 0.3, r0);
    /* fixed radius (the dynamics node's 5 cm) */
    amigo_field_cache_params p = amigo_field_cache_params_default();
    p.radius_m = 0.05;
    amigo_field_cache c;
    ck_assert_int_eq(amigo_field_cache_init(&p, &t.ex, &c), AMIGO_OK);
    ck_assert_int_eq(c.valid, 0);
    int re = -1;
    ck_assert_int_eq(amigo_field_cache_update(&c, r0, &re), AMIGO_OK);
    ck_assert_int_eq(re, 1);
    ck_assert_int_eq(c.n_exact, 1);
    ck_assert(c.radius_now_m == 0.05);
    amigo_v3_axpy(r, r0, 0.999 * 0.05, u);
    ck_assert_int_eq(amigo_field_cache_update(&c, r, &re), AMIGO_OK);
    ck_assert_int_eq(re, 0);
    ck_assert_int_eq(c.n_exact, 1);
    ck_assert(memcmp(c.r0_PO_A_m, r0, sizeof r0) == 0);
    amigo_v3_axpy(r, r0, 1.001 * 0.05, u);
    ck_assert_int_eq(amigo_field_cache_update(&c, r, NULL), AMIGO_OK);
    ck_assert_int_eq(c.n_exact, 2);
    ck_assert(memcmp(c.r0_PO_A_m, r, sizeof r) == 0);
    /* after a re-anchor the sample is the exact one, bit for bit */
    amigo_field_sample s, e;
    ck_assert_int_eq(amigo_field_cache_eval(&c, r, &s), AMIGO_OK);
    ck_assert_int_eq(amigo_field_eval(&t.ex, r, &e), AMIGO_OK);
    ck_assert(memcmp(&s, &e, sizeof s) == 0);
    /* forced anchor */
    ck_assert_int_eq(amigo_field_cache_anchor(&c, r), AMIGO_OK);
    ck_assert_int_eq(c.n_exact, 3);
    /* fallback: beyond fallback_factor * radius the exact field, bit for bit, and the cache unchanged */
    amigo_field_cache before = c;
    double rf[3];
    amigo_v3_axpy(rf, r, 1.01 * p.fallback_factor * 0.05, u);
    ck_assert_int_eq(amigo_field_cache_eval(&c, rf, &s), AMIGO_OK);
    ck_assert_int_eq(amigo_field_eval(&t.ex, rf, &e), AMIGO_OK);
    ck_assert(memcmp(&s, &e, sizeof s) == 0);
    ck_assert(memcmp(&before, &c, sizeof c) == 0);
    /* just inside the fallback distance: the Taylor model (differs from the exact value) */
    amigo_v3_axpy(rf, r, 0.99 * p.fallback_factor * 0.05, u);
    ck_assert_int_eq(amigo_field_cache_eval(&c, rf, &s), AMIGO_OK);
    ck_assert_int_eq(amigo_field_eval(&t.ex, rf, &e), AMIGO_OK);
    ck_assert(s.g_A_mps2[0] != e.g_A_mps2[0] || s.g_A_mps2[2] != e.g_A_mps2[2]);
    ck_assert(memcmp(s.H_A_ps2, c.s0.H_A_ps2, sizeof s.H_A_ps2) == 0);
    ck_assert(s.laplacian_ps2 == c.s0.laplacian_ps2);
    /* reset: no anchor, counter zero, next update anchors where it is called */
    ck_assert_int_eq(amigo_field_cache_reset(&c), AMIGO_OK);
    ck_assert_int_eq(c.valid, 0);
    ck_assert_int_eq(c.n_exact, 0);
    ck_assert_int_eq(amigo_field_cache_eval(&c, r, &s), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_field_cache_update(&c, r0, &re), AMIGO_OK);
    ck_assert_int_eq(re, 1);
    ck_assert(memcmp(c.r0_PO_A_m, r0, sizeof r0) == 0);
    /* automatic radius: the same trigger at whatever radius the anchor gives */
    p = amigo_field_cache_params_default();
    ck_assert_int_eq(amigo_field_cache_init(&p, &t.ex, &c), AMIGO_OK);
    ck_assert_int_eq(amigo_field_cache_update(&c, r0, NULL), AMIGO_OK);
    double rad = c.radius_now_m;
    ck_assert(rad > 1e-4 && rad < p.radius_max_m);
    amigo_v3_axpy(r, r0, 0.999 * rad, u);
    ck_assert_int_eq(amigo_field_cache_update(&c, r, &re), AMIGO_OK);
    ck_assert_int_eq(re, 0);
    amigo_v3_axpy(r, r0, 1.001 * rad, u);
    ck_assert_int_eq(amigo_field_cache_update(&c, r, &re), AMIGO_OK);
    ck_assert_int_eq(re, 1);
    ck_assert_int_eq(c.n_exact, 2);
    /* cap: far away (H -> 0) the automatic radius is radius_max_m */
    double far[3] = { 1e6, 0.0, 0.0 };
    ck_assert_int_eq(amigo_field_cache_anchor(&c, far), AMIGO_OK);
    ck_assert(c.radius_now_m == p.radius_max_m);
    itok_free(&t);
}
END_TEST

START_TEST(determinism_and_const_view)
{
    itok t;
    itok_load(&t);
    amigo_field_cache_params p = amigo_field_cache_params_default();
    amigo_field_cache a, b;
    ck_assert_int_eq(amigo_field_cache_init(&p, &t.ex, &a), AMIGO_OK);
    ck_assert_int_eq(amigo_field_cache_init(&p, &t.ex, &b), AMIGO_OK);
    const amigo_field fa = amigo_field_cache_field(&a), fb = amigo_field_cache_field(&b);
    ck_assert(fa.ctx == &a);
    double r[3];
    above_face(&t.sh, 500, 0.5, r);
    const double v[3] = { 0.004, -0.003, 0.002 }; /* [m per step] a slow walk */
    for (int step = 0; step < 200; ++step) {
        ck_assert_int_eq(amigo_field_cache_update(&a, r, NULL), AMIGO_OK);
        ck_assert_int_eq(amigo_field_cache_update(&b, r, NULL), AMIGO_OK);
        amigo_field_cache snap = a;
        for (int stage = 0; stage < 4; ++stage) {
            double rs[3];
            amigo_v3_axpy(rs, r, 0.5 * stage, v);
            amigo_field_sample sa, sb, sd;
            ck_assert_int_eq(amigo_field_eval(&fa, rs, &sa), AMIGO_OK);
            ck_assert_int_eq(amigo_field_eval(&fb, rs, &sb), AMIGO_OK);
            ck_assert_int_eq(amigo_field_cache_eval(&a, rs, &sd), AMIGO_OK);
            ck_assert(memcmp(&sa, &sb, sizeof sa) == 0);
            ck_assert(memcmp(&sa, &sd, sizeof sa) == 0);
        }
        ck_assert(memcmp(&snap, &a, sizeof a) == 0); /* the view never mutates */
        {   /* the stateless Taylor helper is the same model, bit for bit */
            double rs[3];
            amigo_v3_axpy(rs, r, 1.5, v);
            amigo_field_sample sv, st;
            ck_assert_int_eq(amigo_field_cache_eval(&a, rs, &sv), AMIGO_OK);
            ck_assert_int_eq(amigo_field_cache_taylor(a.r0_PO_A_m, &a.s0, rs, &st), AMIGO_OK);
            ck_assert(memcmp(&sv, &st, sizeof sv) == 0);
        }
        amigo_v3_add(r, r, v);
    }
    ck_assert(a.n_exact == b.n_exact);
    /* 200 steps of 5.4 mm = 1.08 m: re-anchors happen, far fewer than the 800 stage evaluations */
    ck_assert_int_ge(a.n_exact, 2);
    ck_assert_int_lt(a.n_exact, 200);
    itok_free(&t);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_field_cache_params p = amigo_field_cache_params_default(), q;
    ck_assert_int_eq(amigo_field_cache_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_field_cache_params_validate(NULL), AMIGO_ERR_NULL);
    double *fields[] = { &q.rel_accel_tol, &q.d3u_factor, &q.radius_m, &q.radius_max_m, &q.fallback_factor };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        q = p;
        *fields[i] = NAN;
        ck_assert_int_eq(amigo_field_cache_params_validate(&q), AMIGO_ERR_NONFINITE);
        q = p;
        *fields[i] = INFINITY;
        ck_assert_int_eq(amigo_field_cache_params_validate(&q), AMIGO_ERR_NONFINITE);
    }
    const struct { double *f; double v; } bad[] = {
        { &q.rel_accel_tol, 0.0 }, { &q.rel_accel_tol, -1e-6 }, { &q.rel_accel_tol, 0.2 },
        { &q.d3u_factor, 0.5 },    { &q.d3u_factor, 2e6 },      { &q.radius_m, -0.01 },
        { &q.radius_max_m, 0.0 },  { &q.fallback_factor, 0.99 },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        q = p;
        *bad[i].f = bad[i].v;
        ck_assert_msg(amigo_field_cache_params_validate(&q) == AMIGO_ERR_PARAM, "bad case %zu", i);
    }
    /* init */
    long calls = 0;
    amigo_field ex = { point_mass, (const void *)&calls }, noeval = { NULL, NULL };
    amigo_field_cache c, ref;
    memset(&c, 0x5a, sizeof c);
    ref = c;
    ck_assert_int_eq(amigo_field_cache_init(NULL, &ex, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_init(&p, NULL, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_init(&p, &noeval, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_init(&p, &ex, NULL), AMIGO_ERR_NULL);
    q = p;
    q.radius_m = -1.0;
    ck_assert_int_eq(amigo_field_cache_init(&q, &ex, &c), AMIGO_ERR_PARAM);
    q.radius_m = NAN;
    ck_assert_int_eq(amigo_field_cache_init(&q, &ex, &c), AMIGO_ERR_NONFINITE);
    ck_assert(memcmp(&c, &ref, sizeof c) == 0);
    ck_assert_int_eq(amigo_field_cache_init(&p, &ex, &c), AMIGO_OK);
    /* no anchor yet */
    const double r[3] = { 200.0, 0.0, 0.0 }, nanr[3] = { 200.0, NAN, 0.0 }, infr[3] = { INFINITY, 0.0, 0.0 };
    amigo_field_sample s, sref;
    memset(&s, 0x33, sizeof s);
    sref = s;
    double E = 7.0;
    ck_assert_int_eq(amigo_field_cache_eval(&c, r, &s), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_field_cache_error_bound(&c, 0.1, &E), AMIGO_ERR_STATE);
    const amigo_field view = amigo_field_cache_field(&c);
    ck_assert_int_eq(amigo_field_eval(&view, r, &s), AMIGO_ERR_STATE);
    ck_assert_int_eq(calls, 0);
    /* update / anchor */
    int re = 7;
    ck_assert_int_eq(amigo_field_cache_update(NULL, r, &re), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_update(&c, NULL, &re), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_update(&c, nanr, &re), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_field_cache_update(&c, infr, &re), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_field_cache_anchor(NULL, r), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_anchor(&c, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_anchor(&c, nanr), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(re, 7);
    ck_assert_int_eq(calls, 0);
    ck_assert_int_eq(c.valid, 0);
    ck_assert_int_eq(amigo_field_cache_update(&c, r, &re), AMIGO_OK);
    ck_assert_int_eq(re, 1);
    /* eval */
    ck_assert_int_eq(amigo_field_cache_eval(NULL, r, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_eval(&c, NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_eval(&c, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_eval(&c, nanr, &s), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_field_eval(&view, infr, &s), AMIGO_ERR_NONFINITE);
    const amigo_field nullview = amigo_field_cache_field(NULL);
    ck_assert_int_eq(amigo_field_eval(&nullview, r, &s), AMIGO_ERR_NULL);
    ck_assert(memcmp(&s, &sref, sizeof s) == 0);
    /* error bound */
    ck_assert_int_eq(amigo_field_cache_error_bound(NULL, 0.1, &E), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_error_bound(&c, 0.1, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_error_bound(&c, NAN, &E), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_field_cache_error_bound(&c, -0.1, &E), AMIGO_ERR_RANGE);
    ck_assert(E == 7.0);
    ck_assert_int_eq(amigo_field_cache_error_bound(&c, 0.0, &E), AMIGO_OK);
    ck_assert(E == 0.0);
    /* reset */
    ck_assert_int_eq(amigo_field_cache_reset(NULL), AMIGO_ERR_NULL);
    /* stateless Taylor helper */
    ck_assert_int_eq(amigo_field_cache_taylor(NULL, &c.s0, r, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_taylor(r, NULL, r, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_taylor(r, &c.s0, NULL, &s), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_taylor(r, &c.s0, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_field_cache_taylor(nanr, &c.s0, r, &s), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_field_cache_taylor(r, &c.s0, infr, &s), AMIGO_ERR_NONFINITE);
    ck_assert(memcmp(&s, &sref, sizeof s) == 0);
    /* a failing exact field: its status is returned and the cache is untouched */
    amigo_field bad_ex = { failing_field, NULL };
    amigo_field_cache fc;
    ck_assert_int_eq(amigo_field_cache_init(&p, &bad_ex, &fc), AMIGO_OK);
    amigo_field_cache fref = fc;
    ck_assert_int_eq(amigo_field_cache_update(&fc, r, &re), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_field_cache_anchor(&fc, r), AMIGO_ERR_RANGE);
    ck_assert(memcmp(&fc, &fref, sizeof fc) == 0);
    /* ... and on a fallback evaluation */
    fc = c;
    fc.exact = bad_ex;
    const double far[3] = { r[0] + 10.0, 0.0, 0.0 };
    ck_assert_int_eq(amigo_field_cache_eval(&fc, far, &s), AMIGO_ERR_RANGE);
    ck_assert(memcmp(&s, &sref, sizeof s) == 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("field_cache");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, point_mass_second_order_bound_is_tight);
    tcase_add_test(tc, itokawa_error_within_documented_bound);
    tcase_add_test(tc, reanchor_at_radius_fallback_and_reset);
    tcase_add_test(tc, determinism_and_const_view);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
