/**
 * @file bvh.h
 * @brief Axis-aligned bounding-box tree (BVH) over the faces of an asteroid shape model, with the
 *        per-face data that exact surface queries need (surface.h builds on it).
 *
 * Built once from an amigo_shape (binned surface-area-heuristic split, at most
 * AMIGO_BVH_LEAF_MAX faces per leaf). The tree keeps its own copy of the geometry, so the shape may
 * be freed after amigo_bvh_create(). Besides the boxes it stores, per face, the unit face normal,
 * the three edge pseudo-normals (normalised sum of the two adjacent face normals) and the three
 * vertex pseudo-normals (angle-weighted, Baerentzen & Aanaes, IEEE TVCG 11(3) 2005), so that the
 * sign of a point's distance is correct at edges and vertices too.
 *
 * Queries are const, allocation-free and thread-safe on a built tree (fixed-size traversal stack).
 * Positions are r_PO_A: relative to the shape-file origin O, asteroid_fixed (A) components, metres.
 */
#ifndef AMIGO_DYNAMICS_BVH_H
#define AMIGO_DYNAMICS_BVH_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of faces in one leaf of the tree. */
#define AMIGO_BVH_LEAF_MAX 4

/** The tree (opaque, built once by amigo_bvh_create()). */
typedef struct amigo_bvh amigo_bvh;

/** Which feature of a triangle a closest point lies on (Ericson, Real-Time Collision Detection 5.1.5). */
typedef enum amigo_bvh_feature {
    AMIGO_BVH_FEATURE_FACE = 0,  /**< interior of the face */
    AMIGO_BVH_FEATURE_EDGE = 1,  /**< on an edge (index = edge k from vertex k to vertex k+1 mod 3) */
    AMIGO_BVH_FEATURE_VERTEX = 2 /**< at a vertex (index = vertex k) */
} amigo_bvh_feature;

/** Result of a closest-point query. */
typedef struct amigo_bvh_closest_result {
    double p_PO_A_m[3];        /**< [m] closest point on the mesh, asteroid_fixed */
    double pseudo_normal_A[3]; /**< [-] unit pseudo-normal of the feature the point lies on (outward) */
    double dist_m;             /**< [m] unsigned distance |r - p| */
    uint32_t face;             /**< index of the face (in the shape's face order) */
    amigo_bvh_feature feature; /**< face interior, edge or vertex */
    int feature_index;         /**< edge or vertex index within the face (0..2), 0 for the interior */
} amigo_bvh_closest_result;

/**
 * Build the tree over every face of @p s.
 * @param s    a mesh with n_faces >= 1 and finite vertices (a closed mesh gives correct signs
 *             everywhere; on an open mesh boundary edges use the face normal)
 * @param out  the new tree (written only on success; free with amigo_bvh_destroy())
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_MESH (no faces, an index out of range, a non-finite
 *         vertex or a degenerate face), AMIGO_ERR_NOMEM
 */
amigo_status amigo_bvh_create(const amigo_shape *s, amigo_bvh **out);

/**
 * Reserve a tree that amigo_bvh_build() (re)builds in place, without allocation, over meshes of up to
 * @p max_faces faces and @p max_vertices vertices (the build's scratch is kept with it). Used where a
 * tree is rebuilt in a loop, e.g. the local terrain patch (terrain_patch.h). The tree is empty until
 * the first successful build: queries on it return AMIGO_ERR_STATE, amigo_bvh_n_faces() 0.
 * @param max_faces    capacity in faces, >= 1
 * @param max_vertices capacity in vertices, >= 3
 * @param out          the new tree (written only on success; free with amigo_bvh_destroy())
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (a capacity out of range), AMIGO_ERR_NOMEM
 */
amigo_status amigo_bvh_create_capacity(size_t max_faces, size_t max_vertices, amigo_bvh **out);

/**
 * (Re)build a tree made by amigo_bvh_create_capacity() over @p s, in place: no allocation; the result
 * is the tree amigo_bvh_create() builds from the same mesh (same nodes, faces, normals, pseudo-normals).
 * The mesh is checked before anything is written: on AMIGO_ERR_MESH / AMIGO_ERR_CAPACITY the previous
 * tree is kept. The tree keeps its own copy of the geometry (@p s may change afterwards).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_STATE (the tree came from amigo_bvh_create()),
 *         AMIGO_ERR_MESH (as amigo_bvh_create()), AMIGO_ERR_CAPACITY (more faces or vertices than reserved),
 *         AMIGO_ERR_INTERNAL (the tree is then empty)
 */
amigo_status amigo_bvh_build(amigo_bvh *b, const amigo_shape *s);

/** Release a tree (NULL-safe). */
void amigo_bvh_destroy(amigo_bvh *b);

/** @return the number of faces in the tree (0 for NULL). */
size_t amigo_bvh_n_faces(const amigo_bvh *b);

/** @return the number of nodes in the tree (0 for NULL). */
size_t amigo_bvh_n_nodes(const amigo_bvh *b);

/** @return the depth of the tree (1 = a single leaf; 0 for NULL). */
int amigo_bvh_depth(const amigo_bvh *b);

/**
 * Bounding box of the whole mesh.
 * @param lo_A_m [m] lower corner, asteroid_fixed
 * @param hi_A_m [m] upper corner, asteroid_fixed
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_STATE (an empty capacity tree, amigo_bvh_create_capacity())
 */
amigo_status amigo_bvh_bounds(const amigo_bvh *b, double lo_A_m[3], double hi_A_m[3]);

/**
 * Closest point of the mesh to a point (exact; point-triangle distance after Ericson 5.1.5).
 * @param r_PO_A_m [m] query point, asteroid_fixed
 * @param out      result (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_STATE (an empty capacity tree)
 */
amigo_status amigo_bvh_closest(const amigo_bvh *b, const double r_PO_A_m[3], amigo_bvh_closest_result *out);

/**
 * Nearest intersection of the segment origin + t dir, 0 <= t <= t_max, with the mesh
 * (Moller & Trumbore 1997; both sides of a face count).
 * @param origin_A_m [m] ray origin, asteroid_fixed
 * @param dir_A      [-] direction (any non-zero length: t is in units of |dir|)
 * @param t_max      [-] largest parameter, >= 0 (may be +INFINITY)
 * @param hit        out: 1 when something is hit, 0 otherwise
 * @param t_hit      out: parameter of the nearest hit (untouched when *hit = 0); may be NULL
 * @param face       out: face of the nearest hit (untouched when *hit = 0); may be NULL
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (origin, dir or NaN t_max),
 *         AMIGO_ERR_RANGE (zero direction or t_max < 0), AMIGO_ERR_STATE (an empty capacity tree)
 */
amigo_status amigo_bvh_raycast(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3], double t_max,
                               int *hit, double *t_hit, uint32_t *face);

/**
 * Number of faces crossed by the segment origin + t dir, 0 <= t <= t_max (for parity inside tests:
 * a segment through an edge or a vertex may count that crossing more than once, so use a generic
 * direction). Same arguments and returns as amigo_bvh_raycast().
 * @param n_hits out: number of crossings
 */
amigo_status amigo_bvh_raycount(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3], double t_max,
                                size_t *n_hits);

/**
 * Geometry of one face as the tree stores it.
 * @param face       face index (< amigo_bvh_n_faces())
 * @param v_A_m      out: [m] the three vertices (9 values, counter-clockwise from outside), may be NULL
 * @param n_A        out: [-] unit outward face normal, may be NULL
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (face out of range)
 */
amigo_status amigo_bvh_face(const amigo_bvh *b, uint32_t face, double v_A_m[9], double n_A[3]);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_BVH_H */
