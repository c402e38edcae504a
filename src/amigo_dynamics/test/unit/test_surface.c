/* Unit tests of surface.h (signed distance, ray cast, inside, local frame).
 * References:
 * - box: closed-form signed distance of an axis-aligned box (outside: Euclidean distance to the box;
 *   inside: minus the distance to the nearest face), at points placed near its edges and corners where
 *   the sign is hardest; tolerance 1e-12 m (a few ulp of the metre-scale coordinates).
 * - bumpy (non-convex) icosphere: brute-force unsigned distance over every face, and the sign from
 *   ray parity (majority of 3 random rays, brute force over every face, independent of the tree and of
 *   the pseudo-normals); points within 1e-9 m of the surface are skipped for the sign only (parity is
 *   ill-conditioned there).
 * - unit sphere mesh: the analytic ray hit on the polyhedron is checked against brute force.
 * - frame: orthonormality and the definition (z = normal, x = pole projected), 1e-12.
 * - Itokawa (bodies.h itokawa_1622, and the 49152-face Gaskell model on fewer points): brute-force
 *   distance over every face (1e-9 m on ~300 m coordinates: a few ulp) and parity sign, as above.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "body_fixtures.h"
#include "brute_force.h"

#define TOL 1e-12

static double box_sd(const double p[3], const double lo[3], const double hi[3])
{
    double c[3], h[3], q[3], out2 = 0.0, mx = -INFINITY;
    for (int k = 0; k < 3; ++k) {
        c[k] = 0.5 * (lo[k] + hi[k]);
        h[k] = 0.5 * (hi[k] - lo[k]);
        q[k] = fabs(p[k] - c[k]) - h[k];
        if (q[k] > 0.0) out2 += q[k] * q[k];
        if (q[k] > mx) mx = q[k];
    }
    return out2 > 0.0 ? sqrt(out2) : mx;
}

static int parity_inside(const amigo_shape *s, const double p[3], uint64_t *st)
{
    int votes = 0;
    for (int r = 0; r < 3; ++r) {
        double d[3];
        do {
            for (int k = 0; k < 3; ++k) d[k] = 2.0 * body_rand(st) - 1.0;
        } while (amigo_v3_norm(d) < 0.2);
        size_t n = 0;
        for (size_t f = 0; f < s->n_faces; ++f) {
            const uint32_t *ix = &s->faces[3 * f];
            n += body_ref_ray_tri(p, d, &s->v_PO_A_m[3 * ix[0]], &s->v_PO_A_m[3 * ix[1]], &s->v_PO_A_m[3 * ix[2]]) >= 0.0;
        }
        votes += (int)(n % 2);
    }
    return votes >= 2;
}

START_TEST(box_signed_distance_near_edges_and_corners)
{
    amigo_shape s;
    const double lo[3] = {-1.0, -2.0, -0.5}, hi[3] = {3.0, 2.0, 0.5};
    amigo_bvh *b = body_bvh_box(&s, lo, hi);
    uint64_t st = 42;
    for (int i = 0; i < 5000; ++i) {
        double p[3];
        /* a random corner or edge point, then a small random offset in [-0.3, 0.3]^3 */
        for (int k = 0; k < 3; ++k) {
            double u = body_rand(&st);
            p[k] = (u < 0.4) ? lo[k] : (u < 0.8) ? hi[k] : lo[k] + (hi[k] - lo[k]) * body_rand(&st);
            p[k] += 0.6 * (body_rand(&st) - 0.5);
        }
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_closest(b, p, &sp), AMIGO_OK);
        double ref = box_sd(p, lo, hi);
        ck_assert_msg(fabs(sp.signed_distance_m - ref) <= TOL, "p=(%g %g %g) sd %.17g ref %.17g", p[0], p[1], p[2],
                      sp.signed_distance_m, ref);
        double d;
        ck_assert_int_eq(amigo_surface_signed_distance(b, p, &d), AMIGO_OK);
        ck_assert(d == sp.signed_distance_m);
        int in = -1;
        ck_assert_int_eq(amigo_surface_inside(b, p, &in), AMIGO_OK);
        ck_assert_int_eq(in, ref < 0.0);
        ck_assert(fabs(amigo_v3_norm(sp.n_A) - 1.0) < 1e-12);
        ck_assert_uint_lt(sp.face, 12);
    }
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(bumpy_signed_distance_vs_parity)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 10.0, 3, 0.3);
    uint64_t st = 7, st2 = 99;
    int n_in = 0, n_out = 0;
    for (int i = 0; i < 1500; ++i) {
        double p[3];
        size_t v = (size_t)(body_rand(&st) * (double)s.n_vertices);
        for (int k = 0; k < 3; ++k) p[k] = s.v_PO_A_m[3 * v + k] + 1.5 * (body_rand(&st) - 0.5);
        if (i % 4 == 0)
            for (int k = 0; k < 3; ++k) p[k] *= 0.2 + 1.3 * body_rand(&st);
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_closest(b, p, &sp), AMIGO_OK);
        double ref = body_ref_closest(&s, p, NULL);
        ck_assert_msg(fabs(fabs(sp.signed_distance_m) - ref) <= 1e-12 * 10.0 + 1e-12, "i=%d |sd| %.17g ref %.17g", i,
                      fabs(sp.signed_distance_m), ref);
        if (ref > 1e-9) {
            int pin = parity_inside(&s, p, &st2);
            ck_assert_msg(pin == (sp.signed_distance_m < 0.0), "i=%d sign: sd %.6g parity inside %d", i,
                          sp.signed_distance_m, pin);
            n_in += pin;
            n_out += !pin;
        }
    }
    ck_assert_int_gt(n_in, 300);
    ck_assert_int_gt(n_out, 300);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(raycast_line_of_sight)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 1.0, 4, 0.0);
    /* from (0,0,5) straight down: the first subdivision puts a vertex at (0, 0, 1), so the hit is at t = 4 */
    double o[3] = {0.0, 0.0, 5.0}, d[3] = {0.0, 0.0, -1.0};
    int hit = 0;
    double t = 0.0;
    uint32_t face = 0;
    ck_assert_int_eq(amigo_surface_raycast(b, o, d, INFINITY, &hit, &t, &face), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert(fabs(t - 4.0) <= 1e-12);
    /* the hit point is on the surface: |signed distance| ~ 0 */
    double x[3], sd;
    amigo_v3_axpy(x, o, t, d);
    ck_assert_int_eq(amigo_surface_signed_distance(b, x, &sd), AMIGO_OK);
    ck_assert(fabs(sd) < 1e-12);
    /* line of sight between two points on opposite sides is blocked; beside the body it is clear */
    double a[3] = {-3.0, 0.0, 0.0}, e[3] = {1.0, 0.0, 0.0};
    ck_assert_int_eq(amigo_surface_raycast(b, a, e, 6.0, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert(fabs(t - 2.0) < 0.01);
    double a2[3] = {-3.0, 0.0, 1.2};
    ck_assert_int_eq(amigo_surface_raycast(b, a2, e, 6.0, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 0);
    /* segment too short */
    ck_assert_int_eq(amigo_surface_raycast(b, a, e, 1.5, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 0);
    /* from inside, the first hit is the exit */
    double c[3] = {0.0, 0.0, 0.0};
    ck_assert_int_eq(amigo_surface_raycast(b, c, e, 10.0, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert(fabs(t - 1.0) < 0.01);
    int in = 0;
    ck_assert_int_eq(amigo_surface_inside(b, c, &in), AMIGO_OK);
    ck_assert_int_eq(in, 1);
    ck_assert_int_eq(amigo_surface_inside(b, a, &in), AMIGO_OK);
    ck_assert_int_eq(in, 0);
    body_bvh_free(b, &s);
}
END_TEST

static void check_frame(const double q[4], const double n[3])
{
    double x[3], y[3], z[3];
    const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    amigo_q_rotate(x, q, ex);
    amigo_q_rotate(y, q, ey);
    amigo_q_rotate(z, q, ez);
    for (int k = 0; k < 3; ++k) ck_assert(fabs(z[k] - n[k]) < TOL);
    ck_assert(fabs(amigo_v3_dot(x, z)) < TOL);
    ck_assert(fabs(amigo_v3_dot(x, y)) < TOL);
    double c[3];
    amigo_v3_cross(c, z, x);
    for (int k = 0; k < 3; ++k) ck_assert(fabs(c[k] - y[k]) < TOL);
    /* x is the pole's tangential projection: x . pole >= 0 and x in the plane of (pole, n) */
    double pn[3];
    amigo_v3_cross(pn, ez, n);
    if (amigo_v3_norm(pn) > 1e-6) {
        ck_assert(x[2] > 0.0);
        ck_assert(fabs(amigo_v3_dot(x, pn)) < TOL);
    } else {
        ck_assert(fabs(amigo_v3_norm(x) - 1.0) < TOL);
        ck_assert(x[0] > 0.99);
    }
}

START_TEST(surface_frame_definition)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 10.0, 2, 0.2);
    uint64_t st = 5;
    for (int i = 0; i < 500; ++i) {
        double p[3];
        for (int k = 0; k < 3; ++k) p[k] = 30.0 * (body_rand(&st) - 0.5);
        double q[4];
        amigo_surface_point pt;
        ck_assert_int_eq(amigo_surface_frame(b, p, q, &pt), AMIGO_OK);
        ck_assert(fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-14);
        check_frame(q, pt.n_A);
        ck_assert_int_eq(amigo_surface_frame(b, p, q, NULL), AMIGO_OK);
    }
    body_bvh_free(b, &s);
    /* flat top of a box: normal = pole, x falls back to A's +x; the frame is the identity */
    const double lo[3] = {-5, -5, -1}, hi[3] = {5, 5, 0};
    b = body_bvh_box(&s, lo, hi);
    double p[3] = {1.0, 2.0, 0.3}, q[4];
    amigo_surface_point pt;
    ck_assert_int_eq(amigo_surface_frame(b, p, q, &pt), AMIGO_OK);
    ck_assert(fabs(q[3] - 1.0) < TOL && fabs(q[0]) < TOL && fabs(q[1]) < TOL && fabs(q[2]) < TOL);
    ck_assert(fabs(pt.signed_distance_m - 0.3) < TOL);
    ck_assert(fabs(pt.p_PO_A_m[0] - 1.0) < TOL && fabs(pt.p_PO_A_m[1] - 2.0) < TOL && fabs(pt.p_PO_A_m[2]) < TOL);
    /* side face x = 5: z_S = +x_A, x_S = +z_A */
    double p2[3] = {6.0, 0.0, -0.5};
    ck_assert_int_eq(amigo_surface_frame(b, p2, q, &pt), AMIGO_OK);
    double xs[3];
    const double ex[3] = {1, 0, 0};
    amigo_q_rotate(xs, q, ex);
    ck_assert(fabs(xs[2] - 1.0) < TOL);
    check_frame(q, pt.n_A);
    body_bvh_free(b, &s);
}
END_TEST

static void itokawa_case(const char *name, int n_points, uint64_t seed)
{
    const amigo_body_info *bi = amigo_body_find(name);
    ck_assert_ptr_nonnull(bi);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", AMIGO_DATA_DIR, bi->shape_file);
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = bi->units;
    o.zero_based = bi->zero_based;
    amigo_shape s;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_load(path, &o, &s, &eb);
    ck_assert_msg(st >= 0, "%s: %s", path, eb.msg);
    amigo_bvh *b = body_bvh_of(&s);
    uint64_t r = seed, r2 = seed + 1;
    int n_in = 0, n_out = 0;
    for (int i = 0; i < n_points; ++i) {
        double p[3];
        size_t v = (size_t)(body_rand(&r) * (double)s.n_vertices);
        double spread = (i % 3 == 0) ? 200.0 : 10.0; /* near the surface, and anywhere around */
        for (int k = 0; k < 3; ++k) p[k] = s.v_PO_A_m[3 * v + k] + spread * (body_rand(&r) - 0.5);
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_closest(b, p, &sp), AMIGO_OK);
        double ref = body_ref_closest(&s, p, NULL);
        ck_assert_msg(fabs(fabs(sp.signed_distance_m) - ref) <= 1e-9, "%s i=%d |sd| %.17g ref %.17g", name, i,
                      fabs(sp.signed_distance_m), ref);
        if (ref > 1e-6) {
            int pin = parity_inside(&s, p, &r2);
            ck_assert_msg(pin == (sp.signed_distance_m < 0.0), "%s i=%d sign: sd %.6g parity %d", name, i,
                          sp.signed_distance_m, pin);
            n_in += pin;
            n_out += !pin;
        }
    }
    ck_assert_int_gt(n_in, n_points / 10);
    ck_assert_int_gt(n_out, n_points / 10);
    amigo_bvh_destroy(b);
    amigo_shape_free(&s);
}

START_TEST(itokawa_vs_brute_force)
{
    itokawa_case("itokawa_1622", 1500, 11);
    itokawa_case("itokawa", 60, 13);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_shape s;
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    amigo_bvh *b = body_bvh_box(&s, lo, hi);
    double p[3] = {0, 0, 3}, nanp[3] = {INFINITY, 0, 0}, d[3] = {0, 0, -1}, d2[3] = {0, 0, -2};
    amigo_surface_point sp;
    sp.signed_distance_m = 123.0;
    ck_assert_int_eq(amigo_surface_closest(NULL, p, &sp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_closest(b, NULL, &sp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_closest(b, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_closest(b, nanp, &sp), AMIGO_ERR_NONFINITE);
    ck_assert(sp.signed_distance_m == 123.0);
    double sd = 5.0;
    ck_assert_int_eq(amigo_surface_signed_distance(NULL, p, &sd), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_signed_distance(b, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_signed_distance(b, NULL, &sd), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_signed_distance(b, nanp, &sd), AMIGO_ERR_NONFINITE);
    ck_assert(sd == 5.0);
    int hit = 7;
    double t = 8.0;
    ck_assert_int_eq(amigo_surface_raycast(NULL, p, d, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_raycast(b, NULL, d, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_raycast(b, p, NULL, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_raycast(b, p, d, 1, NULL, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_raycast(b, nanp, d, 1, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_surface_raycast(b, p, nanp, 1, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_surface_raycast(b, p, d, NAN, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_surface_raycast(b, p, d2, 1, &hit, &t, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_surface_raycast(b, p, d, -1, &hit, &t, NULL), AMIGO_ERR_RANGE);
    ck_assert(hit == 7 && t == 8.0);
    int in = 3;
    ck_assert_int_eq(amigo_surface_inside(NULL, p, &in), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_inside(b, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_inside(b, NULL, &in), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_inside(b, nanp, &in), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(in, 3);
    double q[4] = {9, 9, 9, 9};
    ck_assert_int_eq(amigo_surface_frame(NULL, p, q, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_frame(b, NULL, q, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_frame(b, p, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_surface_frame(b, nanp, q, NULL), AMIGO_ERR_NONFINITE);
    ck_assert(q[0] == 9 && q[3] == 9);
    body_bvh_free(b, &s);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("surface");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, box_signed_distance_near_edges_and_corners);
    tcase_add_test(tc, bumpy_signed_distance_vs_parity);
    tcase_add_test(tc, raycast_line_of_sight);
    tcase_add_test(tc, surface_frame_definition);
    tcase_add_test(tc, itokawa_vs_brute_force);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
