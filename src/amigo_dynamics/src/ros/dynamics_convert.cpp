// msg <-> struct converters of the dynamics node. See dynamics_convert.h.
#include "dynamics_convert.h"

#include <cmath>

namespace amigo_ros {

void q_mul(const double a[4], const double b[4], double out[4]) {
    const double x = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
    const double y = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
    const double z = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
    const double w = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
    out[0] = x; out[1] = y; out[2] = z; out[3] = w;
}

void q_rotate(const double q[4], const double v[3], double out[3]) {
    // v' = v + 2 w (u x v) + 2 u x (u x v), u = vector part
    const double ux = q[0], uy = q[1], uz = q[2], w = q[3];
    const double tx = 2 * (uy * v[2] - uz * v[1]), ty = 2 * (uz * v[0] - ux * v[2]), tz = 2 * (ux * v[1] - uy * v[0]);
    out[0] = v[0] + w * tx + (uy * tz - uz * ty);
    out[1] = v[1] + w * ty + (uz * tx - ux * tz);
    out[2] = v[2] + w * tz + (ux * ty - uy * tx);
}

void q_rotate_inv(const double q[4], const double v[3], double out[3]) {
    const double qc[4] = {-q[0], -q[1], -q[2], q[3]};
    q_rotate(qc, v, out);
}

void q_about_z(double theta_rad, double q[4]) {
    q[0] = 0; q[1] = 0; q[2] = std::sin(0.5 * theta_rad); q[3] = std::cos(0.5 * theta_rad);
}

nav_msgs::Odometry to_odometry(const RobotKinematics &k, const ros::Time &stamp, const std::string &frame_A,
                               const std::string &child_B) {
    nav_msgs::Odometry m;
    m.header.stamp = stamp;
    m.header.frame_id = frame_A;
    m.child_frame_id = child_B;
    m.pose.pose.position.x = k.r_BA_A_m[0];
    m.pose.pose.position.y = k.r_BA_A_m[1];
    m.pose.pose.position.z = k.r_BA_A_m[2];
    m.pose.pose.orientation.x = k.q_AB[0];
    m.pose.pose.orientation.y = k.q_AB[1];
    m.pose.pose.orientation.z = k.q_AB[2];
    m.pose.pose.orientation.w = k.q_AB[3];
    double v_B[3];
    q_rotate_inv(k.q_AB, k.v_BA_A_mps, v_B);
    m.twist.twist.linear.x = v_B[0];
    m.twist.twist.linear.y = v_B[1];
    m.twist.twist.linear.z = v_B[2];
    m.twist.twist.angular.x = k.omega_BA_B_radps[0];
    m.twist.twist.angular.y = k.omega_BA_B_radps[1];
    m.twist.twist.angular.z = k.omega_BA_B_radps[2];
    // truth from the simulator: covariance zero (exact)
    return m;
}

bool from_odometry(const nav_msgs::Odometry &m, RobotKinematics *k) {
    const auto &p = m.pose.pose.position;
    const auto &o = m.pose.pose.orientation;
    const auto &l = m.twist.twist.linear;
    const auto &a = m.twist.twist.angular;
    const double v[13] = {p.x, p.y, p.z, o.x, o.y, o.z, o.w, l.x, l.y, l.z, a.x, a.y, a.z};
    for (double d : v)
        if (!std::isfinite(d)) return false;
    const double n = std::sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w);
    if (!(n >= 0.5 && n <= 2.0)) return false;
    RobotKinematics r;
    r.r_BA_A_m[0] = p.x; r.r_BA_A_m[1] = p.y; r.r_BA_A_m[2] = p.z;
    r.q_AB[0] = o.x / n; r.q_AB[1] = o.y / n; r.q_AB[2] = o.z / n; r.q_AB[3] = o.w / n;
    const double v_B[3] = {l.x, l.y, l.z};
    q_rotate(r.q_AB, v_B, r.v_BA_A_mps);
    r.omega_BA_B_radps[0] = a.x; r.omega_BA_B_radps[1] = a.y; r.omega_BA_B_radps[2] = a.z;
    *k = r;
    return true;
}

geometry_msgs::TransformStamped to_transform(const double t_P_m[3], const double q_PC[4], const ros::Time &stamp,
                                             const std::string &parent, const std::string &child) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform.translation.x = t_P_m[0];
    t.transform.translation.y = t_P_m[1];
    t.transform.translation.z = t_P_m[2];
    t.transform.rotation.x = q_PC[0];
    t.transform.rotation.y = q_PC[1];
    t.transform.rotation.z = q_PC[2];
    t.transform.rotation.w = q_PC[3];
    return t;
}

bool from_wrench(const geometry_msgs::WrenchStamped &m, double F_B_n[3], double tau_B_nm[3]) {
    const auto &f = m.wrench.force;
    const auto &t = m.wrench.torque;
    const double v[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
    for (double d : v)
        if (!std::isfinite(d)) return false;
    for (int i = 0; i < 3; ++i) { F_B_n[i] = v[i]; tau_B_nm[i] = v[3 + i]; }
    return true;
}

geometry_msgs::WrenchStamped to_wrench(const double F_B_n[3], const double tau_B_nm[3], const ros::Time &stamp,
                                       const std::string &frame_B) {
    geometry_msgs::WrenchStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = frame_B;
    m.wrench.force.x = F_B_n[0]; m.wrench.force.y = F_B_n[1]; m.wrench.force.z = F_B_n[2];
    m.wrench.torque.x = tau_B_nm[0]; m.wrench.torque.y = tau_B_nm[1]; m.wrench.torque.z = tau_B_nm[2];
    return m;
}

amigo_msgs::WheelState to_wheel_state(double speed_radps, double speed_cmd_radps, double torque_nm,
                                      double momentum_nms, bool saturated, const ros::Time &stamp,
                                      const std::string &frame_B) {
    amigo_msgs::WheelState w;
    w.header.stamp = stamp;
    w.header.frame_id = frame_B;
    w.speed_radps = speed_radps;
    w.speed_cmd_radps = speed_cmd_radps;
    w.torque_nm = torque_nm;
    w.momentum_nms = momentum_nms;
    w.saturated = saturated;
    return w;
}

sensor_msgs::JointState to_wheel_joint(const std::string &joint_name, double angle_rad, double speed_radps,
                                       const ros::Time &stamp) {
    sensor_msgs::JointState j;
    j.header.stamp = stamp;
    j.name.push_back(joint_name);
    j.position.push_back(std::remainder(angle_rad, 2.0 * M_PI));
    j.velocity.push_back(speed_radps);
    return j;
}

}  // namespace amigo_ros
