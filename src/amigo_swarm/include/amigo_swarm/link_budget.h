/**
 * @file link_budget.h
 * @brief Per-robot link budget (paper: concept of operations -- a 256 kbit/s link through the
 *        inflatable): a token bucket that admits or refuses each sample, and a meter of the bytes
 *        sent over every sliding window of window_s seconds (the reported "max bytes/s per robot").
 *
 * Guarantee (our choice, documented): the bucket holds at most burst_bytes and refills at
 * budget_bps/8 - burst_bytes/window_s bytes per second, so the bytes admitted in ANY window of
 * window_s seconds never exceed budget_bps/8 * window_s (a plain bucket at the full rate would allow
 * rate + burst in a window). The meter is exact (a ring of the admitted samples of the last window).
 *
 * Bytes are what the caller counts per sample: the link adds an RTPS/UDP/IP overhead per sample
 * (link.h); discovery, heartbeats, acknowledgements and retransmissions are not metered.
 */
#ifndef AMIGO_SWARM_LINK_BUDGET_H
#define AMIGO_SWARM_LINK_BUDGET_H

#include <stddef.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_LINK_BUDGET_RING 2048 /**< samples remembered by the meter (per window) */

/** Budget parameters. Validate with amigo_link_budget_params_validate(). */
typedef struct amigo_link_budget_params {
    double budget_bps;   /**< [bit/s] link budget, > 0 (paper: 256 kbit/s) */
    double burst_bytes;  /**< [byte] bucket depth, > 0 and < budget_bps/8 * window_s */
    double window_s;     /**< [s] metering window, > 0 (1 s: "bytes per second") */
} amigo_link_budget_params;

/** Bucket and meter state of one robot's link. */
typedef struct amigo_link_budget {
    double tokens;          /**< [byte] tokens in the bucket */
    double t_last_s;        /**< [s] time of the last refill */
    int started;            /**< [-] 1 after the first call */
    double ring_t[AMIGO_LINK_BUDGET_RING]; /**< [s] times of the admitted samples in the window */
    double ring_b[AMIGO_LINK_BUDGET_RING]; /**< [byte] their sizes */
    size_t head, count;     /**< ring indices */
    double window_bytes;    /**< [byte] bytes admitted in the current window */
    double max_window_bytes;/**< [byte] largest window so far */
    double bytes_sent;      /**< [byte] total admitted */
    double bytes_refused;   /**< [byte] total refused */
    unsigned long n_sent;   /**< [-] samples admitted */
    unsigned long n_refused;/**< [-] samples refused */
} amigo_link_budget;

/** @return defaults: 256 kbit/s, 2048 byte burst, 1 s window. */
amigo_link_budget_params amigo_link_budget_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_link_budget_params_validate(const amigo_link_budget_params *p);

/** Full bucket, empty meter. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_link_budget_init(const amigo_link_budget_params *p, amigo_link_budget *s);

/**
 * Ask to send @p bytes at time @p t_s.
 * @param admitted out: 1 when admitted (tokens taken, metered), 0 when refused (nothing changes but the refusal counters)
 * @return AMIGO_OK (admitted or not), AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM,
 *         AMIGO_ERR_RANGE (bytes <= 0 or larger than the bucket: can never pass; time going backwards),
 *         AMIGO_ERR_CAPACITY (the meter's ring is full: more than AMIGO_LINK_BUDGET_RING samples per window).
 */
amigo_status amigo_link_budget_request(const amigo_link_budget_params *p, amigo_link_budget *s, double t_s,
                                       double bytes, int *admitted);

/** @return [byte/s] the largest bytes admitted in any window, divided by window_s (summary.json "link.max_bytes_per_s_per_robot"). */
double amigo_link_budget_max_bytes_per_s(const amigo_link_budget_params *p, const amigo_link_budget *s);

/** The link figures of a run (issue 8 item 6, summary.json "link"). */
typedef struct amigo_link_figures {
    double max_bytes_per_s_per_robot; /**< [byte/s] largest window total of any robot's link, either direction */
    unsigned long lost_commands;      /**< [-] commands sent and never received (sum over robots) */
} amigo_link_figures;

/**
 * Compute the link figures from the budgets of every metered link direction and per-robot command counts.
 * @param b                 n_budgets meters (mothership->robot and robot->mothership, any order)
 * @param commands_sent     n_robots distinct commands sent to each robot
 * @param commands_received n_robots distinct commands each robot received (received > sent is an error)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (received > sent).
 */
amigo_status amigo_link_figures_compute(const amigo_link_budget_params *p, const amigo_link_budget *b, size_t n_budgets,
                                        const unsigned long *commands_sent, const unsigned long *commands_received,
                                        size_t n_robots, amigo_link_figures *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_LINK_BUDGET_H */
