/* amigo hop: plan a hop route on a polyhedral asteroid (issue 5 item 5). See usage(). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/urdf_model.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/planner.h"
#include "amigo_tool.h"

#ifndef AMIGO_URDF_FILE
#define AMIGO_URDF_FILE "urdf/amigo.urdf"
#endif

#define MAX_POINTS 64
#define MAX_LEGS 256

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo hop --shape NAME|FILE [--units km|m] [--zero-based] [--gm GM --period-h P]\n"
            "                 --from x,y,z --to x,y,z [--via x,y,z]... [--tof S] [options]\n"
            "\n"
            "Plans a hop route on a polyhedral asteroid in the rotating frame asteroid_fixed (the shape\n"
            "file's coordinates, metres) and prints it as JSON on stdout. The launch is a finite burn of\n"
            "all 8 nozzles along a direction held constant in asteroid_fixed, from rest on the surface.\n"
            "Points off the surface are projected onto it (closest point); the projections are reported.\n"
            "\n"
            "  --shape NAME|FILE   a named body (itokawa, itokawa_16220, itokawa_1622, bennu, bennu_1474, eros,\n"
            "                      eros_7790: brings its GM and spin) or a shape file (needs --gm and --period-h)\n"
            "  --units km|m        unit of the file's coordinates (default km)\n"
            "  --zero-based        face indices in the file start at 0\n"
            "  --gm GM             [m^3/s^2] gravitational parameter (overrides the named body's)\n"
            "  --period-h P        [h] spin period about +z (overrides the named body's)\n"
            "  --from x,y,z        [m] start point\n"
            "  --to x,y,z          [m] goal point\n"
            "  --via x,y,z         [m] waypoint (repeatable, in order)\n"
            "  --tof S             [s] impulsive time of flight of every hop (default: least propellant)\n"
            "  --max-hop M         [m] longest single hop; longer legs are split (default 150)\n"
            "  --thrust N          [N] total burn thrust (default 2.4e-4 = 8 x 30 uN)\n"
            "  --mass KG           [kg] robot mass (default: the total mass of the --urdf robot model)\n"
            "  --urdf FILE         robot model read through urdfdom for the default mass\n"
            "                      (default " AMIGO_URDF_FILE ")\n"
            "  --isp S             [s] specific impulse (default 60, assumed)\n"
            "  --cone-deg D        [deg] launch cone half-angle about the normal (default 60)\n"
            "  --escape-frac F     [-] escape guard: inertial speed after the burn <= F sqrt(2U) (default 0.9)\n"
            "  --jacobi-guard      also refuse speeds above F x the local Jacobi escape speed (planner.h)\n"
            "  --trade N           add to each leg \"trade\": N points of the impulsive Delta-v against tof\n"
            "                      [{\"tof_s\",\"dv_mps\",\"status\"}] (status 0 = feasible; dv null = no solution)\n"
            "  --path N            add to each leg \"path_m\": N predicted positions [[x,y,z],...] from launch to\n"
            "                      landing, evenly spaced in time (burn then coast; e.g. to plot Figure 9)\n"
            "  --exact             Newton on the exact field (slow) instead of the tube model\n"
            "  --no-verify         skip the exact re-propagation check (landing from the model)\n"
            "  --data-dir DIR      data directory for named bodies (default %s)\n"
            "\n"
            "Output: {\"body\":{\"name\",\"gm_m3s2\",\"period_h\"},\"legs\":[{\"launch_m\",\"target_m\",\"burn_dir\",\n"
            "\"burn_s\",\"burn_end_position_m\",\"burn_end_velocity_mps\",\"tof_s\",\"landing_m\",\"landing_error_m\",\n"
            "\"dv_mps\",\"propellant_kg\"}],\"total_dv_mps\",\"total_propellant_kg\",\"plan_wall_s\",\"points\"}\n"
            "tof_s is the coast time from the burn end to the landing (what `amigo propagate --stop-on-impact`\n"
            "from burn_end_position_m / burn_end_velocity_mps reproduces); \"points\" lists each input point and\n"
            "its projection. Exit status: 0 ok, 1 the hop cannot be planned (unreachable, would escape, hits\n"
            "terrain, no convergence), 2 bad input.\n",
            amigo_body_data_dir());
}

static int bad(const char *msg, const char *arg)
{
    fprintf(stderr, "amigo hop: %s%s%s (see --help)\n", msg, arg ? ": " : "", arg ? arg : "");
    return 2;
}

static void pv(const char *k, const double v[3], const char *sep)
{
    printf("\"%s\":[%.9g,%.9g,%.9g]%s", k, v[0], v[1], v[2], sep);
}

static const char *why(amigo_status st)
{
    switch (st) {
    case AMIGO_ERR_ESCAPE: return "the hop would escape the body (escape guard: speed above the allowed fraction of the local escape speed)";
    case AMIGO_ERR_TERRAIN: return "the trajectory hits the terrain before the target";
    case AMIGO_ERR_UNREACHABLE: return "the target is unreachable under the constraints (launch cone, lift-off, burn time or propellant)";
    case AMIGO_ERR_CONVERGENCE: return "the shooting did not converge";
    default: return amigo_status_str(st);
    }
}

int main(int argc, char **argv)
{
    static const char prog[] = "amigo hop";
    int have_from = 0, have_to = 0, n_via = 0, n_trade = 0, n_path = 0;
    double tof = 0.0, from[3], to[3], via[MAX_POINTS][3];
    const char *urdf = AMIGO_URDF_FILE;
    int have_mass = 0;
    amigo_planner_params pp = amigo_planner_params_default();
    amigo_tool_body_opts bo = amigo_tool_body_opts_init();
    const unsigned accept = AMIGO_TOOL_OPT_SHAPE | AMIGO_TOOL_OPT_GM | AMIGO_TOOL_OPT_PERIOD;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        int used = amigo_tool_body_arg(prog, argc, argv, &i, accept, &bo);
        if (used < 0) return 2;
        if (used > 0) continue;
        if (strcmp(a, "--exact") == 0) { pp.fast = 0; continue; }
        if (strcmp(a, "--no-verify") == 0) { pp.verify = 0; continue; }
        if (strcmp(a, "--jacobi-guard") == 0) { pp.jacobi_guard = 1; continue; }
        if (i + 1 >= argc) return bad("missing value after", a);
        const char *v = argv[++i];
        double x;
        if (strcmp(a, "--urdf") == 0) { urdf = v; continue; }
        if (strcmp(a, "--from") == 0) { if (amigo_tool_parse_vec(v, 3, from)) return bad("--from needs x,y,z", v); have_from = 1; }
        else if (strcmp(a, "--to") == 0) { if (amigo_tool_parse_vec(v, 3, to)) return bad("--to needs x,y,z", v); have_to = 1; }
        else if (strcmp(a, "--via") == 0) {
            if (n_via >= MAX_POINTS - 2) return bad("too many --via points", NULL);
            if (amigo_tool_parse_vec(v, 3, via[n_via])) return bad("--via needs x,y,z", v);
            ++n_via;
        } else {
            if (amigo_tool_parse_double(v, &x)) return bad("not a finite number", v);
            if (strcmp(a, "--tof") == 0) tof = x;
            else if (strcmp(a, "--path") == 0) {
                if (!(x >= 2.0 && x <= 100000.0) || x != floor(x)) return bad("--path needs an integer in [2, 100000]", v);
                n_path = (int)x;
            } else if (strcmp(a, "--trade") == 0) {
                if (!(x >= 2.0 && x <= 1000.0) || x != floor(x)) return bad("--trade needs an integer in [2, 1000]", v);
                n_trade = (int)x;
            }
            else if (strcmp(a, "--max-hop") == 0) pp.max_hop_m = x;
            else if (strcmp(a, "--thrust") == 0) pp.thrust_N = x;
            else if (strcmp(a, "--mass") == 0) { pp.mass_kg = x; have_mass = 1; }
            else if (strcmp(a, "--isp") == 0) pp.isp_s = x;
            else if (strcmp(a, "--cone-deg") == 0) pp.cone_half_angle_rad = x * AMIGO_PI / 180.0;
            else if (strcmp(a, "--escape-frac") == 0) pp.escape_speed_frac = x;
            else return bad("unknown option", a);
        }
    }
    if (bo.shape == NULL) return bad("--shape is required", NULL);
    if (!have_from || !have_to) return bad("--from and --to are required", NULL);
    if (!(tof >= 0.0)) return bad("--tof must be > 0 (or 0: least propellant)", NULL);
    if (!have_mass) {
        /* the robot's mass from the robot model (issue 2 item 5: from the URDF, not a copied number) */
        amigo_urdf_model um;
        amigo_errbuf ub = {{0}};
        amigo_status us = amigo_urdf_model_load_file(urdf, NULL, &um, &ub);
        if (us != AMIGO_OK) {
            fprintf(stderr, "amigo hop: cannot read the robot model %s: %s (%s); give --urdf FILE or --mass KG (see --help)\n",
                    urdf, ub.msg[0] ? ub.msg : "", amigo_status_str(us));
            return 2;
        }
        pp.mass_kg = um.mass_kg;
    }

    amigo_tool_body body;
    if (amigo_tool_body_load(prog, &bo, &body) != AMIGO_TOOL_LOADED) return 2; /* bad argument or shape file */
    amigo_shape s = body.shape;
    const char *name = body.name;
    double gm = body.gm_m3s2, period_h = body.period_h;
    if (isnan(gm) || isnan(period_h)) {
        amigo_tool_body_free(&body);
        return bad("a shape file needs --gm GM and --period-h P", NULL);
    }
    pp.period_s = period_h * 3600.0;
    if (amigo_planner_params_validate(&pp) != AMIGO_OK) {
        amigo_tool_body_free(&body);
        return bad("invalid planner parameter (thrust, mass, isp, cone in (0, 90) deg, escape-frac in (0, 1], max-hop > 0)", NULL);
    }
    amigo_status st;
    double density;
    amigo_polygrav *g = NULL;
    amigo_bvh *bvh = NULL;
    amigo_planner *pl = NULL;
    int rc = 1;
    static amigo_planner_hop legs[MAX_LEGS];
    double pts[3 * MAX_POINTS], proj[3 * MAX_POINTS];
    size_t np = 0, nl = 0;
    st = amigo_polygrav_density_for_gm(&s, gm, &density);
    if (st == AMIGO_OK) st = amigo_polygrav_create(&s, density, &g);
    if (st == AMIGO_OK) st = amigo_bvh_create(&s, &bvh);
    if (st < 0) {
        fprintf(stderr, "amigo hop: gravity / surface model: %s\n", amigo_status_str(st));
        goto done;
    }
    double t0 = amigo_tool_wall_s();
    st = amigo_planner_create(&pp, g, bvh, &pl);
    if (st < 0) {
        fprintf(stderr, "amigo hop: planner: %s\n", amigo_status_str(st));
        goto done;
    }
    memcpy(pts, from, sizeof from);
    np = 1;
    for (int i = 0; i < n_via; ++i) memcpy(pts + 3 * np++, via[i], 3 * sizeof(double));
    memcpy(pts + 3 * np++, to, sizeof to);
    int failed = -1;
    st = amigo_planner_route(pl, np, pts, tof, proj, MAX_LEGS, legs, &nl, &failed);
    double wall = amigo_tool_wall_s() - t0;
    if (st < 0) {
        if (st == AMIGO_ERR_CAPACITY)
            fprintf(stderr, "amigo hop: the route needs more than %d hops (raise --max-hop)\n", MAX_LEGS);
        else if (st == AMIGO_ERR_RANGE)
            fprintf(stderr, "amigo hop: two consecutive points project onto the same surface point\n");
        else
            fprintf(stderr, "amigo hop: hop %d cannot be planned: %s (%s)\n", failed, why(st), amigo_status_str(st));
        rc = 1;
        goto done;
    }
    double tdv = 0.0, tprop = 0.0;
    printf("{\"body\":{\"name\":\"%s\",\"gm_m3s2\":%.9g,\"period_h\":%.9g},\"legs\":[", name, gm, period_h);
    for (size_t k = 0; k < nl; ++k) {
        const amigo_planner_hop *h = &legs[k];
        printf("%s{", k ? "," : "");
        pv("launch_m", h->launch_A_m, ",");
        pv("target_m", h->target_A_m, ",");
        pv("burn_dir", h->burn_dir_A, ",");
        printf("\"burn_s\":%.9g,", h->burn_s);
        printf("\"burn_end_position_m\":[%.17g,%.17g,%.17g],", h->burn_end_r_A_m[0], h->burn_end_r_A_m[1],
               h->burn_end_r_A_m[2]);
        printf("\"burn_end_velocity_mps\":[%.17g,%.17g,%.17g],", h->burn_end_v_A_mps[0], h->burn_end_v_A_mps[1],
               h->burn_end_v_A_mps[2]);
        printf("\"tof_s\":%.9g,", h->tof_s);
        pv("landing_m", h->landing_A_m, ",");
        printf("\"landing_error_m\":%.6g,\"dv_mps\":%.9g,\"propellant_kg\":%.9g", h->landing_error_m, h->dv_mps,
               h->propellant_kg);
        if (n_trade > 0) {
            amigo_planner_trade_point tp[1000];
            st = amigo_planner_dv_trade(pl, h->launch_A_m, h->target_A_m, 0.0, 0.0, (size_t)n_trade, tp);
            printf(",\"trade\":[");
            for (int j = 0; st == AMIGO_OK && j < n_trade; ++j) {
                printf("%s{\"tof_s\":%.6g,\"dv_mps\":", j ? "," : "", tp[j].tof_s);
                if (isfinite(tp[j].dv_mps)) printf("%.6g", tp[j].dv_mps); else printf("null");
                printf(",\"status\":%d}", (int)tp[j].status);
            }
            printf("]");
        }
        if (n_path > 0) {
            double *tp = malloc((size_t)n_path * sizeof(double)), *rp = malloc(3 * (size_t)n_path * sizeof(double));
            st = (tp && rp) ? amigo_planner_hop_path(pl, h, (size_t)n_path, tp, rp) : AMIGO_ERR_NOMEM;
            printf(",\"path_m\":[");
            for (int j = 0; st == AMIGO_OK && j < n_path; ++j)
                printf("%s[%.6f,%.6f,%.6f]", j ? "," : "", rp[3 * j], rp[3 * j + 1], rp[3 * j + 2]);
            printf("]");
            free(tp);
            free(rp);
        }
        printf("}");
        tdv += h->dv_mps;
        tprop += h->propellant_kg;
    }
    printf("],\"total_dv_mps\":%.9g,\"total_propellant_kg\":%.9g,\"plan_wall_s\":%.4g,\"points\":[", tdv, tprop, wall);
    for (size_t i = 0; i < np; ++i) {
        printf("%s{", i ? "," : "");
        pv("input_m", pts + 3 * i, ",");
        pv("projected_m", proj + 3 * i, "}");
    }
    printf("]}\n");
    rc = 0;
done:
    amigo_planner_destroy(pl);
    amigo_bvh_destroy(bvh);
    amigo_polygrav_destroy(g);
    amigo_tool_body_free(&body);
    return rc;
}
