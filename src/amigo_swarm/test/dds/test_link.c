/* Tests of the DDS link (link.h) between two participants of this process on loopback.
 * References: exact delivery properties -- every reliable command arrives exactly once and in
 * order (also when the budget forces them to queue), best-effort telemetry over budget is dropped
 * by the sender, and the bytes admitted in every 1 s window stay within 256 kbit/s (link_budget.h's
 * guarantee, checked here through the link's own accounting and by the number of samples the
 * receiver got: at most (burst + (budget/8 - burst) T) / bytes-per-sample over T seconds, plus one).
 * The budget runs on the caller's clock, so the flood uses a simulated clock and is deterministic.
 * Delivery waits poll with a 10 s limit (loopback delivers in milliseconds). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "amigo_swarm/link.h"

static void usleep(long us)
{
    struct timespec ts = {us / 1000000, (us % 1000000) * 1000};
    nanosleep(&ts, NULL);
}

static char cfg[1024];
static amigo_link *A, *B;

static void setup(void)
{
    snprintf(cfg, sizeof cfg,
             "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
             "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto"
             "</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address="
             "\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>");
    amigo_link_params p = amigo_link_params_default();
    p.config = cfg;
    p.domain_id = 100 + (uint32_t)(getpid() % 120); /* keep concurrent runs apart */
    amigo_errbuf eb = {{0}};
    ck_assert_msg(amigo_link_create(&p, &A, &eb) == AMIGO_OK, "%s", eb.msg);
    ck_assert_msg(amigo_link_create(&p, &B, &eb) == AMIGO_OK, "%s", eb.msg);
    /* wait for discovery (command writer of A <-> reader of B) */
    for (int k = 0; k < 1000; ++k) {
        int r = 0, w = 0, r2 = 0, w2 = 0;
        amigo_link_matched(A, &r, &w);
        amigo_link_matched(B, &r2, &w2);
        if (r > 0 && w2 > 0 && w > 0 && r2 > 0) return;
        usleep(10000);
    }
    ck_abort_msg("the two participants never matched");
}

static void teardown(void)
{
    amigo_link_destroy(B);
    amigo_link_destroy(A);
}

static size_t take_cmds(amigo_link *l, amigo_link_command *buf, size_t want)
{
    size_t got = 0;
    for (int k = 0; k < 1000 && got < want; ++k) {
        size_t n = 0;
        ck_assert_int_eq(amigo_link_take_commands(l, buf + got, want - got, &n), AMIGO_OK);
        got += n;
        if (got < want) usleep(10000);
    }
    return got;
}

START_TEST(commands_arrive_once_in_order)
{
    amigo_link_command c;
    memset(&c, 0, sizeof c);
    snprintf(c.robot, sizeof c.robot, "amigo1");
    for (uint32_t s = 1; s <= 20; ++s) {
        c.seq = s;
        c.target_A_m[0] = s;
        ck_assert_int_eq(amigo_link_send_command(A, &c, 0.01 * s), AMIGO_OK);
    }
    static amigo_link_command got[64];
    ck_assert_uint_eq(take_cmds(B, got, 20), 20);
    for (uint32_t s = 1; s <= 20; ++s) {
        ck_assert_uint_eq(got[s - 1].seq, s);
        ck_assert_str_eq(got[s - 1].robot, "amigo1");
        ck_assert(got[s - 1].target_A_m[0] == (double)s);
    }
    size_t n = 9;
    usleep(100000);
    ck_assert_int_eq(amigo_link_take_commands(B, got, 64, &n), AMIGO_OK);
    ck_assert_uint_eq(n, 0); /* no duplicates */
}
END_TEST

START_TEST(plans_and_estimates_round_trip)
{
    amigo_link_plan pl;
    memset(&pl, 0, sizeof pl);
    snprintf(pl.robot, sizeof pl.robot, "amigo2");
    pl.revision = 3;
    pl.n_sites = 5;
    for (int k = 0; k < 5; ++k) { pl.sites[k] = (uint16_t)(10 + k); pl.slots[k] = 2 * k; }
    ck_assert_int_eq(amigo_link_send_plan(A, &pl, 0.0), AMIGO_OK);
    amigo_link_estimate e;
    memset(&e, 0, sizeof e);
    snprintf(e.robot, sizeof e.robot, "amigo2");
    e.r_RA_A_m[2] = 123.5;
    e.P[35] = 4.0;
    e.visible = 1;
    ck_assert_int_eq(amigo_link_send_estimate(A, &e, 0.0), AMIGO_OK);
    amigo_link_plan gp[2];
    amigo_link_estimate ge[2];
    size_t np = 0, ne = 0;
    for (int k = 0; k < 1000 && (np == 0 || ne == 0); ++k) {
        size_t n;
        if (np == 0) { amigo_link_take_plans(B, gp, 2, &n); np += n; }
        if (ne == 0) { amigo_link_take_estimates(B, ge, 2, &n); ne += n; }
        usleep(10000);
    }
    ck_assert_uint_eq(np, 1);
    ck_assert_uint_eq(ne, 1);
    ck_assert_uint_eq(gp[0].revision, 3);
    ck_assert_uint_eq(gp[0].n_sites, 5);
    ck_assert_uint_eq(gp[0].sites[4], 14);
    ck_assert_int_eq(gp[0].slots[4], 8);
    ck_assert(ge[0].r_RA_A_m[2] == 123.5 && ge[0].P[35] == 4.0 && ge[0].visible == 1);
    pl.n_sites = AMIGO_LINK_MAX_SITES + 1;
    ck_assert_int_eq(amigo_link_send_plan(A, &pl, 0.0), AMIGO_ERR_RANGE);
}
END_TEST

START_TEST(best_effort_flood_is_held_to_budget)
{
    amigo_link_telemetry t;
    memset(&t, 0, sizeof t);
    snprintf(t.robot, sizeof t.robot, "amigo3");
    const double T = 3.0, dt = 1e-4;
    unsigned long admitted = 0, dropped = 0;
    static amigo_link_telemetry rx[256];
    unsigned long received = 0;
    for (long k = 0; k * dt < T; ++k) {
        t.seq = (uint32_t)k;
        t.stamp_s = k * dt;
        amigo_status st = amigo_link_send_telemetry(B, &t, k * dt);
        ck_assert(st == AMIGO_OK || st == AMIGO_INFO_SATURATED);
        if (st == AMIGO_OK) ++admitted; else ++dropped;
        if (k % 100 == 0) {
            size_t n = 0;
            amigo_link_take_telemetry(A, rx, 256, &n);
            received += n;
        }
    }
    usleep(200000);
    size_t n = 0;
    amigo_link_take_telemetry(A, rx, 256, &n);
    received += n;
    amigo_link_params p = amigo_link_params_default();
    double bytes = amigo_link_telemetry_bytes(&p, &t);
    double cap = (p.budget.burst_bytes + (p.budget.budget_bps / 8.0 - p.budget.burst_bytes) * T) / bytes + 1.0;
    ck_assert_msg(admitted <= cap, "admitted %lu > %g", admitted, cap);
    ck_assert_msg(admitted >= cap - 3.0, "admitted %lu, expected ~%g", admitted, cap);
    ck_assert(dropped > 20000);
    ck_assert_uint_le(received, admitted);
    ck_assert_uint_gt(received, 0);
    amigo_link_robot_stats rs[4];
    size_t nr = 0;
    ck_assert_int_eq(amigo_link_stats(B, rs, 4, &nr), AMIGO_OK);
    ck_assert_uint_eq(nr, 1);
    ck_assert_str_eq(rs[0].robot, "amigo3");
    ck_assert(rs[0].max_bytes_per_s <= p.budget.budget_bps / 8.0);
    ck_assert_uint_eq(rs[0].n_dropped, dropped);
}
END_TEST

START_TEST(reliable_burst_queues_and_loses_nothing)
{
    amigo_link_command c;
    memset(&c, 0, sizeof c);
    snprintf(c.robot, sizeof c.robot, "amigo4");
    const uint32_t N = 450; /* ~ 48 kB: more than 1 s of budget at once */
    int saturated = 0;
    for (uint32_t s = 1; s <= N; ++s) {
        c.seq = s;
        amigo_status st = amigo_link_send_command(A, &c, 0.0);
        ck_assert(st == AMIGO_OK || st == AMIGO_INFO_SATURATED);
        saturated += st == AMIGO_INFO_SATURATED;
    }
    ck_assert_int_gt(saturated, 100);
    ck_assert_uint_eq(amigo_link_queued(A), (size_t)saturated);
    static amigo_link_command got[512];
    size_t total = 0;
    double t = 0.0;
    for (int k = 0; k < 4000 && total < N; ++k) {
        t += 0.01; /* simulated clock: the budget refills */
        ck_assert_int_eq(amigo_link_pump(A, t, NULL), AMIGO_OK);
        size_t n = 0;
        ck_assert_int_eq(amigo_link_take_commands(B, got + total, 512 - total, &n), AMIGO_OK);
        total += n;
        usleep(1000);
    }
    ck_assert_uint_eq(total, N);
    for (uint32_t s = 1; s <= N; ++s) ck_assert_uint_eq(got[s - 1].seq, s);
    ck_assert_uint_eq(amigo_link_queued(A), 0);
    /* it took at least the budget's time: N samples over (budget/8 - burst) bytes/s */
    amigo_link_params p = amigo_link_params_default();
    double need = (N * amigo_link_command_bytes(&p, &c) - p.budget.burst_bytes) / (p.budget.budget_bps / 8.0 - p.budget.burst_bytes);
    ck_assert_msg(t >= need - 0.02, "t = %g < %g", t, need);
    amigo_link_robot_stats rs[4];
    size_t nr = 0;
    amigo_link_stats(A, rs, 4, &nr);
    ck_assert(rs[0].max_bytes_per_s <= p.budget.budget_bps / 8.0);
    ck_assert_uint_eq(rs[0].n_queued, (unsigned long)saturated);
}
END_TEST

START_TEST(errors)
{
    amigo_link_command c;
    memset(&c, 0, sizeof c);
    ck_assert_int_eq(amigo_link_send_command(NULL, &c, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_send_command(A, NULL, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_send_command(A, &c, NAN), AMIGO_ERR_NONFINITE);
    c.target_A_m[1] = INFINITY;
    ck_assert_int_eq(amigo_link_send_command(A, &c, 0), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_link_send_plan(A, NULL, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_send_estimate(A, NULL, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_send_telemetry(NULL, NULL, 0), AMIGO_ERR_NULL);
    amigo_link_telemetry t;
    memset(&t, 0, sizeof t);
    t.stamp_s = NAN;
    ck_assert_int_eq(amigo_link_send_telemetry(A, &t, 0), AMIGO_ERR_NONFINITE);
    size_t n;
    ck_assert_int_eq(amigo_link_take_commands(A, NULL, 4, &n), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_take_telemetry(A, NULL, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_pump(NULL, 0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_pump(A, NAN, NULL), AMIGO_ERR_NONFINITE);
    int r, w;
    ck_assert_int_eq(amigo_link_matched(A, NULL, &w), AMIGO_ERR_NULL);
    (void)r;
    ck_assert_int_eq(amigo_link_stats(NULL, NULL, 0, &n), AMIGO_ERR_NULL);
    /* the robot table is bounded */
    amigo_link_estimate e;
    memset(&e, 0, sizeof e);
    amigo_status st = AMIGO_OK;
    for (int k = 0; k <= AMIGO_LINK_MAX_ROBOTS && st >= 0; ++k) {
        snprintf(e.robot, sizeof e.robot, "r%d", k);
        st = amigo_link_send_estimate(A, &e, 0.0);
    }
    ck_assert_int_eq(st, AMIGO_ERR_CAPACITY);
    amigo_link_destroy(NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("link");
    TCase *tc = tcase_create("loopback");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, commands_arrive_once_in_order);
    tcase_add_test(tc, plans_and_estimates_round_trip);
    tcase_add_test(tc, best_effort_flood_is_held_to_budget);
    tcase_add_test(tc, reliable_burst_queues_and_loses_nothing);
    tcase_add_test(tc, errors);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
