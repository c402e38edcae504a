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
            "  --units km|m        unit of the file's coordinates (default km; a named body brings its own)\n"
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
    for (size_t i = 0; i < amigo_body_count(); ++i) {
        const amigo_body_info *b = amigo_body_at(i);
        fprintf(f, "  %-14s GM %.12g m^3/s^2, P %.7g h, %s\n", b->name, b->gm_m3s2, b->period_s / 3600.0, b->shape_file);
    }
}

static int bad(const char *fmt, const char *arg)
{
    fprintf(stderr, "amigo propagate: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (see --help)\n");
    return 2;
}

static int parse_double(const char *s, double *out)
{
    if (s == NULL || *s == '\0') return -1;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static int parse_state(const char *s, double y[6])
{
    char buf[512];
    if (s == NULL || strlen(s) >= sizeof buf) return -1;
    strcpy(buf, s);
    int k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (k >= 6 || parse_double(tok, &y[k]) != 0) return -1;
        ++k;
    }
    return k == 6 ? 0 : -1;
}

static amigo_status altitude_cb(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) return 0;
    fclose(f);
    return 1;
}

int main(int argc, char **argv)
{
    const char *shape = NULL, *units = NULL, *state = NULL, *method = "adams", *data_dir = NULL;
    double gm = NAN, density = NAN, period_h = NAN, t_end = NAN, dt_out = NAN, rtol = 1e-10, atol = 1e-10, h_rk4 = 1.0;
    int zero_based = -1, stop_on_impact = 0;

    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--zero-based") == 0) { zero_based = 1; continue; }
        if (strcmp(a, "--stop-on-impact") == 0) { stop_on_impact = 1; continue; }
        if (i + 1 >= argc) return bad("option %s needs a value", a);
        const char *v = argv[++i];
        double *dst = NULL;
        if (strcmp(a, "--shape") == 0) shape = v;
        else if (strcmp(a, "--units") == 0) units = v;
        else if (strcmp(a, "--state") == 0) state = v;
        else if (strcmp(a, "--method") == 0) method = v;
        else if (strcmp(a, "--data-dir") == 0) data_dir = v;
        else if (strcmp(a, "--gm") == 0) dst = &gm;
        else if (strcmp(a, "--density") == 0) dst = &density;
        else if (strcmp(a, "--period-h") == 0) dst = &period_h;
        else if (strcmp(a, "--t-end") == 0) dst = &t_end;
        else if (strcmp(a, "--dt-out") == 0) dst = &dt_out;
        else if (strcmp(a, "--rtol") == 0) dst = &rtol;
        else if (strcmp(a, "--atol") == 0) dst = &atol;
        else if (strcmp(a, "--h") == 0) dst = &h_rk4;
        else return bad("unknown option '%s'", a);
        if (dst && parse_double(v, dst) != 0) {
            fprintf(stderr, "amigo propagate: %s: '%s' is not a finite number (see --help)\n", a, v);
            return 2;
        }
    }

    if (shape == NULL) return bad("%s", "--shape is required");
    if (!isnan(gm) && !isnan(density)) return bad("%s", "give either --gm or --density, not both");
    if (!isnan(gm) && !(gm > 0.0)) return bad("%s", "--gm must be > 0");
    if (!isnan(density) && !(density > 0.0)) return bad("%s", "--density must be > 0");
    if (!isnan(period_h) && !(period_h > 0.0)) return bad("%s", "--period-h must be > 0");
    if (state == NULL) return bad("%s", "--state x,y,z,vx,vy,vz is required");
    double y0[6];
    if (parse_state(state, y0) != 0) return bad("--state '%s' must be six comma-separated finite numbers", state);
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

    amigo_shape_load_opts lo = amigo_shape_load_opts_default();
    char path[4096];
    const char *file = shape;
    if (!file_exists(shape)) {
        const amigo_body_info *b = amigo_body_find(shape);
        if (b == NULL) {
            fprintf(stderr, "amigo propagate: --shape '%s' is neither a readable file nor a known body (see --help)\n",
                    shape);
            return 2;
        }
        if (amigo_body_shape_path(b, data_dir, path, sizeof path) != AMIGO_OK) return bad("%s", "data path too long");
        file = path;
        lo.units = b->units;
        lo.zero_based = b->zero_based;
        if (isnan(gm) && isnan(density)) gm = b->gm_m3s2;
        if (isnan(period_h)) period_h = b->period_s / 3600.0;
    }
    if (units != NULL) {
        if (strcmp(units, "km") == 0) lo.units = AMIGO_SHAPE_UNITS_KM;
        else if (strcmp(units, "m") == 0) lo.units = AMIGO_SHAPE_UNITS_M;
        else return bad("--units '%s' must be km or m", units);
    }
    if (zero_based == 1) lo.zero_based = 1;
    if (isnan(gm) && isnan(density)) return bad("%s", "give --gm GM or --density RHO");
    if (isnan(period_h)) return bad("%s", "--period-h P is required");

    amigo_shape s;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_load(file, &lo, &s, &eb);
    if (st < 0) {
        fprintf(stderr, "amigo propagate: cannot load shape: %s (%s)\n", eb.msg[0] ? eb.msg : file, amigo_status_str(st));
        return 1;
    }
    if (isnan(density)) {
        st = amigo_polygrav_density_for_gm(&s, gm, &density);
        if (st < 0) {
            fprintf(stderr, "amigo propagate: density for GM %g: %s\n", gm, amigo_status_str(st));
            amigo_shape_free(&s);
            return 1;
        }
    }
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
    amigo_shape_free(&s);
    return rc;
}
