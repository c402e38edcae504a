/*
 * Tests of the URDF mass-properties adapter (amigo_dynamics/urdf_model.h, library amigo_urdf).
 *
 * Reference: a hand computation written out below from the robot's design numbers (the ones stated in
 * urdf/gen_urdf.py and NOTES.md), independent of the adapter's code: every part lies on the body z axis
 * except the two cameras at y = +-b/2, all part inertias are diagonal in body axes, so
 *   z_c = sum m_i z_i / M,  d_i = z_i - z_c,
 *   Jxx = sum (I_i,xx + m_i (y_i^2 + d_i^2)),  Jyy = sum (I_i,yy + m_i d_i^2),  Jzz = sum (I_i,zz + m_i y_i^2),
 *   Jyz = -sum m_i y_i d_i = 0 (the cameras cancel), Jxy = Jxz = 0.
 * Tolerance: the URDF prints every number with 12 significant digits (gen_urdf.py), so the adapter's
 * sums carry relative errors of ~1e-12; rtol = 1e-9 leaves three digits of margin and still catches any
 * wrong term (the smallest part inertia, the wheel's 2.25e-5, is ~1e-3 of the total). Positions: the
 * printed offsets are exact to ~1e-13 m; atol = 1e-10 m.
 * amigo_urdf_model_fill_robot_params: the filled robot.h parameters pass amigo_robot_params_validate and
 * carry the hand-computed values.
 * Negative statuses: NULL (every entry point), IO (missing file), PARSE (malformed XML), PARAM (wrong
 * prefix / missing nozzle / sphere without a sphere geometry / zero mass / inertia not positive definite),
 * and the output is untouched on every failure.
 */
#include "amigo_dynamics/urdf_model.h"
#include "amigo_dynamics/robot.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"

#define RTOL 1e-9
#define ATOL_M 1e-10

static int close_to(double x, double ref, double rtol, double atol) { return fabs(x - ref) <= rtol * fabs(ref) + atol; }

#define ck_close(x, ref, rtol, atol)                                                                       \
    ck_assert_msg(close_to((x), (ref), (rtol), (atol)), "%s = %.15g, expected %.15g", #x, (double)(x), \
                  (double)(ref))

/* ---- hand computation (design numbers; z measured from the cube's geometric centre) ---- */
typedef struct part { double m, y, z, Ixx, Iyy, Izz; } part;

static size_t hand_parts(part p[6])
{
    const double pi = 3.14159265358979323846;
    const double a = 0.10;                                   /* cube edge */
    const double m_cube = 1.00 - 0.05 - 0.02;                /* stowed 1 kg minus wheel rotor and chip */
    p[0] = (part){m_cube, 0, 0, m_cube * a * a / 6, m_cube * a * a / 6, m_cube * a * a / 6};
    const double mw = 0.05, rw = 0.0081, ww = 0.005;         /* wheel rotor: solid disc transverse inertia */
    const double Iwt = mw * (3 * rw * rw + ww * ww) / 12;
    p[1] = (part){mw, 0, 0, Iwt, Iwt, 2.25e-5};
    const double mc = 0.02, cx = 0.08, cz = 0.001;           /* chip plate under the bottom face */
    p[2] = (part){mc, 0, -0.05 - cz / 2, mc * (cx * cx + cz * cz) / 12, mc * (cx * cx + cz * cz) / 12,
                  mc * (2 * cx * cx) / 12};
    const double r = 0.5, ms = 4 * pi * r * r * 12.7e-6 * 1390.0; /* thin Mylar shell */
    p[3] = (part){ms, 0, 0.05 + r, 2.0 / 3.0 * ms * r * r, 2.0 / 3.0 * ms * r * r, 2.0 / 3.0 * ms * r * r};
    const double mk = 0.005, k = 0.02, Ik = mk * (2 * k * k) / 12; /* cameras on top of the sphere */
    p[4] = (part){mk, +0.05, 0.05 + 1.0 + k / 2, Ik, Ik, Ik};
    p[5] = (part){mk, -0.05, 0.05 + 1.0 + k / 2, Ik, Ik, Ik};
    return 6;
}

static void hand_massprops(double *M, double *zc, double J[3])
{
    part p[6];
    size_t n = hand_parts(p);
    double m = 0, mz = 0;
    for (size_t i = 0; i < n; ++i) { m += p[i].m; mz += p[i].m * p[i].z; }
    *M = m;
    *zc = mz / m;
    J[0] = J[1] = J[2] = 0;
    for (size_t i = 0; i < n; ++i) {
        double d = p[i].z - *zc;
        J[0] += p[i].Ixx + p[i].m * (p[i].y * p[i].y + d * d);
        J[1] += p[i].Iyy + p[i].m * d * d;
        J[2] += p[i].Izz + p[i].m * p[i].y * p[i].y;
    }
}

static amigo_urdf_model load_ok(void)
{
    amigo_urdf_model m;
    amigo_errbuf eb = {{0}};
    amigo_status s = amigo_urdf_model_load_file(AMIGO_URDF_FILE, "", &m, &eb);
    ck_assert_msg(s == AMIGO_OK, "load: %s (%s)", amigo_status_str(s), eb.msg);
    return m;
}

START_TEST(test_mass_com_inertia)
{
    amigo_urdf_model m = load_ok();
    double M, zc, J[3];
    hand_massprops(&M, &zc, J);
    ck_close(m.mass_kg, M, RTOL, 0);
    ck_close(m.mass_kg, 1.0655, 0, 1e-4); /* the stated ~1.06 kg (NOTES.md) */
    /* base_link is at the CoM by construction: the computed CoM is its origin */
    for (int i = 0; i < 3; ++i) ck_close(m.r_CM_B_m[i], 0.0, 0, ATOL_M);
    /* the cube centre sits z_c below the CoM */
    ck_close(m.r_cube_B_m[2], -zc, 0, ATOL_M);
    ck_close(m.J_C_B_kgm2[0], J[0], RTOL, 0);
    ck_close(m.J_C_B_kgm2[4], J[1], RTOL, 0);
    ck_close(m.J_C_B_kgm2[8], J[2], RTOL, 0);
    const int off[6] = {1, 2, 3, 5, 6, 7};
    for (int i = 0; i < 6; ++i) ck_close(m.J_C_B_kgm2[off[i]], 0.0, 0, RTOL * J[2]);
    ck_assert_uint_eq(m.n_links_with_mass, 6);
}
END_TEST

START_TEST(test_frames)
{
    amigo_urdf_model m = load_ok();
    double M, zc, J[3];
    hand_massprops(&M, &zc, J);
    /* nozzles: order +x in, +x out, -x in, -x out, +y in, +y out, -y in, -y out; arm 15 / 35 mm; thrust +z.
       the torque of a unit thrust, r x z = (y, -x, 0), must have the nozzle's sign and arm */
    const double arm[8] = {0.015, 0.035, 0.015, 0.035, 0.015, 0.035, 0.015, 0.035};
    for (int i = 0; i < 8; ++i) {
        const double *r = m.r_nozzle_B_m[i], *a = m.thrust_axis_B[i];
        ck_close(a[0], 0.0, 0, 1e-12); ck_close(a[1], 0.0, 0, 1e-12); ck_close(a[2], 1.0, 0, 1e-12);
        double tau_x = r[1] * a[2] - r[2] * a[1], tau_y = r[2] * a[0] - r[0] * a[2];
        double sign = (i % 4 < 2) ? 1.0 : -1.0;
        if (i < 4) { ck_close(tau_x, sign * arm[i], 0, ATOL_M); ck_close(tau_y, 0.0, 0, ATOL_M); }
        else { ck_close(tau_y, sign * arm[i], 0, ATOL_M); ck_close(tau_x, 0.0, 0, ATOL_M); }
        ck_close(r[2], -0.051 - zc, 0, ATOL_M); /* on the chip's outer face */
    }
    ck_close(m.sphere_radius_m, 0.5, 0, 1e-12);
    ck_close(m.r_sphere_B_m[2], 0.55 - zc, 0, ATOL_M);
    for (int k = 0; k < 8; ++k) {
        ck_close(m.cube_corners_B_m[k][0], (k & 1) ? 0.05 : -0.05, 0, ATOL_M);
        ck_close(m.cube_corners_B_m[k][1], (k & 2) ? 0.05 : -0.05, 0, ATOL_M);
        ck_close(m.cube_corners_B_m[k][2], ((k & 4) ? 0.05 : -0.05) - zc, 0, ATOL_M);
    }
    ck_close(m.wheel_axis_B[2], 1.0, 0, 1e-12);
    ck_close(m.J_wheel_kgm2, 2.25e-5, RTOL, 0);
    ck_close(m.wheel_max_speed_radps, 5000.0 * 2 * 3.14159265358979323846 / 60, 1e-11, 0);
    /* cameras: optical z (viewing direction) is body +x; left at +y */
    for (int c = 0; c < 2; ++c) {
        const double *q = m.q_B_camera[c];
        /* third column of the rotation matrix of q = image of the optical z axis in B */
        double zx = 2 * (q[0] * q[2] + q[1] * q[3]), zy = 2 * (q[1] * q[2] - q[0] * q[3]),
               zz = 1 - 2 * (q[0] * q[0] + q[1] * q[1]);
        ck_close(zx, 1.0, 0, 1e-9); ck_close(zy, 0.0, 0, 1e-9); ck_close(zz, 0.0, 0, 1e-9);
        ck_close(m.r_camera_B_m[c][1], c == 0 ? 0.05 : -0.05, 0, ATOL_M);
        ck_close(m.r_camera_B_m[c][2], 1.06 - zc, 0, ATOL_M);
    }
}
END_TEST

START_TEST(test_prefixed_model)
{
    /* a swarm robot's model (gen_urdf.py --prefix amigo_3/) gives the same mass properties */
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "python3 '%s' --prefix amigo_3/", AMIGO_URDF_GEN);
    FILE *p = popen(cmd, "r");
    ck_assert_ptr_nonnull(p);
    static char xml[1 << 16];
    size_t n = fread(xml, 1, sizeof xml - 1, p);
    xml[n] = '\0';
    ck_assert_int_eq(pclose(p), 0);
    ck_assert(n > 1000);
    amigo_urdf_model m, ref = load_ok();
    amigo_errbuf eb = {{0}};
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "amigo_3/", &m, &eb), AMIGO_OK);
    ck_close(m.mass_kg, ref.mass_kg, 1e-15, 0);
    ck_close(m.J_C_B_kgm2[0], ref.J_C_B_kgm2[0], 1e-15, 0);
    /* without the prefix the root is not 'base_link' */
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "", &m, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "amigo_3/base_link") != NULL);
}
END_TEST

START_TEST(test_fill_robot_params)
{
    /* the URDF fills robot.h's parameters, which then pass the core's own validation */
    amigo_urdf_model m = load_ok();
    amigo_robot_params p = amigo_robot_params_default();
    p.mass_kg = -1.0; /* must be overwritten */
    ck_assert_int_eq(amigo_urdf_model_fill_robot_params(&m, &p), AMIGO_OK);
    ck_assert_int_eq(amigo_robot_params_validate(&p), AMIGO_OK);
    double M, zc, J[3];
    hand_massprops(&M, &zc, J);
    ck_close(p.mass_kg, M, RTOL, 0);
    ck_close(p.J_B_kgm2[0], J[0], RTOL, 0);
    ck_close(p.J_B_kgm2[8], J[2], RTOL, 0);
    ck_close(p.J_wheel_kgm2, 2.25e-5, RTOL, 0);
    ck_close(p.r_nozzle_B_m[1][1], 0.035, 0, ATOL_M);
    ck_close(p.thrust_axis_B[5][2], 1.0, 0, 1e-12);
    ck_assert_uint_eq(p.contact_shape.n_corners, 8);
    ck_close(p.contact_shape.r_corner_B_m[0][2], -0.05 - zc, 0, ATOL_M);
    ck_close(p.contact_shape.r_sphere_B_m[2], 0.55 - zc, 0, ATOL_M);
    ck_close(p.contact_shape.sphere_radius_m, 0.5, 0, 1e-12);
    ck_close(p.wheel_speed_max_radps, 5000.0 * 2 * 3.14159265358979323846 / 60, 1e-11, 0);
    ck_assert_int_eq(amigo_urdf_model_fill_robot_params(NULL, &p), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_urdf_model_fill_robot_params(&m, NULL), AMIGO_ERR_NULL);
}
END_TEST

START_TEST(test_fill_matches_defaults)
{
    /* robot.c's amigo_robot_params_default() carries a copy of the URDF's mass properties and geometry for
       core unit tests; programs take them from the URDF. This fails when the copy drifts from the URDF.
       Every URDF-derived field of the filled struct is poisoned with NaN first, so a field the fill does not
       write cannot pass by accident. Tolerances: the URDF prints 12 significant digits and robot.c's
       constants have 11 to 16, so rtol 1e-9 (mass, inertia) and atol 1e-10 m (positions, axes) hold with
       margin while a 1 g mass change (1e-3 relative) or a 0.1 mm shift fails. */
    amigo_urdf_model m = load_ok();
    const amigo_robot_params d = amigo_robot_params_default();
    amigo_robot_params u = d;
    u.mass_kg = NAN;
    for (int k = 0; k < 9; ++k) u.J_B_kgm2[k] = NAN;
    u.J_wheel_kgm2 = NAN;
    u.wheel_speed_max_radps = NAN;
    for (int a = 0; a < 3; ++a) {
        u.wheel_axis_B[a] = NAN;
        u.contact_shape.r_sphere_B_m[a] = NAN;
        for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) u.r_nozzle_B_m[i][a] = u.thrust_axis_B[i][a] = NAN;
        for (int k = 0; k < 8; ++k) u.contact_shape.r_corner_B_m[k][a] = NAN;
    }
    u.contact_shape.sphere_radius_m = NAN;
    u.contact_shape.n_corners = 0;
    ck_assert_int_eq(amigo_urdf_model_fill_robot_params(&m, &u), AMIGO_OK);
    ck_close(d.mass_kg, u.mass_kg, RTOL, 0);
    for (int k = 0; k < 9; ++k) ck_close(d.J_B_kgm2[k], u.J_B_kgm2[k], RTOL, 1e-12);
    ck_close(d.J_wheel_kgm2, u.J_wheel_kgm2, RTOL, 0);
    ck_close(d.wheel_speed_max_radps, u.wheel_speed_max_radps, RTOL, 0);
    for (int a = 0; a < 3; ++a) {
        ck_close(d.wheel_axis_B[a], u.wheel_axis_B[a], 0, ATOL_M);
        ck_close(d.contact_shape.r_sphere_B_m[a], u.contact_shape.r_sphere_B_m[a], 0, ATOL_M);
        for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) {
            ck_close(d.r_nozzle_B_m[i][a], u.r_nozzle_B_m[i][a], 0, ATOL_M);
            ck_close(d.thrust_axis_B[i][a], u.thrust_axis_B[i][a], 0, ATOL_M);
        }
    }
    ck_assert_uint_eq(u.contact_shape.n_corners, d.contact_shape.n_corners);
    for (size_t k = 0; k < d.contact_shape.n_corners; ++k)
        for (int a = 0; a < 3; ++a) ck_close(d.contact_shape.r_corner_B_m[k][a], u.contact_shape.r_corner_B_m[k][a], 0, ATOL_M);
    ck_close(d.contact_shape.sphere_radius_m, u.contact_shape.sphere_radius_m, 0, ATOL_M);
}
END_TEST

static const char *MINI_HEAD = "<?xml version=\"1.0\"?><robot name=\"t\"><link name=\"base_link\"/>";

START_TEST(test_errors_untouched)
{
    amigo_urdf_model m, sentinel;
    memset(&sentinel, 0x5a, sizeof sentinel);
    m = sentinel;
    amigo_errbuf eb = {{0}};
    ck_assert_int_eq(amigo_urdf_model_load_file(NULL, "", &m, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_urdf_model_load_file(AMIGO_URDF_FILE, "", NULL, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_urdf_model_load_string(NULL, "", &m, &eb), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_urdf_model_load_string("<robot/>", "", NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_urdf_model_load_file("/nonexistent/amigo.urdf", "", &m, &eb), AMIGO_ERR_IO);
    ck_assert_int_eq(amigo_urdf_model_load_string("<robot name=\"t\"><link", "", &m, &eb), AMIGO_ERR_PARSE);
    ck_assert_int_eq(amigo_urdf_model_load_file(AMIGO_URDF_FILE, "amigo_9/", &m, &eb), AMIGO_ERR_PARAM);
    /* only base_link: no mass at all */
    char xml[4096];
    snprintf(xml, sizeof xml, "%s</robot>", MINI_HEAD);
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "", &m, &eb), AMIGO_ERR_PARAM);
    /* a mass with a non-positive-definite inertia */
    snprintf(xml, sizeof xml,
             "%s<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" "
             "iyz=\"0\" izz=\"1\"/></inertial></link><joint name=\"j\" type=\"fixed\"><parent link=\"base_link\"/>"
             "<child link=\"c\"/></joint></robot>", MINI_HEAD);
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "", &m, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "positive definite") != NULL);
    /* a valid mass but no nozzles */
    snprintf(xml, sizeof xml,
             "%s<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
             "iyz=\"0\" izz=\"1\"/></inertial></link><joint name=\"j\" type=\"fixed\"><parent link=\"base_link\"/>"
             "<child link=\"c\"/></joint></robot>", MINI_HEAD);
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "", &m, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "nozzle_0") != NULL);
    ck_assert(memcmp(&m, &sentinel, sizeof m) == 0);
}
END_TEST

START_TEST(test_sphere_geometry_required)
{
    /* the real model with the sphere's collision turned into a box must be refused */
    FILE *f = fopen(AMIGO_URDF_FILE, "r");
    ck_assert_ptr_nonnull(f);
    static char xml[1 << 16];
    size_t n = fread(xml, 1, sizeof xml - 1, f);
    fclose(f);
    xml[n] = '\0';
    char *s = strstr(xml, "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><sphere");
    ck_assert_ptr_nonnull(s);
    char *g = strstr(s, "<sphere radius=\"0.5\"/>");
    ck_assert_ptr_nonnull(g);
    memcpy(g, "<box size=\"1 1 1\"/>   ", strlen("<sphere radius=\"0.5\"/>"));
    amigo_urdf_model m;
    amigo_errbuf eb = {{0}};
    ck_assert_int_eq(amigo_urdf_model_load_string(xml, "", &m, &eb), AMIGO_ERR_PARAM);
    ck_assert(strstr(eb.msg, "sphere_link") != NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("urdf_model");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_mass_com_inertia);
    tcase_add_test(tc, test_frames);
    tcase_add_test(tc, test_prefixed_model);
    tcase_add_test(tc, test_errors_untouched);
    tcase_add_test(tc, test_sphere_geometry_required);
    tcase_add_test(tc, test_fill_robot_params);
    tcase_add_test(tc, test_fill_matches_defaults);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
