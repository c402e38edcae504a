// Converters of the mothership tracker node.
#include "tracker_convert.h"

#include <cstdio>

extern "C" {
#include "amigo_dynamics/vec.h"
}

namespace amigo_swarm_ros {

void inflatable_centre(const nav_msgs::Odometry &o, const double offset_B_m[3], double r_A_m[3])
{
    const auto &q = o.pose.pose.orientation;
    double q_AB[4] = {q.x, q.y, q.z, q.w}, d_A[3] = {0, 0, 0};
    if (amigo_q_normalize(q_AB) > 0.0) amigo_q_rotate(d_A, q_AB, offset_B_m);
    r_A_m[0] = o.pose.pose.position.x + d_A[0];
    r_A_m[1] = o.pose.pose.position.y + d_A[1];
    r_A_m[2] = o.pose.pose.position.z + d_A[2];
}

amigo_msgs::TrackingEstimate tracker_to_msg(const amigo_tracker &t, size_t i, const std::string &robot, const ros::Time &stamp)
{
    amigo_msgs::TrackingEstimate m;
    const amigo_track_ekf_state &e = t.ekf[i];
    m.header.stamp = stamp;
    m.header.frame_id = "asteroid_fixed";
    m.robot = robot;
    m.position_m.x = e.x[0];
    m.position_m.y = e.x[1];
    m.position_m.z = e.x[2];
    m.velocity_mps.x = e.x[3];
    m.velocity_mps.y = e.x[4];
    m.velocity_mps.z = e.x[5];
    for (int k = 0; k < 36; ++k) m.covariance[k] = e.P[k];
    m.visible = t.last[i].visible != 0;
    m.last_measurement_s = e.last_measurement_s;
    m.measurements = static_cast<uint32_t>(e.n_updates + 1); /* the track's first measurement started it */
    return m;
}

diagnostic_msgs::DiagnosticArray tracker_diagnostics(double rms_m, double visible_fraction, double rms_all_m,
                                                     unsigned long errors, const ros::Time &stamp)
{
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = stamp;
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "mothership/tracking";
    s.hardware_id = "mothership";
    s.level = errors ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    s.message = errors ? "tracker errors" : "ok";
    auto kv = [&s](const char *k, double v) {
        diagnostic_msgs::KeyValue p;
        p.key = k;
        char b[64];
        std::snprintf(b, sizeof b, "%.6g", v);
        p.value = b;
        s.values.push_back(p);
    };
    kv("rms_position_error_m", rms_m);
    kv("visible_fraction", visible_fraction);
    kv("rms_all_epochs_m", rms_all_m);
    kv("errors", static_cast<double>(errors));
    a.status.push_back(s);
    return a;
}

}  // namespace amigo_swarm_ros
