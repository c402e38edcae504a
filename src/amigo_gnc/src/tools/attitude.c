/* amigo_attitude (`./amigo attitude`): free-flight ASMC attitude simulation through the actuator model
 * (attsim.h). Writes CSV t,q1,q2,q3,q4,wx,wy,wz,ux,uy,uz,wheel_rpm,propellant_kg on stdout, then a last
 * line "settle_s: X  propellant_kg: Y" (issue 6 item 5). Run with --help. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/urdf_model.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/asmc_yaml.h"
#include "amigo_gnc/attsim.h"

#ifndef AMIGO_URDF_FILE
#define AMIGO_URDF_FILE "urdf/amigo.urdf"
#endif

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo_attitude --q0 q1,q2,q3,q4 --w0 wx,wy,wz --t-end S [options]\n"
            "  Simulates the robot's free-flight attitude under the ASMC (paper eqs 8-15) through the\n"
            "  thruster-chip and reaction-wheel model; target = identity (the landing site's surface frame).\n"
            "  q0 is scalar-last [x y z w] and is normalised (a warning when its norm is not 1); w0 in rad/s.\n"
            "options:\n"
            "  --urdf FILE         robot model: inertia about the CoM, wheel inertia and nozzle moment arms\n"
            "                      are read from it through urdfdom (default " AMIGO_URDF_FILE ")\n"
            "  --inertia Jxx,Jyy,Jzz[,Jxy,Jxz,Jyz]  plant inertia [kg m^2] (overrides the URDF's)\n"
            "  --thrust N          thrust per nozzle [N] (default 30e-6, the paper's text)\n"
            "  --arms RIN,ROUT     nozzle moment arms [m] (overrides the URDF's)\n"
            "  --gains FILE        ASMC gains YAML (flat keys as in config/asmc.yaml; its u_levels_xy and dt_s are\n"
            "                      replaced by the levels of --thrust/--arms and by --dt)\n"
            "  --dt S              control / valve period [s] (default 0.5)\n"
            "  --h S               RK4 step [s] (default 0.25)\n"
            "  --stuck I           nozzle I (0..7) stuck closed (fault injection)\n"
            "  --every N           write every N-th control step (default 1)\n"
            "  --help              this text\n"
            "output: CSV on stdout; last line 'settle_s: X  propellant_kg: Y' (X = nan when not settled:\n"
            "  settled means |q_v| <= 0.01 and |w| <= 2e-4 rad/s from then on). Summary on stderr.\n");
}

static int parse_list(const char *s, double *v, int nmin, int nmax, int *nout)
{
    int n = 0;
    const char *c = s;
    while (*c) {
        if (n >= nmax) return -1;
        char *end;
        errno = 0;
        double x = strtod(c, &end);
        if (end == c || errno != 0 || !isfinite(x)) return -1;
        v[n++] = x;
        while (*end == ' ') ++end;
        if (*end == ',') { c = end + 1; continue; }
        if (*end == '\0') break;
        return -1;
    }
    if (n < nmin) return -1;
    if (nout) *nout = n;
    return 0;
}

static int parse_num(const char *s, double *x)
{
    int n;
    return parse_list(s, x, 1, 1, &n);
}

typedef struct out_ctx {
    long every, k;
    amigo_attsim_sample last;
} out_ctx;

static void row(const amigo_attsim_sample *s)
{
    printf("%.6f,%.9f,%.9f,%.9f,%.9f,%.9e,%.9e,%.9e,%.6e,%.6e,%.6e,%.6f,%.9e\n", s->t_s, s->q_RB[0], s->q_RB[1],
           s->q_RB[2], s->q_RB[3], s->omega_BR_B[0], s->omega_BR_B[1], s->omega_BR_B[2], s->u_B_nm[0], s->u_B_nm[1],
           s->u_B_nm[2], s->wheel_speed_radps * 60.0 / (2.0 * AMIGO_PI), s->propellant_used_kg);
}

static int on_sample(const amigo_attsim_sample *s, void *user)
{
    out_ctx *o = (out_ctx *)user;
    if (o->k++ % o->every == 0) row(s);
    o->last = *s;
    return 0;
}

int main(int argc, char **argv)
{
    amigo_attsim_params p = amigo_attsim_params_default();
    double q0[4], w0[3], t_end = NAN;
    int have_q = 0, have_w = 0;
    long every = 1;
    const char *gains = NULL, *urdf = AMIGO_URDF_FILE;
    int have_inertia = 0, have_arms = 0;
    double thrust = p.act.thrust_n, arms[2] = {p.act.r_inner_m, p.act.r_outer_m}, dt = p.asmc.dt_s, h = p.h_s;
    int stuck = -1;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) { usage(stdout); return 0; }
        static const char *const known[] = {"--q0", "--w0", "--t-end", "--inertia", "--thrust", "--arms",
                                            "--gains", "--dt", "--h", "--stuck", "--every", "--urdf"};
        int is_known = 0;
        for (size_t k = 0; k < sizeof known / sizeof known[0]; ++k) is_known |= strcmp(a, known[k]) == 0;
        if (!is_known) { fprintf(stderr, "amigo_attitude: unknown option '%s'; see --help\n", a); return 2; }
        if (i + 1 >= argc) { fprintf(stderr, "amigo_attitude: '%s' needs a value; see --help\n", a); return 2; }
        const char *v = argv[++i];
        int n;
        if (strcmp(a, "--q0") == 0) {
            if (parse_list(v, q0, 4, 4, &n)) { fprintf(stderr, "amigo_attitude: --q0 needs 4 numbers q1,q2,q3,q4\n"); return 2; }
            have_q = 1;
        } else if (strcmp(a, "--w0") == 0) {
            if (parse_list(v, w0, 3, 3, &n)) { fprintf(stderr, "amigo_attitude: --w0 needs 3 numbers wx,wy,wz [rad/s]\n"); return 2; }
            have_w = 1;
        } else if (strcmp(a, "--t-end") == 0) {
            if (parse_num(v, &t_end) || !(t_end > 0.0)) { fprintf(stderr, "amigo_attitude: --t-end needs a positive number of seconds\n"); return 2; }
        } else if (strcmp(a, "--inertia") == 0) {
            double J[6];
            if (parse_list(v, J, 3, 6, &n) || (n != 3 && n != 6)) {
                fprintf(stderr, "amigo_attitude: --inertia needs Jxx,Jyy,Jzz or Jxx,Jyy,Jzz,Jxy,Jxz,Jyz [kg m^2]\n");
                return 2;
            }
            double Jxy = n == 6 ? J[3] : 0.0, Jxz = n == 6 ? J[4] : 0.0, Jyz = n == 6 ? J[5] : 0.0;
            double M[9] = {J[0], Jxy, Jxz, Jxy, J[1], Jyz, Jxz, Jyz, J[2]};
            memcpy(p.body.J_B_kgm2, M, sizeof M);
            have_inertia = 1;
        } else if (strcmp(a, "--thrust") == 0) {
            if (parse_num(v, &thrust) || !(thrust > 0.0)) { fprintf(stderr, "amigo_attitude: --thrust needs a positive force [N]\n"); return 2; }
        } else if (strcmp(a, "--arms") == 0) {
            if (parse_list(v, arms, 2, 2, &n)) { fprintf(stderr, "amigo_attitude: --arms needs RIN,ROUT [m]\n"); return 2; }
            have_arms = 1;
        } else if (strcmp(a, "--urdf") == 0) {
            urdf = v;
        } else if (strcmp(a, "--gains") == 0) {
            gains = v;
        } else if (strcmp(a, "--dt") == 0) {
            if (parse_num(v, &dt) || !(dt > 0.0)) { fprintf(stderr, "amigo_attitude: --dt needs a positive period [s]\n"); return 2; }
        } else if (strcmp(a, "--h") == 0) {
            if (parse_num(v, &h) || !(h > 0.0)) { fprintf(stderr, "amigo_attitude: --h needs a positive step [s]\n"); return 2; }
        } else if (strcmp(a, "--stuck") == 0) {
            double x;
            if (parse_num(v, &x) || x < 0 || x > 7 || x != floor(x)) { fprintf(stderr, "amigo_attitude: --stuck needs a nozzle index 0..7\n"); return 2; }
            stuck = (int)x;
        } else if (strcmp(a, "--every") == 0) {
            double x;
            if (parse_num(v, &x) || x < 1 || x != floor(x)) { fprintf(stderr, "amigo_attitude: --every needs a positive integer\n"); return 2; }
            every = (long)x;
        } else {
            fprintf(stderr, "amigo_attitude: unknown option '%s'; see --help\n", a);
            return 2;
        }
    }
    if (!have_q || !have_w || !isfinite(t_end)) {
        fprintf(stderr, "amigo_attitude: --q0, --w0 and --t-end are required; see --help\n");
        return 2;
    }
    double nq = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    if (!(nq >= 0.5 && nq <= 2.0)) { fprintf(stderr, "amigo_attitude: --q0 norm %.6g is not near 1\n", nq); return 2; }
    if (fabs(nq - 1.0) > 1e-9) fprintf(stderr, "amigo_attitude: warning: q0 norm is %.6f, normalised\n", nq);
    if (gains) {
        /* libyaml reader shared with the rest of the project (asmc_yaml.h); u_levels_xy and dt_s below follow the
           actuator model and --dt (a gains file's values of these are replaced, as before) */
        amigo_errbuf eb = {{0}};
        amigo_status gs = amigo_asmc_params_load_yaml(gains, &p.asmc, &eb);
        if (gs != AMIGO_OK) {
            fprintf(stderr, "amigo_attitude: gains file: %s (%s)\n", eb.msg, amigo_status_str(gs));
            return 2;
        }
    }
    if (!have_inertia || !have_arms) {
        /* mass properties and nozzle geometry from the robot model (issue 2: from the URDF, not copied numbers) */
        amigo_urdf_model m;
        amigo_errbuf eb = {{0}};
        amigo_status us = amigo_urdf_model_load_file(urdf, NULL, &m, &eb);
        if (us != AMIGO_OK) {
            fprintf(stderr, "amigo_attitude: cannot read the robot model %s: %s (%s); give --urdf, or --inertia and --arms\n",
                    urdf, eb.msg[0] ? eb.msg : "", amigo_status_str(us));
            return 2;
        }
        if (!have_inertia) {
            memcpy(p.body.J_B_kgm2, m.J_C_B_kgm2, sizeof p.body.J_B_kgm2);
            p.body.J_wheel_kgm2 = m.J_wheel_kgm2;
            amigo_v3_copy(p.body.wheel_axis_B, m.wheel_axis_B);
        }
        if (!have_arms) {
            /* moment arm about body x of the +x inner (0) and outer (1) nozzles (NozzleState.msg order),
               relative to the centre of mass: thrust along +z at y gives torque y F about x */
            arms[0] = fabs(m.r_nozzle_B_m[0][1] - m.r_CM_B_m[1]);
            arms[1] = fabs(m.r_nozzle_B_m[1][1] - m.r_CM_B_m[1]);
        }
    }
    p.t_end_s = t_end;
    p.act.thrust_n = thrust;
    p.act.r_inner_m = arms[0];
    p.act.r_outer_m = arms[1];
    p.asmc.dt_s = dt;
    p.act.valve_period_s = dt;
    if (h > dt) h = dt;
    p.h_s = h;
    if (stuck >= 0) p.stuck_closed_mask = 1u << stuck;
    if (amigo_actuators_torque_levels(&p.act, p.asmc.u_levels_xy) != AMIGO_OK) {
        fprintf(stderr, "amigo_attitude: invalid actuator parameters (thrust > 0, 0 < RIN < ROUT <= 0.05 m)\n");
        return 2;
    }
    amigo_status st = amigo_attsim_params_validate(&p);
    if (st != AMIGO_OK) {
        fprintf(stderr, "amigo_attitude: invalid parameters (%s): check the inertia (symmetric positive definite), "
                        "gains (k1, tau, sigma, p > 0, beta > 1, k*_max >= k*_0) and steps\n",
                amigo_status_str(st));
        return 2;
    }
    out_ctx oc;
    memset(&oc, 0, sizeof oc);
    oc.every = every;
    printf("t,q1,q2,q3,q4,wx,wy,wz,ux,uy,uz,wheel_rpm,propellant_kg\n");
    amigo_attsim_result r;
    st = amigo_attsim_run(&p, q0, w0, NULL, NULL, on_sample, &oc, &r);
    if (st < 0) { fprintf(stderr, "amigo_attitude: simulation failed: %s\n", amigo_status_str(st)); return 1; }
    amigo_attsim_sample fin = oc.last;
    fin.t_s = r.t_end_s;
    memcpy(fin.q_RB, r.q_RB, sizeof fin.q_RB);
    memcpy(fin.omega_BR_B, r.omega_BR_B, sizeof fin.omega_BR_B);
    fin.wheel_speed_radps = r.wheel_speed_radps;
    fin.propellant_used_kg = r.propellant_kg;
    row(&fin);
    double ub[3] = {p.asmc.u_levels_xy[2], p.asmc.u_levels_xy[2], p.act.wheel_max_torque_nm}, tax[3], tb;
    amigo_attsim_bangbang_bound(p.body.J_B_kgm2, ub, q0, w0, p.q_RT, tax, &tb);
    if (r.settled) printf("settle_s: %.3f  propellant_kg: %.6e\n", r.settle_s, r.propellant_kg);
    else printf("settle_s: nan  propellant_kg: %.6e\n", r.propellant_kg);
    fprintf(stderr,
            "amigo_attitude: %s; settle %.1f s, bang-bang bound %.1f s (axes %.1f %.1f %.1f), overshoot %.4f rad, "
            "propellant %.3e kg, max wheel %.1f rpm, thrust %.3g N per nozzle\n",
            r.settled ? "settled" : "NOT settled by t_end", r.settle_s, tb, tax[0], tax[1], tax[2], r.overshoot_rad,
            r.propellant_kg, r.max_wheel_speed_radps * 60.0 / (2.0 * AMIGO_PI), thrust);
    return 0;
}
