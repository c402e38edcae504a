/**
 * @file polygrav.c
 * @brief Werner & Scheeres (1997) constant-density polyhedron gravity: model construction, the plain
 *        scalar reference kernel, dispatch to the AVX2 kernel (polygrav_avx2.c), batches over pthreads.
 */
#include "amigo_dynamics/polygrav.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amigo_dynamics/vec.h"
#include "polygrav_internal.h"

amigo_polygrav_opts amigo_polygrav_opts_default(void)
{
    amigo_polygrav_opts o;
    o.kernel = AMIGO_POLYGRAV_KERNEL_AUTO;
    o.max_threads = 0;
    return o;
}

/* ------------------------------------------------------------------------------------------------ */
/* construction                                                                                     */

typedef struct pg_half { uint32_t lo, hi, face; uint8_t fwd; } pg_half;

static int cmp_half(const void *pa, const void *pb)
{
    const pg_half *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->face > b->face) - (a->face < b->face);
}

static double signed_volume(const amigo_shape *s, double com[3])
{
    const double *o = s->v_PO_A_m; /* reference point: first vertex (less cancellation) */
    double vol = 0.0, m1[3] = { 0.0, 0.0, 0.0 };
    for (size_t k = 0; k < s->n_faces; ++k) {
        double a[3], b[3], c[3], x[3];
        amigo_v3_sub(a, s->v_PO_A_m + 3 * s->faces[3 * k], o);
        amigo_v3_sub(b, s->v_PO_A_m + 3 * s->faces[3 * k + 1], o);
        amigo_v3_sub(c, s->v_PO_A_m + 3 * s->faces[3 * k + 2], o);
        amigo_v3_cross(x, b, c);
        double vt = amigo_v3_dot(a, x) / 6.0;
        vol += vt;
        for (int j = 0; j < 3; ++j) m1[j] += vt * (a[j] + b[j] + c[j]) / 4.0;
    }
    for (int j = 0; j < 3; ++j) com[j] = o[j] + (vol != 0.0 ? m1[j] / vol : 0.0);
    return vol;
}

void amigo_polygrav_destroy(amigo_polygrav *g)
{
    if (g == NULL) return;
    if (g->ws != NULL)
        for (size_t i = 0; i < g->n_ws; ++i) free(g->ws[i]);
    free(g->ws);
    free(g->ws_busy);
    free(g->soa_block);
    free(g->v);
    free(g->faces);
    free(g->edges);
    free(g);
}

static int online_cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1) n = 1;
    if (n > 256) n = 256;
    return (int)n;
}

amigo_status amigo_polygrav_create_ex(const amigo_shape *s, double density_kgm3, const amigo_polygrav_opts *opts,
                                      amigo_polygrav **out)
{
    if (s == NULL || out == NULL || s->v_PO_A_m == NULL || s->faces == NULL) return AMIGO_ERR_NULL;
    amigo_polygrav_opts o = opts ? *opts : amigo_polygrav_opts_default();
    if ((o.kernel != AMIGO_POLYGRAV_KERNEL_AUTO && o.kernel != AMIGO_POLYGRAV_KERNEL_SCALAR &&
         o.kernel != AMIGO_POLYGRAV_KERNEL_AVX2) || o.max_threads < 0 || o.max_threads > 256)
        return AMIGO_ERR_PARAM;
    if (o.kernel == AMIGO_POLYGRAV_KERNEL_AVX2 && !amigo_polygrav_avx2_available()) return AMIGO_ERR_UNSUPPORTED;
    if (!isfinite(density_kgm3)) return AMIGO_ERR_NONFINITE;
    if (!(density_kgm3 > 0.0)) return AMIGO_ERR_RANGE;
    size_t nv = s->n_vertices, nf = s->n_faces;
    if (nv < 4 || nf < 4 || nv > UINT32_MAX || nf > UINT32_MAX / 3) return AMIGO_ERR_MESH;
    for (size_t i = 0; i < 3 * nv; ++i)
        if (!isfinite(s->v_PO_A_m[i])) return AMIGO_ERR_NONFINITE;
    for (size_t k = 0; k < 3 * nf; ++k)
        if (s->faces[k] >= nv) return AMIGO_ERR_MESH;
    double com[3];
    double vol = signed_volume(s, com);
    if (!(vol > 0.0)) return AMIGO_ERR_MESH;

    amigo_polygrav *g = calloc(1, sizeof *g);
    if (g == NULL) return AMIGO_ERR_NOMEM;
    amigo_status st = AMIGO_OK;
    pg_half *he = NULL;
    g->nv = nv;
    g->nf = nf;
    g->ne = 3 * nf / 2;
    g->density_kgm3 = density_kgm3;
    g->Grho = AMIGO_G_SI * density_kgm3;
    g->volume_m3 = vol;
    g->gm = g->Grho * vol;
    amigo_v3_copy(g->com, com);
    g->v = malloc(3 * nv * sizeof *g->v);
    g->faces = malloc(nf * sizeof *g->faces);
    g->edges = malloc((g->ne + 1) * sizeof *g->edges);
    he = malloc(3 * nf * sizeof *he);
    if (g->v == NULL || g->faces == NULL || g->edges == NULL || he == NULL) { st = AMIGO_ERR_NOMEM; goto fail; }
    memcpy(g->v, s->v_PO_A_m, 3 * nv * sizeof *g->v);

    /* faces: unit outward normal n and F = n n^T */
    for (size_t k = 0; k < nf; ++k) {
        pg_face *f = g->faces + k;
        const uint32_t *t = s->faces + 3 * k;
        double ab[3], ac[3], n[3];
        amigo_v3_sub(ab, g->v + 3 * t[1], g->v + 3 * t[0]);
        amigo_v3_sub(ac, g->v + 3 * t[2], g->v + 3 * t[0]);
        amigo_v3_cross(n, ab, ac);
        if (!(amigo_v3_normalize(n) > 0.0)) { st = AMIGO_ERR_MESH; goto fail; }
        amigo_v3_copy(f->n, n);
        f->F[0] = n[0] * n[0]; f->F[1] = n[0] * n[1]; f->F[2] = n[0] * n[2];
        f->F[3] = n[1] * n[1]; f->F[4] = n[1] * n[2]; f->F[5] = n[2] * n[2];
        f->v[0] = t[0]; f->v[1] = t[1]; f->v[2] = t[2];
        f->pad = 0;
    }
    /* edges: pair the two half-edges, E = n_A n_e^A^T + n_B n_e^B^T with n_e^X the in-plane normal
     * of the edge pointing out of face X (t x n_X for the direction t in which X traverses it) */
    for (size_t k = 0; k < nf; ++k)
        for (int j = 0; j < 3; ++j) {
            uint32_t a = s->faces[3 * k + j], b = s->faces[3 * k + (j + 1) % 3];
            pg_half *h = he + 3 * k + j;
            h->lo = a < b ? a : b;
            h->hi = a < b ? b : a;
            h->fwd = (uint8_t)(a < b);
            h->face = (uint32_t)k;
        }
    qsort(he, 3 * nf, sizeof *he, cmp_half);
    if ((3 * nf) % 2 != 0) { st = AMIGO_ERR_MESH; goto fail; }
    for (size_t i = 0, e = 0; i < 3 * nf; i += 2, ++e) {
        const pg_half *h1 = he + i, *h2 = he + i + 1;
        if (h1->lo != h2->lo || h1->hi != h2->hi || h1->fwd == h2->fwd ||
            (i + 2 < 3 * nf && he[i + 2].lo == h1->lo && he[i + 2].hi == h1->hi)) {
            st = AMIGO_ERR_MESH;
            goto fail;
        }
        pg_edge *E = g->edges + e;
        double t[3], nA[3], nB[3], m[9];
        amigo_v3_sub(t, g->v + 3 * h1->hi, g->v + 3 * h1->lo);
        E->len = amigo_v3_normalize(t);
        E->a = h1->lo;
        E->b = h1->hi;
        /* face traversing lo->hi sees direction t, the other sees -t */
        const pg_half *fA = h1->fwd ? h1 : h2, *fB = h1->fwd ? h2 : h1;
        const double *n1 = g->faces[fA->face].n, *n2 = g->faces[fB->face].n;
        double mt[3] = { -t[0], -t[1], -t[2] };
        amigo_v3_cross(nA, t, n1);
        amigo_v3_cross(nB, mt, n2);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) m[3 * r + c] = n1[r] * nA[c] + n2[r] * nB[c];
        E->E[0] = m[0];
        E->E[1] = 0.5 * (m[1] + m[3]);
        E->E[2] = 0.5 * (m[2] + m[6]);
        E->E[3] = m[4];
        E->E[4] = 0.5 * (m[5] + m[7]);
        E->E[5] = m[8];
    }
    free(he);
    he = NULL;

    /* structure-of-arrays copies (one-point SIMD kernel) */
    g->nv4 = (nv + 3) / 4 * 4;
    g->nf4 = (nf + 3) / 4 * 4;
    g->ne4 = (g->ne + 3) / 4 * 4;
    {
        size_t bytes = (3 * g->nv4 + 9 * g->nf4 + 7 * g->ne4) * sizeof(double) + (3 * g->nf4 + 2 * g->ne4) * sizeof(uint32_t);
        bytes = (bytes + 64 + 63) / 64 * 64;
        g->soa_block = aligned_alloc(64, bytes);
        if (g->soa_block == NULL) { st = AMIGO_ERR_NOMEM; goto fail; }
        memset(g->soa_block, 0, bytes);
        double *d = g->soa_block;
        for (int j = 0; j < 3; ++j) { g->sv[j] = d; d += g->nv4; }
        for (int j = 0; j < 3; ++j) { g->sfn[j] = d; d += g->nf4; }
        for (int j = 0; j < 6; ++j) { g->sfF[j] = d; d += g->nf4; }
        g->selen = d; d += g->ne4;
        for (int j = 0; j < 6; ++j) { g->seE[j] = d; d += g->ne4; }
        uint32_t *u = (uint32_t *)d;
        for (int j = 0; j < 3; ++j) { g->sf[j] = u; u += g->nf4; }
        g->sea = u; u += g->ne4;
        g->seb = u;
        for (size_t i = 0; i < nv; ++i)
            for (int j = 0; j < 3; ++j) g->sv[j][i] = g->v[3 * i + j];
        for (size_t k = 0; k < nf; ++k) {
            for (int j = 0; j < 3; ++j) { g->sf[j][k] = g->faces[k].v[j]; g->sfn[j][k] = g->faces[k].n[j]; }
            for (int j = 0; j < 6; ++j) g->sfF[j][k] = g->faces[k].F[j];
        }
        for (size_t e = 0; e < g->ne; ++e) {
            g->sea[e] = g->edges[e].a;
            g->seb[e] = g->edges[e].b;
            g->selen[e] = g->edges[e].len;
            for (int j = 0; j < 6; ++j) g->seE[j][e] = g->edges[e].E[j];
        }
    }

    /* kernel and workspaces */
    g->use_avx2 = (o.kernel != AMIGO_POLYGRAV_KERNEL_SCALAR) && amigo_polygrav_avx2_available();
    g->max_threads = o.max_threads > 0 ? o.max_threads : online_cores();
    if (g->use_avx2) {
        g->n_ws = (size_t)g->max_threads + 2;
        g->ws = calloc(g->n_ws, sizeof *g->ws);
        g->ws_busy = malloc(g->n_ws * sizeof *g->ws_busy);
        if (g->ws == NULL || g->ws_busy == NULL) { st = AMIGO_ERR_NOMEM; goto fail; }
        size_t bytes = PG_WS_STRIDE * g->nv4 * sizeof(double);
        bytes = (bytes + 63) / 64 * 64;
        for (size_t i = 0; i < g->n_ws; ++i) {
            g->ws[i] = aligned_alloc(64, bytes);
            if (g->ws[i] == NULL) { st = AMIGO_ERR_NOMEM; goto fail; }
            atomic_flag_clear(&g->ws_busy[i]);
        }
    }
    *out = g;
    return AMIGO_OK;
fail:
    free(he);
    amigo_polygrav_destroy(g);
    return st;
}

amigo_status amigo_polygrav_create(const amigo_shape *s, double density_kgm3, amigo_polygrav **out)
{
    return amigo_polygrav_create_ex(s, density_kgm3, NULL, out);
}

/* ------------------------------------------------------------------------------------------------ */
/* scalar reference kernel                                                                          */

/**
 * L_e = ln((r1 + r2 + e)/(r1 + r2 - e)) without cancellation: when the point projects inside the
 * edge (r1.r2 < 0), r1 + r2 - e = 2 |r1 x r2|^2 / ((r1 r2 - r1.r2)(r1 + r2 + e)); otherwise the direct
 * difference is well conditioned, and for distant edges L = 2 atanh(e/(r1 + r2)) keeps full relative
 * accuracy as L -> 0. 0 on the edge / at its end points (see polygrav.h).
 */
static double edge_L(const double r1[3], const double r2[3], double R1, double R2, double len)
{
    double dot = amigo_v3_dot(r1, r2);
    double a = R1 + R2 + len;
    if (dot < 0.0) {
        double c[3];
        amigo_v3_cross(c, r1, r2);
        double c2 = amigo_v3_dot(c, c);
        double tol = PG_ON_TOL * R1 * R2;
        if (c2 <= tol * tol) return 0.0;
        return log(a * a * (R1 * R2 - dot) / (2.0 * c2));
    }
    double b = R1 + R2 - len;
    if (b <= PG_ON_TOL * a) return 0.0;
    double sat = len / (R1 + R2);
    /* ln(a/b) = 2 atanh(e/(r1+r2)): accurate for the small L of distant edges (a/b -> 1) */
    if (sat <= PG_ATANH_MAX) return 2.0 * atanh(sat);
    return log(a / b);
}

/**
 * Signed solid angle of the triangle (r1, r2, r3) seen from the field point (van Oosterom &
 * Strackee): 2 atan2(r1.(r2 x r3), R1R2R3 + R1 r2.r3 + R2 r3.r1 + R3 r1.r2). In the face plane
 * inside the triangle (D < 0, N ~ 0) the mean 0 of the one-sided limits +-2 pi is returned.
 */
static double face_omega(const double r1[3], const double r2[3], const double r3[3], double R1, double R2, double R3)
{
    double c[3];
    amigo_v3_cross(c, r2, r3);
    double N = amigo_v3_dot(r1, c);
    double P = R1 * R2 * R3;
    double D = P + R1 * amigo_v3_dot(r2, r3) + R2 * amigo_v3_dot(r3, r1) + R3 * amigo_v3_dot(r1, r2);
    if (D < 0.0 && fabs(N) <= PG_ON_TOL * P) return 0.0;
    return 2.0 * atan2(N, D);
}

static void eval_ref(const amigo_polygrav *g, const double P[3], amigo_field_sample *out)
{
    double Ue = 0.0, ge[3] = { 0.0, 0.0, 0.0 }, He[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };
    double Uf = 0.0, gf[3] = { 0.0, 0.0, 0.0 }, Hf[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }, wsum = 0.0;
    for (size_t e = 0; e < g->ne; ++e) {
        const pg_edge *E = g->edges + e;
        double r1[3], r2[3], Er[3];
        amigo_v3_sub(r1, g->v + 3 * E->a, P);
        amigo_v3_sub(r2, g->v + 3 * E->b, P);
        double L = edge_L(r1, r2, amigo_v3_norm(r1), amigo_v3_norm(r2), E->len);
        amigo_sym6_mul_v3(Er, E->E, r1);
        Ue += L * amigo_v3_dot(r1, Er);
        for (int j = 0; j < 3; ++j) ge[j] += L * Er[j];
        for (int j = 0; j < 6; ++j) He[j] += L * E->E[j];
    }
    for (size_t k = 0; k < g->nf; ++k) {
        const pg_face *f = g->faces + k;
        double r1[3], r2[3], r3[3];
        amigo_v3_sub(r1, g->v + 3 * f->v[0], P);
        amigo_v3_sub(r2, g->v + 3 * f->v[1], P);
        amigo_v3_sub(r3, g->v + 3 * f->v[2], P);
        double w = face_omega(r1, r2, r3, amigo_v3_norm(r1), amigo_v3_norm(r2), amigo_v3_norm(r3));
        double s = amigo_v3_dot(f->n, r1); /* F r1 = n (n.r1) */
        Uf += w * s * s;
        for (int j = 0; j < 3; ++j) gf[j] += w * s * f->n[j];
        for (int j = 0; j < 6; ++j) Hf[j] += w * f->F[j];
        wsum += w;
    }
    double Gr = g->Grho;
    out->U_m2ps2 = 0.5 * Gr * (Ue - Uf);
    for (int j = 0; j < 3; ++j) out->g_A_mps2[j] = Gr * (gf[j] - ge[j]);
    for (int j = 0; j < 6; ++j) out->H_A_ps2[j] = Gr * (He[j] - Hf[j]);
    out->laplacian_ps2 = -Gr * wsum;
}

amigo_status amigo_polygrav_eval_ref(const amigo_polygrav *g, const double r_PO_A_m[3], amigo_field_sample *out)
{
    if (g == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    eval_ref(g, r_PO_A_m, out);
    return AMIGO_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* dispatch                                                                                         */

static double *ws_acquire(const amigo_polygrav *g, size_t *slot)
{
    for (size_t i = 0; i < g->n_ws; ++i)
        if (!atomic_flag_test_and_set_explicit(&g->ws_busy[i], memory_order_acquire)) {
            *slot = i;
            return g->ws[i];
        }
    return NULL;
}

static void ws_release(const amigo_polygrav *g, size_t slot)
{
    atomic_flag_clear_explicit(&g->ws_busy[slot], memory_order_release);
}

/** Evaluate n points with workspace ws (NULL = scalar reference). */
static void eval_chunk(const amigo_polygrav *g, size_t n, const double *r, amigo_field_sample *out, double *ws)
{
    if (ws == NULL) {
        for (size_t i = 0; i < n; ++i) eval_ref(g, r + 3 * i, out + i);
        return;
    }
    for (size_t i = 0; i < n; i += 4) {
        double P4[12];
        amigo_field_sample o4[4];
        size_t m = n - i < 4 ? n - i : 4;
        for (size_t l = 0; l < 4; ++l) {
            size_t src = i + (l < m ? l : m - 1); /* pad a short group with its last point */
            P4[3 * l] = r[3 * src];
            P4[3 * l + 1] = r[3 * src + 1];
            P4[3 * l + 2] = r[3 * src + 2];
        }
        amigo_polygrav_kernel4_avx2(g, P4, ws, o4);
        for (size_t l = 0; l < m; ++l) out[i + l] = o4[l];
    }
}

amigo_status amigo_polygrav_eval(const amigo_polygrav *g, const double r_PO_A_m[3], amigo_field_sample *out)
{
    if (g == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    size_t slot = 0;
    double *ws = g->use_avx2 ? ws_acquire(g, &slot) : NULL;
    if (ws != NULL) {
        amigo_polygrav_kernel1_avx2(g, r_PO_A_m, ws, out);
        ws_release(g, slot);
    } else {
        eval_ref(g, r_PO_A_m, out);
    }
    return AMIGO_OK;
}

typedef struct pg_job {
    const amigo_polygrav *g;
    size_t n;
    const double *r;
    amigo_field_sample *out;
    double *ws;
} pg_job;

static void *job_main(void *arg)
{
    pg_job *j = arg;
    eval_chunk(j->g, j->n, j->r, j->out, j->ws);
    return NULL;
}

#define PG_MAX_JOBS 256

amigo_status amigo_polygrav_eval_batch(const amigo_polygrav *g, size_t n, const double *r_PO_A_m,
                                       amigo_field_sample *out, int n_threads)
{
    if (g == NULL || ((r_PO_A_m == NULL || out == NULL) && n > 0)) return AMIGO_ERR_NULL;
    if (n_threads < 0) return AMIGO_ERR_RANGE;
    for (size_t i = 0; i < 3 * n; ++i)
        if (!isfinite(r_PO_A_m[i])) return AMIGO_ERR_NONFINITE;
    if (n == 0) return AMIGO_OK;
    int nt = n_threads == 0 ? g->max_threads : (n_threads < g->max_threads ? n_threads : g->max_threads);
    size_t groups = (n + 3) / 4;
    if ((size_t)nt > groups) nt = (int)groups;
    if (nt < 1) nt = 1;
    if (nt > PG_MAX_JOBS) nt = PG_MAX_JOBS;
    pg_job jobs[PG_MAX_JOBS];
    size_t slots[PG_MAX_JOBS];
    int have_ws[PG_MAX_JOBS];
    pthread_t tid[PG_MAX_JOBS];
    int started[PG_MAX_JOBS];
    /* split into nt chunks of whole 4-point groups */
    size_t done = 0;
    for (int t = 0; t < nt; ++t) {
        size_t gcount = groups / (size_t)nt + ((size_t)t < groups % (size_t)nt ? 1 : 0);
        size_t cnt = gcount * 4;
        if (done + cnt > n) cnt = n - done;
        jobs[t].g = g;
        jobs[t].n = cnt;
        jobs[t].r = r_PO_A_m + 3 * done;
        jobs[t].out = out + done;
        jobs[t].ws = g->use_avx2 ? ws_acquire(g, &slots[t]) : NULL;
        have_ws[t] = jobs[t].ws != NULL;
        started[t] = 0;
        done += cnt;
    }
    for (int t = 1; t < nt; ++t) started[t] = pthread_create(&tid[t], NULL, job_main, &jobs[t]) == 0;
    job_main(&jobs[0]);
    for (int t = 1; t < nt; ++t) {
        if (started[t])
            pthread_join(tid[t], NULL);
        else
            job_main(&jobs[t]); /* thread creation failed: run it here */
    }
    for (int t = 0; t < nt; ++t)
        if (have_ws[t]) ws_release(g, slots[t]);
    return AMIGO_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* accessors                                                                                        */

static amigo_status field_eval(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out)
{
    return amigo_polygrav_eval((const amigo_polygrav *)ctx, r_PO_A_m, out);
}

amigo_field amigo_polygrav_field(const amigo_polygrav *g)
{
    amigo_field f;
    f.eval = g ? field_eval : NULL;
    f.ctx = g;
    return f;
}

double amigo_polygrav_gm(const amigo_polygrav *g) { return g ? g->gm : 0.0; }
double amigo_polygrav_density(const amigo_polygrav *g) { return g ? g->density_kgm3 : 0.0; }
double amigo_polygrav_volume(const amigo_polygrav *g) { return g ? g->volume_m3 : 0.0; }
size_t amigo_polygrav_n_faces(const amigo_polygrav *g) { return g ? g->nf : 0; }
const char *amigo_polygrav_kernel_name(const amigo_polygrav *g)
{
    if (g == NULL) return "none";
    return g->use_avx2 ? "avx2" : "scalar";
}

amigo_status amigo_polygrav_com(const amigo_polygrav *g, double com_PO_A_m[3])
{
    if (g == NULL || com_PO_A_m == NULL) return AMIGO_ERR_NULL;
    amigo_v3_copy(com_PO_A_m, g->com);
    return AMIGO_OK;
}

amigo_status amigo_polygrav_density_for_gm(const amigo_shape *s, double gm_m3s2, double *density_kgm3)
{
    if (s == NULL || density_kgm3 == NULL || s->v_PO_A_m == NULL || s->faces == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(gm_m3s2)) return AMIGO_ERR_NONFINITE;
    if (!(gm_m3s2 > 0.0)) return AMIGO_ERR_RANGE;
    if (s->n_faces < 4) return AMIGO_ERR_RANGE;
    for (size_t k = 0; k < 3 * s->n_faces; ++k)
        if (s->faces[k] >= s->n_vertices) return AMIGO_ERR_RANGE;
    double com[3];
    double vol = signed_volume(s, com);
    if (!(vol > 0.0)) return AMIGO_ERR_RANGE;
    *density_kgm3 = gm_m3s2 / (AMIGO_G_SI * vol);
    return AMIGO_OK;
}
