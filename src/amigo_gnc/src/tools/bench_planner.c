/* amigo bench_planner: planner timing figures (issue 5 "Done when"): a single hop and a 3-waypoint
 * route on a named body (default the 49152-face Itokawa model), plus the planner set-up. Prints
 * figures; not a test. usage: amigo_bench_planner [BODY] [--exact] [--no-verify] [--reps N]
 * [--hop x0,y0,z0,x1,y1,z1] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_gnc/planner.h"
#include "amigo_tool.h"

static void leg_line(const amigo_planner_hop *h)
{
    double d[3];
    for (int i = 0; i < 3; ++i) d[i] = h->target_A_m[i] - h->launch_A_m[i];
    printf("    hop %.1f m: burn %.1f s, tof %.0f s, dv %.4f m/s (impulsive %.4f), propellant %.3g kg, landing error %.3g m,"
           " escape ratio %.2f, min clearance %.2f m, %d Newton iterations\n",
           sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), h->burn_s, h->tof_s, h->dv_mps, h->impulsive_dv_mps,
           h->propellant_kg, h->landing_error_m, h->escape_ratio, h->min_clearance_m, h->iterations);
}

int main(int argc, char **argv)
{
    const char *body = "itokawa";
    int reps = 3, have_hop = 0;
    double hop6[6];
    amigo_planner_params pp = amigo_planner_params_default();
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: amigo_bench_planner [BODY] [--exact] [--no-verify] [--reps N] [--hop x0,y0,z0,x1,y1,z1]\n");
            return 0;
        } else if (strcmp(argv[i], "--exact") == 0) pp.fast = 0;
        else if (strcmp(argv[i], "--no-verify") == 0) pp.verify = 0;
        else if (strcmp(argv[i], "--reps") == 0 && i + 1 < argc) reps = atoi(argv[++i]);
        else if (strcmp(argv[i], "--hop") == 0 && i + 1 < argc) {
            if (sscanf(argv[++i], "%lf,%lf,%lf,%lf,%lf,%lf", hop6, hop6 + 1, hop6 + 2, hop6 + 3, hop6 + 4, hop6 + 5) != 6)
                return 2;
            have_hop = 1;
        } else body = argv[i];
    }
    const amigo_body_info *b = amigo_body_find(body);
    if (b == NULL) {
        fprintf(stderr, "bench_planner: unknown body %s\n", body);
        return 2;
    }
    amigo_shape s;
    if (amigo_body_load_shape(b, NULL, &s, NULL) < 0) return 1;
    double rho;
    amigo_polygrav *g = NULL;
    amigo_bvh *bvh = NULL;
    amigo_planner *pl = NULL;
    if (amigo_polygrav_density_for_gm(&s, b->gm_m3s2, &rho) < 0 || amigo_polygrav_create(&s, rho, &g) < 0 ||
        amigo_bvh_create(&s, &bvh) < 0)
        return 1;
    pp.period_s = b->period_s;
    double t0 = amigo_tool_wall_s();
    amigo_status st = amigo_planner_create(&pp, g, bvh, &pl);
    double t_create = amigo_tool_wall_s() - t0;
    if (st < 0) {
        fprintf(stderr, "planner create: %s\n", amigo_status_str(st));
        return 1;
    }
    printf("body %s (%zu faces, kernel %s), fast %d, verify %d\n", body, s.n_faces, amigo_polygrav_kernel_name(g),
           pp.fast, pp.verify);
    printf("planner create (C_crit = %.6g m^2/s^2, %d azimuths): %.3f s\n", amigo_planner_jacobi_crit(pl),
           pp.n_crit_azimuths, t_create);
    /* single ~50 m hop on top of the body (Itokawa's neck region; Bennu mid-latitude) */
    double a[3] = {-8.0, 0.0, 200.0}, c[3] = {40.0, -5.0, 200.0};
    if (strncmp(body, "bennu", 5) == 0) {
        a[0] = 150.0; a[1] = 0.0; a[2] = 200.0;
        c[0] = 110.0; c[1] = 30.0; c[2] = 230.0;
    }
    if (have_hop) {
        memcpy(a, hop6, sizeof a);
        memcpy(c, hop6 + 3, sizeof c);
    }
    double best = INFINITY, sum = 0.0, c0 = amigo_tool_process_cpu_s();
    amigo_planner_hop h;
    for (int r = 0; r < reps; ++r) {
        t0 = amigo_tool_wall_s();
        st = amigo_planner_hop_plan(pl, a, c, 0.0, &h);
        double dt = amigo_tool_wall_s() - t0;
        if (st < 0) {
            fprintf(stderr, "single hop: %s\n", amigo_status_str(st));
            return 1;
        }
        best = fmin(best, dt);
        sum += dt;
    }
    printf("single hop (least-propellant tof), %d runs: wall best %.3f s, mean %.3f s; CPU mean %.3f s\n", reps, best,
           sum / reps, (amigo_tool_process_cpu_s() - c0) / reps);
    leg_line(&h);
    /* 3-waypoint route (Figure 9 has two; here three), legs <= 150 m */
    double pts[15] = {-60.0, 0.0, 200.0, -20.0, -10.0, 200.0, 20.0, 0.0, 200.0, 60.0, 5.0, 200.0, 100.0, 0.0, 200.0};
    if (strncmp(body, "bennu", 5) == 0) {
        double q[15] = {150.0, 0.0, 200.0, 120.0, 40.0, 220.0, 80.0, 70.0, 230.0, 40.0, 100.0, 230.0, 0.0, 120.0, 230.0};
        memcpy(pts, q, sizeof q);
    }
    amigo_planner_hop legs[32];
    size_t nl = 0;
    int failed = -1;
    best = INFINITY;
    sum = 0.0;
    c0 = amigo_tool_process_cpu_s();
    for (int r = 0; r < reps; ++r) {
        t0 = amigo_tool_wall_s();
        st = amigo_planner_route(pl, 5, pts, 0.0, NULL, 32, legs, &nl, &failed);
        double dt = amigo_tool_wall_s() - t0;
        if (st < 0) {
            fprintf(stderr, "route: leg %d: %s\n", failed, amigo_status_str(st));
            return 1;
        }
        best = fmin(best, dt);
        sum += dt;
    }
    printf("3-waypoint route (%zu hops), %d runs: wall best %.3f s, mean %.3f s; CPU mean %.3f s\n", nl, reps, best,
           sum / reps, (amigo_tool_process_cpu_s() - c0) / reps);
    for (size_t k = 0; k < nl; ++k) leg_line(&legs[k]);
    amigo_planner_destroy(pl);
    amigo_bvh_destroy(bvh);
    amigo_polygrav_destroy(g);
    amigo_shape_free(&s);
    return 0;
}
