/* Unit tests of polygrav.h (Werner & Scheeres polyhedron gravity).
 *
 * References and why the tolerances are what they are:
 *  - ESA analytic cube (data/oracles/esa_cube_analytic_density1.csv, closed-form prism solution printed
 *    with 15 digits): all 9261 points. Off the surface U and g within 1e-10 relative (issue 3), with an
 *    absolute floor of 1e-10 * G rho a (a = 1 m half-edge) for components that vanish by symmetry;
 *    the 98 points on faces/edges/vertices must be finite and within 1e-6 (same floor).
 *  - skulumani cube / inward tetrahedron / Castalia at (1,2,3) km: the independent crosscheck columns
 *    (U 17 digits, g and H printed with 11 digits, i.e. up to 5e-11 rounding): U and g at 1e-10
 *    relative, H at 1e-8 (vector / tensor norms). The oracle used G = 6.673e-20 km^3/(kg s^2); our
 *    values are rescaled by 6.673e-11 / AMIGO_G_SI. The tetrahedron is wound inward: refused unless
 *    flipped, and the oracle (evaluated on the inward mesh) has every sign flipped.
 *  - Properties: Laplacian -4 pi G rho inside and 0 outside (the solid-angle sum is 4 pi or 0 up to
 *    rounding over the faces: 1e-12 relative / 1e-12 * 4 pi G rho absolute); trace H = Laplacian off the
 *    surface (same); far field U -> GM/r and g -> -GM r/r^3 about the centre of mass with the
 *    deviation bounded by the degree-2 term, 3 (R/r)^2 with R the maximum vertex radius; central
 *    finite differences of U against g and of g against H with step h = 1e-4 L at points >= 0.1 L
 *    from the surface: truncation ~ (h/d)^2 ~ 1e-6, round-off ~ eps U / (h |g|) ~ 1e-11, so 1e-5
 *    relative to |g| (|H|); the finite-difference Jacobian of g is symmetric to the same tolerance.
 *  - Fast kernels (4-point batch and one-point) vs scalar reference: 1e-12 relative (issue 3) on random
 *    points near and far (up to 10 body radii: the edge and face sums cancel like (r/R)^2, so any two
 *    double-precision evaluations that round differently drift apart with distance; measured on
 *    itokawa_1622: <= 3e-13 at 10 R, ~1e-12 at 20 R, ~1e-11 at 50 R), and on
 *    vertices, edge midpoints and face centroids (there U, g only at edges/vertices: H diverges at an
 *    edge and the regularised value depends on how the 1e-14 on-edge test rounds). The kernel's own
 *    log/atan2 against libm: 2 ulp (4.5e-16).
 *  - Extended precision: on itokawa_1622 at 1.01 to 10 body radii, the scalar reference and both fast
 *    kernels are within 1e-12 relative of a long-double evaluation of the same sums (measured: <= 2e-13
 *    at 10 R, ~1e-15 near the body), so the fast kernels' 1e-12 agreement is agreement with the truth.
 *  - On the surface of Itokawa Q64 (vertices, edge midpoints, face centroids): U, g, H finite; U and g
 *    continuous: moving 1e-7 of the body size off the surface changes U by <= 2 |g| d and g by
 *    <= 1e-4 |g| (g is continuous, H only log-divergent at edges, so the change is O(d log d)).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/vec.h"
#include "../../src/core/polygrav_internal.h" /* amigo_polygrav_avx2_math_check (white-box) */

#define DATA AMIGO_DATA_DIR

/* pass when |x - ref| <= rtol |ref| + atol, for vectors in the Euclidean norm */
static double vdist(const double *a, const double *b, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s);
}
static double vnorm(const double *a, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += a[i] * a[i];
    return sqrt(s);
}
/* Frobenius norm of a packed symmetric tensor */
static double snorm(const double *h)
{
    return sqrt(h[0] * h[0] + h[3] * h[3] + h[5] * h[5] + 2 * (h[1] * h[1] + h[2] * h[2] + h[4] * h[4]));
}
static double sdist(const double *a, const double *b)
{
    double d[6];
    for (int i = 0; i < 6; ++i) d[i] = a[i] - b[i];
    return snorm(d);
}

static amigo_polygrav *load_model(const char *rel, amigo_shape_units u, int flip, double rho, amigo_shape *s_out)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", DATA, rel);
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = u;
    o.flip_inward = flip;
    amigo_shape s;
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_load(path, &o, &s, &eb);
    ck_assert_msg(st >= 0, "load %s: %s", path, eb.msg);
    amigo_polygrav *g = NULL;
    ck_assert_int_eq(amigo_polygrav_create(&s, rho, &g), AMIGO_OK);
    if (s_out)
        *s_out = s;
    else
        amigo_shape_free(&s);
    return g;
}

/* ------------------------------------------------------------------ ESA cube, 9261 points */

static void esa_cube_check(amigo_polygrav *g, int use_ref)
{
    FILE *fp = fopen(DATA "/oracles/esa_cube_analytic_density1.csv", "r");
    ck_assert_ptr_nonnull(fp);
    char line[512];
    int n = 0, n_surf = 0;
    const double floor_ = 1e-10 * AMIGO_G_SI * 1.0 * 1.0;
    double worst_off = 0.0, worst_on = 0.0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || line[0] == 'x') continue;
        double p[3], U, a[3];
        char loc[32];
        ck_assert_int_eq(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%31s", &p[0], &p[1], &p[2], &U, &a[0], &a[1], &a[2], loc), 8);
        amigo_field_sample f;
        ck_assert_int_eq(use_ref ? amigo_polygrav_eval_ref(g, p, &f) : amigo_polygrav_eval(g, p, &f), AMIGO_OK);
        int on = strcmp(loc, "inside") != 0 && strcmp(loc, "outside") != 0;
        double rtol = on ? 1e-6 : 1e-10;
        ck_assert(isfinite(f.U_m2ps2) && amigo_v3_isfinite(f.g_A_mps2));
        for (int i = 0; i < 6; ++i) ck_assert(isfinite(f.H_A_ps2[i]));
        ck_assert(isfinite(f.laplacian_ps2));
        double eU = fabs(f.U_m2ps2 - U) / (rtol * fabs(U) + floor_);
        double eg = vdist(f.g_A_mps2, a, 3) / (rtol * vnorm(a, 3) + floor_);
        ck_assert_msg(eU <= 1.0 && eg <= 1.0, "cube point (%g,%g,%g) %s: U %.17g ref %.17g, g (%.17g %.17g %.17g) ref (%.17g %.17g %.17g)",
                      p[0], p[1], p[2], loc, f.U_m2ps2, U, f.g_A_mps2[0], f.g_A_mps2[1], f.g_A_mps2[2], a[0], a[1], a[2]);
        double e = fmax(eU, eg) * rtol;
        if (on) worst_on = fmax(worst_on, e); else worst_off = fmax(worst_off, e);
        /* Laplacian: inside -4 pi G rho, outside 0 */
        double k = 4.0 * AMIGO_PI * AMIGO_G_SI;
        if (strcmp(loc, "inside") == 0) ck_assert_double_eq_tol(f.laplacian_ps2, -k, 1e-12 * k);
        if (strcmp(loc, "outside") == 0) ck_assert_double_eq_tol(f.laplacian_ps2, 0.0, 1e-12 * k);
        if (strcmp(loc, "face") == 0) ck_assert_double_eq_tol(f.laplacian_ps2, -0.5 * k, 1e-12 * k);
        n++;
        n_surf += on;
    }
    fclose(fp);
    ck_assert_int_eq(n, 9261);
    ck_assert_int_eq(n_surf, 98);
    (void)worst_off;
    (void)worst_on;
}

START_TEST(esa_cube_all_points_ref)
{
    amigo_polygrav *g = load_model("shapes/test_solids/esa_cube_edge2.obj", AMIGO_SHAPE_UNITS_M, 0, 1.0, NULL);
    esa_cube_check(g, 1);
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(esa_cube_all_points_fast)
{
    amigo_polygrav *g = load_model("shapes/test_solids/esa_cube_edge2.obj", AMIGO_SHAPE_UNITS_M, 0, 1.0, NULL);
    esa_cube_check(g, 0);
    amigo_polygrav_destroy(g);
}
END_TEST

/* ------------------------------------------------------------------ skulumani oracle */

typedef struct sk_row {
    char mesh[256];
    double sigma_kgkm3, p_km[3], U, acc[3], H[6];
} sk_row;

static int parse_list(const char *s, double *x, int n)
{
    for (int i = 0; i < n; ++i) {
        char *end;
        x[i] = strtod(s, &end);
        if (end == s) return -1;
        s = end;
        if (i + 1 < n) {
            if (*s != ',') return -1;
            ++s;
        }
    }
    return 0;
}

static sk_row sk_read(const char *casename)
{
    FILE *fp = fopen(DATA "/oracles/skulumani_potential_tests.csv", "r");
    ck_assert_ptr_nonnull(fp);
    char line[4096];
    sk_row r;
    memset(&r, 0, sizeof r);
    int found = 0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || strncmp(line, "case;", 5) == 0) continue;
        char *fld[32];
        int nf = 0;
        char *save = NULL;
        for (char *t = strtok_r(line, ";\n", &save); t && nf < 32; t = strtok_r(NULL, ";\n", &save)) fld[nf++] = t;
        if (nf < 16 || strcmp(fld[0], casename) != 0) continue;
        /* free-text columns (description, U_peer) may contain ';': anchor on the orientation column
         * and count the crosscheck columns from the end */
        snprintf(r.mesh, sizeof r.mesh, "%s", fld[1]);
        int a = 2;
        while (a < nf && strcmp(fld[a], "outward") != 0 && strcmp(fld[a], "inward") != 0) ++a;
        ck_assert_int_lt(a + 4, nf);
        r.sigma_kgkm3 = strtod(fld[a + 1], NULL);
        r.p_km[0] = strtod(fld[a + 2], NULL);
        r.p_km[1] = strtod(fld[a + 3], NULL);
        r.p_km[2] = strtod(fld[a + 4], NULL);
        r.U = strtod(fld[nf - 4], NULL); /* crosscheck columns */
        ck_assert_int_eq(parse_list(fld[nf - 3], r.acc, 3), 0);
        ck_assert_int_eq(parse_list(fld[nf - 2], r.H, 6), 0);
        found = 1;
    }
    fclose(fp);
    ck_assert_msg(found, "case %s not in oracle", casename);
    return r;
}

static void sk_check(const char *casename, int flip, double sign)
{
    sk_row r = sk_read(casename);
    double rho = r.sigma_kgkm3 * 1e-9; /* kg/km^3 -> kg/m^3 */
    amigo_polygrav *g = load_model(r.mesh, AMIGO_SHAPE_UNITS_KM, flip, rho, NULL);
    double p[3] = { r.p_km[0] * 1e3, r.p_km[1] * 1e3, r.p_km[2] * 1e3 };
    double gs = 6.673e-11 / AMIGO_G_SI; /* oracle's G */
    for (int k = 0; k < 2; ++k) {
        amigo_field_sample f;
        ck_assert_int_eq(k ? amigo_polygrav_eval(g, p, &f) : amigo_polygrav_eval_ref(g, p, &f), AMIGO_OK);
        double U = sign * f.U_m2ps2 * gs * 1e-6; /* m^2/s^2 -> km^2/s^2 */
        double a[3], H[6];
        for (int i = 0; i < 3; ++i) a[i] = sign * f.g_A_mps2[i] * gs * 1e-3;
        for (int i = 0; i < 6; ++i) H[i] = sign * f.H_A_ps2[i] * gs;
        ck_assert_msg(fabs(U - r.U) <= 1e-10 * fabs(r.U), "%s U %.17g ref %.17g", casename, U, r.U);
        ck_assert_msg(vdist(a, r.acc, 3) <= 1e-10 * vnorm(r.acc, 3), "%s g (%.12g %.12g %.12g) ref (%.12g %.12g %.12g)",
                      casename, a[0], a[1], a[2], r.acc[0], r.acc[1], r.acc[2]);
        ck_assert_msg(sdist(H, r.H) <= 1e-8 * snorm(r.H), "%s H rel err %g", casename, sdist(H, r.H) / snorm(r.H));
        /* outside: Laplacian 0 (oracle: ~0) and trace H = Laplacian */
        ck_assert_double_eq_tol(f.laplacian_ps2, 0.0, 1e-12 * 4 * AMIGO_PI * AMIGO_G_SI * rho);
        ck_assert_double_eq_tol(f.H_A_ps2[0] + f.H_A_ps2[3] + f.H_A_ps2[5], f.laplacian_ps2, 1e-10 * snorm(f.H_A_ps2));
    }
    amigo_polygrav_destroy(g);
}

START_TEST(skulumani_cube)
{
    sk_check("cube", 0, 1.0);
}
END_TEST

START_TEST(skulumani_tetrahedron_inward)
{
    /* refused as it is */
    amigo_shape s;
    amigo_errbuf eb = {{0}};
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/skulumani_tetrahedron.obj", &o, &s, &eb), AMIGO_ERR_MESH);
    ck_assert_ptr_nonnull(strstr(eb.msg, "inward"));
    /* flipped on request: the oracle evaluated the inward mesh, so every sign is flipped */
    o.flip_inward = 1;
    ck_assert_int_eq(amigo_shape_load(DATA "/shapes/test_solids/skulumani_tetrahedron.obj", &o, &s, &eb), AMIGO_INFO_FLIPPED);
    amigo_shape_free(&s);
    sk_check("tetrahedron", 1, -1.0);
}
END_TEST

START_TEST(skulumani_castalia)
{
    sk_check("castalia", 0, 1.0);
}
END_TEST

/* ------------------------------------------------------------------ properties */

/* deterministic LCG in [0,1) (tests only) */
static double urand(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

START_TEST(laplacian_inside_outside_itokawa_coarse)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/itokawa_geodesynets_813v_1622f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 1900.0, &s);
    double k = 4.0 * AMIGO_PI * AMIGO_G_SI * 1900.0;
    double com[3];
    ck_assert_int_eq(amigo_polygrav_com(g, com), AMIGO_OK);
    /* the CoM of Itokawa is inside; far points outside */
    amigo_field_sample f;
    ck_assert_int_eq(amigo_polygrav_eval(g, com, &f), AMIGO_OK);
    ck_assert_double_eq_tol(f.laplacian_ps2, -k, 1e-12 * k);
    ck_assert_double_eq_tol(f.H_A_ps2[0] + f.H_A_ps2[3] + f.H_A_ps2[5], -k, 1e-10 * k);
    /* points just inside/outside along the vertex directions: v * (1 -+ 1e-3) relative to the CoM */
    for (size_t i = 0; i < s.n_vertices; i += 37) {
        const double *v = s.v_PO_A_m + 3 * i;
        for (int side = 0; side < 2; ++side) {
            double p[3];
            double fac = side ? 1.0 + 1e-3 : 1.0 - 1e-3;
            for (int j = 0; j < 3; ++j) p[j] = com[j] + fac * (v[j] - com[j]);
            ck_assert_int_eq(amigo_polygrav_eval(g, p, &f), AMIGO_OK);
            double tr = f.H_A_ps2[0] + f.H_A_ps2[3] + f.H_A_ps2[5];
            /* star-shaped near the vertex: inside one side, outside the other, unless the ray grazes */
            ck_assert(fabs(f.laplacian_ps2 + k) <= 1e-12 * k || fabs(f.laplacian_ps2) <= 1e-12 * k);
            ck_assert_double_eq_tol(tr, f.laplacian_ps2, 1e-9 * snorm(f.H_A_ps2));
        }
    }
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(far_field_point_mass)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/bennu_osirisrex_geodesynets_739v_1474f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 1190.0, &s);
    double com[3], R = 0.0;
    amigo_polygrav_com(g, com);
    for (size_t i = 0; i < s.n_vertices; ++i) {
        double d[3];
        amigo_v3_sub(d, s.v_PO_A_m + 3 * i, com);
        R = fmax(R, amigo_v3_norm(d));
    }
    double GM = amigo_polygrav_gm(g);
    ck_assert_double_eq_tol(GM, AMIGO_G_SI * 1190.0 * amigo_polygrav_volume(g), 1e-15 * GM);
    const double dirs[4][3] = { { 1, 0, 0 }, { 0, 0, 1 }, { 0.6, -0.8, 0 }, { -0.48, 0.6, 0.64 } };
    for (int ri = 0; ri < 2; ++ri) {
        double r = ri ? 1000.0 * R : 30.0 * R;
        double bound = 3.0 * (R / r) * (R / r);
        for (int d = 0; d < 4; ++d) {
            double p[3], u[3];
            amigo_v3_copy(u, dirs[d]);
            amigo_v3_normalize(u);
            amigo_v3_axpy(p, com, r, u);
            amigo_field_sample f;
            ck_assert_int_eq(amigo_polygrav_eval(g, p, &f), AMIGO_OK);
            ck_assert_double_eq_tol(f.U_m2ps2, GM / r, bound * GM / r);
            double gpm[3];
            amigo_v3_scale(gpm, -GM / (r * r), u);
            ck_assert_msg(vdist(f.g_A_mps2, gpm, 3) <= bound * GM / (r * r), "r=%g R: g err %g", r / R,
                          vdist(f.g_A_mps2, gpm, 3) / (GM / (r * r)));
            /* H of a point mass: GM/r^3 (3 u u^T - I) */
            double Hpm[6] = { 3 * u[0] * u[0] - 1, 3 * u[0] * u[1], 3 * u[0] * u[2], 3 * u[1] * u[1] - 1, 3 * u[1] * u[2],
                              3 * u[2] * u[2] - 1 };
            for (int j = 0; j < 6; ++j) Hpm[j] *= GM / (r * r * r);
            ck_assert(sdist(f.H_A_ps2, Hpm) <= 3.0 * bound * snorm(Hpm));
            ck_assert_double_eq_tol(f.laplacian_ps2, 0.0, 1e-12 * 4 * AMIGO_PI * AMIGO_G_SI * 1190.0);
        }
    }
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

static void fd_check(amigo_polygrav *g, const double p[3], double L)
{
    double h = 1e-4 * L;
    amigo_field_sample f0, fp, fm;
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, p, &f0), AMIGO_OK);
    double gfd[3], J[9];
    for (int j = 0; j < 3; ++j) {
        double q[3];
        amigo_v3_copy(q, p);
        q[j] += h;
        amigo_polygrav_eval_ref(g, q, &fp);
        q[j] -= 2 * h;
        amigo_polygrav_eval_ref(g, q, &fm);
        gfd[j] = (fp.U_m2ps2 - fm.U_m2ps2) / (2 * h);
        for (int i = 0; i < 3; ++i) J[3 * i + j] = (fp.g_A_mps2[i] - fm.g_A_mps2[i]) / (2 * h);
    }
    ck_assert_msg(vdist(gfd, f0.g_A_mps2, 3) <= 1e-5 * vnorm(f0.g_A_mps2, 3), "FD U vs g rel %g",
                  vdist(gfd, f0.g_A_mps2, 3) / vnorm(f0.g_A_mps2, 3));
    double Hfd[6] = { J[0], 0.5 * (J[1] + J[3]), 0.5 * (J[2] + J[6]), J[4], 0.5 * (J[5] + J[7]), J[8] };
    double hn = snorm(f0.H_A_ps2);
    ck_assert_msg(sdist(Hfd, f0.H_A_ps2) <= 1e-5 * hn, "FD g vs H rel %g", sdist(Hfd, f0.H_A_ps2) / hn);
    /* symmetric Jacobian (H symmetric) */
    ck_assert(fabs(J[1] - J[3]) <= 1e-5 * hn && fabs(J[2] - J[6]) <= 1e-5 * hn && fabs(J[5] - J[7]) <= 1e-5 * hn);
    ck_assert_double_eq_tol(f0.H_A_ps2[0] + f0.H_A_ps2[3] + f0.H_A_ps2[5], f0.laplacian_ps2, 1e-10 * hn);
}

START_TEST(finite_differences_castalia)
{
    amigo_polygrav *g = load_model("shapes/castalia_hudson1994_2048v_4092f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 2100.0, NULL);
    double com[3];
    amigo_polygrav_com(g, com);
    double L = 1600.0; /* Castalia is ~1.6 km long */
    /* inside (near the CoM) and outside at 1.5-3 km from the CoM */
    double pts[5][3] = { { 0, 0, 0 }, { 100, -50, 30 }, { 1500, 200, 100 }, { -300, 1800, -600 }, { 1000, 2000, 3000 } };
    for (int i = 0; i < 5; ++i) {
        double p[3];
        amigo_v3_add(p, com, pts[i]);
        fd_check(g, p, L);
    }
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(fast_matches_scalar_reference)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/itokawa_geodesynets_813v_1622f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 1950.0, &s);
    unsigned long long seed = 12345;
    enum { N = 96 };
    double P[3 * N];
    double com[3];
    amigo_polygrav_com(g, com);
    for (int i = 0; i < N; ++i) {
        /* near the surface: a vertex pushed in/out by up to 5 %; far: up to 10 body radii; some on vertices */
        size_t v = (size_t)(urand(&seed) * (double)s.n_vertices);
        const double *x = s.v_PO_A_m + 3 * v;
        double fac;
        if (i % 3 == 0) fac = 0.95 + 0.1 * urand(&seed);
        else if (i % 3 == 1) fac = 1.0 + 9.0 * urand(&seed);
        else fac = (i % 6 == 2) ? 1.0 : 0.5 + urand(&seed);
        for (int j = 0; j < 3; ++j) P[3 * i + j] = com[j] + fac * (x[j] - com[j]) + (i % 6 == 2 ? 0.0 : 5.0 * (urand(&seed) - 0.5));
    }
    amigo_field_sample fb[N];
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, N, P, fb, 0), AMIGO_OK);
    for (int i = 0; i < N; ++i) {
        amigo_field_sample fr, f1;
        ck_assert_int_eq(amigo_polygrav_eval_ref(g, P + 3 * i, &fr), AMIGO_OK);
        ck_assert_int_eq(amigo_polygrav_eval(g, P + 3 * i, &f1), AMIGO_OK);
        const amigo_field_sample *c[2] = { &fb[i], &f1 };
        for (int k = 0; k < 2; ++k) {
            ck_assert_msg(fabs(c[k]->U_m2ps2 - fr.U_m2ps2) <= 1e-12 * fabs(fr.U_m2ps2), "pt %d U", i);
            ck_assert_msg(vdist(c[k]->g_A_mps2, fr.g_A_mps2, 3) <= 1e-12 * vnorm(fr.g_A_mps2, 3), "pt %d g rel %g", i,
                          vdist(c[k]->g_A_mps2, fr.g_A_mps2, 3) / vnorm(fr.g_A_mps2, 3));
            ck_assert_msg(sdist(c[k]->H_A_ps2, fr.H_A_ps2) <= 1e-12 * snorm(fr.H_A_ps2), "pt %d H rel %g", i,
                          sdist(c[k]->H_A_ps2, fr.H_A_ps2) / snorm(fr.H_A_ps2));
            ck_assert_double_eq_tol(c[k]->laplacian_ps2, fr.laplacian_ps2, 1e-12 * 4 * AMIGO_PI * AMIGO_G_SI * 1950.0);
        }
    }
    /* thread counts give identical results (same kernel, same order per point) */
    amigo_field_sample f1t[N];
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, N, P, f1t, 1), AMIGO_OK);
    for (int i = 0; i < N; ++i) ck_assert(memcmp(&f1t[i], &fb[i], sizeof f1t[i]) == 0);
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(simd_math_functions)
{
    double el = 1.0, ea = 1.0;
    if (!amigo_polygrav_avx2_math_check(&el, &ea)) return; /* no AVX2 kernel on this machine/build */
    ck_assert_msg(el <= 4.5e-16, "log ratio rel err %g", el);
    ck_assert_msg(ea <= 4.5e-16, "atan2 rel err %g", ea);
}
END_TEST

static void compare_ref(const amigo_polygrav *g, const double *p, const amigo_field_sample *fast, double rho, int i,
                        int check_H)
{
    amigo_field_sample fr;
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, p, &fr), AMIGO_OK);
    ck_assert_msg(fabs(fast->U_m2ps2 - fr.U_m2ps2) <= 1e-12 * fabs(fr.U_m2ps2), "pt %d U %.17g ref %.17g", i, fast->U_m2ps2,
                  fr.U_m2ps2);
    ck_assert_msg(vdist(fast->g_A_mps2, fr.g_A_mps2, 3) <= 1e-12 * vnorm(fr.g_A_mps2, 3), "pt %d g rel %g", i,
                  vdist(fast->g_A_mps2, fr.g_A_mps2, 3) / vnorm(fr.g_A_mps2, 3));
    if (!check_H) return;
    ck_assert_msg(sdist(fast->H_A_ps2, fr.H_A_ps2) <= 1e-12 * snorm(fr.H_A_ps2), "pt %d H rel %g", i,
                  sdist(fast->H_A_ps2, fr.H_A_ps2) / snorm(fr.H_A_ps2));
    ck_assert_double_eq_tol(fast->laplacian_ps2, fr.laplacian_ps2, 1e-12 * 4 * AMIGO_PI * AMIGO_G_SI * rho);
}

START_TEST(itokawa_q64_fast_vs_ref_and_surface)
{
    amigo_shape s;
    const double rho = 1973.5;
    amigo_polygrav *g = load_model("shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj", AMIGO_SHAPE_UNITS_KM, 0, rho, &s);
    double com[3];
    amigo_polygrav_com(g, com);
    enum { N = 48 };
    double P[3 * N];
    unsigned long long seed = 777;
    for (int i = 0; i < N; ++i) {
        size_t f = (size_t)(urand(&seed) * (double)s.n_faces);
        const uint32_t *t = s.faces + 3 * f;
        for (int j = 0; j < 3; ++j) {
            const double a = s.v_PO_A_m[3 * t[0] + j], b = s.v_PO_A_m[3 * t[1] + j], c = s.v_PO_A_m[3 * t[2] + j];
            switch (i % 6) {
            case 0: P[3 * i + j] = a; break;                             /* on a vertex */
            case 1: P[3 * i + j] = 0.5 * (a + b); break;                 /* on an edge */
            case 2: P[3 * i + j] = (a + b + c) / 3.0; break;             /* on a face */
            case 3: P[3 * i + j] = com[j] + 1.01 * ((a + b + c) / 3.0 - com[j]); break; /* just outside */
            case 4: P[3 * i + j] = com[j] + 0.9 * (a - com[j]); break;   /* inside */
            default: P[3 * i + j] = com[j] + (2.0 + 8.0 * urand(&seed)) * (a - com[j]); break; /* far */
            }
        }
    }
    amigo_field_sample fb[N];
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, N, P, fb, 0), AMIGO_OK);
    for (int i = 0; i < N; ++i) {
        amigo_field_sample f1;
        ck_assert_int_eq(amigo_polygrav_eval(g, P + 3 * i, &f1), AMIGO_OK);
        /* H at a point on an edge or vertex is the regularised value (log-divergent term dropped when
           the point is within 1e-14 of the edge line): the two kernels round the test differently */
        int onedge = i % 6 <= 1;
        compare_ref(g, P + 3 * i, &fb[i], rho, i, !onedge);
        compare_ref(g, P + 3 * i, &f1, rho, i, !onedge);
        ck_assert(isfinite(f1.U_m2ps2) && amigo_v3_isfinite(f1.g_A_mps2) && isfinite(snorm(f1.H_A_ps2)));
        if (i % 6 <= 2) {
            /* continuity of U and g across the surface: step d = 5e-5 m (1e-7 of the ~500 m body) along
               the direction away from the CoM, both ways */
            double u[3], q[3];
            amigo_v3_sub(u, P + 3 * i, com);
            amigo_v3_normalize(u);
            for (int side = -1; side <= 1; side += 2) {
                const double d = 5e-5;
                amigo_v3_axpy(q, P + 3 * i, side * d, u);
                amigo_field_sample fq;
                ck_assert_int_eq(amigo_polygrav_eval(g, q, &fq), AMIGO_OK);
                double gn = vnorm(f1.g_A_mps2, 3);
                ck_assert_msg(fabs(fq.U_m2ps2 - f1.U_m2ps2) <= 2.0 * gn * d, "pt %d U jump", i);
                ck_assert_msg(vdist(fq.g_A_mps2, f1.g_A_mps2, 3) <= 1e-4 * gn, "pt %d g jump %g", i,
                              vdist(fq.g_A_mps2, f1.g_A_mps2, 3) / gn);
            }
        }
    }
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

typedef long double ldbl;

/* the same Werner-Scheeres sums in long double (off-surface points only; white-box on the model) */
static void eval_ldbl(const amigo_polygrav *g, const double P[3], ldbl out[4])
{
    ldbl Ue = 0, ge[3] = { 0, 0, 0 }, Uf = 0, gf[3] = { 0, 0, 0 };
    for (size_t e = 0; e < g->ne; ++e) {
        const pg_edge *E = g->edges + e;
        ldbl r1[3], r2[3];
        for (int j = 0; j < 3; ++j) {
            r1[j] = (ldbl)g->v[3 * E->a + j] - P[j];
            r2[j] = (ldbl)g->v[3 * E->b + j] - P[j];
        }
        ldbl R1 = sqrtl(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]), R2 = sqrtl(r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]);
        ldbl L = logl((R1 + R2 + E->len) / (R1 + R2 - E->len));
        ldbl Er[3] = { E->E[0] * r1[0] + E->E[1] * r1[1] + E->E[2] * r1[2], E->E[1] * r1[0] + E->E[3] * r1[1] + E->E[4] * r1[2],
                       E->E[2] * r1[0] + E->E[4] * r1[1] + E->E[5] * r1[2] };
        Ue += L * (r1[0] * Er[0] + r1[1] * Er[1] + r1[2] * Er[2]);
        for (int j = 0; j < 3; ++j) ge[j] += L * Er[j];
    }
    for (size_t k = 0; k < g->nf; ++k) {
        const pg_face *f = g->faces + k;
        ldbl r[3][3], R[3];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) r[i][j] = (ldbl)g->v[3 * f->v[i] + j] - P[j];
            R[i] = sqrtl(r[i][0] * r[i][0] + r[i][1] * r[i][1] + r[i][2] * r[i][2]);
        }
        ldbl c[3] = { r[1][1] * r[2][2] - r[1][2] * r[2][1], r[1][2] * r[2][0] - r[1][0] * r[2][2],
                      r[1][0] * r[2][1] - r[1][1] * r[2][0] };
        ldbl N = r[0][0] * c[0] + r[0][1] * c[1] + r[0][2] * c[2];
#define LD3(a, b) (r[a][0] * r[b][0] + r[a][1] * r[b][1] + r[a][2] * r[b][2])
        ldbl D = R[0] * R[1] * R[2] + R[0] * LD3(1, 2) + R[1] * LD3(2, 0) + R[2] * LD3(0, 1);
#undef LD3
        ldbl w = 2 * atan2l(N, D);
        ldbl sd = f->n[0] * r[0][0] + f->n[1] * r[0][1] + f->n[2] * r[0][2];
        Uf += w * sd * sd;
        for (int j = 0; j < 3; ++j) gf[j] += w * sd * f->n[j];
    }
    out[0] = 0.5L * g->Grho * (Ue - Uf);
    for (int j = 0; j < 3; ++j) out[1 + j] = g->Grho * (gf[j] - ge[j]);
}

START_TEST(accuracy_vs_extended_precision)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/itokawa_geodesynets_813v_1622f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 1950.0, &s);
    double com[3];
    amigo_polygrav_com(g, com);
    const double facs[4] = { 1.01, 2.0, 5.0, 10.0 };
    for (int k = 0; k < 4; ++k)
        for (size_t v = 0; v < s.n_vertices; v += 97) {
            double P[3];
            for (int j = 0; j < 3; ++j) P[j] = com[j] + facs[k] * (s.v_PO_A_m[3 * v + j] - com[j]) + 0.37;
            amigo_field_sample f[3];
            ck_assert_int_eq(amigo_polygrav_eval_ref(g, P, &f[0]), AMIGO_OK);
            ck_assert_int_eq(amigo_polygrav_eval_batch(g, 1, P, &f[1], 1), AMIGO_OK);
            ck_assert_int_eq(amigo_polygrav_eval(g, P, &f[2]), AMIGO_OK);
            ldbl t[4];
            eval_ldbl(g, P, t);
            ldbl tg = sqrtl(t[1] * t[1] + t[2] * t[2] + t[3] * t[3]);
            for (int m = 0; m < 3; ++m) {
                ldbl eU = fabsl(f[m].U_m2ps2 - t[0]) / t[0], d2 = 0;
                for (int j = 0; j < 3; ++j) d2 += (f[m].g_A_mps2[j] - t[1 + j]) * (f[m].g_A_mps2[j] - t[1 + j]);
                ck_assert_msg(eU <= 1e-12L && sqrtl(d2) <= 1e-12L * tg, "kernel %d at %g R: U err %Lg g err %Lg", m, facs[k], eU,
                              sqrtl(d2) / tg);
            }
        }
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(field_interface_and_accessors)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/test_solids/esa_cube_edge2.obj", AMIGO_SHAPE_UNITS_M, 0, 2.0, &s);
    amigo_field fld = amigo_polygrav_field(g);
    double p[3] = { 3, 1, 2 };
    amigo_field_sample a, b;
    ck_assert_int_eq(amigo_field_eval(&fld, p, &a), AMIGO_OK);
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, p, &b), AMIGO_OK);
    ck_assert_double_eq_tol(a.U_m2ps2, b.U_m2ps2, 1e-12 * b.U_m2ps2);
    ck_assert_double_eq_tol(amigo_polygrav_volume(g), 8.0, 1e-14);
    ck_assert_double_eq(amigo_polygrav_density(g), 2.0);
    ck_assert_double_eq_tol(amigo_polygrav_gm(g), 16.0 * AMIGO_G_SI, 1e-14 * 16.0 * AMIGO_G_SI);
    ck_assert_uint_eq(amigo_polygrav_n_faces(g), 12);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, 8.0 * AMIGO_G_SI * 3.0, &rho), AMIGO_OK);
    ck_assert_double_eq_tol(rho, 3.0, 1e-13);
    ck_assert(strcmp(amigo_polygrav_kernel_name(g), "avx2") == 0 || strcmp(amigo_polygrav_kernel_name(g), "scalar") == 0);
    /* forced scalar kernel */
    amigo_polygrav_opts o = amigo_polygrav_opts_default();
    o.kernel = AMIGO_POLYGRAV_KERNEL_SCALAR;
    amigo_polygrav *gs = NULL;
    ck_assert_int_eq(amigo_polygrav_create_ex(&s, 2.0, &o, &gs), AMIGO_OK);
    ck_assert_str_eq(amigo_polygrav_kernel_name(gs), "scalar");
    ck_assert_int_eq(amigo_polygrav_eval(gs, p, &a), AMIGO_OK);
    ck_assert(memcmp(&a, &b, sizeof a) == 0);
    amigo_polygrav_destroy(gs);
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

START_TEST(negative_statuses)
{
    amigo_shape s;
    amigo_polygrav *g = load_model("shapes/test_solids/esa_cube_edge2.obj", AMIGO_SHAPE_UNITS_M, 0, 1.0, &s);
    amigo_polygrav *h = (amigo_polygrav *)0x1;
    double p[3] = { 2, 0, 0 }, pn[3] = { 2, NAN, 0 };
    amigo_field_sample f;
    /* create */
    ck_assert_int_eq(amigo_polygrav_create(NULL, 1.0, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_create(&s, 1.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_create(&s, NAN, &h), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_polygrav_create(&s, 0.0, &h), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_polygrav_create(&s, -1.0, &h), AMIGO_ERR_RANGE);
    ck_assert_ptr_eq(h, (amigo_polygrav *)0x1); /* untouched */
    amigo_polygrav_opts o = amigo_polygrav_opts_default();
    o.kernel = (amigo_polygrav_kernel)7;
    ck_assert_int_eq(amigo_polygrav_create_ex(&s, 1.0, &o, &h), AMIGO_ERR_PARAM);
    o = amigo_polygrav_opts_default();
    o.max_threads = -1;
    ck_assert_int_eq(amigo_polygrav_create_ex(&s, 1.0, &o, &h), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_polygrav_create_ex(NULL, 1.0, NULL, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_create_ex(&s, 1.0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_create_ex(&s, NAN, NULL, &h), AMIGO_ERR_NONFINITE);
    o = amigo_polygrav_opts_default();
    o.kernel = AMIGO_POLYGRAV_KERNEL_AVX2;
    amigo_status st = amigo_polygrav_create_ex(&s, 1.0, &o, &h);
    if (st == AMIGO_OK) {
        ck_assert_str_eq(amigo_polygrav_kernel_name(h), "avx2");
        amigo_polygrav_destroy(h);
        h = (amigo_polygrav *)0x1;
    } else {
        ck_assert_int_eq(st, AMIGO_ERR_UNSUPPORTED);
    }
    /* unvalidated meshes: inward (reversed faces), open, bad index, NaN vertex */
    amigo_shape bad = s;
    uint32_t *fr = malloc(3 * s.n_faces * sizeof *fr);
    double *vb = malloc(3 * s.n_vertices * sizeof *vb);
    for (size_t k = 0; k < s.n_faces; ++k) {
        fr[3 * k] = s.faces[3 * k];
        fr[3 * k + 1] = s.faces[3 * k + 2];
        fr[3 * k + 2] = s.faces[3 * k + 1];
    }
    bad.faces = fr;
    ck_assert_int_eq(amigo_polygrav_create(&bad, 1.0, &h), AMIGO_ERR_MESH);
    memcpy(fr, s.faces, 3 * s.n_faces * sizeof *fr);
    fr[0] = (uint32_t)s.n_vertices;
    ck_assert_int_eq(amigo_polygrav_create(&bad, 1.0, &h), AMIGO_ERR_MESH);
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&bad, 1.0, &(double){ 0 }), AMIGO_ERR_RANGE);
    memcpy(fr, s.faces, 3 * s.n_faces * sizeof *fr);
    fr[2] = fr[1] == 7 ? 6 : 7; /* one face changed: some edges now shared by 1 or 3 faces */
    ck_assert_int_eq(amigo_polygrav_create(&bad, 1.0, &h), AMIGO_ERR_MESH);
    bad.faces = s.faces;
    memcpy(vb, s.v_PO_A_m, 3 * s.n_vertices * sizeof *vb);
    vb[4] = INFINITY;
    bad.v_PO_A_m = vb;
    ck_assert_int_eq(amigo_polygrav_create(&bad, 1.0, &h), AMIGO_ERR_NONFINITE);
    bad.v_PO_A_m = NULL;
    ck_assert_int_eq(amigo_polygrav_create(&bad, 1.0, &h), AMIGO_ERR_NULL);
    ck_assert_ptr_eq(h, (amigo_polygrav *)0x1);
    free(fr);
    free(vb);
    /* eval, eval_ref */
    ck_assert_int_eq(amigo_polygrav_eval(NULL, p, &f), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval(g, NULL, &f), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval(g, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval(g, pn, &f), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_polygrav_eval_ref(NULL, p, &f), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, NULL, &f), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, p, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_ref(g, pn, &f), AMIGO_ERR_NONFINITE);
    /* batch: failure leaves outputs untouched */
    double P2[6] = { 2, 0, 0, 0, 0, INFINITY };
    amigo_field_sample f2[2];
    memset(f2, 0x5a, sizeof f2);
    unsigned char snap[sizeof f2];
    memcpy(snap, f2, sizeof f2);
    ck_assert_int_eq(amigo_polygrav_eval_batch(NULL, 2, P2, f2, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, 2, NULL, f2, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, 2, P2, NULL, 0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, 2, P2, f2, -1), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, 2, P2, f2, 0), AMIGO_ERR_NONFINITE);
    ck_assert(memcmp(snap, f2, sizeof f2) == 0);
    ck_assert_int_eq(amigo_polygrav_eval_batch(g, 0, NULL, NULL, 0), AMIGO_OK);
    /* accessors */
    double c[3];
    ck_assert_int_eq(amigo_polygrav_com(NULL, c), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_com(g, NULL), AMIGO_ERR_NULL);
    ck_assert_double_eq(amigo_polygrav_gm(NULL), 0.0);
    ck_assert_double_eq(amigo_polygrav_volume(NULL), 0.0);
    ck_assert_double_eq(amigo_polygrav_density(NULL), 0.0);
    ck_assert_uint_eq(amigo_polygrav_n_faces(NULL), 0);
    ck_assert_str_eq(amigo_polygrav_kernel_name(NULL), "none");
    amigo_field nf = amigo_polygrav_field(NULL);
    ck_assert_int_eq(amigo_field_eval(&nf, p, &f), AMIGO_ERR_NULL);
    double rho = 5.0;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(NULL, 1.0, &rho), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, 1.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, NAN, &rho), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, 0.0, &rho), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&s, -2.0, &rho), AMIGO_ERR_RANGE);
    ck_assert_double_eq(rho, 5.0);
    amigo_polygrav_destroy(NULL);
    amigo_shape_free(&s);
    amigo_polygrav_destroy(g);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("polygrav");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, esa_cube_all_points_ref);
    tcase_add_test(tc, esa_cube_all_points_fast);
    tcase_add_test(tc, skulumani_cube);
    tcase_add_test(tc, skulumani_tetrahedron_inward);
    tcase_add_test(tc, skulumani_castalia);
    tcase_add_test(tc, laplacian_inside_outside_itokawa_coarse);
    tcase_add_test(tc, far_field_point_mass);
    tcase_add_test(tc, finite_differences_castalia);
    tcase_add_test(tc, fast_matches_scalar_reference);
    tcase_add_test(tc, simd_math_functions);
    tcase_add_test(tc, accuracy_vs_extended_precision);
    tcase_add_test(tc, itokawa_q64_fast_vs_ref_and_surface);
    tcase_add_test(tc, field_interface_and_accessors);
    tcase_add_test(tc, negative_statuses);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
