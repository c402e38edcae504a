// gtest of the dynamics node's msg <-> struct converters (no ROS master).
// References: closed forms (a rotation by 90 deg about z maps x to y; q * conj(q) = identity) and the
// round trip odometry -> struct -> odometry, exact up to double rounding (tolerance 1e-12: a few ulps of
// the O(1..100) values used).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dynamics_convert.h"

using namespace amigo_ros;

TEST(Convert, QuaternionRotateAboutZ) {
    double q[4], v[3] = {1, 0, 0}, out[3];
    q_about_z(M_PI / 2, q);
    q_rotate(q, v, out);
    EXPECT_NEAR(out[0], 0.0, 1e-12);
    EXPECT_NEAR(out[1], 1.0, 1e-12);
    EXPECT_NEAR(out[2], 0.0, 1e-12);
    q_rotate_inv(q, out, v);
    EXPECT_NEAR(v[0], 1.0, 1e-12);
    EXPECT_NEAR(v[1], 0.0, 1e-12);
    const double qc[4] = {-q[0], -q[1], -q[2], q[3]};
    double id[4];
    q_mul(q, qc, id);
    EXPECT_NEAR(id[3], 1.0, 1e-12);
    EXPECT_NEAR(std::fabs(id[0]) + std::fabs(id[1]) + std::fabs(id[2]), 0.0, 1e-12);
}

TEST(Convert, QuaternionComposition) {
    // two rotations of 45 deg about z compose to 90 deg
    double a[4], b[4], c[4], v[3] = {1, 0, 0}, out[3];
    q_about_z(M_PI / 4, a);
    q_about_z(M_PI / 4, b);
    q_mul(a, b, c);
    q_rotate(c, v, out);
    EXPECT_NEAR(out[0], 0.0, 1e-12);
    EXPECT_NEAR(out[1], 1.0, 1e-12);
}

TEST(Convert, OdometryRoundTrip) {
    RobotKinematics k{{100.5, -20.25, 3.0}, {0.01, 0.02, -0.03}, {0, 0, 0, 1}, {0.075, 0.01, 0.001}};
    q_about_z(0.7, k.q_AB);
    const nav_msgs::Odometry m = to_odometry(k, ros::Time(12.5), "asteroid_fixed", "amigo_1/base_link");
    EXPECT_EQ(m.header.frame_id, "asteroid_fixed");
    EXPECT_EQ(m.child_frame_id, "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(m.header.stamp.toSec(), 12.5);
    EXPECT_DOUBLE_EQ(m.pose.pose.position.x, 100.5);
    // twist is in the child (body) frame: v_B = R_AB^T v_A
    double vB[3];
    q_rotate_inv(k.q_AB, k.v_BA_A_mps, vB);
    EXPECT_NEAR(m.twist.twist.linear.x, vB[0], 1e-12);
    EXPECT_NEAR(m.twist.twist.linear.y, vB[1], 1e-12);
    RobotKinematics k2;
    ASSERT_TRUE(from_odometry(m, &k2));
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(k2.r_BA_A_m[i], k.r_BA_A_m[i], 1e-12);
        EXPECT_NEAR(k2.v_BA_A_mps[i], k.v_BA_A_mps[i], 1e-12);
        EXPECT_NEAR(k2.omega_BA_B_radps[i], k.omega_BA_B_radps[i], 1e-12);
    }
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(k2.q_AB[i], k.q_AB[i], 1e-12);
}

TEST(Convert, OdometryRejectsNonFiniteAndBadQuaternion) {
    RobotKinematics k{{1, 2, 3}, {0, 0, 0}, {0, 0, 0, 1}, {0, 0, 0}};
    nav_msgs::Odometry m = to_odometry(k, ros::Time(1), "asteroid_fixed", "b");
    RobotKinematics out{{7, 7, 7}, {7, 7, 7}, {7, 7, 7, 7}, {7, 7, 7}};
    nav_msgs::Odometry bad = m;
    bad.twist.twist.angular.y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(from_odometry(bad, &out));
    EXPECT_EQ(out.r_BA_A_m[0], 7.0);  // untouched
    bad = m;
    bad.pose.pose.orientation.w = 0.0;  // zero quaternion
    EXPECT_FALSE(from_odometry(bad, &out));
    bad = m;
    bad.pose.pose.position.z = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(from_odometry(bad, &out));
    EXPECT_EQ(out.q_AB[3], 7.0);
}

TEST(Convert, WrenchRoundTripAndNaN) {
    const double F[3] = {1e-5, -2e-5, 2.4e-4}, T[3] = {1e-6, -2e-6, 3e-7};
    geometry_msgs::WrenchStamped m = to_wrench(F, T, ros::Time(3), "amigo_2/base_link");
    EXPECT_EQ(m.header.frame_id, "amigo_2/base_link");
    double F2[3] = {0}, T2[3] = {0};
    ASSERT_TRUE(from_wrench(m, F2, T2));
    for (int i = 0; i < 3; ++i) {
        EXPECT_DOUBLE_EQ(F2[i], F[i]);
        EXPECT_DOUBLE_EQ(T2[i], T[i]);
    }
    m.wrench.torque.z = std::numeric_limits<double>::quiet_NaN();
    double F3[3] = {9, 9, 9}, T3[3] = {9, 9, 9};
    EXPECT_FALSE(from_wrench(m, F3, T3));
    EXPECT_EQ(F3[0], 9.0);
}

TEST(Convert, TransformAndWheel) {
    const double t[3] = {1, 2, 3}, q[4] = {0, 0, 0, 1};
    const auto tf = to_transform(t, q, ros::Time(2), "asteroid_fixed", "amigo_1/base_link");
    EXPECT_EQ(tf.header.frame_id, "asteroid_fixed");
    EXPECT_EQ(tf.child_frame_id, "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(tf.transform.translation.z, 3.0);
    EXPECT_DOUBLE_EQ(tf.transform.rotation.w, 1.0);
    const auto w = to_wheel_state(100.0, 120.0, 1e-4, 2.25e-3, true, ros::Time(2), "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(w.speed_radps, 100.0);
    EXPECT_DOUBLE_EQ(w.speed_cmd_radps, 120.0);
    EXPECT_TRUE(w.saturated);
    const auto j = to_wheel_joint("amigo_1/wheel_joint", 3 * M_PI, 5.0, ros::Time(2));
    ASSERT_EQ(j.name.size(), 1u);
    EXPECT_NEAR(std::fabs(j.position[0]), M_PI, 1e-12);  // wrapped to [-pi, pi]
    EXPECT_DOUBLE_EQ(j.velocity[0], 5.0);
}

int main(int argc, char **argv) {
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
