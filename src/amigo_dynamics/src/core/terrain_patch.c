/* Local terrain patch: a small BVH over the faces near a robot. See terrain_patch.h (exactness argument). */
#include "amigo_dynamics/terrain_patch.h"

#include <math.h>
#include <stdlib.h>

#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

#define NO_VERTEX UINT32_MAX

struct amigo_terrain_patch {
    amigo_terrain_patch_params p;
    const amigo_shape *full;
    const amigo_bvh *full_bvh;
    amigo_bvh *tree;        /* capacity tree, rebuilt in place */
    int built;              /* a patch exists (tree holds it, c its centre) */
    double c_PO_A_m[3];     /* [m] patch centre */
    /* the patch mesh (capacity max_faces faces, 3 max_faces vertices) */
    double *v_PO_A_m;
    uint32_t *faces;
    uint32_t *face_full;    /* patch face -> full face */
    uint32_t *vert_full;    /* patch vertex -> full vertex (to clear vmap) */
    uint32_t *vmap;         /* full vertex -> patch vertex, NO_VERTEX when not in the patch */
    size_t n_faces, n_vertices;
    amigo_terrain_patch_stats stats;
};

amigo_terrain_patch_params amigo_terrain_patch_params_default(void)
{
    amigo_terrain_patch_params p;
    p.bound_m = 0.2;
    p.margin_m = 0.25;
    p.rebuild_m = 0.5;
    p.max_faces = 4096;
    return p;
}

static int positive(double x) { return isfinite(x) && x > 0.0; }

amigo_status amigo_terrain_patch_params_validate(const amigo_terrain_patch_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!positive(p->bound_m) || !positive(p->margin_m) || !positive(p->rebuild_m)) return AMIGO_ERR_PARAM;
    if (p->max_faces == 0 || p->max_faces > UINT32_MAX / 12) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

void amigo_terrain_patch_destroy(amigo_terrain_patch *tp)
{
    if (tp == NULL) return;
    amigo_bvh_destroy(tp->tree);
    free(tp->v_PO_A_m);
    free(tp->faces);
    free(tp->face_full);
    free(tp->vert_full);
    free(tp->vmap);
    free(tp);
}

amigo_status amigo_terrain_patch_create(const amigo_terrain_patch_params *p, const amigo_shape *full,
                                        const amigo_bvh *full_bvh, amigo_terrain_patch **out)
{
    if (p == NULL || full == NULL || full_bvh == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (amigo_terrain_patch_params_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    if (full->n_faces == 0 || full->n_vertices < 3 || full->v_PO_A_m == NULL || full->faces == NULL ||
        full->n_vertices >= NO_VERTEX || amigo_bvh_n_faces(full_bvh) != full->n_faces)
        return AMIGO_ERR_MESH;
    const size_t nf = p->max_faces, nv = 3 * p->max_faces;
    amigo_terrain_patch *tp = calloc(1, sizeof *tp);
    if (tp == NULL) return AMIGO_ERR_NOMEM;
    tp->p = *p;
    tp->full = full;
    tp->full_bvh = full_bvh;
    amigo_status st = amigo_bvh_create_capacity(nf, nv, &tp->tree);
    tp->v_PO_A_m = malloc(3 * nv * sizeof *tp->v_PO_A_m);
    tp->faces = malloc(3 * nf * sizeof *tp->faces);
    tp->face_full = malloc(nf * sizeof *tp->face_full);
    tp->vert_full = malloc(nv * sizeof *tp->vert_full);
    tp->vmap = malloc(full->n_vertices * sizeof *tp->vmap);
    if (st != AMIGO_OK || tp->v_PO_A_m == NULL || tp->faces == NULL || tp->face_full == NULL ||
        tp->vert_full == NULL || tp->vmap == NULL) {
        amigo_terrain_patch_destroy(tp);
        return st == AMIGO_ERR_RANGE ? AMIGO_ERR_PARAM : AMIGO_ERR_NOMEM;
    }
    for (size_t i = 0; i < full->n_vertices; ++i) tp->vmap[i] = NO_VERTEX;
    *out = tp;
    return AMIGO_OK;
}

/* does face f of the full mesh come within P of c (conservatively: centroid distance - bounding radius)? */
static int face_near(const amigo_shape *s, size_t f, const double c[3], double P)
{
    const uint32_t *t = s->faces + 3 * f;
    const double *V = s->v_PO_A_m;
    double g[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) g[i] += V[3 * t[j] + i] / 3.0;
    double rad = 0.0;
    for (int j = 0; j < 3; ++j) {
        double e[3];
        amigo_v3_sub(e, &V[3 * t[j]], g);
        double r = amigo_v3_norm(e);
        if (r > rad) rad = r;
    }
    double dg[3];
    amigo_v3_sub(dg, g, c);
    return amigo_v3_norm(dg) - rad <= P;
}

/* rebuild the patch around c: count first (capacity; nothing written on failure), then fill and build */
static amigo_status rebuild(amigo_terrain_patch *tp, const double c[3])
{
    const amigo_terrain_patch_params *p = &tp->p;
    const double d_on = p->bound_m + p->margin_m;
    const double P = 2.0 * p->bound_m + 2.0 * p->rebuild_m + d_on + 2.0 * p->margin_m;
    const amigo_shape *s = tp->full;
    size_t count = 0;
    for (size_t f = 0; f < s->n_faces; ++f) count += (size_t)face_near(s, f, c, P);
    if (count == 0) return AMIGO_ERR_INTERNAL; /* the CoM is within d_on of the surface: faces exist */
    if (count > p->max_faces) return AMIGO_ERR_CAPACITY;
    /* clear the previous patch's vertex map entries */
    for (size_t i = 0; i < tp->n_vertices; ++i) tp->vmap[tp->vert_full[i]] = NO_VERTEX;
    size_t nf = 0, nv = 0;
    for (size_t f = 0; f < s->n_faces; ++f) { /* full face order: the same pseudo-normal sums */
        if (!face_near(s, f, c, P)) continue;
        for (int j = 0; j < 3; ++j) {
            uint32_t vf = s->faces[3 * f + (size_t)j];
            if (tp->vmap[vf] == NO_VERTEX) {
                tp->vmap[vf] = (uint32_t)nv;
                tp->vert_full[nv] = vf;
                amigo_v3_copy(&tp->v_PO_A_m[3 * nv], &s->v_PO_A_m[3 * (size_t)vf]);
                ++nv;
            }
            tp->faces[3 * nf + (size_t)j] = tp->vmap[vf];
        }
        tp->face_full[nf] = (uint32_t)f;
        ++nf;
    }
    tp->n_faces = nf;
    tp->n_vertices = nv;
    amigo_shape local;
    local.n_vertices = nv;
    local.n_faces = nf;
    local.v_PO_A_m = tp->v_PO_A_m;
    local.faces = tp->faces;
    amigo_status st = amigo_bvh_build(tp->tree, &local);
    if (st != AMIGO_OK) {
        tp->built = 0;
        return st;
    }
    amigo_v3_copy(tp->c_PO_A_m, c);
    tp->built = 1;
    tp->stats.n_rebuilds++;
    return AMIGO_OK;
}

amigo_status amigo_terrain_patch_update(amigo_terrain_patch *tp, const double r_BO_A_m[3], double travel_m,
                                        amigo_terrain_patch_output *out)
{
    if (tp == NULL || r_BO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_BO_A_m) || !isfinite(travel_m)) return AMIGO_ERR_NONFINITE;
    if (travel_m < 0.0) return AMIGO_ERR_RANGE;
    amigo_surface_point sp;
    amigo_status st = amigo_surface_closest(tp->full_bvh, r_BO_A_m, &sp);
    if (st != AMIGO_OK) return st;
    const amigo_terrain_patch_params *p = &tp->p;
    amigo_terrain_patch_output o;
    o.signed_distance_m = sp.signed_distance_m;
    o.rebuilt = 0;
    o.full_mesh = 0;
    if (sp.signed_distance_m > p->bound_m + travel_m) {
        /* no query point can reach the surface within the step */
        o.terrain = NULL;
        tp->stats.n_none++;
    } else if (travel_m > p->margin_m || sp.signed_distance_m < -(p->bound_m + p->margin_m)) {
        /* outside the patch's argument: the full tree */
        o.terrain = tp->full_bvh;
        o.full_mesh = 1;
        tp->stats.n_full++;
    } else {
        double dc[3];
        amigo_v3_sub(dc, r_BO_A_m, tp->c_PO_A_m);
        if (!tp->built || amigo_v3_dot(dc, dc) > p->rebuild_m * p->rebuild_m) {
            st = rebuild(tp, r_BO_A_m);
            if (st != AMIGO_OK) return st;
            o.rebuilt = 1;
        }
        o.terrain = tp->tree;
    }
    tp->stats.n_updates++;
    *out = o;
    return AMIGO_OK;
}

amigo_status amigo_terrain_patch_full_face(const amigo_terrain_patch *tp, uint32_t patch_face, uint32_t *full_face)
{
    if (tp == NULL || full_face == NULL) return AMIGO_ERR_NULL;
    if (!tp->built) return AMIGO_ERR_STATE;
    if (patch_face >= tp->n_faces) return AMIGO_ERR_RANGE;
    *full_face = tp->face_full[patch_face];
    return AMIGO_OK;
}

amigo_status amigo_terrain_patch_get_stats(const amigo_terrain_patch *tp, amigo_terrain_patch_stats *out)
{
    if (tp == NULL || out == NULL) return AMIGO_ERR_NULL;
    *out = tp->stats;
    out->n_faces = tp->built ? tp->n_faces : 0;
    return AMIGO_OK;
}
