// msg <-> struct converters of the swarm link bridge.
#include "link_convert.h"

#include <cstdio>
#include <cstring>

extern "C" {
#include "amigo_dynamics/vec.h"
}

namespace amigo_swarm_ros {

geometry_msgs::PointStamped command_to_msg(const amigo_link_command &c, const ros::Time &stamp)
{
    geometry_msgs::PointStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = "asteroid_fixed";
    m.header.seq = c.seq;
    m.point.x = c.target_A_m[0];
    m.point.y = c.target_A_m[1];
    m.point.z = c.target_A_m[2];
    return m;
}

amigo_link_command msg_to_command(const geometry_msgs::PointStamped &m, const std::string &robot, uint32_t seq,
                                  double now_s)
{
    amigo_link_command c;
    std::memset(&c, 0, sizeof c);
    std::snprintf(c.robot, sizeof c.robot, "%s", robot.c_str());
    c.seq = seq;
    c.kind = AMIGO_LINK_CMD_HOP;
    c.stamp_s = now_s;
    c.target_A_m[0] = m.point.x;
    c.target_A_m[1] = m.point.y;
    c.target_A_m[2] = m.point.z;
    return c;
}

amigo_msgs::TrackingEstimate estimate_to_msg(const amigo_link_estimate &e, const ros::Time &stamp)
{
    amigo_msgs::TrackingEstimate m;
    m.header.stamp = stamp;
    m.header.frame_id = "asteroid_fixed";
    m.robot = e.robot;
    m.position_m.x = e.r_RA_A_m[0];
    m.position_m.y = e.r_RA_A_m[1];
    m.position_m.z = e.r_RA_A_m[2];
    m.velocity_mps.x = e.v_RA_A_mps[0];
    m.velocity_mps.y = e.v_RA_A_mps[1];
    m.velocity_mps.z = e.v_RA_A_mps[2];
    for (int i = 0; i < 36; ++i) m.covariance[i] = e.P[i];
    m.visible = e.visible != 0;
    m.last_measurement_s = e.stamp_s;
    return m;
}

amigo_link_estimate msg_to_estimate(const amigo_msgs::TrackingEstimate &m)
{
    amigo_link_estimate e;
    std::memset(&e, 0, sizeof e);
    std::snprintf(e.robot, sizeof e.robot, "%s", m.robot.c_str());
    e.stamp_s = m.header.stamp.toSec();
    e.r_RA_A_m[0] = m.position_m.x;
    e.r_RA_A_m[1] = m.position_m.y;
    e.r_RA_A_m[2] = m.position_m.z;
    e.v_RA_A_mps[0] = m.velocity_mps.x;
    e.v_RA_A_mps[1] = m.velocity_mps.y;
    e.v_RA_A_mps[2] = m.velocity_mps.z;
    for (int i = 0; i < 36; ++i) e.P[i] = m.covariance[i];
    e.visible = m.visible ? 1 : 0;
    return e;
}

amigo_msgs::RobotStatus telemetry_to_status(const amigo_link_telemetry &t, const ros::Time &stamp)
{
    amigo_msgs::RobotStatus s;
    s.header.stamp = stamp;
    s.header.frame_id = std::string(t.robot) + "/base_link";
    s.robot = t.robot;
    const bool safe = t.mode == AMIGO_LINK_MODE_SAFE;
    s.mode = safe ? amigo_msgs::RobotStatus::MODE_SAFE : amigo_msgs::RobotStatus::MODE_IDLE;
    s.mode_name = safe ? "SAFE" : "IDLE";
    s.faults = safe ? static_cast<uint32_t>(amigo_msgs::RobotStatus::FAULT_WATCHDOG) : 0u;
    s.site_index = t.last_command_seq;
    return s;
}

amigo_link_telemetry make_telemetry(const std::string &robot, uint32_t seq, double now_s, const nav_msgs::Odometry *odom,
                                    uint16_t mode, uint32_t last_command_seq, uint32_t commands_received,
                                    uint32_t safe_events)
{
    amigo_link_telemetry t;
    std::memset(&t, 0, sizeof t);
    std::snprintf(t.robot, sizeof t.robot, "%s", robot.c_str());
    t.seq = seq;
    t.stamp_s = now_s;
    if (odom) {
        t.r_BA_A_m[0] = odom->pose.pose.position.x;
        t.r_BA_A_m[1] = odom->pose.pose.position.y;
        t.r_BA_A_m[2] = odom->pose.pose.position.z;
        /* REP-105 odometry: twist in the child frame (base_link); rotate into asteroid_fixed with q_AB */
        const auto &o = odom->pose.pose.orientation;
        double q_AB[4] = {o.x, o.y, o.z, o.w};
        double v_B[3] = {odom->twist.twist.linear.x, odom->twist.twist.linear.y, odom->twist.twist.linear.z};
        if (amigo_q_normalize(q_AB) > 0.0) amigo_q_rotate(t.v_BA_A_mps, q_AB, v_B);
    }
    t.mode = mode;
    t.last_command_seq = last_command_seq;
    t.commands_received = commands_received;
    t.safe_events = safe_events;
    return t;
}

}  // namespace amigo_swarm_ros
