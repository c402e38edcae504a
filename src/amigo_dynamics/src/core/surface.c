/* Surface queries (closest point, signed distance, ray cast, inside, local frame). See surface.h. */
#include "amigo_dynamics/surface.h"

#include <math.h>

#include "amigo_dynamics/vec.h"

amigo_status amigo_surface_closest(const amigo_bvh *b, const double r_PO_A_m[3], amigo_surface_point *out)
{
    if (b == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    amigo_bvh_closest_result c;
    amigo_status st = amigo_bvh_closest(b, r_PO_A_m, &c);
    if (st != AMIGO_OK) return st;
    double d[3];
    amigo_v3_sub(d, r_PO_A_m, c.p_PO_A_m);
    double s = amigo_v3_dot(d, c.pseudo_normal_A);
    amigo_v3_copy(out->p_PO_A_m, c.p_PO_A_m);
    amigo_v3_copy(out->n_A, c.pseudo_normal_A);
    out->face = c.face;
    out->signed_distance_m = s < 0.0 ? -c.dist_m : c.dist_m;
    return AMIGO_OK;
}

amigo_status amigo_surface_signed_distance(const amigo_bvh *b, const double r_PO_A_m[3], double *d_m)
{
    if (d_m == NULL) return AMIGO_ERR_NULL;
    amigo_surface_point p;
    amigo_status st = amigo_surface_closest(b, r_PO_A_m, &p);
    if (st != AMIGO_OK) return st;
    *d_m = p.signed_distance_m;
    return AMIGO_OK;
}

amigo_status amigo_surface_raycast(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3],
                                   double t_max_m, int *hit, double *t_hit_m, uint32_t *face)
{
    if (b == NULL || origin_A_m == NULL || dir_A == NULL || hit == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(origin_A_m) || !amigo_v3_isfinite(dir_A) || isnan(t_max_m)) return AMIGO_ERR_NONFINITE;
    if (!(fabs(amigo_v3_norm(dir_A) - 1.0) <= AMIGO_SURFACE_UNIT_TOL) || t_max_m < 0.0) return AMIGO_ERR_RANGE;
    return amigo_bvh_raycast(b, origin_A_m, dir_A, t_max_m, hit, t_hit_m, face);
}

amigo_status amigo_surface_inside(const amigo_bvh *b, const double r_PO_A_m[3], int *inside)
{
    if (inside == NULL) return AMIGO_ERR_NULL;
    double d;
    amigo_status st = amigo_surface_signed_distance(b, r_PO_A_m, &d);
    if (st != AMIGO_OK) return st;
    *inside = d < 0.0;
    return AMIGO_OK;
}

amigo_status amigo_surface_frame(const amigo_bvh *b, const double r_PO_A_m[3], double q_AS[4], amigo_surface_point *pt)
{
    if (b == NULL || r_PO_A_m == NULL || q_AS == NULL) return AMIGO_ERR_NULL;
    amigo_surface_point p;
    amigo_status st = amigo_surface_closest(b, r_PO_A_m, &p);
    if (st != AMIGO_OK) return st;
    const double *z = p.n_A;
    double x[3], y[3];
    const double pole[3] = {0.0, 0.0, 1.0}, ax[3] = {1.0, 0.0, 0.0};
    amigo_v3_axpy(x, pole, -amigo_v3_dot(pole, z), z);
    if (amigo_v3_norm(x) <= 1e-6) amigo_v3_axpy(x, ax, -amigo_v3_dot(ax, z), z);
    amigo_v3_normalize(x);
    amigo_v3_cross(y, z, x);
    /* dcm_AS has the S axes as columns */
    double dcm[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
    amigo_dcm_to_q(q_AS, dcm);
    if (pt != NULL) *pt = p;
    return AMIGO_OK;
}
