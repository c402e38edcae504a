/* Unit tests of terrain_patch.h (local BVH patch for the contact queries).
 * Reference: the full 49152-face Itokawa tree (bvh.h / surface.h / contact.h on the whole mesh), which
 * the patch must reproduce for every query point inside its guarantee region (within bound_m + margin_m
 * of the CoM it was updated at; terrain_patch.h's exactness argument).
 * Tolerance: when both trees pick the same face the closest point is the same arithmetic on the same
 * vertices (identical); a tie between two faces sharing the nearest edge or vertex may pick the other
 * face, giving the same point computed from another vertex: a few ulp of the coordinates (~300 m on
 * Itokawa, ulp 5.7e-14 m). Points and distances: atol 1e-10 m (~2000 ulp: round-off headroom; a missing
 * face would show as an error of the order of a face size, metres). Normals: atol 1e-12 (unit vectors,
 * identical sums). Contact force: the spring law on the depth (K <= 200 N/m) and the depth rate, so
 * 1e-12 relative + K 1e-10 m absolute; torque the same times the reach (< 0.3 m).
 * Also: no terrain far above, the full tree outside the argument (travel > margin, deep inside), lazy
 * rebuilds, capacity refusal keeping the patch, and every negative status. */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/terrain_patch.h"
#include "amigo_dynamics/vec.h"
#include "amigo_check.h"
#include "body_meshes.h"

#define TOL_P_M 1e-10
#define TOL_N 1e-12

static amigo_shape g_shape;
static amigo_bvh *g_bvh;

static void world_up(void)
{
    const amigo_body_info *b = amigo_body_find("itokawa");
    ck_assert_ptr_nonnull(b);
    amigo_errbuf eb;
    ck_assert_msg(amigo_body_load_shape(b, NULL, &g_shape, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_int_eq(amigo_bvh_create(&g_shape, &g_bvh), AMIGO_OK);
}

static void world_down(void)
{
    amigo_bvh_destroy(g_bvh);
    amigo_shape_free(&g_shape);
}

static int near(double x, double ref, double rtol, double atol) { return fabs(x - ref) <= rtol * fabs(ref) + atol; }

static double bound_of(const amigo_contact_shape *g)
{
    double b = amigo_v3_norm(g->r_sphere_B_m) + g->sphere_radius_m;
    for (size_t k = 0; k < g->n_corners; ++k)
        if (amigo_v3_norm(g->r_corner_B_m[k]) > b) b = amigo_v3_norm(g->r_corner_B_m[k]);
    return b;
}

static const double k_sites[4][3] = {{20, 0, 200}, {-150, 30, 0}, {0, -80, 60}, {250, 0, 0}};

/* random point in the ball of radius r about c */
static void in_ball(uint64_t *st, const double c[3], double r, double q[3])
{
    double d[3];
    do {
        for (int k = 0; k < 3; ++k) d[k] = 2.0 * body_rand(st) - 1.0;
    } while (amigo_v3_dot(d, d) > 1.0);
    for (int k = 0; k < 3; ++k) q[k] = c[k] + r * d[k];
}

/* closest point, distance, pseudo-normal and signed distance on the patch = on the full mesh for query
 * points anywhere within bound + margin of a CoM up to rebuild_m from the patch centre (the edge of the
 * argument); on Itokawa (faces of ~4 m, larger than the patch) and on a fine bumpy sphere (faces of
 * ~0.3 m: the patch holds hundreds of faces, and a patch radius too small fails here) */
static void check_closest(const amigo_shape *shape, const amigo_bvh *bvh, const double sites[4][3], uint64_t seed,
                          int min_faces)
{
    amigo_terrain_patch_params p = amigo_terrain_patch_params_default();
    const amigo_robot_params rp = amigo_robot_params_default();
    p.bound_m = bound_of(&rp.contact_shape);
    const double reach = p.bound_m + p.margin_m, zero[3] = {0, 0, 0};
    uint64_t st = seed;
    long same_face = 0, compared = 0;
    size_t max_faces = 0, min_seen = (size_t)-1;
    for (int s = 0; s < 4; ++s) {
        double q_AS[4];
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_frame(bvh, sites[s], q_AS, &sp), AMIGO_OK);
        for (int trial = 0; trial < 15; ++trial) {
            /* a fresh patch centred at x0 (CoM 0.1 m inside .. d_on outside, moved about the site), then the
             * CoM x1 at 0.99 rebuild_m from the centre (no rebuild) */
            amigo_terrain_patch *tp = NULL;
            ck_assert_int_eq(amigo_terrain_patch_create(&p, shape, bvh, &tp), AMIGO_OK);
            const double h = -0.1 + (reach + 0.1) * body_rand(&st);
            double x0[3], x1[3], u[3];
            for (int k = 0; k < 3; ++k) x0[k] = sp.p_PO_A_m[k] + sp.n_A[k] * h + 0.6 * (body_rand(&st) - 0.5);
            amigo_terrain_patch_output o;
            ck_assert_int_eq(amigo_terrain_patch_update(tp, x0, p.margin_m, &o), AMIGO_OK);
            if (o.terrain == NULL) { amigo_terrain_patch_destroy(tp); continue; }
            ck_assert_int_eq(o.rebuilt, 1);
            in_ball(&st, zero, 1.0, u);
            amigo_v3_normalize(u);
            amigo_v3_axpy(x1, x0, 0.99 * p.rebuild_m, u);
            ck_assert_int_eq(amigo_terrain_patch_update(tp, x1, p.margin_m, &o), AMIGO_OK);
            if (o.terrain == NULL) { amigo_terrain_patch_destroy(tp); continue; } /* moved beyond d_on */
            ck_assert_int_eq(o.rebuilt, 0);
            ck_assert_ptr_ne(o.terrain, bvh);
            ck_assert_int_eq(o.full_mesh, 0);
            for (int i = 0; i < 60; ++i) {
                /* query points within reach of x1, half of them on the sphere of radius reach (the extreme) */
                double q[3];
                in_ball(&st, zero, 1.0, u);
                if (i % 2 == 0) amigo_v3_normalize(u);
                amigo_v3_axpy(q, x1, reach, u);
                amigo_bvh_closest_result a, b;
                ck_assert_int_eq(amigo_bvh_closest(o.terrain, q, &a), AMIGO_OK);
                ck_assert_int_eq(amigo_bvh_closest(bvh, q, &b), AMIGO_OK);
                ck_assert_msg(near(a.dist_m, b.dist_m, 0.0, TOL_P_M), "dist %.17g vs %.17g", a.dist_m, b.dist_m);
                for (int k = 0; k < 3; ++k) {
                    ck_assert_msg(near(a.p_PO_A_m[k], b.p_PO_A_m[k], 0.0, TOL_P_M), "p[%d] %.17g vs %.17g", k,
                                  a.p_PO_A_m[k], b.p_PO_A_m[k]);
                }
                uint32_t ff = 0;
                ck_assert_int_eq(amigo_terrain_patch_full_face(tp, a.face, &ff), AMIGO_OK);
                if (ff == b.face && a.feature == b.feature) {
                    ++same_face;
                    for (int k = 0; k < 3; ++k)
                        ck_assert(near(a.pseudo_normal_A[k], b.pseudo_normal_A[k], 0.0, TOL_N));
                }
                amigo_surface_point pa, pb;
                ck_assert_int_eq(amigo_surface_closest(o.terrain, q, &pa), AMIGO_OK);
                ck_assert_int_eq(amigo_surface_closest(bvh, q, &pb), AMIGO_OK);
                ck_assert_msg(near(pa.signed_distance_m, pb.signed_distance_m, 0.0, TOL_P_M), "sd %.17g vs %.17g",
                              pa.signed_distance_m, pb.signed_distance_m);
                ++compared;
            }
            amigo_terrain_patch_stats ps;
            ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
            ck_assert_int_eq(ps.n_rebuilds, 1);
            if (ps.n_faces > max_faces) max_faces = ps.n_faces;
            if (ps.n_faces < min_seen) min_seen = ps.n_faces;
            amigo_terrain_patch_destroy(tp);
        }
    }
    ck_assert_uint_lt(max_faces, 2000);             /* small: the point of the patch */
    ck_assert_uint_ge(min_seen, (size_t)min_faces); /* the mesh's scale */
    ck_assert_int_ge(compared, 1500);               /* most CoM positions were in reach */
    ck_assert_int_ge(same_face, compared * 9 / 10); /* ties are rare: the normals were compared */
}

START_TEST(closest_equals_full_mesh_itokawa)
{
    world_up();
    check_closest(&g_shape, g_bvh, k_sites, 7, 2);
    world_down();
}
END_TEST

START_TEST(closest_equals_full_mesh_fine)
{
    amigo_shape s;
    ck_assert_int_eq(body_mesh_icosphere(&s, 10.0, 5, 0.05), 0); /* 20480 faces, edges ~0.3 m */
    amigo_bvh *b = NULL;
    ck_assert_int_eq(amigo_bvh_create(&s, &b), AMIGO_OK);
    const double sites[4][3] = {{0, 0, 12}, {12, 1, 0}, {-5, -8, 3}, {2, 3, -11}};
    check_closest(&s, b, sites, 13, 100);
    amigo_bvh_destroy(b);
    body_mesh_free(&s);
}
END_TEST

/* the contact model (contact.h) on the patch = on the full mesh (port of the shim's former gtest) */
START_TEST(contact_equals_full_mesh)
{
    world_up();
    const amigo_robot_params rp = amigo_robot_params_default();
    const amigo_contact_params cp = amigo_contact_params_default();
    amigo_terrain_patch_params p = amigo_terrain_patch_params_default();
    p.bound_m = bound_of(&rp.contact_shape);
    const double K = fmax(cp.K_cube_npm, cp.K_sphere_npm);
    uint64_t st = 11;
    int active = 0;
    for (int s = 0; s < 4; ++s) {
        amigo_terrain_patch *tp = NULL;
        ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
        double q_AS[4];
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_frame(g_bvh, k_sites[s], q_AS, &sp), AMIGO_OK);
        for (int trial = 0; trial < 20; ++trial) {
            amigo_contact_pose pose;
            /* CoM 6 .. 12 cm above the surface (corners penetrate for the lower ones), tilted, moving */
            const double h = 0.0876 + 0.03 * (2.0 * body_rand(&st) - 1.0);
            for (int k = 0; k < 3; ++k)
                pose.r_BO_A_m[k] = sp.p_PO_A_m[k] + sp.n_A[k] * h + 0.2 * (2.0 * body_rand(&st) - 1.0);
            double q[4];
            for (int k = 0; k < 3; ++k) q[k] = q_AS[k] + 0.2 * (2.0 * body_rand(&st) - 1.0);
            q[3] = q_AS[3];
            const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            for (int k = 0; k < 4; ++k) pose.q_AB[k] = q[k] / n;
            for (int k = 0; k < 3; ++k) {
                pose.v_BO_A_mps[k] = 0.01 * (2.0 * body_rand(&st) - 1.0);
                pose.omega_BA_B_radps[k] = 0.01 * (2.0 * body_rand(&st) - 1.0);
            }
            amigo_terrain_patch_output o;
            ck_assert_int_eq(amigo_terrain_patch_update(tp, pose.r_BO_A_m, 0.0, &o), AMIGO_OK);
            ck_assert_ptr_nonnull(o.terrain);
            static const double sp0[AMIGO_CONTACT_MAX_POINTS][3]; /* stick springs relaxed (zero) */
            amigo_contact_output full, loc;
            const amigo_status sf = amigo_contact_eval(&cp, &rp.contact_shape, g_bvh, &pose, sp0, &full);
            const amigo_status sl = amigo_contact_eval(&cp, &rp.contact_shape, o.terrain, &pose, sp0, &loc);
            ck_assert_int_ge(sf, 0);
            ck_assert_int_eq(sl, sf); /* AMIGO_OK or AMIGO_INFO_CONTACT alike */
            ck_assert_int_eq(full.n_active, loc.n_active);
            active += full.n_active > 0;
            for (int k = 0; k < 3; ++k) {
                ck_assert(near(loc.F_A_n[k], full.F_A_n[k], 1e-12, K * TOL_P_M));
                ck_assert(near(loc.L_B_nm[k], full.L_B_nm[k], 1e-12, 0.3 * K * TOL_P_M));
            }
            for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) ck_assert(near(loc.depth_m[i], full.depth_m[i], 0.0, TOL_P_M));
        }
        amigo_terrain_patch_destroy(tp);
    }
    ck_assert_int_gt(active, 10); /* the comparison covered real contacts, not only misses */
    world_down();
}
END_TEST

/* which terrain: none far above, the patch near, lazily rebuilt, the full tree outside the argument */
START_TEST(selection_and_rebuilds)
{
    world_up();
    amigo_terrain_patch_params p = amigo_terrain_patch_params_default();
    p.bound_m = 0.2;
    amigo_terrain_patch *tp = NULL;
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
    amigo_terrain_patch_output o;
    const double far[3] = {0, 0, 2000};
    ck_assert_int_eq(amigo_terrain_patch_update(tp, far, 0.0, &o), AMIGO_OK);
    ck_assert_ptr_null(o.terrain);
    ck_assert(o.signed_distance_m > 1000.0);
    double q_AS[4];
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_frame(g_bvh, k_sites[0], q_AS, &sp), AMIGO_OK);
    /* just beyond d_on = bound + margin: none; just within: the patch */
    double r[3];
    amigo_v3_axpy(r, sp.p_PO_A_m, p.bound_m + p.margin_m + 0.01, sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, &o), AMIGO_OK);
    ck_assert_ptr_null(o.terrain);
    amigo_v3_axpy(r, sp.p_PO_A_m, 0.1, sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, &o), AMIGO_OK);
    ck_assert_ptr_nonnull(o.terrain);
    ck_assert_ptr_ne(o.terrain, g_bvh);
    ck_assert_int_eq(o.rebuilt, 1);
    ck_assert(near(o.signed_distance_m, 0.1, 0.0, 1e-9));
    const amigo_bvh *patch = o.terrain;
    amigo_terrain_patch_stats ps;
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    ck_assert_int_eq(ps.n_rebuilds, 1);
    ck_assert_uint_gt(ps.n_faces, 0);
    ck_assert_uint_eq(ps.n_faces, amigo_bvh_n_faces(patch));
    /* between bound and d_on: none when the travel cannot bring a contact point to the surface, else the
     * patch */
    double rt[3];
    amigo_v3_axpy(rt, sp.p_PO_A_m, p.bound_m + 0.1, sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, rt, 0.05, &o), AMIGO_OK);
    ck_assert_ptr_null(o.terrain);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, rt, 0.15, &o), AMIGO_OK);
    ck_assert_ptr_eq(o.terrain, patch);
    /* within rebuild_m of the centre: the same patch */
    /* the site frame's x axis in A (first column of R(q_AS)): a tangential move */
    const double x_S[3] = {1.0 - 2.0 * (q_AS[1] * q_AS[1] + q_AS[2] * q_AS[2]), 2.0 * (q_AS[0] * q_AS[1] + q_AS[2] * q_AS[3]),
                           2.0 * (q_AS[0] * q_AS[2] - q_AS[1] * q_AS[3])};
    double r2[3];
    amigo_v3_axpy(r2, r, 0.3, x_S);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r2, p.margin_m, &o), AMIGO_OK);
    ck_assert_ptr_eq(o.terrain, patch);
    ck_assert_int_eq(o.rebuilt, 0);
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    ck_assert_int_eq(ps.n_rebuilds, 1);
    /* beyond rebuild_m: rebuilt (same tree object, new patch) */
    amigo_v3_axpy(r2, r, 0.6, x_S);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r2, p.margin_m, &o), AMIGO_OK);
    ck_assert_int_eq(o.rebuilt, 1);
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    ck_assert_int_eq(ps.n_rebuilds, 2);
    /* travel beyond the margin: the full tree near the surface, none when even the travel cannot reach */
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 2.0 * p.margin_m, &o), AMIGO_OK);
    ck_assert_ptr_eq(o.terrain, g_bvh);
    ck_assert_int_eq(o.full_mesh, 1);
    double r3[3];
    amigo_v3_axpy(r3, sp.p_PO_A_m, p.bound_m + 2.0 * p.margin_m + 0.01, sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r3, 2.0 * p.margin_m, &o), AMIGO_OK);
    ck_assert_ptr_null(o.terrain);
    /* deep inside (fell through): the full tree */
    amigo_v3_axpy(r3, sp.p_PO_A_m, -(p.bound_m + p.margin_m + 0.5), sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r3, 0.0, &o), AMIGO_OK);
    ck_assert_ptr_eq(o.terrain, g_bvh);
    ck_assert_int_eq(o.full_mesh, 1);
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    ck_assert_int_eq(ps.n_full, 2);
    ck_assert_int_eq(ps.n_none, 4);
    ck_assert_int_eq(ps.n_updates, 10);
    amigo_terrain_patch_destroy(tp);
    world_down();
}
END_TEST

/* a patch that needs more faces than reserved is refused with the previous patch kept */
START_TEST(capacity)
{
    world_up();
    amigo_terrain_patch_params p = amigo_terrain_patch_params_default();
    double q_AS[4];
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_frame(g_bvh, k_sites[1], q_AS, &sp), AMIGO_OK);
    double r[3];
    amigo_v3_axpy(r, sp.p_PO_A_m, 0.1, sp.n_A);
    /* how many faces this patch needs */
    amigo_terrain_patch *tp = NULL;
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
    amigo_terrain_patch_output o;
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, &o), AMIGO_OK);
    amigo_terrain_patch_stats ps;
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    const size_t need = ps.n_faces;
    ck_assert_uint_ge(need, 2);
    amigo_terrain_patch_destroy(tp);
    /* exactly enough works; one less is refused */
    p.max_faces = need;
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, &o), AMIGO_OK);
    amigo_terrain_patch_destroy(tp);
    p.max_faces = need - 1;
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
    o.terrain = g_bvh;
    o.rebuilt = 7;
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, &o), AMIGO_ERR_CAPACITY);
    ck_assert_ptr_eq(o.terrain, g_bvh); /* untouched */
    ck_assert_int_eq(o.rebuilt, 7);
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, &ps), AMIGO_OK);
    ck_assert_int_eq(ps.n_rebuilds, 0);
    ck_assert_uint_eq(ps.n_faces, 0);
    uint32_t ff = 0;
    ck_assert_int_eq(amigo_terrain_patch_full_face(tp, 0, &ff), AMIGO_ERR_STATE);
    amigo_terrain_patch_destroy(tp);
    world_down();
}
END_TEST

START_TEST(negative_statuses)
{
    world_up();
    amigo_terrain_patch_params p = amigo_terrain_patch_params_default();
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_terrain_patch_params_validate(NULL), AMIGO_ERR_NULL);
    amigo_terrain_patch_params bad = p;
    bad.bound_m = NAN;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);
    bad = p;
    bad.margin_m = 0.0;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);
    bad = p;
    bad.rebuild_m = -1.0;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);
    bad = p;
    bad.rebuild_m = INFINITY;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);
    bad = p;
    bad.max_faces = 0;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);
    bad = p;
    bad.max_faces = (size_t)UINT32_MAX;
    ck_assert_int_eq(amigo_terrain_patch_params_validate(&bad), AMIGO_ERR_PARAM);

    amigo_terrain_patch *tp = NULL;
    ck_assert_int_eq(amigo_terrain_patch_create(NULL, &g_shape, g_bvh, &tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_create(&p, NULL, g_bvh, &tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, NULL, &tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, NULL), AMIGO_ERR_NULL);
    bad = p;
    bad.bound_m = -1.0;
    ck_assert_int_eq(amigo_terrain_patch_create(&bad, &g_shape, g_bvh, &tp), AMIGO_ERR_PARAM);
    amigo_shape other = g_shape;
    other.n_faces = g_shape.n_faces - 1; /* not the tree's mesh */
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &other, g_bvh, &tp), AMIGO_ERR_MESH);
    other = g_shape;
    other.n_faces = 0;
    ck_assert_int_eq(amigo_terrain_patch_create(&p, &other, g_bvh, &tp), AMIGO_ERR_MESH);
    ck_assert_ptr_null(tp);

    ck_assert_int_eq(amigo_terrain_patch_create(&p, &g_shape, g_bvh, &tp), AMIGO_OK);
    const double r[3] = {0, 0, 300};
    amigo_terrain_patch_output o;
    o.rebuilt = 5;
    ck_assert_int_eq(amigo_terrain_patch_update(NULL, r, 0.0, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, NULL, 0.0, &o), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, 0.0, NULL), AMIGO_ERR_NULL);
    const double rn[3] = {0, NAN, 300};
    ck_assert_int_eq(amigo_terrain_patch_update(tp, rn, 0.0, &o), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, NAN, &o), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, INFINITY, &o), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, r, -0.1, &o), AMIGO_ERR_RANGE);
    ck_assert_int_eq(o.rebuilt, 5); /* untouched */
    uint32_t ff = 3;
    ck_assert_int_eq(amigo_terrain_patch_full_face(NULL, 0, &ff), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_full_face(tp, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_full_face(tp, 0, &ff), AMIGO_ERR_STATE); /* no patch yet */
    double q_AS[4];
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_frame(g_bvh, k_sites[2], q_AS, &sp), AMIGO_OK);
    double x[3];
    amigo_v3_axpy(x, sp.p_PO_A_m, 0.1, sp.n_A);
    ck_assert_int_eq(amigo_terrain_patch_update(tp, x, 0.0, &o), AMIGO_OK);
    ck_assert_ptr_nonnull(o.terrain);
    const uint32_t nf = (uint32_t)amigo_bvh_n_faces(o.terrain);
    ck_assert_int_eq(amigo_terrain_patch_full_face(tp, nf, &ff), AMIGO_ERR_RANGE);
    ck_assert_uint_eq(ff, 3);
    ck_assert_int_eq(amigo_terrain_patch_full_face(tp, nf - 1, &ff), AMIGO_OK);
    ck_assert_uint_lt(ff, g_shape.n_faces);
    amigo_terrain_patch_stats ps;
    ck_assert_int_eq(amigo_terrain_patch_get_stats(NULL, &ps), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_terrain_patch_get_stats(tp, NULL), AMIGO_ERR_NULL);
    amigo_terrain_patch_destroy(tp);
    amigo_terrain_patch_destroy(NULL);
    world_down();
}
END_TEST

int main(void)
{
    Suite *su = suite_create("terrain_patch");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, closest_equals_full_mesh_itokawa);
    tcase_add_test(tc, closest_equals_full_mesh_fine);
    tcase_add_test(tc, contact_equals_full_mesh);
    tcase_add_test(tc, selection_and_rebuilds);
    tcase_add_test(tc, capacity);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(su, tc);
    return amigo_check_run(su);
}
