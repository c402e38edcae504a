/**
 * @file link_watchdog.h
 * @brief The robot side of the link (paper: concept of operations; GUIDE.md 4, Astrobee's
 *        propulsion watchdog): a link watchdog that puts the robot in SAFE mode (thrusters off)
 *        when the mothership has not been heard for timeout_s and back to NOMINAL when it is heard
 *        again, and a command sequence set that drops duplicates (a reliable, transient-local
 *        command may be delivered again after a re-discovery) and tracks gaps.
 */
#ifndef AMIGO_SWARM_LINK_WATCHDOG_H
#define AMIGO_SWARM_LINK_WATCHDOG_H

#include <stdint.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_LINK_SEQ_MAX 65536 /**< command sequence numbers 1 .. AMIGO_LINK_SEQ_MAX - 1 */

/** Link modes. */
typedef enum amigo_link_mode { AMIGO_LINK_NOMINAL = 0, AMIGO_LINK_SAFE = 1 } amigo_link_mode;

/** Watchdog parameters. Validate with amigo_link_watchdog_params_validate(). */
typedef struct amigo_link_watchdog_params {
    double timeout_s; /**< [s] silence after which the robot goes SAFE, > 0 */
} amigo_link_watchdog_params;

/** Watchdog state. */
typedef struct amigo_link_watchdog {
    amigo_link_mode mode;     /**< current mode (SAFE until the mothership is first heard) */
    int heard;                /**< [-] 1 once a heartbeat arrived */
    double last_heartbeat_s;  /**< [s] time of the last heartbeat */
    double safe_since_s;      /**< [s] when the current SAFE period began */
    double safe_time_s;       /**< [s] total time in SAFE after the first heartbeat (closed periods) */
    double max_gap_s;         /**< [s] longest silence between heartbeats */
    uint32_t safe_events;     /**< [-] NOMINAL -> SAFE transitions */
} amigo_link_watchdog;

/** @return defaults: 1 s timeout. */
amigo_link_watchdog_params amigo_link_watchdog_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_link_watchdog_params_validate(const amigo_link_watchdog_params *p);
/** SAFE, nothing heard. @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_link_watchdog_init(const amigo_link_watchdog_params *p, amigo_link_watchdog *s);
/**
 * A heartbeat (any valid sample from the mothership) at @p t_s.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_RANGE (time going backwards).
 */
amigo_status amigo_link_watchdog_heartbeat(const amigo_link_watchdog_params *p, amigo_link_watchdog *s, double t_s);
/**
 * Evaluate at @p t_s. @param mode out (may be NULL)
 * @return AMIGO_OK; AMIGO_INFO_EVENT when the mode changed at this call; AMIGO_ERR_NULL,
 *         AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_RANGE (time before the last heartbeat).
 */
amigo_status amigo_link_watchdog_step(const amigo_link_watchdog_params *p, amigo_link_watchdog *s, double t_s,
                                      amigo_link_mode *mode);

/** Received command sequence numbers. */
typedef struct amigo_link_seqset {
    uint8_t seen[AMIGO_LINK_SEQ_MAX]; /**< 1 for received seq */
    uint32_t received;                /**< [-] distinct seq received */
    uint32_t last_contiguous;         /**< [-] highest seq with every seq before it received */
    uint32_t max_seq;                 /**< [-] highest seq received */
    uint32_t duplicates;              /**< [-] repeats dropped */
} amigo_link_seqset;

/** Empty set. @return AMIGO_OK, AMIGO_ERR_NULL. */
amigo_status amigo_link_seqset_init(amigo_link_seqset *s);
/**
 * Add seq. @param is_new out (may be NULL): 1 when first seen (act on it), 0 for a duplicate.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (seq 0 or >= AMIGO_LINK_SEQ_MAX).
 */
amigo_status amigo_link_seqset_add(amigo_link_seqset *s, uint32_t seq, int *is_new);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_LINK_WATCHDOG_H */
