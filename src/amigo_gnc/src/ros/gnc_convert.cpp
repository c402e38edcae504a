// msg <-> struct converters of the amigo_gnc shims. See gnc_convert.h.
#include "gnc_convert.h"

#include <cmath>

namespace amigo_ros {

namespace {
bool quat_ok(double x, double y, double z, double w) {
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w))) return false;
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    return n >= 0.5 && n <= 2.0;
}
}  // namespace

bool to_asmc_input(const nav_msgs::Odometry &odom, const geometry_msgs::QuaternionStamped &target,
                   amigo_asmc_input *in) {
    const auto &q = odom.pose.pose.orientation;
    const auto &w = odom.twist.twist.angular;
    const auto &t = target.quaternion;
    if (!quat_ok(q.x, q.y, q.z, q.w) || !quat_ok(t.x, t.y, t.z, t.w)) return false;
    if (!(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))) return false;
    amigo_asmc_input r;
    r.q_RB[0] = q.x; r.q_RB[1] = q.y; r.q_RB[2] = q.z; r.q_RB[3] = q.w;
    r.omega_BR_B[0] = w.x; r.omega_BR_B[1] = w.y; r.omega_BR_B[2] = w.z;
    r.q_RT[0] = t.x; r.q_RT[1] = t.y; r.q_RT[2] = t.z; r.q_RT[3] = t.w;
    *in = r;
    return true;
}

geometry_msgs::WrenchStamped to_torque_cmd(const amigo_asmc_output &out, const ros::Time &stamp,
                                           const std::string &frame_B) {
    geometry_msgs::WrenchStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = frame_B;
    m.wrench.torque.x = out.u_B[0];
    m.wrench.torque.y = out.u_B[1];
    m.wrench.torque.z = out.u_B[2];
    return m;
}

amigo_actuators_command to_actuators_command(const geometry_msgs::WrenchStamped &m, double t_s) {
    amigo_actuators_command c;
    c.t_s = t_s;
    c.mode = AMIGO_ACTUATORS_MODE_ATTITUDE;
    c.u_B_nm[0] = m.wrench.torque.x;
    c.u_B_nm[1] = m.wrench.torque.y;
    c.u_B_nm[2] = m.wrench.torque.z;
    return c;
}

amigo_msgs::NozzleState to_nozzle_cmd(const amigo_actuators_params &p, const amigo_actuators_state &s,
                                      const amigo_actuators_output &o, const ros::Time &stamp,
                                      const std::string &frame_B) {
    amigo_msgs::NozzleState n;
    n.header.stamp = stamp;
    n.header.frame_id = frame_B;
    bool all = true;
    for (int i = 0; i < AMIGO_ACTUATORS_N_NOZZLES; ++i) {
        n.valve_open[i] = o.valve_cmd[i] != 0;
        n.on_time_s[i] = o.on_time_s[i];
        n.thrust_n[i] = o.thrust_n[i];
        all = all && o.valve_cmd[i];
    }
    n.valve_period_s = p.valve_period_s;
    n.propellant_kg = s.propellant_kg;
    n.propellant_used_kg = s.propellant_used_kg;
    n.hop_burn = all && s.have_cmd && s.cmd.mode == AMIGO_ACTUATORS_MODE_HOP_BURN;
    return n;
}

amigo_msgs::WheelState to_wheel_cmd(const amigo_actuators_params &p, const amigo_actuators_output &o,
                                    double wheel_speed_radps, const ros::Time &stamp, const std::string &frame_B) {
    amigo_msgs::WheelState w;
    w.header.stamp = stamp;
    w.header.frame_id = frame_B;
    w.speed_radps = wheel_speed_radps;
    w.speed_cmd_radps = o.wheel_speed_cmd_radps;
    w.torque_nm = o.wheel_torque_nm;
    w.momentum_nms = p.wheel_J_kgm2 * wheel_speed_radps;  // wheel part only (the bridge has no body rate)
    w.saturated = o.wheel_limited != 0;
    return w;
}

geometry_msgs::WrenchStamped to_wrench_cmd(const amigo_actuators_output &o, const ros::Time &stamp,
                                           const std::string &frame_B) {
    geometry_msgs::WrenchStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = frame_B;
    m.wrench.force.x = o.force_B_n[0];
    m.wrench.force.y = o.force_B_n[1];
    m.wrench.force.z = o.force_B_n[2];
    m.wrench.torque.x = o.torque_B_nm[0];
    m.wrench.torque.y = o.torque_B_nm[1];
    m.wrench.torque.z = o.torque_B_nm[2];
    return m;
}

}  // namespace amigo_ros
