/* Robot side of the link: watchdog to SAFE on silence, duplicate-free command sequence set. */
#include "amigo_swarm/link_watchdog.h"

#include <math.h>
#include <string.h>

amigo_link_watchdog_params amigo_link_watchdog_params_default(void)
{
    amigo_link_watchdog_params p;
    p.timeout_s = 1.0;
    return p;
}

amigo_status amigo_link_watchdog_params_validate(const amigo_link_watchdog_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(p->timeout_s > 0.0 && isfinite(p->timeout_s))) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_link_watchdog_init(const amigo_link_watchdog_params *p, amigo_link_watchdog *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_link_watchdog_params_validate(p);
    if (st != AMIGO_OK) return st;
    memset(s, 0, sizeof *s);
    s->mode = AMIGO_LINK_SAFE;
    return AMIGO_OK;
}

amigo_status amigo_link_watchdog_heartbeat(const amigo_link_watchdog_params *p, amigo_link_watchdog *s, double t_s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    if (s->heard && t_s < s->last_heartbeat_s) return AMIGO_ERR_RANGE;
    if (s->heard && t_s - s->last_heartbeat_s > s->max_gap_s) s->max_gap_s = t_s - s->last_heartbeat_s;
    s->heard = 1;
    s->last_heartbeat_s = t_s;
    return AMIGO_OK;
}

amigo_status amigo_link_watchdog_step(const amigo_link_watchdog_params *p, amigo_link_watchdog *s, double t_s,
                                      amigo_link_mode *mode)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_link_watchdog_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (s->heard && t_s < s->last_heartbeat_s) return AMIGO_ERR_RANGE;
    amigo_status out = AMIGO_OK;
    int fresh = s->heard && t_s - s->last_heartbeat_s <= p->timeout_s;
    if (s->mode == AMIGO_LINK_NOMINAL && !fresh) {
        s->mode = AMIGO_LINK_SAFE;
        s->safe_events++;
        s->safe_since_s = t_s;
        out = AMIGO_INFO_EVENT;
    } else if (s->mode == AMIGO_LINK_SAFE && fresh) {
        if (s->safe_events > 0) s->safe_time_s += t_s - s->safe_since_s;
        s->mode = AMIGO_LINK_NOMINAL;
        out = AMIGO_INFO_EVENT;
    }
    if (mode) *mode = s->mode;
    return out;
}

amigo_status amigo_link_seqset_init(amigo_link_seqset *s)
{
    if (s == NULL) return AMIGO_ERR_NULL;
    memset(s, 0, sizeof *s);
    return AMIGO_OK;
}

amigo_status amigo_link_seqset_add(amigo_link_seqset *s, uint32_t seq, int *is_new)
{
    if (s == NULL) return AMIGO_ERR_NULL;
    if (seq == 0 || seq >= AMIGO_LINK_SEQ_MAX) return AMIGO_ERR_RANGE;
    if (s->seen[seq]) {
        s->duplicates++;
        if (is_new) *is_new = 0;
        return AMIGO_OK;
    }
    s->seen[seq] = 1;
    s->received++;
    if (seq > s->max_seq) s->max_seq = seq;
    while (s->last_contiguous + 1 < AMIGO_LINK_SEQ_MAX && s->seen[s->last_contiguous + 1]) s->last_contiguous++;
    if (is_new) *is_new = 1;
    return AMIGO_OK;
}
