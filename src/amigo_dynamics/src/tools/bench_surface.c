/* amigo_bench_surface: timing of the BVH surface queries (surface.h) on a shape model, against brute
 * force over every face. Prints figures; not a test. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_tool.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo_bench_surface [--shape FILE] [--units km|m] [--zero-based] [--n N] [--seed S]\n"
            "  Times amigo_surface_closest / _raycast / _inside on N random points (default 100000) near and\n"
            "  around the mesh, a brute-force closest point over every face for comparison, and the\n"
            "  contact evaluation (contact.h) of the AMIGO robot on and above the surface.\n"
            "  default shape: %s/shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj (km, one-based)\n",
            AMIGO_DATA_DIR);
}

static double urand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

/* brute-force unsigned distance (Ericson-free: plane projection or nearest segment) */
static double seg2(const double p[3], const double *a, const double *b)
{
    double ab[3], ap[3], q[3], d[3];
    amigo_v3_sub(ab, b, a);
    amigo_v3_sub(ap, p, a);
    double t = amigo_v3_dot(ap, ab) / amigo_v3_dot(ab, ab);
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    amigo_v3_axpy(q, a, t, ab);
    amigo_v3_sub(d, p, q);
    return amigo_v3_dot(d, d);
}
static double brute(const amigo_shape *s, const double p[3])
{
    double best = INFINITY;
    for (size_t f = 0; f < s->n_faces; ++f) {
        const double *A = &s->v_PO_A_m[3 * s->faces[3 * f]], *B = &s->v_PO_A_m[3 * s->faces[3 * f + 1]],
                     *C = &s->v_PO_A_m[3 * s->faces[3 * f + 2]];
        double e1[3], e2[3], n[3], ap[3], q[3];
        amigo_v3_sub(e1, B, A);
        amigo_v3_sub(e2, C, A);
        amigo_v3_cross(n, e1, e2);
        amigo_v3_normalize(n);
        amigo_v3_sub(ap, p, A);
        double h = amigo_v3_dot(ap, n);
        amigo_v3_axpy(q, p, -h, n);
        const double *P[3] = {A, B, C};
        int in = 1;
        for (int k = 0; k < 3; ++k) {
            double e[3], pq[3], cr[3];
            amigo_v3_sub(e, P[(k + 1) % 3], P[k]);
            amigo_v3_sub(pq, q, P[k]);
            amigo_v3_cross(cr, e, pq);
            if (amigo_v3_dot(cr, n) < 0.0) in = 0;
        }
        double d2 = in ? h * h : fmin(seg2(p, A, B), fmin(seg2(p, B, C), seg2(p, C, A)));
        if (d2 < best) best = d2;
    }
    return sqrt(best);
}

int main(int argc, char **argv)
{
    char def[1024];
    snprintf(def, sizeof def, "%s/shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj", AMIGO_DATA_DIR);
    const char *path = def;
    amigo_shape_load_opts opts = amigo_shape_load_opts_default();
    long n = 100000;
    uint64_t seed = 1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { usage(stdout); return 0; }
        else if (!strcmp(argv[i], "--shape") && i + 1 < argc) path = argv[++i];
        else if (!strcmp(argv[i], "--units") && i + 1 < argc) {
            ++i;
            if (!strcmp(argv[i], "km")) opts.units = AMIGO_SHAPE_UNITS_KM;
            else if (!strcmp(argv[i], "m")) opts.units = AMIGO_SHAPE_UNITS_M;
            else { fprintf(stderr, "amigo_bench_surface: --units must be km or m\n"); return 2; }
        } else if (!strcmp(argv[i], "--zero-based")) opts.zero_based = 1;
        else if (!strcmp(argv[i], "--n") && i + 1 < argc) {
            char *end;
            n = strtol(argv[++i], &end, 10);
            if (*end || n < 1) { fprintf(stderr, "amigo_bench_surface: --n needs a positive integer\n"); return 2; }
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            seed = strtoull(argv[++i], NULL, 10);
            if (seed == 0) seed = 1;
        } else { fprintf(stderr, "amigo_bench_surface: unknown or incomplete option '%s'\n", argv[i]); usage(stderr); return 2; }
    }
    amigo_shape s;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_load(path, &opts, &s, &eb);
    if (st < 0) {
        fprintf(stderr, "amigo_bench_surface: cannot load %s: %s (%s)\n", path, amigo_status_str(st), eb.msg);
        return 1;
    }
    double t0 = amigo_tool_wall_s();
    amigo_bvh *b = NULL;
    st = amigo_bvh_create(&s, &b);
    double t_build = amigo_tool_wall_s() - t0;
    if (st != AMIGO_OK) {
        fprintf(stderr, "amigo_bvh_create: %s\n", amigo_status_str(st));
        amigo_shape_free(&s);
        return 1;
    }
    double lo[3], hi[3];
    amigo_bvh_bounds(b, lo, hi);
    double ext = 0.0;
    for (int k = 0; k < 3; ++k) ext = fmax(ext, hi[k] - lo[k]);
    printf("shape %s\n  %zu vertices, %zu faces, extent %.1f m\n", path, s.n_vertices, s.n_faces, ext);
    printf("bvh: build %.3f ms, %zu nodes, depth %d\n", 1e3 * t_build, amigo_bvh_n_nodes(b), amigo_bvh_depth(b));

    /* points: half within 0..20 m of a random vertex (near surface, the contact/touchdown case), a
     * quarter anywhere in the bounding box, a quarter out to 2x the extent */
    double *pts = malloc(3 * (size_t)n * sizeof *pts);
    double *dirs = malloc(3 * (size_t)n * sizeof *dirs);
    if (!pts || !dirs) { fprintf(stderr, "out of memory\n"); return 1; }
    for (long i = 0; i < n; ++i) {
        double *p = &pts[3 * i], *d = &dirs[3 * i];
        int kind = (int)(i % 4);
        if (kind < 2) {
            size_t v = (size_t)(urand(&seed) * (double)s.n_vertices);
            for (int k = 0; k < 3; ++k) p[k] = s.v_PO_A_m[3 * v + k] + 20.0 * (urand(&seed) - 0.5);
        } else if (kind == 2) {
            for (int k = 0; k < 3; ++k) p[k] = lo[k] + (hi[k] - lo[k]) * urand(&seed);
        } else {
            for (int k = 0; k < 3; ++k) p[k] = 0.5 * (lo[k] + hi[k]) + 2.0 * ext * (urand(&seed) - 0.5);
        }
        do {
            for (int k = 0; k < 3; ++k) d[k] = 2.0 * urand(&seed) - 1.0;
        } while (amigo_v3_norm(d) < 0.1 || amigo_v3_norm(d) > 1.0);
        amigo_v3_normalize(d);
    }
    double sum = 0.0;
    double c0 = amigo_tool_thread_cpu_s();
    t0 = amigo_tool_wall_s();
    for (long i = 0; i < n; ++i) {
        amigo_surface_point sp;
        amigo_surface_closest(b, &pts[3 * i], &sp);
        sum += sp.signed_distance_m;
    }
    double t_closest = (amigo_tool_wall_s() - t0) / (double)n;
    double c_closest = (amigo_tool_thread_cpu_s() - c0) / (double)n;
    /* near-surface only (kinds 0, 1) */
    t0 = amigo_tool_wall_s();
    long nn = 0;
    for (long i = 0; i < n; ++i) {
        if (i % 4 >= 2) continue;
        amigo_surface_point sp;
        amigo_surface_closest(b, &pts[3 * i], &sp);
        sum += sp.signed_distance_m;
        ++nn;
    }
    double t_near = (amigo_tool_wall_s() - t0) / (double)nn;
    int hits = 0;
    t0 = amigo_tool_wall_s();
    for (long i = 0; i < n; ++i) {
        int hit = 0;
        double t;
        amigo_surface_raycast(b, &pts[3 * i], &dirs[3 * i], INFINITY, &hit, &t, NULL);
        hits += hit;
    }
    double t_ray = (amigo_tool_wall_s() - t0) / (double)n;
    int ins = 0;
    t0 = amigo_tool_wall_s();
    for (long i = 0; i < n; ++i) {
        int in = 0;
        amigo_surface_inside(b, &pts[3 * i], &in);
        ins += in;
    }
    double t_inside = (amigo_tool_wall_s() - t0) / (double)n;
    /* brute force on a few points, and agreement */
    long nb = n < 200 ? n : 200;
    double maxdiff = 0.0;
    t0 = amigo_tool_wall_s();
    double bsum = 0.0;
    for (long i = 0; i < nb; ++i) bsum += brute(&s, &pts[3 * i]);
    double t_brute = (amigo_tool_wall_s() - t0) / (double)nb;
    for (long i = 0; i < nb; ++i) {
        amigo_surface_point sp;
        amigo_surface_closest(b, &pts[3 * i], &sp);
        maxdiff = fmax(maxdiff, fabs(fabs(sp.signed_distance_m) - brute(&s, &pts[3 * i])));
    }
    printf("queries on %ld points (%d%% inside, %d%% of rays hit):\n", n, (int)(100.0 * ins / n), (int)(100.0 * hits / n));
    printf("  closest/signed distance: %8.3f us per query (near-surface points: %.3f us)\n", 1e6 * t_closest, 1e6 * t_near);
    printf("  closest, thread CPU time: %7.3f us per query (robust on a loaded machine)\n", 1e6 * c_closest);
    printf("  raycast (unbounded):     %8.3f us per query\n", 1e6 * t_ray);
    printf("  inside:                  %8.3f us per query\n", 1e6 * t_inside);
    printf("  brute force closest:     %8.3f us per query (%ld points), speed-up %.0fx\n", 1e6 * t_brute, nb,
           t_brute / t_closest);
    printf("  max |BVH - brute force| distance: %.3e m\n", maxdiff);
    /* contact evaluation for the AMIGO robot (robot.h defaults): set down upright 0.1 mm deep on the
     * face nearest a vertex, and in flight 10 m above it (broad phase) */
    {
        amigo_robot_params rp = amigo_robot_params_default();
        double s_spring[AMIGO_CONTACT_MAX_POINTS][3];
        memset(s_spring, 0, sizeof s_spring);
        double t_on = 0.0, t_fly = 0.0;
        long n_sites = 200, reps = 50;
        size_t n_active = 0;
        for (long i = 0; i < n_sites; ++i) {
            size_t v = (size_t)(urand(&seed) * (double)s.n_vertices);
            double q_AS[4];
            amigo_surface_point sp;
            amigo_surface_frame(b, &s.v_PO_A_m[3 * v], q_AS, &sp);
            amigo_contact_pose pose;
            memset(&pose, 0, sizeof pose);
            memcpy(pose.q_AB, q_AS, sizeof q_AS);
            amigo_v3_axpy(pose.r_BO_A_m, sp.p_PO_A_m, 0.0876290517099 - 1e-4, sp.n_A);
            amigo_contact_output co;
            t0 = amigo_tool_wall_s();
            for (long k = 0; k < reps; ++k) amigo_contact_eval(&rp.contact, &rp.contact_shape, b, &pose, (const double(*)[3])s_spring, &co);
            t_on += amigo_tool_wall_s() - t0;
            n_active += co.n_active;
            amigo_v3_axpy(pose.r_BO_A_m, sp.p_PO_A_m, 10.0, sp.n_A);
            t0 = amigo_tool_wall_s();
            for (long k = 0; k < reps; ++k) amigo_contact_eval(&rp.contact, &rp.contact_shape, b, &pose, (const double(*)[3])s_spring, &co);
            t_fly += amigo_tool_wall_s() - t0;
        }
        printf("contact (AMIGO robot, %ld sites):\n", n_sites);
        printf("  on the surface (%.1f points active on average): %8.3f us per evaluation\n",
               (double)n_active / (double)n_sites, 1e6 * t_on / (double)(n_sites * reps));
        printf("  10 m above it (broad phase):                %8.3f us per evaluation\n",
               1e6 * t_fly / (double)(n_sites * reps));
    }
    printf("(checksum %.6e %.6e)\n", sum, bsum);
    free(pts);
    free(dirs);
    amigo_bvh_destroy(b);
    amigo_shape_free(&s);
    return 0;
}
