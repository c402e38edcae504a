/**
 * @file field_cache.h
 * @brief A local Taylor model of an exact gravity field (amigo_field, e.g. polygrav.h) about an anchor
 *        point, re-anchored (one exact evaluation) when the query point moves away: for integrators
 *        that evaluate gravity at every stage of every step while a robot moves millimetres per step.
 *
 * Model about the anchor r0 (sample U0, g0, H0, lap0 of the exact field there), d = r - r0:
 *   U(r)   = U0 + g0.d + d.H0 d / 2      (second order in U)
 *   g(r)   = g0 + H0 d                   (first order in g: the exact gradient of the U above)
 *   H(r)   = H0,  laplacian(r) = lap0    (zeroth order; the polyhedron gives no third derivative)
 * so the Taylor value is itself a conservative field (g = grad U exactly, H = grad g), which keeps an
 * energy / Jacobi check of the integrated motion meaningful between re-anchors.
 *
 * Error bound (Taylor remainder of g, the quantity the dynamics integrate):
 *   |g_model(r) - g(r)| <= 1/2 max_seg |d3U| |d|^2,
 * with |d3U| the largest |T(u,u)| over unit u of the third-derivative tensor on the segment r0 -> r.
 * For a point mass (and any body seen from far compared with its size) max |T(u,u)| = 6 GM / r^4
 * (u radial), so |dg| / |g| <= 3 (|d| / r)^2 (to first order in |d| / r). The polyhedron gives no
 * third derivative, so the cache estimates it from the anchor sample: for a point mass
 * |H|_F^2 / |g| = 6 GM / r^4 exactly (|H|_F the Frobenius norm), hence
 *   |dg| <= E(d) = k/2 |H0|_F^2 / |g0| d^2,   k = d3u_factor,
 * and a relative target eps = rel_accel_tol is met within the automatic radius
 *   radius = |g0| / |H0|_F sqrt(2 eps / k)   (far field: r sqrt(eps / (3 k)); 0.026 m at r = 200 m
 *                                             for eps = 1e-6, k = 20).
 * Near the surface the true |d3U| exceeds |H|^2/|g|: the shape and the nearest edges add terms
 * ~ G rho / (distance to the edge), large at sharp edges. Measured against the exact polyhedron (points
 * above face centroids along the normal, offset 0.2 h or 1 cm along 9 directions, ratio of the error to
 * E(d) with k = 1; median / 99th percentile / max):
 *   itokawa_1622, all 1622 faces: h 0.02-0.2 m: 0.94 / 13.6 / 334 (a sliver face 0.9 m from a sharp
 *     edge); h 1 m: 0.97 / 9.5 / 36; 5 m: 0.97 / 2.2 / 3.2; 30 m: 0.91 / 1.28 / 1.41; 200 m: 0.83 / 1.03 / 1.15;
 *   itokawa (Q64), 164 faces: h 0.02-0.2 m: 2.1 / 10.4 / 14.3; 1 m: 1.8 / 5.5 / 9.6; 5 m: 1.0 / 2.0 / 2.5;
 *     30 m: 0.87 / 1.19 / 1.34; 200 m: 0.82 / 1.02 / 1.02.
 * Hence the default k = 20: E(d) is a bound from ~5 m altitude outwards and holds for ~99 % of the
 * points down to the surface (not at sharp edges), at the cost of a radius sqrt(20) smaller than
 * needed far away. It is an estimate, not a guarantee, within a few mesh edges of the surface.
 * An offset that crosses the surface (|d| > altitude) breaks every Taylor bound: H jumps by
 * 4 pi G rho n n^T across a face (measured relative errors 1e-4 .. 1e-2 at |d| 0.05-0.5 m from 2 cm up).
 * Errors of U and H: 1/6 |d3U| |d|^3 and |d3U| |d|.
 *
 * Use: amigo_field_cache_update() (may re-anchor: mutates) at the start of each integrator step, then
 * evaluate the const view amigo_field_cache_field() in the stages: a field evaluation never mutates,
 * so it is thread-safe and deterministic. A query farther than fallback_factor * radius from the
 * anchor is answered by the exact field (not cached), so the accuracy never degrades silently.
 *
 * A fixed radius (radius_m > 0) keeps a consumer's own choice (the dynamics node's gravity/recenter_m,
 * the mission runner's gravity_refresh_m); amigo_field_cache_error_bound() reports E(d) for it.
 * Measured worst relative acceleration errors on Itokawa Q64 (40 faces, 6 axis directions): offset
 * 5 cm at 0.1-0.5 m altitude 4e-6, at 10 m 8e-7; offset 0.5 m at 0.5 m altitude 3.8e-4, at 10 m 8e-5.
 *
 * Pure C11, no allocation at all (the cache is a plain caller-owned struct), no globals.
 */
#ifndef AMIGO_DYNAMICS_FIELD_CACHE_H
#define AMIGO_DYNAMICS_FIELD_CACHE_H

#include "amigo_dynamics/field.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Cache parameters. Start from amigo_field_cache_params_default(); check with _validate(). */
typedef struct amigo_field_cache_params {
    double rel_accel_tol;   /**< [-] target |g_model - g| / |g| for the automatic radius, in (0, 0.1];
                                 default 1e-6. Unused when radius_m > 0. */
    double d3u_factor;      /**< [-] k: |d3U| ~ k |H0|_F^2 / |g0| (header), in [1, 1e6]; default 20 */
    double radius_m;        /**< [m] re-anchor radius: 0 = automatic, |g0|/|H0|_F sqrt(2 eps / k) at each
                                 anchor (header); > 0 = fixed. Default 0. */
    double radius_max_m;    /**< [m] cap of the automatic radius (it grows without bound where H0 -> 0,
                                 e.g. very far away), > 0; default 1 m. */
    double fallback_factor; /**< [-] queries beyond fallback_factor * radius from the anchor get the exact
                                 field, >= 1 and finite; default 4 (an integrator step started inside the
                                 radius stays on the model unless it moves ~3 radii in one step). */
} amigo_field_cache_params;

/** @return defaults: rel_accel_tol 1e-6, d3u_factor 20, radius_m 0 (automatic), radius_max_m 1,
 *          fallback_factor 4. */
amigo_field_cache_params amigo_field_cache_params_default(void);

/**
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (any field NaN/inf), AMIGO_ERR_PARAM (out of the
 *         ranges documented on amigo_field_cache_params)
 */
amigo_status amigo_field_cache_params_validate(const amigo_field_cache_params *p);

/**
 * The cache (plain struct, caller-owned; read the fields, change them only through the functions).
 * Its amigo_field view points at it: it must stay at its address while the view is used.
 */
typedef struct amigo_field_cache {
    amigo_field_cache_params p; /**< validated parameters */
    amigo_field exact;          /**< the exact field it approximates (its context must outlive the cache) */
    int valid;                  /**< 1 when an anchor is held */
    double r0_PO_A_m[3];        /**< [m] anchor, asteroid_fixed */
    amigo_field_sample s0;      /**< exact sample at the anchor */
    double radius_now_m;        /**< [m] re-anchor radius of the current anchor (fixed or automatic) */
    long n_exact;               /**< [-] exact evaluations made by update/anchor since init/reset */
} amigo_field_cache;

/**
 * Set up a cache without an anchor (the first update anchors). No exact evaluation, no allocation.
 * @param p     parameters (copied)
 * @param exact the exact field (copied; its eval must be non-NULL)
 * @param c     cache (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL (any pointer or exact->eval), and the statuses of _params_validate
 */
amigo_status amigo_field_cache_init(const amigo_field_cache_params *p, const amigo_field *exact, amigo_field_cache *c);

/**
 * Drop the anchor and zero the counter (as just initialised): the next update anchors where it is
 * called, so results do not depend on the history of earlier queries.
 * @return AMIGO_OK, AMIGO_ERR_NULL
 */
amigo_status amigo_field_cache_reset(amigo_field_cache *c);

/**
 * Re-anchor at @p r_PO_A_m when there is no anchor or |r - r0| > radius (one exact evaluation);
 * otherwise nothing. Call before each integrator step (or stage) with the current position.
 * @param c           cache
 * @param r_PO_A_m    [m] current position, asteroid_fixed
 * @param reanchored  optional (NULL allowed): 1 when an exact evaluation was made, else 0
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, or the exact field's failure (cache untouched)
 */
amigo_status amigo_field_cache_update(amigo_field_cache *c, const double r_PO_A_m[3], int *reanchored);

/**
 * Re-anchor at @p r_PO_A_m unconditionally (one exact evaluation), e.g. after a discontinuity.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, or the exact field's failure (cache untouched)
 */
amigo_status amigo_field_cache_anchor(amigo_field_cache *c, const double r_PO_A_m[3]);

/**
 * Evaluate the Taylor model at @p r_PO_A_m (header formulas); beyond fallback_factor * radius from the
 * anchor, the exact field. Never mutates the cache: thread-safe on a const cache, deterministic.
 * @param c        cache with an anchor
 * @param r_PO_A_m [m] field point, asteroid_fixed
 * @param out      sample (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_STATE (no anchor yet: call update),
 *         or the exact field's failure on a fallback
 */
amigo_status amigo_field_cache_eval(const amigo_field_cache *c, const double r_PO_A_m[3], amigo_field_sample *out);

/**
 * The Taylor model alone, without a cache (header formulas): for models that hold their own anchors
 * (e.g. a surrogate blending several expansions). Pure, no fallback, no radius.
 * @param r0_PO_A_m [m] anchor, asteroid_fixed
 * @param s0        exact sample at the anchor
 * @param r_PO_A_m  [m] field point, asteroid_fixed
 * @param out       sample (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (r0 or r)
 */
amigo_status amigo_field_cache_taylor(const double r0_PO_A_m[3], const amigo_field_sample *s0, const double r_PO_A_m[3],
                                      amigo_field_sample *out);

/** @return the field view (eval = amigo_field_cache_eval, ctx = c) for field.h consumers. */
amigo_field amigo_field_cache_field(const amigo_field_cache *c);

/**
 * Estimate E(d) = k/2 |H0|_F^2 / |g0| d^2 of the model's acceleration error at distance @p d_m from
 * the current anchor (header: a bound far from the body and, with the default k, measured to hold near
 * the surface for offsets that stay outside the body); +inf when g0 = 0.
 * @param bound_mps2 [m/s^2] result (untouched on failure)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (d < 0), AMIGO_ERR_STATE (no anchor)
 */
amigo_status amigo_field_cache_error_bound(const amigo_field_cache *c, double d_m, double *bound_mps2);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_FIELD_CACHE_H */
