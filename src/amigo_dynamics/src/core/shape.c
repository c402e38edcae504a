/**
 * @file shape.c
 * @brief Shape-model readers (OBJ, PDS v/f .tab, bare "nv nf"), validation and constant-density
 *        mass properties (see shape.h).
 *
 * Validation (amigo_shape_from_arrays and amigo_shape_load):
 *  - every face has three distinct vertices and a non-zero area (|cross| > 1e-12 * sum of squared
 *    edge lengths), no two faces use the same vertex set;
 *  - every vertex is used by at least one face (an unused vertex is the usual symptom of a wrong
 *    index base);
 *  - every undirected edge is shared by exactly two faces which traverse it in opposite directions
 *    (closed, consistently oriented 2-manifold at the edges; "pinched" vertices are not detected, they
 *    do not affect gravity or mass properties);
 *  - every connected component has a positive signed volume (outward winding); an inward component
 *    is flipped when asked (AMIGO_INFO_FLIPPED), refused otherwise.
 * Messages are "<file>:<line>: <problem>" with the line of the offending face or vertex; meshes from
 * arrays use "<arrays>:<face k+1>".
 */
#include "amigo_dynamics/shape.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_shape_load_opts amigo_shape_load_opts_default(void)
{
    amigo_shape_load_opts o;
    o.units = AMIGO_SHAPE_UNITS_KM;
    o.zero_based = 0;
    o.flip_inward = 0;
    return o;
}

void amigo_shape_free(amigo_shape *s)
{
    if (s == NULL) return;
    free(s->v_PO_A_m);
    free(s->faces);
    memset(s, 0, sizeof *s);
}

/* ------------------------------------------------------------------------------------------------ */
/* growable arrays                                                                                  */

typedef struct dbuf { double *p; size_t n, cap; } dbuf;
typedef struct ubuf { uint32_t *p; size_t n, cap; } ubuf;
typedef struct zbuf { size_t *p; size_t n, cap; } zbuf;

static int dbuf_push(dbuf *b, double x)
{
    if (b->n == b->cap) {
        size_t c = b->cap ? 2 * b->cap : 1024;
        double *q = realloc(b->p, c * sizeof *q);
        if (q == NULL) return -1;
        b->p = q; b->cap = c;
    }
    b->p[b->n++] = x;
    return 0;
}
static int ubuf_push(ubuf *b, uint32_t x)
{
    if (b->n == b->cap) {
        size_t c = b->cap ? 2 * b->cap : 1024;
        uint32_t *q = realloc(b->p, c * sizeof *q);
        if (q == NULL) return -1;
        b->p = q; b->cap = c;
    }
    b->p[b->n++] = x;
    return 0;
}
static int zbuf_push(zbuf *b, size_t x)
{
    if (b->n == b->cap) {
        size_t c = b->cap ? 2 * b->cap : 1024;
        size_t *q = realloc(b->p, c * sizeof *q);
        if (q == NULL) return -1;
        b->p = q; b->cap = c;
    }
    b->p[b->n++] = x;
    return 0;
}

/* ------------------------------------------------------------------------------------------------ */
/* validation                                                                                       */

/** Where messages point: a file with per-face/per-vertex line numbers, or arrays. */
typedef struct where {
    const char *name;          /* file path or "<arrays>" */
    const size_t *face_line;   /* line of each face, NULL for arrays (then face k -> k+1) */
    const size_t *vert_line;   /* line of each vertex, NULL for arrays */
    long index_base;           /* add to zero-based indices when printing (file convention) */
} where;

static size_t face_loc(const where *w, size_t f) { return w->face_line ? w->face_line[f] : f + 1; }
static size_t vert_loc(const where *w, size_t v) { return w->vert_line ? w->vert_line[v] : v + 1; }
static const char *face_word(const where *w) { return w->face_line ? "" : "face "; }

typedef struct halfedge { uint32_t lo, hi, face; uint8_t fwd; } halfedge;

static int cmp_halfedge(const void *pa, const void *pb)
{
    const halfedge *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    if (a->face != b->face) return a->face < b->face ? -1 : 1;
    return 0;
}

typedef struct facekey { uint32_t v[3]; uint32_t face; } facekey;

static int cmp_facekey(const void *pa, const void *pb)
{
    const facekey *a = pa, *b = pb;
    for (int i = 0; i < 3; ++i)
        if (a->v[i] != b->v[i]) return a->v[i] < b->v[i] ? -1 : 1;
    if (a->face != b->face) return a->face < b->face ? -1 : 1;
    return 0;
}

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/** Signed volume of the tetrahedron (origin o, a, b, c) times 6. */
static double tet6(const double *o, const double *a, const double *b, const double *c)
{
    double u[3], v[3], w[3], x[3];
    amigo_v3_sub(u, a, o);
    amigo_v3_sub(v, b, o);
    amigo_v3_sub(w, c, o);
    amigo_v3_cross(x, v, w);
    return amigo_v3_dot(u, x);
}

/**
 * Validate (and possibly flip) a zero-based mesh in place. Indices are assumed in range.
 * @return AMIGO_OK, AMIGO_INFO_FLIPPED, AMIGO_ERR_MESH, AMIGO_ERR_NOMEM
 */
static amigo_status validate_mesh(size_t nv, const double *v, size_t nf, uint32_t *f, int flip,
                                  const where *w, amigo_errbuf *err)
{
    if (nv < 4 || nf < 4)
        return amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%zu: mesh has %zu vertices and %zu faces; a closed "
                                "polyhedron needs at least 4 of each", w->name, nf ? face_loc(w, nf - 1) : (size_t)1, nv, nf);
    /* 1. degenerate faces */
    for (size_t k = 0; k < nf; ++k) {
        const uint32_t *t = f + 3 * k;
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
            return amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: degenerate face: repeated vertex (%ld %ld %ld)",
                                    w->name, face_word(w), face_loc(w, k), (long)t[0] + w->index_base,
                                    (long)t[1] + w->index_base, (long)t[2] + w->index_base);
        const double *a = v + 3 * t[0], *b = v + 3 * t[1], *c = v + 3 * t[2];
        double ab[3], ac[3], bc[3], x[3];
        amigo_v3_sub(ab, b, a);
        amigo_v3_sub(ac, c, a);
        amigo_v3_sub(bc, c, b);
        amigo_v3_cross(x, ab, ac);
        double scale = amigo_v3_dot(ab, ab) + amigo_v3_dot(ac, ac) + amigo_v3_dot(bc, bc);
        if (!(amigo_v3_norm(x) > 1e-12 * scale))
            return amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: degenerate face: zero area (collinear vertices)",
                                    w->name, face_word(w), face_loc(w, k));
    }
    amigo_status st = AMIGO_OK;
    facekey *fk = NULL;
    halfedge *he = NULL;
    uint32_t *parent = NULL, *used = NULL;
    double *compvol = NULL;
    /* 2. duplicate faces */
    fk = malloc(nf * sizeof *fk);
    if (fk == NULL) { st = amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", w->name); goto done; }
    for (size_t k = 0; k < nf; ++k) {
        uint32_t a = f[3 * k], b = f[3 * k + 1], c = f[3 * k + 2], t;
        if (a > b) { t = a; a = b; b = t; }
        if (b > c) { t = b; b = c; c = t; }
        if (a > b) { t = a; a = b; b = t; }
        fk[k].v[0] = a; fk[k].v[1] = b; fk[k].v[2] = c; fk[k].face = (uint32_t)k;
    }
    qsort(fk, nf, sizeof *fk, cmp_facekey);
    for (size_t k = 1; k < nf; ++k)
        if (memcmp(fk[k].v, fk[k - 1].v, sizeof fk[k].v) == 0) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: duplicate face: same vertices as %s%zu", w->name,
                                  face_word(w), face_loc(w, fk[k].face), w->face_line ? "line " : "face ",
                                  face_loc(w, fk[k - 1].face));
            goto done;
        }
    /* 3. unused vertices */
    used = calloc(nv, sizeof *used);
    if (used == NULL) { st = amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", w->name); goto done; }
    for (size_t k = 0; k < 3 * nf; ++k) used[f[k]] = 1;
    for (size_t i = 0; i < nv; ++i)
        if (!used[i]) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: vertex %ld is used by no face (wrong index base?)",
                                  w->name, w->vert_line ? "" : "vertex ", vert_loc(w, i), (long)i + w->index_base);
            goto done;
        }
    /* 4. edges: each undirected edge in exactly two faces, opposite directions */
    he = malloc(3 * nf * sizeof *he);
    if (he == NULL) { st = amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", w->name); goto done; }
    for (size_t k = 0; k < nf; ++k)
        for (int j = 0; j < 3; ++j) {
            uint32_t a = f[3 * k + j], b = f[3 * k + (j + 1) % 3];
            halfedge *h = he + 3 * k + j;
            h->lo = a < b ? a : b;
            h->hi = a < b ? b : a;
            h->fwd = (uint8_t)(a < b);
            h->face = (uint32_t)k;
        }
    qsort(he, 3 * nf, sizeof *he, cmp_halfedge);
    for (size_t i = 0; i < 3 * nf;) {
        size_t j = i + 1;
        while (j < 3 * nf && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
        size_t cnt = j - i;
        long ea = (long)he[i].lo + w->index_base, eb = (long)he[i].hi + w->index_base;
        if (cnt == 1) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: open mesh: edge %ld-%ld belongs to this face only",
                                  w->name, face_word(w), face_loc(w, he[i].face), ea, eb);
            goto done;
        }
        if (cnt > 2) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: non-manifold: edge %ld-%ld is shared by %zu faces",
                                  w->name, face_word(w), face_loc(w, he[i + 2].face), ea, eb, cnt);
            goto done;
        }
        if (he[i].fwd == he[i + 1].fwd) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: inconsistent winding: edge %ld-%ld has the same "
                                  "direction here and in %s%zu", w->name, face_word(w), face_loc(w, he[i + 1].face), ea, eb,
                                  w->face_line ? "line " : "face ", face_loc(w, he[i].face));
            goto done;
        }
        i = j;
    }
    /* 5. orientation per connected component */
    parent = malloc(nv * sizeof *parent);
    compvol = calloc(nv, sizeof *compvol);
    if (parent == NULL || compvol == NULL) { st = amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", w->name); goto done; }
    for (size_t i = 0; i < nv; ++i) parent[i] = (uint32_t)i;
    for (size_t k = 0; k < nf; ++k)
        for (int j = 1; j < 3; ++j) {
            uint32_t ra = uf_find(parent, f[3 * k]), rb = uf_find(parent, f[3 * k + j]);
            if (ra != rb) parent[ra] = rb;
        }
    /* reference point: the first vertex (limits cancellation for meshes far from the origin) */
    for (size_t k = 0; k < nf; ++k) {
        const uint32_t *t = f + 3 * k;
        compvol[uf_find(parent, t[0])] += tet6(v, v + 3 * t[0], v + 3 * t[1], v + 3 * t[2]) / 6.0;
    }
    int flipped = 0;
    for (size_t k = 0; k < nf; ++k) {
        uint32_t r = uf_find(parent, f[3 * k]);
        double vol = compvol[r];
        double ext = 0.0;
        for (int j = 0; j < 3; ++j) ext = fmax(ext, amigo_v3_norm(v + 3 * f[3 * k + j]));
        if (!(fabs(vol) > 1e-12 * ext * ext * ext) || !isfinite(vol)) {
            st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: zero volume (%g m^3) enclosed by the component of this face",
                                  w->name, face_word(w), face_loc(w, k), vol);
            goto done;
        }
        if (vol < 0.0) {
            if (!flip) {
                st = amigo_errbuf_set(err, AMIGO_ERR_MESH, "%s:%s%zu: inward winding: signed volume %g m^3 < 0 (faces "
                                      "clockwise seen from outside); set flip_inward to flip it", w->name, face_word(w),
                                      face_loc(w, k), vol);
                goto done;
            }
            uint32_t t = f[3 * k + 1];
            f[3 * k + 1] = f[3 * k + 2];
            f[3 * k + 2] = t;
            flipped = 1;
        }
    }
    st = flipped ? AMIGO_INFO_FLIPPED : AMIGO_OK;
done:
    free(fk);
    free(he);
    free(parent);
    free(used);
    free(compvol);
    return st;
}

amigo_status amigo_shape_from_arrays(size_t n_vertices, const double *v_PO_A_m, size_t n_faces,
                                     const uint32_t *faces, int flip_inward, amigo_shape *out,
                                     amigo_errbuf *err)
{
    if (v_PO_A_m == NULL || faces == NULL || out == NULL)
        return amigo_errbuf_set(err, AMIGO_ERR_NULL, "<arrays>: NULL argument");
    if (n_vertices > UINT32_MAX || n_faces > UINT32_MAX / 3)
        return amigo_errbuf_set(err, AMIGO_ERR_RANGE, "<arrays>: too many vertices or faces");
    for (size_t i = 0; i < 3 * n_vertices; ++i)
        if (!isfinite(v_PO_A_m[i]))
            return amigo_errbuf_set(err, AMIGO_ERR_NONFINITE, "<arrays>:vertex %zu: non-finite coordinate", i / 3 + 1);
    for (size_t k = 0; k < 3 * n_faces; ++k)
        if (faces[k] >= n_vertices)
            return amigo_errbuf_set(err, AMIGO_ERR_RANGE, "<arrays>:face %zu: vertex index %lu out of range 0..%zu",
                                    k / 3 + 1, (unsigned long)faces[k], n_vertices ? n_vertices - 1 : 0);
    double *v = malloc((3 * n_vertices + 1) * sizeof *v);
    uint32_t *f = malloc((3 * n_faces + 1) * sizeof *f);
    if (v == NULL || f == NULL) {
        free(v);
        free(f);
        return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "<arrays>: out of memory");
    }
    memcpy(v, v_PO_A_m, 3 * n_vertices * sizeof *v);
    memcpy(f, faces, 3 * n_faces * sizeof *f);
    where w = { "<arrays>", NULL, NULL, 0 };
    amigo_status st = validate_mesh(n_vertices, v, n_faces, f, flip_inward, &w, err);
    if (st < 0) {
        free(v);
        free(f);
        return st;
    }
    out->n_vertices = n_vertices;
    out->n_faces = n_faces;
    out->v_PO_A_m = v;
    out->faces = f;
    return st;
}

/* ------------------------------------------------------------------------------------------------ */
/* readers                                                                                          */

typedef enum fmt { FMT_UNKNOWN = 0, FMT_VF = 1, FMT_BARE = 2 } fmt;

/** Next whitespace-separated token of *s (NULL at end); advances *s. Does not modify the line. */
static const char *next_tok(const char **s, size_t *len)
{
    const char *p = *s;
    while (*p && isspace((unsigned char)*p)) ++p;
    if (*p == '\0' || *p == '#') { *s = p; return NULL; }
    const char *q = p;
    while (*q && !isspace((unsigned char)*q) && *q != '#') ++q;
    *len = (size_t)(q - p);
    *s = q;
    return p;
}

/** Parse a double token exactly. @return 0 ok, 1 not a number, 2 non-finite */
static int parse_double(const char *t, size_t len, double *x)
{
    char buf[128];
    if (len == 0 || len >= sizeof buf) return 1;
    memcpy(buf, t, len);
    buf[len] = '\0';
    char *end = NULL;
    errno = 0;
    double d = strtod(buf, &end);
    if (end != buf + len) return 1;
    if (!isfinite(d)) return 2;
    *x = d;
    return 0;
}

/** Parse an integer token (up to the first '/', OBJ "a/b/c"). @return 0 ok, 1 not an integer */
static int parse_index(const char *t, size_t len, long long *x)
{
    char buf[64];
    size_t n = 0;
    while (n < len && t[n] != '/') ++n;
    if (n == 0 || n >= sizeof buf) return 1;
    memcpy(buf, t, n);
    buf[n] = '\0';
    char *end = NULL;
    errno = 0;
    long long k = strtoll(buf, &end, 10);
    if (end != buf + n || errno != 0) return 1;
    *x = k;
    return 0;
}

typedef struct parsed {
    dbuf v;      /* coordinates in file units */
    ubuf f;      /* zero-based after conversion */
    zbuf fline;  /* line of each face */
    zbuf vline;  /* line of each vertex */
} parsed;

static void parsed_free(parsed *p)
{
    free(p->v.p);
    free(p->f.p);
    free(p->fline.p);
    free(p->vline.p);
}

/** Parse three coordinates from *s into the vertex buffer. */
static amigo_status read_xyz(const char *path, size_t line, const char **s, parsed *P, amigo_errbuf *err)
{
    double x[3];
    for (int i = 0; i < 3; ++i) {
        size_t len = 0;
        const char *t = next_tok(s, &len);
        if (t == NULL)
            return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: truncated vertex: %d of 3 coordinates", path, line, i);
        int r = parse_double(t, len, &x[i]);
        if (r == 2)
            return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: non-finite vertex coordinate '%.*s'", path, line,
                                    (int)(len > 40 ? 40 : len), t);
        if (r != 0)
            return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: bad vertex coordinate '%.*s'", path, line,
                                    (int)(len > 40 ? 40 : len), t);
    }
    for (int i = 0; i < 3; ++i)
        if (dbuf_push(&P->v, x[i])) return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    if (zbuf_push(&P->vline, line)) return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    return AMIGO_OK;
}

/** Parse exactly three indices (file convention, stored raw as long long -> checked later). */
static amigo_status read_tri(const char *path, size_t line, const char **s, int allow_more_tokens, parsed *P,
                             long long *raw, amigo_errbuf *err)
{
    int n = 0;
    size_t len = 0;
    const char *t;
    while ((t = next_tok(s, &len)) != NULL) {
        long long k;
        if (parse_index(t, len, &k))
            return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: bad face index '%.*s'", path, line,
                                    (int)(len > 40 ? 40 : len), t);
        if (n < 3) raw[n] = k;
        ++n;
        if (n == 3 && allow_more_tokens) break;
    }
    if (n < 3)
        return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: truncated face: %d of 3 vertex indices", path, line, n);
    if (n > 3)
        return amigo_errbuf_set(err, AMIGO_ERR_UNSUPPORTED, "%s:%zu: face with %d vertices: only triangles are supported",
                                path, line, n);
    (void)P;
    return AMIGO_OK;
}

static amigo_status push_face(const char *path, size_t line, const long long *raw, parsed *P, amigo_errbuf *err)
{
    for (int i = 0; i < 3; ++i) {
        if (raw[i] < 0 || raw[i] > (long long)UINT32_MAX)
            return amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: face index %lld out of range (negative/relative "
                                    "indices are not supported)", path, line, raw[i]);
        if (ubuf_push(&P->f, (uint32_t)raw[i])) return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    }
    if (zbuf_push(&P->fline, line)) return amigo_errbuf_set(err, AMIGO_ERR_NOMEM, "%s: out of memory", path);
    return AMIGO_OK;
}

/** OBJ records that carry no geometry for us (normals, texture coordinates, groups, materials). */
static int obj_other_record(const char *t, size_t len)
{
    return (len == 2 && (strncmp(t, "vn", 2) == 0 || strncmp(t, "vt", 2) == 0 || strncmp(t, "vp", 2) == 0)) ||
           (len == 1 && (t[0] == 'o' || t[0] == 'g' || t[0] == 's' || t[0] == 'l' || t[0] == 'p')) ||
           (len == 6 && (strncmp(t, "usemtl", 6) == 0 || strncmp(t, "mtllib", 6) == 0));
}

/** Is the line blank or a comment only? */
static int blank_line(const char *s)
{
    while (*s && isspace((unsigned char)*s)) ++s;
    return *s == '\0' || *s == '#';
}

static amigo_status parse_file(const char *path, FILE *fp, parsed *P, size_t *n_lines, amigo_errbuf *err)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t got;
    size_t ln = 0;
    fmt format = FMT_UNKNOWN;
    size_t bare_nv = 0, bare_nf = 0;
    amigo_status st = AMIGO_OK;
    while ((got = getline(&line, &cap, fp)) >= 0) {
        ++ln;
        if ((size_t)got != strlen(line)) {
            st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: NUL byte in a text line (binary file?)", path, ln);
            goto out;
        }
        if (blank_line(line)) continue;
        const char *s = line;
        size_t len = 0;
        const char *t = next_tok(&s, &len);
        if (format == FMT_UNKNOWN) {
            if ((len == 1 && (t[0] == 'v' || t[0] == 'f')) || obj_other_record(t, len)) {
                format = FMT_VF;
            } else {
                /* bare header: exactly two non-negative integers */
                long long a, b;
                size_t len2 = 0;
                const char *s2 = s;
                const char *t2 = next_tok(&s2, &len2);
                size_t len3 = 0;
                const char *t3 = next_tok(&s2, &len3);
                (void)len3;
                if (t2 != NULL && t3 == NULL && parse_index(t, len, &a) == 0 && parse_index(t2, len2, &b) == 0 &&
                    memchr(t, '/', len) == NULL && memchr(t2, '/', len2) == NULL && a > 0 && b > 0 &&
                    a <= (long long)UINT32_MAX && b <= (long long)(UINT32_MAX / 3)) {
                    format = FMT_BARE;
                    bare_nv = (size_t)a;
                    bare_nf = (size_t)b;
                    continue;
                }
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: unknown shape format: expected OBJ/PDS 'v'/'f' lines "
                                      "or a first line \"nv nf\"", path, ln);
                goto out;
            }
        }
        if (format == FMT_VF) {
            if (len == 1 && t[0] == 'v') {
                st = read_xyz(path, ln, &s, P, err);
                if (st != AMIGO_OK) goto out;
                /* OBJ allows an optional w or vertex colours after xyz: ignored */
            } else if (len == 1 && t[0] == 'f') {
                long long raw[3];
                st = read_tri(path, ln, &s, 0, P, raw, err);
                if (st == AMIGO_OK) st = push_face(path, ln, raw, P, err);
                if (st != AMIGO_OK) goto out;
            } else if (obj_other_record(t, len)) {
                continue; /* OBJ records that carry no geometry for us */
            } else {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: unexpected record '%.*s' (expected 'v' or 'f')", path,
                                      ln, (int)(len > 40 ? 40 : len), t);
                goto out;
            }
        } else { /* FMT_BARE: nv rows xyz, then nf rows of three indices */
            s = line;
            if (P->vline.n < bare_nv) {
                st = read_xyz(path, ln, &s, P, err);
                if (st != AMIGO_OK) goto out;
                size_t l2;
                if (next_tok(&s, &l2) != NULL) {
                    st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: vertex row has more than 3 numbers", path, ln);
                    goto out;
                }
            } else if (P->fline.n < bare_nf) {
                long long raw[3];
                st = read_tri(path, ln, &s, 0, P, raw, err);
                if (st == AMIGO_OK) st = push_face(path, ln, raw, P, err);
                if (st != AMIGO_OK) goto out;
            } else {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: extra data after the %zu vertex and %zu face rows "
                                      "announced in the header", path, ln, bare_nv, bare_nf);
                goto out;
            }
        }
    }
    if (ferror(fp)) {
        st = amigo_errbuf_set(err, AMIGO_ERR_IO, "%s:%zu: read error", path, ln);
        goto out;
    }
    if (format == FMT_UNKNOWN) {
        st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: empty file: no vertices or faces", path, ln ? ln : 1);
        goto out;
    }
    if (format == FMT_BARE && (P->vline.n < bare_nv || P->fline.n < bare_nf)) {
        st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: truncated file: header announces %zu vertices and %zu faces, "
                              "found %zu and %zu", path, ln, bare_nv, bare_nf, P->vline.n, P->fline.n);
        goto out;
    }
    if (P->vline.n == 0 || P->fline.n == 0) {
        st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: file has %zu vertices and %zu faces", path, ln, P->vline.n,
                              P->fline.n);
        goto out;
    }
out:
    free(line);
    *n_lines = ln;
    return st;
}

amigo_status amigo_shape_load(const char *path, const amigo_shape_load_opts *opts, amigo_shape *out,
                              amigo_errbuf *err)
{
    if (path == NULL || out == NULL) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "amigo_shape_load: NULL argument");
    amigo_shape_load_opts o = opts ? *opts : amigo_shape_load_opts_default();
    if ((o.units != AMIGO_SHAPE_UNITS_KM && o.units != AMIGO_SHAPE_UNITS_M) || (o.zero_based != 0 && o.zero_based != 1) ||
        (o.flip_inward != 0 && o.flip_inward != 1))
        return amigo_errbuf_set(err, AMIGO_ERR_PARAM, "%s: invalid load options", path);
    FILE *fp = fopen(path, "r");
    if (fp == NULL) return amigo_errbuf_set(err, AMIGO_ERR_IO, "%s:0: cannot open: %s", path, strerror(errno));
    parsed P;
    memset(&P, 0, sizeof P);
    size_t nl = 0;
    amigo_status st = parse_file(path, fp, &P, &nl, err);
    fclose(fp);
    if (st != AMIGO_OK) {
        parsed_free(&P);
        return st;
    }
    size_t nv = P.vline.n, nf = P.fline.n;
    /* index base: convert and catch the wrong choice */
    for (size_t k = 0; k < 3 * nf; ++k) {
        uint32_t raw = P.f.p[k];
        size_t ln = P.fline.p[k / 3];
        if (!o.zero_based) {
            if (raw == 0) {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: face index 0 in a file read as one-based: the file "
                                      "looks zero-based (use the zero-based option)", path, ln);
                break;
            }
            if (raw > nv) {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: face index %lu out of range 1..%zu", path, ln,
                                      (unsigned long)raw, nv);
                break;
            }
            P.f.p[k] = raw - 1;
        } else {
            if (raw == nv) {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: face index %lu == number of vertices in a file read "
                                      "as zero-based: the file looks one-based (drop the zero-based option)", path, ln,
                                      (unsigned long)raw);
                break;
            }
            if (raw > nv) {
                st = amigo_errbuf_set(err, AMIGO_ERR_PARSE, "%s:%zu: face index %lu out of range 0..%zu", path, ln,
                                      (unsigned long)raw, nv - 1);
                break;
            }
        }
    }
    if (st != AMIGO_OK) {
        parsed_free(&P);
        return st;
    }
    double scale = o.units == AMIGO_SHAPE_UNITS_KM ? 1000.0 : 1.0;
    for (size_t i = 0; i < 3 * nv; ++i) P.v.p[i] *= scale;
    where w = { path, P.fline.p, P.vline.p, o.zero_based ? 0 : 1 };
    st = validate_mesh(nv, P.v.p, nf, P.f.p, o.flip_inward, &w, err);
    free(P.fline.p);
    free(P.vline.p);
    if (st < 0) {
        free(P.v.p);
        free(P.f.p);
        return st;
    }
    out->n_vertices = nv;
    out->n_faces = nf;
    out->v_PO_A_m = P.v.p;
    out->faces = P.f.p;
    return st;
}

/* ------------------------------------------------------------------------------------------------ */
/* mass properties                                                                                  */

static int shape_ok(const amigo_shape *s)
{
    return s != NULL && s->v_PO_A_m != NULL && s->faces != NULL && s->n_vertices >= 4 && s->n_faces >= 4;
}

/**
 * Volume, first and second moments per unit density, from the signed tetrahedra (o, a, b, c) with
 * o = the mean vertex (reduces cancellation): int dV, int x dV, int x x^T dV (all about o).
 */
static void moments(const amigo_shape *s, double o[3], double *vol, double m1[3], double m2[9])
{
    o[0] = o[1] = o[2] = 0.0;
    for (size_t i = 0; i < s->n_vertices; ++i)
        for (int j = 0; j < 3; ++j) o[j] += s->v_PO_A_m[3 * i + j];
    for (int j = 0; j < 3; ++j) o[j] /= (double)s->n_vertices;
    *vol = 0.0;
    for (int j = 0; j < 3; ++j) m1[j] = 0.0;
    for (int j = 0; j < 9; ++j) m2[j] = 0.0;
    for (size_t k = 0; k < s->n_faces; ++k) {
        double a[3], b[3], c[3], x[3], sum[3];
        amigo_v3_sub(a, s->v_PO_A_m + 3 * s->faces[3 * k], o);
        amigo_v3_sub(b, s->v_PO_A_m + 3 * s->faces[3 * k + 1], o);
        amigo_v3_sub(c, s->v_PO_A_m + 3 * s->faces[3 * k + 2], o);
        amigo_v3_cross(x, b, c);
        double vt = amigo_v3_dot(a, x) / 6.0;
        *vol += vt;
        for (int j = 0; j < 3; ++j) {
            sum[j] = a[j] + b[j] + c[j];
            m1[j] += vt * sum[j] / 4.0;
        }
        /* int x x^T over tetra (0,a,b,c) = V/20 (a a^T + b b^T + c c^T + s s^T) */
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                m2[3 * i + j] += vt / 20.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + sum[i] * sum[j]);
    }
}

/** Second moment per unit mass about the centre of mass, and the CoM. @return volume */
static double central_moments(const amigo_shape *s, double com[3], double cm2[9])
{
    double o[3], vol, m1[3], m2[9];
    moments(s, o, &vol, m1, m2);
    double d[3];
    for (int j = 0; j < 3; ++j) d[j] = m1[j] / vol;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) cm2[3 * i + j] = m2[3 * i + j] / vol - d[i] * d[j];
    for (int j = 0; j < 3; ++j) com[j] = o[j] + d[j];
    return vol;
}

amigo_status amigo_shape_massprops_compute(const amigo_shape *s, double density_kgm3, amigo_shape_massprops *out)
{
    if (s == NULL || out == NULL || s->v_PO_A_m == NULL || s->faces == NULL) return AMIGO_ERR_NULL;
    if (!shape_ok(s)) return AMIGO_ERR_PARAM;
    if (!isfinite(density_kgm3)) return AMIGO_ERR_NONFINITE;
    if (!(density_kgm3 > 0.0)) return AMIGO_ERR_RANGE;
    double com[3], c[9];
    double vol = central_moments(s, com, c);
    if (!(vol > 0.0)) return AMIGO_ERR_RANGE;
    double m = density_kgm3 * vol;
    double tr = c[0] + c[4] + c[8];
    out->volume_m3 = vol;
    out->mass_kg = m;
    amigo_v3_copy(out->com_PO_A_m, com);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double cij = 0.5 * (c[3 * i + j] + c[3 * j + i]);
            out->inertia_C_A_kgm2[3 * i + j] = m * ((i == j ? tr : 0.0) - cij);
        }
    return AMIGO_OK;
}

amigo_status amigo_shape_degree2_compute(const amigo_shape *s, double r_ref_m, amigo_shape_degree2 *out)
{
    if (s == NULL || out == NULL || s->v_PO_A_m == NULL || s->faces == NULL) return AMIGO_ERR_NULL;
    if (!shape_ok(s)) return AMIGO_ERR_PARAM;
    if (!isfinite(r_ref_m)) return AMIGO_ERR_NONFINITE;
    if (!(r_ref_m > 0.0)) return AMIGO_ERR_RANGE;
    double com[3], c[9];
    double vol = central_moments(s, com, c);
    if (!(vol > 0.0)) return AMIGO_ERR_RANGE;
    /* Unnormalised Stokes coefficients from the second moments per unit mass about the CoM
     * (Kaula's expansion of U = GM/r sum (R/r)^n P_nm (C cos + S sin)):
     * C20 = (<z^2> - (<x^2>+<y^2>)/2)/R^2, C21 = <xz>/R^2, S21 = <yz>/R^2,
     * C22 = (<x^2>-<y^2>)/(4R^2), S22 = <xy>/(2R^2). */
    double R2 = r_ref_m * r_ref_m;
    out->r_ref_m = r_ref_m;
    out->C20 = (c[8] - 0.5 * (c[0] + c[4])) / R2;
    out->C21 = c[2] / R2;
    out->S21 = c[5] / R2;
    out->C22 = (c[0] - c[4]) / (4.0 * R2);
    out->S22 = c[1] / (2.0 * R2);
    return AMIGO_OK;
}
