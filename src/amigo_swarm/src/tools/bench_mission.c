/* amigo_bench_mission: realtime factor of the batch runner (mission.h) on a scenario (default: the
 * 4-robot default mission, scenarios/default_swarm.yaml). Prints the sim time, the wall time (and CPU
 * time: the machine may be shared), the realtime factor against the 1000x target, and where the robots
 * ended. A benchmark program, not a test (GUIDE.md 5). Usage: amigo_bench_mission [SCENARIO.yaml] [--t-max S] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/urdf_model.h"
#include "amigo_swarm/mission.h"
#include "amigo_swarm/scenario.h"

#ifndef AMIGO_URDF_FILE
#define AMIGO_URDF_FILE "urdf/amigo.urdf"
#endif

static double now(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    char def[1024];
    snprintf(def, sizeof def, "%s/../../../scenarios/default_swarm.yaml", AMIGO_DATA_DIR);
    const char *scen = def, *urdf = AMIGO_URDF_FILE;
    double t_max = NAN;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help")) {
            printf("usage: amigo_bench_mission [SCENARIO.yaml] [--t-max S] [--urdf FILE]\n  prints the batch runner's realtime factor\n"
                   "  --urdf FILE  robot model read through urdfdom (default " AMIGO_URDF_FILE ")\n");
            return 0;
        }
        if (!strcmp(argv[i], "--urdf") && i + 1 < argc) { urdf = argv[++i]; continue; }
        if (!strcmp(argv[i], "--t-max") && i + 1 < argc) { t_max = atof(argv[++i]); continue; }
        scen = argv[i];
    }
    static amigo_scenario sc;
    amigo_errbuf eb;
    if (amigo_scenario_load(scen, NULL, &sc, &eb) < 0) { fprintf(stderr, "amigo_bench_mission: %s\n", eb.msg); return 2; }
    if (t_max > 0) sc.params.t_max_s = t_max;
    /* robot mass properties and geometry from the URDF, as amigo_sim does */
    amigo_robot_params rp = amigo_robot_params_default();
    amigo_urdf_model um;
    amigo_status us = amigo_urdf_model_load_file(urdf, NULL, &um, &eb);
    if (us < 0) { fprintf(stderr, "amigo_bench_mission: cannot read the robot model %s: %s (%s)\n", urdf, eb.msg, amigo_status_str(us)); return 2; }
    amigo_urdf_model_fill_robot_params(&um, &rp);
    double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
    amigo_mission_world *w = NULL;
    if (amigo_mission_world_create(&sc, &w, &eb) < 0) { fprintf(stderr, "amigo_bench_mission: %s\n", eb.msg); return 2; }
    double w1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
    amigo_mission *m = NULL;
    if (amigo_mission_create(w, &sc, &rp, 0, 0, &m, &eb) < 0) { fprintf(stderr, "amigo_bench_mission: %s\n", eb.msg); return 3; }
    amigo_mission_run(m);
    double w2 = now(CLOCK_MONOTONIC), c2 = now(CLOCK_PROCESS_CPUTIME_ID);
    double t = amigo_mission_time(m);
    size_t reached = 0, planned = 0;
    for (size_t i = 0; i < amigo_mission_n_robots(m); ++i) {
        amigo_mission_robot_stats s;
        amigo_mission_robot_stats_get(m, i, &s);
        reached += s.sites_reached;
        planned += s.sites_planned;
    }
    printf("scenario %s: %zu robots, %.0f s simulated\n", sc.name, sc.n_robots, t);
    printf("setup (meshes, BVH, gravity) %.2f s wall\n", w1 - w0);
    printf("run  %.2f s wall, %.2f s CPU\n", w2 - w1, c2 - c1);
    printf("realtime factor %.0fx (wall), %.0fx (CPU); target >= 1000x\n", t / (w2 - w1), t / (c2 - c1));
    printf("sites reached %zu / %zu, hops %zu\n", reached, planned, amigo_mission_hops_done(m));
    (void)c0;
    amigo_mission_destroy(m);
    amigo_mission_world_destroy(w);
    return 0;
}
