/**
 * @file polygrav_internal.h
 * @brief Private layout of amigo_polygrav shared by the scalar (polygrav.c) and SIMD
 *        (polygrav_avx2.c) kernels. Not installed, not part of the API.
 */
#ifndef AMIGO_DYNAMICS_POLYGRAV_INTERNAL_H
#define AMIGO_DYNAMICS_POLYGRAV_INTERNAL_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/field.h"

/** One face: unit outward normal, F = n n^T packed (xx xy xz yy yz zz), vertex indices. 88 bytes. */
typedef struct pg_face {
    double n[3];
    double F[6];
    uint32_t v[3];
    uint32_t pad;
} pg_face;

/** One edge: E = n_A n_e^A^T + n_B n_e^B^T packed (symmetric), length, end vertices. 64 bytes. */
typedef struct pg_edge {
    double E[6];
    double len;
    uint32_t a, b;
} pg_edge;

/** Doubles per vertex in a 4-point workspace: (x, y, z, |r|) x 4 lanes. */
#define PG_WS_STRIDE 16

/** Relative tolerance of the on-face / on-edge tests (see polygrav.h). */
#define PG_ON_TOL 1e-14

/** L_e = 2 atanh(e / (r1 + r2)) is used for e / (r1 + r2) <= this (and r1.r2 >= 0), the log of the
 *  ratio above (fdlibm's atanh-series range, 3 - 2 sqrt2). */
#define PG_ATANH_MAX 0.1715728752538099

struct amigo_polygrav {
    double density_kgm3, Grho, gm, volume_m3, com[3];
    size_t nv, nf, ne;
    double *v;          /* 3 nv vertex coordinates [m] */
    pg_face *faces;     /* nf */
    pg_edge *edges;     /* ne */
    /* structure-of-arrays copies for the one-point kernel (faces/edges as SIMD lanes), padded to a
     * multiple of 4 with null entries (indices 0, zero dyads, zero length: they contribute 0) */
    size_t nv4, nf4, ne4;
    double *sv[3];                     /* nv4 vertex x, y, z */
    uint32_t *sf[3];                   /* nf4 face vertex indices */
    double *sfn[3], *sfF[6];           /* nf4 normals and F dyads */
    uint32_t *sea, *seb;               /* ne4 edge end vertices */
    double *selen, *seE[6];            /* ne4 edge lengths and E dyads */
    void *soa_block;                   /* one allocation holding all of the above */
    int use_avx2;       /* fast kernel selected */
    int max_threads;    /* batch threads at most */
    size_t n_ws;        /* number of workspaces */
    double **ws;        /* n_ws workspaces of PG_WS_STRIDE * nv doubles (32-byte aligned) */
    atomic_flag *ws_busy;
};

/** 1 when the AVX2+FMA kernel was built (SLEEF found) and this CPU runs it. */
int amigo_polygrav_avx2_available(void);

/**
 * Self-check of the AVX2 kernel's own log-ratio and atan2 against libm on 800000 random arguments.
 * @return 1 and the maximum relative errors when the kernel is available, 0 otherwise.
 */
int amigo_polygrav_avx2_math_check(double *max_rel_log, double *max_rel_atan2);

/**
 * Fast kernel: U, g, H, Laplacian at 4 points P4 (x0 y0 z0 x1 ...), all finite, with workspace ws
 * (PG_WS_STRIDE * nv doubles, 32-byte aligned). Writes out[0..3].
 */
void amigo_polygrav_kernel4_avx2(const struct amigo_polygrav *g, const double *P4, double *ws,
                                 amigo_field_sample out[4]);

/**
 * Fast one-point kernel (four faces / edges per SIMD lane group) with workspace ws (4 * nv4 doubles,
 * 32-byte aligned). Writes *out.
 */
void amigo_polygrav_kernel1_avx2(const struct amigo_polygrav *g, const double *P, double *ws, amigo_field_sample *out);

#endif /* AMIGO_DYNAMICS_POLYGRAV_INTERNAL_H */
