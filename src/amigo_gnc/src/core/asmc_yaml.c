/* ASMC gains from a YAML file (asmc_yaml.h): libyaml document tree, table-driven keys, the caller's
 * values then the file's, then amigo_asmc_params_validate(). */
#include "amigo_gnc/asmc_yaml.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

/* One row per key: name, field offset in amigo_asmc_params, number of doubles (1 or 3). */
typedef struct key_def {
    const char *name;
    size_t offset;
    int n;
} key_def;

#define K1(f) { #f, offsetof(amigo_asmc_params, f), 1 }
#define K3(f) { #f, offsetof(amigo_asmc_params, f), 3 }
static const key_def KEYS[] = {
    K1(k1),     K3(tau),    K3(sigma),          K1(beta),           K1(p),           K1(k2_0),    K1(k3_0),
    K1(k2_max), K1(k3_max), K1(adapt_deadzone), K1(omega_slew_max), K3(u_levels_xy), K1(u_max_z), K1(dt_s),
};
#undef K1
#undef K3
#define N_KEYS (sizeof KEYS / sizeof KEYS[0])

typedef struct ctx {
    const char *path;
    yaml_document_t *doc;
    amigo_errbuf *err;
} ctx;

static int line_of(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 1; }

static amigo_status perr(const ctx *c, const yaml_node_t *n, const char *key, const char *what)
{
    return amigo_errbuf_set(c->err, AMIGO_ERR_PARSE, "%s:%d: %s: %s", c->path, line_of(n), key, what);
}

static const char *scalar(const yaml_node_t *n)
{
    return (n && n->type == YAML_SCALAR_NODE) ? (const char *)n->data.scalar.value : NULL;
}

/* a plain scalar that YAML reads as null: "k1:" with nothing after it, "~", "null" */
static int is_null(const yaml_node_t *n)
{
    const char *s = scalar(n);
    return s != NULL && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
           (s[0] == '\0' || strcmp(s, "~") == 0 || strcmp(s, "null") == 0 || strcmp(s, "Null") == 0 ||
            strcmp(s, "NULL") == 0);
}

static amigo_status get_double(const ctx *c, const yaml_node_t *n, const char *key, double *out)
{
    if (n == NULL || is_null(n)) return perr(c, n, key, "missing value (expected a number)");
    if (n->type != YAML_SCALAR_NODE) return perr(c, n, key, "expected a number, got a list or a mapping");
    const char *s = scalar(n);
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return perr(c, n, key, s[0] ? "expected a number, got a quoted string" : "missing value (expected a number)");
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE) {
        char msg[160];
        snprintf(msg, sizeof msg, "%s, got '%.100s'",
                 (end != s && *end == '\0') ? "number out of the range of a double" : "expected a number", s);
        return perr(c, n, key, msg);
    }
    if (!isfinite(x)) return perr(c, n, key, "must be finite");
    *out = x;
    return AMIGO_OK;
}

/* Apply the top-level mapping of c->doc onto g. */
static amigo_status parse_root(const ctx *c, amigo_asmc_params *g)
{
    yaml_node_t *root = yaml_document_get_root_node(c->doc);
    if (root == NULL) return perr(c, root, "(top level)", "empty file: expected a mapping of gain names to values");
    if (root->type != YAML_MAPPING_NODE) return perr(c, root, "(top level)", "expected a mapping of gain names to values");
    int seen[N_KEYS] = {0};
    for (yaml_node_pair_t *pr = root->data.mapping.pairs.start; pr < root->data.mapping.pairs.top; ++pr) {
        yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
        yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
        const char *ks = scalar(k);
        if (ks == NULL) return perr(c, k, "(key)", "expected a gain name, got a list or a mapping");
        size_t i = 0;
        while (i < N_KEYS && strcmp(ks, KEYS[i].name) != 0) ++i;
        if (i == N_KEYS)
            return perr(c, k, ks, "unknown key (known: k1, tau, sigma, beta, p, k2_0, k3_0, k2_max, k3_max, "
                                  "adapt_deadzone, omega_slew_max, u_levels_xy, u_max_z, dt_s)");
        if (seen[i]) return perr(c, k, ks, "duplicate key");
        seen[i] = 1;
        double *dst = (double *)((char *)g + KEYS[i].offset);
        if (v == NULL || is_null(v)) /* reported on the key's line (an empty value has no line of its own) */
            return perr(c, k, ks, KEYS[i].n == 1 ? "missing value (expected a number)"
                                                 : "missing value (expected a list of 3 numbers)");
        if (KEYS[i].n == 1) {
            amigo_status st = get_double(c, v, ks, dst);
            if (st < 0) return st;
            continue;
        }
        if (v->type != YAML_SEQUENCE_NODE) return perr(c, v, ks, "expected a list of 3 numbers");
        if (v->data.sequence.items.top - v->data.sequence.items.start != KEYS[i].n) {
            char msg[80];
            snprintf(msg, sizeof msg, "expected a list of 3 numbers, got %d items",
                     (int)(v->data.sequence.items.top - v->data.sequence.items.start));
            return perr(c, v, ks, msg);
        }
        for (int j = 0; j < KEYS[i].n; ++j) {
            amigo_status st = get_double(c, yaml_document_get_node(c->doc, v->data.sequence.items.start[j]), ks, &dst[j]);
            if (st < 0) return st;
        }
    }
    return AMIGO_OK;
}

/* The parser's error as a status and message ("<path>:<line>: (syntax): <problem>"). */
static amigo_status parser_error(const char *path, FILE *f, const yaml_parser_t *parser, amigo_errbuf *err)
{
    if (parser->error == YAML_MEMORY_ERROR) return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    if (ferror(f)) return amigo_errbuf_set(err, AMIGO_ERR_IO, "%s: read error", path);
    return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%d: (syntax): %s%s%s", path, (int)parser->problem_mark.line + 1,
                            parser->problem ? parser->problem : "YAML error", parser->context ? " " : "",
                            parser->context ? parser->context : "");
}

amigo_status amigo_asmc_params_load_yaml(const char *path, amigo_asmc_params *p, amigo_errbuf *err)
{
    if (path == NULL || p == NULL) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "asmc gains: NULL argument");
    FILE *f = fopen(path, "rb");
    if (f == NULL) return amigo_errbuf_set(err, AMIGO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        fclose(f);
        return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    }
    yaml_parser_set_input_file(&parser, f);
    yaml_document_t doc;
    if (!yaml_parser_load(&parser, &doc)) {
        amigo_status s = parser_error(path, f, &parser, err);
        yaml_parser_delete(&parser);
        fclose(f);
        return s;
    }
    ctx c = {path, &doc, err};
    amigo_asmc_params g = *p;
    amigo_status st = parse_root(&c, &g);
    /* a second document ("---") would be ignored silently: refuse it */
    if (st >= 0) {
        yaml_document_t extra;
        if (!yaml_parser_load(&parser, &extra)) {
            st = parser_error(path, f, &parser, err);
        } else {
            yaml_node_t *r2 = yaml_document_get_root_node(&extra);
            if (r2 != NULL)
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%d: (top level): more than one YAML document",
                                      path, line_of(r2));
            yaml_document_delete(&extra);
        }
    }
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
    fclose(f);
    if (st < 0) return st;
    if (amigo_asmc_params_validate(&g) != AMIGO_OK)
        return amigo_errbuf_set(err, AMIGO_ERR_PARAM,
                                "%s: gains fail amigo_asmc_params_validate (need k1, tau, sigma, p, k2_0, k3_0, "
                                "u_max_z, dt_s > 0; beta > 1; k2_max >= k2_0; k3_max >= k3_0; adapt_deadzone, "
                                "omega_slew_max >= 0; 0 < u_levels_xy[0] < [1] < [2])",
                                path);
    *p = g;
    return AMIGO_OK;
}
