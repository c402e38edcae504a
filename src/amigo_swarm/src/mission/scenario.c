/* Scenario files (scenario.h): libyaml document tree, table-driven keys, defaults then validate. */
#include "amigo_swarm/scenario.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>
#include <yaml.h>

#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/vec.h"

#ifndef AMIGO_DATA_DIR
#define AMIGO_DATA_DIR "."
#endif

amigo_scenario_params amigo_scenario_params_default(void)
{
    amigo_scenario_params p;
    memset(&p, 0, sizeof p);
    amigo_contact_params c = amigo_contact_params_default();
    p.K_cube_npm = c.K_cube_npm;
    p.C_cube_nspm = c.C_cube_nspm;
    p.K_sphere_npm = c.K_sphere_npm;
    p.C_sphere_nspm = c.C_sphere_nspm;
    p.mu = c.mu;
    p.thrust_n = 30e-6;
    p.isp_s = 60.0;
    p.propellant_kg = 0.010;
    p.gains_file[0] = '\0';
    p.dt_s = 0.5;
    p.h_flight_s = 0.5;
    p.h_contact_s = 0.02;
    p.gravity_refresh_m = 0.5;
    p.t_max_s = 43200.0;
    p.dwell_s = 600.0;
    p.popup_apex_s = 300.0;
    p.tof_factor = 2.0;
    p.cone_rad = 0.7;
    p.max_hop_m = 80.0;
    p.escape_fraction = 0.7;
    p.site_tolerance_m = 5.0;
    p.max_correction_hops = 2;
    p.site_surface_tol_m = 5.0;
    p.upright_tilt_rad = 0.6;
    p.upright_ok_rad = 0.35;
    p.csv_every_s = 5.0;
    p.upright_mode = 0;
    p.navigation = AMIGO_SCENARIO_NAV_TRUTH;
    p.assignment_cost = AMIGO_SCENARIO_COST_DISTANCE;
    return p;
}

amigo_status amigo_scenario_default(amigo_scenario *sc)
{
    if (!sc) return AMIGO_ERR_NULL;
    memset(sc, 0, sizeof *sc);
    snprintf(sc->name, sizeof sc->name, "scenario");
    sc->seed = 1;
    sc->body.units = AMIGO_SHAPE_UNITS_KM;
    sc->params = amigo_scenario_params_default();
    sc->asmc = amigo_asmc_params_default();
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ key tables */

typedef enum { K_DOUBLE, K_INT, K_PATH, K_ENUM } key_type;
typedef struct {
    const char *name;
    key_type type;
    size_t offset;
} key_def;

#define PD(f) { #f, K_DOUBLE, offsetof(amigo_scenario_params, f) }
static const key_def PARAM_KEYS[] = {
    PD(K_cube_npm), PD(C_cube_nspm), PD(K_sphere_npm), PD(C_sphere_nspm), PD(mu),
    PD(thrust_n), PD(isp_s), PD(propellant_kg),
    { "gains_file", K_PATH, offsetof(amigo_scenario_params, gains_file) },
    PD(dt_s), PD(h_flight_s), PD(h_contact_s), PD(gravity_refresh_m), PD(t_max_s),
    PD(dwell_s), PD(popup_apex_s), PD(tof_factor), PD(cone_rad), PD(max_hop_m), PD(escape_fraction),
    PD(site_tolerance_m),
    { "max_correction_hops", K_INT, offsetof(amigo_scenario_params, max_correction_hops) },
    PD(site_surface_tol_m), PD(upright_tilt_rad), PD(upright_ok_rad), PD(csv_every_s),
    { "upright_mode", K_INT, offsetof(amigo_scenario_params, upright_mode) },
    { "navigation", K_ENUM, offsetof(amigo_scenario_params, navigation) },
    { "assignment_cost", K_ENUM, offsetof(amigo_scenario_params, assignment_cost) },
};

/* the words of the K_ENUM keys, in enum order (NULL-terminated) */
typedef struct {
    const char *key;
    const char *const *words;
    const char *expected;
} enum_def;
static const char *const NAV_WORDS[] = { "truth", "tracking", NULL };
static const char *const COST_WORDS[] = { "distance", "hop", NULL };
_Static_assert(sizeof(amigo_scenario_navigation) == sizeof(int) && sizeof(amigo_scenario_assignment_cost) == sizeof(int),
               "K_ENUM fields are stored as int");
static const enum_def ENUM_KEYS[] = {
    { "navigation", NAV_WORDS, "expected truth or tracking" },
    { "assignment_cost", COST_WORDS, "expected distance or hop" },
};
#undef PD
#define DD(f) { #f, K_DOUBLE, offsetof(amigo_scenario_dispersions, f) }
static const key_def DISP_KEYS[] = {
    DD(attitude_rad), DD(inertia_frac), DD(regolith_frac), DD(misalign_rad), DD(nozzle_fail_prob),
};
#undef DD

/* ------------------------------------------------------------------ validation */

static amigo_status bad(amigo_errbuf *e, const char *sect, const char *key, const char *what)
{
    return amigo_errbuf_set(e, AMIGO_ERR_PARAM, "%s: %s: %s", sect, key, what);
}

amigo_status amigo_scenario_validate(const amigo_scenario *sc, amigo_errbuf *e)
{
    if (!sc) return amigo_errbuf_set(e, AMIGO_ERR_NULL, "scenario is NULL");
    const amigo_scenario_params *p = &sc->params;
    const double *vals[] = { &p->K_cube_npm, &p->C_cube_nspm, &p->K_sphere_npm, &p->C_sphere_nspm, &p->mu,
                             &p->thrust_n, &p->isp_s, &p->propellant_kg, &p->dt_s, &p->h_flight_s,
                             &p->h_contact_s, &p->gravity_refresh_m, &p->t_max_s, &p->dwell_s, &p->popup_apex_s,
                             &p->tof_factor, &p->cone_rad, &p->max_hop_m, &p->escape_fraction,
                             &p->site_tolerance_m, &p->site_surface_tol_m, &p->upright_tilt_rad, &p->upright_ok_rad,
                             &p->csv_every_s };
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; ++i)
        if (!isfinite(*vals[i])) return bad(e, "params", "(a value)", "must be finite");
    if (!(p->K_cube_npm > 0)) return bad(e, "params", "K_cube_npm", "must be > 0");
    if (!(p->C_cube_nspm >= 0)) return bad(e, "params", "C_cube_nspm", "must be >= 0");
    if (!(p->K_sphere_npm > 0)) return bad(e, "params", "K_sphere_npm", "must be > 0");
    if (!(p->C_sphere_nspm >= 0)) return bad(e, "params", "C_sphere_nspm", "must be >= 0");
    if (!(p->mu >= 0)) return bad(e, "params", "mu", "must be >= 0");
    if (!(p->thrust_n > 0)) return bad(e, "params", "thrust_n", "must be > 0");
    if (!(p->isp_s > 0)) return bad(e, "params", "isp_s", "must be > 0");
    if (!(p->propellant_kg > 0)) return bad(e, "params", "propellant_kg", "must be > 0");
    if (!(p->dt_s > 0)) return bad(e, "params", "dt_s", "must be > 0");
    if (!(p->h_flight_s > 0 && p->h_flight_s <= p->dt_s)) return bad(e, "params", "h_flight_s", "must be in (0, dt_s]");
    if (!(p->h_contact_s > 0 && p->h_contact_s <= p->h_flight_s))
        return bad(e, "params", "h_contact_s", "must be in (0, h_flight_s]");
    if (!(p->gravity_refresh_m >= 0)) return bad(e, "params", "gravity_refresh_m", "must be >= 0");
    if (!(p->t_max_s > 0)) return bad(e, "params", "t_max_s", "must be > 0");
    if (!(p->dwell_s >= 0)) return bad(e, "params", "dwell_s", "must be >= 0");
    if (!(p->popup_apex_s > 0)) return bad(e, "params", "popup_apex_s", "must be > 0");
    if (!(p->tof_factor > 0.5)) return bad(e, "params", "tof_factor", "must be > 0.5");
    if (!(p->cone_rad > 0 && p->cone_rad < 0.5 * AMIGO_PI)) return bad(e, "params", "cone_rad", "must be in (0, pi/2)");
    if (!(p->max_hop_m > 0)) return bad(e, "params", "max_hop_m", "must be > 0");
    if (!(p->escape_fraction > 0 && p->escape_fraction <= 1))
        return bad(e, "params", "escape_fraction", "must be in (0, 1]");
    if (!(p->site_tolerance_m > 0)) return bad(e, "params", "site_tolerance_m", "must be > 0");
    if (p->max_correction_hops < 0 || p->max_correction_hops > 10)
        return bad(e, "params", "max_correction_hops", "must be in 0..10");
    if (!(p->site_surface_tol_m > 0)) return bad(e, "params", "site_surface_tol_m", "must be > 0");
    if (!(p->upright_tilt_rad > 0 && p->upright_tilt_rad < AMIGO_PI))
        return bad(e, "params", "upright_tilt_rad", "must be in (0, pi)");
    if (!(p->upright_ok_rad > 0 && p->upright_ok_rad <= p->upright_tilt_rad))
        return bad(e, "params", "upright_ok_rad", "must be in (0, upright_tilt_rad]");
    if (!(p->csv_every_s >= p->dt_s)) return bad(e, "params", "csv_every_s", "must be >= dt_s");
    if (p->upright_mode != 0 && p->upright_mode != 1) return bad(e, "params", "upright_mode", "must be 0 or 1");
    if (p->navigation != AMIGO_SCENARIO_NAV_TRUTH && p->navigation != AMIGO_SCENARIO_NAV_TRACKING)
        return bad(e, "params", "navigation", "must be truth or tracking");
    if (p->assignment_cost != AMIGO_SCENARIO_COST_DISTANCE && p->assignment_cost != AMIGO_SCENARIO_COST_HOP)
        return bad(e, "params", "assignment_cost", "must be distance or hop");
    const amigo_scenario_dispersions *d = &sc->disp;
    if (!(isfinite(d->attitude_rad) && d->attitude_rad >= 0)) return bad(e, "dispersions", "attitude_rad", "must be >= 0");
    if (!(d->inertia_frac >= 0 && d->inertia_frac <= 0.9)) return bad(e, "dispersions", "inertia_frac", "must be in [0, 0.9]");
    if (!(d->regolith_frac >= 0 && d->regolith_frac <= 0.9))
        return bad(e, "dispersions", "regolith_frac", "must be in [0, 0.9]");
    if (!(isfinite(d->misalign_rad) && d->misalign_rad >= 0)) return bad(e, "dispersions", "misalign_rad", "must be >= 0");
    if (!(d->nozzle_fail_prob >= 0 && d->nozzle_fail_prob <= 1))
        return bad(e, "dispersions", "nozzle_fail_prob", "must be in [0, 1]");
    if (sc->n_robots > AMIGO_SCENARIO_MAX_ROBOTS) return bad(e, "robots", "(count)", "too many robots");
    if (sc->n_robots > 0) {
        if (!(isfinite(sc->body.gm_m3s2) && sc->body.gm_m3s2 > 0)) return bad(e, "body", "gm_m3s2", "must be > 0");
        if (!(isfinite(sc->body.period_s) && sc->body.period_s > 0)) return bad(e, "body", "period_s", "must be > 0");
    }
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ YAML helpers */

typedef struct ctx {
    yaml_document_t doc;
    const char *file;
    char dir[AMIGO_SCENARIO_PATH_LEN];
    const char *data_dir;
    amigo_errbuf *err;
} ctx;

static int line_of(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 0; }

static amigo_status perr(ctx *c, const yaml_node_t *n, amigo_status s, const char *key, const char *what)
{
    return amigo_errbuf_set(c->err, s, "%s:%d: %s: %s", c->file, line_of(n), key, what);
}

static const char *scalar(const yaml_node_t *n)
{
    return (n && n->type == YAML_SCALAR_NODE) ? (const char *)n->data.scalar.value : NULL;
}

static amigo_status get_double(ctx *c, const yaml_node_t *n, const char *key, double *out)
{
    const char *s = scalar(n);
    if (!s || s[0] == '\0' || (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE))
        return perr(c, n, AMIGO_ERR_PARSE, key, s && s[0] ? "expected a number, got a quoted string"
                                                        : (s ? "missing value (expected a number)" : "expected a number"));
    if (strcmp(s, "~") == 0 || strcmp(s, "null") == 0) return perr(c, n, AMIGO_ERR_PARSE, key, "missing value (expected a number)");
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE) {
        char msg[160];
        snprintf(msg, sizeof msg, "expected a number, got '%.100s'", s);
        return perr(c, n, AMIGO_ERR_PARSE, key, msg);
    }
    if (!isfinite(x)) return perr(c, n, AMIGO_ERR_PARSE, key, "must be finite");
    *out = x;
    return AMIGO_OK;
}

static amigo_status get_int(ctx *c, const yaml_node_t *n, const char *key, int *out)
{
    double x;
    amigo_status st = get_double(c, n, key, &x);
    if (st < 0) return st;
    if (x != floor(x) || fabs(x) > 1e9) return perr(c, n, AMIGO_ERR_PARSE, key, "expected an integer");
    *out = (int)x;
    return AMIGO_OK;
}

static amigo_status get_bool(ctx *c, const yaml_node_t *n, const char *key, int *out)
{
    const char *s = scalar(n);
    if (s && (!strcasecmp(s, "true") || !strcasecmp(s, "yes") || !strcmp(s, "1"))) { *out = 1; return AMIGO_OK; }
    if (s && (!strcasecmp(s, "false") || !strcasecmp(s, "no") || !strcmp(s, "0"))) { *out = 0; return AMIGO_OK; }
    return perr(c, n, AMIGO_ERR_PARSE, key, "expected true or false");
}

static amigo_status get_string(ctx *c, const yaml_node_t *n, const char *key, char *out, size_t cap)
{
    const char *s = scalar(n);
    if (!s || s[0] == '\0' || strcmp(s, "~") == 0) return perr(c, n, AMIGO_ERR_PARSE, key, "expected a string");
    if (strlen(s) >= cap) return perr(c, n, AMIGO_ERR_PARSE, key, "string too long");
    memcpy(out, s, strlen(s) + 1);
    return AMIGO_OK;
}

/* one of the words of a K_ENUM key (ENUM_KEYS), stored as its index */
static amigo_status get_enum(ctx *c, const yaml_node_t *n, const char *key, const char *name, int *out)
{
    const char *s = scalar(n);
    for (size_t i = 0; i < sizeof ENUM_KEYS / sizeof ENUM_KEYS[0]; ++i) {
        if (strcmp(ENUM_KEYS[i].key, name) != 0) continue;
        for (int k = 0; s && ENUM_KEYS[i].words[k]; ++k)
            if (!strcmp(s, ENUM_KEYS[i].words[k])) { *out = k; return AMIGO_OK; }
        char msg[160];
        snprintf(msg, sizeof msg, "%s, got '%.60s'", ENUM_KEYS[i].expected, s ? s : "(not a scalar)");
        return perr(c, n, AMIGO_ERR_PARSE, key, msg);
    }
    return perr(c, n, AMIGO_ERR_PARSE, key, "internal: no word list");
}

static amigo_status get_vec3(ctx *c, const yaml_node_t *n, const char *key, double out[3])
{
    if (!n || n->type != YAML_SEQUENCE_NODE) return perr(c, n, AMIGO_ERR_PARSE, key, "expected [x, y, z]");
    yaml_node_item_t *it = n->data.sequence.items.start;
    size_t cnt = (size_t)(n->data.sequence.items.top - it);
    if (cnt != 3) return perr(c, n, AMIGO_ERR_PARSE, key, "expected [x, y, z] (3 numbers)");
    double v[3];
    for (size_t i = 0; i < 3; ++i) {
        amigo_status st = get_double(c, yaml_document_get_node(&c->doc, it[i]), key, &v[i]);
        if (st < 0) return st;
    }
    amigo_v3_copy(out, v);
    return AMIGO_OK;
}

/* sequence of [x,y,z] -> out (cap entries), lines */
static amigo_status get_points(ctx *c, const yaml_node_t *n, const char *key, size_t cap, double (*out)[3], int *lines,
                               size_t *count)
{
    if (!n || n->type != YAML_SEQUENCE_NODE) return perr(c, n, AMIGO_ERR_PARSE, key, "expected a list of [x, y, z]");
    yaml_node_item_t *it = n->data.sequence.items.start;
    size_t cnt = (size_t)(n->data.sequence.items.top - it);
    if (cnt > cap) {
        char msg[96];
        snprintf(msg, sizeof msg, "too many points (%zu > %zu)", cnt, cap);
        return perr(c, n, AMIGO_ERR_PARSE, key, msg);
    }
    for (size_t i = 0; i < cnt; ++i) {
        yaml_node_t *p = yaml_document_get_node(&c->doc, it[i]);
        amigo_status st = get_vec3(c, p, key, out[i]);
        if (st < 0) return st;
        lines[i] = line_of(p);
    }
    *count = cnt;
    return AMIGO_OK;
}

static int file_exists(const char *p) { return access(p, R_OK) == 0; }

/* resolve a relative path: scenario dir, data dir, data dir/../../.. (repository root) */
static amigo_status resolve(ctx *c, const yaml_node_t *n, const char *key, const char *rel, char *out, size_t cap)
{
    char cand[3][AMIGO_SCENARIO_PATH_LEN * 2 + 16];
    int nc = 0;
    if (rel[0] == '/') {
        snprintf(cand[nc++], sizeof cand[0], "%s", rel);
    } else {
        snprintf(cand[nc++], sizeof cand[0], "%s/%s", c->dir, rel);
        snprintf(cand[nc++], sizeof cand[0], "%s/%s", c->data_dir, rel);
        snprintf(cand[nc++], sizeof cand[0], "%s/../../../%s", c->data_dir, rel);
    }
    for (int i = 0; i < nc; ++i) {
        if (file_exists(cand[i])) {
            if (strlen(cand[i]) >= cap) return perr(c, n, AMIGO_ERR_PARSE, key, "path too long");
            memcpy(out, cand[i], strlen(cand[i]) + 1);
            return AMIGO_OK;
        }
    }
    char msg[AMIGO_SCENARIO_PATH_LEN + 96];
    snprintf(msg, sizeof msg, "file '%s' not found (looked in %s and %s)", rel, c->dir, c->data_dir);
    return perr(c, n, AMIGO_ERR_IO, key, msg);
}

/* Apply a table of keys to a mapping node. */
static amigo_status apply_table(ctx *c, const yaml_node_t *map, const char *sect, const key_def *tab, size_t ntab,
                                void *base)
{
    if (!map || map->type != YAML_MAPPING_NODE) return perr(c, map, AMIGO_ERR_PARSE, sect, "expected a mapping");
    for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; ++pr) {
        yaml_node_t *k = yaml_document_get_node(&c->doc, pr->key);
        yaml_node_t *v = yaml_document_get_node(&c->doc, pr->value);
        const char *ks = scalar(k);
        if (!ks) return perr(c, k, AMIGO_ERR_PARSE, sect, "keys must be plain strings");
        char full[160];
        snprintf(full, sizeof full, "%s.%s", sect, ks);
        size_t i = 0;
        for (; i < ntab; ++i)
            if (strcmp(tab[i].name, ks) == 0) break;
        if (i == ntab) return perr(c, k, AMIGO_ERR_PARSE, full, "unknown key");
        char *dst = (char *)base + tab[i].offset;
        amigo_status st;
        if (tab[i].type == K_DOUBLE) {
            st = get_double(c, v, full, (double *)(void *)dst);
        } else if (tab[i].type == K_INT) {
            st = get_int(c, v, full, (int *)(void *)dst);
        } else if (tab[i].type == K_ENUM) {
            int word = 0;
            st = get_enum(c, v, full, ks, &word);
            if (st >= 0) memcpy(dst, &word, sizeof word); /* int-sized: _Static_assert above */
        } else {
            char rel[AMIGO_SCENARIO_PATH_LEN];
            st = get_string(c, v, full, rel, sizeof rel);
            if (st >= 0) st = resolve(c, v, full, rel, dst, AMIGO_SCENARIO_PATH_LEN);
        }
        if (st < 0) return st;
    }
    return AMIGO_OK;
}

static amigo_status parse_body(ctx *c, const yaml_node_t *map, amigo_scenario_body *b)
{
    if (!map || map->type != YAML_MAPPING_NODE) return perr(c, map, AMIGO_ERR_PARSE, "body", "expected a mapping");
    int have_name = 0, have_shape = 0, have_gm = 0, have_period = 0;
    const yaml_node_t *shape_node = NULL, *grav_node = NULL;
    char shape_rel[AMIGO_SCENARIO_PATH_LEN] = "", grav_rel[AMIGO_SCENARIO_PATH_LEN] = "";
    for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; ++pr) {
        yaml_node_t *k = yaml_document_get_node(&c->doc, pr->key);
        yaml_node_t *v = yaml_document_get_node(&c->doc, pr->value);
        const char *ks = scalar(k);
        amigo_status st;
        if (!ks) return perr(c, k, AMIGO_ERR_PARSE, "body", "keys must be plain strings");
        if (!strcmp(ks, "name")) { st = get_string(c, v, "body.name", b->name, sizeof b->name); have_name = 1; }
        else if (!strcmp(ks, "shape")) { st = get_string(c, v, "body.shape", shape_rel, sizeof shape_rel); shape_node = v; have_shape = 1; }
        else if (!strcmp(ks, "gravity_shape")) { st = get_string(c, v, "body.gravity_shape", grav_rel, sizeof grav_rel); grav_node = v; }
        else if (!strcmp(ks, "units")) {
            const char *s = scalar(v);
            if (s && !strcmp(s, "km")) { b->units = AMIGO_SHAPE_UNITS_KM; st = AMIGO_OK; }
            else if (s && !strcmp(s, "m")) { b->units = AMIGO_SHAPE_UNITS_M; st = AMIGO_OK; }
            else st = perr(c, v, AMIGO_ERR_PARSE, "body.units", "expected km or m");
        }
        else if (!strcmp(ks, "zero_based")) st = get_bool(c, v, "body.zero_based", &b->zero_based);
        else if (!strcmp(ks, "gm_m3s2")) { st = get_double(c, v, "body.gm_m3s2", &b->gm_m3s2); have_gm = 1; }
        else if (!strcmp(ks, "period_s")) { st = get_double(c, v, "body.period_s", &b->period_s); have_period = 1; }
        else {
            char full[160];
            snprintf(full, sizeof full, "body.%s", ks);
            st = perr(c, k, AMIGO_ERR_PARSE, full, "unknown key");
        }
        if (st < 0) return st;
    }
    if (!have_name) return perr(c, map, AMIGO_ERR_PARSE, "body.name", "missing (required)");
    if (!have_shape) return perr(c, map, AMIGO_ERR_PARSE, "body.shape", "missing (required)");
    if (!have_gm) return perr(c, map, AMIGO_ERR_PARSE, "body.gm_m3s2", "missing (required)");
    if (!have_period) return perr(c, map, AMIGO_ERR_PARSE, "body.period_s", "missing (required)");
    if (!(b->gm_m3s2 > 0)) return perr(c, map, AMIGO_ERR_PARAM, "body.gm_m3s2", "must be > 0");
    if (!(b->period_s > 0)) return perr(c, map, AMIGO_ERR_PARAM, "body.period_s", "must be > 0");
    amigo_status st = resolve(c, shape_node, "body.shape", shape_rel, b->shape_path, sizeof b->shape_path);
    if (st < 0) return st;
    if (grav_node) {
        st = resolve(c, grav_node, "body.gravity_shape", grav_rel, b->gravity_path, sizeof b->gravity_path);
        if (st < 0) return st;
    }
    return AMIGO_OK;
}

static amigo_status parse_robots(ctx *c, const yaml_node_t *seq, amigo_scenario *sc)
{
    if (!seq || seq->type != YAML_SEQUENCE_NODE) return perr(c, seq, AMIGO_ERR_PARSE, "robots", "expected a list of robots");
    size_t cnt = (size_t)(seq->data.sequence.items.top - seq->data.sequence.items.start);
    if (cnt == 0) return perr(c, seq, AMIGO_ERR_PARSE, "robots", "at least one robot is required");
    if (cnt > AMIGO_SCENARIO_MAX_ROBOTS) return perr(c, seq, AMIGO_ERR_PARSE, "robots", "too many robots");
    for (size_t r = 0; r < cnt; ++r) {
        yaml_node_t *m = yaml_document_get_node(&c->doc, seq->data.sequence.items.start[r]);
        amigo_scenario_robot *rb = &sc->robots[r];
        memset(rb, 0, sizeof *rb);
        rb->line = line_of(m);
        char sect[48];
        snprintf(sect, sizeof sect, "robots[%zu]", r);
        if (!m || m->type != YAML_MAPPING_NODE) return perr(c, m, AMIGO_ERR_PARSE, sect, "expected a mapping");
        int have_name = 0, have_start = 0;
        for (yaml_node_pair_t *pr = m->data.mapping.pairs.start; pr < m->data.mapping.pairs.top; ++pr) {
            yaml_node_t *k = yaml_document_get_node(&c->doc, pr->key);
            yaml_node_t *v = yaml_document_get_node(&c->doc, pr->value);
            const char *ks = scalar(k);
            char full[96];
            snprintf(full, sizeof full, "%s.%s", sect, ks ? ks : "?");
            amigo_status st;
            if (!ks) st = perr(c, k, AMIGO_ERR_PARSE, sect, "keys must be plain strings");
            else if (!strcmp(ks, "name")) { st = get_string(c, v, full, rb->name, sizeof rb->name); have_name = 1; }
            else if (!strcmp(ks, "start_m")) { st = get_vec3(c, v, full, rb->start_A_m); rb->start_line = line_of(v); have_start = 1; }
            else if (!strcmp(ks, "sites_m")) st = get_points(c, v, full, AMIGO_SCENARIO_MAX_SITES, rb->sites_A_m, rb->site_line, &rb->n_sites);
            else st = perr(c, k, AMIGO_ERR_PARSE, full, "unknown key");
            if (st < 0) return st;
        }
        char full[96];
        if (!have_name) { snprintf(full, sizeof full, "%s.name", sect); return perr(c, m, AMIGO_ERR_PARSE, full, "missing (required)"); }
        if (!have_start) { snprintf(full, sizeof full, "%s.start_m", sect); return perr(c, m, AMIGO_ERR_PARSE, full, "missing (required)"); }
        for (size_t q = 0; q < r; ++q)
            if (!strcmp(sc->robots[q].name, rb->name)) {
                snprintf(full, sizeof full, "%s.name", sect);
                return perr(c, m, AMIGO_ERR_PARSE, full, "duplicate robot name");
            }
    }
    sc->n_robots = cnt;
    return AMIGO_OK;
}

static amigo_status parse_root(ctx *c, amigo_scenario *sc)
{
    yaml_node_t *root = yaml_document_get_root_node(&c->doc);
    if (!root) return amigo_errbuf_set(c->err, AMIGO_ERR_PARSE, "%s:1: (file): empty scenario", c->file);
    if (root->type != YAML_MAPPING_NODE) return perr(c, root, AMIGO_ERR_PARSE, "(top level)", "expected a mapping");
    const yaml_node_t *body = NULL, *robots = NULL;
    for (yaml_node_pair_t *pr = root->data.mapping.pairs.start; pr < root->data.mapping.pairs.top; ++pr) {
        yaml_node_t *k = yaml_document_get_node(&c->doc, pr->key);
        yaml_node_t *v = yaml_document_get_node(&c->doc, pr->value);
        const char *ks = scalar(k);
        amigo_status st = AMIGO_OK;
        if (!ks) return perr(c, k, AMIGO_ERR_PARSE, "(top level)", "keys must be plain strings");
        if (!strcmp(ks, "scenario")) st = get_string(c, v, "scenario", sc->name, sizeof sc->name);
        else if (!strcmp(ks, "seed")) {
            double x;
            st = get_double(c, v, "seed", &x);
            if (st >= 0 && (x < 0 || x != floor(x) || x > 9.0e15)) st = perr(c, v, AMIGO_ERR_PARSE, "seed", "expected an integer >= 0");
            if (st >= 0) sc->seed = (uint64_t)x;
        }
        else if (!strcmp(ks, "body")) body = v;
        else if (!strcmp(ks, "robots")) robots = v;
        else if (!strcmp(ks, "site_pool_m")) {
            st = get_points(c, v, "site_pool_m", AMIGO_SCENARIO_MAX_POOL, sc->pool_A_m, sc->pool_line, &sc->n_pool);
        }
        else if (!strcmp(ks, "params")) st = apply_table(c, v, "params", PARAM_KEYS, sizeof PARAM_KEYS / sizeof PARAM_KEYS[0], &sc->params);
        else if (!strcmp(ks, "dispersions")) st = apply_table(c, v, "dispersions", DISP_KEYS, sizeof DISP_KEYS / sizeof DISP_KEYS[0], &sc->disp);
        else st = perr(c, k, AMIGO_ERR_PARSE, ks, "unknown key");
        if (st < 0) return st;
    }
    if (!body) return perr(c, root, AMIGO_ERR_PARSE, "body", "missing (required)");
    if (!robots) return perr(c, root, AMIGO_ERR_PARSE, "robots", "missing (required)");
    amigo_status st = parse_body(c, body, &sc->body);
    if (st < 0) return st;
    st = parse_robots(c, robots, sc);
    if (st < 0) return st;
    size_t with_sites = 0;
    for (size_t r = 0; r < sc->n_robots; ++r) with_sites += sc->robots[r].n_sites > 0;
    if (with_sites == 0 && sc->n_pool == 0)
        return perr(c, robots, AMIGO_ERR_PARSE, "robots", "no sites: give sites_m per robot or a site_pool_m");
    if (with_sites > 0 && sc->n_pool > 0)
        return perr(c, robots, AMIGO_ERR_PARSE, "site_pool_m", "give either sites_m per robot or a site_pool_m, not both");
    return AMIGO_OK;
}

amigo_status amigo_scenario_load(const char *path, const char *data_dir, amigo_scenario *sc, amigo_errbuf *err)
{
    if (!path || !sc) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "scenario: NULL argument");
    amigo_scenario_default(sc);
    snprintf(sc->path, sizeof sc->path, "%s", path);
    /* default name: the file's stem */
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(sc->name, sizeof sc->name, "%s", base);
    char *dot = strrchr(sc->name, '.');
    if (dot) *dot = '\0';

    FILE *f = fopen(path, "rb");
    if (!f) return amigo_errbuf_set(err, AMIGO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    ctx c;
    memset(&c, 0, sizeof c);
    c.file = path;
    c.err = err;
    c.data_dir = data_dir ? data_dir : AMIGO_DATA_DIR;
    snprintf(c.dir, sizeof c.dir, "%.*s", base == path ? 1 : (int)(base - path - 1), base == path ? "." : path);
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) { fclose(f); return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: yaml parser", path); }
    yaml_parser_set_input_file(&parser, f);
    if (!yaml_parser_load(&parser, &c.doc)) {
        amigo_status s = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%d: (syntax): %s%s%s", path,
                                          (int)parser.problem_mark.line + 1, parser.problem ? parser.problem : "YAML error",
                                          parser.context ? " " : "", parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        fclose(f);
        return s;
    }
    amigo_status st = parse_root(&c, sc);
    yaml_document_delete(&c.doc);
    yaml_parser_delete(&parser);
    fclose(f);
    if (st < 0) return st;
    amigo_errbuf ve;
    ve.msg[0] = '\0';
    st = amigo_scenario_validate(sc, &ve);
    if (st < 0) return amigo_errbuf_set(err, st, "%s: %s", path, ve.msg);
    if (sc->params.gains_file[0]) {
        st = amigo_scenario_load_gains(sc->params.gains_file, &sc->asmc, err);
        if (st < 0) return st;
    }
    /* the controller runs at the lockstep period */
    sc->asmc.dt_s = sc->params.dt_s;
    if (amigo_asmc_params_validate(&sc->asmc) < 0)
        return amigo_errbuf_set(err, AMIGO_ERR_PARAM, "%s: params.gains_file: gains fail amigo_asmc_params_validate", path);
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ gains */

amigo_status amigo_scenario_load_gains(const char *path, amigo_asmc_params *a, amigo_errbuf *err)
{
    if (!path || !a) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "gains: NULL argument");
    FILE *f = fopen(path, "rb");
    if (!f) return amigo_errbuf_set(err, AMIGO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    ctx c;
    memset(&c, 0, sizeof c);
    c.file = path;
    c.err = err;
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) { fclose(f); return AMIGO_ERR_NOMEM; }
    yaml_parser_set_input_file(&parser, f);
    amigo_status st = AMIGO_OK;
    if (!yaml_parser_load(&parser, &c.doc)) {
        st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%d: (syntax): %s", path, (int)parser.problem_mark.line + 1,
                              parser.problem ? parser.problem : "YAML error");
        yaml_parser_delete(&parser);
        fclose(f);
        return st;
    }
    amigo_asmc_params g = *a;
    struct { const char *k; double *v; int n; } tab[] = {
        { "k1", &g.k1, 1 }, { "tau", g.tau, 3 }, { "sigma", g.sigma, 3 }, { "beta", &g.beta, 1 }, { "p", &g.p, 1 },
        { "k2_0", &g.k2_0, 1 }, { "k3_0", &g.k3_0, 1 }, { "k2_max", &g.k2_max, 1 }, { "k3_max", &g.k3_max, 1 },
        { "adapt_deadzone", &g.adapt_deadzone, 1 }, { "omega_slew_max", &g.omega_slew_max, 1 },
        { "u_levels_xy", g.u_levels_xy, 3 }, { "u_max_z", &g.u_max_z, 1 }, { "dt_s", &g.dt_s, 1 },
    };
    yaml_node_t *root = yaml_document_get_root_node(&c.doc);
    if (!root || root->type != YAML_MAPPING_NODE) st = perr(&c, root, AMIGO_ERR_PARSE, "(top level)", "expected a mapping");
    for (yaml_node_pair_t *pr = root && root->type == YAML_MAPPING_NODE ? root->data.mapping.pairs.start : NULL;
         st >= 0 && pr && pr < root->data.mapping.pairs.top; ++pr) {
        yaml_node_t *k = yaml_document_get_node(&c.doc, pr->key);
        yaml_node_t *v = yaml_document_get_node(&c.doc, pr->value);
        const char *ks = scalar(k);
        size_t i = 0, nt = sizeof tab / sizeof tab[0];
        for (; ks && i < nt; ++i)
            if (!strcmp(ks, tab[i].k)) break;
        if (!ks || i == nt) { st = perr(&c, k, AMIGO_ERR_PARSE, ks ? ks : "?", "unknown key"); break; }
        if (tab[i].n == 1) {
            st = get_double(&c, v, ks, tab[i].v);
        } else if (!v || v->type != YAML_SEQUENCE_NODE ||
                   v->data.sequence.items.top - v->data.sequence.items.start != tab[i].n) {
            st = perr(&c, v, AMIGO_ERR_PARSE, ks, "expected a list of 3 numbers");
        } else {
            for (int j = 0; j < tab[i].n && st >= 0; ++j)
                st = get_double(&c, yaml_document_get_node(&c.doc, v->data.sequence.items.start[j]), ks, &tab[i].v[j]);
        }
    }
    yaml_document_delete(&c.doc);
    yaml_parser_delete(&parser);
    fclose(f);
    if (st < 0) return st;
    if (amigo_asmc_params_validate(&g) < 0)
        return amigo_errbuf_set(err, AMIGO_ERR_PARAM, "%s: gains fail amigo_asmc_params_validate", path);
    *a = g;
    return AMIGO_OK;
}
