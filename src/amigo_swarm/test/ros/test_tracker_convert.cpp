// gtest of the mothership tracker node's converters (no master). Reference: closed forms -- the
// inflatable centre of a robot yawed 90 deg and pitched so its +z_B points along +x_A is CoM +
// offset along x_A (to 1e-15); field-by-field copies of a track into the message; the diagnostic
// key/values as printed.
#include <cmath>

#include <gtest/gtest.h>

#include "../../src/ros/tracker_convert.h"

using namespace amigo_swarm_ros;

TEST(TrackerConvert, InflatableCentre)
{
    nav_msgs::Odometry o;
    o.pose.pose.position.x = 100;
    o.pose.pose.position.y = 2;
    o.pose.pose.position.z = -3;
    // q_AB: 90 deg about y maps z_B to x_A
    o.pose.pose.orientation.y = std::sqrt(0.5);
    o.pose.pose.orientation.w = std::sqrt(0.5);
    const double off[3] = {0, 0, 0.521101};
    double r[3];
    inflatable_centre(o, off, r);
    EXPECT_NEAR(r[0], 100.521101, 1e-13);
    EXPECT_NEAR(r[1], 2.0, 1e-15);
    EXPECT_NEAR(r[2], -3.0, 1e-15);
}

TEST(TrackerConvert, TrackToMessage)
{
    amigo_tracker_params p = amigo_tracker_params_default();
    static amigo_tracker t;
    ASSERT_EQ(amigo_tracker_init(&p, 2, 1, &t), AMIGO_OK);
    t.ekf[1].initialised = 1;
    for (int k = 0; k < 6; ++k) t.ekf[1].x[k] = k + 0.5;
    for (int k = 0; k < 36; ++k) t.ekf[1].P[k] = 0.1 * k;
    t.ekf[1].n_updates = 4;
    t.ekf[1].last_measurement_s = 77.0;
    t.last[1].visible = 1;
    amigo_msgs::TrackingEstimate m = tracker_to_msg(t, 1, "amigo_2", ros::Time(80.0));
    EXPECT_EQ(m.robot, "amigo_2");
    EXPECT_EQ(m.header.frame_id, "asteroid_fixed");
    EXPECT_EQ(m.position_m.z, 2.5);
    EXPECT_EQ(m.velocity_mps.x, 3.5);
    EXPECT_EQ(m.covariance[35], 0.1 * 35);
    EXPECT_TRUE(m.visible);
    EXPECT_EQ(m.last_measurement_s, 77.0);
    EXPECT_EQ(m.measurements, 5u);
}

TEST(TrackerConvert, Diagnostics)
{
    diagnostic_msgs::DiagnosticArray a = tracker_diagnostics(0.5365, 0.5481, 156.0, 0, ros::Time(1.0));
    ASSERT_EQ(a.status.size(), 1u);
    EXPECT_EQ(a.status[0].level, diagnostic_msgs::DiagnosticStatus::OK);
    ASSERT_EQ(a.status[0].values.size(), 4u);
    EXPECT_EQ(a.status[0].values[0].key, "rms_position_error_m");
    EXPECT_EQ(a.status[0].values[0].value, "0.5365");
    EXPECT_EQ(a.status[0].values[1].value, "0.5481");
    diagnostic_msgs::DiagnosticArray b = tracker_diagnostics(0.5, 0.5, 1.0, 3, ros::Time(1.0));
    EXPECT_EQ(b.status[0].level, diagnostic_msgs::DiagnosticStatus::WARN);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
