/* Tests of tracker.h on the coarse Itokawa mesh (bodies.h "itokawa_1622", 1622 faces) with the
 * BODY team's ray cast as the occluder: four robots resting on the surface, the mothership
 * station-keeping 2 km over the equator in asteroid_inertial while Itokawa turns (12.132 h), one
 * day at one epoch per minute.
 * References: (1) the visible fraction equals an independent recount with amigo_tracking_visible()
 * on the same geometry (exact: same decisions); it lies strictly between 0 and 1 and drops when the
 * mesh occludes (property: the far side hides the robots); (2) the RMS position error is consistent
 * with the filters' own covariance: rms_all^2 <= 9 * mean trace(P_r) (a 3-sigma bound; the all-epoch
 * RMS includes coasting through occultations), and the summary RMS (tracked epochs) is at the sensor scale (< 1 m for
 * 0.1 mrad at ~2 km and 0.5 m range noise); (3) determinism: the same seed
 * gives bit-identical figures. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_swarm/tracker.h"

static amigo_bvh *bvh;
static amigo_shape shape;
static double robots[3 * 4];
static amigo_tracker T;

static void setup(void)
{
    const amigo_body_info *b = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(b);
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_body_load_shape(b, NULL, &shape, &eb);
    ck_assert_msg(st >= 0, "%s", eb.msg);
    ck_assert_int_eq(amigo_bvh_create(&shape, &bvh), AMIGO_OK);
    /* robots: the surface points nearest to four far points on the equator and at mid latitude,
     * inflatable centres 0.5 m above along the normal */
    const double dirs[4][3] = {{1, 0, 0.2}, {0, 1, 0}, {-1, 0, -0.2}, {0.5, -1, 0.5}};
    for (int i = 0; i < 4; ++i) {
        double far[3];
        amigo_v3_scale(far, 2000.0 / amigo_v3_norm(dirs[i]), dirs[i]);
        amigo_surface_point sp;
        ck_assert_int_eq(amigo_surface_closest(bvh, far, &sp), AMIGO_OK);
        amigo_v3_axpy(&robots[3 * i], sp.p_PO_A_m, 0.5, sp.n_A);
    }
}

static void teardown(void)
{
    amigo_bvh_destroy(bvh);
    amigo_shape_free(&shape);
}

static void run_day(const amigo_tracker_params *p, amigo_tracking_los_fn los, void *user, uint64_t seed,
                    double *rms, double *vis, double *mean_trace, unsigned long *recount)
{
    ck_assert_int_eq(amigo_tracker_init(p, 4, seed, &T), AMIGO_OK);
    double sum_tr = 0;
    unsigned long n_tr = 0, n_vis = 0;
    for (int k = 0; k < 1440; ++k) {
        double t = 60.0 * k;
        int v[4];
        ck_assert_int_eq(amigo_tracker_step(p, &T, t, robots, los, user, v), AMIGO_OK);
        double rM[3];
        amigo_tracking_mothership_state(&p->mothership, t, rM, NULL);
        for (int i = 0; i < 4; ++i) {
            int vv;
            ck_assert_int_eq(amigo_tracking_visible(&p->sensor, rM, &robots[3 * i], los, user, &vv), AMIGO_OK);
            ck_assert_int_eq(vv, v[i]);
            n_vis += (unsigned long)vv;
            double x[6], P[36];
            int valid;
            ck_assert_int_eq(amigo_tracker_estimate(&T, (size_t)i, x, P, &valid), AMIGO_OK);
            if (valid) { sum_tr += P[0] + P[7] + P[14]; ++n_tr; }
        }
    }
    ck_assert_int_eq(amigo_tracker_figures(&T, rms, vis), AMIGO_OK);
    *mean_trace = sum_tr / (double)n_tr;
    *recount = n_vis;
}

START_TEST(figures_on_itokawa)
{
    amigo_tracker_params p = amigo_tracker_params_default();
    p.sensor.fov_half_angle_rad = 0.6;
    double rms, vis, tr, rms2, vis2, tr2, rms3, vis3, tr3;
    unsigned long n, n2, n3;
    run_day(&p, amigo_tracking_mesh_los, bvh, 1, &rms, &vis, &tr, &n);
    ck_assert_double_eq_tol(vis, (double)n / (4.0 * 1440.0), 1e-15);
    ck_assert(vis > 0.05 && vis < 0.95);
    double ra = amigo_tracker_rms_all_epochs_m(&T);
    ck_assert_msg(ra * ra <= 9.0 * tr, "rms %g vs sqrt(mean trace P) %g", ra, sqrt(tr));
    ck_assert_msg(rms < 1.0, "rms while tracked %g m", rms);
    ck_assert(rms < ra);
    /* determinism */
    run_day(&p, amigo_tracking_mesh_los, bvh, 1, &rms2, &vis2, &tr2, &n2);
    ck_assert(rms2 == rms && vis2 == vis);
    /* without an occluder more epochs are visible */
    run_day(&p, NULL, NULL, 1, &rms3, &vis3, &tr3, &n3);
    ck_assert_msg(vis3 > vis, "no occluder %g, mesh %g", vis3, vis);
}
END_TEST

START_TEST(errors)
{
    amigo_tracker_params p = amigo_tracker_params_default(), b;
    ck_assert_int_eq(amigo_tracker_params_validate(NULL), AMIGO_ERR_NULL);
    b = p; b.sensor.sigma_range_m = 0; ck_assert_int_eq(amigo_tracker_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.ekf.q_accel_m2s3 = -1; ck_assert_int_eq(amigo_tracker_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.mothership.spin_rate_rads = NAN; ck_assert_int_eq(amigo_tracker_params_validate(&b), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_tracker_init(&p, 0, 1, &T), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_tracker_init(&p, AMIGO_TRACKER_MAX_ROBOTS + 1, 1, &T), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_tracker_init(&b, 1, 1, &T), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_tracker_init(NULL, 1, 1, &T), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracker_init(&p, 4, 1, &T), AMIGO_OK);
    double rms, vis, x[6];
    int valid;
    ck_assert_int_eq(amigo_tracker_figures(&T, &rms, &vis), AMIGO_OK);
    ck_assert(isnan(rms) && isnan(vis));
    ck_assert_int_eq(amigo_tracker_figures(&T, NULL, &vis), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracker_step(&p, &T, 0.0, NULL, NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracker_step(&p, &T, NAN, robots, NULL, NULL, NULL), AMIGO_ERR_NONFINITE);
    double bad[12];
    memcpy(bad, robots, sizeof bad);
    bad[7] = INFINITY;
    ck_assert_int_eq(amigo_tracker_step(&p, &T, 0.0, bad, NULL, NULL, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_tracker_step(&b, &T, 0.0, robots, NULL, NULL, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_tracker_step(&p, &T, 5.0, robots, NULL, NULL, NULL), AMIGO_OK);
    ck_assert_int_eq(amigo_tracker_step(&p, &T, 5.0, robots, NULL, NULL, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_tracker_estimate(&T, 4, x, NULL, &valid), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_tracker_estimate(&T, 0, NULL, NULL, &valid), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_tracker_estimate(&T, 0, x, NULL, &valid), AMIGO_OK);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("tracker");
    TCase *tc = tcase_create("itokawa");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, figures_on_itokawa);
    tcase_add_test(tc, errors);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
