/**
 * @file bench_field_cache.c
 * @brief amigo_bench_field_cache: speed and accuracy of the Taylor field cache (field_cache.h) on a
 *        coast near a named body, against the exact polyhedron (polygrav.h). A benchmark program that
 *        prints figures (GUIDE.md 5), not a test.
 *
 *   amigo_bench_field_cache [--body NAME] [--face F] [--alt M] [--speed MPS] [--time S] [--h S]
 *                           [--radius M] [--tol EPS]
 *
 * The coast: rotating-frame point-mass motion (paper eq 1: g - 2 w x v - w x (w x rho), spin about +z
 * of asteroid_fixed through the centre of mass) from --alt above the centroid of face --face, velocity
 * --speed at 45 degrees between the face normal and a tangent, RK4 with step --h for --time seconds or
 * until the signed distance to the surface drops below 5 cm. Run once on the exact field and once on
 * the cache (update at the start of every step, the stages on the const view), timed (process CPU
 * time) without the surface query. Prints on stdout:
 *   steps, exact_s_per_step, cache_s_per_step, speedup, cache_exact_evals, final_position_diff_m,
 *   max_rel_accel_err (the cache against the exact field at every step's end point before the update,
 *   i.e. the farthest point from the anchor the integrator used), radius_m (last anchor's).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/field_cache.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: amigo_bench_field_cache [--body NAME] [--face F] [--alt M] [--speed MPS] [--time S] [--h S]\n"
               "                               [--radius M] [--tol EPS]\n"
               "\n"
               "Speed and accuracy of the Taylor field cache (field_cache.h) against the exact polyhedron on\n"
               "an RK4 coast in the rotating frame of a named body.\n"
               "  --body NAME   named body (default itokawa: 49152 faces)\n"
               "  --face F      start above the centroid of face F (default 1000)\n"
               "  --alt M       [m] start altitude along the face normal (default 0.5)\n"
               "  --speed MPS   [m/s] start speed, 45 deg between normal and tangent (default 0.05)\n"
               "  --time S      [s] duration at most (default 600)\n"
               "  --h S         [s] RK4 step (default 0.1)\n"
               "  --radius M    [m] fixed re-anchor radius (default 0 = automatic)\n"
               "  --tol EPS     [-] target relative acceleration error of the automatic radius (default 1e-6)\n"
               "  --help        this text\n");
}

typedef struct sim {
    amigo_field f;
    double w[3], com[3];
} sim;

static int accel(const sim *s, const double y[6], double a[6])
{
    amigo_field_sample fs;
    if (amigo_field_eval(&s->f, y, &fs) < 0) return -1;
    double rho[3], wr[3], wwr[3], wv[3];
    amigo_v3_sub(rho, y, s->com);
    amigo_v3_cross(wr, s->w, rho);
    amigo_v3_cross(wwr, s->w, wr);
    amigo_v3_cross(wv, s->w, y + 3);
    for (int i = 0; i < 3; ++i) {
        a[i] = y[3 + i];
        a[3 + i] = fs.g_A_mps2[i] - 2.0 * wv[i] - wwr[i];
    }
    return 0;
}

static int rk4(const sim *s, double h, double y[6])
{
    double k1[6], k2[6], k3[6], k4[6], t[6];
    if (accel(s, y, k1)) return -1;
    for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k1[i];
    if (accel(s, t, k2)) return -1;
    for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k2[i];
    if (accel(s, t, k3)) return -1;
    for (int i = 0; i < 6; ++i) t[i] = y[i] + h * k3[i];
    if (accel(s, t, k4)) return -1;
    for (int i = 0; i < 6; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return 0;
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* run: mode 2 cache with error measurement and the surface stop (finds the step count); then mode 0
   exact and 1 cache, timed, for exactly n_max steps without the surface query. Returns steps or -1. */
static long run(int mode, sim *s, const amigo_field *ex, amigo_field_cache *c, const amigo_bvh *b,
                const double y0[6], double h, double T, long n_max, double y_out[6], double *cpu_s, double *max_err)
{
    double y[6];
    memcpy(y, y0, sizeof y);
    s->f = mode ? amigo_field_cache_field(c) : *ex;
    if (mode) amigo_field_cache_reset(c);
    long n = 0;
    double t0 = cpu_now(), err = 0.0;
    for (double t = 0.0; t < T - 1e-9 && n < n_max; t += h) {
        if (mode == 2) {
            amigo_surface_point sp;
            if (amigo_surface_closest(b, y, &sp) < 0) return -1;
            if (sp.signed_distance_m < 0.05) break;
        }
        if (mode == 2 && c->valid) {
            amigo_field_sample a, e;
            if (amigo_field_cache_eval(c, y, &a) < 0 || amigo_field_eval(ex, y, &e) < 0) return -1;
            double d[3];
            amigo_v3_sub(d, a.g_A_mps2, e.g_A_mps2);
            double r = amigo_v3_norm(d) / amigo_v3_norm(e.g_A_mps2);
            if (r > err) err = r;
        }
        if (mode && amigo_field_cache_update(c, y, NULL) < 0) return -1;
        if (rk4(s, h, y)) return -1;
        ++n;
    }
    if (cpu_s) *cpu_s = cpu_now() - t0;
    if (max_err) *max_err = err;
    memcpy(y_out, y, sizeof y);
    return n;
}

int main(int argc, char **argv)
{
    const char *body = "itokawa";
    long face = 1000;
    double alt = 0.5, speed = 0.05, T = 600.0, h = 0.1, radius = 0.0, tol = 1e-6;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help")) { usage(stdout); return 0; }
        if (i + 1 >= argc) { fprintf(stderr, "amigo_bench_field_cache: %s needs a value\n", a); usage(stderr); return 2; }
        const char *v = argv[++i];
        char *end = NULL;
        double x = strtod(v, &end);
        int num = end && end != v && *end == '\0' && isfinite(x);
        if (!strcmp(a, "--body")) body = v;
        else if (!num) { fprintf(stderr, "amigo_bench_field_cache: %s: not a number: '%s'\n", a, v); return 2; }
        else if (!strcmp(a, "--face")) face = (long)x;
        else if (!strcmp(a, "--alt")) alt = x;
        else if (!strcmp(a, "--speed")) speed = x;
        else if (!strcmp(a, "--time")) T = x;
        else if (!strcmp(a, "--h")) h = x;
        else if (!strcmp(a, "--radius")) radius = x;
        else if (!strcmp(a, "--tol")) tol = x;
        else { fprintf(stderr, "amigo_bench_field_cache: unknown option '%s'\n", a); usage(stderr); return 2; }
    }
    if (!(alt > 0.05 && speed >= 0 && T > 0 && h > 0)) {
        fprintf(stderr, "amigo_bench_field_cache: need --alt > 0.05, --speed >= 0, --time > 0, --h > 0\n");
        return 2;
    }
    const amigo_body_info *bi = amigo_body_find(body);
    if (!bi) { fprintf(stderr, "amigo_bench_field_cache: unknown body '%s'\n", body); return 2; }
    amigo_shape sh;
    amigo_errbuf eb = { { 0 } };
    amigo_status st = amigo_body_load_shape(bi, NULL, &sh, &eb);
    if (st < 0) { fprintf(stderr, "amigo_bench_field_cache: %s: %s\n", amigo_status_str(st), eb.msg); return 1; }
    if (face < 0 || (size_t)face >= sh.n_faces) {
        fprintf(stderr, "amigo_bench_field_cache: --face must be in [0, %zu)\n", sh.n_faces);
        amigo_shape_free(&sh);
        return 2;
    }
    double rho = 0.0;
    amigo_polygrav *g = NULL;
    amigo_bvh *b = NULL;
    st = amigo_polygrav_density_for_gm(&sh, bi->gm_m3s2, &rho);
    if (st >= 0) st = amigo_polygrav_create(&sh, rho, &g);
    if (st >= 0) st = amigo_bvh_create(&sh, &b);
    sim s;
    if (st >= 0) st = amigo_polygrav_com(g, s.com);
    amigo_field ex = amigo_polygrav_field(g);
    amigo_field_cache_params p = amigo_field_cache_params_default();
    p.radius_m = radius;
    p.rel_accel_tol = tol;
    amigo_field_cache c;
    if (st >= 0) st = amigo_field_cache_init(&p, &ex, &c);
    if (st < 0) {
        fprintf(stderr, "amigo_bench_field_cache: %s\n", amigo_status_str(st));
        amigo_bvh_destroy(b);
        amigo_polygrav_destroy(g);
        amigo_shape_free(&sh);
        return 2;
    }
    amigo_v3_set(s.w, 0.0, 0.0, 2.0 * AMIGO_PI / bi->period_s);
    /* start above the face centroid */
    const uint32_t *F = sh.faces + 3 * face;
    const double *v0 = sh.v_PO_A_m + 3 * F[0], *v1 = sh.v_PO_A_m + 3 * F[1], *v2 = sh.v_PO_A_m + 3 * F[2];
    double e1[3], e2[3], n[3], y0[6];
    amigo_v3_sub(e1, v1, v0);
    amigo_v3_sub(e2, v2, v0);
    amigo_v3_cross(n, e1, e2);
    amigo_v3_normalize(n);
    amigo_v3_normalize(e1);
    for (int k = 0; k < 3; ++k) y0[k] = (v0[k] + v1[k] + v2[k]) / 3.0 + alt * n[k];
    for (int k = 0; k < 3; ++k) y0[3 + k] = speed * sqrt(0.5) * (n[k] + e1[k]);
    double ye[6], yc[6], yv[6], te = 0, tc = 0, err = 0;
    long nv = run(2, &s, &ex, &c, b, y0, h, T, 2000000000L, yv, NULL, &err);
    long ne = nv > 0 ? run(0, &s, &ex, &c, b, y0, h, T, nv, ye, &te, NULL) : -1;
    long nc = nv > 0 ? run(1, &s, &ex, &c, b, y0, h, T, nv, yc, &tc, NULL) : -1;
    long n_exact = c.n_exact;
    int rc = 0;
    if (ne < 1 || nc != ne) {
        fprintf(stderr, "amigo_bench_field_cache: the coast failed (steps exact %ld, cache %ld)\n", ne, nc);
        rc = 1;
    } else {
        double d[3];
        amigo_v3_sub(d, ye, yc);
        printf("body: %s (%zu faces), face %ld, alt %g m, speed %g m/s, h %g s\n", bi->name, sh.n_faces, face, alt, speed, h);
        printf("steps: %ld exact, %ld cache\n", ne, nc);
        printf("exact_s_per_step: %.4g\n", te / (double)ne);
        printf("cache_s_per_step: %.4g\n", tc / (double)nc);
        printf("speedup: %.1f\n", (te / (double)ne) / (tc / (double)nc));
        printf("cache_exact_evals: %ld (exact run: %ld)\n", n_exact, 4 * ne);
        printf("final_position_diff_m: %.3g\n", amigo_v3_norm(d));
        printf("max_rel_accel_err: %.3g\n", err);
        printf("radius_m: %.4g\n", c.radius_now_m);
    }
    amigo_bvh_destroy(b);
    amigo_polygrav_destroy(g);
    amigo_shape_free(&sh);
    return rc;
}
