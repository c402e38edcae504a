/* Test meshes for the BODY tests (bvh, surface, contact, robot): boxes and icospheres filled straight
 * into an amigo_shape (free with body_mesh_free; these do not need shape.c). Test-only helper. */
#ifndef AMIGO_DYNAMICS_TEST_BODY_MESHES_H
#define AMIGO_DYNAMICS_TEST_BODY_MESHES_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"

static inline void body_mesh_free(amigo_shape *s)
{
    free(s->v_PO_A_m);
    free(s->faces);
    memset(s, 0, sizeof *s);
}

/* Axis-aligned box [lo, hi], outward-wound, 12 faces. */
static inline int body_mesh_box(amigo_shape *s, const double lo[3], const double hi[3])
{
    static const uint32_t F[36] = {0, 2, 1, 0, 3, 2, /* z = lo */ 4, 5, 6, 4, 6, 7, /* z = hi */
                                   0, 1, 5, 0, 5, 4, /* y = lo */ 3, 7, 6, 3, 6, 2, /* y = hi */
                                   0, 4, 7, 0, 7, 3, /* x = lo */ 1, 2, 6, 1, 6, 5 /* x = hi */};
    s->n_vertices = 8;
    s->n_faces = 12;
    s->v_PO_A_m = malloc(24 * sizeof(double));
    s->faces = malloc(36 * sizeof(uint32_t));
    if (!s->v_PO_A_m || !s->faces) return -1;
    for (int i = 0; i < 8; ++i) {
        int bx = (i == 1 || i == 2 || i == 5 || i == 6), by = (i == 2 || i == 3 || i == 6 || i == 7), bz = i >= 4;
        s->v_PO_A_m[3 * i + 0] = bx ? hi[0] : lo[0];
        s->v_PO_A_m[3 * i + 1] = by ? hi[1] : lo[1];
        s->v_PO_A_m[3 * i + 2] = bz ? hi[2] : lo[2];
    }
    memcpy(s->faces, F, sizeof F);
    return 0;
}

/* Rotate every vertex of s by dcm (row-major, v <- dcm v). */
static inline void body_mesh_rotate(amigo_shape *s, const double dcm[9])
{
    for (size_t i = 0; i < s->n_vertices; ++i) {
        double v[3];
        amigo_m33_mul_v3(v, dcm, &s->v_PO_A_m[3 * i]);
        amigo_v3_copy(&s->v_PO_A_m[3 * i], v);
    }
}

/* Icosphere of radius R with `level` subdivisions (20 * 4^level faces); when bumpy != 0 each vertex
 * radius is scaled by 1 + bumpy * sin(3x/R) cos(2y/R) sin(z/R + 1) (star-shaped, non-convex). */
static inline int body_mesh_icosphere(amigo_shape *s, double R, int level, double bumpy)
{
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    const double V0[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const uint32_t F0[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    size_t nf = 20, nv = 12;
    size_t nf_max = 20, nv_max = 12;
    for (int l = 0; l < level; ++l) { nv_max += nf_max * 3 / 2; nf_max *= 4; }
    double *v = malloc(3 * nv_max * sizeof *v);
    uint32_t *f = malloc(3 * nf_max * sizeof *f);
    uint32_t *f2 = malloc(3 * nf_max * sizeof *f2);
    size_t hsize = 1;
    while (hsize < 4 * nv_max) hsize <<= 1;
    uint64_t *hkey = malloc(hsize * sizeof *hkey);
    uint32_t *hval = malloc(hsize * sizeof *hval);
    if (!v || !f || !f2 || !hkey || !hval) return -1;
    for (int i = 0; i < 12; ++i) {
        double n = sqrt(V0[i][0] * V0[i][0] + V0[i][1] * V0[i][1] + V0[i][2] * V0[i][2]);
        for (int k = 0; k < 3; ++k) v[3 * i + k] = V0[i][k] / n;
    }
    memcpy(f, F0, sizeof F0);
    for (int l = 0; l < level; ++l) {
        for (size_t i = 0; i < hsize; ++i) hkey[i] = UINT64_MAX;
        size_t nf2 = 0;
        for (size_t j = 0; j < nf; ++j) {
            uint32_t m[3];
            for (int e = 0; e < 3; ++e) {
                uint32_t a = f[3 * j + e], b = f[3 * j + (e + 1) % 3];
                uint64_t key = a < b ? ((uint64_t)a << 32 | b) : ((uint64_t)b << 32 | a);
                size_t h = (size_t)((key * 0x9E3779B97F4A7C15ull) >> 20) & (hsize - 1);
                while (hkey[h] != UINT64_MAX && hkey[h] != key) h = (h + 1) & (hsize - 1);
                if (hkey[h] == key) m[e] = hval[h];
                else {
                    double p[3];
                    for (int k = 0; k < 3; ++k) p[k] = 0.5 * (v[3 * a + k] + v[3 * b + k]);
                    amigo_v3_normalize(p);
                    amigo_v3_copy(&v[3 * nv], p);
                    hkey[h] = key;
                    hval[h] = (uint32_t)nv;
                    m[e] = (uint32_t)nv++;
                }
            }
            uint32_t a = f[3 * j], b = f[3 * j + 1], c = f[3 * j + 2];
            uint32_t nt[12] = {a, m[0], m[2], b, m[1], m[0], c, m[2], m[1], m[0], m[1], m[2]};
            memcpy(&f2[3 * nf2], nt, sizeof nt);
            nf2 += 4;
        }
        memcpy(f, f2, 3 * nf2 * sizeof *f);
        nf = nf2;
    }
    for (size_t i = 0; i < nv; ++i) {
        double *p = &v[3 * i];
        double sc = R * (1.0 + bumpy * sin(3.0 * p[0]) * cos(2.0 * p[1]) * sin(p[2] + 1.0));
        amigo_v3_scale(p, sc, p);
    }
    free(f2); free(hkey); free(hval);
    s->n_vertices = nv;
    s->n_faces = nf;
    s->v_PO_A_m = v;
    s->faces = f;
    return 0;
}

/* Deterministic xorshift64* uniform in [0, 1). */
static inline double body_rand(uint64_t *st)
{
    *st ^= *st >> 12;
    *st ^= *st << 25;
    *st ^= *st >> 27;
    return (double)((*st * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

#endif
