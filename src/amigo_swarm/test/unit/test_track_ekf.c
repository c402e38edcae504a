/* Unit tests of track_ekf.h.
 * References: the closed-form NCV transition and noise matrices; a Monte Carlo consistency check
 * (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and Navigation", 5.4):
 * 50 independent runs of a truth drawn from the filter's own process model, observed from an
 * orbiting mothership with the sensor's noise; the average NEES (6 dof) and NIS (3 dof) over the 50
 * runs must lie inside the two-sided 95 % chi-square bounds [chi2(0.025, 50 k), chi2(0.975, 50 k)]/50
 * at >= 90 % of the 100 epochs (95 % expected for a consistent filter), and its mean over the epochs
 * inside the same bounds. Chi-square quantiles from the Wilson-Hilferty approximation (relative error < 1e-3 for
 * 150 and 300 dof, far below the width of the bounds). The seed is fixed, so the outcome is
 * deterministic; an inconsistent filter (e.g. R or Q off by a factor 2) fails it. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

#include "amigo_dynamics/vec.h"
#include "amigo_swarm/track_ekf.h"

static void ck_close(double x, double ref, double rtol, double atol)
{
    ck_assert_msg(fabs(x - ref) <= rtol * fabs(ref) + atol, "x = %.17g, ref = %.17g", x, ref);
}

/* Wilson-Hilferty chi-square quantile for k dof at the standard normal quantile z */
static double chi2_quantile(double k, double z)
{
    double a = 2.0 / (9.0 * k);
    return k * pow(1.0 - a + z * sqrt(a), 3);
}

START_TEST(process_model_closed_form)
{
    amigo_track_ekf_params p = amigo_track_ekf_params_default();
    p.q_accel_m2s3 = 2e-6;
    double F[36], Q[36], dt = 7.0;
    ck_assert_int_eq(amigo_track_ekf_process(&p, dt, F, Q), AMIGO_OK);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double f = (i == j) ? 1.0 : ((j == i + 3) ? dt : 0.0);
            double q = 0.0;
            if (i % 3 == j % 3) {
                if (i < 3 && j < 3) q = p.q_accel_m2s3 * dt * dt * dt / 3;
                else if (i >= 3 && j >= 3) q = p.q_accel_m2s3 * dt;
                else q = p.q_accel_m2s3 * dt * dt / 2;
            }
            ck_close(F[6 * i + j], f, 0, 0);
            ck_close(Q[6 * i + j], q, 1e-15, 0);
        }
    ck_assert_int_eq(amigo_track_ekf_process(&p, -1.0, F, Q), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_track_ekf_process(&p, NAN, F, Q), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_track_ekf_process(NULL, 1.0, F, Q), AMIGO_ERR_NULL);
    /* predict moves the mean along the velocity */
    amigo_track_ekf_state s;
    double x0[6] = {1, 2, 3, 0.1, -0.2, 0.3}, P0[36] = {0};
    for (int i = 0; i < 6; ++i) P0[7 * i] = 1.0;
    ck_assert_int_eq(amigo_track_ekf_init(&p, &s, 5.0, x0, P0), AMIGO_OK);
    ck_assert_int_eq(amigo_track_ekf_predict(&p, &s, 15.0), AMIGO_OK);
    ck_close(s.x[0], 2.0, 1e-15, 0);
    ck_close(s.x[1], 0.0, 0, 1e-15);
    ck_close(s.P[0], 1.0 + 100.0 + p.q_accel_m2s3 * 1000.0 / 3.0, 1e-15, 0);
    ck_assert_int_eq(amigo_track_ekf_predict(&p, &s, 14.0), AMIGO_ERR_RANGE);
}
END_TEST

/* one Monte Carlo run: fills nees[k], nis[k] for k < n_epochs */
static void run_once(uint64_t seed, int n_epochs, double dt, double q_truth, double *nees, double *nis)
{
    amigo_tracking_mothership_params mp = amigo_tracking_mothership_params_default();
    mp.mode = AMIGO_TRACKING_ORBIT;
    mp.orbit_radius_m = 2000.0;
    mp.orbit_inclination_rad = 0.5;
    mp.orbit_rate_rads = 2.0 * AMIGO_PI / 20000.0;
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    sp.fov_half_angle_rad = 1.5; /* keep every epoch visible: this test is about the filter */
    amigo_track_ekf_params p = amigo_track_ekf_params_default();
    p.q_accel_m2s3 = 1e-6;
    p.sigma_v0_mps = 0.05;
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, seed);
    double x[6] = {400.0, 100.0, 250.0, 0, 0, 0};
    for (int i = 3; i < 6; ++i) x[i] = p.sigma_v0_mps * amigo_swarm_rng_normal(&rng);
    double L11 = sqrt(q_truth * dt * dt * dt / 3.0), L21 = q_truth * dt * dt / 2.0 / L11;
    double L22 = sqrt(q_truth * dt - L21 * L21);
    amigo_track_ekf_state s;
    amigo_track_ekf_reset(&s);
    for (int k = 0; k <= n_epochs; ++k) {
        if (k > 0)
            for (int i = 0; i < 3; ++i) {
                double g1 = amigo_swarm_rng_normal(&rng), g2 = amigo_swarm_rng_normal(&rng);
                x[i] += dt * x[i + 3] + L11 * g1;
                x[i + 3] += L21 * g1 + L22 * g2;
            }
        amigo_tracking_measurement m;
        ck_assert_int_eq(amigo_tracking_measure(&mp, &sp, k * dt, x, NULL, NULL, &rng, &m), AMIGO_OK);
        ck_assert_int_eq(m.visible, 1);
        if (k == 0) {
            ck_assert_int_eq(amigo_track_ekf_step(&p, &sp, &s, &m, NULL), AMIGO_OK);
            continue;
        }
        double q = NAN, e = NAN;
        int acc = 0;
        ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, &q, &acc), AMIGO_OK);
        ck_assert_int_eq(acc, 1);
        ck_assert_int_eq(amigo_track_ekf_nees(&s, x, &e), AMIGO_OK);
        nees[k - 1] = e;
        nis[k - 1] = q;
    }
}

static void consistency(double q_truth, int *ok_nees, int *ok_nis)
{
    enum { RUNS = 50, EPOCHS = 100 };
    static double nees[RUNS][EPOCHS], nis[RUNS][EPOCHS];
    for (int r = 0; r < RUNS; ++r) run_once(1000 + (uint64_t)r, EPOCHS, 10.0, q_truth, nees[r], nis[r]);
    const double z = 1.959963984540054;
    double lo6 = chi2_quantile(6.0 * RUNS, -z) / RUNS, hi6 = chi2_quantile(6.0 * RUNS, z) / RUNS;
    double lo3 = chi2_quantile(3.0 * RUNS, -z) / RUNS, hi3 = chi2_quantile(3.0 * RUNS, z) / RUNS;
    int in6 = 0, in3 = 0;
    double g6 = 0, g3 = 0;
    for (int k = 0; k < EPOCHS; ++k) {
        double a6 = 0, a3 = 0;
        for (int r = 0; r < RUNS; ++r) {
            a6 += nees[r][k] / RUNS;
            a3 += nis[r][k] / RUNS;
        }
        int i6 = a6 >= lo6 && a6 <= hi6, i3 = a3 >= lo3 && a3 <= hi3;
        in6 += i6;
        in3 += i3;
        g6 += a6 / EPOCHS;
        g3 += a3 / EPOCHS;
        if (getenv("AMIGO_DEBUG")) fprintf(stderr, "%d %g %g [%g %g] [%g %g]\n", k, a6, a3, lo6, hi6, lo3, hi3);
    }
    /* the grand mean over epochs varies less than one epoch's average: the bounds are conservative */
    *ok_nees = in6 >= 90 && g6 >= lo6 && g6 <= hi6;
    *ok_nis = in3 >= 90 && g3 >= lo3 && g3 <= hi3;
}

START_TEST(nees_nis_consistency)
{
    int a, b;
    consistency(1e-6, &a, &b); /* truth = filter model */
    ck_assert_msg(a, "NEES outside its chi-square bounds");
    ck_assert_msg(b, "NIS outside its chi-square bounds");
    /* the check has teeth: truth 10x noisier than the filter assumes is flagged */
    consistency(1e-5, &a, &b);
    ck_assert_msg(!a, "an inconsistent filter passed the NEES check");
}
END_TEST

START_TEST(gate_wrap_and_invisible)
{
    amigo_track_ekf_params p = amigo_track_ekf_params_default();
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    amigo_tracking_measurement m;
    memset(&m, 0, sizeof m);
    amigo_v3_set(m.r_MA_A_m, 2000, 0, 0);
    amigo_tracking_sensor_frame(m.r_MA_A_m, m.dcm_SA);
    const double r[3] = {450, 30, 20};
    amigo_tracking_h(m.r_MA_A_m, m.dcm_SA, r, m.z, NULL);
    m.visible = 1;
    amigo_track_ekf_state s;
    amigo_track_ekf_reset(&s);
    ck_assert_int_eq(amigo_track_ekf_step(&p, &sp, &s, &m, NULL), AMIGO_OK);
    ck_assert_int_eq(s.initialised, 1);
    for (int i = 0; i < 3; ++i) ck_close(s.x[i], r[i], 1e-12, 1e-9);
    /* invisible: propagates only */
    m.visible = 0;
    m.t_s = 10.0;
    double nis = 0;
    int acc = -1;
    double P00 = s.P[0];
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, &nis, &acc), AMIGO_OK);
    ck_assert_int_eq(acc, 0);
    ck_assert(isnan(nis));
    ck_assert(s.P[0] > P00);
    /* gate: a 100 m range outlier (NIS ~ 4e4) is rejected, a clean one accepted */
    p.gate_nis = 16.27; /* chi-square 3 dof, 0.999 */
    m.visible = 1;
    m.t_s = 20.0;
    amigo_tracking_h(m.r_MA_A_m, m.dcm_SA, r, m.z, NULL);
    m.z[2] += 100.0;
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, &nis, &acc), AMIGO_OK);
    ck_assert_int_eq(acc, 0);
    ck_assert(nis > 1000.0);
    ck_assert_uint_eq(s.n_rejected, 1);
    m.z[2] -= 100.0;
    m.t_s = 30.0;
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, &nis, &acc), AMIGO_OK);
    ck_assert_int_eq(acc, 1);
    ck_assert(nis < 1.0);
    /* azimuth wrap: a target behind the mothership (az near pi); measured -pi + 1e-6 vs predicted
     * pi - 1e-6 is a small innovation, not 2 pi */
    amigo_track_ekf_params p2 = amigo_track_ekf_params_default();
    double x0[6] = {2500, -0.25, 0, 0, 0, 0}, P0[36] = {0};
    for (int i = 0; i < 6; ++i) P0[7 * i] = 1.0;
    ck_assert_int_eq(amigo_track_ekf_init(&p2, &s, 0.0, x0, P0), AMIGO_OK);
    double zp[3];
    amigo_tracking_h(m.r_MA_A_m, m.dcm_SA, x0, zp, NULL);
    ck_assert(fabs(zp[0]) > 3.0);
    m.t_s = 0.0;
    amigo_v3_copy(m.z, zp);
    m.z[0] = zp[0] - copysign(2.0 * AMIGO_PI, zp[0]) + 1e-6; /* the same direction, 1e-6 rad off */
    ck_assert(fabs(m.z[0]) > 3.0 && m.z[0] * zp[0] < 0.0);
    ck_assert_int_eq(amigo_track_ekf_update(&p2, &sp, &s, &m, &nis, &acc), AMIGO_OK);
    ck_assert_int_eq(acc, 1);
    ck_assert(nis < 1e-2); /* (1e-6 / 1e-4)^2 = 1e-4 scale; unwrapped it would be ~ 4e9 */

    /* re-acquisition: the robot moved 300 m while unseen for 1000 s > 600 s: the step restarts the
     * track at the measured position (exactly, noise-free here) instead of a poorly linearised update */
    amigo_track_ekf_params p3 = amigo_track_ekf_params_default();
    amigo_track_ekf_reset(&s);
    amigo_tracking_measurement m3 = m;
    m3.t_s = 0.0;
    amigo_tracking_h(m3.r_MA_A_m, m3.dcm_SA, r, m3.z, NULL);
    ck_assert_int_eq(amigo_track_ekf_step(&p3, &sp, &s, &m3, NULL), AMIGO_OK);
    const double moved[3] = {450, 330, 20};
    m3.t_s = 1000.0;
    amigo_tracking_h(m3.r_MA_A_m, m3.dcm_SA, moved, m3.z, NULL);
    ck_assert_int_eq(amigo_track_ekf_step(&p3, &sp, &s, &m3, &acc), AMIGO_OK);
    ck_assert_int_eq(acc, 1);
    for (int i = 0; i < 3; ++i) ck_close(s.x[i], moved[i], 1e-12, 1e-9);
    ck_close(s.P[28], p3.sigma_v0_mps * p3.sigma_v0_mps, 1e-15, 0); /* velocity reset */
    /* with re-acquisition off it is an ordinary update: not at the measured position */
    p3.reacquire_gap_s = 0.0;
    amigo_track_ekf_reset(&s);
    m3.t_s = 0.0;
    amigo_tracking_h(m3.r_MA_A_m, m3.dcm_SA, r, m3.z, NULL);
    amigo_track_ekf_step(&p3, &sp, &s, &m3, NULL);
    m3.t_s = 1000.0;
    amigo_tracking_h(m3.r_MA_A_m, m3.dcm_SA, moved, m3.z, NULL);
    ck_assert_int_eq(amigo_track_ekf_step(&p3, &sp, &s, &m3, &acc), AMIGO_OK);
    ck_assert(!(s.P[28] == 0.01));
}
END_TEST

START_TEST(errors)
{
    amigo_track_ekf_params p = amigo_track_ekf_params_default(), b;
    amigo_tracking_sensor_params sp = amigo_tracking_sensor_params_default();
    amigo_track_ekf_state s;
    amigo_tracking_measurement m;
    memset(&m, 0, sizeof m);
    double x0[6] = {0}, P0[36] = {0}, e;
    for (int i = 0; i < 6; ++i) P0[7 * i] = 1.0;
    ck_assert_int_eq(amigo_track_ekf_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_track_ekf_params_validate(NULL), AMIGO_ERR_NULL);
    b = p; b.q_accel_m2s3 = -1; ck_assert_int_eq(amigo_track_ekf_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.gate_nis = NAN; ck_assert_int_eq(amigo_track_ekf_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.sigma_v0_mps = 0; ck_assert_int_eq(amigo_track_ekf_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.reacquire_gap_s = -1; ck_assert_int_eq(amigo_track_ekf_params_validate(&b), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_track_ekf_reset(NULL), AMIGO_ERR_NULL);
    amigo_track_ekf_reset(&s);
    ck_assert_int_eq(amigo_track_ekf_predict(&p, &s, 1.0), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_track_ekf_nees(&s, x0, &e), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, NULL, NULL), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_track_ekf_init_from_measurement(&p, &sp, &s, &m), AMIGO_ERR_STATE);
    ck_assert_int_eq(amigo_track_ekf_init(NULL, &s, 0, x0, P0), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_track_ekf_init(&b, &s, 0, x0, P0), AMIGO_ERR_PARAM);
    x0[2] = NAN;
    ck_assert_int_eq(amigo_track_ekf_init(&p, &s, 0, x0, P0), AMIGO_ERR_NONFINITE);
    x0[2] = 0;
    P0[7 * 4] = -1.0;
    ck_assert_int_eq(amigo_track_ekf_init(&p, &s, 0, x0, P0), AMIGO_ERR_RANGE); /* not SPD */
    P0[7 * 4] = 1.0;
    P0[1] = 0.5; /* not symmetric */
    ck_assert_int_eq(amigo_track_ekf_init(&p, &s, 0, x0, P0), AMIGO_ERR_RANGE);
    P0[1] = 0.0;
    ck_assert_int_eq(amigo_track_ekf_init(&p, &s, 5.0, x0, P0), AMIGO_OK);
    ck_assert_int_eq(amigo_track_ekf_predict(&p, &s, NAN), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_track_ekf_predict(NULL, &s, 6), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_track_ekf_predict(&b, &s, 6), AMIGO_ERR_PARAM);
    amigo_track_ekf_state keep = s;
    m.t_s = 1.0; /* older than the estimate */
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, NULL, NULL), AMIGO_ERR_RANGE);
    m.t_s = NAN;
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, NULL, NULL), AMIGO_ERR_NONFINITE);
    m.t_s = 6.0; m.visible = 1; m.z[0] = NAN;
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, NULL, NULL), AMIGO_ERR_NONFINITE);
    /* a singular geometry (mothership at the estimate) */
    m.z[0] = 0; amigo_v3_set(m.r_MA_A_m, 0, 0, 0);
    amigo_v3_set(m.dcm_SA, 1, 0, 0); amigo_v3_set(m.dcm_SA + 3, 0, 1, 0); amigo_v3_set(m.dcm_SA + 6, 0, 0, 1);
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, &m, NULL, NULL), AMIGO_ERR_RANGE);
    amigo_tracking_sensor_params bsp = sp;
    bsp.sigma_range_m = 0;
    ck_assert_int_eq(amigo_track_ekf_update(&p, &bsp, &s, &m, NULL, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_track_ekf_update(&b, &sp, &s, &m, NULL, NULL), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_track_ekf_update(&p, &sp, &s, NULL, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert(memcmp(&keep, &s, sizeof s) == 0);
    ck_assert_int_eq(amigo_track_ekf_step(NULL, &sp, &s, &m, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_track_ekf_nees(&s, NULL, &e), AMIGO_ERR_NULL);
    x0[0] = NAN;
    ck_assert_int_eq(amigo_track_ekf_nees(&s, x0, &e), AMIGO_ERR_NONFINITE);
    s.P[0] = -1;
    x0[0] = 0;
    ck_assert_int_eq(amigo_track_ekf_nees(&s, x0, &e), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_track_ekf_init_from_measurement(NULL, &sp, &s, &m), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_track_ekf_init_from_measurement(&b, &sp, &s, &m), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_track_ekf_init_from_measurement(&p, &bsp, &s, &m), AMIGO_ERR_PARAM);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("track_ekf");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, process_model_closed_form);
    tcase_add_test(tc, nees_nis_consistency);
    tcase_add_test(tc, gate_wrap_and_invisible);
    tcase_add_test(tc, errors);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
