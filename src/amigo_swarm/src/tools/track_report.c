/* amigo_track_report: the tracking figures of a test scenario (issue 8 item 6). N robots on a body's
 * mesh hop between surface sites (rest, then a 600 s hop of ~40 m with an 8 m arc); the mothership
 * station-keeps over the equator in asteroid_inertial while the body turns; one tracker epoch per
 * period; the mesh occludes (BVH ray cast). Prints JSON with the summary.json "tracking" fields. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_swarm/tracker.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: amigo_track_report [--body NAME] [--robots N] [--hours H] [--period S] [--seed K]\n"
               "                          [--station-m D] [--q Q] [--rest-s S] [--no-hops] [--data-dir DIR]\n"
               "  defaults: itokawa, 4 robots, 24 h, 60 s, seed 1, 2000 m, q 1e-5 m^2/s^3, rest 3600 s\n"
               "  prints {\"tracking\":{\"rms_position_error_m\",\"visible_fraction\",\"rms_all_epochs_m\"},...}\n");
}

static int num(const char *s, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    return s && errno == 0 && e != s && *e == '\0' && isfinite(*v);
}

/* surface point nearest to 'far' (a point outside), lifted 0.5 m along the normal */
static int on_surface(const amigo_bvh *b, const double far[3], double out[3], double n[3])
{
    amigo_surface_point sp;
    if (amigo_surface_closest(b, far, &sp) != AMIGO_OK) return -1;
    amigo_v3_axpy(out, sp.p_PO_A_m, 0.5, sp.n_A);
    amigo_v3_copy(n, sp.n_A);
    return 0;
}

int main(int argc, char **argv)
{
    const char *body = "itokawa", *data_dir = NULL;
    double robots = 4, hours = 24, period = 60, seed = 1, station = 2000, q = 1e-5, rest = 3600;
    int hops = 1;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) { usage(stdout); return 0; }
        if (strcmp(a, "--no-hops") == 0) { hops = 0; continue; }
        if (v == NULL) { fprintf(stderr, "amigo_track_report: %s needs a value\n", a); return 2; }
        ++i;
        if (strcmp(a, "--body") == 0) body = v;
        else if (strcmp(a, "--data-dir") == 0) data_dir = v;
        else if (!num(v, &x)) { fprintf(stderr, "amigo_track_report: bad number '%s' for %s\n", v, a); return 2; }
        else if (strcmp(a, "--robots") == 0) robots = x;
        else if (strcmp(a, "--hours") == 0) hours = x;
        else if (strcmp(a, "--period") == 0) period = x;
        else if (strcmp(a, "--seed") == 0) seed = x;
        else if (strcmp(a, "--station-m") == 0) station = x;
        else if (strcmp(a, "--q") == 0) q = x;
        else if (strcmp(a, "--rest-s") == 0) rest = x;
        else { fprintf(stderr, "amigo_track_report: unknown option %s\n", a); usage(stderr); return 2; }
    }
    if (robots < 1 || robots > AMIGO_TRACKER_MAX_ROBOTS || !(hours > 0) || !(period > 0) || seed < 0 || !(rest > 0)) {
        fprintf(stderr, "amigo_track_report: an option is out of range\n");
        return 2;
    }
    const amigo_body_info *bi = amigo_body_find(body);
    if (bi == NULL) { fprintf(stderr, "amigo_track_report: unknown body '%s'\n", body); return 2; }
    amigo_shape sh;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_body_load_shape(bi, data_dir, &sh, &eb);
    if (st < 0) { fprintf(stderr, "amigo_track_report: %s\n", eb.msg); return 1; }
    amigo_bvh *b = NULL;
    if ((st = amigo_bvh_create(&sh, &b)) != AMIGO_OK) {
        fprintf(stderr, "amigo_track_report: bvh: %s\n", amigo_status_str(st));
        return 1;
    }
    amigo_tracker_params p = amigo_tracker_params_default();
    p.mothership.r_station_m[0] = station;
    p.mothership.spin_rate_rads = 2.0 * AMIGO_PI / bi->period_s;
    p.ekf.q_accel_m2s3 = q;
    if (amigo_tracker_params_validate(&p) != AMIGO_OK) { fprintf(stderr, "amigo_track_report: invalid parameters\n"); return 2; }
    size_t n = (size_t)robots;
    static amigo_tracker T;
    amigo_tracker_init(&p, n, (uint64_t)seed, &T);
    double from[3 * AMIGO_TRACKER_MAX_ROBOTS], to[3 * AMIGO_TRACKER_MAX_ROBOTS], nrm[3 * AMIGO_TRACKER_MAX_ROBOTS];
    double lon[AMIGO_TRACKER_MAX_ROBOTS], lat[AMIGO_TRACKER_MAX_ROBOTS];
    for (size_t i = 0; i < n; ++i) {
        lon[i] = 2.0 * AMIGO_PI * (double)i / (double)n;
        lat[i] = (i % 2 ? -0.3 : 0.3);
        double far[3] = {5000 * cos(lat[i]) * cos(lon[i]), 5000 * cos(lat[i]) * sin(lon[i]), 5000 * sin(lat[i])};
        on_surface(b, far, &from[3 * i], &nrm[3 * i]);
        amigo_v3_copy(&to[3 * i], &from[3 * i]);
    }
    const double hop_s = 600.0, cycle = rest + hop_s;
    double r[3 * AMIGO_TRACKER_MAX_ROBOTS];
    long epochs = (long)(hours * 3600.0 / period);
    unsigned long n_hops = 0;
    for (long k = 0; k <= epochs; ++k) {
        double t = period * (double)k;
        for (size_t i = 0; i < n; ++i) {
            double ph = fmod(t, cycle);
            long c = (long)floor(t / cycle);
            if (hops && ph >= rest) {
                /* a new hop starts: target ~40 m east along the surface */
                static long last_cycle[AMIGO_TRACKER_MAX_ROBOTS];
                if (k == 0 || last_cycle[i] != c + 1) {
                    last_cycle[i] = c + 1;
                    amigo_v3_copy(&from[3 * i], &to[3 * i]);
                    double rad = amigo_v3_norm(&from[3 * i]);
                    lon[i] += 40.0 / (rad > 1.0 ? rad : 1.0);
                    double far[3] = {5000 * cos(lat[i]) * cos(lon[i]), 5000 * cos(lat[i]) * sin(lon[i]), 5000 * sin(lat[i])};
                    on_surface(b, far, &to[3 * i], &nrm[3 * i]);
                    ++n_hops;
                }
                double s = (ph - rest) / hop_s;
                for (int j = 0; j < 3; ++j)
                    r[3 * i + j] = (1 - s) * from[3 * i + j] + s * to[3 * i + j] + 4.0 * 8.0 * s * (1 - s) * nrm[3 * i + j];
            } else {
                amigo_v3_copy(&r[3 * i], &to[3 * i]);
            }
        }
        if ((st = amigo_tracker_step(&p, &T, t, r, amigo_tracking_mesh_los, b, NULL)) != AMIGO_OK) {
            fprintf(stderr, "amigo_track_report: tracker: %s\n", amigo_status_str(st));
            return 1;
        }
    }
    double rms, vis;
    amigo_tracker_figures(&T, &rms, &vis);
    printf("{\"tracking\":{\"rms_position_error_m\":%.4f,\"visible_fraction\":%.4f,\"rms_all_epochs_m\":%.4f},"
           "\"inputs\":{\"body\":\"%s\",\"faces\":%zu,\"robots\":%zu,\"hours\":%g,\"period_s\":%g,\"seed\":%.0f,"
           "\"station_m\":%g,\"q_m2s3\":%g,\"hops\":%lu,\"sigma_angle_rad\":%g,\"sigma_range_m\":%g,"
           "\"fov_half_angle_rad\":%g}}\n",
           rms, vis, amigo_tracker_rms_all_epochs_m(&T), body, sh.n_faces, n, hours, period, seed, station, q,
           n_hops, p.sensor.sigma_az_rad, p.sensor.sigma_range_m, p.sensor.fov_half_angle_rad);
    amigo_bvh_destroy(b);
    amigo_shape_free(&sh);
    return 0;
}
