// msg <-> struct converters of the swarm link bridge (pure functions, tested with gtest, no master).
#ifndef AMIGO_SWARM_ROS_LINK_CONVERT_H
#define AMIGO_SWARM_ROS_LINK_CONVERT_H

#include <string>

#include <amigo_msgs/RobotStatus.h>
#include <amigo_msgs/TrackingEstimate.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>

extern "C" {
#include "amigo_swarm/link.h"
}

namespace amigo_swarm_ros {

/** DDS command -> ROS target point (frame asteroid_fixed, header.seq = command seq). */
geometry_msgs::PointStamped command_to_msg(const amigo_link_command &c, const ros::Time &stamp);
/** ROS target point -> DDS hop command for @p robot with sequence number @p seq, sender time @p now_s. */
amigo_link_command msg_to_command(const geometry_msgs::PointStamped &m, const std::string &robot, uint32_t seq,
                                  double now_s);
/** DDS tracking estimate -> amigo_msgs/TrackingEstimate. */
amigo_msgs::TrackingEstimate estimate_to_msg(const amigo_link_estimate &e, const ros::Time &stamp);
/** amigo_msgs/TrackingEstimate -> DDS estimate (stamp_s = header stamp). */
amigo_link_estimate msg_to_estimate(const amigo_msgs::TrackingEstimate &m);
/** DDS telemetry -> amigo_msgs/RobotStatus (MODE_SAFE + FAULT_WATCHDOG when the link watchdog tripped). */
amigo_msgs::RobotStatus telemetry_to_status(const amigo_link_telemetry &t, const ros::Time &stamp);
/** Robot odometry + link state -> DDS telemetry. */
amigo_link_telemetry make_telemetry(const std::string &robot, uint32_t seq, double now_s, const nav_msgs::Odometry *odom,
                                    uint16_t mode, uint32_t last_command_seq, uint32_t commands_received,
                                    uint32_t safe_events);

}  // namespace amigo_swarm_ros
#endif
