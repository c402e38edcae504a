/* Terrain fixtures of the BODY tests (bvh, surface, contact, robot, planar): a test mesh of
 * body_meshes.h and its AABB tree (bvh.h) in one call, each creation step asserted, and freed in one.
 * Usage:  amigo_shape s;  amigo_bvh *b = body_bvh_icosphere(&s, 50.0, 3, 0.25);  ...  body_bvh_free(b, &s);
 * Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_BODY_FIXTURES_H
#define AMIGO_DYNAMICS_TEST_BODY_FIXTURES_H

#include <check.h>

#include "amigo_dynamics/bvh.h"
#include "body_meshes.h"

/* The tree of a mesh already in s (asserts amigo_bvh_create == AMIGO_OK). */
static inline amigo_bvh *body_bvh_of(const amigo_shape *s)
{
    amigo_bvh *b = NULL;
    ck_assert_int_eq(amigo_bvh_create(s, &b), AMIGO_OK);
    return b;
}

/* Axis-aligned box [lo, hi] (body_mesh_box) into s, and its tree. */
static inline amigo_bvh *body_bvh_box(amigo_shape *s, const double lo[3], const double hi[3])
{
    ck_assert_int_eq(body_mesh_box(s, lo, hi), 0);
    return body_bvh_of(s);
}

/* Icosphere (body_mesh_icosphere: radius R, 20 * 4^level faces, bumpy) into s, and its tree. */
static inline amigo_bvh *body_bvh_icosphere(amigo_shape *s, double R, int level, double bumpy)
{
    ck_assert_int_eq(body_mesh_icosphere(s, R, level, bumpy), 0);
    return body_bvh_of(s);
}

/* Flat ground for the contact tests: the box [-50, 50] x [-50, 50] x [-10, 0] m (top face z = 0, normal +z;
 * the edges 50 m away from anything a test puts near the origin). */
static inline amigo_bvh *body_bvh_flat_patch(amigo_shape *s)
{
    const double lo[3] = {-50.0, -50.0, -10.0}, hi[3] = {50.0, 50.0, 0.0};
    return body_bvh_box(s, lo, hi);
}

/* Destroy the tree and free the mesh. */
static inline void body_bvh_free(amigo_bvh *b, amigo_shape *s)
{
    amigo_bvh_destroy(b);
    body_mesh_free(s);
}

#endif /* AMIGO_DYNAMICS_TEST_BODY_FIXTURES_H */
