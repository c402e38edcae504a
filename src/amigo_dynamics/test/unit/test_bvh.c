/* Unit tests of bvh.h (AABB tree, closest point, ray cast).
 * References: brute force over every face with an INDEPENDENT point-triangle distance written here
 * (plane projection + barycentric inside test, else the nearest of the three clamped segments) and an
 * independent ray-plane intersection; the tree must return the same minimum. Tolerance: 1e-12 m
 * absolute + 1e-12 relative on metre-scale geometry (two algorithms computing the same distance in
 * double precision agree to a few ulp of the coordinates); ray parameters likewise.
 * Every negative status of every public function is exercised. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/vec.h"
#include "body_fixtures.h"
#include "brute_force.h"

#define TOL_ABS 1e-12
#define TOL_REL 1e-12

static void rand_dir(uint64_t *st, double d[3])
{
    do {
        for (int k = 0; k < 3; ++k) d[k] = 2.0 * body_rand(st) - 1.0;
    } while (amigo_v3_norm(d) > 1.0 || amigo_v3_norm(d) < 0.1);
    amigo_v3_normalize(d);
}

static int close_enough(double x, double ref) { return fabs(x - ref) <= TOL_REL * fabs(ref) + TOL_ABS; }

START_TEST(build_and_structure)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 100.0, 4, 0.2);
    ck_assert_uint_eq(s.n_faces, 5120);
    ck_assert_uint_eq(amigo_bvh_n_faces(b), 5120);
    ck_assert_uint_le(amigo_bvh_n_nodes(b), 2 * 5120 - 1);
    ck_assert_uint_ge(amigo_bvh_n_nodes(b), 2 * (5120 / AMIGO_BVH_LEAF_MAX) - 1);
    /* a balanced-enough tree: depth well under the traversal stack */
    ck_assert_int_le(amigo_bvh_depth(b), 40);
    ck_assert_int_ge(amigo_bvh_depth(b), 11); /* >= log2(5120/4) + 1 */
    double lo[3], hi[3];
    ck_assert_int_eq(amigo_bvh_bounds(b, lo, hi), AMIGO_OK);
    for (int k = 0; k < 3; ++k) {
        double mn = INFINITY, mx = -INFINITY;
        for (size_t i = 0; i < s.n_vertices; ++i) {
            if (s.v_PO_A_m[3 * i + k] < mn) mn = s.v_PO_A_m[3 * i + k];
            if (s.v_PO_A_m[3 * i + k] > mx) mx = s.v_PO_A_m[3 * i + k];
        }
        ck_assert(lo[k] == mn && hi[k] == mx);
    }
    /* face geometry is the shape's, normals unit and outward (centroid . n > 0 for a star-shaped mesh) */
    for (uint32_t f = 0; f < 5120; f += 37) {
        double v[9], n[3];
        ck_assert_int_eq(amigo_bvh_face(b, f, v, n), AMIGO_OK);
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) ck_assert(v[3 * j + k] == s.v_PO_A_m[3 * s.faces[3 * f + j] + k]);
        ck_assert(fabs(amigo_v3_norm(n) - 1.0) < 1e-14);
        double c[3] = {(v[0] + v[3] + v[6]) / 3, (v[1] + v[4] + v[7]) / 3, (v[2] + v[5] + v[8]) / 3};
        ck_assert(amigo_v3_dot(c, n) > 0.0);
    }
    ck_assert_int_eq(amigo_bvh_face(b, 0, NULL, NULL), AMIGO_OK);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(closest_matches_brute_force)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 50.0, 3, 0.25);
    uint64_t st = 12345;
    int n_face = 0, n_edge = 0, n_vert = 0;
    for (int i = 0; i < 3000; ++i) {
        double p[3], d[3];
        rand_dir(&st, d);
        /* radii from deep inside to far outside, many within 2 m of the surface */
        double r = (i % 3 == 0) ? 100.0 * body_rand(&st) : 50.0 * (1.0 + 0.6 * (body_rand(&st) - 0.5));
        amigo_v3_scale(p, r, d);
        if (i % 5 == 0) { /* near a random vertex: exercises the vertex and edge regions */
            size_t v = (size_t)(body_rand(&st) * (double)s.n_vertices);
            rand_dir(&st, d);
            amigo_v3_axpy(p, &s.v_PO_A_m[3 * v], 0.5 * body_rand(&st), d);
        }
        amigo_bvh_closest_result c;
        ck_assert_int_eq(amigo_bvh_closest(b, p, &c), AMIGO_OK);
        uint32_t fref = 0;
        double ref = body_ref_closest(&s, p, &fref);
        ck_assert_msg(close_enough(c.dist_m, ref), "i=%d dist %.17g ref %.17g", i, c.dist_m, ref);
        double dd[3];
        amigo_v3_sub(dd, p, c.p_PO_A_m);
        ck_assert(close_enough(amigo_v3_norm(dd), ref));
        /* the returned point lies on the returned face */
        const uint32_t *ix = &s.faces[3 * c.face];
        double on = body_ref_tri_dist(c.p_PO_A_m, &s.v_PO_A_m[3 * ix[0]], &s.v_PO_A_m[3 * ix[1]], &s.v_PO_A_m[3 * ix[2]]);
        ck_assert(on <= 1e-11);
        ck_assert(fabs(amigo_v3_norm(c.pseudo_normal_A) - 1.0) < 1e-12);
        n_face += c.feature == AMIGO_BVH_FEATURE_FACE;
        n_edge += c.feature == AMIGO_BVH_FEATURE_EDGE;
        n_vert += c.feature == AMIGO_BVH_FEATURE_VERTEX;
    }
    /* the sample must exercise every feature type */
    ck_assert_int_gt(n_face, 100);
    ck_assert_int_gt(n_edge, 100);
    ck_assert_int_gt(n_vert, 30);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(closest_on_box_closed_form)
{
    amigo_shape s;
    const double lo[3] = {-1.0, -2.0, -3.0}, hi[3] = {1.0, 2.0, 3.0};
    amigo_bvh *b = body_bvh_box(&s, lo, hi);
    /* corner region */
    double p[3] = {2.0, 3.0, 4.0};
    amigo_bvh_closest_result c;
    ck_assert_int_eq(amigo_bvh_closest(b, p, &c), AMIGO_OK);
    ck_assert(close_enough(c.dist_m, sqrt(3.0)));
    ck_assert_int_eq(c.feature, AMIGO_BVH_FEATURE_VERTEX);
    /* vertex pseudo-normal of a box corner: angle-weighted = (1,1,1)/sqrt 3 */
    for (int k = 0; k < 3; ++k) ck_assert(close_enough(c.pseudo_normal_A[k], 1.0 / sqrt(3.0)));
    /* edge region: x = 1 and y = 2 edge */
    double q[3] = {2.0, 3.0, 0.5};
    ck_assert_int_eq(amigo_bvh_closest(b, q, &c), AMIGO_OK);
    ck_assert(close_enough(c.dist_m, sqrt(2.0)));
    /* the box's face diagonals are edges too, so only check the pseudo-normal when the edge is a box edge */
    ck_assert(close_enough(c.pseudo_normal_A[0], 1.0 / sqrt(2.0)));
    ck_assert(close_enough(c.pseudo_normal_A[1], 1.0 / sqrt(2.0)));
    ck_assert(close_enough(c.pseudo_normal_A[2], 0.0));
    /* inside, nearest the x = 1 face */
    double r[3] = {0.7, 0.1, 0.2};
    ck_assert_int_eq(amigo_bvh_closest(b, r, &c), AMIGO_OK);
    ck_assert(close_enough(c.dist_m, 0.3));
    ck_assert(close_enough(c.pseudo_normal_A[0], 1.0));
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(raycast_matches_brute_force)
{
    amigo_shape s;
    amigo_bvh *b = body_bvh_icosphere(&s, 50.0, 3, 0.25);
    uint64_t st = 987;
    int n_hit = 0, n_miss = 0;
    for (int i = 0; i < 2000; ++i) {
        double o[3], d[3];
        rand_dir(&st, o);
        amigo_v3_scale(o, 30.0 + 100.0 * body_rand(&st), o);
        rand_dir(&st, d);
        double scale = 0.5 + 2.0 * body_rand(&st); /* non-unit direction: t in units of |d| */
        amigo_v3_scale(d, scale, d);
        double tmax = (i % 4 == 0) ? INFINITY : 150.0 * body_rand(&st);
        double tref = INFINITY;
        size_t nref = 0;
        for (size_t f = 0; f < s.n_faces; ++f) {
            const uint32_t *ix = &s.faces[3 * f];
            double t = body_ref_ray_tri(o, d, &s.v_PO_A_m[3 * ix[0]], &s.v_PO_A_m[3 * ix[1]], &s.v_PO_A_m[3 * ix[2]]);
            if (t >= 0.0 && t <= tmax) {
                ++nref;
                if (t < tref) tref = t;
            }
        }
        int hit = -1;
        double t = -1.0;
        uint32_t face = UINT32_MAX;
        ck_assert_int_eq(amigo_bvh_raycast(b, o, d, tmax, &hit, &t, &face), AMIGO_OK);
        size_t cnt = 0;
        ck_assert_int_eq(amigo_bvh_raycount(b, o, d, tmax, &cnt), AMIGO_OK);
        ck_assert_uint_eq(cnt, nref);
        if (nref > 0) {
            ck_assert_int_eq(hit, 1);
            ck_assert_msg(close_enough(t, tref), "t %.17g ref %.17g", t, tref);
            ck_assert_uint_lt(face, s.n_faces);
            ++n_hit;
        } else {
            ck_assert_int_eq(hit, 0);
            ck_assert(t == -1.0 && face == UINT32_MAX); /* untouched */
            ++n_miss;
        }
    }
    ck_assert_int_gt(n_hit, 300);
    ck_assert_int_gt(n_miss, 300);
    /* NULL t_hit / face are allowed */
    double o[3] = {0, 0, 200}, d[3] = {0, 0, -1};
    int hit = 0;
    ck_assert_int_eq(amigo_bvh_raycast(b, o, d, INFINITY, &hit, NULL, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    body_bvh_free(b, &s);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_shape s;
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    ck_assert_int_eq(body_mesh_box(&s, lo, hi), 0);
    amigo_bvh *b = NULL;
    ck_assert_int_eq(amigo_bvh_create(NULL, &b), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_create(&s, NULL), AMIGO_ERR_NULL);
    ck_assert_ptr_null(b);
    amigo_shape bad = s;
    bad.n_faces = 0;
    ck_assert_int_eq(amigo_bvh_create(&bad, &b), AMIGO_ERR_MESH);
    bad = s;
    bad.faces = NULL;
    ck_assert_int_eq(amigo_bvh_create(&bad, &b), AMIGO_ERR_MESH);
    s.faces[5] = 8; /* index out of range */
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_ERR_MESH);
    s.faces[5] = 2;
    s.faces[1] = s.faces[0]; /* repeated index: degenerate */
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_ERR_MESH);
    s.faces[1] = 2;
    double keep = s.v_PO_A_m[4];
    s.v_PO_A_m[4] = NAN;
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_ERR_MESH);
    s.v_PO_A_m[4] = keep;
    /* collinear face */
    double keep3[3];
    amigo_v3_copy(keep3, &s.v_PO_A_m[3 * 2]);
    s.v_PO_A_m[6] = 3.0; s.v_PO_A_m[7] = -1.0; s.v_PO_A_m[8] = -1.0; /* v2 on the line v0-v1 */
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_ERR_MESH);
    amigo_v3_copy(&s.v_PO_A_m[3 * 2], keep3);
    ck_assert_ptr_null(b);
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_OK);

    double p[3] = {0, 0, 3}, nanp[3] = {0, NAN, 0}, d[3] = {0, 0, -1}, z[3] = {0, 0, 0};
    amigo_bvh_closest_result c;
    c.dist_m = -7.0;
    ck_assert_int_eq(amigo_bvh_closest(NULL, p, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_closest(b, NULL, &c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_closest(b, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_closest(b, nanp, &c), AMIGO_ERR_NONFINITE);
    ck_assert(c.dist_m == -7.0);
    int hit = -1;
    double t = -1;
    size_t n = 99;
    ck_assert_int_eq(amigo_bvh_raycast(NULL, p, d, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycast(b, NULL, d, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, NULL, 1, &hit, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, d, 1, NULL, &t, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycast(b, nanp, d, 1, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, nanp, 1, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, d, NAN, &hit, &t, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, z, 1, &hit, &t, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, d, -1, &hit, &t, NULL), AMIGO_ERR_RANGE);
    ck_assert(hit == -1 && t == -1);
    ck_assert_int_eq(amigo_bvh_raycount(NULL, p, d, 1, &n), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycount(b, p, d, 1, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_raycount(b, p, nanp, 1, &n), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_bvh_raycount(b, p, z, 1, &n), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_bvh_raycount(b, p, d, -2, &n), AMIGO_ERR_RANGE);
    ck_assert_uint_eq(n, 99);
    /* a segment that stops short of the box does not hit, one that reaches it does */
    ck_assert_int_eq(amigo_bvh_raycast(b, p, d, 1.5, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 0);
    ck_assert_int_eq(amigo_bvh_raycast(b, p, d, 2.5, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert(close_enough(t, 2.0));
    double lo2[3], hi2[3];
    ck_assert_int_eq(amigo_bvh_bounds(NULL, lo2, hi2), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_bounds(b, NULL, hi2), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_bounds(b, lo2, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_face(NULL, 0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_face(b, 12, NULL, NULL), AMIGO_ERR_RANGE);
    ck_assert_uint_eq(amigo_bvh_n_faces(NULL), 0);
    ck_assert_uint_eq(amigo_bvh_n_nodes(NULL), 0);
    ck_assert_int_eq(amigo_bvh_depth(NULL), 0);
    amigo_bvh_destroy(NULL);
    body_bvh_free(b, &s);
}
END_TEST

/* amigo_bvh_create_capacity + amigo_bvh_build: the in-place build is the tree amigo_bvh_create() builds
 * (same structure, and the same closest-point results: the same arithmetic on the same inputs, so they
 * are compared for identity, as a determinism test does); a rebuild over another mesh in the same tree
 * equals a fresh tree of that mesh; a refused build keeps the previous tree. */
START_TEST(capacity_build_equals_create)
{
    amigo_shape big, small;
    ck_assert_int_eq(body_mesh_icosphere(&big, 100.0, 3, 0.2), 0);
    ck_assert_int_eq(body_mesh_icosphere(&small, 10.0, 2, 0.1), 0);
    amigo_bvh *cap = NULL, *ref_big = NULL, *ref_small = NULL;
    ck_assert_int_eq(amigo_bvh_create_capacity(big.n_faces, big.n_vertices, &cap), AMIGO_OK);
    ck_assert_uint_eq(amigo_bvh_n_faces(cap), 0);
    double p0[3] = {1, 2, 3}, lo[3], hi[3], dir[3] = {1, 0, 0};
    amigo_bvh_closest_result r0, r1;
    int hit = 0;
    size_t nh = 0;
    /* empty until the first build */
    ck_assert_int_eq(amigo_bvh_closest(cap, p0, &r0), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_bvh_bounds(cap, lo, hi), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_bvh_raycast(cap, p0, dir, 1.0, &hit, NULL, NULL), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_bvh_raycount(cap, p0, dir, 1.0, &nh), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_bvh_create(&big, &ref_big), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_create(&small, &ref_small), AMIGO_OK);
    const amigo_shape *meshes[3] = {&big, &small, &big};
    const amigo_bvh *refs[3] = {ref_big, ref_small, ref_big};
    uint64_t st = 99;
    for (int m = 0; m < 3; ++m) {
        ck_assert_int_eq(amigo_bvh_build(cap, meshes[m]), AMIGO_OK);
        ck_assert_uint_eq(amigo_bvh_n_faces(cap), amigo_bvh_n_faces(refs[m]));
        ck_assert_uint_eq(amigo_bvh_n_nodes(cap), amigo_bvh_n_nodes(refs[m]));
        ck_assert_int_eq(amigo_bvh_depth(cap), amigo_bvh_depth(refs[m]));
        for (int i = 0; i < 300; ++i) {
            double q[3];
            for (int k = 0; k < 3; ++k) q[k] = 260.0 * (body_rand(&st) - 0.5) * (m == 1 ? 0.1 : 1.0);
            ck_assert_int_eq(amigo_bvh_closest(cap, q, &r0), AMIGO_OK);
            ck_assert_int_eq(amigo_bvh_closest(refs[m], q, &r1), AMIGO_OK);
            ck_assert_uint_eq(r0.face, r1.face);
            ck_assert_int_eq((int)r0.feature, (int)r1.feature);
            ck_assert(r0.dist_m == r1.dist_m);
            for (int k = 0; k < 3; ++k) {
                ck_assert(r0.p_PO_A_m[k] == r1.p_PO_A_m[k]);
                ck_assert(r0.pseudo_normal_A[k] == r1.pseudo_normal_A[k]);
            }
        }
    }
    /* refused builds keep the tree (here: big) */
    amigo_shape bad = small;
    uint32_t faces_bad[3] = {0, 1, (uint32_t)small.n_vertices};
    bad.n_faces = 1;
    bad.faces = faces_bad;
    ck_assert_int_eq(amigo_bvh_build(cap, &bad), AMIGO_ERR_MESH);
    amigo_shape huge;
    ck_assert_int_eq(body_mesh_icosphere(&huge, 100.0, 4, 0.2), 0);
    ck_assert_int_eq(amigo_bvh_build(cap, &huge), AMIGO_ERR_CAPACITY);
    ck_assert_uint_eq(amigo_bvh_n_faces(cap), big.n_faces);
    ck_assert_int_eq(amigo_bvh_closest(cap, p0, &r0), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_closest(ref_big, p0, &r1), AMIGO_OK);
    ck_assert(r0.dist_m == r1.dist_m);
    /* negative statuses */
    amigo_bvh *x = NULL;
    ck_assert_int_eq(amigo_bvh_create_capacity(10, 10, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_create_capacity(0, 10, &x), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_bvh_create_capacity(10, 2, &x), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_bvh_create_capacity((size_t)UINT32_MAX, 10, &x), AMIGO_ERR_RANGE);
    ck_assert_ptr_null(x);
    ck_assert_int_eq(amigo_bvh_build(NULL, &big), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_build(cap, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_bvh_build(ref_big, &big), AMIGO_ERR_STATE); /* not a capacity tree */
    amigo_bvh_destroy(cap);
    amigo_bvh_destroy(ref_big);
    amigo_bvh_destroy(ref_small);
    body_mesh_free(&big);
    body_mesh_free(&small);
    body_mesh_free(&huge);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("bvh");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, build_and_structure);
    tcase_add_test(tc, closest_matches_brute_force);
    tcase_add_test(tc, closest_on_box_closed_form);
    tcase_add_test(tc, raycast_matches_brute_force);
    tcase_add_test(tc, negative_statuses);
    tcase_add_test(tc, capacity_build_equals_create);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
