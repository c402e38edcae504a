// gtest of the dynamics node's gravity cache (src/ros/gravity_cache.h) against the exact field.
// Reference: a point mass (closed form g = -GM r/|r|^3 towards the origin, U = GM/|r|, H from the
// closed form). The Taylor error is 1/2 |grad H| |d|^2 <= 1/2 * 15 GM/r^4 * |d|^2 (third derivative of
// GM/r bounded by 15 GM / r^4), so the tolerance is that bound; it must fail for a first-order cache
// (the H d term matters) and re-centre when |d| > recenter.
#include <gtest/gtest.h>

#include <cmath>

#include "gravity_cache.h"

namespace {
const double GM = 2.34268;  // Itokawa [m^3/s^2]

amigo_status point_mass(const void *ctx, const double r[3], amigo_field_sample *out) {
    long *calls = static_cast<long *>(const_cast<void *>(ctx));
    ++*calls;
    const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], n = std::sqrt(n2), n3 = n2 * n, n5 = n3 * n2;
    out->U_m2ps2 = GM / n;
    for (int i = 0; i < 3; ++i) out->g_A_mps2[i] = -GM * r[i] / n3;
    const int ij[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (int k = 0; k < 6; ++k) {
        const int i = ij[k][0], j = ij[k][1];
        out->H_A_ps2[k] = GM * (3 * r[i] * r[j] / n5 - (i == j ? 1.0 / n3 : 0.0));
    }
    out->laplacian_ps2 = 0;
    return AMIGO_OK;
}
}  // namespace

TEST(GravityCache, SecondOrderAccurateAndRecentres) {
    long calls = 0;
    amigo_field exact{point_mass, &calls};
    amigo_ros::GravityCache c;
    const double rc = 0.05, R = 150.0;
    c.init(exact, rc);
    const amigo_field f = c.field();
    const double r0[3] = {R, 0, 0};
    amigo_field_sample s, e;
    ASSERT_EQ(amigo_field_eval(&f, r0, &s), AMIGO_OK);
    EXPECT_EQ(c.n_exact(), 1);
    const double d = 0.04;  // inside the re-centre radius
    const double r1[3] = {R + d * 0.6, d * 0.8, 0};
    ASSERT_EQ(amigo_field_eval(&f, r1, &s), AMIGO_OK);
    EXPECT_EQ(c.n_exact(), 1);  // no new exact evaluation
    long tmp = 0;
    amigo_field ex2{point_mass, &tmp};
    ASSERT_EQ(amigo_field_eval(&ex2, r1, &e), AMIGO_OK);
    const double bound = 0.5 * 15.0 * GM / std::pow(R, 4) * d * d;
    double err = 0, err_first_order = 0;
    amigo_field_sample s0;
    ASSERT_EQ(amigo_field_eval(&ex2, r0, &s0), AMIGO_OK);
    for (int i = 0; i < 3; ++i) {
        err = std::max(err, std::fabs(s.g_A_mps2[i] - e.g_A_mps2[i]));
        err_first_order = std::max(err_first_order, std::fabs(s0.g_A_mps2[i] - e.g_A_mps2[i]));
    }
    EXPECT_LE(err, bound);
    EXPECT_GT(err_first_order, bound);  // holding g0 alone would fail: the H d term is exercised
    EXPECT_NEAR(s.U_m2ps2, e.U_m2ps2, bound * d);
    // beyond the radius: re-centre, exact again
    const double r2[3] = {R + 0.2, 0, 0};
    ASSERT_EQ(amigo_field_eval(&f, r2, &s), AMIGO_OK);
    EXPECT_EQ(c.n_exact(), 2);
    ASSERT_EQ(amigo_field_eval(&ex2, r2, &e), AMIGO_OK);
    EXPECT_DOUBLE_EQ(s.g_A_mps2[0], e.g_A_mps2[0]);
}

TEST(GravityCache, RejectsNaNAndNull) {
    long calls = 0;
    amigo_field exact{point_mass, &calls};
    amigo_ros::GravityCache c;
    c.init(exact, 0.05);
    amigo_field_sample s;
    const double bad[3] = {NAN, 0, 0};
    EXPECT_EQ(c.eval(bad, &s), AMIGO_ERR_NONFINITE);
    EXPECT_EQ(c.eval(nullptr, &s), AMIGO_ERR_NULL);
    EXPECT_EQ(calls, 0);
}

int main(int argc, char **argv) {
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
