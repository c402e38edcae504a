/* Unit tests of shape.h: readers, validation messages, mass properties, degree-2 coefficients.
 *
 * References and tolerances:
 *  - every shipped mesh loads with its documented vertex/face counts (PROVENANCE.md), and the Itokawa
 *    Q64 volume equals the documented 0.0177856 km^3 to the 6 digits printed there;
 *  - malformed files (written to a temporary directory by the tests) are refused with the status and
 *    a message naming the file, the line and the problem;
 *  - mass properties of the cube [-1,1]^3 and the Tsoulis prism against closed forms (volume a b c,
 *    centre of the box, I = m (b^2 + c^2) / 12 ...): exact up to rounding of O(10) tetrahedra, so 1e-13
 *    relative;
 *  - degree-2 coefficients of a box (half-extents a, b, c) rotated about z by theta and translated:
 *    <x^2> = a^2/3, ..., C20 = (c^2 - (a^2 + b^2)/2) / (3 R^2), C22 = (a^2 - b^2) cos(2 theta) / (12 R^2),
 *    S22 = (a^2 - b^2) sin(2 theta) / (12 R^2), C21 = S21 = 0; rounding only: 1e-13 (absolute on O(0.1)
 *    coefficients).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>

#include "amigo_check.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"

#define DATA AMIGO_DATA_DIR

static char g_dir[256];

static void remove_dir(void)
{
    DIR *d = opendir(g_dir);
    if (d == NULL) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        char p[600];
        snprintf(p, sizeof p, "%s/%s", g_dir, e->d_name);
        unlink(p);
    }
    closedir(d);
    rmdir(g_dir);
}

static void make_dir(void)
{
    snprintf(g_dir, sizeof g_dir, "/tmp/amigo_test_shape_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(g_dir));
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fputs(text, fp);
    fclose(fp);
}

/* the cube [-1,1]^3 of esa_cube_edge2.obj, one-based, outward */
static const char *CUBE_V = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
static const char *CUBE_F[12] = { "2 4 3", "1 4 2", "1 2 6", "1 6 5", "1 8 4", "1 5 8",
                                  "2 3 7", "2 7 6", "3 4 7", "4 8 7", "5 6 7", "5 7 8" };

/* cube text with face k replaced by `repl` (NULL = drop it, "" = keep all) plus `extra` lines */
static void cube_text(char *buf, size_t len, int k, const char *repl, const char *extra)
{
    size_t n = (size_t)snprintf(buf, len, "# test cube\n%s", CUBE_V);
    for (int i = 0; i < 12; ++i) {
        if (i == k && repl == NULL) continue;
        n += (size_t)snprintf(buf + n, len - n, "f %s\n", i == k ? repl : CUBE_F[i]);
    }
    if (extra) snprintf(buf + n, len - n, "%s", extra);
}

/* load `text` as file `name`; expect status `st`; message must contain path, ":line:" and `problem` */
static void expect_refused(const char *name, const char *text, const amigo_shape_load_opts *o, amigo_status st, int line,
                           const char *problem)
{
    char path[512], tag[32];
    snprintf(path, sizeof path, "%s/%s", g_dir, name);
    write_file(path, text);
    amigo_shape s;
    memset(&s, 0x77, sizeof s);
    amigo_shape snap = s;
    amigo_errbuf eb = { { 0 } };
    amigo_status got = amigo_shape_load(path, o, &s, &eb);
    ck_assert_msg(got == st, "%s: status %d (%s), expected %d; msg: %s", name, got, amigo_status_str(got), st, eb.msg);
    ck_assert_msg(memcmp(&s, &snap, sizeof s) == 0, "%s: output written on failure", name);
    ck_assert_msg(strncmp(eb.msg, path, strlen(path)) == 0, "%s: message does not start with the file: %s", name, eb.msg);
    snprintf(tag, sizeof tag, ":%d: ", line);
    ck_assert_msg(strstr(eb.msg, tag) != NULL, "%s: message lacks line %d: %s", name, line, eb.msg);
    ck_assert_msg(strstr(eb.msg, problem) != NULL, "%s: message lacks '%s': %s", name, problem, eb.msg);
}

static amigo_shape load_ok(const char *path, amigo_shape_units u, int zero_based, amigo_status expect)
{
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = u;
    o.zero_based = zero_based;
    amigo_shape s;
    amigo_errbuf eb = { { 0 } };
    amigo_status st = amigo_shape_load(path, &o, &s, &eb);
    ck_assert_msg(st == expect, "%s: %s (%s)", path, amigo_status_str(st), eb.msg);
    return s;
}

START_TEST(shipped_meshes_load)
{
    struct { const char *f; int zb; size_t nv, nf; } m[] = {
        { "shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj", 0, 24578, 49152 },
        { "shapes/itokawa_geodesynets_8112v_16220f_km.obj", 0, 8112, 16220 },
        { "shapes/itokawa_geodesynets_813v_1622f_km.obj", 0, 813, 1622 },
        { "shapes/itokawa_ostro2004_radar_6098v_12192f_km.tab", 0, 6098, 12192 },
        { "shapes/bennu_osirisrex_geodesynets_7374v_14744f_km.obj", 0, 7374, 14744 },
        { "shapes/bennu_osirisrex_geodesynets_739v_1474f_km.obj", 0, 739, 1474 },
        { "shapes/eros_856v_1708f_km_basilisk.txt", 0, 856, 1708 },
        { "shapes/eros_basilisk_3897v_7790f_km_0based.tab", 1, 3897, 7790 },
        { "shapes/castalia_hudson1994_2048v_4092f_km.obj", 0, 2048, 4092 },
        { "shapes/test_solids/skulumani_cube.obj", 0, 8, 12 },
        { "shapes/test_solids/skulumani_octahedron.obj", 0, 6, 8 },
    };
    for (size_t i = 0; i < sizeof m / sizeof m[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", DATA, m[i].f);
        amigo_shape s = load_ok(path, AMIGO_SHAPE_UNITS_KM, m[i].zb, AMIGO_OK);
        ck_assert_uint_eq(s.n_vertices, m[i].nv);
        ck_assert_uint_eq(s.n_faces, m[i].nf);
        if (i == 0) {
            amigo_shape_massprops mp;
            ck_assert_int_eq(amigo_shape_massprops_compute(&s, 1950.0, &mp), AMIGO_OK);
            ck_assert_double_eq_tol(mp.volume_m3, 1.77856e7, 50.0); /* half a unit of the 6th digit printed */
            ck_assert_double_eq_tol(mp.mass_kg, 1950.0 * mp.volume_m3, 1e-12 * mp.mass_kg);
        }
        amigo_shape_free(&s);
        ck_assert_ptr_null(s.v_PO_A_m);
    }
}
END_TEST

START_TEST(index_base_check)
{
    /* the zero-based Eros file read as one-based is refused with a hint */
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    amigo_shape s;
    amigo_errbuf eb = { { 0 } };
    const char *eros = DATA "/shapes/eros_basilisk_3897v_7790f_km_0based.tab";
    ck_assert_int_eq(amigo_shape_load(eros, &o, &s, &eb), AMIGO_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(eb.msg, eros));
    ck_assert_ptr_nonnull(strstr(eb.msg, "zero-based"));
    ck_assert_ptr_nonnull(strstr(eb.msg, ":3898: ")); /* first face line (3897 vertex lines before it) */
    /* a one-based file read as zero-based: index == nv */
    o.zero_based = 1;
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/esa_cube_edge2.obj", &o, &s, &eb), AMIGO_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(eb.msg, "one-based"));
    /* the bare format is one-based too */
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/eros_856v_1708f_km_basilisk.txt", &o, &s, &eb), AMIGO_ERR_PARSE);
    ck_assert_ptr_nonnull(strstr(eb.msg, "one-based"));
}
END_TEST

START_TEST(obj_forms_and_units)
{
    make_dir();
    char text[4096], path[512];
    /* f a/b/c, a//c, a/b forms, vn/vt/o/g/s/usemtl records, comments, trailing comments, CRLF, metres */
    snprintf(text, sizeof text,
             "# comment\nmtllib x.mtl\no cube\n%svn 0 0 1\nvt 0 0\ng faces\ns off\nusemtl m\n"
             "f 2/1/1 4/1/1 3/1/1\nf 1//1 4//1 2//1\nf 1/2 2/2 6/2\nf 1 6 5 # trailing comment\r\n"
             "f 1 8 4\nf 1 5 8\nf 2 3 7\nf 2 7 6\nf 3 4 7\nf 4 8 7\nf 5 6 7\nf 5 7 8\n",
             CUBE_V);
    snprintf(path, sizeof path, "%s/forms.obj", g_dir);
    write_file(path, text);
    amigo_shape s = load_ok(path, AMIGO_SHAPE_UNITS_M, 0, AMIGO_OK);
    ck_assert_uint_eq(s.n_faces, 12);
    ck_assert_double_eq(s.v_PO_A_m[0], -1.0);
    ck_assert_uint_eq(s.faces[0], 1);
    amigo_shape_free(&s);
    /* km scaling */
    s = load_ok(path, AMIGO_SHAPE_UNITS_KM, 0, AMIGO_OK);
    ck_assert_double_eq(s.v_PO_A_m[0], -1000.0);
    amigo_shape_free(&s);
    /* bare "nv nf" format */
    snprintf(text, sizeof text, "8 12\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
                                "2 4 3\n1 4 2\n1 2 6\n1 6 5\n1 8 4\n1 5 8\n2 3 7\n2 7 6\n3 4 7\n4 8 7\n5 6 7\n5 7 8");
    snprintf(path, sizeof path, "%s/bare.txt", g_dir);
    write_file(path, text);
    s = load_ok(path, AMIGO_SHAPE_UNITS_M, 0, AMIGO_OK);
    ck_assert_uint_eq(s.n_vertices, 8);
    amigo_shape_free(&s);
    /* zero-based v/f */
    snprintf(text, sizeof text, "%sf 1 3 2\nf 0 3 1\nf 0 1 5\nf 0 5 4\nf 0 7 3\nf 0 4 7\nf 1 2 6\nf 1 6 5\nf 2 3 6\nf 3 7 6\n"
                                "f 4 5 6\nf 4 6 7\n", CUBE_V);
    snprintf(path, sizeof path, "%s/zero.tab", g_dir);
    write_file(path, text);
    s = load_ok(path, AMIGO_SHAPE_UNITS_M, 1, AMIGO_OK);
    amigo_shape_free(&s);
}
END_TEST

START_TEST(malformed_files_refused)
{
    make_dir();
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = AMIGO_SHAPE_UNITS_M;
    char t[4096];
    /* line numbers: line 1 is the comment, 2-9 vertices, 10-21 faces, 22+ extra */
    expect_refused("empty.obj", "", &o, AMIGO_ERR_PARSE, 1, "empty file");
    expect_refused("comments.obj", "# nothing\n\n# here\n", &o, AMIGO_ERR_PARSE, 3, "empty file");
    expect_refused("trunc_v.obj", "v 0 0 0\nv 1 0 0\nv 0 1", &o, AMIGO_ERR_PARSE, 3, "truncated vertex");
    cube_text(t, sizeof t, 11, "5 7", NULL);
    expect_refused("trunc_f.obj", t, &o, AMIGO_ERR_PARSE, 21, "truncated face");
    expect_refused("nan.obj", "v 0 0 0\nv nan 0 0\n", &o, AMIGO_ERR_PARSE, 2, "non-finite");
    expect_refused("inf.obj", "v 0 0 0\nv 1 inf 0\n", &o, AMIGO_ERR_PARSE, 2, "non-finite");
    expect_refused("badnum.obj", "v 0 0 0\nv 1 0 0x\n", &o, AMIGO_ERR_PARSE, 2, "bad vertex coordinate");
    cube_text(t, sizeof t, 4, "1 9 4", NULL);
    expect_refused("range.obj", t, &o, AMIGO_ERR_PARSE, 14, "out of range");
    cube_text(t, sizeof t, 4, "1 0 4", NULL);
    expect_refused("zero_in_one_based.obj", t, &o, AMIGO_ERR_PARSE, 14, "zero-based");
    cube_text(t, sizeof t, 2, "1 2 -6", NULL);
    expect_refused("negative.obj", t, &o, AMIGO_ERR_PARSE, 12, "negative");
    cube_text(t, sizeof t, 2, "1 2 x", NULL);
    expect_refused("badidx.obj", t, &o, AMIGO_ERR_PARSE, 12, "bad face index");
    cube_text(t, sizeof t, 2, "1 2 6 5", NULL);
    expect_refused("quad.obj", t, &o, AMIGO_ERR_UNSUPPORTED, 12, "only triangles");
    expect_refused("unknown.obj", "hello world\n", &o, AMIGO_ERR_PARSE, 1, "unknown shape format");
    cube_text(t, sizeof t, -1, "", "xyz 1 2\n");
    expect_refused("record.obj", t, &o, AMIGO_ERR_PARSE, 22, "unexpected record");
    /* mesh problems */
    cube_text(t, sizeof t, 11, NULL, NULL); /* drop the last face (5 7 8): edges 5-8, 7-8, 5-7 once */
    expect_refused("open.obj", t, &o, AMIGO_ERR_MESH, 20, "open mesh"); /* edge 5-7 now only in 5 6 7 */
    cube_text(t, sizeof t, -1, "", "f 1 2 7\n"); /* edge 1-2 now in three faces */
    expect_refused("nonmanifold.obj", t, &o, AMIGO_ERR_MESH, 22, "non-manifold");
    cube_text(t, sizeof t, 3, "1 5 6", NULL); /* one face reversed */
    expect_refused("winding.obj", t, &o, AMIGO_ERR_MESH, 15, "inconsistent winding"); /* edge 1-5 as in 1 5 8 */
    cube_text(t, sizeof t, 3, "1 6 6", NULL);
    expect_refused("repeat.obj", t, &o, AMIGO_ERR_MESH, 13, "degenerate face");
    cube_text(t, sizeof t, -1, "", "f 1 2 6\n");
    expect_refused("duplicate.obj", t, &o, AMIGO_ERR_MESH, 22, "duplicate face");
    /* collinear face: a 9th vertex on the edge 1-2 (line 22), face 1 9 2 at line 23 */
    cube_text(t, sizeof t, -1, "", "v 0 -1 -1\nf 1 9 2\n");
    expect_refused("collinear.obj", t, &o, AMIGO_ERR_MESH, 23, "zero area");
    cube_text(t, sizeof t, -1, "", "v 5 5 5\n");
    expect_refused("unused.obj", t, &o, AMIGO_ERR_MESH, 22, "used by no face");
    /* inward: every face reversed -> refused; flipped on request */
    {
        size_t n = (size_t)snprintf(t, sizeof t, "# inward\n%s", CUBE_V);
        for (int i = 0; i < 12; ++i) {
            int a, b, c;
            sscanf(CUBE_F[i], "%d %d %d", &a, &b, &c);
            n += (size_t)snprintf(t + n, sizeof t - n, "f %d %d %d\n", a, c, b);
        }
    }
    expect_refused("inward.obj", t, &o, AMIGO_ERR_MESH, 10, "inward winding");
    {
        char path[512];
        snprintf(path, sizeof path, "%s/inward.obj", g_dir);
        amigo_shape_load_opts of = o;
        of.flip_inward = 1;
        amigo_shape s;
        amigo_errbuf eb = { { 0 } };
        ck_assert_int_eq(amigo_shape_load(path, &of, &s, &eb), AMIGO_INFO_FLIPPED);
        amigo_shape_massprops mp;
        ck_assert_int_eq(amigo_shape_massprops_compute(&s, 1.0, &mp), AMIGO_OK);
        ck_assert_double_eq_tol(mp.volume_m3, 8.0, 1e-13);
        amigo_shape_free(&s);
    }
    /* bare format: truncated, extra rows */
    expect_refused("bare_trunc.txt", "8 12\n-1 -1 -1\n1 -1 -1\n1 1 -1\n", &o, AMIGO_ERR_PARSE, 4, "truncated file");
    expect_refused("bare_short_row.txt", "4 4\n0 0 0\n1 0\n", &o, AMIGO_ERR_PARSE, 3, "truncated vertex");
    expect_refused("bare_long_row.txt", "4 4\n0 0 0 7\n", &o, AMIGO_ERR_PARSE, 2, "more than 3 numbers");
    expect_refused("bare_extra.txt", "4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n1 2 4\n1 4 3\n2 3 4\n1 2 3\n", &o,
                   AMIGO_ERR_PARSE, 10, "extra data");
    /* too small to be closed */
    expect_refused("tiny.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &o, AMIGO_ERR_MESH, 4, "at least 4");
    /* NUL byte */
    {
        char path[512];
        snprintf(path, sizeof path, "%s/nul.obj", g_dir);
        FILE *fp = fopen(path, "wb");
        ck_assert_ptr_nonnull(fp);
        fwrite("v 0 0 0\nv 1\0 0 0\n", 1, 17, fp);
        fclose(fp);
        amigo_shape s;
        amigo_errbuf eb = { { 0 } };
        ck_assert_int_eq(amigo_shape_load(path, &o, &s, &eb), AMIGO_ERR_PARSE);
        ck_assert_ptr_nonnull(strstr(eb.msg, ":2: "));
        ck_assert_ptr_nonnull(strstr(eb.msg, "NUL"));
    }
    /* a file that cannot be opened */
    {
        char path[512];
        snprintf(path, sizeof path, "%s/does_not_exist.obj", g_dir);
        amigo_shape s;
        amigo_errbuf eb = { { 0 } };
        ck_assert_int_eq(amigo_shape_load(path, &o, &s, &eb), AMIGO_ERR_IO);
        ck_assert_ptr_nonnull(strstr(eb.msg, path));
        ck_assert_ptr_nonnull(strstr(eb.msg, "cannot open"));
    }
    /* the shipped Ostro radar model truncated in the middle of its face list: open mesh, named line */
    {
        FILE *in = fopen(DATA "/shapes/itokawa_ostro2004_radar_6098v_12192f_km.tab", "r");
        ck_assert_ptr_nonnull(in);
        char path[512];
        snprintf(path, sizeof path, "%s/ostro_truncated.tab", g_dir);
        FILE *out = fopen(path, "w");
        ck_assert_ptr_nonnull(out);
        char line[256];
        for (int i = 0; i < 6098 + 9000 && fgets(line, sizeof line, in); ++i) fputs(line, out);
        fputs("f 1 2", out); /* cut in the middle of a line */
        fclose(in);
        fclose(out);
        amigo_shape s;
        amigo_errbuf eb = { { 0 } };
        ck_assert_int_eq(amigo_shape_load(path, NULL, &s, &eb), AMIGO_ERR_PARSE);
        ck_assert_ptr_nonnull(strstr(eb.msg, ":15099: truncated face"));
    }
}
END_TEST

START_TEST(from_arrays_validation)
{
    const double v[24] = { -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1 };
    uint32_t f[36];
    for (int i = 0; i < 12; ++i) {
        int a, b, c;
        sscanf(CUBE_F[i], "%d %d %d", &a, &b, &c);
        f[3 * i] = (uint32_t)a - 1;
        f[3 * i + 1] = (uint32_t)b - 1;
        f[3 * i + 2] = (uint32_t)c - 1;
    }
    amigo_shape s;
    amigo_errbuf eb = { { 0 } };
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, f, 0, &s, &eb), AMIGO_OK);
    ck_assert_uint_eq(s.n_faces, 12);
    amigo_shape_free(&s);
    amigo_shape_free(NULL);
    /* negative statuses */
    ck_assert_int_eq(amigo_shape_from_arrays(8, NULL, 12, f, 0, &s, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, NULL, 0, &s, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, f, 0, NULL, &eb), AMIGO_ERR_NULL);
#if SIZE_MAX > UINT32_MAX
    /* counts beyond 32-bit indices are refused before the arrays are read */
    ck_assert_int_eq(amigo_shape_from_arrays((size_t)UINT32_MAX + 1, v, 12, f, 0, &s, &eb), AMIGO_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(eb.msg, "too many"));
#endif
    double vn[24];
    memcpy(vn, v, sizeof vn);
    vn[7] = NAN;
    ck_assert_int_eq(amigo_shape_from_arrays(8, vn, 12, f, 0, &s, &eb), AMIGO_ERR_NONFINITE);
    ck_assert_ptr_nonnull(strstr(eb.msg, "vertex 3"));
    uint32_t fb[36];
    memcpy(fb, f, sizeof fb);
    fb[5] = 8;
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, fb, 0, &s, &eb), AMIGO_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(eb.msg, "face 2"));
    memcpy(fb, f, sizeof fb);
    fb[4] = fb[3];
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, fb, 0, &s, &eb), AMIGO_ERR_MESH);
    ck_assert_ptr_nonnull(strstr(eb.msg, "<arrays>:face 2: degenerate"));
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 11, f, 0, &s, &eb), AMIGO_ERR_MESH);
    ck_assert_ptr_nonnull(strstr(eb.msg, "open mesh"));
    /* inward (every face reversed): refused, flipped on request */
    for (int i = 0; i < 12; ++i) {
        fb[3 * i] = f[3 * i];
        fb[3 * i + 1] = f[3 * i + 2];
        fb[3 * i + 2] = f[3 * i + 1];
    }
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, fb, 0, &s, &eb), AMIGO_ERR_MESH);
    ck_assert_ptr_nonnull(strstr(eb.msg, "inward"));
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, fb, 1, &s, &eb), AMIGO_INFO_FLIPPED);
    for (int k = 0; k < 36; ++k) ck_assert_uint_eq(s.faces[k], f[k]); /* flipping restores the outward order */
    amigo_shape_free(&s);
    /* flat (zero-volume) closed surface: two triangles back to back... needs 4 faces: a doubly covered
       square is refused (duplicate faces by vertex set) */
    const double vf[12] = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
    const uint32_t ff[12] = { 0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2 };
    ck_assert_int_eq(amigo_shape_from_arrays(4, vf, 4, ff, 0, &s, &eb), AMIGO_ERR_MESH);
    ck_assert_ptr_nonnull(strstr(eb.msg, "duplicate face"));
    /* load(): NULL arguments and bad options */
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    ck_assert_int_eq(o.units, AMIGO_SHAPE_UNITS_KM);
    ck_assert_int_eq(o.zero_based, 0);
    ck_assert_int_eq(o.flip_inward, 0);
    ck_assert_int_eq(amigo_shape_load(NULL, &o, &s, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/esa_cube_edge2.obj", &o, NULL, &eb), AMIGO_ERR_NULL);
    o.units = (amigo_shape_units)9;
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/esa_cube_edge2.obj", &o, &s, &eb), AMIGO_ERR_PARAM);
    o = amigo_shape_load_opts_default();
    o.zero_based = 2;
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/esa_cube_edge2.obj", &o, &s, NULL), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(massprops_closed_forms)
{
    amigo_shape s = load_ok(DATA "/shapes/test_solids/esa_cube_edge2.obj", AMIGO_SHAPE_UNITS_M, 0, AMIGO_OK);
    amigo_shape_massprops mp;
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, 3.0, &mp), AMIGO_OK);
    ck_assert_double_eq_tol(mp.volume_m3, 8.0, 1e-13 * 8);
    ck_assert_double_eq_tol(mp.mass_kg, 24.0, 1e-13 * 24);
    for (int j = 0; j < 3; ++j) ck_assert_double_eq_tol(mp.com_PO_A_m[j], 0.0, 1e-14);
    double I = 24.0 * (4.0 + 4.0) / 12.0;
    for (int i = 0; i < 9; ++i) ck_assert_double_eq_tol(mp.inertia_C_A_kgm2[i], (i % 4 == 0) ? I : 0.0, 1e-13 * I);
    amigo_shape_free(&s);
    /* Tsoulis prism x[-20,0] y[0,10] z[15,25] at 2670 kg/m^3 */
    s = load_ok(DATA "/shapes/test_solids/tsoulis_prism_20x10x10.obj", AMIGO_SHAPE_UNITS_M, 0, AMIGO_OK);
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, 2670.0, &mp), AMIGO_OK);
    double m = 2670.0 * 2000.0;
    ck_assert_double_eq_tol(mp.volume_m3, 2000.0, 1e-13 * 2000);
    ck_assert_double_eq_tol(mp.com_PO_A_m[0], -10.0, 1e-12);
    ck_assert_double_eq_tol(mp.com_PO_A_m[1], 5.0, 1e-12);
    ck_assert_double_eq_tol(mp.com_PO_A_m[2], 20.0, 1e-12);
    double Ix = m * (100 + 100) / 12.0, Iy = m * (400 + 100) / 12.0, Iz = m * (400 + 100) / 12.0;
    double ref[9] = { Ix, 0, 0, 0, Iy, 0, 0, 0, Iz };
    for (int i = 0; i < 9; ++i) ck_assert_double_eq_tol(mp.inertia_C_A_kgm2[i], ref[i], 1e-12 * Iy);
    /* negative statuses; outputs untouched */
    amigo_shape_massprops snap;
    memset(&snap, 0x3c, sizeof snap);
    mp = snap;
    ck_assert_int_eq(amigo_shape_massprops_compute(NULL, 1.0, &mp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, 1.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, NAN, &mp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, 0.0, &mp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_shape_massprops_compute(&s, -1.0, &mp), AMIGO_ERR_RANGE);
    amigo_shape bad = s;
    bad.n_faces = 2;
    ck_assert_int_eq(amigo_shape_massprops_compute(&bad, 1.0, &mp), AMIGO_ERR_PARAM);
    bad = s;
    bad.v_PO_A_m = NULL;
    ck_assert_int_eq(amigo_shape_massprops_compute(&bad, 1.0, &mp), AMIGO_ERR_NULL);
    ck_assert(memcmp(&mp, &snap, sizeof mp) == 0);
    amigo_shape_free(&s);
}
END_TEST

/* box of half-extents a, b, c rotated by th about z, centred at c0 */
static void box_arrays(double a, double b, double c, double th, const double c0[3], double v[24], uint32_t f[36])
{
    static const int sx[8] = { -1, 1, 1, -1, -1, 1, 1, -1 }, sy[8] = { -1, -1, 1, 1, -1, -1, 1, 1 },
                     sz[8] = { -1, -1, -1, -1, 1, 1, 1, 1 };
    for (int i = 0; i < 8; ++i) {
        double x = a * sx[i], y = b * sy[i], z = c * sz[i];
        v[3 * i] = c0[0] + cos(th) * x - sin(th) * y;
        v[3 * i + 1] = c0[1] + sin(th) * x + cos(th) * y;
        v[3 * i + 2] = c0[2] + z;
    }
    for (int i = 0; i < 12; ++i) {
        int p, q, r;
        sscanf(CUBE_F[i], "%d %d %d", &p, &q, &r);
        f[3 * i] = (uint32_t)p - 1;
        f[3 * i + 1] = (uint32_t)q - 1;
        f[3 * i + 2] = (uint32_t)r - 1;
    }
}

START_TEST(degree2_box_closed_form)
{
    const double a = 300, b = 200, c = 120, th = 0.3, R = 250;
    const double c0[3] = { 40, -25, 10 };
    double v[24];
    uint32_t f[36];
    box_arrays(a, b, c, th, c0, v, f);
    amigo_shape s;
    ck_assert_int_eq(amigo_shape_from_arrays(8, v, 12, f, 0, &s, NULL), AMIGO_OK);
    amigo_shape_degree2 d;
    ck_assert_int_eq(amigo_shape_degree2_compute(&s, R, &d), AMIGO_OK);
    double C20 = (c * c - 0.5 * (a * a + b * b)) / (3 * R * R);
    double C22 = (a * a - b * b) * cos(2 * th) / (12 * R * R);
    double S22 = (a * a - b * b) * sin(2 * th) / (12 * R * R);
    ck_assert_double_eq(d.r_ref_m, R);
    ck_assert_double_eq_tol(d.C20, C20, 1e-13);
    ck_assert_double_eq_tol(d.C22, C22, 1e-13);
    ck_assert_double_eq_tol(d.S22, S22, 1e-13);
    ck_assert_double_eq_tol(d.C21, 0.0, 1e-13);
    ck_assert_double_eq_tol(d.S21, 0.0, 1e-13);
    /* C21/S21 of a box tilted about x: <yz> = (b^2 - c^2)/3 sin cos -> S21 = <yz>/R^2; check the sign
       through a rotation of the vertices about x by 0.2 rad */
    double vt[24];
    const double ph = 0.2;
    box_arrays(a, b, c, 0.0, (double[3]){ 0, 0, 0 }, vt, f);
    for (int i = 0; i < 8; ++i) {
        double y = vt[3 * i + 1], z = vt[3 * i + 2];
        vt[3 * i + 1] = cos(ph) * y - sin(ph) * z;
        vt[3 * i + 2] = sin(ph) * y + cos(ph) * z;
    }
    amigo_shape s2;
    ck_assert_int_eq(amigo_shape_from_arrays(8, vt, 12, f, 0, &s2, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_shape_degree2_compute(&s2, R, &d), AMIGO_OK);
    ck_assert_double_eq_tol(d.S21, (b * b - c * c) / 3.0 * sin(ph) * cos(ph) / (R * R), 1e-13);
    ck_assert_double_eq_tol(d.C21, 0.0, 1e-13);
    amigo_shape_free(&s2);
    /* negative statuses */
    amigo_shape_degree2 snap;
    memset(&snap, 0x2b, sizeof snap);
    d = snap;
    ck_assert_int_eq(amigo_shape_degree2_compute(NULL, R, &d), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_degree2_compute(&s, R, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_shape_degree2_compute(&s, NAN, &d), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_shape_degree2_compute(&s, 0.0, &d), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_shape_degree2_compute(&s, -3.0, &d), AMIGO_ERR_RANGE);
    amigo_shape bad = s;
    bad.n_vertices = 3;
    ck_assert_int_eq(amigo_shape_degree2_compute(&bad, R, &d), AMIGO_ERR_PARAM);
    bad = s;
    bad.faces = NULL;
    ck_assert_int_eq(amigo_shape_degree2_compute(&bad, R, &d), AMIGO_ERR_NULL);
    ck_assert(memcmp(&d, &snap, sizeof d) == 0);
    amigo_shape_free(&s);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("shape");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_checked_fixture(tc, NULL, remove_dir);
    tcase_add_test(tc, shipped_meshes_load);
    tcase_add_test(tc, index_base_check);
    tcase_add_test(tc, obj_forms_and_units);
    tcase_add_test(tc, malformed_files_refused);
    tcase_add_test(tc, from_arrays_validation);
    tcase_add_test(tc, massprops_closed_forms);
    tcase_add_test(tc, degree2_box_closed_form);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
