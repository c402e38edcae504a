/**
 * @file terrain_patch.h
 * @brief Local terrain patch: a small BVH over the faces of the asteroid mesh near one robot, on which
 *        the contact model's closest-point queries (contact.h through robot.h's world.terrain) give the
 *        same answers as on the whole mesh, at a fraction of the cost.
 *
 * Why: the contact model queries the closest surface point of every cube corner and of the sphere
 * centre in every right-hand-side evaluation; on the 49152-face Itokawa tree that was ~80 % of the
 * dynamics node's time for robots at rest. A patch of a few tens of faces answers the same queries
 * several times faster.
 *
 * Exactness argument (why the contact is the same as on the full mesh). Notation: c the patch centre,
 * x the CoM at the update, b = params.bound_m (every contact query point q lies within b of the CoM),
 * m = params.margin_m (the CoM moves at most m during the coming step: the caller's travel_m <= m),
 * R = params.rebuild_m (the patch is rebuilt around x when |x - c| > R), d(.) the unsigned distance to
 * the full mesh, d_on = b + m.
 *  - With t = the caller's travel bound (t <= m here): when the signed distance of x exceeds b + t, no
 *    query point can reach the surface within the step (d(q) >= d(x') - b >= d(x) - t - b > 0): the
 *    update returns no terrain (robot.h: terrain NULL = no contact), whatever the patch.
 *  - Otherwise, for any query point q during the step (CoM x' with |x' - x| <= m, |q - x'| <= b):
 *    d(q) <= d(x') + b <= d(x) + m + b <= d_on + m + b, and its nearest mesh point p satisfies
 *    |p - c| <= d(q) + |q - x'| + |x' - x| + |x - c| <= (d_on + m + b) + b + m + R = P_min.
 *    The patch holds every face whose distance to c is <= P = P_min + R (one R of slack); a face is
 *    kept when |g - c| - rho <= P (g its centroid, rho its bounding radius about g), which includes
 *    every face within P of c since dist(c, face) >= |g - c| - rho. Every face touching p (the whole
 *    1-ring of p's feature) is within |p - c| <= P of c, so the patch contains the nearest face of q
 *    and the faces around its feature: amigo_bvh_closest() on the patch returns the same distance, and
 *    the same point and pseudo-normal (face normals are computed from the same vertices; pseudo-normal
 *    sums run over the same faces in the same order; ties between faces sharing a feature may pick
 *    the other face, giving the same point to round-off). Boundary edges of the patch use the face
 *    normal, but no query's nearest point reaches the patch boundary.
 *  - When the caller's travel bound exceeds m (and x is within b + t of the surface), or the CoM is
 *    deeper than d_on inside the mesh, the argument does not hold and the update returns the full tree
 *    (exact, slower). The travel bound must be a true bound: the result is exact only under it.
 *
 * Allocation happens only in amigo_terrain_patch_create() (capacity params.max_faces faces); updates
 * rebuild the patch in place (bvh.h amigo_bvh_build()). Positions are r_PO_A: relative to the shape-file
 * origin O, asteroid_fixed components, metres. Face indices of results on the patch are patch-local;
 * amigo_terrain_patch_full_face() maps them to the full mesh's.
 */
#ifndef AMIGO_DYNAMICS_TERRAIN_PATCH_H
#define AMIGO_DYNAMICS_TERRAIN_PATCH_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Patch geometry and capacity. Validate with amigo_terrain_patch_params_validate(). */
typedef struct amigo_terrain_patch_params {
    double bound_m;   /**< [m] reach of the contact shape from the CoM (largest corner distance, sphere centre
                           distance + radius), > 0 */
    double margin_m;  /**< [m] largest CoM travel within one step the patch is valid for, > 0 */
    double rebuild_m; /**< [m] CoM distance from the patch centre that triggers a rebuild, > 0 */
    size_t max_faces; /**< [-] capacity of the patch in faces (3 max_faces vertices), >= 1 */
} amigo_terrain_patch_params;

/** The patch (opaque: it owns its tree). */
typedef struct amigo_terrain_patch amigo_terrain_patch;

/** Result of an update: the terrain for the coming step. */
typedef struct amigo_terrain_patch_output {
    const amigo_bvh *terrain;  /**< NULL (no contact possible within the step), the patch, or the full tree */
    int full_mesh;             /**< 1 when terrain is the full tree (the patch's guarantee does not hold) */
    int rebuilt;               /**< 1 when this update rebuilt the patch */
    double signed_distance_m;  /**< [m] signed distance of the CoM to the full mesh (> 0 outside) */
} amigo_terrain_patch_output;

/** Counters since create. */
typedef struct amigo_terrain_patch_stats {
    long n_updates;     /**< [-] updates that succeeded */
    long n_rebuilds;    /**< [-] patch rebuilds */
    long n_full;        /**< [-] updates that returned the full tree */
    long n_none;        /**< [-] updates that returned no terrain */
    size_t n_faces;     /**< [-] faces in the current patch (0 before the first rebuild) */
} amigo_terrain_patch_stats;

/** @return defaults: bound 0.2 m, margin 0.25 m, rebuild 0.5 m, capacity 4096 faces. */
amigo_terrain_patch_params amigo_terrain_patch_params_default(void);

/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (a length not finite or <= 0, max_faces 0 or
 *          > UINT32_MAX / 12) */
amigo_status amigo_terrain_patch_params_validate(const amigo_terrain_patch_params *p);

/**
 * Create a patch over a mesh and its tree (both borrowed: they must outlive the patch and not change).
 * @param p        validated parameters (copied)
 * @param full     the asteroid mesh the tree was built from (amigo_bvh_create(full, ...))
 * @param full_bvh its tree (the distance test and the full-mesh fallback)
 * @param out      the patch (written only on success; free with amigo_terrain_patch_destroy())
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (invalid @p p), AMIGO_ERR_MESH (@p full has no faces,
 *         or a face count different from the tree's), AMIGO_ERR_NOMEM
 */
amigo_status amigo_terrain_patch_create(const amigo_terrain_patch_params *p, const amigo_shape *full,
                                        const amigo_bvh *full_bvh, amigo_terrain_patch **out);

/**
 * The terrain for the coming step with the CoM at @p r_BO_A_m: one full-tree distance query; none when
 * the signed distance exceeds bound_m + travel_m; else the patch (travel_m <= margin_m), rebuilt in place
 * (allocation-free, O(full faces)) when the CoM is more than rebuild_m from its centre, or the full tree
 * (travel_m > margin_m, or deeper than bound_m + margin_m inside). See the file comment.
 * @param tp        the patch
 * @param r_BO_A_m  [m] CoM relative to O, asteroid_fixed
 * @param travel_m  [m] the caller's upper bound of the CoM travel over the step, >= 0 (e.g. dt (|v| + a_max dt))
 * @param out       the terrain (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (position or travel), AMIGO_ERR_RANGE (travel < 0),
 *         AMIGO_ERR_CAPACITY (the patch would need more than max_faces faces: the previous patch is kept;
 *         raise max_faces or lower rebuild_m / margin_m), AMIGO_ERR_MESH or AMIGO_ERR_INTERNAL (from the
 *         rebuild; a bug: the full mesh passed amigo_bvh_create())
 */
amigo_status amigo_terrain_patch_update(amigo_terrain_patch *tp, const double r_BO_A_m[3], double travel_m,
                                        amigo_terrain_patch_output *out);

/**
 * Map a face index of a result on the patch tree to the full mesh's face index.
 * @param patch_face face index reported by a query on the patch (amigo_bvh_closest_result.face)
 * @param full_face  out: the full mesh's face index (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_STATE (no patch built yet), AMIGO_ERR_RANGE (index out of range)
 */
amigo_status amigo_terrain_patch_full_face(const amigo_terrain_patch *tp, uint32_t patch_face, uint32_t *full_face);

/** @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_terrain_patch_get_stats(const amigo_terrain_patch *tp, amigo_terrain_patch_stats *out);

/** Release a patch (NULL-safe; the borrowed mesh and tree are not touched). */
void amigo_terrain_patch_destroy(amigo_terrain_patch *tp);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_TERRAIN_PATCH_H */
