/* Unit tests of the link's network guard (link.h, GUIDE.md 6: never on the real network).
 * Reference: the guard's documented rule, case by case -- accepted loopback configurations,
 * refused ones (multicast on or unspecified, a real interface, autodetermine, a public or private
 * peer outside a test namespace, no peers, no interface, a forbidden setting hidden from a naive
 * scan only inside a comment is ignored, a refused setting after a comment still refused), and
 * amigo_link_create() refusing to open a participant without a guarded configuration (before any
 * DDS entity exists). Exact outcomes, no tolerances. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_swarm/link.h"

#define HEAD "<CycloneDDS><Domain id=\"any\"><General>"
#define LO_IF "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
#define MC_OFF "<AllowMulticast>false</AllowMulticast>"
#define MID "</General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers>"
#define LO_PEER "<Peer address=\"127.0.0.1\"/>"
#define TAIL "</Peers></Discovery></Domain></CycloneDDS>"

static const char *good[] = {
    HEAD LO_IF MC_OFF MID LO_PEER TAIL,
    HEAD "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>" MC_OFF MID "<Peer address=\"localhost\"/>" TAIL,
    HEAD "<NetworkInterfaceAddress>127.0.0.1</NetworkInterfaceAddress><AllowMulticast> FALSE </AllowMulticast>" MID
         "<Peer address=\"127.0.0.1:7410\"/>" TAIL,
    /* a forbidden value inside a comment is not configuration */
    HEAD LO_IF "<!-- <AllowMulticast>true</AllowMulticast> <Peer address=\"8.8.8.8\"/> -->" MC_OFF MID LO_PEER TAIL,
};

static const char *bad[] = {
    HEAD LO_IF MID LO_PEER TAIL,                                                        /* multicast unspecified */
    HEAD LO_IF "<AllowMulticast>true</AllowMulticast>" MID LO_PEER TAIL,                /* multicast on */
    HEAD LO_IF "<AllowMulticast>spdp</AllowMulticast>" MID LO_PEER TAIL,                /* discovery multicast */
    HEAD LO_IF MC_OFF "<AllowMulticast>default</AllowMulticast>" MID LO_PEER TAIL,      /* a second, on */
    HEAD MC_OFF MID LO_PEER TAIL,                                                       /* no interface: DDS picks one */
    HEAD "<Interfaces><NetworkInterface name=\"eth0\"/></Interfaces>" MC_OFF MID LO_PEER TAIL,
    HEAD "<Interfaces><NetworkInterface address=\"192.168.1.20\"/></Interfaces>" MC_OFF MID LO_PEER TAIL,
    HEAD "<Interfaces><NetworkInterface autodetermine=\"true\"/></Interfaces>" MC_OFF MID LO_PEER TAIL,
    HEAD "<NetworkInterfaceAddress>auto</NetworkInterfaceAddress>" MC_OFF MID LO_PEER TAIL,
    HEAD LO_IF MC_OFF MID "<Peer address=\"10.200.0.2\"/>" TAIL,                         /* private peer outside a netns */
    HEAD LO_IF MC_OFF MID LO_PEER "<Peer address=\"8.8.8.8\"/>" TAIL,                    /* public peer */
    HEAD LO_IF MC_OFF MID "<Peer address=\"example.com\"/>" TAIL,                        /* a host name */
    HEAD LO_IF MC_OFF MID TAIL,                                                          /* no peers */
    HEAD LO_IF MC_OFF MID "<Peer/>" TAIL,                                                /* peer without address */
    "<Whatever/>",                                                                       /* not a Cyclone config */
    HEAD LO_IF "<!-- x -->" "<AllowMulticast>true</AllowMulticast>" MID LO_PEER TAIL,    /* after a comment */
    HEAD LO_IF MC_OFF MID LO_PEER "</Peers></Discovery><Partitioning><NetworkPartitions><NetworkPartition "
         "Name=\"p\" Address=\"8.8.8.8\"/></NetworkPartitions></Partitioning><Discovery><Peers>" TAIL, /* partition */
};

START_TEST(accepts_loopback_configurations)
{
    for (size_t i = 0; i < sizeof good / sizeof good[0]; ++i) {
        amigo_errbuf eb = {{0}};
        ck_assert_msg(amigo_link_guard_check_ns(good[i], 0, &eb) == AMIGO_OK, "good[%zu] refused: %s", i, eb.msg);
    }
}
END_TEST

START_TEST(refuses_non_loopback_configurations)
{
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        amigo_errbuf eb = {{0}};
        ck_assert_msg(amigo_link_guard_check_ns(bad[i], 0, &eb) == AMIGO_ERR_PARAM, "bad[%zu] accepted", i);
        ck_assert_msg(strlen(eb.msg) > 10, "bad[%zu] refused without a reason", i);
    }
    ck_assert_int_eq(amigo_link_guard_check_ns(NULL, 0, NULL), AMIGO_ERR_NULL);
}
END_TEST

START_TEST(test_namespace_allows_veth_and_private_peers)
{
    const char *veth = HEAD "<Interfaces><NetworkInterface name=\"amigo_m0\"/></Interfaces>" MC_OFF MID
                            "<Peer address=\"10.200.0.2\"/>" TAIL;
    const char *veth_addr = HEAD "<Interfaces><NetworkInterface address=\"10.200.0.1\"/></Interfaces>" MC_OFF MID
                                 "<Peer address=\"10.200.0.2\"/>" TAIL;
    const char *public_peer = HEAD "<Interfaces><NetworkInterface name=\"amigo_m0\"/></Interfaces>" MC_OFF MID
                                   "<Peer address=\"8.8.8.8\"/>" TAIL;
    const char *mc_on = HEAD "<Interfaces><NetworkInterface name=\"amigo_m0\"/></Interfaces>" MID
                             "<Peer address=\"10.200.0.2\"/>" TAIL;
    ck_assert_int_eq(amigo_link_guard_check_ns(veth, 1, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_link_guard_check_ns(veth_addr, 1, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_link_guard_check_ns(veth, 0, NULL), AMIGO_ERR_PARAM);      /* not in a netns */
    ck_assert_int_eq(amigo_link_guard_check_ns(veth_addr, 0, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_guard_check_ns(public_peer, 1, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_guard_check_ns(mc_on, 1, NULL), AMIGO_ERR_PARAM);
    /* this test runs in the initial namespace (ctest does not create one) */
    ck_assert_int_eq(amigo_link_in_test_netns(), 0);
}
END_TEST

START_TEST(resolve_files_and_lists)
{
    char buf[AMIGO_LINK_CONFIG_MAX];
    char path[] = "/tmp/amigo_guard_XXXXXX";
    int fd = mkstemp(path);
    ck_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(good[0], f);
    fclose(f);
    char uri[600];
    snprintf(uri, sizeof uri, "file://%s", path);
    ck_assert_int_eq(amigo_link_config_resolve(uri, buf, sizeof buf, NULL), AMIGO_OK);
    ck_assert_str_eq(buf, good[0]);
    ck_assert_int_eq(amigo_link_config_resolve(path, buf, sizeof buf, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_link_config_resolve(good[1], buf, sizeof buf, NULL), AMIGO_OK);
    ck_assert_str_eq(buf, good[1]);
    snprintf(uri, sizeof uri, "file://%s,file:///etc/other.xml", path);
    ck_assert_int_eq(amigo_link_config_resolve(uri, buf, sizeof buf, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_config_resolve("   ", buf, sizeof buf, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_config_resolve("/nonexistent/x.xml", buf, sizeof buf, NULL), AMIGO_ERR_IO);
    ck_assert_int_eq(amigo_link_config_resolve(path, buf, 10, NULL), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_link_config_resolve(good[0], buf, 10, NULL), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_link_config_resolve(NULL, buf, sizeof buf, NULL), AMIGO_ERR_NULL);
    remove(path);
}
END_TEST

START_TEST(create_refuses_without_guarded_config)
{
    amigo_link_params p = amigo_link_params_default();
    amigo_link *l = (amigo_link *)0x1;
    amigo_errbuf eb = {{0}};
    unsetenv("CYCLONEDDS_URI");
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "CYCLONEDDS_URI") != NULL);
    ck_assert_ptr_eq(l, (amigo_link *)0x1); /* untouched */
    setenv("CYCLONEDDS_URI", bad[5], 1); /* eth0 */
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "eth0") != NULL);
    setenv("CYCLONEDDS_URI", "file:///nonexistent/cyclone.xml", 1);
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    /* an explicit configuration is guarded too */
    p.config = bad[1];
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    ck_assert_ptr_eq(l, (amigo_link *)0x1);
    p.config = good[0];
    p.max_blocking_s = 0;
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    p = amigo_link_params_default();
    p.budget.budget_bps = -1;
    ck_assert_int_eq(amigo_link_create(&p, &l, &eb), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_link_create(NULL, &l, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_link_create(&p, NULL, &eb), AMIGO_ERR_NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("link_guard");
    TCase *tc = tcase_create("guard");
    tcase_add_test(tc, accepts_loopback_configurations);
    tcase_add_test(tc, refuses_non_loopback_configurations);
    tcase_add_test(tc, test_namespace_allows_veth_and_private_peers);
    tcase_add_test(tc, resolve_files_and_lists);
    tcase_add_test(tc, create_refuses_without_guarded_config);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
