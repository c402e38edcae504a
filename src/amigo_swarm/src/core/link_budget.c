/* Per-robot link budget: window-safe token bucket and exact sliding-window meter. */
#include "amigo_swarm/link_budget.h"

#include <math.h>
#include <string.h>

amigo_link_budget_params amigo_link_budget_params_default(void)
{
    amigo_link_budget_params p;
    p.budget_bps = 256000.0;
    p.burst_bytes = 2048.0;
    p.window_s = 1.0;
    return p;
}

amigo_status amigo_link_budget_params_validate(const amigo_link_budget_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(p->budget_bps > 0.0 && isfinite(p->budget_bps))) return AMIGO_ERR_PARAM;
    if (!(p->window_s > 0.0 && isfinite(p->window_s))) return AMIGO_ERR_PARAM;
    if (!(p->burst_bytes > 0.0 && p->burst_bytes < p->budget_bps / 8.0 * p->window_s)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_link_budget_init(const amigo_link_budget_params *p, amigo_link_budget *s)
{
    if (p == NULL || s == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_link_budget_params_validate(p);
    if (st != AMIGO_OK) return st;
    memset(s, 0, sizeof *s);
    s->tokens = p->burst_bytes;
    return AMIGO_OK;
}

amigo_status amigo_link_budget_request(const amigo_link_budget_params *p, amigo_link_budget *s, double t_s,
                                       double bytes, int *admitted)
{
    if (p == NULL || s == NULL || admitted == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s) || !isfinite(bytes)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_link_budget_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (!(bytes > 0.0) || bytes > p->burst_bytes) return AMIGO_ERR_RANGE;
    if (s->started && t_s < s->t_last_s) return AMIGO_ERR_RANGE;
    const double rate = p->budget_bps / 8.0 - p->burst_bytes / p->window_s; /* > 0 by validation */
    double tokens = s->tokens;
    if (s->started) {
        tokens += rate * (t_s - s->t_last_s);
        if (tokens > p->burst_bytes) tokens = p->burst_bytes;
    }
    /* evict samples older than the window (a sample at t - window is outside: windows are half-open) */
    size_t head = s->head, count = s->count;
    double wb = s->window_bytes;
    while (count > 0) {
        size_t tail = (head + AMIGO_LINK_BUDGET_RING - count) % AMIGO_LINK_BUDGET_RING;
        if (s->ring_t[tail] > t_s - p->window_s) break;
        wb -= s->ring_b[tail];
        --count;
    }
    if (tokens < bytes) {
        s->tokens = tokens;
        s->t_last_s = t_s;
        s->started = 1;
        s->head = head;
        s->count = count;
        s->window_bytes = count ? wb : 0.0;
        s->n_refused++;
        s->bytes_refused += bytes;
        *admitted = 0;
        return AMIGO_OK;
    }
    if (count == AMIGO_LINK_BUDGET_RING) return AMIGO_ERR_CAPACITY;
    s->ring_t[head] = t_s;
    s->ring_b[head] = bytes;
    s->head = (head + 1) % AMIGO_LINK_BUDGET_RING;
    s->count = count + 1;
    s->window_bytes = (count ? wb : 0.0) + bytes;
    if (s->window_bytes > s->max_window_bytes) s->max_window_bytes = s->window_bytes;
    s->tokens = tokens - bytes;
    s->t_last_s = t_s;
    s->started = 1;
    s->n_sent++;
    s->bytes_sent += bytes;
    *admitted = 1;
    return AMIGO_OK;
}

double amigo_link_budget_max_bytes_per_s(const amigo_link_budget_params *p, const amigo_link_budget *s)
{
    if (p == NULL || s == NULL || !(p->window_s > 0.0)) return NAN;
    return s->max_window_bytes / p->window_s;
}

amigo_status amigo_link_figures_compute(const amigo_link_budget_params *p, const amigo_link_budget *b, size_t n_budgets,
                                        const unsigned long *commands_sent, const unsigned long *commands_received,
                                        size_t n_robots, amigo_link_figures *out)
{
    if (p == NULL || out == NULL || (n_budgets > 0 && b == NULL) ||
        (n_robots > 0 && (commands_sent == NULL || commands_received == NULL)))
        return AMIGO_ERR_NULL;
    amigo_status st = amigo_link_budget_params_validate(p);
    if (st != AMIGO_OK) return st;
    double mx = 0.0;
    for (size_t i = 0; i < n_budgets; ++i) {
        double v = amigo_link_budget_max_bytes_per_s(p, &b[i]);
        if (v > mx) mx = v;
    }
    unsigned long lost = 0;
    for (size_t i = 0; i < n_robots; ++i) {
        if (commands_received[i] > commands_sent[i]) return AMIGO_ERR_RANGE;
        lost += commands_sent[i] - commands_received[i];
    }
    out->max_bytes_per_s_per_robot = mx;
    out->lost_commands = lost;
    return AMIGO_OK;
}
