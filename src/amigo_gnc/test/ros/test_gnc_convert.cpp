// gtest of the amigo_gnc shims' msg <-> struct converters and parameter-free helpers (no ROS master).
// References: field-by-field identities (a converter copies; tolerance exact), the actuator core's own
// outputs for a known command (+x torque at the outer level opens nozzle 1 only: actuators.h layout).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gnc_convert.h"

using namespace amigo_ros;

TEST(GncConvert, AsmcInputFromOdometry) {
    nav_msgs::Odometry o;
    o.pose.pose.orientation.x = 0.2; o.pose.pose.orientation.y = -0.2;
    o.pose.pose.orientation.z = 0.3; o.pose.pose.orientation.w = 0.911;
    o.twist.twist.angular.x = 0.075; o.twist.twist.angular.y = 0.01; o.twist.twist.angular.z = 0.001;
    geometry_msgs::QuaternionStamped t;
    t.header.frame_id = "asteroid_fixed";
    t.quaternion.w = 1.0;
    amigo_asmc_input in;
    ASSERT_TRUE(to_asmc_input(o, t, &in));
    EXPECT_DOUBLE_EQ(in.q_RB[0], 0.2);
    EXPECT_DOUBLE_EQ(in.q_RB[3], 0.911);
    EXPECT_DOUBLE_EQ(in.omega_BR_B[0], 0.075);
    EXPECT_DOUBLE_EQ(in.omega_BR_B[2], 0.001);
    EXPECT_DOUBLE_EQ(in.q_RT[3], 1.0);
}

TEST(GncConvert, AsmcInputRejectsBadValues) {
    nav_msgs::Odometry o;
    o.pose.pose.orientation.w = 1.0;
    geometry_msgs::QuaternionStamped t;
    t.quaternion.w = 1.0;
    amigo_asmc_input in;
    in.q_RB[0] = 42.0;
    nav_msgs::Odometry bad = o;
    bad.twist.twist.angular.y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(to_asmc_input(bad, t, &in));
    geometry_msgs::QuaternionStamped tz = t;
    tz.quaternion.w = 0.0;  // zero quaternion target
    EXPECT_FALSE(to_asmc_input(o, tz, &in));
    EXPECT_EQ(in.q_RB[0], 42.0);  // untouched
}

TEST(GncConvert, TorqueCommandRoundTrip) {
    amigo_asmc_output out{};
    out.u_B[0] = 1.05e-6; out.u_B[1] = -4.5e-7; out.u_B[2] = 3e-5;
    const auto m = to_torque_cmd(out, ros::Time(10), "amigo_1/base_link");
    EXPECT_EQ(m.header.frame_id, "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(m.wrench.force.z, 0.0);
    const amigo_actuators_command c = to_actuators_command(m, 10.0);
    EXPECT_EQ(c.mode, AMIGO_ACTUATORS_MODE_ATTITUDE);
    EXPECT_DOUBLE_EQ(c.t_s, 10.0);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(c.u_B_nm[i], out.u_B[i]);
}

TEST(GncConvert, NozzleAndWrenchFromActuatorStep) {
    const amigo_actuators_params p = amigo_actuators_params_default();
    ASSERT_EQ(amigo_actuators_params_validate(&p), AMIGO_OK);
    amigo_actuators_state s;
    ASSERT_EQ(amigo_actuators_init(&p, &s), AMIGO_OK);
    double lv[3];
    ASSERT_EQ(amigo_actuators_torque_levels(&p, lv), AMIGO_OK);
    geometry_msgs::WrenchStamped m;
    m.wrench.torque.x = lv[1];  // the outer nozzle level on +x
    const amigo_actuators_command c = to_actuators_command(m, 0.0);
    ASSERT_GE(amigo_actuators_submit(&p, &s, &c), 0);
    amigo_actuators_input in{0.0, 0.0};
    amigo_actuators_output o;
    ASSERT_GE(amigo_actuators_step(&p, &s, &in, &o), 0);
    const auto n = to_nozzle_cmd(p, s, o, ros::Time(1), "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(n.valve_period_s, p.valve_period_s);
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(n.valve_open[i], o.valve_cmd[i] != 0);
        EXPECT_DOUBLE_EQ(n.on_time_s[i], o.on_time_s[i]);
        EXPECT_DOUBLE_EQ(n.thrust_n[i], o.thrust_n[i]);
    }
    EXPECT_FALSE(n.hop_burn);
    EXPECT_TRUE(n.valve_open[1]);   // +x outer
    EXPECT_FALSE(n.valve_open[2]);  // -x inner
    const auto w = to_wrench_cmd(o, ros::Time(1), "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(w.wrench.torque.x, o.torque_B_nm[0]);
    EXPECT_GT(w.wrench.torque.x, 0.0);
    EXPECT_DOUBLE_EQ(w.wrench.force.z, o.force_B_n[2]);
    const auto wc = to_wheel_cmd(p, o, 12.0, ros::Time(1), "amigo_1/base_link");
    EXPECT_DOUBLE_EQ(wc.torque_nm, o.wheel_torque_nm);
    EXPECT_DOUBLE_EQ(wc.speed_radps, 12.0);
    EXPECT_DOUBLE_EQ(wc.momentum_nms, p.wheel_J_kgm2 * 12.0);
}

int main(int argc, char **argv) {
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
