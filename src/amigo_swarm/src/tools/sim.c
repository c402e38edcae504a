/* amigo_sim (`./amigo sim SCENARIO.yaml [--runs N] [--out DIR]`): the batch mission runner. One process,
 * all robots in lockstep through the C cores (mission.h), deterministic (same scenario and seed, same
 * bytes in the CSV and event files). With --runs N > 1: a Monte Carlo campaign over the scenario's
 * dispersions (run k uses seed + k) with a progress bar on stderr and statistics. Run with --help. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/urdf_model.h"
#include "amigo_gnc/sequencer.h"
#include "amigo_swarm/mission.h"
#include "amigo_swarm/scenario.h"

#ifndef AMIGO_URDF_FILE
#define AMIGO_URDF_FILE "urdf/amigo.urdf"
#endif

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo_sim SCENARIO.yaml [--runs N] [--out DIR] [options]\n"
            "  Runs the scenario through the C cores in one process (lockstep, deterministic).\n"
            "  --runs N       Monte Carlo: N runs over the scenario's dispersions (default 1 = nominal, no dispersion)\n"
            "  --out DIR      output directory (default out/<scenario>-sim); created if missing\n"
            "  --data-dir D   shape-model directory (default: the build's AMIGO_DATA_DIR)\n"
            "  --urdf FILE    robot model: mass, inertia about the CoM, wheel, nozzle frames and contact\n"
            "                 geometry are read from it through urdfdom (default " AMIGO_URDF_FILE ")\n"
            "  --t-max S      override params.t_max_s [s]\n"
            "  --progress S   progress-line period in wall seconds (default 0.5; 0 = none)\n"
            "  --check        load and validate the scenario (and the geometry), run nothing\n"
            "  --help         this text\n"
            "outputs (DIR): summary.json (issue 7 keys), <robot>.csv time histories (single run, and run 0\n"
            "  of a campaign), events.log, routes.json (starts and sites for the report); with --runs N > 1\n"
            "  also montecarlo.json (success rate, landing error mean / 95 %%, propellant) and runs.csv.\n"
            "exit status: 0 ok, 2 bad usage or scenario, 3 run failure.\n");
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int mkdir_p(const char *path)
{
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; ++p) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(tmp, 0755) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    }
    if (mkdir(tmp, 0755) != 0 && errno != EEXIST) return -1;
    return 0;
}

typedef struct io {
    FILE *csv[AMIGO_SCENARIO_MAX_ROBOTS];
    FILE *events;
    const amigo_scenario *sc;
} io;

static void on_event(void *user, double t, size_t robot, const char *text)
{
    io *o = (io *)user;
    if (o->events) fprintf(o->events, "%.1f %s %s\n", t, o->sc->robots[robot].name, text);
}

static void on_sample(void *user, size_t robot, const amigo_mission_sample *s)
{
    io *o = (io *)user;
    FILE *f = o->csv[robot];
    if (!f) return;
    fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,%d,%d\n",
            s->t_s, s->r_BO_A_m[0], s->r_BO_A_m[1], s->r_BO_A_m[2], s->v_BO_A_mps[0], s->v_BO_A_mps[1], s->v_BO_A_mps[2],
            s->q_AB[0], s->q_AB[1], s->q_AB[2], s->q_AB[3], s->omega_BA_B_radps[0], s->omega_BA_B_radps[1],
            s->omega_BA_B_radps[2], s->u_B_nm[0], s->u_B_nm[1], s->u_B_nm[2], s->wheel_speed_radps, s->propellant_used_kg,
            s->att_error_rad, s->q_TB[0], s->q_TB[1], s->q_TB[2], s->q_TB[3], s->altitude_m, amigo_seq_state_name((amigo_seq_state_id)s->mode), s->hop, s->in_contact);
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        if (*s == '"' || *s == '\\') fputc('\\', f);
        if ((unsigned char)*s < 0x20) { fprintf(f, "\\u%04x", (unsigned)*s); continue; }
        fputc(*s, f);
    }
    fputc('"', f);
}

static int write_summary(const char *path, const amigo_scenario *sc, const amigo_mission *m, double wall)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    double t = amigo_mission_time(m);
    fprintf(f, "{\"scenario\": ");
    json_str(f, sc->name);
    fprintf(f, ", \"sim_time_s\": %.3f, \"wall_time_s\": %.3f, \"realtime_factor\": %.1f, \"robots\": [", t, wall,
            wall > 0 ? t / wall : 0.0);
    for (size_t i = 0; i < amigo_mission_n_robots(m); ++i) {
        amigo_mission_robot_stats s;
        amigo_mission_robot_stats_get(m, i, &s);
        fprintf(f, "%s\n  {\"name\": ", i ? "," : "");
        json_str(f, s.name);
        fprintf(f, ", \"sites_planned\": %zu, \"sites_reached\": %zu, \"hops\": %zu, \"landing_errors_m\": [",
                s.sites_planned, s.sites_reached, s.hops);
        for (size_t k = 0; k < s.n_landing; ++k) fprintf(f, "%s%.3f", k ? ", " : "", s.landing_errors_m[k]);
        fprintf(f, "], \"propellant_kg\": %.7f, \"uprighting_events\": %zu}", s.propellant_kg, s.uprighting_events);
    }
    fprintf(f, "\n]");
    double rms, vis, mb;
    unsigned long lost;
    if (amigo_mission_tracking_figures(m, &rms, &vis) >= 0) {
        fprintf(f, ",\n\"tracking\": {\"rms_position_error_m\": ");
        if (isfinite(rms)) fprintf(f, "%.4f", rms); else fprintf(f, "null");
        fprintf(f, ", \"visible_fraction\": ");
        if (isfinite(vis)) fprintf(f, "%.4f", vis); else fprintf(f, "null");
        fprintf(f, "}");
    }
    if (amigo_mission_link_figures(m, &mb, &lost) >= 0)
        fprintf(f, ",\n\"link\": {\"max_bytes_per_s_per_robot\": %.1f, \"lost_commands\": %lu}", mb, lost);
    fprintf(f, "}\n");
    return fclose(f);
}

static int write_routes(const char *path, const amigo_scenario *sc, const amigo_mission *m)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "{\"scenario\": ");
    json_str(f, sc->name);
    fprintf(f, ", \"body\": ");
    json_str(f, sc->body.name);
    fprintf(f, ", \"shape\": ");
    json_str(f, sc->body.shape_path);
    fprintf(f, ", \"units\": \"%s\", \"zero_based\": %d, \"thrust_n\": %g, \"isp_s\": %g, \"site_tolerance_m\": %g, "
               "\"dt_s\": %g, \"seed\": %llu, \"robots\": [", sc->body.units == AMIGO_SHAPE_UNITS_KM ? "km" : "m",
            sc->body.zero_based, sc->params.thrust_n, sc->params.isp_s, sc->params.site_tolerance_m, sc->params.dt_s,
            (unsigned long long)sc->seed);
    for (size_t i = 0; i < sc->n_robots; ++i) {
        static double sites[AMIGO_SCENARIO_MAX_SITES + AMIGO_SCENARIO_MAX_POOL][3];
        size_t n = 0;
        amigo_mission_robot_route(m, i, &n, sites);
        fprintf(f, "%s\n  {\"name\": ", i ? "," : "");
        json_str(f, sc->robots[i].name);
        fprintf(f, ", \"start_m\": [%.3f, %.3f, %.3f], \"sites_m\": [", sc->robots[i].start_A_m[0], sc->robots[i].start_A_m[1],
                sc->robots[i].start_A_m[2]);
        for (size_t k = 0; k < n; ++k) fprintf(f, "%s[%.3f, %.3f, %.3f]", k ? ", " : "", sites[k][0], sites[k][1], sites[k][2]);
        fprintf(f, "]}");
    }
    fprintf(f, "\n]}\n");
    return fclose(f);
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double pct(double *v, size_t n, double p)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, cmp_d);
    double idx = p * (double)(n - 1);
    size_t lo = (size_t)floor(idx), hi = (size_t)ceil(idx);
    return v[lo] + (idx - (double)lo) * (v[hi] - v[lo]);
}

static void progress(const amigo_mission *m, double t_max, double wall0, int run, int runs, int final)
{
    double t = amigo_mission_time(m), w = wall_now() - wall0;
    if (runs > 1) {
        int width = 30, done = (int)((double)width * ((double)run + t / t_max) / (double)runs);
        if (final) done = (int)((double)width * (double)(run + 1) / (double)runs);
        if (done > width) done = width;
        fprintf(stderr, "\r[sim] [%.*s%*s] run %d/%d  t=%6.0f s  hops %zu  active %zu/%zu", done,
                "##############################", width - done, "", run + 1, runs, t, amigo_mission_hops_done(m),
                amigo_mission_n_active(m), amigo_mission_n_robots(m));
    } else {
        fprintf(stderr, "\r[sim] t=%7.0f s  hops %3zu  robots active %zu/%zu  (%.0fx real time)   ", t,
                amigo_mission_hops_done(m), amigo_mission_n_active(m), amigo_mission_n_robots(m), w > 0 ? t / w : 0.0);
    }
    fflush(stderr);
}

int main(int argc, char **argv)
{
    const char *scen = NULL, *out = NULL, *data_dir = NULL, *urdf = AMIGO_URDF_FILE;
    long runs = 1;
    double t_max = NAN, prog_s = 0.5;
    int check_only = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); return 0; }
        if (!strcmp(a, "--check")) { check_only = 1; continue; }
        if (a[0] == '-' && a[1] == '-') {
            if (i + 1 >= argc) { fprintf(stderr, "amigo_sim: %s needs a value\n", a); return 2; }
            const char *v = argv[++i];
            char *end;
            if (!strcmp(a, "--runs")) {
                runs = strtol(v, &end, 10);
                if (*end || runs < 1 || runs > 100000) { fprintf(stderr, "amigo_sim: --runs must be an integer >= 1\n"); return 2; }
            } else if (!strcmp(a, "--out")) out = v;
            else if (!strcmp(a, "--data-dir")) data_dir = v;
            else if (!strcmp(a, "--urdf")) urdf = v;
            else if (!strcmp(a, "--t-max")) {
                t_max = strtod(v, &end);
                if (*end || !(t_max > 0)) { fprintf(stderr, "amigo_sim: --t-max must be a number > 0\n"); return 2; }
            } else if (!strcmp(a, "--progress")) {
                prog_s = strtod(v, &end);
                if (*end || !(prog_s >= 0)) { fprintf(stderr, "amigo_sim: --progress must be >= 0\n"); return 2; }
            } else { fprintf(stderr, "amigo_sim: unknown option %s (see --help)\n", a); return 2; }
            continue;
        }
        if (scen) { fprintf(stderr, "amigo_sim: more than one scenario given (%s, %s)\n", scen, a); return 2; }
        scen = a;
    }
    if (!scen) { usage(stderr); return 2; }
    static amigo_scenario sc;
    amigo_errbuf eb;
    eb.msg[0] = '\0';
    if (amigo_scenario_load(scen, data_dir, &sc, &eb) < 0) { fprintf(stderr, "amigo_sim: bad scenario: %s\n", eb.msg); return 2; }
    if (isfinite(t_max)) sc.params.t_max_s = t_max;
    /* the robot's mass properties and geometry from the URDF (issue 2 item 5); the fields the URDF does not
       carry (wheel torque limit, gravity-gradient switch) keep robot.h's defaults, and the scenario's
       params set thrust, Isp and the regolith contact parameters */
    amigo_robot_params rp = amigo_robot_params_default();
    {
        amigo_urdf_model um;
        amigo_errbuf ub = {{0}};
        amigo_status us = amigo_urdf_model_load_file(urdf, NULL, &um, &ub);
        if (us < 0) {
            fprintf(stderr, "amigo_sim: cannot read the robot model %s: %s (%s); give --urdf FILE\n", urdf,
                    ub.msg[0] ? ub.msg : "", amigo_status_str(us));
            return 2;
        }
        amigo_urdf_model_fill_robot_params(&um, &rp);
    }
    double wall0 = wall_now();
    amigo_mission_world *w = NULL;
    if (amigo_mission_world_create(&sc, &w, &eb) < 0) { fprintf(stderr, "amigo_sim: bad scenario: %s\n", eb.msg); return 2; }
    if (check_only) {
        printf("scenario %s: ok (%zu robots, body %s)\n", sc.name, sc.n_robots, sc.body.name);
        amigo_mission_world_destroy(w);
        return 0;
    }
    char outdir[900];
    if (out) snprintf(outdir, sizeof outdir, "%s", out);
    else snprintf(outdir, sizeof outdir, "out/%s-sim", sc.name);
    if (mkdir_p(outdir) != 0) { fprintf(stderr, "amigo_sim: cannot create %s: %s\n", outdir, strerror(errno)); return 2; }
    fprintf(stderr, "[sim] %s: %zu robots on %s, setup %.2f s\n", sc.name, sc.n_robots, sc.body.name, wall_now() - wall0);

    /* campaign accumulators */
    size_t n_err = 0, cap_err = 1024;
    double *errs = malloc(sizeof(double) * cap_err);
    double *props = malloc(sizeof(double) * (size_t)runs * sc.n_robots);
    size_t n_prop = 0;
    long n_success = 0;
    size_t all_planned = 0, all_reached = 0;
    double sim_total = 0;
    FILE *runs_csv = NULL;
    char path[1200];
    if (runs > 1) {
        snprintf(path, sizeof path, "%s/runs.csv", outdir);
        runs_csv = fopen(path, "w");
        if (runs_csv) fprintf(runs_csv, "run,seed,success,sim_time_s,sites_planned,sites_reached,hops,propellant_kg,max_landing_error_m\n");
    }
    int rc = 0;
    double wall_run0 = wall_now();
    for (long run = 0; run < runs; ++run) {
        amigo_mission *m = NULL;
        if (amigo_mission_create(w, &sc, &rp, (uint64_t)run, runs > 1, &m, &eb) < 0) {
            fprintf(stderr, "amigo_sim: %s\n", eb.msg);
            rc = 3;
            break;
        }
        io o;
        memset(&o, 0, sizeof o);
        o.sc = &sc;
        if (run == 0) {
            for (size_t i = 0; i < sc.n_robots; ++i) {
                snprintf(path, sizeof path, "%s/%s.csv", outdir, sc.robots[i].name);
                o.csv[i] = fopen(path, "w");
                if (o.csv[i])
                    fprintf(o.csv[i], "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qx,qy,qz,qw,wx_radps,wy_radps,wz_radps,ux_nm,uy_nm,uz_nm,"
                                      "wheel_radps,propellant_kg,att_err_rad,qe_x,qe_y,qe_z,qe_w,altitude_m,mode,hop,contact\n");
            }
            snprintf(path, sizeof path, "%s/events.log", outdir);
            o.events = fopen(path, "w");
        }
        amigo_mission_set_callbacks(m, on_event, on_sample, &o);
        double wr = wall_now(), last = wr;
        amigo_status st;
        while ((st = amigo_mission_step(m)) == AMIGO_OK) {
            if (prog_s > 0) {
                double now = wall_now();
                if (now - last >= prog_s) { progress(m, sc.params.t_max_s, wall_run0, (int)run, (int)runs, 0); last = now; }
            }
        }
        double wall_run = wall_now() - wr;
        if (prog_s > 0) progress(m, sc.params.t_max_s, wall_run0, (int)run, (int)runs, 1);
        if (st < 0) { fprintf(stderr, "\namigo_sim: run %ld failed: %s\n", run, amigo_status_str(st)); rc = 3; }
        if (run == 0) {
            snprintf(path, sizeof path, "%s/summary.json", outdir);
            if (write_summary(path, &sc, m, wall_run) != 0) { fprintf(stderr, "amigo_sim: cannot write %s\n", path); rc = 3; }
            snprintf(path, sizeof path, "%s/routes.json", outdir);
            write_routes(path, &sc, m);
        }
        int success = 1;
        size_t planned = 0, reached = 0, hops = 0;
        double prop = 0, emax = 0;
        for (size_t i = 0; i < sc.n_robots; ++i) {
            amigo_mission_robot_stats s;
            amigo_mission_robot_stats_get(m, i, &s);
            success &= s.sites_reached == s.sites_planned && !s.failed;
            planned += s.sites_planned;
            reached += s.sites_reached;
            hops += s.hops;
            prop += s.propellant_kg;
            props[n_prop++] = s.propellant_kg;
            for (size_t k = 0; k < s.n_landing; ++k) {
                if (n_err == cap_err) {
                    cap_err *= 2;
                    double *ne = realloc(errs, sizeof(double) * cap_err);
                    if (!ne) break;
                    errs = ne;
                }
                errs[n_err++] = s.landing_errors_m[k];
                emax = fmax(emax, s.landing_errors_m[k]);
            }
        }
        n_success += success;
        all_planned += planned;
        all_reached += reached;
        sim_total += amigo_mission_time(m);
        if (runs_csv)
            fprintf(runs_csv, "%ld,%llu,%d,%.1f,%zu,%zu,%zu,%.7f,%.3f\n", run, (unsigned long long)(sc.seed + (uint64_t)run),
                    success, amigo_mission_time(m), planned, reached, hops, prop, emax);
        if (runs == 1) {
            fprintf(stderr, "\n[sim] done: %.0f s simulated in %.2f s wall (%.0fx real time); sites %zu/%zu, hops %zu, "
                            "propellant %.3f g\n", amigo_mission_time(m), wall_run, amigo_mission_time(m) / wall_run,
                    reached, planned, hops, 1e3 * prop);
        }
        for (size_t i = 0; i < sc.n_robots; ++i)
            if (o.csv[i]) fclose(o.csv[i]);
        if (o.events) fclose(o.events);
        amigo_mission_destroy(m);
        if (rc) break;
    }
    double wall_all = wall_now() - wall_run0;
    if (runs_csv) fclose(runs_csv);
    if (runs > 1 && rc == 0) {
        double mean = 0;
        for (size_t k = 0; k < n_err; ++k) mean += errs[k];
        mean = n_err ? mean / (double)n_err : NAN;
        double p95 = pct(errs, n_err, 0.95);
        double pm = 0;
        for (size_t k = 0; k < n_prop; ++k) pm += props[k];
        pm = n_prop ? pm / (double)n_prop : NAN;
        double pp95 = pct(props, n_prop, 0.95);
        snprintf(path, sizeof path, "%s/montecarlo.json", outdir);
        FILE *f = fopen(path, "w");
        if (f) {
            fprintf(f, "{\"scenario\": ");
            json_str(f, sc.name);
            fprintf(f, ", \"runs\": %ld, \"success_rate\": %.4f, \"landing_error_mean_m\": %.4f, \"landing_error_p95_m\": %.4f, "
                       "\"sites_reached_fraction\": %.4f, \"n_landings\": %zu, \"propellant_mean_kg\": %.7f, \"propellant_p95_kg\": %.7f, "
                       "\"sim_time_s\": %.1f, \"wall_time_s\": %.2f, \"realtime_factor\": %.1f, "
                       "\"dispersions\": {\"attitude_rad\": %g, \"inertia_frac\": %g, \"regolith_frac\": %g, "
                       "\"misalign_rad\": %g, \"nozzle_fail_prob\": %g}}\n",
                    runs, (double)n_success / (double)runs, mean, p95,
                    all_planned ? (double)all_reached / (double)all_planned : 0.0, n_err, pm, pp95, sim_total, wall_all,
                    wall_all > 0 ? sim_total / wall_all : 0.0, sc.disp.attitude_rad, sc.disp.inertia_frac,
                    sc.disp.regolith_frac, sc.disp.misalign_rad, sc.disp.nozzle_fail_prob);
            fclose(f);
        }
        fprintf(stderr, "\n[sim] Monte Carlo %ld runs: success %.1f %% (sites %zu/%zu), landing error mean %.2f m / 95 %% %.2f m (%zu landings), "
                        "propellant per robot mean %.3f g / 95 %% %.3f g; %.0fx real time\n",
                runs, 100.0 * (double)n_success / (double)runs, all_reached, all_planned, mean, p95, n_err, 1e3 * pm, 1e3 * pp95,
                wall_all > 0 ? sim_total / wall_all : 0.0);
    }
    free(errs);
    free(props);
    amigo_mission_world_destroy(w);
    if (rc == 0) printf("%s\n", outdir);
    return rc;
}
