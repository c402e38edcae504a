/**
 * @file link.h
 * @brief The swarm's DDS link (paper: concept of operations -- robots and mothership are separate
 *        hosts talking through a 256 kbit/s link): Cyclone DDS topics for commands, plans, tracking
 *        estimates and telemetry (types in idl/AmigoLink.idl, compiled by idlc), QoS per topic, the
 *        per-robot budget of link_budget.h, and the network guard.
 *
 * This header does not include DDS headers (the library amigo_swarm_dds does); the swarm core
 * does not depend on it.
 *
 * QoS per topic:
 *   Command   reliable, transient-local, keep-all    (no command is lost; a cut link is healed by
 *                                                     retransmission, a re-discovery by durability)
 *   Plan      reliable, transient-local, keep-last 1 per robot
 *   Estimate  best effort, volatile, keep-last 1     (stale estimates are useless)
 *   Telemetry best effort, volatile, keep-last 1
 *
 * Budget: each sender meters, per robot, the bytes it sends (CDR payload upper bound + a fixed
 * per-sample RTPS/UDP/IP overhead). A best-effort sample over budget is dropped; a reliable one is
 * queued and sent by amigo_link_pump() when the bucket allows, in order.
 *
 * Guard (GUIDE.md 6, never on the real network): amigo_link_create() refuses to create a
 * participant unless the configuration -- params.config, else $CYCLONEDDS_URI -- is present and
 * passes amigo_link_guard_check(): multicast off, interfaces and unicast peers on loopback, or on
 * private addresses only when the process runs in a test-created network namespace (a named
 * namespace amigo_* with a veth pair, see amigo_link_in_test_netns()).
 */
#ifndef AMIGO_SWARM_LINK_H
#define AMIGO_SWARM_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/status.h"
#include "amigo_swarm/link_budget.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_LINK_NAME_LEN 32    /**< robot name buffer (31 characters + NUL, as the IDL's string<31>) */
#define AMIGO_LINK_MAX_SITES 128  /**< sites in a plan (IDL MAX_SITES) */
#define AMIGO_LINK_MAX_ROBOTS 32  /**< robots metered by one link */
#define AMIGO_LINK_QUEUE 512      /**< reliable samples waiting for budget */
#define AMIGO_LINK_CONFIG_MAX 65536 /**< largest configuration text accepted [byte] */

/** Command kinds (amigo_link_command.kind). */
enum { AMIGO_LINK_CMD_HOP = 0, AMIGO_LINK_CMD_HOLD = 1, AMIGO_LINK_CMD_SAFE = 2, AMIGO_LINK_CMD_RESUME = 3 };
/** Robot modes (amigo_link_telemetry.mode). */
enum { AMIGO_LINK_MODE_NOMINAL = 0, AMIGO_LINK_MODE_SAFE = 1 };

/** Mothership -> robot command (IDL amigo_link::Command). */
typedef struct amigo_link_command {
    char robot[AMIGO_LINK_NAME_LEN]; /**< addressed robot */
    uint32_t seq;                    /**< [-] per-robot sequence number from 1 */
    uint16_t kind;                   /**< [-] AMIGO_LINK_CMD_* */
    double stamp_s;                  /**< [s] sender time */
    double target_A_m[3];            /**< [m] hop target, asteroid_fixed */
} amigo_link_command;

/** Mothership -> robot plan (IDL amigo_link::Plan). */
typedef struct amigo_link_plan {
    char robot[AMIGO_LINK_NAME_LEN];
    uint32_t revision;                       /**< [-] */
    double stamp_s;                          /**< [s] */
    size_t n_sites;                          /**< [-] entries used */
    uint16_t sites[AMIGO_LINK_MAX_SITES];    /**< [-] site indices in visiting order */
    int32_t slots[AMIGO_LINK_MAX_SITES];     /**< [-] landing slots */
} amigo_link_plan;

/** Mothership -> robot tracking estimate (IDL amigo_link::Estimate). */
typedef struct amigo_link_estimate {
    char robot[AMIGO_LINK_NAME_LEN];
    double stamp_s;          /**< [s] */
    double r_RA_A_m[3];      /**< [m] asteroid_fixed */
    double v_RA_A_mps[3];    /**< [m/s] relative to asteroid_fixed */
    double P[36];            /**< covariance, row-major 6x6 */
    int visible;             /**< [-] */
} amigo_link_estimate;

/** Robot -> mothership telemetry (IDL amigo_link::Telemetry). */
typedef struct amigo_link_telemetry {
    char robot[AMIGO_LINK_NAME_LEN];
    uint32_t seq;                 /**< [-] */
    double stamp_s;               /**< [s] */
    double r_BA_A_m[3];           /**< [m] asteroid_fixed */
    double v_BA_A_mps[3];         /**< [m/s] relative to asteroid_fixed */
    uint16_t mode;                /**< [-] AMIGO_LINK_MODE_* */
    uint32_t last_command_seq;    /**< [-] highest seq received with no gap before it */
    uint32_t commands_received;   /**< [-] distinct commands */
    uint32_t safe_events;         /**< [-] watchdog entries into safe mode */
} amigo_link_telemetry;

/** Link parameters. Start from amigo_link_params_default(). */
typedef struct amigo_link_params {
    const char *config;              /**< Cyclone DDS configuration (XML text, file://path or a path); NULL = $CYCLONEDDS_URI */
    uint32_t domain_id;              /**< [-] DDS domain, 0..230 */
    amigo_link_budget_params budget; /**< per-robot budget */
    double overhead_bytes_per_sample;/**< [byte] RTPS header 20 + INFO_TS 12 + DATA 24 + UDP 8 + IPv4 20 = 84 */
    double max_blocking_s;           /**< [s] reliable writers' max blocking time, > 0 */
} amigo_link_params;

/** Link statistics of one robot, as metered by this endpoint. */
typedef struct amigo_link_robot_stats {
    char robot[AMIGO_LINK_NAME_LEN];
    double bytes_sent;         /**< [byte] admitted by the budget and written */
    double max_bytes_per_s;    /**< [byte/s] largest 1-window total (summary.json link.max_bytes_per_s_per_robot) */
    unsigned long n_sent;      /**< [-] samples written */
    unsigned long n_dropped;   /**< [-] best-effort samples dropped over budget */
    unsigned long n_queued;    /**< [-] reliable samples that had to wait for budget */
} amigo_link_robot_stats;

/** Opaque link: a DDS domain, participant, topics, readers and writers (third-party resources). */
typedef struct amigo_link amigo_link;

/** @return defaults: config NULL ($CYCLONEDDS_URI), domain 0, 256 kbit/s, 84 byte overhead, 1 s blocking. */
amigo_link_params amigo_link_params_default(void);

/**
 * The network guard on a configuration TEXT (XML). Passes when: every <AllowMulticast> is false and
 * there is one; at least one interface is named (<NetworkInterface name|address>, or the older
 * <NetworkInterfaceAddress>), none with autodetermine="true"; at least one <Peer address>; every
 * interface is loopback ("lo", 127.x.x.x, localhost) and every peer is 127.x.x.x / localhost --
 * except that, when the process runs in a test-created network namespace (amigo_link_in_test_netns()),
 * interfaces may be any named interface and peers private IPv4 addresses
 * (10/8, 172.16/12, 192.168/16). Network partitions (addresses of their own) are refused. XML
 * comments are ignored.
 * @param eb out (may be NULL): why a configuration was refused
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (refused).
 */
amigo_status amigo_link_guard_check(const char *config_xml, amigo_errbuf *eb);

/** Same as amigo_link_guard_check() with the namespace condition given (for tests). */
amigo_status amigo_link_guard_check_ns(const char *config_xml, int in_test_netns, amigo_errbuf *eb);

/**
 * @return 1 when this process runs in a test-created network namespace -- a named namespace
 *         /run/netns/amigo* (`ip netns add amigo_...`, as the multi-host test does) -- 0 otherwise.
 */
int amigo_link_in_test_netns(void);

/**
 * Resolve a configuration (XML text starting with '<', "file://path", or a plain path) into text.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (empty, or a list of several configurations),
 *         AMIGO_ERR_IO, AMIGO_ERR_CAPACITY (longer than @p cap - 1).
 */
amigo_status amigo_link_config_resolve(const char *config, char *buf, size_t cap, amigo_errbuf *eb);

/**
 * Create the link: resolve and guard the configuration, create the DDS domain with it, the
 * participant, the four topics, a reader and a writer on each. A second link of the same process
 * on the same domain shares the domain (and the first link's configuration, guarded when it was made).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM (no configuration or refused by the guard;
 *         detail in @p eb), AMIGO_ERR_IO (DDS failed), AMIGO_ERR_NOMEM.
 */
amigo_status amigo_link_create(const amigo_link_params *p, amigo_link **out, amigo_errbuf *eb);
/** Delete every DDS entity of the link (NULL-safe). */
void amigo_link_destroy(amigo_link *l);

/**
 * Send a command (reliable). @return AMIGO_OK written; AMIGO_INFO_SATURATED queued for budget
 * (sent by amigo_link_pump()); AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_CAPACITY (queue or
 * robot table full), AMIGO_ERR_IO (DDS write failed).
 */
amigo_status amigo_link_send_command(amigo_link *l, const amigo_link_command *c, double now_s);
/** Send a plan (reliable). Returns as amigo_link_send_command(); AMIGO_ERR_RANGE when n_sites > AMIGO_LINK_MAX_SITES. */
amigo_status amigo_link_send_plan(amigo_link *l, const amigo_link_plan *pl, double now_s);
/** Send an estimate (best effort). @return AMIGO_OK written; AMIGO_INFO_SATURATED dropped over budget; errors as above. */
amigo_status amigo_link_send_estimate(amigo_link *l, const amigo_link_estimate *e, double now_s);
/** Send telemetry (best effort). Returns as amigo_link_send_estimate(). */
amigo_status amigo_link_send_telemetry(amigo_link *l, const amigo_link_telemetry *t, double now_s);
/** Write queued reliable samples the budget now allows (in order). @param n_sent out (may be NULL). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO. */
amigo_status amigo_link_pump(amigo_link *l, double now_s, size_t *n_sent);
/** Reliable samples still waiting for budget. */
size_t amigo_link_queued(const amigo_link *l);

/** Take received commands (at most @p cap). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO. */
amigo_status amigo_link_take_commands(amigo_link *l, amigo_link_command *out, size_t cap, size_t *n);
/** Take received plans. */
amigo_status amigo_link_take_plans(amigo_link *l, amigo_link_plan *out, size_t cap, size_t *n);
/** Take received estimates. */
amigo_status amigo_link_take_estimates(amigo_link *l, amigo_link_estimate *out, size_t cap, size_t *n);
/** Take received telemetry. */
amigo_status amigo_link_take_telemetry(amigo_link *l, amigo_link_telemetry *out, size_t cap, size_t *n);

/**
 * Remote endpoints matched: the number of remote readers matched by this link's command writer and
 * of remote writers matched by its command reader (discovery progress; 0 against an unauthenticated peer).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO.
 */
amigo_status amigo_link_matched(amigo_link *l, int *command_readers, int *command_writers);

/** Statistics per metered robot. @param n out: robots filled (<= cap). @return AMIGO_OK, AMIGO_ERR_NULL. */
amigo_status amigo_link_stats(const amigo_link *l, amigo_link_robot_stats *out, size_t cap, size_t *n);

/** CDR upper bound + overhead of each sample kind [byte] (what the budget charges). */
double amigo_link_command_bytes(const amigo_link_params *p, const amigo_link_command *c);
/** @copydoc amigo_link_command_bytes */
double amigo_link_plan_bytes(const amigo_link_params *p, const amigo_link_plan *pl);
/** @copydoc amigo_link_command_bytes */
double amigo_link_estimate_bytes(const amigo_link_params *p, const amigo_link_estimate *e);
/** @copydoc amigo_link_command_bytes */
double amigo_link_telemetry_bytes(const amigo_link_params *p, const amigo_link_telemetry *t);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_LINK_H */
