// gtest of the link bridge's converters (no master). Reference: field-by-field identity of the round
// trips (exact copies of doubles), the documented mode/fault mapping, and the odometry twist rotated
// from base_link into asteroid_fixed (a 90 deg yaw maps x_B to y_A, to 1e-15).
#include <gtest/gtest.h>

#include "../../src/ros/link_convert.h"

using namespace amigo_swarm_ros;

TEST(LinkConvert, CommandRoundTrip)
{
    geometry_msgs::PointStamped p;
    p.point.x = 1.5; p.point.y = -2.0; p.point.z = 3.25;
    amigo_link_command c = msg_to_command(p, "amigo1", 7, 12.5);
    EXPECT_STREQ(c.robot, "amigo1");
    EXPECT_EQ(c.seq, 7u);
    EXPECT_EQ(c.kind, AMIGO_LINK_CMD_HOP);
    EXPECT_EQ(c.stamp_s, 12.5);
    geometry_msgs::PointStamped q = command_to_msg(c, ros::Time(3.0));
    EXPECT_EQ(q.header.frame_id, "asteroid_fixed");
    EXPECT_EQ(q.header.seq, 7u);
    EXPECT_EQ(q.point.x, 1.5);
    EXPECT_EQ(q.point.y, -2.0);
    EXPECT_EQ(q.point.z, 3.25);
}

TEST(LinkConvert, EstimateRoundTrip)
{
    amigo_msgs::TrackingEstimate m;
    m.header.stamp = ros::Time(100.25);
    m.robot = "amigo2";
    m.position_m.x = 10; m.position_m.y = 20; m.position_m.z = 30;
    m.velocity_mps.z = -0.5;
    for (int i = 0; i < 36; ++i) m.covariance[i] = i * 0.5;
    m.visible = true;
    amigo_link_estimate e = msg_to_estimate(m);
    EXPECT_STREQ(e.robot, "amigo2");
    EXPECT_EQ(e.stamp_s, 100.25);
    amigo_msgs::TrackingEstimate b = estimate_to_msg(e, ros::Time(1.0));
    EXPECT_EQ(b.position_m.y, 20);
    EXPECT_EQ(b.velocity_mps.z, -0.5);
    for (int i = 0; i < 36; ++i) EXPECT_EQ(b.covariance[i], i * 0.5);
    EXPECT_TRUE(b.visible);
    EXPECT_EQ(b.last_measurement_s, 100.25);
}

TEST(LinkConvert, TelemetryModes)
{
    nav_msgs::Odometry o;
    o.pose.pose.position.x = 5;
    o.pose.pose.orientation.z = std::sqrt(0.5);  // q_AB: 90 deg about z
    o.pose.pose.orientation.w = std::sqrt(0.5);
    o.twist.twist.linear.x = 2.0;                // along x_B
    amigo_link_telemetry t = make_telemetry("amigo3", 4, 9.0, &o, AMIGO_LINK_MODE_SAFE, 3, 3, 1);
    EXPECT_EQ(t.r_BA_A_m[0], 5);
    EXPECT_NEAR(t.v_BA_A_mps[0], 0.0, 1e-15);
    EXPECT_NEAR(t.v_BA_A_mps[1], 2.0, 1e-15);
    amigo_msgs::RobotStatus s = telemetry_to_status(t, ros::Time(1.0));
    EXPECT_EQ(s.mode, amigo_msgs::RobotStatus::MODE_SAFE);
    EXPECT_EQ(s.faults, amigo_msgs::RobotStatus::FAULT_WATCHDOG);
    EXPECT_EQ(s.robot, "amigo3");
    t.mode = AMIGO_LINK_MODE_NOMINAL;
    s = telemetry_to_status(t, ros::Time(1.0));
    EXPECT_EQ(s.mode, amigo_msgs::RobotStatus::MODE_IDLE);
    EXPECT_EQ(s.faults, 0u);
    amigo_link_telemetry z = make_telemetry("amigo3", 1, 0.0, nullptr, 0, 0, 0, 0);
    EXPECT_EQ(z.v_BA_A_mps[1], 0.0);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
