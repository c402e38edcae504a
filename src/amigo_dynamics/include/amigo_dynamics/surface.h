/**
 * @file surface.h
 * @brief Surface queries on an asteroid shape model through its BVH (bvh.h): closest point and
 *        signed distance (altitude), ray cast (line of sight, terrain checks), inside test, and
 *        the local surface frame S at a point.
 *
 * Signed distance: d = sign((r - p) . n_pseudo) |r - p|, with p the closest surface point and
 * n_pseudo the angle-weighted pseudo-normal of the feature p lies on (face interior: the face
 * normal; edge: normalised sum of the two face normals; vertex: angle-weighted vertex normal).
 * Baerentzen & Aanaes (IEEE TVCG 11(3), 2005) prove this sign is exact for a closed 2-manifold,
 * at edges and vertices too. |d| is continuous and d changes sign only on the surface, so d is
 * usable as an altitude root function for touchdown events.
 *
 * All queries are const, allocation-free and thread-safe on a built tree.
 * Positions are r_PO_A: relative to the shape-file origin O, asteroid_fixed (A), metres.
 */
#ifndef AMIGO_DYNAMICS_SURFACE_H
#define AMIGO_DYNAMICS_SURFACE_H

#include <stdint.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Tolerance on |dir| - 1 accepted by amigo_surface_raycast(). */
#define AMIGO_SURFACE_UNIT_TOL 1e-6

/** The surface point nearest a query point. */
typedef struct amigo_surface_point {
    double p_PO_A_m[3];        /**< [m] closest point on the surface, asteroid_fixed */
    double n_A[3];             /**< [-] outward unit normal there (face normal; angle-weighted pseudo-normal at edges/vertices) */
    uint32_t face;             /**< face index of the closest point */
    double signed_distance_m;  /**< [m] > 0 outside, < 0 inside (continuous: usable as an altitude root function) */
} amigo_surface_point;

/**
 * Closest surface point, its outward normal and the signed distance of @p r_PO_A_m.
 * @param b        the tree of the mesh
 * @param r_PO_A_m [m] query point, asteroid_fixed
 * @param out      result (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_surface_closest(const amigo_bvh *b, const double r_PO_A_m[3], amigo_surface_point *out);

/**
 * Signed distance (altitude) of a point: > 0 outside, < 0 inside.
 * @param d_m out: [m] signed distance (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_surface_signed_distance(const amigo_bvh *b, const double r_PO_A_m[3], double *d_m);

/**
 * First hit of the ray origin + t dir_A, 0 <= t <= t_max_m, with the surface (either side of a face).
 * @param origin_A_m [m] ray origin, asteroid_fixed
 * @param dir_A      [-] unit direction, asteroid_fixed (| |dir| - 1 | <= AMIGO_SURFACE_UNIT_TOL)
 * @param t_max_m    [m] largest distance along the ray, >= 0 (+INFINITY allowed)
 * @param hit        out: 1 when the surface is hit, 0 when nothing is hit
 * @param t_hit_m    out: [m] distance to the first hit (written only when *hit = 1); may be NULL
 * @param face       out: face of the first hit (written only when *hit = 1); may be NULL
 * @return AMIGO_OK, AMIGO_ERR_NULL (b, origin, dir or hit), AMIGO_ERR_NONFINITE,
 *         AMIGO_ERR_RANGE (dir not unit, t_max < 0)
 */
amigo_status amigo_surface_raycast(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3],
                                   double t_max_m, int *hit, double *t_hit_m, uint32_t *face);

/**
 * Inside test: 1 when the signed distance of the point is < 0 (exact pseudo-normal sign, see the
 * file comment), 0 outside or on the surface.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_surface_inside(const amigo_bvh *b, const double r_PO_A_m[3], int *inside);

/**
 * Local surface frame S at the surface point nearest @p r_PO_A_m: z_S = outward normal n_A of that
 * point (as in amigo_surface_closest()), x_S = projection of A's +z (the spin pole) onto the
 * tangent plane, normalised (where the normal is within 1e-6 rad of the pole: projection of A's
 * +x instead), y_S = z_S x x_S.
 * @param q_AS out: [-] quaternion mapping S components into A, scalar last (untouched on failure)
 * @param pt   out: the closest surface point (may be NULL)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE
 */
amigo_status amigo_surface_frame(const amigo_bvh *b, const double r_PO_A_m[3], double q_AS[4], amigo_surface_point *pt);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_SURFACE_H */
