// msg <-> struct converters of the dynamics node (pure functions, no ROS master: tested by gtest in
// test/ros/test_convert.cpp). Frames: A = asteroid_fixed, N = asteroid_inertial, B = <robot>/base_link.
#ifndef AMIGO_DYNAMICS_ROS_CONVERT_H
#define AMIGO_DYNAMICS_ROS_CONVERT_H

#include <string>

#include <amigo_msgs/ContactState.h>
#include <amigo_msgs/NozzleState.h>
#include <amigo_msgs/WheelState.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>

namespace amigo_ros {

/** Kinematic state of one robot as the dynamics node publishes it. */
struct RobotKinematics {
    double r_BA_A_m[3];       ///< [m] CoM relative to the asteroid frame origin, A components
    double v_BA_A_mps[3];     ///< [m/s] velocity relative to A (rotating frame), A components
    double q_AB[4];           ///< [-] attitude, maps B into A, scalar last
    double omega_BA_B_radps[3];  ///< [rad/s] body rate relative to A, B components
};

/** Odometry in asteroid_fixed (pose) with the twist in the child frame (REP-105 / nav_msgs convention):
 *  linear = v_BA in B components, angular = omega_BA_B. */
nav_msgs::Odometry to_odometry(const RobotKinematics &k, const ros::Time &stamp, const std::string &frame_A,
                               const std::string &child_B);

/** Inverse of to_odometry. @return false when any value is non-finite or the quaternion norm is
 *  outside [0.5, 2] (outputs untouched then); the quaternion is returned normalised. */
bool from_odometry(const nav_msgs::Odometry &m, RobotKinematics *k);

/** TF parent -> child with translation t_P and rotation q_PC (maps child into parent). */
geometry_msgs::TransformStamped to_transform(const double t_P_m[3], const double q_PC[4], const ros::Time &stamp,
                                             const std::string &parent, const std::string &child);

/** Force and torque of a WrenchStamped (body frame). @return false when non-finite (outputs untouched). */
bool from_wrench(const geometry_msgs::WrenchStamped &m, double F_B_n[3], double tau_B_nm[3]);
geometry_msgs::WrenchStamped to_wrench(const double F_B_n[3], const double tau_B_nm[3], const ros::Time &stamp,
                                       const std::string &frame_B);

/** Wheel state message. */
amigo_msgs::WheelState to_wheel_state(double speed_radps, double speed_cmd_radps, double torque_nm,
                                      double momentum_nms, bool saturated, const ros::Time &stamp,
                                      const std::string &frame_B);

/** Quaternion helpers (scalar last), exposed for the tests. out = a * b. */
void q_mul(const double a[4], const double b[4], double out[4]);
/** v_out = R(q) v (q maps the v frame into the out frame). */
void q_rotate(const double q[4], const double v[3], double out[3]);
/** v_out = R(q)^T v. */
void q_rotate_inv(const double q[4], const double v[3], double out[3]);
/** Rotation about +z by angle theta: maps the rotated frame into the reference frame. */
void q_about_z(double theta_rad, double q[4]);

/** The wheel as a joint for robot_state_publisher (continuous <robot>/wheel_joint). */
sensor_msgs::JointState to_wheel_joint(const std::string &joint_name, double angle_rad, double speed_radps,
                                       const ros::Time &stamp);

}  // namespace amigo_ros
#endif
