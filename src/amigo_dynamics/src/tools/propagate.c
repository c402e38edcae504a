/* amigo_propagate (`./amigo propagate`): ballistic propagation of a point mass in the rotating
 * asteroid-fixed frame (paper eq 1) under the exact constant-density polyhedron; CSV out.
 * See usage() for the interface (issue 4 item 5). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_tool.h"


static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo propagate --shape NAME|FILE [--units km|m] [--zero-based] (--gm GM | --density RHO)\n"
            "                       --period-h P --state x,y,z,vx,vy,vz --t-end S --dt-out S\n"
            "                       [--rtol R --atol A] [--method adams|bdf|rk4 [--h S]] [--stop-on-impact]\n"
            "                       [--data-dir DIR]\n"
            "\n"
            "Propagates a point mass ballistically in the asteroid-fixed frame (the shape file's coordinates,\n"
            "spin about +z through the centre of mass of the constant-density mesh) under the exact\n"
            "polyhedral gravity (Werner & Scheeres), with Coriolis and centrifugal terms (paper eq 1).\n"
            "Writes CSV to stdout: t,x,y,z,vx,vy,vz,jacobi (SI: s, m, m/s, m^2/s^2; %%.17g), one row every\n"
            "dt-out from t = 0 and a last row at t-end. jacobi = 1/2|v|^2 - 1/2|w x (r - r_com)|^2 - U.\n"
            "\n"
            "  --shape NAME|FILE   a shape file (OBJ, PDS v/f .tab, or \"nv nf\" format), or a named body%s\n"
            "  --units km|m        unit of the file's coordinates (default km; shape files only: a named body brings its own)\n"
            "  --zero-based        face indices in the file start at 0 (default 1)\n"
            "  --gm GM             [m^3/s^2] gravitational parameter (sets the density GM / (G V)), or\n"
            "  --density RHO       [kg/m^3] bulk density; a named body brings its GM unless one is given\n"
            "  --period-h P        [h] spin period (a named body brings its own unless given)\n"
            "  --state ...         [m, m/s] initial position and velocity relative to the asteroid frame\n"
            "  --t-end S           [s] end time (> 0)\n"
            "  --dt-out S          [s] output interval (> 0)\n"
            "  --rtol R --atol A   CVODE tolerances (default 1e-10 and 1e-10; atol in m and m/s)\n"
            "  --method M          adams (CVODE Adams, default), bdf (CVODE BDF), rk4 (fixed step --h, default 1 s)\n"
            "  --stop-on-impact    stop at the first downward crossing of the surface (signed distance to\n"
            "                      the mesh = 0, located by root finding); it is then the last row\n"
            "  --data-dir DIR      data directory for named bodies (default %s)\n"
            "Exit status: 0 ok, 2 bad arguments, 1 failure while loading or propagating.\n",
            " (list below)", amigo_body_data_dir());
    fprintf(f, "\nNamed bodies (GM, spin period):\n");
    amigo_tool_list_bodies(f);
}

static int bad(const char *fmt, const char *arg)
{
    fprintf(stderr, "amigo propagate: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (see --help)\n");
    return 2;
}

static amigo_status altitude_cb(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

int main(int argc, char **argv)
{
    static const char prog[] = "amigo propagate";
    const char *state = NULL, *method = "adams";
    double t_end = NAN, dt_out = NAN, rtol = 1e-10, atol = 1e-10, h_rk4 = 1.0;
    int stop_on_impact = 0;
    amigo_tool_body_opts bo = amigo_tool_body_opts_init();
    const unsigned accept = AMIGO_TOOL_OPT_SHAPE | AMIGO_TOOL_OPT_GM | AMIGO_TOOL_OPT_DENSITY | AMIGO_TOOL_OPT_PERIOD;

    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        int used = amigo_tool_body_arg(prog, argc, argv, &i, accept, &bo);
        if (used < 0) return 2;
        if (used > 0) continue;
        if (strcmp(a, "--stop-on-impact") == 0) { stop_on_impact = 1; continue; }
        if (i + 1 >= argc) return bad("option %s needs a value", a);
        const char *v = argv[++i];
        double *dst = NULL;
        if (strcmp(a, "--state") == 0) state = v;
        else if (strcmp(a, "--method") == 0) method = v;
        else if (strcmp(a, "--t-end") == 0) dst = &t_end;
        else if (strcmp(a, "--dt-out") == 0) dst = &dt_out;
        else if (strcmp(a, "--rtol") == 0) dst = &rtol;
        else if (strcmp(a, "--atol") == 0) dst = &atol;
        else if (strcmp(a, "--h") == 0) dst = &h_rk4;
        else return bad("unknown option '%s'", a);
        if (dst && amigo_tool_parse_double(v, dst) != 0) {
            fprintf(stderr, "amigo propagate: %s: '%s' is not a finite number (see --help)\n", a, v);
            return 2;
        }
    }

    if (bo.shape == NULL) return bad("%s", "--shape is required");
    if (state == NULL) return bad("%s", "--state x,y,z,vx,vy,vz is required");
    double y0[6];
    if (amigo_tool_parse_vec(state, 6, y0) != 0) return bad("--state '%s' must be six comma-separated finite numbers", state);
    if (isnan(t_end) || !(t_end > 0.0)) return bad("%s", "--t-end S is required and must be > 0");
    if (isnan(dt_out) || !(dt_out > 0.0)) return bad("%s", "--dt-out S is required and must be > 0");
    if (t_end / dt_out > 1e8) return bad("%s", "--t-end / --dt-out exceeds 1e8 rows");
    if (!(rtol > 0.0 && rtol < 1.0)) return bad("%s", "--rtol must be in (0, 1)");
    if (!(atol >= 0.0)) return bad("%s", "--atol must be >= 0");
    amigo_ode_method m;
    if (strcmp(method, "adams") == 0) m = AMIGO_ODE_CVODE_ADAMS;
    else if (strcmp(method, "bdf") == 0) m = AMIGO_ODE_CVODE_BDF;
    else if (strcmp(method, "rk4") == 0) m = AMIGO_ODE_RK4;
    else return bad("--method '%s' must be adams, bdf or rk4", method);
    if (!(h_rk4 > 0.0)) return bad("%s", "--h must be > 0");

    amigo_tool_body body;
    amigo_tool_load_result lr = amigo_tool_body_load(prog, &bo, &body);
    if (lr != AMIGO_TOOL_LOADED) return lr == AMIGO_TOOL_BAD_ARGS ? 2 : 1;
    amigo_shape s = body.shape;
    double density, period_h = body.period_h;
    if (isnan(period_h)) {
        amigo_tool_body_free(&body);
        return bad("%s", "--period-h P is required");
    }
    if (amigo_tool_body_density(prog, &bo, &body, &density) != 0) {
        int rc0 = isnan(body.gm_m3s2) ? 2 : 1;
        amigo_tool_body_free(&body);
        return rc0;
    }
    amigo_status st;
    amigo_shape_massprops mp;
    amigo_polygrav *g = NULL;
    amigo_bvh *bvh = NULL;
    int rc = 1;
    st = amigo_shape_massprops_compute(&s, density, &mp);
    if (st < 0) {
        fprintf(stderr, "amigo propagate: mass properties: %s\n", amigo_status_str(st));
        goto done;
    }
    st = amigo_polygrav_create(&s, density, &g);
    if (st < 0) {
        fprintf(stderr, "amigo propagate: gravity model: %s\n", amigo_status_str(st));
        goto done;
    }
    if (stop_on_impact) {
        st = amigo_bvh_create(&s, &bvh);
        if (st < 0) {
            fprintf(stderr, "amigo propagate: surface tree: %s\n", amigo_status_str(st));
            goto done;
        }
        double h0;
        if (amigo_surface_signed_distance(bvh, y0, &h0) == AMIGO_OK && h0 < 0.0) {
            fprintf(stderr, "amigo propagate: the initial position is inside the body (%.6g m below the surface)\n", -h0);
            rc = 2;
            goto done;
        }
    }

    amigo_orbit_params op = amigo_orbit_params_default();
    op.field = amigo_polygrav_field(g);
    amigo_v3_copy(op.r_CO_A_m, mp.com_PO_A_m);
    if (amigo_orbit_spin_from_period(period_h * 3600.0, op.omega_AN_A_radps) != AMIGO_OK) goto done;
    amigo_orbit_prop_opts oo = amigo_orbit_prop_opts_default();
    oo.method = m;
    oo.rtol = rtol;
    oo.atol = atol;
    oo.h_s = m == AMIGO_ODE_RK4 ? h_rk4 : 0.0;
    if (stop_on_impact) {
        oo.altitude = altitude_cb;
        oo.altitude_ctx = bvh;
    }
    amigo_orbit_prop *pr = NULL;
    st = amigo_orbit_prop_create(&op, &oo, &pr);
    if (st < 0) {
        fprintf(stderr, "amigo propagate: propagator: %s\n", amigo_status_str(st));
        goto done;
    }
    st = amigo_orbit_prop_reset(pr, 0.0, y0, y0 + 3);
    double C;
    if (st == AMIGO_OK) st = amigo_orbit_jacobi(&op, y0, y0 + 3, &C);
    if (st < 0) {
        fprintf(stderr, "amigo propagate: initial state: %s\n", amigo_status_str(st));
        amigo_orbit_prop_destroy(pr);
        goto done;
    }
    printf("t,x,y,z,vx,vy,vz,jacobi\n");
    printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", 0.0, y0[0], y0[1], y0[2], y0[3], y0[4], y0[5], C);
    for (long k = 1;; ++k) {
        double tk = fmin(k * dt_out, t_end), t, r[3], v[3];
        st = amigo_orbit_prop_advance(pr, tk, &t, r, v, NULL);
        if (st < 0) {
            fprintf(stderr, "amigo propagate: integration failed before t = %.17g s: %s\n", tk, amigo_status_str(st));
            break;
        }
        if (amigo_orbit_jacobi(&op, r, v, &C) != AMIGO_OK) C = NAN;
        printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, r[0], r[1], r[2], v[0], v[1], v[2], C);
        if (st == AMIGO_INFO_EVENT) {
            rc = 0;
            break;
        }
        if (tk >= t_end) {
            rc = 0;
            break;
        }
    }
    amigo_orbit_prop_destroy(pr);
    if (fflush(stdout) != 0) {
        fprintf(stderr, "amigo propagate: cannot write the output\n");
        rc = 1;
    }
done:
    amigo_bvh_destroy(bvh);
    amigo_polygrav_destroy(g);
    amigo_tool_body_free(&body);
    return rc;
}
