/* amigo_link_node: one endpoint of the swarm's DDS link (mothership, robot, listener, flooder), for
 * the link tests and the multi-host test. Prints a JSON report on stdout (or --report FILE). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amigo_swarm/link.h"
#include "amigo_swarm/link_watchdog.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: amigo_link_node ROLE [options]\n"
            "  mothership --robot NAME [--commands N] [--period S] [--estimate-hz HZ]\n"
            "             sends N hop commands (reliable) every S seconds and tracking estimates\n"
            "             (best effort, the robot's link heartbeat); reads telemetry\n"
            "  robot      --name NAME [--watchdog S] [--telemetry-hz HZ]\n"
            "             receives commands (deduplicated by seq), goes SAFE (thrusters off) when no\n"
            "             estimate arrived for S seconds, sends telemetry\n"
            "  listen     [--inject-robot NAME] counts every sample it receives; with --inject-robot it\n"
            "             also writes commands (seq from 100000) to that robot at 10 Hz\n"
            "common: --duration S (default 10), --config CFG (XML, file://path or path; default\n"
            "        $CYCLONEDDS_URI: the link refuses to start without a loopback/test-namespace\n"
            "        configuration), --domain D, --report FILE, --budget-bps B (default 256000)\n");
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static int parse_double(const char *s, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    return errno == 0 && e != s && *e == '\0' && isfinite(*v);
}

#define MAX_SEQ AMIGO_LINK_SEQ_MAX

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const char *role = argv[1];
    const char *robot = NULL, *report = NULL, *inject = NULL;
    double duration = 10.0, period = 0.5, est_hz = 10.0, tel_hz = 5.0, watchdog = 1.0, commands = 10, domain = 0;
    amigo_link_params lp = amigo_link_params_default();
    for (int i = 2; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x = 0;
        int ok = v != NULL;
        if (strcmp(a, "--robot") == 0 || strcmp(a, "--name") == 0) robot = v;
        else if (strcmp(a, "--report") == 0) report = v;
        else if (strcmp(a, "--config") == 0) lp.config = v;
        else if (strcmp(a, "--inject-robot") == 0) inject = v;
        else if ((ok = ok && parse_double(v, &x)) && strcmp(a, "--duration") == 0) duration = x;
        else if (ok && strcmp(a, "--period") == 0) period = x;
        else if (ok && strcmp(a, "--estimate-hz") == 0) est_hz = x;
        else if (ok && strcmp(a, "--telemetry-hz") == 0) tel_hz = x;
        else if (ok && strcmp(a, "--watchdog") == 0) watchdog = x;
        else if (ok && strcmp(a, "--commands") == 0) commands = x;
        else if (ok && strcmp(a, "--domain") == 0) domain = x;
        else if (ok && strcmp(a, "--budget-bps") == 0) lp.budget.budget_bps = x;
        else {
            fprintf(stderr, "amigo_link_node: bad option '%s'%s\n", a, v ? "" : " (missing value)");
            usage(stderr);
            return 2;
        }
        ++i;
    }
    int is_m = strcmp(role, "mothership") == 0, is_r = strcmp(role, "robot") == 0, is_l = strcmp(role, "listen") == 0;
    if (!is_m && !is_r && !is_l) {
        fprintf(stderr, "amigo_link_node: unknown role '%s'\n", role);
        usage(stderr);
        return 2;
    }
    if ((is_m || is_r) && (robot == NULL || strlen(robot) >= AMIGO_LINK_NAME_LEN)) {
        fprintf(stderr, "amigo_link_node: %s needs --%s NAME (at most %d characters)\n", role, is_m ? "robot" : "name",
                AMIGO_LINK_NAME_LEN - 1);
        return 2;
    }
    if (!(duration > 0) || !(period > 0) || !(est_hz > 0) || !(tel_hz > 0) || !(watchdog > 0) || commands < 0 ||
        commands >= MAX_SEQ || domain < 0 || domain > 230) {
        fprintf(stderr, "amigo_link_node: an option is out of range\n");
        return 2;
    }
    lp.domain_id = (uint32_t)domain;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    amigo_errbuf eb = {{0}};
    amigo_link *l = NULL;
    amigo_status st = amigo_link_create(&lp, &l, &eb);
    if (st != AMIGO_OK) {
        fprintf(stderr, "amigo_link_node: %s: %s\n", amigo_status_str(st), eb.msg);
        return 3;
    }
    FILE *out = stdout;
    if (report && (out = fopen(report, "w")) == NULL) {
        fprintf(stderr, "amigo_link_node: cannot write %s\n", report);
        amigo_link_destroy(l);
        return 2;
    }

    static amigo_link_seqset seqs;
    amigo_link_seqset_init(&seqs);
    amigo_link_watchdog_params wdp = {watchdog};
    amigo_link_watchdog wd;
    amigo_link_watchdog_init(&wdp, &wd);
    static amigo_link_command cmds[256];
    static amigo_link_estimate ests[64];
    static amigo_link_telemetry tels[256];
    static amigo_link_plan plans[8];
    const double t0 = now_s();
    double t = 0, next_cmd = 0, next_est = 0, next_tel = 0;
    double max_delay = 0;
    unsigned long late = 0;
    unsigned long sent = 0, n_tel = 0, n_samples = 0, injected = 0, foreign = 0;
    uint32_t seq_tel = 0;
    int mode = AMIGO_LINK_MODE_SAFE; /* a robot starts safe until it hears the mothership */
    amigo_link_telemetry last_tel;
    memset(&last_tel, 0, sizeof last_tel);
    int have_tel = 0, max_readers = 0, max_writers = 0;
    char safe_log[4096] = "";
    size_t safe_log_len = 0;
    /* receive meter (independent of the sender's budget): bytes of telemetry received per window */
    amigo_link_budget_params meter_p = {1e12, 1e9, 1.0};
    static amigo_link_budget meter;
    amigo_link_budget_init(&meter_p, &meter);
    int rc = 0;

    while (!g_stop && (t = now_s() - t0) < duration) {
        size_t n = 0;
        if (is_m) {
            if (sent < (unsigned long)commands && t >= next_cmd) {
                amigo_link_command c;
                memset(&c, 0, sizeof c);
                snprintf(c.robot, sizeof c.robot, "%s", robot);
                c.seq = (uint32_t)(sent + 1);
                c.kind = AMIGO_LINK_CMD_HOP;
                c.stamp_s = t0 + t; /* CLOCK_MONOTONIC: the same clock on both hosts of one machine */
                c.target_A_m[0] = 100.0 + (double)sent;
                st = amigo_link_send_command(l, &c, t);
                if (st < 0) { fprintf(stderr, "send_command: %s\n", amigo_status_str(st)); rc = 4; break; }
                ++sent;
                next_cmd += period;
            }
            if (t >= next_est) {
                amigo_link_estimate e;
                memset(&e, 0, sizeof e);
                snprintf(e.robot, sizeof e.robot, "%s", robot);
                e.stamp_s = t;
                e.visible = 1;
                for (int k = 0; k < 6; ++k) e.P[7 * k] = 1.0;
                if ((st = amigo_link_send_estimate(l, &e, t)) < 0) { rc = 4; break; }
                next_est += 1.0 / est_hz;
            }
            amigo_link_pump(l, t, NULL);
            if (amigo_link_take_telemetry(l, tels, 256, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k) {
                    ++n_samples;
                    if (strcmp(tels[k].robot, robot) != 0) continue;
                    ++n_tel;
                    int adm;
                    amigo_link_budget_request(&meter_p, &meter, t, amigo_link_telemetry_bytes(&lp, &tels[k]), &adm);
                    if (!have_tel || tels[k].seq > last_tel.seq) last_tel = tels[k];
                    have_tel = 1;
                }
        } else if (is_r) {
            if (amigo_link_take_commands(l, cmds, 256, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k) {
                    ++n_samples;
                    if (strcmp(cmds[k].robot, robot) != 0) continue;
                    int is_new = 0;
                    if (amigo_link_seqset_add(&seqs, cmds[k].seq, &is_new) != AMIGO_OK) { ++foreign; continue; }
                    if (!is_new) continue;
                    double delay = t0 + t - cmds[k].stamp_s;
                    if (delay > max_delay) max_delay = delay;
                    if (delay > 1.0) ++late;
                }
            if (amigo_link_take_estimates(l, ests, 64, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k) {
                    ++n_samples;
                    if (strcmp(ests[k].robot, robot) == 0) amigo_link_watchdog_heartbeat(&wdp, &wd, t);
                }
            if (amigo_link_take_plans(l, plans, 8, &n) == AMIGO_OK) n_samples += n;
            /* link watchdog: no heartbeat for 'watchdog' seconds -> SAFE (thrusters off) */
            amigo_link_mode md;
            if (amigo_link_watchdog_step(&wdp, &wd, t, &md) == AMIGO_INFO_EVENT && wd.heard) {
                if (md == AMIGO_LINK_SAFE) {
                    fprintf(stderr, "[robot %s] t=%.2f watchdog: no mothership for %.2f s -> SAFE (thrusters off)\n",
                            robot, t, t - wd.last_heartbeat_s);
                } else if (wd.safe_events > 0) {
                    if (safe_log_len + 64 < sizeof safe_log)
                        safe_log_len += (size_t)snprintf(safe_log + safe_log_len, sizeof safe_log - safe_log_len,
                                                         "%s[%.3f,%.3f]", safe_log_len ? "," : "", wd.safe_since_s, t);
                    fprintf(stderr, "[robot %s] t=%.2f link back -> NOMINAL\n", robot, t);
                }
            }
            mode = md == AMIGO_LINK_SAFE ? AMIGO_LINK_MODE_SAFE : AMIGO_LINK_MODE_NOMINAL;
            if (t >= next_tel) {
                amigo_link_telemetry tm;
                memset(&tm, 0, sizeof tm);
                snprintf(tm.robot, sizeof tm.robot, "%s", robot);
                tm.seq = ++seq_tel;
                tm.stamp_s = t;
                tm.mode = (uint16_t)mode;
                tm.last_command_seq = seqs.last_contiguous;
                tm.commands_received = seqs.received;
                tm.safe_events = wd.safe_events;
                if ((st = amigo_link_send_telemetry(l, &tm, t)) < 0) { rc = 4; break; }
                next_tel += 1.0 / tel_hz;
                if (next_tel < t) next_tel = t; /* a flood asks as fast as the loop runs */
            }
        } else {
            if (amigo_link_take_commands(l, cmds, 256, &n) == AMIGO_OK) n_samples += n;
            if (amigo_link_take_estimates(l, ests, 64, &n) == AMIGO_OK) n_samples += n;
            if (amigo_link_take_telemetry(l, tels, 256, &n) == AMIGO_OK) n_samples += n;
            if (amigo_link_take_plans(l, plans, 8, &n) == AMIGO_OK) n_samples += n;
            if (inject && t >= next_cmd) {
                amigo_link_command c;
                memset(&c, 0, sizeof c);
                snprintf(c.robot, sizeof c.robot, "%s", inject);
                c.seq = (uint32_t)(100000 + injected);
                c.kind = AMIGO_LINK_CMD_HOP;
                c.stamp_s = t;
                if (amigo_link_send_command(l, &c, t) >= 0) ++injected;
                amigo_link_pump(l, t, NULL);
                next_cmd += 0.1;
            }
        }
        int mr = 0, mw = 0;
        if (amigo_link_matched(l, &mr, &mw) == AMIGO_OK) {
            if (mr > max_readers) max_readers = mr;
            if (mw > max_writers) max_writers = mw;
        }
        sleep_s(tel_hz > 100.0 ? 0.0002 : 0.005);
    }
    double safe_time = wd.safe_time_s;
    if (is_r && wd.mode == AMIGO_LINK_SAFE && wd.safe_events > 0) safe_time += t - wd.safe_since_s;

    amigo_link_robot_stats rs[AMIGO_LINK_MAX_ROBOTS];
    size_t nrs = 0;
    amigo_link_stats(l, rs, AMIGO_LINK_MAX_ROBOTS, &nrs);
    double max_bps = 0;
    unsigned long dropped = 0, queued = 0;
    for (size_t k = 0; k < nrs; ++k) {
        if (rs[k].max_bytes_per_s > max_bps) max_bps = rs[k].max_bytes_per_s;
        dropped += rs[k].n_dropped;
        queued += rs[k].n_queued;
    }
    fprintf(out, "{\"role\":\"%s\",\"duration_s\":%.3f,\"samples_received\":%lu,\"matched_readers_max\":%d,"
                 "\"matched_writers_max\":%d,\"max_bytes_per_s\":%.1f,\"budget_bytes_per_s\":%.1f,"
                 "\"dropped_over_budget\":%lu,\"queued_for_budget\":%lu,\"still_queued\":%zu",
            role, t, n_samples, max_readers, max_writers, max_bps, lp.budget.budget_bps / 8.0, dropped, queued,
            amigo_link_queued(l));
    if (is_m)
        fprintf(out, ",\"commands_sent\":%lu,\"telemetry_received\":%lu,\"telemetry_rx_max_bytes_per_s\":%.1f,"
                     "\"robot_last_command_seq\":%u,\"robot_commands_received\":%u,\"robot_safe_events\":%u,"
                     "\"robot_mode\":%u",
                sent, n_tel, amigo_link_budget_max_bytes_per_s(&meter_p, &meter), have_tel ? last_tel.last_command_seq : 0,
                have_tel ? last_tel.commands_received : 0, have_tel ? last_tel.safe_events : 0,
                have_tel ? last_tel.mode : 0);
    if (is_r) {
        fprintf(out, ",\"commands_received\":%u,\"last_command_seq\":%u,\"max_command_seq\":%u,\"duplicates\":%lu,"
                     "\"foreign_commands\":%lu,\"safe_events\":%u,\"safe_time_s\":%.3f,\"safe_intervals\":[%s],"
                     "\"max_heartbeat_gap_s\":%.3f,\"telemetry_sent\":%u,\"mode_at_end\":%d,"
                     "\"max_command_delay_s\":%.3f,\"late_commands\":%lu",
                seqs.received, seqs.last_contiguous, seqs.max_seq, (unsigned long)seqs.duplicates, foreign, wd.safe_events,
                safe_time, safe_log, wd.max_gap_s, seq_tel, mode, max_delay, late);
    }
    if (is_l) fprintf(out, ",\"commands_injected\":%lu", injected);
    fprintf(out, "}\n");
    if (out != stdout) fclose(out);
    amigo_link_destroy(l);
    return rc;
}
