/* Axis-aligned bounding-box tree over mesh faces; closest point and ray queries. See bvh.h. */
#include "amigo_dynamics/bvh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

/* Traversal stack: the build bounds the depth by AMIGO_BVH_SAH_DEPTH + log2(n) (object-median
 * splits below that depth), and an ordered traversal holds at most depth + 1 entries. */
#define AMIGO_BVH_SAH_DEPTH 40
#define AMIGO_BVH_STACK 128
#define AMIGO_BVH_BINS 16

typedef struct bvh_node {
    double lo[3], hi[3];
    uint32_t index; /* interior: right child; leaf: first primitive (tree order) */
    uint32_t count; /* 0: interior (left child = this + 1); > 0: leaf with count primitives */
} bvh_node;

typedef struct bvh_tri {
    double a[3], b[3], c[3];
} bvh_tri;

typedef struct bvh_facedata {
    double n[3];       /* unit face normal */
    double n_edge[9];  /* edge k (vertex k -> k+1) pseudo-normal */
    double n_vert[9];  /* vertex k angle-weighted pseudo-normal */
} bvh_facedata;

typedef struct build_prim {
    double lo[3], hi[3], c[3];
    uint32_t face;
} build_prim;

typedef struct edge_rec {
    uint32_t lo, hi, face, k;
} edge_rec;

struct amigo_bvh {
    size_t n_faces, n_nodes;
    int depth;
    bvh_node *nodes;
    bvh_tri *tris;       /* tree order */
    uint32_t *tri_face;  /* tree order -> face index */
    bvh_tri *face_tris;  /* face order */
    bvh_facedata *fd;    /* face order */
    /* amigo_bvh_create_capacity() only: capacity and the build's scratch, kept for amigo_bvh_build() */
    size_t cap_faces, cap_vertices;
    build_prim *prims;
    edge_rec *edges;
    double *vsum;
};

/* ---------------------------------------------------------------- build */

typedef struct build_ctx {
    build_prim *prims;
    bvh_node *nodes;
    size_t n_nodes;
    int depth;
} build_ctx;

static void box_empty(double lo[3], double hi[3])
{
    for (int k = 0; k < 3; ++k) { lo[k] = INFINITY; hi[k] = -INFINITY; }
}
static void box_grow(double lo[3], double hi[3], const double plo[3], const double phi[3])
{
    for (int k = 0; k < 3; ++k) {
        if (plo[k] < lo[k]) lo[k] = plo[k];
        if (phi[k] > hi[k]) hi[k] = phi[k];
    }
}
static double box_area(const double lo[3], const double hi[3])
{
    double d0 = hi[0] - lo[0], d1 = hi[1] - lo[1], d2 = hi[2] - lo[2];
    if (!(d0 >= 0.0)) return 0.0;
    return 2.0 * (d0 * d1 + d1 * d2 + d2 * d0);
}

/* quickselect (Lomuto): order prims[lo..hi) so that element k is in its sorted place by centroid along axis */
static void select_kth(build_prim *p, size_t lo, size_t hi, size_t k, int axis)
{
    while (hi - lo > 1) {
        size_t pi = lo + (hi - lo) / 2;
        build_prim t = p[pi]; p[pi] = p[hi - 1]; p[hi - 1] = t;
        double pv = p[hi - 1].c[axis];
        size_t store = lo;
        for (size_t i = lo; i + 1 < hi; ++i)
            if (p[i].c[axis] < pv) { t = p[i]; p[i] = p[store]; p[store] = t; ++store; }
        t = p[store]; p[store] = p[hi - 1]; p[hi - 1] = t;
        if (k == store) return;
        if (k < store) hi = store;
        else lo = store + 1;
    }
}

static void build_node(build_ctx *cx, size_t node_id, size_t begin, size_t end, int depth)
{
    bvh_node *nd = &cx->nodes[node_id];
    if (depth > cx->depth) cx->depth = depth;
    box_empty(nd->lo, nd->hi);
    double clo[3], chi[3];
    box_empty(clo, chi);
    for (size_t i = begin; i < end; ++i) {
        box_grow(nd->lo, nd->hi, cx->prims[i].lo, cx->prims[i].hi);
        box_grow(clo, chi, cx->prims[i].c, cx->prims[i].c);
    }
    size_t n = end - begin;
    if (n <= AMIGO_BVH_LEAF_MAX) {
        nd->index = (uint32_t)begin;
        nd->count = (uint32_t)n;
        return;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    double ext = chi[axis] - clo[axis];
    size_t mid = begin + n / 2;
    int use_median = 1;
    if (ext > 0.0 && depth < AMIGO_BVH_SAH_DEPTH) {
        /* binned SAH (Wald 2007) */
        double blo[AMIGO_BVH_BINS][3], bhi[AMIGO_BVH_BINS][3];
        size_t bcount[AMIGO_BVH_BINS];
        for (int b = 0; b < AMIGO_BVH_BINS; ++b) { box_empty(blo[b], bhi[b]); bcount[b] = 0; }
        double scale = AMIGO_BVH_BINS / ext;
        for (size_t i = begin; i < end; ++i) {
            int b = (int)((cx->prims[i].c[axis] - clo[axis]) * scale);
            if (b >= AMIGO_BVH_BINS) b = AMIGO_BVH_BINS - 1;
            if (b < 0) b = 0;
            ++bcount[b];
            box_grow(blo[b], bhi[b], cx->prims[i].lo, cx->prims[i].hi);
        }
        double right_area[AMIGO_BVH_BINS];
        size_t right_count[AMIGO_BVH_BINS];
        double rlo[3], rhi[3];
        box_empty(rlo, rhi);
        size_t rc = 0;
        for (int b = AMIGO_BVH_BINS - 1; b > 0; --b) {
            box_grow(rlo, rhi, blo[b], bhi[b]);
            rc += bcount[b];
            right_area[b] = box_area(rlo, rhi);
            right_count[b] = rc;
        }
        double llo[3], lhi[3];
        box_empty(llo, lhi);
        size_t lc = 0;
        double best = INFINITY;
        int best_b = -1;
        for (int b = 1; b < AMIGO_BVH_BINS; ++b) {
            box_grow(llo, lhi, blo[b - 1], bhi[b - 1]);
            lc += bcount[b - 1];
            if (lc == 0 || right_count[b] == 0) continue;
            double cost = (double)lc * box_area(llo, lhi) + (double)right_count[b] * right_area[b];
            if (cost < best) { best = cost; best_b = b; }
        }
        if (best_b > 0) {
            size_t i = begin, j = end;
            while (i < j) {
                int bi = (int)((cx->prims[i].c[axis] - clo[axis]) * scale);
                if (bi >= AMIGO_BVH_BINS) bi = AMIGO_BVH_BINS - 1;
                if (bi < best_b) ++i;
                else {
                    --j;
                    build_prim t = cx->prims[i]; cx->prims[i] = cx->prims[j]; cx->prims[j] = t;
                }
            }
            if (i > begin && i < end) { mid = i; use_median = 0; }
        }
    }
    if (use_median) {
        if (ext > 0.0) select_kth(cx->prims, begin, end, mid, axis);
        /* ext == 0: all centroids coincide, any split by index is as good */
    }
    nd->count = 0;
    size_t left = cx->n_nodes++;
    build_node(cx, left, begin, mid, depth + 1);
    size_t right = cx->n_nodes++;
    cx->nodes[node_id].index = (uint32_t)right;
    build_node(cx, right, mid, end, depth + 1);
}

static double tri_angle(const double p[3], const double q[3], const double r[3])
{
    /* angle at p in triangle p q r */
    double u[3], v[3], c[3];
    amigo_v3_sub(u, q, p);
    amigo_v3_sub(v, r, p);
    amigo_v3_cross(c, u, v);
    return atan2(amigo_v3_norm(c), amigo_v3_dot(u, v));
}

static int edge_cmp(const void *a, const void *b)
{
    const edge_rec *x = a, *y = b;
    if (x->lo != y->lo) return x->lo < y->lo ? -1 : 1;
    if (x->hi != y->hi) return x->hi < y->hi ? -1 : 1;
    if (x->face != y->face) return x->face < y->face ? -1 : 1;
    return 0;
}

/* the checks of a build, before anything is written: index ranges, finite vertices, no degenerate face */
static amigo_status mesh_check(const amigo_shape *s)
{
    if (s->n_faces == 0 || s->n_vertices < 3 || s->v_PO_A_m == NULL || s->faces == NULL) return AMIGO_ERR_MESH;
    if (s->n_faces > UINT32_MAX / 4) return AMIGO_ERR_MESH;
    const size_t nf = s->n_faces, nv = s->n_vertices;
    for (size_t i = 0; i < 3 * nv; ++i)
        if (!isfinite(s->v_PO_A_m[i])) return AMIGO_ERR_MESH;
    for (size_t i = 0; i < 3 * nf; ++i)
        if (s->faces[i] >= nv) return AMIGO_ERR_MESH;
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t *ix = &s->faces[3 * f];
        if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) return AMIGO_ERR_MESH;
        const double *a = &s->v_PO_A_m[3 * ix[0]], *b = &s->v_PO_A_m[3 * ix[1]], *c = &s->v_PO_A_m[3 * ix[2]];
        double e1[3], e2[3], n[3];
        amigo_v3_sub(e1, b, a);
        amigo_v3_sub(e2, c, a);
        amigo_v3_cross(n, e1, e2);
        if (!(amigo_v3_norm(n) > 1e-14 * amigo_v3_norm(e1) * amigo_v3_norm(e2))) return AMIGO_ERR_MESH;
    }
    return AMIGO_OK;
}

/* the build proper into b's arrays (sized for s) with the given scratch; s has passed mesh_check() */
static amigo_status build_into(amigo_bvh *b, const amigo_shape *s, build_prim *prims, edge_rec *edges, double *vsum)
{
    const size_t nf = s->n_faces, nv = s->n_vertices;
    b->n_faces = nf;
    for (size_t i = 0; i < 3 * nv; ++i) vsum[i] = 0.0;

    /* faces, normals, vertex pseudo-normal sums */
    for (size_t f = 0; f < nf; ++f) {
        bvh_tri *t = &b->face_tris[f];
        const uint32_t *ix = &s->faces[3 * f];
        amigo_v3_copy(t->a, &s->v_PO_A_m[3 * ix[0]]);
        amigo_v3_copy(t->b, &s->v_PO_A_m[3 * ix[1]]);
        amigo_v3_copy(t->c, &s->v_PO_A_m[3 * ix[2]]);
        double e1[3], e2[3], n[3];
        amigo_v3_sub(e1, t->b, t->a);
        amigo_v3_sub(e2, t->c, t->a);
        amigo_v3_cross(n, e1, e2);
        double area2 = amigo_v3_norm(n);
        amigo_v3_scale(b->fd[f].n, 1.0 / area2, n);
        const double *P[3] = {t->a, t->b, t->c};
        for (int k = 0; k < 3; ++k) {
            double ang = tri_angle(P[k], P[(k + 1) % 3], P[(k + 2) % 3]);
            amigo_v3_axpy(&vsum[3 * ix[k]], &vsum[3 * ix[k]], ang, b->fd[f].n);
            uint32_t i0 = ix[k], i1 = ix[(k + 1) % 3];
            edge_rec *e = &edges[3 * f + (size_t)k];
            e->lo = i0 < i1 ? i0 : i1;
            e->hi = i0 < i1 ? i1 : i0;
            e->face = (uint32_t)f;
            e->k = (uint32_t)k;
        }
        build_prim *p = &prims[f];
        box_empty(p->lo, p->hi);
        box_grow(p->lo, p->hi, t->a, t->a);
        box_grow(p->lo, p->hi, t->b, t->b);
        box_grow(p->lo, p->hi, t->c, t->c);
        for (int k = 0; k < 3; ++k) p->c[k] = (t->a[k] + t->b[k] + t->c[k]) / 3.0;
        p->face = (uint32_t)f;
    }
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            double *pn = &b->fd[f].n_vert[3 * k];
            amigo_v3_copy(pn, &vsum[3 * s->faces[3 * f + (size_t)k]]);
            if (amigo_v3_normalize(pn) == 0.0) amigo_v3_copy(pn, b->fd[f].n);
        }
    /* edge pseudo-normals: normalised sum of the normals of the faces sharing the edge */
    qsort(edges, 3 * nf, sizeof *edges, edge_cmp);
    for (size_t i = 0; i < 3 * nf;) {
        size_t j = i;
        double sum[3] = {0.0, 0.0, 0.0};
        while (j < 3 * nf && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) {
            amigo_v3_add(sum, sum, b->fd[edges[j].face].n);
            ++j;
        }
        for (size_t k = i; k < j; ++k) {
            double *pn = &b->fd[edges[k].face].n_edge[3 * edges[k].k];
            amigo_v3_copy(pn, sum);
            if (j - i == 1 || amigo_v3_normalize(pn) < 1e-12) amigo_v3_copy(pn, b->fd[edges[k].face].n);
        }
        i = j;
    }

    build_ctx cx = {prims, b->nodes, 1, 1};
    build_node(&cx, 0, 0, nf, 1);
    b->n_nodes = cx.n_nodes;
    b->depth = cx.depth;
    for (size_t i = 0; i < nf; ++i) {
        b->tri_face[i] = prims[i].face;
        b->tris[i] = b->face_tris[prims[i].face];
    }
    /* cannot happen for n_faces < 2^32 (see AMIGO_BVH_SAH_DEPTH) */
    if (b->depth + 2 > AMIGO_BVH_STACK) return AMIGO_ERR_INTERNAL;
    return AMIGO_OK;
}

/* a tree with arrays for nf faces (and, when scratch is set, the build scratch for nf faces, nv vertices) */
static amigo_bvh *bvh_alloc(size_t nf, size_t nv, int scratch)
{
    amigo_bvh *b = calloc(1, sizeof *b);
    if (b == NULL) return NULL;
    b->nodes = malloc((2 * nf) * sizeof *b->nodes);
    b->tris = malloc(nf * sizeof *b->tris);
    b->tri_face = malloc(nf * sizeof *b->tri_face);
    b->face_tris = malloc(nf * sizeof *b->face_tris);
    b->fd = calloc(nf, sizeof *b->fd);
    int ok = b->nodes != NULL && b->tris != NULL && b->tri_face != NULL && b->face_tris != NULL && b->fd != NULL;
    if (scratch) {
        b->prims = malloc(nf * sizeof *b->prims);
        b->edges = malloc(3 * nf * sizeof *b->edges);
        b->vsum = malloc(3 * nv * sizeof *b->vsum);
        ok = ok && b->prims != NULL && b->edges != NULL && b->vsum != NULL;
        b->cap_faces = nf;
        b->cap_vertices = nv;
    }
    if (!ok) {
        amigo_bvh_destroy(b);
        return NULL;
    }
    return b;
}

amigo_status amigo_bvh_create(const amigo_shape *s, amigo_bvh **out)
{
    if (s == NULL || out == NULL) return AMIGO_ERR_NULL;
    amigo_status st = mesh_check(s);
    if (st != AMIGO_OK) return st;
    const size_t nf = s->n_faces, nv = s->n_vertices;
    amigo_bvh *b = bvh_alloc(nf, nv, 0);
    build_prim *prims = malloc(nf * sizeof *prims);
    edge_rec *edges = malloc(3 * nf * sizeof *edges);
    double *vsum = malloc(3 * nv * sizeof *vsum);
    if (b == NULL || prims == NULL || edges == NULL || vsum == NULL) {
        free(prims); free(edges); free(vsum);
        amigo_bvh_destroy(b);
        return AMIGO_ERR_NOMEM;
    }
    st = build_into(b, s, prims, edges, vsum);
    free(prims); free(edges); free(vsum);
    if (st != AMIGO_OK) {
        amigo_bvh_destroy(b);
        return st;
    }
    *out = b;
    return AMIGO_OK;
}

amigo_status amigo_bvh_create_capacity(size_t max_faces, size_t max_vertices, amigo_bvh **out)
{
    if (out == NULL) return AMIGO_ERR_NULL;
    if (max_faces == 0 || max_vertices < 3 || max_faces > UINT32_MAX / 4 || max_vertices > SIZE_MAX / 64)
        return AMIGO_ERR_RANGE;
    amigo_bvh *b = bvh_alloc(max_faces, max_vertices, 1);
    if (b == NULL) return AMIGO_ERR_NOMEM;
    b->n_faces = 0; /* empty until the first amigo_bvh_build() */
    *out = b;
    return AMIGO_OK;
}

amigo_status amigo_bvh_build(amigo_bvh *b, const amigo_shape *s)
{
    if (b == NULL || s == NULL) return AMIGO_ERR_NULL;
    if (b->prims == NULL) return AMIGO_ERR_STATE; /* made by amigo_bvh_create(): no build capacity */
    amigo_status st = mesh_check(s);
    if (st != AMIGO_OK) return st;
    if (s->n_faces > b->cap_faces || s->n_vertices > b->cap_vertices) return AMIGO_ERR_CAPACITY;
    st = build_into(b, s, b->prims, b->edges, b->vsum);
    if (st != AMIGO_OK) b->n_faces = 0;
    return st;
}

void amigo_bvh_destroy(amigo_bvh *b)
{
    if (b == NULL) return;
    free(b->nodes);
    free(b->tris);
    free(b->tri_face);
    free(b->face_tris);
    free(b->fd);
    free(b->prims);
    free(b->edges);
    free(b->vsum);
    free(b);
}

size_t amigo_bvh_n_faces(const amigo_bvh *b) { return b ? b->n_faces : 0; }
size_t amigo_bvh_n_nodes(const amigo_bvh *b) { return b ? b->n_nodes : 0; }
int amigo_bvh_depth(const amigo_bvh *b) { return b ? b->depth : 0; }

amigo_status amigo_bvh_bounds(const amigo_bvh *b, double lo_A_m[3], double hi_A_m[3])
{
    if (b == NULL || lo_A_m == NULL || hi_A_m == NULL) return AMIGO_ERR_NULL;
    if (b->n_faces == 0) return AMIGO_ERR_STATE;
    amigo_v3_copy(lo_A_m, b->nodes[0].lo);
    amigo_v3_copy(hi_A_m, b->nodes[0].hi);
    return AMIGO_OK;
}

amigo_status amigo_bvh_face(const amigo_bvh *b, uint32_t face, double v_A_m[9], double n_A[3])
{
    if (b == NULL) return AMIGO_ERR_NULL;
    if (face >= b->n_faces) return AMIGO_ERR_RANGE;
    if (v_A_m != NULL) {
        amigo_v3_copy(v_A_m, b->face_tris[face].a);
        amigo_v3_copy(v_A_m + 3, b->face_tris[face].b);
        amigo_v3_copy(v_A_m + 6, b->face_tris[face].c);
    }
    if (n_A != NULL) amigo_v3_copy(n_A, b->fd[face].n);
    return AMIGO_OK;
}

/* ---------------------------------------------------------------- closest point */

/* squared distance from p to a box (0 inside) */
static inline double box_dist2(const bvh_node *nd, const double p[3])
{
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
        double d = 0.0;
        if (p[k] < nd->lo[k]) d = nd->lo[k] - p[k];
        else if (p[k] > nd->hi[k]) d = p[k] - nd->hi[k];
        d2 += d * d;
    }
    return d2;
}

/* Ericson, Real-Time Collision Detection, 5.1.5 ClosestPtPointTriangle, with the feature it lands on.
 * feature: 0 face, 1 edge (index k: k -> k+1), 2 vertex (index k). */
static void closest_pt_tri(const double p[3], const bvh_tri *t, double out[3], int *feature, int *index)
{
    const double *a = t->a, *b = t->b, *c = t->c;
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    amigo_v3_sub(ab, b, a);
    amigo_v3_sub(ac, c, a);
    amigo_v3_sub(ap, p, a);
    double d1 = amigo_v3_dot(ab, ap), d2 = amigo_v3_dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) { amigo_v3_copy(out, a); *feature = 2; *index = 0; return; }
    amigo_v3_sub(bp, p, b);
    double d3 = amigo_v3_dot(ab, bp), d4 = amigo_v3_dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) { amigo_v3_copy(out, b); *feature = 2; *index = 1; return; }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        double v = d1 / (d1 - d3);
        amigo_v3_axpy(out, a, v, ab);
        *feature = 1; *index = 0; /* edge a-b */
        return;
    }
    amigo_v3_sub(cp, p, c);
    double d5 = amigo_v3_dot(ab, cp), d6 = amigo_v3_dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) { amigo_v3_copy(out, c); *feature = 2; *index = 2; return; }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        double w = d2 / (d2 - d6);
        amigo_v3_axpy(out, a, w, ac);
        *feature = 1; *index = 2; /* edge c-a */
        return;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        double bc[3];
        amigo_v3_sub(bc, c, b);
        amigo_v3_axpy(out, b, w, bc);
        *feature = 1; *index = 1; /* edge b-c */
        return;
    }
    double denom = 1.0 / (va + vb + vc);
    double v = vb * denom, w = vc * denom;
    for (int k = 0; k < 3; ++k) out[k] = a[k] + ab[k] * v + ac[k] * w;
    *feature = 0; *index = 0;
}

amigo_status amigo_bvh_closest(const amigo_bvh *b, const double r_PO_A_m[3], amigo_bvh_closest_result *out)
{
    if (b == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (b->n_faces == 0) return AMIGO_ERR_STATE;
    uint32_t stack[AMIGO_BVH_STACK];
    double stack_d2[AMIGO_BVH_STACK];
    int sp = 0;
    double best = INFINITY, best_p[3] = {0.0, 0.0, 0.0};
    uint32_t best_tri = 0;
    int best_feat = 0, best_idx = 0;
    stack[sp] = 0;
    stack_d2[sp++] = box_dist2(&b->nodes[0], r_PO_A_m);
    while (sp > 0) {
        --sp;
        if (stack_d2[sp] >= best) continue;
        const bvh_node *nd = &b->nodes[stack[sp]];
        if (nd->count > 0) {
            for (uint32_t i = nd->index; i < nd->index + nd->count; ++i) {
                double q[3], d[3];
                int feat, idx;
                closest_pt_tri(r_PO_A_m, &b->tris[i], q, &feat, &idx);
                amigo_v3_sub(d, r_PO_A_m, q);
                double d2 = amigo_v3_dot(d, d);
                if (d2 < best) {
                    best = d2;
                    amigo_v3_copy(best_p, q);
                    best_tri = i;
                    best_feat = feat;
                    best_idx = idx;
                }
            }
            continue;
        }
        uint32_t l = stack[sp] + 1, r = nd->index;
        double dl = box_dist2(&b->nodes[l], r_PO_A_m), dr = box_dist2(&b->nodes[r], r_PO_A_m);
        /* push the farther child first so the nearer is visited first */
        if (dl <= dr) {
            if (dr < best) { stack[sp] = r; stack_d2[sp++] = dr; }
            if (dl < best) { stack[sp] = l; stack_d2[sp++] = dl; }
        } else {
            if (dl < best) { stack[sp] = l; stack_d2[sp++] = dl; }
            if (dr < best) { stack[sp] = r; stack_d2[sp++] = dr; }
        }
    }
    uint32_t f = b->tri_face[best_tri];
    amigo_v3_copy(out->p_PO_A_m, best_p);
    out->dist_m = sqrt(best);
    out->face = f;
    out->feature = (amigo_bvh_feature)best_feat;
    out->feature_index = best_idx;
    if (best_feat == 0) amigo_v3_copy(out->pseudo_normal_A, b->fd[f].n);
    else if (best_feat == 1) amigo_v3_copy(out->pseudo_normal_A, &b->fd[f].n_edge[3 * best_idx]);
    else amigo_v3_copy(out->pseudo_normal_A, &b->fd[f].n_vert[3 * best_idx]);
    return AMIGO_OK;
}

/* ---------------------------------------------------------------- rays */

/* slab test: does the segment [0, tmax] of the ray hit the box, entry parameter in *tn */
static inline int ray_box(const bvh_node *nd, const double o[3], const double inv[3], const double d[3], double tmax,
                          double *tn)
{
    double t0 = 0.0, t1 = tmax;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (o[k] < nd->lo[k] || o[k] > nd->hi[k]) return 0;
            continue;
        }
        double ta = (nd->lo[k] - o[k]) * inv[k], tb = (nd->hi[k] - o[k]) * inv[k];
        if (ta > tb) { double t = ta; ta = tb; tb = t; }
        if (ta > t0) t0 = ta;
        if (tb < t1) t1 = tb;
        if (t0 > t1) return 0;
    }
    *tn = t0;
    return 1;
}

/* Moller-Trumbore; returns 1 with *t when the segment [0, tmax] crosses the triangle */
static inline int ray_tri(const bvh_tri *tr, const double o[3], const double d[3], double tmax, double *t)
{
    double e1[3], e2[3], pv[3], tv[3], qv[3];
    amigo_v3_sub(e1, tr->b, tr->a);
    amigo_v3_sub(e2, tr->c, tr->a);
    amigo_v3_cross(pv, d, e2);
    double det = amigo_v3_dot(e1, pv);
    double scale = amigo_v3_norm(e1) * amigo_v3_norm(e2) * amigo_v3_norm(d);
    if (fabs(det) <= 1e-15 * scale) return 0; /* parallel to the plane */
    double idet = 1.0 / det;
    amigo_v3_sub(tv, o, tr->a);
    double u = amigo_v3_dot(tv, pv) * idet;
    if (u < 0.0 || u > 1.0) return 0;
    amigo_v3_cross(qv, tv, e1);
    double v = amigo_v3_dot(d, qv) * idet;
    if (v < 0.0 || u + v > 1.0) return 0;
    double tt = amigo_v3_dot(e2, qv) * idet;
    if (tt < 0.0 || tt > tmax) return 0;
    *t = tt;
    return 1;
}

static amigo_status ray_check(const amigo_bvh *b, const double o[3], const double d[3], double t_max, const void *o1)
{
    if (b == NULL || o == NULL || d == NULL || o1 == NULL) return AMIGO_ERR_NULL;
    if (b->n_faces == 0) return AMIGO_ERR_STATE;
    if (!amigo_v3_isfinite(o) || !amigo_v3_isfinite(d) || isnan(t_max)) return AMIGO_ERR_NONFINITE;
    if (amigo_v3_dot(d, d) == 0.0 || t_max < 0.0) return AMIGO_ERR_RANGE;
    return AMIGO_OK;
}

amigo_status amigo_bvh_raycast(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3], double t_max,
                               int *hit, double *t_hit, uint32_t *face)
{
    amigo_status st = ray_check(b, origin_A_m, dir_A, t_max, hit);
    if (st != AMIGO_OK) return st;
    double inv[3];
    for (int k = 0; k < 3; ++k) inv[k] = dir_A[k] != 0.0 ? 1.0 / dir_A[k] : 0.0;
    uint32_t stack[AMIGO_BVH_STACK];
    int sp = 0;
    double best = t_max;
    int found = 0;
    uint32_t best_tri = 0;
    double tn;
    if (ray_box(&b->nodes[0], origin_A_m, inv, dir_A, best, &tn)) stack[sp++] = 0;
    while (sp > 0) {
        const bvh_node *nd = &b->nodes[stack[--sp]];
        if (nd->count > 0) {
            for (uint32_t i = nd->index; i < nd->index + nd->count; ++i) {
                double t;
                if (ray_tri(&b->tris[i], origin_A_m, dir_A, best, &t) && (!found || t < best)) {
                    best = t;
                    best_tri = i;
                    found = 1;
                }
            }
            continue;
        }
        uint32_t l = (uint32_t)(nd - b->nodes) + 1, r = nd->index;
        double tl, tr;
        int hl = ray_box(&b->nodes[l], origin_A_m, inv, dir_A, best, &tl);
        int hr = ray_box(&b->nodes[r], origin_A_m, inv, dir_A, best, &tr);
        if (hl && hr) {
            if (tl <= tr) { stack[sp++] = r; stack[sp++] = l; }
            else { stack[sp++] = l; stack[sp++] = r; }
        } else if (hl) stack[sp++] = l;
        else if (hr) stack[sp++] = r;
    }
    *hit = found;
    if (found) {
        if (t_hit != NULL) *t_hit = best;
        if (face != NULL) *face = b->tri_face[best_tri];
    }
    return AMIGO_OK;
}

amigo_status amigo_bvh_raycount(const amigo_bvh *b, const double origin_A_m[3], const double dir_A[3], double t_max,
                                size_t *n_hits)
{
    amigo_status st = ray_check(b, origin_A_m, dir_A, t_max, n_hits);
    if (st != AMIGO_OK) return st;
    double inv[3];
    for (int k = 0; k < 3; ++k) inv[k] = dir_A[k] != 0.0 ? 1.0 / dir_A[k] : 0.0;
    uint32_t stack[AMIGO_BVH_STACK];
    int sp = 0;
    size_t count = 0;
    double tn;
    if (ray_box(&b->nodes[0], origin_A_m, inv, dir_A, t_max, &tn)) stack[sp++] = 0;
    while (sp > 0) {
        const bvh_node *nd = &b->nodes[stack[--sp]];
        if (nd->count > 0) {
            for (uint32_t i = nd->index; i < nd->index + nd->count; ++i) {
                double t;
                if (ray_tri(&b->tris[i], origin_A_m, dir_A, t_max, &t)) ++count;
            }
            continue;
        }
        uint32_t l = (uint32_t)(nd - b->nodes) + 1, r = nd->index;
        if (ray_box(&b->nodes[l], origin_A_m, inv, dir_A, t_max, &tn)) stack[sp++] = l;
        if (ray_box(&b->nodes[r], origin_A_m, inv, dir_A, t_max, &tn)) stack[sp++] = r;
    }
    *n_hits = count;
    return AMIGO_OK;
}
