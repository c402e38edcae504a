// msg <-> struct converters of the amigo_gnc shims (pure functions; gtest in test/ros/test_gnc_convert.cpp).
#ifndef AMIGO_GNC_ROS_CONVERT_H
#define AMIGO_GNC_ROS_CONVERT_H

#include <string>

#include <amigo_msgs/NozzleState.h>
#include <amigo_msgs/RobotStatus.h>
#include <amigo_msgs/WheelState.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>

extern "C" {
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/asmc.h"
}

namespace amigo_ros {

/** ASMC input from the robot's odometry (q_AB, omega_BA_B in the twist: docs/ros_api.md) and the target
 *  attitude q_AT (frame asteroid_fixed): R = asteroid_fixed. @return false when a value is non-finite or
 *  a quaternion is not near unit norm ([0.5, 2]) (output untouched). The core normalises. */
bool to_asmc_input(const nav_msgs::Odometry &odom, const geometry_msgs::QuaternionStamped &target,
                   amigo_asmc_input *in);

/** Torque command message (WrenchStamped, body frame; force zero) from an ASMC output. */
geometry_msgs::WrenchStamped to_torque_cmd(const amigo_asmc_output &out, const ros::Time &stamp,
                                           const std::string &frame_B);

/** Actuator command (ATTITUDE mode) from a torque command message stamped t_s. Non-finite values are
 *  passed through: the core refuses and counts them (amigo_actuators_submit). */
amigo_actuators_command to_actuators_command(const geometry_msgs::WrenchStamped &m, double t_s);

/** Nozzle command (the valves for the coming period) from an actuator step. */
amigo_msgs::NozzleState to_nozzle_cmd(const amigo_actuators_params &p, const amigo_actuators_state &s,
                                      const amigo_actuators_output &o, const ros::Time &stamp,
                                      const std::string &frame_B);

/** Wheel command: speed command and motor torque for the coming period. */
amigo_msgs::WheelState to_wheel_cmd(const amigo_actuators_params &p, const amigo_actuators_output &o,
                                    double wheel_speed_radps, const ros::Time &stamp, const std::string &frame_B);

/** Period-average thrust force and torque on the body (what the dynamics integrates). */
geometry_msgs::WrenchStamped to_wrench_cmd(const amigo_actuators_output &o, const ros::Time &stamp,
                                           const std::string &frame_B);

}  // namespace amigo_ros
#endif
