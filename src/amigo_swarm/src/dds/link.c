/* The swarm's Cyclone DDS link: topics, QoS, per-robot budget, guarded participant creation. */
#include "amigo_swarm/link.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "AmigoLink.h"

enum { T_CMD = 0, T_PLAN = 1, T_EST = 2, T_TEL = 3, T_N = 4 };

typedef struct queued {
    int topic; /* T_CMD or T_PLAN */
    size_t robot;
    double bytes;
    union { amigo_link_command c; amigo_link_plan p; } u;
} queued;

struct amigo_link {
    amigo_link_params p;
    dds_entity_t domain, participant;
    dds_entity_t topic[T_N], writer[T_N], reader[T_N];
    size_t n_robots;
    char robot[AMIGO_LINK_MAX_ROBOTS][AMIGO_LINK_NAME_LEN];
    amigo_link_budget budget[AMIGO_LINK_MAX_ROBOTS];
    unsigned long n_dropped[AMIGO_LINK_MAX_ROBOTS], n_queued[AMIGO_LINK_MAX_ROBOTS];
    queued q[AMIGO_LINK_QUEUE];
    size_t q_head, q_count;
    char config[AMIGO_LINK_CONFIG_MAX];
};

amigo_link_params amigo_link_params_default(void)
{
    amigo_link_params p;
    memset(&p, 0, sizeof p);
    p.config = NULL;
    p.domain_id = 0;
    p.budget = amigo_link_budget_params_default();
    p.overhead_bytes_per_sample = 84.0;
    p.max_blocking_s = 1.0;
    return p;
}

/* ---- sizes: XCDR upper bounds (8-byte alignment, + 4 encapsulation, + 4 DHEADER if appendable) ---- */
static size_t al(size_t pos, size_t a) { return (pos + a - 1) / a * a; }
static size_t str_sz(size_t pos, const char *s) { return al(pos, 4) + 4 + strnlen(s, AMIGO_LINK_NAME_LEN - 1) + 1; }

double amigo_link_command_bytes(const amigo_link_params *p, const amigo_link_command *c)
{
    size_t n = str_sz(0, c->robot);
    n = al(n, 4) + 4;      /* seq */
    n = al(n, 2) + 2;      /* kind */
    n = al(n, 8) + 8;      /* stamp */
    n = al(n, 8) + 24;     /* target */
    return (double)(n + 4) + p->overhead_bytes_per_sample;
}

double amigo_link_plan_bytes(const amigo_link_params *p, const amigo_link_plan *pl)
{
    size_t n = 4 + str_sz(4, pl->robot) - 4; /* DHEADER first */
    n = al(n, 4) + 4;
    n = al(n, 8) + 8;
    n = al(n, 4) + 4 + 2 * pl->n_sites;
    n = al(n, 4) + 4 + 4 * pl->n_sites;
    return (double)(n + 4) + p->overhead_bytes_per_sample;
}

double amigo_link_estimate_bytes(const amigo_link_params *p, const amigo_link_estimate *e)
{
    size_t n = str_sz(0, e->robot);
    n = al(n, 8) + 8 + 24 + 24 + 36 * 8 + 1;
    return (double)(n + 4) + p->overhead_bytes_per_sample;
}

double amigo_link_telemetry_bytes(const amigo_link_params *p, const amigo_link_telemetry *t)
{
    size_t n = str_sz(0, t->robot);
    n = al(n, 4) + 4;
    n = al(n, 8) + 8 + 24 + 24;
    n = al(n, 2) + 2;
    n = al(n, 4) + 12;
    return (double)(n + 4) + p->overhead_bytes_per_sample;
}

/* ---- creation ---- */
static dds_qos_t *qos_for(int topic, double max_blocking_s)
{
    dds_qos_t *q = dds_create_qos();
    if (q == NULL) return NULL;
    if (topic == T_CMD || topic == T_PLAN) {
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, (dds_duration_t)(max_blocking_s * 1e9));
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
        if (topic == T_CMD) dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
        else dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    } else {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    }
    /* a participant never hears its own samples: matches and counts are remote-only */
    dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
    return q;
}

static const char *topic_name[T_N] = {"amigo/command", "amigo/plan", "amigo/estimate", "amigo/telemetry"};
static const dds_topic_descriptor_t *topic_desc[T_N] = {&amigo_link_Command_desc, &amigo_link_Plan_desc,
                                                       &amigo_link_Estimate_desc, &amigo_link_Telemetry_desc};

void amigo_link_destroy(amigo_link *l)
{
    if (l == NULL) return;
    if (l->participant > 0) dds_delete(l->participant);
    if (l->domain > 0) dds_delete(l->domain);
    free(l);
}

amigo_status amigo_link_create(const amigo_link_params *p, amigo_link **out, amigo_errbuf *eb)
{
    if (p == NULL || out == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_NULL, "NULL argument");
    amigo_status st = amigo_link_budget_params_validate(&p->budget);
    if (st != AMIGO_OK) return amigo_errbuf_set(eb, st, "invalid link budget parameters");
    if (!(p->overhead_bytes_per_sample >= 0.0 && isfinite(p->overhead_bytes_per_sample)) ||
        !(p->max_blocking_s > 0.0 && isfinite(p->max_blocking_s)) || p->domain_id > 230)
        return amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "invalid link parameters");
    const char *cfg = p->config;
    if (cfg == NULL) cfg = getenv("CYCLONEDDS_URI");
    if (cfg == NULL || cfg[0] == '\0')
        return amigo_errbuf_set(eb, AMIGO_ERR_PARAM,
                                "refusing to start DDS without a configuration: set CYCLONEDDS_URI (loopback or a "
                                "test namespace's veth, multicast off, unicast peers) or pass one explicitly");
    amigo_link *l = calloc(1, sizeof *l);
    if (l == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_NOMEM, "out of memory");
    l->p = *p;
    l->p.config = NULL;
    if ((st = amigo_link_config_resolve(cfg, l->config, sizeof l->config, eb)) != AMIGO_OK) {
        free(l);
        return st == AMIGO_ERR_IO || st == AMIGO_ERR_CAPACITY ? AMIGO_ERR_PARAM : st;
    }
    if ((st = amigo_link_guard_check(l->config, eb)) != AMIGO_OK) {
        free(l);
        return st;
    }
    l->domain = dds_create_domain((dds_domainid_t)p->domain_id, l->config);
    if (l->domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
        l->domain = 0; /* this process already created the domain (with its own, guarded, configuration) */
    } else if (l->domain < 0) {
        amigo_errbuf_set(eb, AMIGO_ERR_IO, "dds_create_domain: %s", dds_strretcode(l->domain));
        l->domain = 0;
        amigo_link_destroy(l);
        return AMIGO_ERR_IO;
    }
    l->participant = dds_create_participant((dds_domainid_t)p->domain_id, NULL, NULL);
    if (l->participant < 0) {
        amigo_errbuf_set(eb, AMIGO_ERR_IO, "dds_create_participant: %s (security or configuration)",
                         dds_strretcode(l->participant));
        l->participant = 0;
        amigo_link_destroy(l);
        return AMIGO_ERR_IO;
    }
    for (int t = 0; t < T_N; ++t) {
        dds_qos_t *q = qos_for(t, p->max_blocking_s);
        if (q == NULL) {
            amigo_link_destroy(l);
            return amigo_errbuf_set(eb, AMIGO_ERR_NOMEM, "dds_create_qos");
        }
        l->topic[t] = dds_create_topic(l->participant, topic_desc[t], topic_name[t], q, NULL);
        if (l->topic[t] > 0) l->writer[t] = dds_create_writer(l->participant, l->topic[t], q, NULL);
        if (l->topic[t] > 0) l->reader[t] = dds_create_reader(l->participant, l->topic[t], q, NULL);
        dds_delete_qos(q);
        if (l->topic[t] < 0 || l->writer[t] < 0 || l->reader[t] < 0) {
            dds_return_t rc = l->topic[t] < 0 ? l->topic[t] : (l->writer[t] < 0 ? l->writer[t] : l->reader[t]);
            amigo_errbuf_set(eb, AMIGO_ERR_IO, "creating %s: %s (access control?)", topic_name[t], dds_strretcode(rc));
            amigo_link_destroy(l);
            return AMIGO_ERR_IO;
        }
    }
    *out = l;
    return AMIGO_OK;
}

/* ---- budget ---- */
static amigo_status robot_index(amigo_link *l, const char *name, size_t *idx)
{
    for (size_t i = 0; i < l->n_robots; ++i)
        if (strncmp(l->robot[i], name, AMIGO_LINK_NAME_LEN) == 0) { *idx = i; return AMIGO_OK; }
    if (l->n_robots == AMIGO_LINK_MAX_ROBOTS) return AMIGO_ERR_CAPACITY;
    size_t i = l->n_robots++;
    snprintf(l->robot[i], AMIGO_LINK_NAME_LEN, "%s", name);
    amigo_link_budget_init(&l->p.budget, &l->budget[i]);
    l->n_dropped[i] = 0;
    l->n_queued[i] = 0;
    *idx = i;
    return AMIGO_OK;
}

static void to_idl_cmd(const amigo_link_command *c, amigo_link_Command *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->robot, sizeof s->robot, "%s", c->robot);
    s->seq = c->seq;
    s->kind = c->kind;
    s->stamp_s = c->stamp_s;
    memcpy(s->target_A_m, c->target_A_m, sizeof s->target_A_m);
}

static amigo_status write_cmd(amigo_link *l, const amigo_link_command *c)
{
    amigo_link_Command s;
    to_idl_cmd(c, &s);
    return dds_write(l->writer[T_CMD], &s) < 0 ? AMIGO_ERR_IO : AMIGO_OK;
}

static amigo_status write_plan(amigo_link *l, const amigo_link_plan *pl)
{
    amigo_link_Plan s;
    uint16_t sites[AMIGO_LINK_MAX_SITES];
    int32_t slots[AMIGO_LINK_MAX_SITES];
    memset(&s, 0, sizeof s);
    snprintf(s.robot, sizeof s.robot, "%s", pl->robot);
    s.revision = pl->revision;
    s.stamp_s = pl->stamp_s;
    memcpy(sites, pl->sites, pl->n_sites * sizeof sites[0]);
    memcpy(slots, pl->slots, pl->n_sites * sizeof slots[0]);
    s.sites._length = s.sites._maximum = (uint32_t)pl->n_sites;
    s.sites._buffer = sites;
    s.sites._release = false;
    s.slots._length = s.slots._maximum = (uint32_t)pl->n_sites;
    s.slots._buffer = slots;
    s.slots._release = false;
    return dds_write(l->writer[T_PLAN], &s) < 0 ? AMIGO_ERR_IO : AMIGO_OK;
}

static amigo_status write_queued(amigo_link *l, const queued *q)
{
    return q->topic == T_CMD ? write_cmd(l, &q->u.c) : write_plan(l, &q->u.p);
}

amigo_status amigo_link_pump(amigo_link *l, double now_s, size_t *n_sent)
{
    if (l == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(now_s)) return AMIGO_ERR_NONFINITE;
    size_t sent = 0;
    while (l->q_count > 0) {
        queued *q = &l->q[l->q_head];
        int adm = 0;
        amigo_status st = amigo_link_budget_request(&l->p.budget, &l->budget[q->robot], now_s, q->bytes, &adm);
        if (st < 0) return st;
        if (!adm) break;
        if ((st = write_queued(l, q)) != AMIGO_OK) return st;
        l->q_head = (l->q_head + 1) % AMIGO_LINK_QUEUE;
        l->q_count--;
        ++sent;
    }
    if (n_sent) *n_sent = sent;
    return AMIGO_OK;
}

size_t amigo_link_queued(const amigo_link *l) { return l ? l->q_count : 0; }

static amigo_status send_reliable(amigo_link *l, int topic, const char *robot, const void *sample, double bytes,
                                  double now_s)
{
    size_t r;
    amigo_status st = robot_index(l, robot, &r);
    if (st != AMIGO_OK) return st;
    /* keep order: flush what waits first */
    if ((st = amigo_link_pump(l, now_s, NULL)) != AMIGO_OK) return st;
    int adm = 0;
    if (l->q_count == 0) {
        if ((st = amigo_link_budget_request(&l->p.budget, &l->budget[r], now_s, bytes, &adm)) < 0) return st;
        if (adm) return topic == T_CMD ? write_cmd(l, sample) : write_plan(l, sample);
    }
    if (l->q_count == AMIGO_LINK_QUEUE) return AMIGO_ERR_CAPACITY;
    queued *q = &l->q[(l->q_head + l->q_count) % AMIGO_LINK_QUEUE];
    q->topic = topic;
    q->robot = r;
    q->bytes = bytes;
    if (topic == T_CMD) q->u.c = *(const amigo_link_command *)sample;
    else q->u.p = *(const amigo_link_plan *)sample;
    l->q_count++;
    l->n_queued[r]++;
    return AMIGO_INFO_SATURATED;
}

amigo_status amigo_link_send_command(amigo_link *l, const amigo_link_command *c, double now_s)
{
    if (l == NULL || c == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(now_s) || !isfinite(c->stamp_s) || !isfinite(c->target_A_m[0]) || !isfinite(c->target_A_m[1]) ||
        !isfinite(c->target_A_m[2]))
        return AMIGO_ERR_NONFINITE;
    return send_reliable(l, T_CMD, c->robot, c, amigo_link_command_bytes(&l->p, c), now_s);
}

amigo_status amigo_link_send_plan(amigo_link *l, const amigo_link_plan *pl, double now_s)
{
    if (l == NULL || pl == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(now_s) || !isfinite(pl->stamp_s)) return AMIGO_ERR_NONFINITE;
    if (pl->n_sites > AMIGO_LINK_MAX_SITES) return AMIGO_ERR_RANGE;
    return send_reliable(l, T_PLAN, pl->robot, pl, amigo_link_plan_bytes(&l->p, pl), now_s);
}

static amigo_status send_best_effort(amigo_link *l, int topic, const char *robot, const void *idl, double bytes,
                                     double now_s)
{
    size_t r;
    amigo_status st = robot_index(l, robot, &r);
    if (st != AMIGO_OK) return st;
    int adm = 0;
    if ((st = amigo_link_budget_request(&l->p.budget, &l->budget[r], now_s, bytes, &adm)) < 0) return st;
    if (!adm) {
        l->n_dropped[r]++;
        return AMIGO_INFO_SATURATED;
    }
    return dds_write(l->writer[topic], idl) < 0 ? AMIGO_ERR_IO : AMIGO_OK;
}

amigo_status amigo_link_send_estimate(amigo_link *l, const amigo_link_estimate *e, double now_s)
{
    if (l == NULL || e == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(now_s) || !isfinite(e->stamp_s)) return AMIGO_ERR_NONFINITE;
    amigo_link_Estimate s;
    memset(&s, 0, sizeof s);
    snprintf(s.robot, sizeof s.robot, "%s", e->robot);
    s.stamp_s = e->stamp_s;
    memcpy(s.r_RA_A_m, e->r_RA_A_m, sizeof s.r_RA_A_m);
    memcpy(s.v_RA_A_mps, e->v_RA_A_mps, sizeof s.v_RA_A_mps);
    memcpy(s.P, e->P, sizeof s.P);
    s.visible = e->visible != 0;
    return send_best_effort(l, T_EST, e->robot, &s, amigo_link_estimate_bytes(&l->p, e), now_s);
}

amigo_status amigo_link_send_telemetry(amigo_link *l, const amigo_link_telemetry *t, double now_s)
{
    if (l == NULL || t == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(now_s) || !isfinite(t->stamp_s)) return AMIGO_ERR_NONFINITE;
    amigo_link_Telemetry s;
    memset(&s, 0, sizeof s);
    snprintf(s.robot, sizeof s.robot, "%s", t->robot);
    s.seq = t->seq;
    s.stamp_s = t->stamp_s;
    memcpy(s.r_BA_A_m, t->r_BA_A_m, sizeof s.r_BA_A_m);
    memcpy(s.v_BA_A_mps, t->v_BA_A_mps, sizeof s.v_BA_A_mps);
    s.mode = t->mode;
    s.last_command_seq = t->last_command_seq;
    s.commands_received = t->commands_received;
    s.safe_events = t->safe_events;
    return send_best_effort(l, T_TEL, t->robot, &s, amigo_link_telemetry_bytes(&l->p, t), now_s);
}

/* ---- receive ---- */
#define TAKE_BATCH 64

static amigo_status take_loop(amigo_link *l, int topic, void *out, size_t cap, size_t *n,
                              void (*conv)(const void *src, void *dst, size_t k))
{
    if (l == NULL || n == NULL || (cap > 0 && out == NULL)) return AMIGO_ERR_NULL;
    size_t got = 0;
    while (got < cap) {
        void *samples[TAKE_BATCH] = {NULL};
        dds_sample_info_t info[TAKE_BATCH];
        size_t want = cap - got < TAKE_BATCH ? cap - got : TAKE_BATCH;
        dds_return_t rc = dds_take(l->reader[topic], samples, info, want, (uint32_t)want);
        if (rc < 0) return AMIGO_ERR_IO;
        for (dds_return_t i = 0; i < rc; ++i)
            if (info[i].valid_data) conv(samples[i], out, got++);
        if (rc > 0) dds_return_loan(l->reader[topic], samples, rc);
        if ((size_t)rc < want) break;
    }
    *n = got;
    return AMIGO_OK;
}

static void conv_cmd(const void *src, void *dst, size_t k)
{
    const amigo_link_Command *s = src;
    amigo_link_command *d = (amigo_link_command *)dst + k;
    memset(d, 0, sizeof *d);
    snprintf(d->robot, sizeof d->robot, "%s", s->robot);
    d->seq = s->seq;
    d->kind = s->kind;
    d->stamp_s = s->stamp_s;
    memcpy(d->target_A_m, s->target_A_m, sizeof d->target_A_m);
}

static void conv_plan(const void *src, void *dst, size_t k)
{
    const amigo_link_Plan *s = src;
    amigo_link_plan *d = (amigo_link_plan *)dst + k;
    memset(d, 0, sizeof *d);
    snprintf(d->robot, sizeof d->robot, "%s", s->robot);
    d->revision = s->revision;
    d->stamp_s = s->stamp_s;
    size_t n = s->sites._length < s->slots._length ? s->sites._length : s->slots._length;
    if (n > AMIGO_LINK_MAX_SITES) n = AMIGO_LINK_MAX_SITES;
    d->n_sites = n;
    for (size_t i = 0; i < n; ++i) {
        d->sites[i] = s->sites._buffer[i];
        d->slots[i] = s->slots._buffer[i];
    }
}

static void conv_est(const void *src, void *dst, size_t k)
{
    const amigo_link_Estimate *s = src;
    amigo_link_estimate *d = (amigo_link_estimate *)dst + k;
    memset(d, 0, sizeof *d);
    snprintf(d->robot, sizeof d->robot, "%s", s->robot);
    d->stamp_s = s->stamp_s;
    memcpy(d->r_RA_A_m, s->r_RA_A_m, sizeof d->r_RA_A_m);
    memcpy(d->v_RA_A_mps, s->v_RA_A_mps, sizeof d->v_RA_A_mps);
    memcpy(d->P, s->P, sizeof d->P);
    d->visible = s->visible ? 1 : 0;
}

static void conv_tel(const void *src, void *dst, size_t k)
{
    const amigo_link_Telemetry *s = src;
    amigo_link_telemetry *d = (amigo_link_telemetry *)dst + k;
    memset(d, 0, sizeof *d);
    snprintf(d->robot, sizeof d->robot, "%s", s->robot);
    d->seq = s->seq;
    d->stamp_s = s->stamp_s;
    memcpy(d->r_BA_A_m, s->r_BA_A_m, sizeof d->r_BA_A_m);
    memcpy(d->v_BA_A_mps, s->v_BA_A_mps, sizeof d->v_BA_A_mps);
    d->mode = s->mode;
    d->last_command_seq = s->last_command_seq;
    d->commands_received = s->commands_received;
    d->safe_events = s->safe_events;
}

amigo_status amigo_link_take_commands(amigo_link *l, amigo_link_command *out, size_t cap, size_t *n)
{
    return take_loop(l, T_CMD, out, cap, n, conv_cmd);
}
amigo_status amigo_link_take_plans(amigo_link *l, amigo_link_plan *out, size_t cap, size_t *n)
{
    return take_loop(l, T_PLAN, out, cap, n, conv_plan);
}
amigo_status amigo_link_take_estimates(amigo_link *l, amigo_link_estimate *out, size_t cap, size_t *n)
{
    return take_loop(l, T_EST, out, cap, n, conv_est);
}
amigo_status amigo_link_take_telemetry(amigo_link *l, amigo_link_telemetry *out, size_t cap, size_t *n)
{
    return take_loop(l, T_TEL, out, cap, n, conv_tel);
}

amigo_status amigo_link_matched(amigo_link *l, int *command_readers, int *command_writers)
{
    if (l == NULL || command_readers == NULL || command_writers == NULL) return AMIGO_ERR_NULL;
    dds_publication_matched_status_t pm;
    dds_subscription_matched_status_t sm;
    if (dds_get_publication_matched_status(l->writer[T_CMD], &pm) < 0) return AMIGO_ERR_IO;
    if (dds_get_subscription_matched_status(l->reader[T_CMD], &sm) < 0) return AMIGO_ERR_IO;
    *command_readers = (int)pm.current_count; /* remote only: readers and writers ignore local peers */
    *command_writers = (int)sm.current_count;
    return AMIGO_OK;
}

amigo_status amigo_link_stats(const amigo_link *l, amigo_link_robot_stats *out, size_t cap, size_t *n)
{
    if (l == NULL || n == NULL || (cap > 0 && out == NULL)) return AMIGO_ERR_NULL;
    size_t k = 0;
    for (; k < l->n_robots && k < cap; ++k) {
        memset(&out[k], 0, sizeof out[k]);
        snprintf(out[k].robot, sizeof out[k].robot, "%s", l->robot[k]);
        out[k].bytes_sent = l->budget[k].bytes_sent;
        out[k].max_bytes_per_s = amigo_link_budget_max_bytes_per_s(&l->p.budget, &l->budget[k]);
        out[k].n_sent = l->budget[k].n_sent;
        out[k].n_dropped = l->n_dropped[k];
        out[k].n_queued = l->n_queued[k];
    }
    *n = k;
    return AMIGO_OK;
}
