/* Unit tests of tracking.h.
 * References: closed forms (station point rotated by -w t, circle radius and speed, sensor frame
 * orthonormality, ray/sphere intersection distances), central finite differences for the
 * measurement Jacobian and the inverse-measurement Jacobian (step 1e-3 m / 1e-7 rad: the truncation
 * error ~ h^2 |f'''| is below 1e-10 of the entries at km ranges, so rtol 1e-6 leaves margin for
 * round-off ~ eps |f| / h), and sample moments of 4000 noisy measurements (mean within 4 standard
 * errors, standard deviation within 10 %, i.e. > 4 of its standard errors sqrt(1/(2N)) = 1.1 %).
 * Round-trip and frame identities are checked to 1e-12 relative (a few ulp of km-sized values). */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/vec.h"
#include "amigo_swarm/tracking.h"

static void ck_close(double x, double ref, double rtol, double atol)
{
    ck_assert_msg(fabs(x - ref) <= rtol * fabs(ref) + atol, "x = %.17g, ref = %.17g", x, ref);
}

START_TEST(mothership_station_and_orbit)
{
    amigo_tracking_mothership_params p = amigo_tracking_mothership_params_default();
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&p), AMIGO_OK);
    double r[3], v[3];
    double T = 2.0 * AMIGO_PI / p.spin_rate_rads;
    ck_assert_int_eq(amigo_tracking_mothership_state(&p, 0.25 * T, r, v), AMIGO_OK);
    /* inertial station over +x: a quarter spin later it is over A's -y, moving at -w R along x... */
    ck_close(r[0], 0.0, 0, 1e-9);
    ck_close(r[1], -2000.0, 1e-12, 0);
    ck_close(v[0], -p.spin_rate_rads * 2000.0, 1e-12, 0);
    p.frame = AMIGO_TRACKING_FRAME_FIXED;
    ck_assert_int_eq(amigo_tracking_mothership_state(&p, 0.25 * T, r, v), AMIGO_OK);
    ck_close(r[0], 2000.0, 1e-15, 0);
    ck_close(amigo_v3_norm(v), 0.0, 0, 0);
    /* inclined circle: radius and velocity (vs central differences of the position) */
    p.mode = AMIGO_TRACKING_ORBIT;
    p.orbit_radius_m = 3000.0;
    p.orbit_inclination_rad = 1.0;
    p.orbit_raan_rad = 0.3;
    p.orbit_phase0_rad = 0.2;
    p.orbit_rate_rads = 2.0 * AMIGO_PI / 7200.0;
    for (int f = 0; f < 2; ++f) {
        p.frame = f ? AMIGO_TRACKING_FRAME_FIXED : AMIGO_TRACKING_FRAME_INERTIAL;
        double rp[3], rm[3], h = 0.01, t = 1234.0;
        ck_assert_int_eq(amigo_tracking_mothership_state(&p, t, r, v), AMIGO_OK);
        ck_close(amigo_v3_norm(r), 3000.0, 1e-12, 0);
        amigo_tracking_mothership_state(&p, t + h, rp, NULL);
        amigo_tracking_mothership_state(&p, t - h, rm, NULL);
        for (int i = 0; i < 3; ++i) ck_close(v[i], (rp[i] - rm[i]) / (2 * h), 1e-7, 1e-9);
    }
}
END_TEST

START_TEST(mothership_errors)
{
    amigo_tracking_mothership_params p = amigo_tracking_mothership_params_default();
    double r[3];
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_mothership_state(NULL, 0, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_mothership_state(&p, 0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_mothership_state(&p, NAN, r, NULL), AMIGO_ERR_NONFINITE);
    amigo_tracking_mothership_params b = p;
    b.r_station_m[0] = 0.0;
    ck_assert_int_eq(amigo_tracking_mothership_state(&b, 0, r, NULL), AMIGO_ERR_PARAM);
    b = p; b.mode = (amigo_tracking_mothership_mode)7;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.frame = (amigo_tracking_frame)7;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.spin_rate_rads = NAN;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.mode = AMIGO_TRACKING_ORBIT; b.orbit_radius_m = -1;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
    b.orbit_radius_m = 1; b.orbit_inclination_rad = 4.0;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
    b.orbit_inclination_rad = 0.0; b.orbit_rate_rads = INFINITY;
    ck_assert_int_eq(amigo_tracking_mothership_params_validate(&b), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(sensor_frame_orthonormal)
{
    const double pos[3][3] = {{2000, 100, -300}, {0, 0, 1500}, {0, 0, -10}};
    for (int c = 0; c < 3; ++c) {
        double D[9];
        ck_assert_int_eq(amigo_tracking_sensor_frame(pos[c], D), AMIGO_OK);
        double DDt[9], Dt[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Dt[3 * i + j] = D[3 * j + i];
        amigo_m33_mul(DDt, D, Dt);
        for (int i = 0; i < 9; ++i) ck_close(DDt[i], (i % 4 == 0) ? 1.0 : 0.0, 0, 1e-14);
        /* x_S toward the asteroid centre */
        double n = amigo_v3_norm(pos[c]);
        for (int j = 0; j < 3; ++j) ck_close(D[j], -pos[c][j] / n, 0, 1e-15);
        /* right-handed: det = +1 */
        double y[3];
        amigo_v3_cross(y, &D[6], &D[0]);
        for (int j = 0; j < 3; ++j) ck_close(D[3 + j], y[j], 0, 1e-15);
    }
    double D[9], z0[3] = {0, 0, 0}, bad[3] = {NAN, 0, 0};
    ck_assert_int_eq(amigo_tracking_sensor_frame(z0, D), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_tracking_sensor_frame(bad, D), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_tracking_sensor_frame(NULL, D), AMIGO_ERR_NULL);
}
END_TEST

START_TEST(measurement_jacobian_vs_finite_differences)
{
    const double rM[3] = {1800.0, -400.0, 600.0};
    double D[9];
    amigo_tracking_sensor_frame(rM, D);
    const double targets[3][3] = {{300.0, 50.0, -120.0}, {-100.0, 250.0, 200.0}, {10.0, -300.0, -50.0}};
    for (int c = 0; c < 3; ++c) {
        double z[3], H[18];
        ck_assert_int_eq(amigo_tracking_h(rM, D, targets[c], z, H), AMIGO_OK);
        ck_close(z[2], sqrt(pow(targets[c][0] - rM[0], 2) + pow(targets[c][1] - rM[1], 2) + pow(targets[c][2] - rM[2], 2)), 1e-14, 0);
        for (int j = 0; j < 3; ++j) {
            double rp[3], rm[3], zp[3], zm[3], h = 1e-3;
            amigo_v3_copy(rp, targets[c]);
            amigo_v3_copy(rm, targets[c]);
            rp[j] += h;
            rm[j] -= h;
            amigo_tracking_h(rM, D, rp, zp, NULL);
            amigo_tracking_h(rM, D, rm, zm, NULL);
            for (int i = 0; i < 3; ++i) ck_close(H[6 * i + j], (zp[i] - zm[i]) / (2 * h), 1e-6, 1e-13);
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 3; j < 6; ++j) ck_assert(H[6 * i + j] == 0.0);
        /* inverse: round trip and its Jacobian */
        double r[3], G[9];
        ck_assert_int_eq(amigo_tracking_h_inverse(rM, D, z, r, G), AMIGO_OK);
        for (int i = 0; i < 3; ++i) ck_close(r[i], targets[c][i], 1e-12, 1e-9);
        for (int j = 0; j < 3; ++j) {
            double zp[3], zm[3], a[3], b[3], h = (j < 2) ? 1e-7 : 1e-3;
            amigo_v3_copy(zp, z);
            amigo_v3_copy(zm, z);
            zp[j] += h;
            zm[j] -= h;
            amigo_tracking_h_inverse(rM, D, zp, a, NULL);
            amigo_tracking_h_inverse(rM, D, zm, b, NULL);
            for (int i = 0; i < 3; ++i) ck_close(G[3 * i + j], (a[i] - b[i]) / (2 * h), 1e-6, 1e-6);
        }
    }
}
END_TEST

START_TEST(measurement_errors)
{
    const double rM[3] = {2000, 0, 0}, r[3] = {0, 0, 0};
    double D[9], z[3], H[18], G[9], nanv[3] = {NAN, 0, 0};
    amigo_tracking_sensor_frame(rM, D);
    ck_assert_int_eq(amigo_tracking_h(NULL, D, r, z, H), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_h(rM, D, nanv, z, H), AMIGO_ERR_NONFINITE);
    /* target straight "above" the mothership along z_S: azimuth undefined */
    double above[3] = {2000, 0, 100};
    ck_assert_int_eq(amigo_tracking_h(rM, D, above, z, H), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_tracking_h(rM, D, rM, z, H), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_tracking_h_inverse(rM, D, NULL, z, G), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_h_inverse(rM, D, nanv, z, G), AMIGO_ERR_NONFINITE);
}
END_TEST

START_TEST(ellipsoid_occluder)
{
    amigo_tracking_ellipsoid e = {{1.0, 1.0, 1.0}};
    const double o[3] = {10, 0, 0}, d[3] = {-1, 0, 0};
    int hit = -1;
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o, d, 20.0, &hit), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o, d, 8.999, &hit), AMIGO_OK); /* surface at t = 9 */
    ck_assert_int_eq(hit, 0);
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o, d, 9.001, &hit), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    const double o2[3] = {10, 1.001, 0};
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o2, d, 20.0, &hit), AMIGO_OK); /* passes by */
    ck_assert_int_eq(hit, 0);
    const double away[3] = {1, 0, 0};
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o, away, 20.0, &hit), AMIGO_OK); /* points away */
    ck_assert_int_eq(hit, 0);
    const double in[3] = {0.5, 0, 0};
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, in, away, 0.1, &hit), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    /* elongated: a = 3 along x; from (10, 0, 0) the surface is at t = 7 */
    amigo_tracking_ellipsoid e3 = {{3.0, 1.0, 1.0}};
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e3, o, d, 6.999, &hit), AMIGO_OK);
    ck_assert_int_eq(hit, 0);
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e3, o, d, 7.001, &hit), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(NULL, o, d, 1, &hit), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&e, o, d, NAN, &hit), AMIGO_ERR_NONFINITE);
    amigo_tracking_ellipsoid bad = {{1.0, 0.0, 1.0}};
    ck_assert_int_eq(amigo_tracking_ellipsoid_los(&bad, o, d, 1, &hit), AMIGO_ERR_PARAM);
}
END_TEST

static int n_los_calls;
static amigo_status failing_los(void *u, const double *o, const double *d, double t, int *hit)
{
    (void)u; (void)o; (void)d; (void)t; (void)hit;
    n_los_calls++;
    return AMIGO_ERR_INTERNAL;
}

START_TEST(visibility_with_occluder)
{
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    amigo_tracking_ellipsoid sph = {{500.0, 500.0, 500.0}};
    const double rM[3] = {2000, 0, 0};
    int vis = -1;
    const double near_side[3] = {510, 0, 0}, far_side[3] = {-510, 0, 0}, limb[3] = {0, 600, 0};
    const double out_fov[3] = {0, 1500, 0}, too_far[3] = {-30000, 0, 0};
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, near_side, amigo_tracking_ellipsoid_los, &sph, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 1);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, far_side, amigo_tracking_ellipsoid_los, &sph, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, far_side, NULL, NULL, &vis), AMIGO_OK); /* no occluder */
    ck_assert_int_eq(vis, 1);
    /* the line to (0,600,0) passes 2000*600/sqrt(2000^2+600^2) = 574.7 m > 500 m from the centre */
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, limb, amigo_tracking_ellipsoid_los, &sph, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 1);
    /* 36.9 deg off the boresight > 30 deg half cone */
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, out_fov, NULL, NULL, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, too_far, NULL, NULL, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    /* a robot centre 0.2 m inside the occluder: visible only thanks to the line-of-sight margin */
    const double embedded[3] = {499.8, 0, 0};
    sp.los_margin_m = 0.0;
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, embedded, amigo_tracking_ellipsoid_los, &sph, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    sp.los_margin_m = 0.5;
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, embedded, amigo_tracking_ellipsoid_los, &sph, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 1);
    /* errors */
    n_los_calls = 0;
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, near_side, failing_los, NULL, &vis), AMIGO_ERR_INTERNAL);
    ck_assert_int_eq(n_los_calls, 1);
    ck_assert_int_eq(amigo_tracking_visible(NULL, rM, near_side, NULL, NULL, &vis), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, near_side, NULL, NULL, NULL), AMIGO_ERR_NULL);
    const double nanv[3] = {0, NAN, 0};
    ck_assert_int_eq(amigo_tracking_visible(&sp, nanv, near_side, NULL, NULL, &vis), AMIGO_ERR_NONFINITE);
    amigo_tracking_sensor_params bad = sp;
    bad.fov_half_angle_rad = 2.0;
    ck_assert_int_eq(amigo_tracking_visible(&bad, rM, near_side, NULL, NULL, &vis), AMIGO_ERR_PARAM);
}
END_TEST

/* The same geometry on a mesh occluder: a regular octahedron of circumradius 500 m (its faces are
 * 500/sqrt(3) = 288.7 m from the centre), through the BODY team's ray cast. */
START_TEST(visibility_with_mesh_occluder)
{
    double v[18] = {500, 0, 0, -500, 0, 0, 0, 500, 0, 0, -500, 0, 0, 0, 500, 0, 0, -500};
    uint32_t f[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    amigo_shape sh = {6, 8, v, f};
    amigo_bvh *b = NULL;
    ck_assert_int_eq(amigo_bvh_create(&sh, &b), AMIGO_OK);
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    const double rM[3] = {2000, 0, 0}, near_side[3] = {501, 0, 0}, far_side[3] = {-501, 0, 0};
    /* (0, 300, 0): |x|+|y|+|z| = 300 < 500, inside the body; (200, 0, 400): 600 > 500, outside,
     * and along the line from the mothership |x|+|z| = 2000 - 1400 s stays >= 600 */
    const double inside[3] = {0, 300, 0}, above[3] = {200, 0, 400};
    int vis = -1;
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, near_side, amigo_tracking_mesh_los, b, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 1);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, far_side, amigo_tracking_mesh_los, b, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, inside, amigo_tracking_mesh_los, b, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 0);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, above, amigo_tracking_mesh_los, b, &vis), AMIGO_OK);
    ck_assert_int_eq(vis, 1);
    ck_assert_int_eq(amigo_tracking_visible(&sp, rM, near_side, amigo_tracking_mesh_los, NULL, &vis), AMIGO_ERR_NULL);
    amigo_bvh_destroy(b);
}
END_TEST

START_TEST(sensor_params_validation)
{
    amigo_tracking_sensor_params p = amigo_tracking_sensor_params_default(), b;
    ck_assert_int_eq(amigo_tracking_sensor_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_tracking_sensor_params_validate(NULL), AMIGO_ERR_NULL);
    b = p; b.sigma_az_rad = 0; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.sigma_el_rad = NAN; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.sigma_range_m = -1; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.fov_half_angle_rad = 0; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.min_range_m = -1; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.max_range_m = b.min_range_m; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.los_margin_m = -0.1; ck_assert_int_eq(amigo_tracking_sensor_params_validate(&b), AMIGO_ERR_PARAM);
}
END_TEST

START_TEST(noisy_measurement_statistics)
{
    amigo_tracking_mothership_params mp = amigo_tracking_mothership_params_default();
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    amigo_tracking_ellipsoid sph = {{500.0, 500.0, 500.0}};
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 11);
    const double r[3] = {480.0, 60.0, 140.0};
    const int n = 4000;
    double s1[3] = {0}, s2[3] = {0}, zt[3];
    amigo_tracking_measurement m;
    for (int k = 0; k < n; ++k) {
        ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, 0.0, r, amigo_tracking_ellipsoid_los, &sph, &rng, &m), AMIGO_OK);
        ck_assert_int_eq(m.visible, 1);
        for (int i = 0; i < 3; ++i) {
            s1[i] += m.z[i];
            s2[i] += m.z[i] * m.z[i];
        }
    }
    ck_assert_int_eq(amigo_tracking_h(m.r_MA_A_m, m.dcm_SA, r, zt, NULL), AMIGO_OK);
    const double sig[3] = {sp.sigma_az_rad, sp.sigma_el_rad, sp.sigma_range_m};
    for (int i = 0; i < 3; ++i) {
        double mean = s1[i] / n, sd = sqrt(s2[i] / n - mean * mean);
        ck_close(mean, zt[i], 0, 4.0 * sig[i] / sqrt((double)n));
        ck_close(sd, sig[i], 0.1, 0);
    }
    /* hidden robot: not visible, rng untouched */
    const double hidden[3] = {-520.0, 0, 0};
    amigo_swarm_rng before = rng;
    ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, 0.0, hidden, amigo_tracking_ellipsoid_los, &sph, &rng, &m), AMIGO_OK);
    ck_assert_int_eq(m.visible, 0);
    ck_assert(memcmp(&before.s, &rng.s, sizeof rng.s) == 0);
    /* errors leave the output untouched */
    amigo_tracking_measurement keep = m;
    ck_assert_int_eq(amigo_tracking_measure(NULL, &sp, 0.0, r, NULL, NULL, &rng, &m), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, 0.0, r, NULL, NULL, NULL, &m), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, NAN, r, NULL, NULL, &rng, &m), AMIGO_ERR_NONFINITE);
    mp.orbit_radius_m = -1;
    mp.mode = AMIGO_TRACKING_ORBIT;
    ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, 0.0, r, NULL, NULL, &rng, &m), AMIGO_ERR_PARAM);
    ck_assert(memcmp(&keep, &m, sizeof m) == 0);
}
END_TEST

START_TEST(figures_of_merit)
{
    amigo_tracking_stats s;
    ck_assert_int_eq(amigo_tracking_stats_reset(&s), AMIGO_OK);
    ck_assert(isnan(amigo_tracking_stats_rms_position_error_m(&s)));
    ck_assert(isnan(amigo_tracking_stats_visible_fraction(&s)));
    const double t[3] = {0, 0, 0}, e1[3] = {3, 4, 0}, e2[3] = {0, 0, 0};
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 1, 1, e1, t), AMIGO_OK);
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 0, 1, e2, t), AMIGO_OK);
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 0, 0, NULL, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 1, 0, NULL, NULL), AMIGO_OK);
    /* rms of {5, 0} = sqrt(12.5); visible 2 of 4 */
    ck_close(amigo_tracking_stats_rms_position_error_m(&s), sqrt(12.5), 1e-15, 0);
    ck_close(amigo_tracking_stats_visible_fraction(&s), 0.5, 0, 0);
    ck_close(amigo_tracking_stats_rms_visible_error_m(&s), 5.0, 1e-15, 0); /* only the visible one: 5 */
    ck_assert(isnan(amigo_tracking_stats_rms_visible_error_m(NULL)));
    ck_assert_int_eq(amigo_tracking_stats_add(NULL, 1, 0, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 1, 1, NULL, t), AMIGO_ERR_NULL);
    const double nanv[3] = {NAN, 0, 0};
    ck_assert_int_eq(amigo_tracking_stats_add(&s, 1, 1, nanv, t), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_tracking_stats_reset(NULL), AMIGO_ERR_NULL);
    ck_assert_uint_eq(s.n_epochs, 4);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("tracking");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, mothership_station_and_orbit);
    tcase_add_test(tc, mothership_errors);
    tcase_add_test(tc, sensor_frame_orthonormal);
    tcase_add_test(tc, measurement_jacobian_vs_finite_differences);
    tcase_add_test(tc, measurement_errors);
    tcase_add_test(tc, ellipsoid_occluder);
    tcase_add_test(tc, visibility_with_occluder);
    tcase_add_test(tc, visibility_with_mesh_occluder);
    tcase_add_test(tc, sensor_params_validation);
    tcase_add_test(tc, noisy_measurement_statistics);
    tcase_add_test(tc, figures_of_merit);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
