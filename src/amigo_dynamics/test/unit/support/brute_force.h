/* Brute-force references for the BODY tests (bvh, surface): point-triangle distance (plane
 * projection with a barycentric inside test, else the nearest edge), the closest face over every face
 * of a mesh, and ray-triangle intersection (plane intersection then same-side edge tests). Written
 * independently of bvh.c / surface.c (no shared code with them). Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_BRUTE_FORCE_H
#define AMIGO_DYNAMICS_TEST_BRUTE_FORCE_H

#include <math.h>
#include <stdint.h>

#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"

static inline double body_ref_seg_dist2(const double p[3], const double a[3], const double b[3])
{
    double ab[3], ap[3], q[3], d[3];
    amigo_v3_sub(ab, b, a);
    amigo_v3_sub(ap, p, a);
    double t = amigo_v3_dot(ap, ab) / amigo_v3_dot(ab, ab);
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    amigo_v3_axpy(q, a, t, ab);
    amigo_v3_sub(d, p, q);
    return amigo_v3_dot(d, d);
}

/* point-triangle distance [m] */
static inline double body_ref_tri_dist(const double p[3], const double *a, const double *b, const double *c)
{
    double e1[3], e2[3], n[3], ap[3];
    amigo_v3_sub(e1, b, a);
    amigo_v3_sub(e2, c, a);
    amigo_v3_cross(n, e1, e2);
    amigo_v3_normalize(n);
    amigo_v3_sub(ap, p, a);
    double h = amigo_v3_dot(ap, n);
    double q[3];
    amigo_v3_axpy(q, p, -h, n);
    /* barycentric of q */
    double v0[3], d00, d01, d11, d20, d21, v2[3];
    amigo_v3_copy(v0, e1);
    amigo_v3_sub(v2, q, a);
    d00 = amigo_v3_dot(e1, e1); d01 = amigo_v3_dot(e1, e2); d11 = amigo_v3_dot(e2, e2);
    d20 = amigo_v3_dot(v2, e1); d21 = amigo_v3_dot(v2, e2);
    double den = d00 * d11 - d01 * d01;
    double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
    if (v >= 0.0 && w >= 0.0 && v + w <= 1.0) return fabs(h);
    double m = body_ref_seg_dist2(p, a, b);
    double m2 = body_ref_seg_dist2(p, b, c);
    double m3 = body_ref_seg_dist2(p, c, a);
    if (m2 < m) m = m2;
    if (m3 < m) m = m3;
    return sqrt(m);
}

/* distance [m] from p to the mesh (unsigned), closest face in *face (may be NULL) */
static inline double body_ref_closest(const amigo_shape *s, const double p[3], uint32_t *face)
{
    double best = INFINITY;
    for (size_t f = 0; f < s->n_faces; ++f) {
        const uint32_t *ix = &s->faces[3 * f];
        double d = body_ref_tri_dist(p, &s->v_PO_A_m[3 * ix[0]], &s->v_PO_A_m[3 * ix[1]], &s->v_PO_A_m[3 * ix[2]]);
        if (d < best) { best = d; if (face) *face = (uint32_t)f; }
    }
    return best;
}

/* ray o + t d (t >= 0) against a triangle: t of the hit, or -1 */
static inline double body_ref_ray_tri(const double o[3], const double d[3], const double *a, const double *b, const double *c)
{
    double e1[3], e2[3], n[3];
    amigo_v3_sub(e1, b, a);
    amigo_v3_sub(e2, c, a);
    amigo_v3_cross(n, e1, e2);
    double dn = amigo_v3_dot(d, n);
    if (fabs(dn) < 1e-300) return -1.0;
    double ao[3];
    amigo_v3_sub(ao, a, o);
    double t = amigo_v3_dot(ao, n) / dn;
    if (t < 0.0) return -1.0;
    double x[3];
    amigo_v3_axpy(x, o, t, d);
    const double *P[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
        double e[3], px[3], cr[3];
        amigo_v3_sub(e, P[(k + 1) % 3], P[k]);
        amigo_v3_sub(px, x, P[k]);
        amigo_v3_cross(cr, e, px);
        if (amigo_v3_dot(cr, n) < 0.0) return -1.0;
    }
    return t;
}

#endif
